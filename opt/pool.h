/* pool — the batch evaluator: a fixed set of worker threads evaluates a batch
 * of designs, each result stored at its design's index, so the outcome does
 * not depend on the number of threads or on scheduling.  This is the one
 * batch interface; a cluster backend would plug in here. */
#ifndef OPT_POOL_H
#define OPT_POOL_H

#include <stdatomic.h>

#include "err.h"
#include "problem.h"

#define OPT_CANCELLED (-999) /* status of a design skipped because of a cancel */

typedef struct opt_pool opt_pool_t;

/* threads <= 0: one per online core.  Workers block SIGINT, SIGTERM, SIGWINCH.
 * With one thread the caller evaluates (no worker: no hand-off per batch).
 * SO_OK, or SO_ERR_RUN (out of memory, no thread could start) with e set. */
int opt_pool_create(int threads, opt_pool_t **out, err_t *e);
void opt_pool_free(opt_pool_t *p);
int opt_pool_threads(const opt_pool_t *p);

/* Evaluate designs x[i * nvar] for i < n into f[i * nobj], g[i * ncon],
 * status[i] (the callback's return value).  Checks *cancel (may be NULL)
 * between designs: designs not started get status OPT_CANCELLED. */
void opt_pool_evaluate(opt_pool_t *p, const opt_problem_t *prob, int n, const double *x, double *f,
                       double *g, int *status, atomic_int *cancel);

#endif
