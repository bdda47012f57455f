/* Design screen (F2, D): the six variables, the verdict (eps_PSD named
 * with its record; r: at the case's long record), the force table against
 * the bands (with each force's difference to the case's reference design),
 * the robust yield (y).  At 80 columns the compact layout; a wide terminal
 * (WIDE_COLS) shows each variable's levels, longer labels and the force
 * table's nominal and deviation columns (layout_of: drawing and the mouse
 * read it). */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "fatigue.h"
#include "screen.h"
#include "units.h"

typedef struct {
    screen_t base;     /* the variables */
    list_view_t force; /* the force table: no cursor, the paging keys and the wheel move its top */
} design_screen_t;

/* The layout: the variables from line VARS_Y (a click selects one), the
 * variables' levels (wide) from LEVELS_X, the verdict from column verdict_x, the reason of an
 * infeasible design on line WHY_Y, the force table from FORCE_Y (the wheel scrolls it), its two
 * directions from columns 1 and half (the other columns from each). */
enum { VARS_Y = 3, LEVELS_X = 48, WHY_Y = 10, FORCE_Y = 11, WIDE_COLS = 120 };

typedef struct {
    bool wide;     /* COLS >= WIDE_COLS */
    int verdict_x; /* 47 at 80 columns: room for "eps_PSD = 0.1206 ± 0.0157 (32 s)" */
    int half;      /* the compression table's column */
} design_layout_t;

static design_layout_t layout_of(void)
{
    bool wide = COLS >= WIDE_COLS;
    int vx = COLS - 72 < 48 ? 48 : COLS - 72 > 100 ? 100 : COLS - 72;
    return (design_layout_t){wide, wide ? vx : 47, wide ? COLS / 2 : 40};
}

static const char *const var_label[CASE_NVARS] = {
    "x1 compression disc thickness", "x2 compression disc count", "x3 rebound disc thickness",
    "x4 rebound disc count",         "x5 top-mount force factor", "x6 top-mount displacement"};

static void var_value(const app_t *a, int v, char *buf, size_t n)
{
    double val = a->c->levels[v].value[a->level[v] - 1];
    if (v == VAR_HC || v == VAR_HR)
        snprintf(buf, n, "%.3g mm", val / MM);
    else if (v == VAR_NC || v == VAR_NR)
        snprintf(buf, n, "%d discs", (int)lround(val));
    else
        snprintf(buf, n, "%.3g", val);
}

/* The worst band point: the largest excess over its limit normalized by the
 * band's width, as the constraint counts it (objectives_band_violation).
 * Returns 0 when every point is inside. */
static int worst_band_point(const app_t *a, int *dir, int *row)
{
    double worst = 0.0;
    int found = 0;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < a->c->band[k].n && i < a->qs.n_band[k]; i++) {
            const band_row_t *b = &a->c->band[k].row[i];
            double f = a->qs.band_force[k][i], beta = fabs(b->fmax - b->fmin);
            double ex = f > b->fmax ? f - b->fmax : f < b->fmin ? b->fmin - f : 0.0;
            if (!(ex > 0.0) || a->qs.in_band[k][i])
                continue;
            ex /= beta > 0.0 ? beta : 1.0;
            if (ex > worst) {
                worst = ex;
                *dir = k;
                *row = i;
                found = 1;
            }
        }
    return found;
}

/* Why the design is infeasible (issue 12 "Say why"): the worst band point with
 * its margin over the limit, and the stress over its maximum.  Returns 0 when
 * no constraint fails. */
