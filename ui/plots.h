/* plots — the program's plots of a design, built on the plot rasterizer
 * from the model's results, without ncurses: the TUI's Plots, Optimize and
 * Pareto screens blit them, `shockopt plot` prints them.  One builder per
 * kind, so both show the same thing. */
#ifndef SHOCKOPT_PLOTS_H
#define SHOCKOPT_PLOTS_H

#include <stdbool.h>

#include "case.h"
#include "evaluate.h"
#include "plot.h"
#include "robust.h"
#include "vibration.h"

/* What a plot may show; NULL pointers and false flags leave a part out. */
typedef struct {
    const case_t *c;
    const design_t *d;
    const eval_qs_t *qs; /* quasi-static verdict of d (out-of-band marks, s-N point) */
    const design_t *ref; /* reference design and its name (force plot) */
    const char *ref_name;
    /* PSD: the design's levels (stale: from an earlier design, being
     * recomputed) and the target */
    const psd_levels_t *levels, *target;
    bool psd_stale, psd_failed;
    const robust_result_t *robust; /* P5-P95 envelope of the band forces */
    bool grid;
} plots_input_t;

/* Force-velocity curve of d on n velocities over [-vmax, vmax]; returns the
 * points solved (failed ones left out). */
int plots_force_curve(const case_t *c, const design_t *d, double vmax, double *v, double *f, int n);
/* The velocity half-range of the force plot: 2 m/s or the fastest band point. */
double plots_force_vmax(const case_t *c);

void plots_force(plot_t *p, const plots_input_t *in);
void plots_psd(plot_t *p, const plots_input_t *in);
void plots_stress(plot_t *p, const plots_input_t *in);
void plots_sn(plot_t *p, const plots_input_t *in);

/* A front of n points with m objectives (row-major f), projected on
 * objectives (i0, i1); with m == 3 the third one splits the points into
 * "low" and "high" (below / above its mean).  sel >= 0 marks that point. */
void plots_front(plot_t *p, int m, int n, const double *f, int i0, int i1, int sel, bool grid);
/* Objective names for axis labels: eps_DF, eps_PSD, eps_S (m = 3) or
 * eps_DF, eps_S (m = 2). */
const char *plots_objective_name(int m, int i);
/* The same; yield: the first objective is 1 - yield (optimizer.yield_objective,
 * column yield_loss) and is labelled "1-yield". */
const char *plots_objective_label(int m, int i, bool yield);
/* plots_front with the first objective labelled as plots_objective_label. */
void plots_front_of(plot_t *p, int m, int n, const double *f, int i0, int i1, int sel, bool grid,
                    bool yield);

#endif
