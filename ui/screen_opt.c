/* Optimize screen (F5, O): the case's optimizer group (edited with the
 * case's own rules, saved with it), s starts a run as a process of its own
 * in a new directory of the runs folder (ui/follow.h: it outlives the TUI),
 * x stops it; its progress and the front so far, read from its directory. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "screen.h"

/* The settings, one row each from line FIELDS_Y; then the number of
 * objectives (optimizer.no_psd) and how the front is refined at the long
 * record (optimizer.refine_race); INFO_Y the lines below them. */
enum { NFIELDS = 6, FIELD_OBJECTIVES = 4, FIELD_REFINE = 5, FIELDS_Y = 3, INFO_Y = 9 };
static const char *const field_name[NFIELDS] = {"population", "generations", "seed",
                                                "threads",    "objectives",  "refine"};

/* The refine row: what the run will do after its last generation. */
static void refine_text(const case_t *c, char *v, size_t n)
{
    if (c->optimizer.no_psd || c->excitation.long_record_s <= c->excitation.record)
        snprintf(v, n, "none (%s)", c->optimizer.no_psd ? "no rig" : "no long record");
    else
        snprintf(v, n, "%s to %g s", c->optimizer.refine_race ? "race" : "contenders",
                 c->excitation.long_record_s);
}

/* The screen with I's picture of the front so far (plots). */
typedef struct {
    screen_t base;
    plot_t *shown;
} opt_screen_t;

/* The front so far, w x h, rendered; NULL with e set. */
static plot_t *front_plot(const app_t *a, int w, int h, err_t *e)
{
    const opt_status_t *o = a->opt;
    plot_t *pl = app_new_plot(a, w, h, e);
    if (!pl)
        return NULL;
    plot_set_title(pl, "front so far");
    plots_front_of(pl, o->m, o->n, o->f, 0, o->m - 1, -1, a->grid, a->c->optimizer.yield_objective);
    plot_render(pl);
    return pl;
}

/* I: the front so far as draw draws it (also where the terminal leaves it
 * no room), kept until the next I, as front-so-far.png. */
static int plots(screen_t *s, app_t *a, const plot_t **p, char *name, char *caption, size_t n)
{
    opt_screen_t *os = (opt_screen_t *)s;
    caption[0] = '\0'; /* its title says what it is */
    plot_free(os->shown);
    os->shown = NULL;
    err_t e = {0};
    if (a->opt->n == 0 || !(os->shown = front_plot(a, COLS - 2, PLOT_READABLE_H, &e)))
        return 0;
    snprintf(name, n, "front-so-far");
    p[0] = os->shown;
    return 1;
}

static void fini(screen_t *s)
{
    plot_free(((opt_screen_t *)s)->shown);
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    (void)a;
    return NFIELDS;
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    (void)a;
    snprintf(buf, n, "%s", field_name[i]);
}

/* Setting i of case c as the row shows it. */
static void field_text(const case_t *c, int i, char *v, size_t n)
{
    const optimizer_params_t *op = &c->optimizer;
    switch (i) {
    case 0:
        snprintf(v, n, "%d", op->population);
        break;
    case 1:
        snprintf(v, n, "%d", op->generations);
        break;
    case 2:
        snprintf(v, n, "%d", op->seed);
        break;
    case 3:
        snprintf(v, n, "%d%s", op->threads, op->threads ? "" : " (all)");
        break;
    case FIELD_OBJECTIVES:
        snprintf(v, n, "%s, %s", op->yield_objective ? "1-yield" : "eps_DF",
                 !op->no_psd ? "eps_PSD, eps_S" : "eps_S (no rig)");
        break;
    default:
        refine_text(c, v, n);
        break;
    }
}

/* How case c's run stops. */
static void stopping_text(const case_t *c, char *v, size_t n)
{
    const optimizer_params_t *op = &c->optimizer;
    snprintf(v, n, "stall %d gens (HV tol %g), time %s, evals %s", op->stall_generations,
             op->hv_tolerance, op->max_time > 0 ? "limited" : "no limit",
             op->max_evaluations > 0 ? "limited" : "no limit");
}

/* Setting i of the followed run: population, generations and seed as the
 * run says them (progress.cfg: a CLI run's --pop, --gens, --seed are in no
 * case file, found by review), the rest from its own case rc. */
static void run_field_text(const app_t *a, const case_t *rc, int i, char *v, size_t n)
{
    const opt_settings_t *st = &a->opt->settings;
    if (i == 0 && st->population > 0)
        snprintf(v, n, "%d", st->population);
    else if (i == 1 && st->generations > 0)
        snprintf(v, n, "%d", st->generations);
    else if (i == 2 && st->seed >= 0)
        snprintf(v, n, "%lld", st->seed);
    else
        field_text(rc, i, v, n);
}

/* The followed run's own case when its settings are not this case's (a run
 * of another case, or edits since the start, or its own command line): its
 * settings are shown beside the case's (found by review: the case's were
 * shown for another case's run); NULL when they are the same or the run's
 * case is not known. */