static int why_infeasible(const app_t *a, char *buf, size_t n)
{
    const eval_qs_t *q = &a->qs;
    size_t len = 0;
    buf[0] = 0;
    int k, i;
    if (a->c->constraints.force_in_band && worst_band_point(a, &k, &i)) {
        const band_row_t *b = &a->c->band[k].row[i];
        double f = q->band_force[k][i];
        bool high = f > b->fmax;
        double lim = high ? b->fmax : b->fmin;
        int w = snprintf(buf, n, "%s %.3g m/s: %.1f N %c %.1f N %s, %+.1f %%",
                         direction_name((direction_t)k), b->velocity, f, high ? '>' : '<', lim,
                         high ? "max" : "min", 100.0 * (f - lim) / lim);
        len = w > 0 ? (size_t)w : 0;
        if (q->n_out_of_band > 1 && len < n)
            len += (size_t)snprintf(buf + len, n - len, " (%d out)", q->n_out_of_band);
    }
    const char *sigma = a->ascii ? "sigma" : "\u03c3";
    if (q->stress_excess > 0.0 && len > 0 && len < n) /* short: the σ line has the figures */
        len += (size_t)snprintf(buf + len, n - len, "; %s %+.1f %% over max", sigma,
                                100.0 * q->stress_excess);
    else if (q->stress_excess > 0.0 && len < n)
        len += (size_t)snprintf(buf + len, n - len, "%s %s %.0f MPa > %.0f MPa max, %+.1f %%",
                                sigma, direction_name(q->critical_valve), q->critical_stress / MPA,
                                a->c->constraints.max_stress / MPA, 100.0 * q->stress_excess);
    /* the rig's limits, judged on its run (dp_verdict's rule) */
    const constraint_params_t *lim = &a->c->constraints;
    if (a->psd_current && a->psd.ok && dp_travel_excess(a->c, a->psd.mount_peak) > 0 && len < n)
        len += (size_t)snprintf(buf + len, n - len, "%smount travel %.3g mm > %.3g mm limit",
                                len ? "; " : "", a->psd.mount_peak / MM, lim->mount_travel / MM);
    if (a->psd_current && a->psd.ok && !dp_psd_within_limit(a->c, a->psd.eps) && len < n)
        len += (size_t)snprintf(buf + len, n - len, "%seps_PSD %.4g > %.4g limit", len ? "; " : "",
                                a->psd.eps, lim->max_psd_error);
    return len > 0;
}

/* The robust yield line (y): the result for the design on screen, or a
 * spinner while it runs; nothing before the first y. */
static void draw_robust(app_t *a, int y)
{
    const robust_result_t *r = &a->robust.r;
    if (jobs_robust_busy(a->jobs)) {
        app_print(y, 1, "yield %c computing (%d samples)", app_spinner(a), JOBS_ROBUST_SAMPLES);
        return;
    }
    if (!a->robust_have || !a->robust.ok)
        return;
    if (a->robust_for != a->psd_seq) {
        app_print(y, 1, "yield: stale (the design or case changed; y recomputes)");
        return;
    }
    const char *pm = a->ascii ? "+/-" : "\u00b1";
    int k = r->worst_dir, i = r->worst_row;
    if (r->p_out[k][i] > 0.0)
        app_print(y, 1, "yield %.0f %% %s %.1g %%, worst: %s %.3g m/s %.0f %% out",
                  100.0 * r->yield, pm, 100.0 * r->yield_se, direction_name((direction_t)k),
                  a->c->band[k].row[i].velocity, 100.0 * r->p_out[k][i]);
    else
        app_print(y, 1, "yield %.0f %% %s %.1g %%, no band point out in %ld samples",
                  100.0 * r->yield, pm, 100.0 * r->yield_se, r->samples);
}

static int force_rows(const app_t *a)
{
    return a->c->band[0].n > a->c->band[1].n ? a->c->band[0].n : a->c->band[1].n;
}

/* The force table's headings at their values' columns (see the rows): the
 * force, the band, wide: the nominal and the force's deviation from it;
 * the last column the force minus the reference design's there. */
