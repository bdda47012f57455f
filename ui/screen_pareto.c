/* Pareto screen: three projections and the ranked table. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "case_io.h"

void screen_pareto_draw(app_t *a)
{
    const opt_status_t *o = a->opt;
    if (o->n == 0 && o->status[0]) { /* a run went (or goes) on and found nothing feasible */
        attron(app_attr_bad(a));
        app_print(3, 2, "0 feasible designs%s", o->running ? " so far" : "");
        attroff(app_attr_bad(a));
        app_print(4, 2, "%ld designs evaluated, none meets the constraints (band, stress%s).",
                  o->progress.unique, a->c->constraints.max_psd_error > 0 ? ", PSD" : "");
        app_print(5, 2, "Run: %s", o->running ? "running" : o->status);
        return;
    }
    if (o->n == 0) {
        app_print(3, 2, "No front yet: start an optimization on the Optimize screen (F5, s).");
        return;
    }
    int m = o->m, sel = a->order[a->list[SCR_PARETO].sel < 0 ? 0 : a->list[SCR_PARETO].sel];
    int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}}, np = m == 3 ? 3 : 1;
    /* three plots share the width, one column spare at the right; the plots
     * take about half of the lines, the table the rest */
    int w = np == 3 ? (COLS - 2) / 3 - 1 : COLS - 3, h = (LINES - 4) / 2;
    if (h < 10)
        h = 10;
    for (int k = 0; k < np; k++) {
        plot_t *pl = app_new_plot(a, w, h);
        if (!pl)
            continue;
        plots_front_of(pl, m, o->n, o->f, pairs[k][0], m == 3 ? pairs[k][1] : 1, sel, a->grid,
                       a->c->optimizer.yield_objective);
        plot_render(pl);
        app_blit(a, pl, 2, 1 + k * (w + 1));
        plot_free(pl);
    }
    int y = 2 + h;
    const preference_params_t *pr = &a->c->preferences;
    char from[96];
    if (a->rank_vs_design)
        snprintf(from, sizeof from, "the Design screen's design");
    else if (case_find_design(a->c, pr->reference) >= 0)
        snprintf(from, sizeof from, "design %s", pr->reference);
    else
        snprintf(from, sizeof from, "utopia");
    app_print(y, 1, "ranked by Minkowski c=%g from %s, %snormalized, preference weights %g/%g/%g",
              pr->minkowski_c, from, pr->normalize ? "" : "not ", pr->weight_total_discs,
              pr->weight_distinct_thickness, pr->weight_fatigue_life);
    if (m == 3) { /* which record the eps_PSD column comes from (issue 9) */
        if (o->refined)
            app_print(++y, 1,
                      "eps_PSD at the %g s record: the front re-evaluated (%ld feasible "
                      "screened at %g s)",
                      o->psd_record_s, o->refine_screened, a->c->excitation.record);
        else if (o->refining)
            app_print(++y, 1, "eps_PSD at the %g s record; re-evaluating at %g s (%d/%d)",
                      o->psd_record_s, a->c->excitation.long_record_s, o->refine_done,
                      o->refine_total);
        else
            app_print(++y, 1, "eps_PSD at the %g s record (short: not re-evaluated%s%s)",
                      o->psd_record_s, o->refine_note[0] ? "; " : "", o->refine_note);
    }
    app_print(y + 1, 1, "rank  score   dist  levels            %8s%s",
              plots_objective_label(m, 0, a->c->optimizer.yield_objective),
              m == 3 ? "  eps_PSD    eps_S" : "    eps_S");
    list_view_t *lv = &a->list[SCR_PARETO];
    list_view_frame_t f = list_view_draw(lv, a->nrank, y + 2, LINES - 5 - y, 1);
    for (int r = lv->top, ly = f.y; r < lv->top + f.count; r++, ly++) {
        int i = a->order[r];
        const double *x = o->x + (size_t)i * CASE_NVARS;
        if (r == a->list[SCR_PARETO].sel)
            attron(A_REVERSE);
        char line[160]; /* levels up to two digits each keep the columns aligned */
        int len = snprintf(line, sizeof line, "%4d %6.3f %6.3f %2d %2d %2d %2d %2d %2d ", r + 1,
                           a->score[i], a->dist[i], (int)x[0] + 1, (int)x[1] + 1, (int)x[2] + 1,
                           (int)x[3] + 1, (int)x[4] + 1, (int)x[5] + 1);
        for (int j = 0; j < m && len > 0 && len < (int)sizeof line - 12; j++)
            len += snprintf(line + len, sizeof line - (size_t)len, " %8.4g", o->f[i * m + j]);
        app_print(ly, 1, "%s", line);
        if (r == a->list[SCR_PARETO].sel)
            attroff(A_REVERSE);
    }
}

/* c, n and w edit the case's preferences group (undoable, saved with the
 * case, the settings `shockopt rank` reads); r is the screen's own. */
static void edit_pref(app_t *a, const char *key, const char *text)
{
    if (!app_edit_field(a, case_io_field_find("preferences", key), text))
        app_rank_front(a);
}

void screen_pareto_mink(app_t *a)
{
    double c = a->c->preferences.minkowski_c;
    edit_pref(a, "minkowski_c", c == 1.0 ? "2" : c == 2.0 ? "inf" : "1");
}
void screen_pareto_ref(app_t *a)
{
    a->rank_vs_design = !a->rank_vs_design;
    app_rank_front(a);
}
void screen_pareto_norm(app_t *a)
{
    edit_pref(a, "normalize", a->c->preferences.normalize ? "no" : "yes");
}

void screen_pareto_done_weights(app_t *a, const char *t)
{
    double w[3];
    char tail;
    if (sscanf(t, "%lf,%lf,%lf%c", &w[0], &w[1], &w[2], &tail) != 3) {
        app_say(a, true, "weights: three numbers separated by commas, e.g. 1,1,1");
        return;
    }
    static const char *const key[3] = {"weight_total_discs", "weight_distinct_thickness",
                                       "weight_fatigue_life"};
    int field[3];
    char text[3][40];
    const char *tp[3];
    for (int i = 0; i < 3; i++) {
        field[i] = case_io_field_find("preferences", key[i]);
        snprintf(text[i], sizeof text[i], "%.17g", w[i]);
        tp[i] = text[i];
    }
    if (!app_edit_fields(a, 3, field, tp)) /* the case's own range check */
        app_rank_front(a);
}
void screen_pareto_weights(app_t *a)
{
    const preference_params_t *pr = &a->c->preferences;
    char init[96];
    snprintf(init, sizeof init, "%g,%g,%g", pr->weight_total_discs, pr->weight_distinct_thickness,
             pr->weight_fatigue_life);
    app_prompt(a, "preference weights: discs,thicknesses,life", init, screen_pareto_done_weights);
    app_prompt_hint(a, "the case's preferences group (saved with it); each weight >= 0");
}
