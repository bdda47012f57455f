/* pool — the batch evaluator: a fixed set of worker threads evaluates a batch
 * of designs, each result stored at its design's index, so the outcome does
 * not depend on the number of threads or on scheduling.  This is the one
 * batch interface; a cluster backend (opt/mpi_pool.h) plugs in here. */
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

/* The same on this process's threads only, bypassing any backend (what a
 * backend calls for the share it evaluates itself). */
void opt_pool_evaluate_local(opt_pool_t *p, const opt_problem_t *prob, int n, const double *x,
                             double *f, double *g, int *status, atomic_int *cancel);

/* A batch backend: opt_pool_evaluate hands it every batch first; it returns
 * 1 when it evaluated the batch (same contract as opt_pool_evaluate: results
 * at each design's index), 0 to leave it to the local threads (a problem it
 * does not serve).  fn NULL removes the backend. */
typedef int (*opt_pool_backend_fn)(void *ctx, opt_pool_t *p, const opt_problem_t *prob, int n,
                                   const double *x, double *f, double *g, int *status,
                                   atomic_int *cancel);
void opt_pool_set_backend(opt_pool_t *p, opt_pool_backend_fn fn, void *ctx);

#endif