static void force_heads(const app_t *a, const design_layout_t *l, int y)
{
    for (int k = 0; k < DIR_COUNT; k++) {
        int x0 = k ? l->half : 1, xr = x0 + 32;
        app_print(y, x0, "v [m/s]");
        app_print(y, x0 + 8, "%7s", k ? "compr." : "rebound");
        app_print(y, x0 + 17, "%6s %6s", "min N", "max N");
        if (l->wide) {
            app_print(y, x0 + 32, "%7s %7s", "nom. N", "F-nom %");
            xr += 17;
        }
        if (a->ref_ok)
            app_print(y, xr, "%s", a->ascii ? "d ref" : "Δ ref");
    }
}

/* Row i of direction k's table at line y. */
static void force_row(const app_t *a, const design_layout_t *l, int k, int i, int y)
{
    const band_row_t *b = &a->c->band[k].row[i];
    int x0 = k ? l->half : 1, xr = x0 + 31;
    app_print(y, x0, "%-6.3g", b->velocity);
    double f = a->qs_ok ? a->qs.band_force[k][i] : NAN;
    if (a->qs_ok) {
        bool in = a->qs.in_band[k][i];
        if (!in)
            attron(app_attr_bad(a));
        app_print(y, x0 + 8, "%7.1f%s", f, in ? " " : "!");
        if (!in)
            attroff(app_attr_bad(a));
    }
    app_print(y, x0 + 17, "%6.1f %6.1f", b->fmin, b->fmax);
    if (l->wide) {
        app_print(y, x0 + 32, "%7.1f", b->fnom);
        if (a->qs_ok && b->fnom > 0)
            app_print(y, x0 + 40, "%+7.1f", 100.0 * (f - b->fnom) / b->fnom);
        xr += 17;
    }
    if (a->qs_ok && a->ref_ok && i < a->ref_qs.n_band[k]) {
        double d = f - a->ref_qs.band_force[k][i];
        app_print(y, xr, fabs(d) < 999.95 ? "%+6.1f" : "%+6.0f", d);
    }
}

/* The force table from line y: each band point's model force against the
 * band, out-of-band cells marked, scrolling when it does not fit. */
static int draw_force_table(design_screen_t *ds, app_t *a, const design_layout_t *l, int y)
{
    force_heads(a, l, y++);
    list_view_frame_t f = list_view_draw(&ds->force, force_rows(a), y, LINES - 4 - y, 1);
    for (int r = 0; r < f.count; r++)
        for (int k = 0; k < DIR_COUNT; k++)
            if (ds->force.top + r < a->c->band[k].n)
                force_row(a, l, k, ds->force.top + r, f.y + r);
    return f.y + f.count;
}

/* The two stacks from line y, where there is room above the yield line:
 * each entry count x thickness @ diameter (the Stacks screen, K, edits them). */
static void draw_stacks(const app_t *a, int y)
{
    design_t d;
    if (case_design_from_levels(a->c, a->level, &d, NULL))
        return;
    for (int k = 0; k < DIR_COUNT && y < LINES - 4; k++, y++) {
        char line[512];
        case_stack_summary(a->c, &d, (direction_t)k, line, sizeof line);
        app_print(y, 1, "%-11s stack (K): %s mm", direction_name((direction_t)k), line);
    }
}

/* eps_PSD at (y, x), named with its record ("(2 s)"; wide "(2 s record)"):
 * the Pareto screen's refined front is from the long record. */
static void draw_psd(app_t *a, const design_layout_t *l, int y, int x)
{
    const char *pm = a->ascii ? "+/-" : "\u00b1", *rec = l->wide ? " record" : "";
    double t = a->c->excitation.record;
    if (a->psd_current && a->psd.ok && isfinite(a->psd.eps_se))
        app_print(y, x, "eps_PSD = %.4f %s %.4f (%g s%s)", a->psd.eps, pm, a->psd.eps_se, t, rec);
    else if (a->psd_current && a->psd.ok)
        app_print(y, x, "eps_PSD = %.5g (%g s%s)", a->psd.eps, t, rec);
    else if (a->psd_current)
        app_print(y, x, "eps_PSD failed (%g s%s)", t, rec);
    else
        app_print(y, x, "eps_PSD %c computing (%g s%s)", app_spinner(a), t, rec);
}

