/* Optimize screen: settings, start, stop, live progress. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "case_io.h"

const char *const screen_opt_field[5] = {"population", "generations", "seed", "threads",
                                         "objectives"};

void screen_opt_draw(app_t *a)
{
    app_print(2, 1, "NSGA-II settings");
    a->list[SCR_OPT].y = 3; /* where a click selects a setting */
    a->list[SCR_OPT].count = 5;
    for (int i = 0; i < 5; i++) {
        char v[64];
        switch (i) {
        case 0:
            snprintf(v, sizeof v, "%d", a->c->optimizer.population);
            break;
        case 1:
            snprintf(v, sizeof v, "%d", a->c->optimizer.generations);
            break;
        case 2:
            snprintf(v, sizeof v, "%d", a->c->optimizer.seed);
            break;
        case 3:
            snprintf(v, sizeof v, "%d%s", a->c->optimizer.threads,
                     a->c->optimizer.threads ? "" : " (all)");
            break;
        default:
            snprintf(v, sizeof v, "%s, %s", a->c->optimizer.yield_objective ? "1-yield" : "eps_DF",
                     !a->c->optimizer.no_psd ? "eps_PSD, eps_S" : "eps_S (no rig)");
            break;
        }
        if (i == a->list[SCR_OPT].sel)
            attron(A_REVERSE);
        app_print(3 + i, 3, "%-12s %-28s", screen_opt_field[i], v);
        if (i == a->list[SCR_OPT].sel)
            attroff(A_REVERSE);
    }
    const optimizer_params_t *op = &a->c->optimizer;
    app_print(8, 3, "stopping: stall %d gens (HV tol %g), time %s, evals %s", op->stall_generations,
              op->hv_tolerance, op->max_time > 0 ? "limited" : "no limit",
              op->max_evaluations > 0 ? "limited" : "no limit");
    const opt_status_t *o = a->opt;
    const opt_progress_t *p = &o->progress;
    if (o->running && o->refining)
        app_print(9, 1,
                  "Run: REFINING %d/%d contenders at the %g s record (x stops: the %g s "
                  "front is kept)",
                  o->refine_done, o->refine_total, a->c->excitation.long_record_s,
                  a->c->excitation.record);
    else
        app_print(9, 1, "Run: %s",
                  o->running     ? "RUNNING"
                  : o->status[0] ? o->status
                                 : "not started");
    app_print(10, 3, "generation %d, %ld evaluations (%ld unique), front %d", p->generation,
              p->evaluations, p->unique, o->n);
    app_print(11, 3, "hypervolume %.5g, elapsed %.1f s, ETA %.0f s", p->hv, p->elapsed, p->eta);
    if (!o->running && a->autosave[0])
        app_print(12, 3, "front saved in %s/ (pareto.csv, result.cfg)", a->autosave);
    if (o->refine_note[0])
        app_print(13, 3, "%s", o->refine_note);
    if (o->n > 0) {
        plot_t *pl = app_new_plot(a, COLS - 2, LINES - 17);
        if (pl) {
            plot_set_title(pl, "front so far");
            plots_front_of(pl, o->m, o->n, o->f, 0, o->m - 1, -1, a->grid,
                           a->c->optimizer.yield_objective);
            plot_render(pl);
            app_blit(a, pl, 14, 1);
            plot_free(pl);
        }
    }
}

void screen_opt_done(app_t *a, const char *t)
{
    int i = a->list[SCR_OPT].sel;
    if (i == 4) {
        bool yes = !strcmp(t, "3") || !strcmp(t, "yes") || !strcmp(t, "psd");
        bool no = !strcmp(t, "2") || !strcmp(t, "no");
        if (!yes && !no) {
            app_say(a, true, "objectives: 3 (with eps_PSD) or 2 (quasi-static only)");
            return;
        }
        /* optimizer.no_psd: saved with the case, read by the CLI too */
        app_edit_field(a, case_io_field_find("optimizer", "no_psd"), yes ? "false" : "true");
        return;
    }
    /* the case's optimizer group is the one source of these settings: edited
     * through the case's own field parser (same ranges as a case file), kept
     * with undo and saved with the case */
    app_edit_field(a, case_io_field_find("optimizer", screen_opt_field[i]), t);
}

/* The selected setting, prefilled, its allowed range above the prompt. */
void screen_opt_prompt(app_t *a)
{
    int i = a->list[SCR_OPT].sel;
    char init[64], hint[200];
    if (i == 4) {
        app_prompt(a, "objectives (3 or 2)", a->c->optimizer.no_psd ? "2" : "3", screen_opt_done);
        app_prompt_hint(a, "3: eps_DF, eps_PSD, eps_S (rig simulation); 2: eps_DF, eps_S "
                           "(optimizer.no_psd, saved with the case)");
        return;
    }
    int field = case_io_field_find("optimizer", screen_opt_field[i]);
    case_field_info_t info;
    case_io_field_info(field, &info);
    case_io_field_format(a->c, field, init, sizeof init);
    app_prompt(a, screen_opt_field[i], init, screen_opt_done);
    snprintf(hint, sizeof hint, "allowed %.60s: %.120s", info.range, info.doc);
    app_prompt_hint(a, hint);
}

void screen_opt_start(app_t *a)
{
    if (a->opt->running) {
        app_say(a, true, "an optimization is already running (x stops it)");
        return;
    }
    const optimizer_params_t *op = &a->c->optimizer;
    a->opt_set.population = op->population;
    a->opt_set.generations = op->generations;
    a->opt_set.seed = (unsigned long)op->seed;
    a->opt_set.threads = op->threads;
    a->opt_set.with_psd = !op->no_psd;
    if (jobs_opt_start(a->jobs, a->c, &a->opt_set))
        app_say(a, true, "cannot start the optimization");
    else
        app_say(a, false, "optimization started");
    a->opt->running = true;
}

void screen_opt_stop(app_t *a)
{
    jobs_opt_stop(a->jobs);
    app_say(a, false, "stopping after the designs in evaluation");
}
