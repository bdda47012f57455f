/* app — the application state's services (app.h). */
#include "app.h"

#include <errno.h>
#include <stdarg.h>

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "case_io.h"
#include "damper.h"
#include "damper_problem.h"
#include "run_dir.h"
#include "runs.h"
#include "text_wrap.h"
#include "utf8.h"

/* ------------------------------------------------------------ messages */

void app_say(app_t *a, bool bad, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a->status, sizeof a->status, fmt, ap);
    va_end(ap);
    a->status_bad = bad;
    a->said++;
    /* the log keeps the last APP_LOG_N messages, a repeat only once */
    if (a->nlog > 0 && !strncmp(a->log[a->nlog - 1] + 2, a->status, sizeof a->log[0] - 3))
        return;
    if (a->nlog == APP_LOG_N) {
        memmove(a->log[0], a->log[1], sizeof a->log[0] * (APP_LOG_N - 1));
        a->nlog--;
    }
    snprintf(a->log[a->nlog++], sizeof a->log[0], "%c %s", bad ? '!' : ' ', a->status);
}

reaction_t app_fail(app_t *a, const err_t *e)
{
    app_say(a, true, "%s", e->msg[0] ? e->msg : "failed (no reason given)");
    return REACT_DRAW;
}

void app_trace(const app_t *a, const char *fmt, ...)
{
    if (!a->trace)
        return;
    va_list ap;
    va_start(ap, fmt);
    vfprintf(a->trace, fmt, ap);
    va_end(ap);
    fputc('\n', a->trace);
    fflush(a->trace);
}

/* ------------------------------------------------------------ undo */

void app_clear_stack(snap_t **s, int *n)
{
    for (int i = 0; i < *n; i++)
        free(s[i]);
    *n = 0;
}

static snap_t *snapshot(const app_t *a, err_t *e)
{
    snap_t *s = malloc(sizeof *s);
    if (!s) {
        err_set(e, SO_ERR_RUN, "out of memory for the undo step: nothing changed");
        return NULL;
    }
    s->c = *a->c;
    memcpy(s->level, a->level, sizeof s->level);
    memcpy(s->path, a->path, sizeof s->path);
    s->stamp = a->stamp;
    s->file_step = false;
    return s;
}

int app_push_undo(app_t *a, err_t *e)
{
    snap_t *s = snapshot(a, e);
    if (!s)
        return SO_ERR_RUN;
    if (a->nundo == MAX_UNDO) {
        free(a->undo[0]);
        memmove(a->undo, a->undo + 1, sizeof(snap_t *) * (MAX_UNDO - 1));
        a->nundo--;
    }
    a->undo[a->nundo++] = s;
    app_clear_stack(a->redo, &a->nredo);
    a->dirty = true;
    return SO_OK;
}

int app_push_undo_file(app_t *a, err_t *e)
{
    int rc = app_push_undo(a, e);
    if (!rc)
        a->undo[a->nundo - 1]->file_step = true;
    return rc;
}

static bool same_stamp(const app_file_stamp_t *x, const app_file_stamp_t *y)
{
    return x->known == y->known && x->dev == y->dev && x->ino == y->ino && x->size == y->size &&
           x->mtime_s == y->mtime_s && x->mtime_ns == y->mtime_ns;
}

/* Whether the state is the one last saved or loaded: the same case, levels,
 * file and version of it (its stamp). */
static bool at_saved(const app_t *a)
{
    const snap_t *s = a->saved;
    return s && !memcmp(&s->c, a->c, sizeof s->c) && !memcmp(s->level, a->level, sizeof s->level) &&
           !strcmp(s->path, a->path) && same_stamp(&s->stamp, &a->stamp);
}

bool app_modified(const app_t *a)
{
    return a->dirty && !at_saved(a);
}

void app_mark_saved(app_t *a)
{
    app_file_stamp(a);
    free(a->saved);
    a->saved = snapshot(a, &(err_t){0}); /* NULL without memory: modified after any undo */
    a->dirty = false;
}

/* Undo or redo: the state now goes onto the other stack (the oldest there
 * makes room), the newest of from comes back. */
