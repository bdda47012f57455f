/* Pareto screen: three projections and the ranked table. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"

void screen_pareto_draw(app_t *a)
{
    const opt_status_t *o = a->opt;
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
        plots_front(pl, m, o->n, o->f, pairs[k][0], m == 3 ? pairs[k][1] : 1, sel, a->grid);
        plot_render(pl);
        app_blit(a, pl, 2, 1 + k * (w + 1));
        plot_free(pl);
    }
    int y = 2 + h;
    static const char *const cname[3] = {"1", "2", "inf"};
    app_print(y, 1, "ranked by Minkowski c=%s from %s, %snormalized, preference weights %g/%g/%g",
              cname[a->mink], a->rank_vs_design ? "the Design" : "utopia",
              a->normalize ? "" : "not ", a->weight[0], a->weight[1], a->weight[2]);
    app_print(y + 1, 1, "rank  score   dist  levels            %s",
              m == 3 ? "  eps_DF  eps_PSD    eps_S" : "  eps_DF    eps_S");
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

void screen_pareto_mink(app_t *a)
{
    a->mink = (a->mink + 1) % 3;
    app_rank_front(a);
}
void screen_pareto_ref(app_t *a)
{
    a->rank_vs_design = !a->rank_vs_design;
    app_rank_front(a);
}
void screen_pareto_norm(app_t *a)
{
    a->normalize = !a->normalize;
    app_rank_front(a);
}

void screen_pareto_done_weights(app_t *a, const char *t)
{
    double w[3];
    if (sscanf(t, "%lf,%lf,%lf", &w[0], &w[1], &w[2]) != 3 || w[0] < 0 || w[1] < 0 || w[2] < 0) {
        app_say(a, true, "weights: three numbers >= 0, e.g. 1,1,1");
        return;
    }
    memcpy(a->weight, w, sizeof w);
    app_rank_front(a);
}
void screen_pareto_weights(app_t *a)
{
    char init[64];
    snprintf(init, sizeof init, "%g,%g,%g", a->weight[0], a->weight[1], a->weight[2]);
    app_prompt(a, "preference weights: discs,thicknesses,life", init, screen_pareto_done_weights);
}
