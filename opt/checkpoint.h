/* checkpoint — the whole NSGA-II state in libconfig syntax: the last complete
 * generation (population, archive, memo, counters, the progress HV's box), and
 * what identifies the run (problem sizes, levels, bounds, population, seed).
 * Load it into a solver created with the same problem and options to resume
 * bit-identically; every value read is validated, and a checkpoint of another
 * problem, population or seed is refused with a message naming the mismatch. */
#ifndef OPT_CHECKPOINT_H
#define OPT_CHECKPOINT_H

#include <stdio.h>

#include "err.h"
#include "nsga2.h"

/* SO_OK, or SO_ERR_RUN (write error). */
int nsga2_save(const nsga2_t *s, FILE *f, err_t *e);
/* SO_OK, or SO_ERR_INPUT (unreadable, malformed, another run) with e set. */
int nsga2_load(nsga2_t *s, const char *path, err_t *e);

#endif
