/* checkpoint — the whole NSGA-II state in libconfig syntax: the last complete
 * generation (population, archive, memo, counters, the progress HV's box), and
 * what identifies the run (problem sizes, levels, bounds, population, seed).
 * Load it into a solver created with the same problem and options to resume
 * bit-identically; every value read is validated, and a checkpoint of another
 * problem, population or seed is refused with a message naming the mismatch. */
#ifndef OPT_CHECKPOINT_H
#define OPT_CHECKPOINT_H

#include <stdarg.h>
#include <stdio.h>

#include "err.h"
#include "nsga2.h"

/* SO_OK, or SO_ERR_RUN (write error). */
int nsga2_save(const nsga2_t *s, FILE *f, err_t *e);
/* SO_OK, or SO_ERR_INPUT (unreadable, malformed, another run) with e set. */
int nsga2_load(nsga2_t *s, const char *path, err_t *e);
/* The checkpoint at path reads and its checksums hold (nsga2_load's first and
 * last checks, without a solver): an edited item is named as nsga2_load names
 * it.  SO_OK, or SO_ERR_INPUT with e set. */
int nsga2_verify(const char *path, err_t *e);

/* The run record: what determines a run beyond the solver's own state, as
 * the caller states it (opt/ gives the strings no meaning): a content digest
 * of the problem's inputs and the run's options as "key=value" items (a key
 * may repeat).  Saved beside the solver's state, it lets a resume take its
 * options from the checkpoint and refuse one of another run by name. */
enum { NSGA2_RUN_MAX_ITEMS = 96, NSGA2_RUN_TEXT = 1024 };
typedef struct {
    char digest[NSGA2_RUN_TEXT];
    int n;
    char item[NSGA2_RUN_MAX_ITEMS][NSGA2_RUN_TEXT];
} nsga2_run_t;

/* Append "key=value" (printf-style value): SO_OK, or SO_ERR_INPUT (too many
 * items, too long, key empty or holding '='). */
int nsga2_run_add(nsga2_run_t *r, const char *key, err_t *e, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* The value of the k-th item with key (k from 0), or NULL. */
const char *nsga2_run_get(const nsga2_run_t *r, const char *key, int k);
/* nsga2_save, then the run record (run may be NULL: none). */
int nsga2_save_run(const nsga2_t *s, const nsga2_run_t *run, FILE *f, err_t *e);
/* The run record of the checkpoint at path, each string checked: SO_OK, or
 * SO_ERR_INPUT (unreadable, malformed, no record) with e set. */
int nsga2_read_run(const char *path, nsga2_run_t *run, err_t *e);

#endif