/* The line under it: eps_PSD at the case's long record (r runs it). */
static void draw_long(app_t *a, const design_layout_t *l, int y, int x)
{
    const excitation_params_t *ex = &a->c->excitation;
    const char *pm = a->ascii ? "+/-" : "\u00b1", *as = l->wide ? " (a refined front's)" : "";
    const long_job_t *r = &a->longrec;
    if (!(ex->long_record_s > ex->record))
        app_print(y, x, "  %s",
                  l->wide ? "no long record in the case (excitation.long_record_s)"
                          : "long record: none in the case");
    else if (jobs_long_busy(a->jobs))
        app_print(y, x, "  %g s record %c computing", ex->long_record_s, app_spinner(a));
    else if (!a->long_have)
        app_print(y, x, "  %g s record%s: r runs it", ex->long_record_s, as);
    else if (a->long_for != a->psd_seq)
        app_print(y, x, "  %g s record: stale (r again)", r->record_s);
    else if (!r->ok)
        app_print(y, x, "  %g s record: failed (m says why)", r->record_s);
    else if (isfinite(r->eps_se))
        app_print(y, x, "  %g s record: %.4f %s %.4f%s", r->record_s, r->eps, pm, r->eps_se, as);
    else
        app_print(y, x, "  %g s record: %.5g%s", r->record_s, r->eps, as);
}

/* The stress line at (y, x): the critical stress (highest velocity, most
 * stressed valve) against the limit. */
static void draw_stress(app_t *a, int y, int x)
{
    const eval_qs_t *q = &a->qs;
    double smax = a->c->constraints.max_stress;
    bool over = q->stress_excess > 0.0;
    if (over)
        attron(app_attr_bad(a));
    char sl[96];
    double pct = 100.0 * q->critical_stress / smax;
    /* a decimal where rounding would hide which side of the limit it is */
    int dec = fabs(pct - 100.0) < 0.5 && pct != 100.0 ? 1 : 0;
    int w = snprintf(sl, sizeof sl, "%s %.0f MPa = %.*f %% of %.0f", a->ascii ? "sigma" : "\u03c3",
                     q->critical_stress / MPA, dec, pct, smax / MPA);
    if (w > 0 && COLS - 1 - x >= w + 14) /* the critical valve, where it fits */
        snprintf(sl + w, sizeof sl - (size_t)w, " (%s)", direction_name(q->critical_valve));
    app_print(y, x, "%s", sl);
    if (over)
        attroff(app_attr_bad(a));
}

/* The verdict from (y, x): the objectives, the stress against its limit,
 * the life, feasibility and, on WHY_Y, why not. */
