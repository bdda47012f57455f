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

#include "memo.h"
#include "pool.h"
#include "problem.h"

typedef struct {
    int generation;
    long evaluations; /* requested, memo hits included */
    long unique;      /* actually evaluated */
    int front_size;   /* feasible non-dominated designs found */
    double hv;        /* hypervolume of that front w.r.t. the reference */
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

/* Non-dominated sorting keeps a 2N x 2N dominance table: N is bounded. */
#define NSGA2_MAX_POPULATION 5000

typedef struct {
    int population, generations;
    uint64_t seed;
    int threads;
    double pareto_fraction;    /* (0, 1]: share of the population kept on front 1 */
    double crossover_fraction; /* probability an offspring is made by crossover */
    double mutation_rate;      /* per variable; 0 = 1 / nvar */
    double eta_c, eta_m;       /* SBX and polynomial-mutation indices (continuous) */
    long max_evaluations;      /* unique evaluations, 0 = none */
    double max_time;           /* s, 0 = none */
    int stall_generations;     /* 0 = no stall test */
    double hv_tolerance;
    int have_hv_ref;
    double hv_ref[OPT_MAX_OBJ]; /* reference point; else 1.1 x the first front's nadir */
    int n_initial;              /* designs to seed the first population with */
    const double *initial;      /* n_initial x nvar */
    const opt_memo_t *warm;     /* evaluations already made in this run (seeding): reused */
    atomic_int *cancel;         /* set to stop (checked between designs) */
    void (*progress)(const opt_progress_t *p, void *arg);
    void *progress_arg;
} nsga2_options_t;

void nsga2_default_options(nsga2_options_t *o);

typedef struct nsga2 nsga2_t;

int nsga2_create(const opt_problem_t *p, const nsga2_options_t *o, nsga2_t **out);
void nsga2_free(nsga2_t *s);

/* One generation (the first call evaluates the initial population).
 * Returns the stop reason, NSGA2_RUNNING while it should go on. */
nsga2_stop_t nsga2_step(nsga2_t *s);
/* Step until a stop reason. */
nsga2_stop_t nsga2_run(nsga2_t *s);

const char *nsga2_stop_name(nsga2_stop_t r);
int nsga2_generation(const nsga2_t *s);
const opt_progress_t *nsga2_progress(const nsga2_t *s);

/* The feasible non-dominated designs found so far (archive): n, x, f, g. */
int nsga2_front(const nsga2_t *s, const double **x, const double **f, const double **g);
/* Current population. */
int nsga2_population(const nsga2_t *s, const double **x, const double **f, const double **g,
                     const int **status);
/* Every design evaluated (discrete problems; NULL otherwise). */
const opt_memo_t *nsga2_memo(const nsga2_t *s);

/* Checkpoint: the whole state in libconfig syntax; load it into a solver
 * created with the same problem and options to resume. */
int nsga2_save(const nsga2_t *s, FILE *f);
int nsga2_load(nsga2_t *s, const char *path, char *err, size_t errlen);

#endif
