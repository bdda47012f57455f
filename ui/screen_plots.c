/* Plots screen: force-velocity (with the band and, on e, the P5-P95 scatter
 * envelope), PSD, stress, s-N; the plots fill the terminal. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "plots.h"

/* The robust result when it belongs to the design on screen. */
static const robust_result_t *current_robust(const app_t *a)
{
    bool fresh = a->robust_have && a->robust.ok && a->robust_for == a->psd_seq;
    return fresh ? &a->robust.r : NULL;
}

void app_plots_input(const app_t *a, plots_input_t *in, design_t *ref)
{
    memset(in, 0, sizeof *in);
    in->c = a->c;
    in->d = &a->d;
    in->qs = a->qs_ok ? &a->qs : NULL;
    int k = case_find_design(a->c, a->c->reference_design);
    if (k >= 0 && !case_design_from_levels(a->c, a->c->design[k].level, ref, NULL)) {
        in->ref = ref;
        in->ref_name = a->c->design[k].name;
    }
    if (a->psd.ok && a->psd.levels.n > 0) {
        in->levels = &a->psd.levels;
        in->target = &a->psd.target;
    }
    in->psd_stale = !a->psd_current && a->qs_ok;
    in->psd_failed = a->psd_current && !a->psd.ok;
    in->robust = a->show_envelope ? current_robust(a) : NULL;
    in->grid = a->grid;
}

void screen_plots_draw(app_t *a)
{
    plot_t *p = app_new_plot(a, COLS - 2, LINES - 5);
    if (!p)
        return;
    plots_input_t in;
    design_t ref;
    app_plots_input(a, &in, &ref);
    switch (a->plot_kind) {
    case PLOT_FORCE:
        plots_force(p, &in);
        if (a->show_envelope && !in.robust)
            plot_set_note(p, jobs_robust_busy(a->jobs) ? "P5-P95: computing..."
                                                       : "P5-P95: e computes it");
        break;
    case PLOT_PSD:
        plots_psd(p, &in);
        break;
    case PLOT_STRESS:
        plots_stress(p, &in);
        break;
    default:
        plots_sn(p, &in);
        break;
    }
    plot_render(p);
    app_blit(a, p, 2, 1);
    plot_free(p);
}

void screen_plots_grid(app_t *a)
{
    a->grid = !a->grid;
    app_say(a, false, "grid %s", a->grid ? "on" : "off");
}

/* e: the P5-P95 envelope of the band forces under the case's scatter (the
 * robust Monte Carlo in the background); e again hides it. */
void screen_plots_envelope(app_t *a)
{
    a->show_envelope = !a->show_envelope;
    if (!a->show_envelope) {
        app_say(a, false, "envelope hidden");
        return;
    }
    a->plot_kind = PLOT_FORCE;
    if (current_robust(a) || jobs_robust_busy(a->jobs)) {
        app_say(a, false, "P5-P95 envelope of %d samples of the tolerances", JOBS_ROBUST_SAMPLES);
        return;
    }
    screen_design_robust(a);
}
