/* problem — what opt/ optimizes: variables, objectives, constraints and an
 * evaluation callback.  opt/ knows nothing else about the problem (a damper,
 * a test function): it minimizes every objective; a constraint g <= 0 is
 * satisfied. */
#ifndef OPT_PROBLEM_H
#define OPT_PROBLEM_H

#define OPT_MAX_VARS 64
#define OPT_MAX_OBJ  4
#define OPT_MAX_CON  8

#include <stdatomic.h>
#include <stdint.h>

/* Evaluate one design x (discrete variables hold 0-based level indices as
 * integral doubles).  Fill f[nobj] and g[ncon]; return 0, or non-zero when
 * the evaluation failed (the design is then infeasible, never selected over
 * a design that evaluated), or OPT_EVAL_NOMEM when it could not be carried
 * out for want of memory: that is no verdict on the design, so the run stops
 * with an error instead of going on with a different population.  worker is
 * the index of the calling thread (0..threads-1), for per-thread resources.
 * Called concurrently: it must be thread-safe. */
typedef int (*opt_eval_fn)(void *ctx, int worker, const double *x, double *f, double *g);

/* The cheap part of an evaluation, optional: 1 when it decided the design
 * (f, g and *st filled as eval would fill them: the same numbers), 0 when
 * the design needs eval (its expensive part).  A batch backend that sends
 * designs elsewhere (opt/mpi_pool) screens the batch where it is and sends
 * only what is left: a design decided cheaply is not worth a message. */
typedef int (*opt_screen_fn)(void *ctx, int worker, const double *x, double *f, double *g, int *st);

#define OPT_EVAL_NOMEM (-998) /* never stored in a memo or a checkpoint */

/* A design's side result, optional (both or neither): what an evaluation
 * keeps beside f and g (the damper's long-record run keeps the run's
 * per-segment record for later pairings), carried back when the design was
 * evaluated on another rank (opt/mpi_pool.h).  aux_get, where the design was
 * evaluated, after eval: the number of doubles of design x's side result (0:
 * none, < 0: out of memory), written to aux when that is at most cap (that
 * call hands it over: the problem may let it go).
 * aux_put, where the batch came from: design x's n doubles (n 0: none),
 * called for every design evaluated elsewhere once its f and g are in;
 * non-zero: it could not be kept (out of memory). */
typedef int (*opt_aux_get_fn)(void *ctx, const double *x, double *aux, int cap);
typedef int (*opt_aux_put_fn)(void *ctx, const double *x, const double *aux, int n);

/* A problem made from another one (a weighting of its objectives) may
 * evaluate its batches itself, handing the other problem's evaluations to
 * the same pool (opt/pool.h: so they go where that problem's go, across the
 * MPI ranks): opt_pool_evaluate then calls batch for the whole batch, with
 * opt_pool_evaluate's contract, instead of eval for each design. */
struct opt_pool;
typedef void (*opt_batch_fn)(void *ctx, struct opt_pool *pool, int n, const double *x, double *f,
                             double *g, int *status, atomic_int *cancel);

typedef struct {
    int nvar, nobj, ncon;
    int levels[OPT_MAX_VARS];   /* > 0: discrete with that many levels; 0: continuous */
    double lower[OPT_MAX_VARS]; /* bounds of continuous variables */
    double upper[OPT_MAX_VARS];
    opt_eval_fn eval;
    opt_screen_fn screen;   /* NULL: none (every design is eval's) */
    opt_aux_get_fn aux_get; /* NULL: no side result */
    opt_aux_put_fn aux_put;
    opt_batch_fn batch; /* NULL: eval, design by design */
    /* Optional: make the problem ready to evaluate (a long set-up its first
     * evaluation would do otherwise); where it is served on other MPI ranks,
     * rank 0 has them do it while it does its own (opt_mpi_prepare). */
    void (*prepare)(void *ctx);
    void *ctx;
    /* Which variables each objective and constraint depends on: bit v for
     * variable v.  0 (what a zeroed problem has) is undeclared: every
     * variable.  A problem whose objectives split into ones that depend on a
     * subset of the variables only and ones that need them all can be
     * searched as an outer loop over that subset (opt/race.h). */
    uint64_t obj_vars[OPT_MAX_OBJ];
    uint64_t con_vars[OPT_MAX_CON];
} opt_problem_t;

/* 1 when every variable is discrete. */
int opt_problem_discrete(const opt_problem_t *p);

/* Number of designs of an all-discrete problem (as a double: it may be large). */
double opt_problem_space_size(const opt_problem_t *p);

/* The variables objective j (constraint j) depends on: the declared mask, or
 * every variable when undeclared. */
uint64_t opt_problem_obj_vars(const opt_problem_t *p, int j);
uint64_t opt_problem_con_vars(const opt_problem_t *p, int j);

/* The separable split with objective `raced` the only one that needs the
 * inner variables: *outer gets the variables every other objective depends
 * on.  1 when that is a proper, non-empty subset of the variables (the
 * others then enter objective `raced` and the constraints that declare
 * them only), else 0. */
int opt_problem_separable(const opt_problem_t *p, int raced, uint64_t *outer);

#endif