static void draw_verdict(app_t *a, const design_layout_t *l, int y, int x)
{
    if (!a->qs_ok) {
        attron(app_attr_bad(a));
        app_print(y, x, "evaluation failed");
        attroff(app_attr_bad(a));
        app_print(y + 1, x, "%.*s", COLS - 2 - x, a->qs_err);
        return;
    }
    const eval_qs_t *q = &a->qs;
    app_print(y++, x, "discs %d, thicknesses %d", a->d.discs[0] + a->d.discs[1],
              a->d.thickness[0] == a->d.thickness[1] ? 1 : 2);
    app_print(y++, x, "eps_DF  = %.5g", q->eps_df);
    app_print(y++, x, "eps_S   = %.5g", q->eps_s);
    draw_psd(a, l, y++, x);
    draw_long(a, l, y++, x);
    draw_stress(a, y++, x);
    if (isinf(q->life))
        app_print(y++, x, "life: endurance");
    else if (fatigue_static_failure(q->life))
        app_print(y++, x, "life < 1 cycle: static");
    else
        app_print(y++, x, "life %.3g cycles", q->life);
    /* eval's verdict (dp_verdict): a rig limit is judged on the rig run
     * alone, so with one set the design is not FEASIBLE before its run is
     * in, and a failed run is not feasible (found by review: FEASIBLE from
     * the quasi-static checks alone) */
    dp_rig_t rig = !a->psd_current ? DP_RIG_SKIPPED : a->psd.ok ? DP_RIG_RAN : DP_RIG_FAILED;
    dp_verdict_t v = dp_verdict(a->c, q->feasible, rig, a->psd.eps, a->psd.mount_peak);
    bool bad = v == DP_INFEASIBLE || v == DP_RIG_RUN_FAILED;
    if (bad)
        attron(app_attr_bad(a));
    app_print(y++, x, "%s",
              v == DP_FEASIBLE         ? "FEASIBLE"
              : v == DP_INFEASIBLE     ? "INFEASIBLE"
              : v == DP_RIG_RUN_FAILED ? "INFEASIBLE (eps_PSD failed)"
                                       : "not judged yet: the rig's limits wait for its run");
    if (bad)
        attroff(app_attr_bad(a));
    char why[256];
    if (why_infeasible(a, why, sizeof why)) {
        attron(app_attr_bad(a));
        app_print(WHY_Y, 1, "%s", why);
        attroff(app_attr_bad(a));
    }
}

/* Wide: variable v's levels after its value, the one chosen in brackets,
 * as many as fit before column end. */
static void draw_levels(const app_t *a, int v, int y, int x, int end)
{
    char buf[512];
    size_t at = 0;
    for (int i = 0; i < a->c->levels[v].n && at < sizeof buf - 40; i++) {
        double val = a->c->levels[v].value[i] / (v == VAR_HC || v == VAR_HR ? MM : 1.0);
        at += (size_t)snprintf(buf + at, sizeof buf - at, i + 1 == a->level[v] ? "[%g] " : "%g ",
                               val);
    }
    if ((int)at <= end - x)
        app_print(y, x, "%s", buf);
}

static void draw(screen_t *s, app_t *a)
{
    design_screen_t *ds = (design_screen_t *)s;
    design_layout_t l = layout_of();
    app_print(VARS_Y - 1, 1, "Design variables (eq. 15)     level  value%s",
              l.wide ? "     levels (mm, discs)" : "");
    s->list.y = VARS_Y; /* where a click selects a variable (all six always fit) */
    s->list.count = CASE_NVARS;
    for (int v = 0; v < CASE_NVARS; v++) {
        char val[32];
        var_value(a, v, val, sizeof val);
        if (v == s->list.sel)
            attron(A_REVERSE);
        app_print(VARS_Y + v, 1, "%-29s %2d/%-2d  %-9s", var_label[v], a->level[v],
                  a->c->levels[v].n, val);
        if (v == s->list.sel)
            attroff(A_REVERSE);
        if (l.wide)
            draw_levels(a, v, VARS_Y + v, LEVELS_X, l.verdict_x - 2);
    }
    int level[CASE_NVARS];
    const char *ref;
    if (a->ref_ok && app_compared(a, level, &ref)) /* what Δ ref is against, and where from */
        app_print(VARS_Y - 2, 1, "%s ref: against %s (%s; C compares with another)",
                  a->ascii ? "d" : "\u0394", ref,
                  a->cmp_own ? "this session" : "the case's reference_design");
    draw_verdict(a, &l, VARS_Y - 1, l.verdict_x);
    draw_robust(a, LINES - 4);
    draw_stacks(a, draw_force_table(ds, a, &l, FORCE_Y));
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    (void)a;
    return CASE_NVARS;
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    (void)a;
    snprintf(buf, n, "%s", var_label[i]);
}

/* A press selects the variable it hits; the wheel scrolls the force table
 * (the six variables always fit). */