static reaction_t restore(app_t *a, snap_t **from, int *nfrom, snap_t **to, int *nto,
                          const char *what)
{
    if (*nfrom == 0) {
        app_say(a, true, "nothing to %s", what);
        return REACT_DRAW;
    }
    err_t e = {0};
    snap_t *cur = snapshot(a, &e);
    if (!cur)
        return app_fail(a, &e);
    if (*nto == MAX_UNDO) {
        free(to[0]);
        memmove(to, to + 1, sizeof(snap_t *) * (MAX_UNDO - 1));
        (*nto)--;
    }
    to[(*nto)++] = cur;
    snap_t *s = from[--*nfrom];
    cur->file_step = s->file_step; /* redo gives the file opened back */
    bool moved = s->file_step && strcmp(a->path, s->path) != 0;
    *a->c = s->c;
    memcpy(a->level, s->level, sizeof a->level);
    if (s->file_step) {
        memcpy(a->path, s->path, sizeof a->path);
        a->stamp = s->stamp;
    }
    free(s);
    a->dirty = true; /* app_modified compares with the state saved */
    if (moved)
        app_say(a, false, "%s done: the case of %s again", what,
                a->path[0] ? a->path : "the built-in default");
    else
        app_say(a, false, "%s done", what);
    return REACT_EVAL; /* the restored case may have fewer rows: the loop clamps */
}

reaction_t app_undo(app_t *a)
{
    return restore(a, a->undo, &a->nundo, a->redo, &a->nredo, "undo");
}

reaction_t app_redo(app_t *a)
{
    return restore(a, a->redo, &a->nredo, a->undo, &a->nundo, "redo");
}

bool app_compared(const app_t *a, int level[CASE_NVARS], const char **name)
{
    if (a->cmp_own) {
        memcpy(level, a->cmp_level, sizeof a->cmp_level);
        *name = a->cmp_name;
        return true;
    }
    int k = case_find_design(a->c, a->c->reference_design);
    if (k < 0)
        return false;
    memcpy(level, a->c->design[k].level, sizeof a->c->design[k].level);
    *name = a->c->design[k].name;
    return true;
}

void app_evaluate_reference(app_t *a)
{
    int level[CASE_NVARS];
    const char *name;
    design_t ref;
    a->ref_ok = app_compared(a, level, &name) &&
                case_design_from_levels(a->c, level, &ref, NULL) == SO_OK &&
                evaluate_quasi_static(a->c, &ref, &a->ref_qs, NULL) == SO_OK;
}

/* Quasi-static verdict now; eps_PSD requested from the worker. */
void app_evaluate(app_t *a)
{
    err_t e = {0};
    a->qs_ok = case_design_from_levels(a->c, a->level, &a->d, &e) == SO_OK &&
               evaluate_quasi_static(a->c, &a->d, &a->qs, &e) == SO_OK;
    if (!a->qs_ok)
        snprintf(a->qs_err, sizeof a->qs_err, "%.511s", e.msg);
    app_evaluate_reference(a);
    a->psd_seq++;
    a->psd_current = false;
    if (a->qs_ok)
        jobs_psd_request(a->jobs, a->c, &a->d, a->psd_seq);
}

/* ------------------------------------------------------------ background */

reaction_t app_robust_start(app_t *a)
{
    if (!a->qs_ok) {
        app_say(a, true, "robust yield: the design does not evaluate");
        return REACT_DRAW;
    }
    int rc = jobs_robust_request(a->jobs, a->c, &a->d, a->robust_req + 1);
    if (rc) {
        if (rc < 0)
            app_say(a, true, "robust yield: one is still running");
        else
            app_say(a, true, "robust yield: its thread could not start: %s", strerror(rc));
        return REACT_DRAW;
    }
    a->robust_req++;
    a->robust_for = a->psd_seq;
    a->robust_have = false;
    app_say(a, false, "robust yield: %d samples of the tolerances", JOBS_ROBUST_SAMPLES);
    return REACT_PLOT; /* the envelope says it is computing */
}

const robust_result_t *app_robust_current(const app_t *a)
{
    bool fresh = a->robust_have && a->robust.ok && a->robust_for == a->psd_seq;
    return fresh ? &a->robust.r : NULL;
}

/* ------------------------------------------------------------ prompts */

