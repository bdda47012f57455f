/* refine_long — refine's long-record runs (refine.h): each candidate
 * simulated at excitation.long_record_s, its record kept for the front's
 * paired comparisons; on this process's threads, or, on rank 0 of several
 * (damper_problem_t.mpi), across the MPI ranks as problem DP_LONG_MPI_ID,
 * each run's record carried back with its numbers (problem.h's side result),
 * so that the files are the same as a threaded run's.  The serving ranks'
 * side is dp_long_serve. */
#ifndef SHOCKOPT_REFINE_LONG_H
#define SHOCKOPT_REFINE_LONG_H

#include <pthread.h>
#include <stdatomic.h>

#include "damper_problem.h"
#include "pool.h"
#include "refine.h"

/* The long-record problem's id among the problems the ranks serve
 * (opt_mpi_attach_also; 0 is the run's own problem).  Every rank makes it
 * from its own case at excitation.long_record_s: a caller of dp_long_open
 * (dp_refine_progress, dp_refine_rows) must pass the run's damper problem,
 * not one of another case, or the ranks would run another record. */
#define DP_LONG_MPI_ID 1

/* The long-record runs: the case at the long record, its vibration_t (kept
 * by the result for the front's paired comparisons), the pool. */
typedef struct {
    const damper_problem_t *dp;
    int id; /* its problem id across the ranks (DP_LONG_MPI_ID, or a race's rung's) */
    case_t *c;
    vibration_t *vib;
    dp_records_t *records; /* each run's record is kept */
    opt_pool_t *pool;
    dp_refine_progress_fn progress;
    void *arg;
    atomic_int done;
    int total;
    /* a serving rank opens the long record at its first run (dp_long_serve) */
    pthread_mutex_t open_lock;
    int lazy, opened, open_rc;
} dp_long_t;

/* Open the long record for dp (its case, vibration_t, a pool of threads,
 * across the ranks when dp->mpi).  On failure what was made stays in l for
 * dp_long_discard. */
int dp_long_open(const damper_problem_t *dp, int threads, dp_refine_progress_fn progress, void *arg,
                 dp_long_t *l, err_t *e);
/* The same at another record (a race's rung between, dp_race.c) served as
 * problem id on the ranks (< OPT_MPI_MAX_PROBLEMS; every rank makes it from
 * its own case at that record: dp_long_serve_create_at), or, id -1, on this
 * process's threads only. */
int dp_long_open_at(const damper_problem_t *dp, double record_s, int id, int threads,
                    dp_refine_progress_fn progress, void *arg, dp_long_t *l, err_t *e);
/* Designs x[n] at l's record: f[3 n] (eps, its SE, the mount's peak
 * travel; unset for a failed design), status[n] (a cancel, out of memory:
 * there), each run's record kept in l->records; across the ranks when l's
 * problem is theirs.  SO_OK, or SO_ERR_INPUT: the problem id out of range. */
int dp_long_run(dp_long_t *l, int n, const double *x, double *f, int *status, atomic_int *cancel,
                err_t *e);
/* r's candidates from `from` to r->n - 1 at the long record. */
int dp_long_batch(dp_long_t *l, dp_refined_t *r, int from, atomic_int *cancel, err_t *e);
/* The long run's vibration_t and records go to r; the rest is freed. */
void dp_long_close(dp_long_t *l, dp_refined_t *r);
/* Everything of l freed (no result to give it to). */
void dp_long_discard(dp_long_t *l);

/* A serving rank's side: the long-record problem (*prob, for
 * opt_mpi_serve_all's probs[DP_LONG_MPI_ID]) of dp's case, whose long
 * record is made at its first run (most runs never refine across ranks).
 * SO_OK or SO_ERR_RUN (out of memory). */
typedef struct dp_long_serve dp_long_serve_t;
int dp_long_serve_create(const damper_problem_t *dp, dp_long_serve_t **out, opt_problem_t *prob,
                         err_t *e);
/* The same at another record (a race's rung between: dp_long_open_at). */
int dp_long_serve_create_at(const damper_problem_t *dp, double record_s, dp_long_serve_t **out,
                            opt_problem_t *prob, err_t *e);
void dp_long_serve_free(dp_long_serve_t *s);

#endif
