/* nsga2 — a controlled elitist NSGA-II in the manner of MATLAB's gamultiobj:
 * fast non-dominated sorting, crowding distance, Deb's constraint-domination,
 * binary tournament, elitist survival with an optional Pareto fraction.
 * Discrete variables: scattered crossover and level mutation (random level or
 * one step); continuous ones: SBX and polynomial mutation.  Each offspring of
 * each generation draws from its own random stream (seed, generation, index),
 * evaluation goes through the thread pool by index, and discrete designs are
 * memoized, so the same seed gives the same run for any number of threads and
 * a run resumed from a checkpoint continues bit-identically. */
#ifndef OPT_NSGA2_H
#define OPT_NSGA2_H

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "err.h"
#include "memo.h"
#include "opt_limits.h"
#include "pool.h"
#include "problem.h"

typedef struct {
    int generation;
    long evaluations; /* requested, memo hits included */
    long unique;      /* actually evaluated */
    int front_size;   /* feasible non-dominated designs found */
    double hv;        /* normalized hypervolume of that front, in [0, 1] (see hv_ref) */
    double best[OPT_MAX_OBJ];
    double elapsed, eta; /* s */
} opt_progress_t;

typedef enum {
    NSGA2_RUNNING = 0,
    NSGA2_GENERATIONS,
    NSGA2_EVALUATIONS,
    NSGA2_TIME,
    NSGA2_STALL,
    NSGA2_CANCELLED,
    NSGA2_FAILED
} nsga2_stop_t;

/* The one population limit: opt_limits.h says why. */
#define NSGA2_MAX_POPULATION OPT_MAX_POPULATION

/* Time spent in each part of the run (s, monotonic clock). */
typedef struct {
    double eval, sort, archive, hv;
} nsga2_timing_t;

typedef struct {
    int population, generations;
    uint64_t seed;
    int threads;
    double pareto_fraction;    /* (0, 1]: share of the population kept on front 1 */
    double crossover_fraction; /* probability an offspring is made by crossover */
    double mutation_rate;      /* per variable; 0 = 1 / nvar */
    double eta_c, eta_m;       /* SBX and polynomial-mutation indices (continuous): 20, 20 */
    long max_evaluations;      /* unique evaluations, 0 = none */
    double max_time;           /* s, 0 = none */
    int stall_generations;     /* 0 = no stall test; the window starts where the
                                * progress box was fixed or last widened (below); none
                                * while a front member lies beyond a box the options fix */
    double hv_tolerance;       /* relative rise of the progress HV over the stall window */
    /* Progress hypervolume: the front's, clipped to the box [ideal, ref] and
     * divided by the box's volume, so it lies in [0, 1] and never falls within one box.
     * Each objective's reference: hv_ref when have_hv_ref; else the worst
     * value among the feasible ones of the first hv_ref_designs initial
     * designs (named designs), plus hv_ref_margin of its magnitude; else (or
     * when none is feasible) the first generation's feasible worst plus
     * hv_ref_margin of its range (or magnitude).  Ideal: hv_ideal when
     * have_hv_ideal, else the first generation's best minus (ref - best).
     * Fixed at the first generation with a feasible design; an end the
     * options leave free is widened by the same rules, from the front, when
     * a front member lies beyond it (the HV then compares only within the
     * new box); checkpointed. */
    int have_hv_ref;
    double hv_ref[OPT_MAX_OBJ];
    int hv_ref_designs;
    double hv_ref_margin; /* 0.1 */
    int have_hv_ideal;
    double hv_ideal[OPT_MAX_OBJ];
    int n_initial;          /* designs to seed the first population with */
    const double *initial;  /* n_initial x nvar */
    const opt_memo_t *warm; /* evaluations already made in this run (seeding): reused */
    atomic_int *cancel;     /* set to stop (checked between designs) */
    opt_pool_t *pool;       /* evaluate through this pool (not owned: e.g. one with an
                               MPI backend); NULL: a pool of `threads` of its own */
    void (*progress)(const opt_progress_t *p, void *arg);
    void *progress_arg;
} nsga2_options_t;

void nsga2_default_options(nsga2_options_t *o);

typedef struct nsga2 nsga2_t;

/* SO_OK, or SO_ERR_INPUT (sizes, population outside 4..NSGA2_MAX_POPULATION)
 * / SO_ERR_RUN (out of memory, threads) with a message in e (may be NULL). */
int nsga2_create(const opt_problem_t *p, const nsga2_options_t *o, nsga2_t **out, err_t *e);
void nsga2_free(nsga2_t *s);

/* One generation (the first call evaluates the initial population).
 * Returns the stop reason, NSGA2_RUNNING while it should go on; after
 * NSGA2_FAILED (out of memory: an evaluation, the memo, the archive, the
 * sort) the state is not a complete generation and nsga2_error says why. */
nsga2_stop_t nsga2_step(nsga2_t *s);
/* Step until a stop reason. */
nsga2_stop_t nsga2_run(nsga2_t *s);
/* SO_OK unless the run failed; then its code, with the reason in e (may be
 * NULL). */
int nsga2_error(const nsga2_t *s, err_t *e);

const char *nsga2_stop_name(nsga2_stop_t r);
int nsga2_generation(const nsga2_t *s);
/* The progress record; its hypervolume is computed here when the run did not
 * need it (no progress callback, no stall rule): out of memory there, the run
 * is marked failed (nsga2_error). */
const opt_progress_t *nsga2_progress(nsga2_t *s);
const nsga2_timing_t *nsga2_timing(const nsga2_t *s);
/* The progress HV's box: reference and ideal points (0 before the first
 * generation with a feasible design) and the generation it was fixed or last
 * widened at (-1: none yet); returns whether there is one. */
int nsga2_hv_box(const nsga2_t *s, double *ref, double *ideal, int *generation);

/* The feasible non-dominated designs found so far (archive): n, x, f, g;
 * valid until the next step.  Never allocates: create, load and every step
 * that did not fail leave the archive filtered. */
int nsga2_front(nsga2_t *s, const double **x, const double **f, const double **g);
/* Current population. */
int nsga2_population(const nsga2_t *s, const double **x, const double **f, const double **g,
                     const int **status);
/* Every design evaluated (discrete problems; NULL otherwise). */
const opt_memo_t *nsga2_memo(const nsga2_t *s);

#endif