void app_prompt(app_t *a, const char *label, const char *initial, app_answer_fn done, void *ctx)
{
    a->editing = true;
    snprintf(a->edit_label, sizeof a->edit_label, "%s", label);
    line_edit_set(&a->edit, initial);
    a->edit_done = done;
    a->edit_ctx = ctx;
    a->edit_hint[0] = '\0';
    a->edit_paths = false;
    int k = 0;
    while (k < a->nhist && strcmp(a->hist[k].label, label))
        k++;
    if (k == a->nhist) { /* a new prompt: a free slot, or the one used longest ago */
        k = a->nhist < APP_HIST_N ? a->nhist++ : 0;
        if (k == 0 && a->nhist == APP_HIST_N) {
            memmove(&a->hist[0], &a->hist[1], sizeof a->hist[0] * (APP_HIST_N - 1));
            k = APP_HIST_N - 1;
        }
        snprintf(a->hist[k].label, sizeof a->hist[k].label, "%s", label);
        a->hist[k].h.n = 0;
    }
    line_edit_attach_history(&a->edit, &a->hist[k].h);
}

void app_prompt_paths(app_t *a)
{
    a->edit_paths = true;
}

void app_prompt_hint(app_t *a, const char *hint)
{
    snprintf(a->edit_hint, sizeof a->edit_hint, "%s", hint);
}

void app_confirm(app_t *a, const char *question, app_answer_fn yes, void *ctx, const char *arg)
{
    a->confirm_fn = yes;
    a->confirm_ctx = ctx;
    snprintf(a->confirm_arg, sizeof a->confirm_arg, "%s", arg);
    a->confirm_no[0] = '\0';
    app_say(a, true, "%s (y = yes, n = no)", question);
}

void app_confirm_no(app_t *a, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a->confirm_no, sizeof a->confirm_no, fmt, ap);
    va_end(ap);
}

/* ------------------------------------------------------------ drawing */

int app_attr_series(const app_t *a, int s)
{
    if (a->mono)
        return s == 1 ? A_BOLD : s == 3 ? A_UNDERLINE : 0;
    /* six colours; the overlays after the six series are bold (and have
     * their own glyphs, plots.h) */
    return COLOR_PAIR(C_SERIES + s % 6) | (s >= 6 ? A_BOLD : 0);
}

int app_attr_bad(const app_t *a)
{
    return a->mono ? A_REVERSE | A_BOLD : COLOR_PAIR(C_BAD) | A_BOLD;
}

/* Text clipped before the last column: a line never wraps onto the next. */
void app_print(int y, int x, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    int room = COLS - 1 - x;
    if (y < 0 || y >= LINES || room <= 0)
        return;
    /* clip at room characters, not bytes (σ, ± are two bytes in UTF-8; each
     * character the screens print is one column wide) */
    size_t at = 0, len = strlen(buf);
    mblen(NULL, 0);
    for (int cols = 0; cols < room && at < len; cols++) {
        int b = mblen(buf + at, len - at);
        at += b > 0 ? (size_t)b : 1;
    }
    mvaddnstr(y, x, buf, (int)at);
}

/* app_print's room from column x: to the last column but one */
static int wrap_width(int x)
{
    return COLS - 1 - x > 0 ? COLS - 1 - x : 1;
}

int app_wrap_count(int x, const char *text)
{
    return text_wrap_count(text, wrap_width(x));
}

int app_print_wrap(int y, int x, int max, const char *text)
{
    int w = wrap_width(x), n = text_wrap_count(text, w), used = n < max ? n : max;
    for (int k = 0; k < used; k++) {
        size_t off, len;
        text_wrap_line(text, w, k, &off, &len);
        const char *line = text + off;
        bool more = k == used - 1 && n > used && w > 4;
        if (more) { /* the rest wrapped again with room for the mark: cut at a space */
            text_wrap_line(line, w - 4, 0, &off, &len);
            line += off;
        }
        mvaddnstr(y + k, x, line, (int)len);
        if (more)
            addstr(" ...");
    }
    return used;
}

void app_fmt_fit(char *buf, size_t n, double v, int width)
{
    for (int digits = 3; digits >= 1; digits--)
        if (snprintf(buf, n, "%.*g", digits, v) <= width)
            return;
    /* not even one digit and its exponent: say so rather than cut it */
    snprintf(buf, n, "%.*s", width > 0 ? width : 0, "########");
}

