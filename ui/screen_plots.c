/* Plots screen: force-velocity, PSD, stress, s-N. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"
#include "app.h"
#include "damper.h"
#include "fatigue.h"

static void plot_force(app_t *a, plot_t *p)
{
    double v[101], f[101], vr[101], fr[101];
    int n = app_force_curve(a->c, &a->d, v, f, 101);
    int ref = case_find_design(a->c, a->c->reference_design), nr = 0;
    design_t rd;
    if (ref >= 0 && !case_design_from_levels(a->c, a->c->design[ref].level, &rd, NULL))
        nr = app_force_curve(a->c, &rd, vr, fr, 101);
    double lo = 0, hi = 0;
    for (int i = 0; i < n; i++) {
        lo = fmin(lo, f[i]);
        hi = fmax(hi, f[i]);
    }
    plot_set_title(p, "damping force vs velocity (compression < 0)");
    plot_set_labels(p, "v [m/s]", "F [N]");
    plot_set_range(p, -2.0, 2.0, lo * 1.05, hi * 1.05);
    plot_series(p, 0, "design", '*');
    plot_series(p, 1, "band min/max", '+');
    plot_series(p, 2, "nominal", 'x');
    char name[80];
    snprintf(name, sizeof name, "ref %s", ref >= 0 ? a->c->design[ref].name : "");
    plot_series(p, 3, name, 'o');
    plot_series(p, 4, "out of band", '!');
    if (nr)
        plot_line(p, 3, vr, fr, nr);
    plot_line(p, 0, v, f, n);
    for (int k = 0; k < DIR_COUNT; k++) {
        double s = k == DIR_REBOUND ? 1 : -1;
        for (int i = 0; i < a->c->band[k].n; i++) {
            const band_row_t *b = &a->c->band[k].row[i];
            double bx[2] = {s * b->velocity, s * b->velocity}, by[2] = {s * b->fmin, s * b->fmax};
            plot_points(p, 1, bx, by, 2);
            double nx = s * b->velocity, ny = s * b->fnom;
            plot_points(p, 2, &nx, &ny, 1);
            if (a->qs_ok && !a->qs.in_band[k][i])
                plot_mark(p, 4, s * b->velocity, s * a->qs.band_force[k][i], '!');
        }
    }
}

static void plot_psd(app_t *a, plot_t *p)
{
    plot_set_title(p, "rod acceleration A_f vs target (eq. 13)");
    plot_set_labels(p, "f [Hz]", "dB");
    plot_series(p, 0, "design", '*');
    plot_series(p, 1, "target", 'o');
    if (!a->psd.ok || a->psd.levels.n == 0) {
        plot_set_range(p, a->c->objectives.psd_f_lo, a->c->objectives.psd_f_hi, -30, 10);
        return;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < a->psd.levels.n; i++) {
        lo = fmin(lo, fmin(a->psd.levels.db[i], a->psd.target.db[i]));
        hi = fmax(hi, fmax(a->psd.levels.db[i], a->psd.target.db[i]));
    }
    plot_set_range(p, a->psd.levels.freq[0], a->psd.levels.freq[a->psd.levels.n - 1], lo - 1,
                   hi + 1);
    plot_line(p, 1, a->psd.target.freq, a->psd.target.db, a->psd.target.n);
    plot_line(p, 0, a->psd.levels.freq, a->psd.levels.db, a->psd.levels.n);
}

static void plot_stress(app_t *a, plot_t *p)
{
    double v[2][41], s[2][41], hi = a->c->constraints.max_stress / MPA;
    damper_t *dm = NULL;
    plot_set_title(p, "critical disc stress vs velocity");
    plot_set_labels(p, "|v| [m/s]", "sigma [MPa]");
    plot_series(p, 0, "rebound", '*');
    plot_series(p, 1, "compression", 'o');
    plot_series(p, 2, "allowable", '=');
    plot_series(p, 3, "endurance", '-');
    if (damper_create(a->c, &a->d, &dm, NULL) == SO_OK) {
        for (int k = 0; k < 2; k++)
            for (int i = 0; i < 41; i++) {
                damper_point_t q;
                v[k][i] = 2.5 * i / 40;
                s[k][i] = damper_quasi_static(dm, k ? -v[k][i] : v[k][i], &q, NULL)
                              ? NAN
                              : q.net.stress / MPA;
            }
        damper_free(dm);
    }
    plot_set_range(p, 0, 2.5, 0, hi * 1.1);
    double ax[2] = {0, 2.5}, ay[2] = {hi, hi}, ey[2];
    ey[0] = ey[1] = a->c->sn.endurance_stress / MPA;
    plot_line(p, 2, ax, ay, 2);
    plot_line(p, 3, ax, ey, 2);
    plot_line(p, 0, v[0], s[0], 41);
    plot_line(p, 1, v[1], s[1], 41);
}

static void plot_sn(app_t *a, plot_t *p)
{
    const sn_curve_t *sn = &a->c->sn;
    double x[60], y[60];
    int n = 0;
    for (int i = 0; i < 60; i++) {
        double sig = sn->endurance_stress * (1.0 + 0.8 * i / 59.0);
        double life = fatigue_life(sn, sig);
        if (!isfinite(life))
            continue;
        x[n] = log10(life);
        y[n++] = sig / MPA;
    }
    plot_set_title(p, "s-N curve with the design's critical disc");
    plot_set_labels(p, "log10 N [cycles]", "sigma [MPa]");
    plot_series(p, 0, "s-N", '*');
    plot_series(p, 1, "endurance", '-');
    plot_series(p, 2, "design", '@');
    plot_set_range(p, 3, 9, sn->endurance_stress * 0.8e-6, sn->endurance_stress * 1.9e-6);
    double ex[2] = {log10(sn->endurance_cycles), 9}, ey[2];
    ey[0] = ey[1] = sn->endurance_stress / MPA;
    plot_line(p, 1, ex, ey, 2);
    plot_line(p, 0, x, y, n);
    if (a->qs_ok)
        plot_mark(p, 2, isfinite(a->qs.life) ? log10(a->qs.life) : 8.95,
                  a->qs.critical_stress / MPA, '@');
}

void screen_plots_draw(app_t *a)
{
    plot_t *p = app_new_plot(a, COLS - 2, LINES - 5);
    if (!p)
        return;
    switch (a->plot_kind) {
    case PLOT_FORCE:
        plot_force(a, p);
        break;
    case PLOT_PSD:
        plot_psd(a, p);
        break;
    case PLOT_STRESS:
        plot_stress(a, p);
        break;
    default:
        plot_sn(a, p);
        break;
    }
    plot_render(p);
    app_blit(a, p, 2, 1);
    plot_free(p);
}