static reaction_t mouse(screen_t *s, app_t *a, int y, int x, int wheel)
{
    (void)x;
    if (!wheel)
        return screen_list_mouse(&s->list, CASE_NVARS, y, 0, NULL);
    list_view_t *f = &((design_screen_t *)s)->force;
    f->sel = wheel > 0 ? f->top + f->count - 1 : f->top; /* no cursor: the view moves */
    return screen_list_mouse(f, force_rows(a), y, wheel, NULL);
}

/* PgUp/PgDn/Home/End/g/G: the force table's page (it has no cursor). */
static reaction_t k_page(screen_t *s, app_t *a, int key)
{
    list_view_t *f = &((design_screen_t *)s)->force;
    f->sel = f->top;
    return screen_list_key(f, force_rows(a), key);
}

static reaction_t set_level(screen_t *s, app_t *a, int level)
{
    int v = s->list.sel;
    if (level < 1 || level > a->c->levels[v].n) {
        app_say(a, true, "%s: level %d is outside 1..%d", var_label[v], level, a->c->levels[v].n);
        return REACT_DRAW;
    }
    if (level == a->level[v]) { /* no edit: no undo step */
        app_say(a, false, "%s stays at level %d", var_label[v], level);
        return REACT_DRAW;
    }
    err_t e = {0};
    if (app_push_undo(a, &e))
        return app_fail(a, &e);
    a->level[v] = level;
    app_say(a, false, "%s -> level %d", var_label[v], level);
    return REACT_EVAL;
}

static reaction_t k_plus(screen_t *s, app_t *a, int key)
{
    (void)key;
    return set_level(s, a, a->level[s->list.sel] + 1);
}

static reaction_t k_minus(screen_t *s, app_t *a, int key)
{
    (void)key;
    return set_level(s, a, a->level[s->list.sel] - 1);
}

/* The variable's unit on screen: mm for the thicknesses, else none. */
static double var_scale(int v)
{
    return v == VAR_HC || v == VAR_HR ? MM : 1.0;
}

/* The level of a typed value in the variable's unit (mm, discs, factor), or
 * -1.  A value is looked for first: a level number that is also a value
 * (the factor 1, the count 7) means the value, so that the prompt's
 * prefilled value, accepted unchanged, keeps the level (found by review:
 * x5's "1", its level number, became the factor 1.0, level 10).  "#N" is
 * level N, for every variable. */
static int typed_level(const app_t *a, int v, const char *t)
{
    char *end;
    bool numbered = t[0] == '#';
    double x = strtod(t + numbered, &end);
    if (end == t + numbered || *end || !isfinite(x)) /* inf matched level 1: |v - inf| <= inf */
        return -2;
    if (numbered)
        return x == floor(x) && x >= 1 && x <= a->c->levels[v].n ? (int)x : -1;
    double scale = var_scale(v);
    for (int i = 0; i < a->c->levels[v].n; i++)
        if (fabs(a->c->levels[v].value[i] - x * scale) <= 1e-9 * fmax(1.0, fabs(x * scale)))
            return i + 1;
    if (x == floor(x) && x >= 1 && x <= a->c->levels[v].n && v != VAR_NC && v != VAR_NR)
        return (int)x; /* a level number without '#', where no value can be meant */
    return -1;
}

static reaction_t typed(app_t *a, void *ctx, const char *t)
{
    screen_t *s = ctx;
    int v = s->list.sel;
    int lv = typed_level(a, v, t);
    /* the variable's values, as the message names them (it named neither the
     * field nor them: found by a probe of the prompts) */
    char vals[200] = "";
    for (int i = 0; i < a->c->levels[v].n; i++) {
        size_t l = strlen(vals);
        snprintf(vals + l, sizeof vals - l, "%s%g", i ? ", " : "",
                 a->c->levels[v].value[i] / var_scale(v));
    }
    const char *unit = var_scale(v) == MM ? " mm" : "";
    if (lv == -2) {
        app_say(a, true, "%s: '%s' is not a number (one of %s%s, or #1..#%d for a level)",
                var_label[v], t, vals, unit, a->c->levels[v].n);
        return REACT_DRAW;
    }
    if (lv < 0) {
        app_say(a, true, "%s: %s is neither one of its values (%s%s) nor a level #1..#%d",
                var_label[v], t, vals, unit, a->c->levels[v].n);
        return REACT_DRAW;
    }
    return set_level(s, a, lv);
}