char app_spinner(const app_t *a)
{
    return "|/-\\"[a->spin % 4];
}

/* ------------------------------------------------------------ plots */

void app_blit(app_t *a, plot_t *p, int y, int x)
{
    for (int r = 0; r < plot_height(p); r++) {
        const char *s = plot_row(p, r);
        move(y + r, x);
        for (int c = 0; c < plot_width(p) && *s; c++) {
            int len = (int)utf8_len(s);
            int ser = plot_cell_series(p, r, c);
            if (ser >= 0)
                attron(app_attr_series(a, ser));
            addnstr(s, len);
            if (ser >= 0)
                attroff(app_attr_series(a, ser));
            s += len;
        }
    }
}

/* Monochrome plots draw every series with its own glyph (braille dots of
 * different series would look alike without colour). */
plot_t *app_new_plot(const app_t *a, int w, int h, err_t *e)
{
    plot_t *p = plot_create(w, h, a->ascii || a->mono ? PLOT_ASCII : PLOT_BRAILLE);
    if (!p)
        err_set(e, SO_ERR_RUN, "out of memory for a %dx%d plot", w, h);
    return p;
}

/* The reference point (eq. 9) for an m-objective front whose eps_PSD is from
 * record_s, as the CLI's rank computes it: the case's (dp_reference_point: a
 * named design's own objectives, eps_PSD by the rig at the front's record —
 * a refined front's long one, found by review) or, with rank_vs_design, the
 * Design screen's design's the same way (dp_design_point: the screen's own
 * eps_PSD is from the case's record, and a refined front's #19 ranked from
 * #19 was not 0 from itself); kept until the case, the record or that design
 * changes. */
static const double *reference_point(app_t *a, int m, double record_s)
{
    bool design = a->rank_vs_design;
    if (a->rank_case && a->rank_m == m && a->rank_record == record_s && a->rank_design == design &&
        (!design || !memcmp(a->rank_level, a->level, sizeof a->rank_level)) &&
        !memcmp(a->rank_case, a->c, sizeof *a->c))
        return a->rank_ok ? a->rank_p0 : NULL;
    if (!a->rank_case && !(a->rank_case = malloc(sizeof *a->rank_case))) {
        app_say(a, true, "ranking: out of memory (ranked from utopia)");
        return NULL;
    }
    *a->rank_case = *a->c;
    a->rank_m = m;
    a->rank_record = record_s;
    a->rank_design = design;
    memcpy(a->rank_level, a->level, sizeof a->rank_level);
    err_t e = {0};
    a->rank_ok = (design ? dp_design_point(a->c, a->level, m, record_s, a->rank_p0, &e)
                         : dp_reference_point(a->c, m, record_s, a->rank_p0, &e)) == SO_OK;
    if (!a->rank_ok)
        app_say(a, true, "ranking: %s (ranked from utopia)", e.msg);
    return a->rank_ok ? a->rank_p0 : NULL;
}

void app_front_results(app_t *a, dp_results_t *r)
{
    const opt_status_t *o = a->opt;
    const preference_params_t *pr = &a->c->preferences;
    memset(r, 0, sizeof *r);
    r->c = a->c;
    r->m = o->m ? o->m : 2;
    r->n = o->n;
    r->x = o->x;
    r->f = o->f;
    r->g = o->g;
    r->psd_record_s = o->psd_record_s; /* pareto.csv says which record eps_PSD is from */
    r->minkowski_c = pr->minkowski_c;
    r->normalize = pr->normalize;
    r->weight[0] = pr->weight_total_discs;
    r->weight[1] = pr->weight_distinct_thickness;
    r->weight[2] = pr->weight_fatigue_life;
    const double *p0 = reference_point(a, r->m, o->psd_record_s);
    if (p0)
        memcpy(r->p0, p0, sizeof r->p0);
}

void app_rank_front(app_t *a)
{
    a->nrank = 0;
    if (a->opt->n == 0)
        return;
    dp_results_t r;
    app_front_results(a, &r);
    err_t e = {0};
    if (dp_rank(&r, a->dist, a->score, a->order, &e)) {
        a->nrank = 0; /* no order to show */
        app_say(a, true, "%s", e.msg);
        return;
    }
    a->nrank = a->opt->n;
}

