/* Design screen: the six variables, the verdict, the force table. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "units.h"

/* ------------------------------------------------------------ screens */

const char *const screen_design_var_label[CASE_NVARS] = {
    "x1 compression disc thickness", "x2 compression disc count", "x3 rebound disc thickness",
    "x4 rebound disc count",         "x5 top-mount force factor", "x6 top-mount displacement"};

void screen_design_var_value(const app_t *a, int v, char *buf, size_t n)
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
int screen_design_why(const app_t *a, char *buf, size_t n)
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
    return len > 0;
}

/* The robust yield line (y): the result for the design on screen, or a
 * spinner while it runs; nothing before the first y. */
static void draw_robust(app_t *a, int y)
{
    const robust_result_t *r = &a->robust.r;
    if (jobs_robust_busy(a->jobs)) {
        app_print(y, 1, "yield %c computing (%d samples)", "|/-\\"[a->spin % 4],
                  JOBS_ROBUST_SAMPLES);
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

void screen_design_robust(app_t *a)
{
    if (!a->qs_ok) {
        app_say(a, true, "robust yield: the design does not evaluate");
        return;
    }
    if (jobs_robust_request(a->jobs, a->c, &a->d, a->robust_req + 1)) {
        app_say(a, true, "robust yield: one is still running");
        return;
    }
    a->robust_req++;
    a->robust_for = a->psd_seq;
    a->robust_have = false;
    app_say(a, false, "robust yield: %d samples of the tolerances", JOBS_ROBUST_SAMPLES);
}

/* The force table from line y: each band point's model force against the
 * band, out-of-band cells marked, scrolling when it does not fit. */
static void draw_force_table(app_t *a, int y)
{
    /* headings at their values' columns (see the row format below); the
     * last column: the force minus the case's reference design's there */
    for (int k = 0; k < DIR_COUNT; k++) {
        int x0 = k ? 40 : 1;
        app_print(y, x0, "v [m/s]");
        app_print(y, x0 + 8, "%7s", k ? "compr." : "rebound");
        app_print(y, x0 + 17, "%6s %6s", "min N", "max N");
        if (a->ref_ok)
            app_print(y, x0 + 32, "%s", a->ascii ? "d ref" : "Δ ref");
    }
    y++;
    list_view_frame_t f = list_view_draw(&a->force, app_design_force_rows(a), y, LINES - 4 - y, 1);
    for (int r = 0; r < f.count; r++) {
        int i = a->force.top + r;
        y = f.y + r;
        for (int k = 0; k < DIR_COUNT; k++) {
            if (i >= a->c->band[k].n)
                continue;
            const band_row_t *b = &a->c->band[k].row[i];
            int x0 = k ? 40 : 1;
            app_print(y, x0, "%-6.3g", b->velocity);
            if (a->qs_ok) {
                bool in = a->qs.in_band[k][i];
                if (!in)
                    attron(app_attr_bad(a));
                app_print(y, x0 + 8, "%7.1f%s", a->qs.band_force[k][i], in ? " " : "!");
                if (!in)
                    attroff(app_attr_bad(a));
            }
            app_print(y, x0 + 17, "%6.1f %6.1f", b->fmin, b->fmax);
            if (a->qs_ok && a->ref_ok && i < a->ref_qs.n_band[k]) {
                double d = a->qs.band_force[k][i] - a->ref_qs.band_force[k][i];
                app_print(y, x0 + 31, fabs(d) < 999.95 ? "%+6.1f" : "%+6.0f", d);
            }
        }
    }
}

void screen_design_draw(app_t *a)
{
    int y = 2;
    app_print(y++, 1, "Design variables (eq. 15)     level      value");
    a->list[SCR_DESIGN].y = y; /* where a click selects a variable */
    a->list[SCR_DESIGN].count = CASE_NVARS;
    for (int v = 0; v < CASE_NVARS; v++, y++) {
        char val[32];
        screen_design_var_value(a, v, val, sizeof val);
        if (v == a->list[SCR_DESIGN].sel)
            attron(A_REVERSE);
        app_print(y, 1, "%-30s %2d/%-2d  %-12s", screen_design_var_label[v], a->level[v],
                  a->c->levels[v].n, val);
        if (v == a->list[SCR_DESIGN].sel)
            attroff(A_REVERSE);
    }
    int x = 50; /* room for "σ 1608 MPa = 100.5 % of 1600" at 80 columns */
    y = 2;
    if (!a->qs_ok) {
        attron(app_attr_bad(a));
        app_print(y, x, "evaluation failed");
        attroff(app_attr_bad(a));
        app_print(y + 1, x, "%.27s", a->qs_err);
    } else {
        const eval_qs_t *q = &a->qs;
        app_print(y++, x, "discs %d, thicknesses %d", a->d.discs[0] + a->d.discs[1],
                  a->d.thickness[0] == a->d.thickness[1] ? 1 : 2);
        app_print(y++, x, "eps_DF  = %.5g", q->eps_df);
        app_print(y++, x, "eps_S   = %.5g", q->eps_s);
        if (a->psd_current && a->psd.ok && isfinite(a->psd.eps_se))
            app_print(y++, x, "eps_PSD = %.4f %s %.4f", a->psd.eps, a->ascii ? "+/-" : "\u00b1",
                      a->psd.eps_se);
        else if (a->psd_current && a->psd.ok)
            app_print(y++, x, "eps_PSD = %.5g", a->psd.eps);
        else if (a->psd_current)
            app_print(y++, x, "eps_PSD failed");
        else
            app_print(y++, x, "eps_PSD %c computing", "|/-\\"[a->spin % 4]);
        /* the critical stress (highest velocity, most stressed valve) against the limit */
        double smax = a->c->constraints.max_stress;
        bool over = q->stress_excess > 0.0;
        if (over)
            attron(app_attr_bad(a));
        char sl[96];
        double pct = 100.0 * q->critical_stress / smax;
        /* a decimal where rounding would hide which side of the limit it is */
        int dec = fabs(pct - 100.0) < 0.5 && pct != 100.0 ? 1 : 0;
        int w =
            snprintf(sl, sizeof sl, "%s %.0f MPa = %.*f %% of %.0f", a->ascii ? "sigma" : "\u03c3",
                     q->critical_stress / MPA, dec, pct, smax / MPA);
        if (w > 0 && COLS - 1 - x >= w + 14) /* the critical valve, where it fits */
            snprintf(sl + w, sizeof sl - (size_t)w, " (%s)", direction_name(q->critical_valve));
        app_print(y++, x, "%s", sl);
        if (over)
            attroff(app_attr_bad(a));
        if (isinf(q->life))
            app_print(y++, x, "life: endurance");
        else
            app_print(y++, x, "life %.3g cycles", q->life);
        if (!q->feasible)
            attron(app_attr_bad(a));
        app_print(y++, x, "%s", q->feasible ? "FEASIBLE" : "INFEASIBLE");
        if (!q->feasible)
            attroff(app_attr_bad(a));
        char why[256];
        if (screen_design_why(a, why, sizeof why)) {
            attron(app_attr_bad(a));
            app_print(9, 1, "%s", why);
            attroff(app_attr_bad(a));
        }
    }
    draw_robust(a, LINES - 4);
    draw_force_table(a, 10);
}

void screen_design_step(app_t *a, int d)
{
    int v = a->list[SCR_DESIGN].sel, nl = a->level[v] + d;
    if (nl < 1 || nl > a->c->levels[v].n) {
        app_say(a, true, "%s: level %d is outside 1..%d", screen_design_var_label[v], nl,
                a->c->levels[v].n);
        return;
    }
    app_push_undo(a);
    a->level[v] = nl;
    app_evaluate(a);
    app_say(a, false, "%s -> level %d", screen_design_var_label[v], nl);
}
void screen_design_plus(app_t *a)
{
    screen_design_step(a, +1);
}
void screen_design_minus(app_t *a)
{
    screen_design_step(a, -1);
}

void screen_design_done(app_t *a, const char *t)
{
    int v = a->list[SCR_DESIGN].sel;
    char *end;
    double x = strtod(t, &end);
    if (end == t || *end) {
        app_say(a, true, "'%s' is not a number", t);
        return;
    }
    int lv = -1;
    double scale = (v == VAR_HC || v == VAR_HR) ? MM : 1.0;
    for (int i = 0; i < a->c->levels[v].n; i++)
        if (fabs(a->c->levels[v].value[i] - x * scale) <= 1e-9 * fmax(1.0, fabs(x * scale)))
            lv = i + 1;
    if (lv < 0 && x == floor(x) && x >= 1 && x <= a->c->levels[v].n && v != VAR_NC && v != VAR_NR)
        lv = (int)x; /* a level number */
    if (lv < 0 && (v == VAR_NC || v == VAR_NR))
        for (int i = 0; i < a->c->levels[v].n; i++)
            if (a->c->levels[v].value[i] == x)
                lv = i + 1;
    if (lv < 0) {
        app_say(a, true, "%s: %s is neither a level 1..%d nor one of its values",
                screen_design_var_label[v], t, a->c->levels[v].n);
        return;
    }
    app_push_undo(a);
    a->level[v] = lv;
    app_evaluate(a);
    app_say(a, false, "%s -> level %d", screen_design_var_label[v], lv);
}
