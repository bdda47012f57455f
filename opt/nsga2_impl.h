/* nsga2_impl — the solver's state, shared by nsga2.c (the algorithm) and
 * checkpoint.c (save and load); private to opt/. */
#ifndef OPT_NSGA2_IMPL_H
#define OPT_NSGA2_IMPL_H

#include "archive.h"
#include "nsga2.h"
#include "pareto.h"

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
    double ref[OPT_MAX_OBJ], ideal[OPT_MAX_OBJ]; /* normalization box of the progress HV */
    double t0, elapsed_before;
    nsga2_timing_t timing;
    opt_progress_t prog;
    nsga2_stop_t stop;
};

/* Total constraint violation (INFINITY for a failed design). */
double nsga2_violation(const nsga2_t *s, const double *g, int status);
/* Refresh the progress record after a load; returns the stop reason. */
nsga2_stop_t nsga2_resumed(nsga2_t *s, double elapsed_before);
double nsga2_now(void);

#endif