static app_file_stamp_t stamp_of(const char *path)
{
    struct stat st;
    app_file_stamp_t s = {0};
    if (path[0] && stat(path, &st) == 0)
        s = (app_file_stamp_t){true,
                               (unsigned long long)st.st_dev,
                               (unsigned long long)st.st_ino,
                               (unsigned long long)st.st_size,
                               (long long)st.st_mtim.tv_sec,
                               (long long)st.st_mtim.tv_nsec};
    return s;
}

void app_file_stamp(app_t *a)
{
    a->stamp = stamp_of(a->path);
}

bool app_file_changed(const app_t *a)
{
    app_file_stamp_t now = stamp_of(a->path);
    const app_file_stamp_t *was = &a->stamp;
    return was->known && now.known && !same_stamp(&now, was);
}

void app_load_design_of_case(app_t *a)
{
    int k = case_find_design(a->c, APP_SAVED_DESIGN);
    if (k < 0)
        k = case_find_design(a->c, a->c->reference_design);
    memcpy(a->level, a->c->design[k < 0 ? 0 : k].level, sizeof a->level);
}

int app_edit_fields(app_t *a, int n, const int *field, const char *const *text)
{
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    if (!c) {
        err_set(&e, SO_ERR_RUN, "out of memory: not changed");
        app_fail(a, &e);
        return e.code;
    }
    *c = *a->c;
    int rc = SO_OK;
    for (int i = 0; i < n && !rc; i++)
        rc = case_io_field_parse(c, field[i], text[i], &e);
    if (!rc)
        rc = case_io_validate(c, &e);
    /* the value it had: no edit, no undo step, not modified (found by
     * review: Enter on a prompt as prefilled said "updated") */
    bool same = !rc && memcmp(c, a->c, sizeof *c) == 0;
    if (!rc && !same)
        rc = app_push_undo(a, &e);
    if (rc) {
        app_fail(a, &e);
    } else if (same) {
        app_say(a, false, "unchanged");
    } else {
        *a->c = *c;
        app_say(a, false, "updated");
    }
    free(c);
    return rc;
}

int app_edit_field(app_t *a, int field, const char *text)
{
    return app_edit_fields(a, 1, &field, &text);
}

void app_about(const app_t *a, const char *sub, bool front, char *buf, size_t n)
{
    char design[64] = "", settings[160] = "";
    if (front) /* as optimize's: the settings that determine the front */
        snprintf(settings, sizeof settings, "population %d, generations %d, objectives %d",
                 a->opt->settings.population, a->opt->settings.generations,
                 a->opt->m ? a->opt->m : 2);
    else
        snprintf(design, sizeof design, "[%d %d %d %d %d %d]", a->level[0], a->level[1],
                 a->level[2], a->level[3], a->level[4], a->level[5]);
    dp_records_about_t ab = {sub,
                             a->path,
                             a->c,
                             front ? NULL : design,
                             front ? a->opt->settings.seed : -1,
                             front ? settings : NULL,
                             NULL,
                             0};
    if (dp_records_about_text(&ab, buf, n, NULL))
        buf[0] = '\0';
}

/* A finished run's front is kept without asking (issue 12 "work never
 * lost"): pareto.csv, ranked as the Pareto screen ranks, and result.cfg in
 * a new results directory shockopt-tui-YYYYmmdd-HHMMSS[-N] in the current
 * directory, as `shockopt optimize` keeps its shockopt-run. */
void app_autosave_front(app_t *a)
{
    char dir[sizeof a->autosave - 16];
    dp_results_t r;
    app_front_results(a, &r);
    char comment[4096];
    app_about(a, "tui optimize", true, comment, sizeof comment);
    r.comment = comment;
    err_t e = {0};
    if (run_dir_save_front("shockopt-tui", &r, "top-ranked design of a TUI run", dir, sizeof dir,
                           &e)) {
        app_say(a, true, "front not saved: %s", e.msg);
        return;
    }
    snprintf(a->autosave, sizeof a->autosave, "%s", dir);
}

/* ------------------------------------------------------------ runs */

/* The case of the run in dir into c, its file into path: result.cfg (the
 * case with the run's top design), else the case file the run read. */