static const case_t *other_run_case(const app_t *a)
{
    const case_t *rc = follow_case(a->follow);
    if (!rc)
        return NULL;
    char x[160], y[160];
    for (int i = 0; i < NFIELDS; i++) {
        field_text(a->c, i, x, sizeof x);
        run_field_text(a, rc, i, y, sizeof y);
        if (strcmp(x, y))
            return rc;
    }
    stopping_text(a->c, x, sizeof x);
    stopping_text(rc, y, sizeof y);
    return strcmp(x, y) ? rc : NULL;
}

/* The settings' rows (the case's, which Enter edits), with the run's at
 * RUN_X when run is not NULL. */
enum { RUN_X = 45 };
static void draw_fields(screen_t *s, const app_t *a, const case_t *run)
{
    if (run) {
        app_print(FIELDS_Y - 1, 1, "NSGA-II settings: this case's (Enter edits)");
        app_print(FIELDS_Y - 1, RUN_X, "the run's (its own case)");
    } else {
        app_print(FIELDS_Y - 1, 1, "NSGA-II settings");
    }
    s->list.y = FIELDS_Y; /* where a click selects a setting (all fit) */
    s->list.count = NFIELDS;
    for (int i = 0; i < NFIELDS; i++) {
        char v[64];
        field_text(a->c, i, v, sizeof v);
        if (i == s->list.sel)
            attron(A_REVERSE);
        app_print(FIELDS_Y + i, 3, "%-12s %-28s", field_name[i], v);
        if (i == s->list.sel)
            attroff(A_REVERSE);
        if (run) {
            run_field_text(a, run, i, v, sizeof v);
            app_print(FIELDS_Y + i, RUN_X, "%s", v);
        }
    }
}

static void draw(screen_t *s, app_t *a)
{
    const case_t *run = other_run_case(a);
    draw_fields(s, a, run);
    char stop[160], run_stop[160] = "", line[1400];
    stopping_text(a->c, stop, sizeof stop);
    if (run)
        stopping_text(run, run_stop, sizeof run_stop);
    snprintf(line, sizeof line, "stopping: %s%s%s", stop, run ? "; the run's: " : "", run_stop);
    int y = INFO_Y + app_print_wrap(INFO_Y, 3, 2, line);
    const opt_status_t *o = a->opt;
    const opt_progress_t *p = &o->progress;
    /* the run's lines below the stopping line, wrapped where the width is short (a
     * long status or run directory), each pushing the rest down */
    /* the run's own case says how it refines (found by review: the TUI's
     * case said it, another case's or one edited since the start) */
    const case_t *rc = follow_case(a->follow);
    if (o->running && o->refining && rc) /* a race tells each rung's runs in turn */
        snprintf(line, sizeof line, "Run: REFINING %d/%d %s %g s (x stops: the %g s front is kept)",
                 o->refine_done, o->refine_total,
                 rc->optimizer.refine_race ? "race runs to" : "contenders at",
                 rc->excitation.long_record_s, rc->excitation.record);
    else if (o->running && o->refining) /* its case not found: what progress.cfg says */
        snprintf(line, sizeof line,
                 "Run: REFINING %d/%d at the long record (x stops: the %g s front is kept)",
                 o->refine_done, o->refine_total, o->psd_record_s);
    else
        snprintf(line, sizeof line, "Run: %s",
                 o->running && !strcmp(o->status, "starting") ? "STARTING (its process sets up)"
                 : o->running                                 ? "RUNNING"
                 : o->status[0]                               ? o->status
                                                              : "not started");
    y += app_print_wrap(y, 1, 3, line);
    app_print(y++, 3, "generation %d, %ld evaluations (%ld unique), front %d", p->generation,
              p->evaluations, p->unique, o->n);
    char eta[32] = "-"; /* not known yet (setting up, no rate), or the run is over */
    if (o->running && isfinite(p->eta) && p->eta >= 0)
        snprintf(eta, sizeof eta, "%.0f s", p->eta);
    char hv[32] = "-"; /* an enumeration's: none (run_progress_has_hv) */
    if (o->has_hv)
        snprintf(hv, sizeof hv, "%.5g", p->hv);
    app_print(y++, 3, "hypervolume %s, elapsed %.1f s, ETA %s", hv, p->elapsed, eta);
    char dir[1024];
    follow_dir(a->follow, dir, sizeof dir);
    line[0] = '\0';
    if (!o->running && a->autosave[0])
        snprintf(line, sizeof line, "front saved in %s/ (pareto.csv, result.cfg)", a->autosave);
    else if (dir[0])
        snprintf(line, sizeof line, "run directory %s", dir);
    y += line[0] ? app_print_wrap(y, 3, 3, line) : 1;
    /* the refine note's line kept when there is none: the plot does not jump */
    y += o->refine_note[0] ? app_print_wrap(y, 3, 2, o->refine_note) : 1;
    if (o->n == 0)
        return;
    int h = LINES - 3 - y;     /* to the line above the status line's */
    if (h < PLOT_READABLE_H) { /* 80x24 leaves 6 lines: two data rows, no y ticks */
        app_print(y, 1,
                  "front so far: %d design%s; F6 Pareto plots it (here it needs %d more lines)",
                  o->n, o->n == 1 ? "" : "s", PLOT_READABLE_H - h);
        return;
    }
    err_t e = {0};
    plot_t *pl = front_plot(a, COLS - 2, h, &e);
    if (!pl) {
        app_print(y, 1, "%s", e.msg);
        return;
    }
    app_blit(a, pl, y, 1);
    plot_free(pl);
}

