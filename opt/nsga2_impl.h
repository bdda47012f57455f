/* nsga2_impl — the solver's state, shared by the parts of nsga2: nsga2.c
 * (the generation loop, evaluation, survival), nsga2_vary.c (selection,
 * crossover, mutation), nsga2_progress.c (progress record, stop rules) and
 * checkpoint.c (save and load); private to opt/. */
#ifndef OPT_NSGA2_IMPL_H
#define OPT_NSGA2_IMPL_H

#include "archive.h"
#include "nsga2.h"
#include "pareto.h"
#include "rng.h"

struct nsga2 {
    opt_problem_t p;
    nsga2_options_t o;
    opt_pool_t *pool;
    opt_memo_t *memo;     /* discrete problems */
    int N, nv, m, nc, gw; /* gw: width of a g row (>= 1) */
    /* population: the first N the parents, the next N the offspring */
    double *x, *f, *g, *cv;
    int *st, *rank;
    double *crowd;
    /* preallocated scratch: survival (N), evaluation (N), sorting (2N) */
    double *sx, *sf, *sg, *scv;
    int *sst, *sel, *order, *src, *ms;
    unsigned char *taken;
    double *mx, *mf, *mg;
    /* the rows of a batch so far (children, new designs), by hash: their
     * repeats found in O(1) (nsga2_rows_*); -1 an empty slot */
    int *rowset;
    size_t rowmask;
    pareto_ws_t *ws;
    /* archive: feasible non-dominated designs found */
    opt_archive_t *archive;
    double *hvbuf;
    int hvcap;
    /* run state */
    int gen; /* completed generations; -1 before the initial population */
    long evaluations, unique;
    double *hv; /* normalized hypervolume per generation (when computed) */
    int hv_gen; /* generation whose hypervolume prog.hv holds, -2: none */
    int have_ref;
    int outside; /* archive members beyond the box (front_stats): only a user's box has them */
    int box_gen; /* the generation the box was fixed or last widened (the stall window's start) */
    int box_free[OPT_MAX_OBJ]; /* per objective: NSGA2_BOX_REF_FREE | NSGA2_BOX_IDEAL_FREE */
    double ref[OPT_MAX_OBJ], ideal[OPT_MAX_OBJ]; /* normalization box of the progress HV */
    double t0, elapsed_before;
    nsga2_timing_t timing;
    opt_progress_t prog;
    nsga2_stop_t stop;
    err_t err; /* why, when stop is NSGA2_FAILED */
};

/* The ends of the progress box widen_box may move: those neither the options
 * nor the named designs fixed (checkpointed as box_free). */
enum { NSGA2_BOX_REF_FREE = 1, NSGA2_BOX_IDEAL_FREE = 2 };

/* Total constraint violation (INFINITY for a failed design). */
double nsga2_violation(const nsga2_t *s, const double *g, int status);
/* Refresh the progress record after a load; returns the stop reason
 * (NSGA2_FAILED with s->err set when out of memory). */
nsga2_stop_t nsga2_resumed(nsga2_t *s, double elapsed_before);
double nsga2_now(void);

/* A batch's rows without a scan of the batch for each (an O(N^2) memcmp
 * took 82 % of a population of 30 000's CPU: found by review): clear, then
 * find x among the rows added (its row, or -1), add row k of rows. */
void nsga2_rows_clear(nsga2_t *s);
int nsga2_rows_find(const nsga2_t *s, const double *rows, const double *x);
void nsga2_rows_add(nsga2_t *s, const double *rows, int k);

/* nsga2_vary.c: a random design of the space; a design pulled into it; the
 * N offspring of the ranked parents into child (N x nvar). */
void nsga2_random_design(const nsga2_t *s, opt_rng_t *r, double *x);
void nsga2_clamp(const nsga2_t *s, double *x);
void nsga2_make_offspring(nsga2_t *s, double *child);

/* nsga2_progress.c: the progress record of the generation just completed
 * (and the callback): SO_OK, or SO_ERR_RUN (out of memory) with s->err set;
 * the stop rule that holds now, NSGA2_RUNNING if none. */
int nsga2_update_progress(nsga2_t *s);
nsga2_stop_t nsga2_check_stop(const nsga2_t *s);

#endif