static int run_case_of(const char *dir, case_t *c, char *path, size_t n, err_t *e)
{
    runs_progress_t p;
    snprintf(path, n, "%s/%s", dir, run_file_name(RUN_FILE_RESULT));
    if (access(path, F_OK) == 0)
        return case_io_load_file(path, c, e);
    if (runs_progress_read(dir, &p, e))
        return SO_ERR_INPUT;
    snprintf(path, n, "%.*s", (int)n - 1, p.case_path); /* shown; the load takes it whole */
    return case_io_load(p.case_path[0] ? p.case_path : NULL, c, e);
}

static bool same_space(const case_t *x, const case_t *y)
{
    for (int j = 0; j < CASE_NVARS; j++)
        if (x->levels[j].n != y->levels[j].n ||
            memcmp(x->levels[j].value, y->levels[j].value, sizeof(double) * (size_t)x->levels[j].n))
            return false;
    return true;
}

/* A live process holds dir's run lock. */
static bool lock_held(const char *dir)
{
    run_lock_info_t info;
    run_lock_state_t st;
    return run_lock_probe(dir, &info, &st, NULL) == SO_OK && st == RUN_LOCK_HELD;
}

/* Whether dir is a run's directory: its progress.cfg there and readable;
 * otherwise said, naming dir and what is missing. */

static bool is_run_dir(app_t *a, const char *dir, bool resume)
{
    struct stat st;
    char path[RUNS_PATH_MAX + 64];
    const char *none = resume ? "nothing resumed" : "nothing loaded";
    runs_progress_t p;
    err_t e = {0};
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        app_say(a, true, "%s: no such directory (the run's files are gone?): %s", dir, none);
    else if (run_dir_path(dir, RUN_FILE_PROGRESS, path, sizeof path, &e))
        app_say(a, true, "%s: %s", e.msg, none);
    else if (access(path, F_OK) != 0 && lock_held(dir))
        /* a run still setting up (its baseline, its ranks) has no progress
         * yet: not "not a run" (found by review) */
        app_say(a, true,
                "%s is starting (its run holds the lock, no %s yet): try again in a moment "
                "(%s)",
                dir, run_file_name(RUN_FILE_PROGRESS), none);
    else if (access(path, F_OK) != 0)
        app_say(a, true, "%s has no %s: not a run, or its files are gone (%s)", dir,
                run_file_name(RUN_FILE_PROGRESS), none);
    else if (runs_progress_read(dir, &p, &e))
        app_say(a, true, "%s: %s", e.msg, none);
    else
        return true;
    return false;
}

reaction_t app_attach_run(app_t *a, const char *dir, bool take_case, bool resume)
{
    err_t e = {0};
    char path[1200];
    if (!is_run_dir(a, dir, resume))
        return REACT_DRAW; /* nothing changed: the run shown before stays */
    case_t *c = malloc(sizeof *c);
    reaction_t r = REACT_RANK;
    if (!c)
        return app_fail(a, &(err_t){.msg = "out of memory"});
    bool own = run_case_of(dir, c, path, sizeof path, &e) == SO_OK;
    if (own && (take_case || !same_space(c, a->c))) {
        if (app_modified(a)) {
            free(c);
            app_say(a, true,
                    "the run's case is another design space: save or undo the edits "
                    "first (S, u), then attach");
            return REACT_DRAW;
        }
        if (app_push_undo_file(a, &e)) {
            free(c);
            return app_fail(a, &e);
        }
        *a->c = *c;
        snprintf(a->path, sizeof a->path, "%.511s", path);
        app_load_design_of_case(a);
        app_mark_saved(a);
        r = REACT_EVAL;
    }
    /* a run whose case is not found is read with this one's */
    const case_t *reads = own ? c : a->c;
    int rc = resume ? follow_resume(a->follow, a->runs_folder, dir, reads, own, &e)
                    : follow_attach(a->follow, dir, reads, own, &e);
    free(c);
    if (rc)
        return app_fail(a, &e);
    a->autosave[0] = '\0';
    app_say(a, false, "%s %s%s", resume ? "resuming" : "attached to", dir,
            r & REACT_EVAL ? " (its case loaded)" : "");
    return r;
}