static reaction_t typed(app_t *a, void *ctx, const char *t)
{
    int i = ((const screen_t *)ctx)->list.sel, rc;
    if (i == FIELD_OBJECTIVES) {
        bool yes = !strcmp(t, "3") || !strcmp(t, "yes") || !strcmp(t, "psd");
        bool no = !strcmp(t, "2") || !strcmp(t, "no");
        if (!yes && !no) {
            app_say(a, true, "objectives: 3 (with eps_PSD) or 2 (quasi-static only)");
            return REACT_DRAW;
        }
        /* optimizer.no_psd: saved with the case, read by the CLI too */
        rc = app_edit_field(a, case_io_field_find("optimizer", "no_psd"), yes ? "false" : "true");
    } else if (i == FIELD_REFINE) {
        bool race = !strcmp(t, "race") || !strcmp(t, "r");
        if (!race && strcmp(t, "contenders") && strcmp(t, "c")) {
            app_say(a, true, "refine: race or contenders");
            return REACT_DRAW;
        }
        /* optimizer.refine_race: saved with the case, read by the run */
        rc = app_edit_field(a, case_io_field_find("optimizer", "refine_race"),
                            race ? "true" : "false");
    } else {
        /* the case's optimizer group is the one source of these settings:
         * edited through the case's own field parser (same ranges as a case
         * file), kept with undo and saved with the case */
        rc = app_edit_field(a, case_io_field_find("optimizer", field_name[i]), t);
    }
    return rc ? REACT_DRAW : REACT_EVAL;
}

/* Enter: the selected setting, prefilled, its allowed range above the prompt. */
static reaction_t k_enter(screen_t *s, app_t *a, int key)
{
    (void)key;
    int i = s->list.sel;
    char init[64], hint[200];
    if (i == FIELD_OBJECTIVES) {
        app_prompt(a, "objectives (3 or 2)", a->c->optimizer.no_psd ? "2" : "3", typed, s);
        app_prompt_hint(a, "3: eps_DF, eps_PSD, eps_S (rig simulation); 2: eps_DF, eps_S "
                           "(optimizer.no_psd, saved with the case)");
        return REACT_DRAW;
    }
    if (i == FIELD_REFINE) {
        app_prompt(a, "refine (race or contenders)",
                   a->c->optimizer.refine_race ? "race" : "contenders", typed, s);
        app_prompt_hint(a, "race: by stack pair up records 4x longer, 0.05 family-wise; "
                           "contenders: within refine_margin_se (optimizer.refine_race)");
        return REACT_DRAW;
    }
    int field = case_io_field_find("optimizer", field_name[i]);
    case_field_info_t info;
    case_io_field_info(field, &info);
    case_io_field_format(a->c, field, init, sizeof init);
    app_prompt(a, field_name[i], init, typed, s);
    snprintf(hint, sizeof hint, "allowed %.60s: %.120s", info.range, info.doc);
    app_prompt_hint(a, hint);
    return REACT_DRAW;
}

static reaction_t k_start(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    if (a->opt->running) {
        app_say(a, true, "an optimization is running (x stops it)");
        return REACT_DRAW;
    }
    char dir[1024];
    err_t e = {0};
    if (follow_start(a->follow, a->runs_folder, a->c, a->path[0] ? a->path : NULL, dir, sizeof dir,
                     &e))
        return app_fail(a, &e);
    a->opt->running = true; /* until the follower's first status says more */
    snprintf(a->opt->status, sizeof a->opt->status, "starting");
    a->autosave[0] = '\0';
    app_say(a, false, "optimization started in %s", dir);
    return REACT_DRAW;
}

static reaction_t k_stop(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    err_t e = {0};
    if (follow_stop(a->follow, &e))
        return app_fail(a, &e);
    app_say(a, false, "stopping after the designs in evaluation");
    return REACT_DRAW;
}

static const screen_key_t keys[] = {
    {'\n', "Enter", "edit the setting (the case's optimizer group, saved with it)", NULL, k_enter},
    {KEY_ENTER, NULL, NULL, NULL, k_enter},
    {'s', "s", "start the optimization (a process of its own, it outlives the TUI)", "Start",
     k_start},
    {'x', "x", "stop the optimization (keeps what was found)", "Stop", k_stop},
};

const screen_ops_t screen_opt = {
    .name = "Optimize",
    .fkey = 5,
    .letter = 'O',
    .what = "Optimize screen: settings, start and stop",
    .bar = "Opt",
    .size = sizeof(opt_screen_t),
    .fini = fini,
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .plots = plots,
    .keys = SCREEN_KEYS(keys),
};