/* Enter: a value in the variable's unit (prefilled with the level's), or
 * #N for level N. */
static reaction_t k_enter(screen_t *s, app_t *a, int key)
{
    (void)key;
    int v = s->list.sel;
    char init[64], label[160];
    snprintf(label, sizeof label, "%s: value or #level 1..%d", var_label[v], a->c->levels[v].n);
    snprintf(init, sizeof init, "%.10g", a->c->levels[v].value[a->level[v] - 1] / var_scale(v));
    app_prompt(a, label, init, typed, s);
    app_prompt_hint(a, "a value in the unit shown (mm, discs, factor), or #N for level N");
    return REACT_DRAW;
}

static reaction_t k_robust(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return app_robust_start(a);
}

/* r: eps_PSD of the design on screen at the case's long record, in the
 * background (the record a refined front's eps_PSD is from). */
static reaction_t k_long(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    const excitation_params_t *ex = &a->c->excitation;
    if (!(ex->long_record_s > ex->record)) {
        app_say(a, true, "no long record: excitation.long_record_s (Model) is not above record_s");
        return REACT_DRAW;
    }
    if (!a->qs_ok) {
        app_say(a, true, "the long record: the design does not evaluate");
        return REACT_DRAW;
    }
    int rc = jobs_long_request(a->jobs, a->c, &a->d, a->long_req + 1);
    if (rc) {
        app_say(a, true,
                rc < 0 ? "the long record: one is still running"
                       : "the long record: its thread could not start");
        return REACT_DRAW;
    }
    a->long_req++;
    a->long_for = a->psd_seq;
    a->long_have = false;
    app_say(a, false, "eps_PSD at the %g s record: computing in the background", ex->long_record_s);
    return REACT_DRAW;
}

static const screen_key_t keys[] = {
    {'+', "+ Right l", "next level of the selected variable", NULL, k_plus},
    {KEY_RIGHT, NULL, NULL, NULL, k_plus},
    {'l', NULL, NULL, NULL, k_plus},
    {'-', "- Left h", "previous level of the selected variable", NULL, k_minus},
    {KEY_LEFT, NULL, NULL, NULL, k_minus},
    {'h', NULL, NULL, NULL, k_minus},
    {'\n', "Enter", "type the selected variable's value (or #N: level N)", NULL, k_enter},
    {KEY_ENTER, NULL, NULL, NULL, k_enter},
    {'y', "y", "robust yield: 1000 Monte Carlo samples of the tolerances", "Yield", k_robust},
    {'r', "r", "eps_PSD at the case's long record (excitation.long_record_s), in the background",
     NULL, k_long},
    {KEY_PPAGE, "PgUp PgDn", "the force table: a page up / down (Home End g G: its ends)", NULL,
     k_page},
    {KEY_NPAGE, NULL, NULL, NULL, k_page},
    {KEY_HOME, NULL, NULL, NULL, k_page},
    {KEY_END, NULL, NULL, NULL, k_page},
    {'g', NULL, NULL, NULL, k_page},
    {'G', NULL, NULL, NULL, k_page},
};

const screen_ops_t screen_design = {
    .name = "Design",
    .fkey = 2,
    .letter = SCREEN_START_KEY,
    .what = "Design screen: the six design variables",
    .bar = "Design",
    .size = sizeof(design_screen_t),
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .mouse = mouse,
    .keys = SCREEN_KEYS(keys),
};
