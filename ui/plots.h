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

/* A legend name as built, before plot_series shortens it to PLOT_NAME_LEN
 * in the middle: a design's label (the CLI's are up to 255 bytes: --values'
 * "values ...") with the words around it, whole, so that its end is kept. */
#define PLOTS_NAME_BUF (256 + PLOT_NAME_LEN)

/* Designs drawn over the design (`plot --design A --design B`). */
#define PLOTS_MAX_OVERLAY 4

/* What a plot may show; NULL pointers and false flags leave a part out. */
typedef struct {
    const case_t *c;
    const design_t *d;
    const char *d_name;  /* the design's name in the legend ("design NAME"); NULL: "design" */
    const eval_qs_t *qs; /* quasi-static verdict of d (out-of-band marks, s-N point) */
    /* the reference design and its name: on every plot, with its own glyph
     * (o); on the PSD plot its levels when there are some */
    const design_t *ref;
    const char *ref_name;
    const psd_levels_t *ref_levels;
    /* further designs over the design, each its own series with its own glyph
     * (plots_overlay_glyph) as well as colour, named in the legend; on the
     * PSD plot those with levels */
    int n_overlay;
    const design_t *overlay[PLOTS_MAX_OVERLAY];
    const char *overlay_name[PLOTS_MAX_OVERLAY];
    const psd_levels_t *overlay_levels[PLOTS_MAX_OVERLAY];
    /* PSD: the design's levels (stale: from an earlier design, being
     * recomputed) and the target */
    const psd_levels_t *levels, *target;
    bool psd_stale, psd_failed;
    const robust_result_t *robust; /* P5-P95 envelope of the band forces */
    /* the difference view: the force plot as F - F_ref of every curve and
     * the band, the PSD plot as L - L_ref of every spectrum and the target */
    bool difference;
    bool zoom; /* force plot: the band velocities (plots_band_vmax) */
    bool grid;
} plots_input_t;

/* Force-velocity curve of d on n velocities over [-vmax, vmax]; returns the
 * points solved (failed ones left out). */
int plots_force_curve(const case_t *c, const design_t *d, double vmax, double *v, double *f, int n);
/* The velocity half-range of the force plot: 2 m/s or the fastest band point. */
double plots_force_vmax(const case_t *c);
/* The zoomed force plot's: PLOTS_ZOOM_MARGIN x the fastest band velocity
 * (the whole range when the case has no band). */
#define PLOTS_ZOOM_MARGIN 1.1
double plots_band_vmax(const case_t *c);
/* The stress plot's: the force plot's or the fastest stress velocity of
 * eq. 14 (2.5 m/s in the paper's case), whichever is higher. */
double plots_stress_vmax(const case_t *c);
/* The glyph of overlay i, and its plot series on every plot (after the
 * plot's own series). */
char plots_overlay_glyph(int i);
int plots_overlay_series(int i);

/* The force plot; with in->difference (and a reference) the difference view:
 * each design's F - F_ref and the band's min, nominal and max less the
 * reference's force at its velocities, the reference the zero line — the
 * 5-26 N differences a +-2500 N axis hides. */
void plots_force(plot_t *p, const plots_input_t *in);
/* The PSD plot; with in->difference and the reference's levels the
 * difference view: each spectrum and the target less the reference's, in
 * dB, the reference the zero line. */
void plots_psd(plot_t *p, const plots_input_t *in);
void plots_stress(plot_t *p, const plots_input_t *in);
void plots_sn(plot_t *p, const plots_input_t *in);

/* A front of n points with m objectives (row-major f), projected on
 * objectives (i0, i1); with m == 3 the third one splits the points into
 * "low" and "high" (below / above its mean).  sel >= 0 marks that point. */
void plots_front(plot_t *p, int m, int n, const double *f, int i0, int i1, int sel, bool grid);
/* On a front plotted by plots_front_of: a marked point (a named design of
 * the case, a pinned one) as series id (3..PLOT_MAX_SERIES-1) with its legend
 * name and glyph; call before plot_render. */
void plots_front_mark(plot_t *p, int m, const double *f, int i0, int i1, int id, const char *name,
                      char glyph);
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
