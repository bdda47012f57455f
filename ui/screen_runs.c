/* Runs screen (F8, J): every run of the runs folder and those given by
 * --run, with state (running, finished, stopped, failed, stale), case,
 * start, host, generation of total, best values and ETA, read from their
 * directories (study/runs.h) at most once a second; the selected run in
 * full below.  Enter attaches (its progress and front on Optimize and
 * Pareto), x stops it (SIGINT: it checkpoints and ends), r resumes a
 * stopped or stale optimization, l loads its front into Pareto, d deletes a
 * run that does not run, after a question. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "runs.h"
#include "screen.h"

typedef struct {
    screen_t base;
    runs_status_t *list;
    int n;
    double read_at; /* monotonic s of the last read (< 0: due) */
} runs_screen_t;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static bool listed(const runs_screen_t *r, const char *dir)
{
    struct stat a, b;
    for (int i = 0; i < r->n; i++)
        if (stat(r->list[i].dir, &a) == 0 && stat(dir, &b) == 0 && a.st_ino == b.st_ino &&
            a.st_dev == b.st_dev)
            return true;
    return false;
}

/* The folder's runs and --run's, read again. */
static void reread(runs_screen_t *r, app_t *a)
{
    free(r->list);
    r->list = NULL;
    r->n = 0;
    err_t e = {0};
    if (runs_list(a->runs_folder, &r->list, &r->n, &e))
        app_fail(a, &e);
    for (int i = 0; i < a->nextra; i++) {
        if (listed(r, a->extra_runs[i]))
            continue;
        runs_status_t *g = realloc(r->list, sizeof *g * (size_t)(r->n + 1));
        if (!g)
            break;
        r->list = g;
        if (runs_read(a->extra_runs[i], &r->list[r->n], NULL) == SO_OK)
            r->n++;
    }
    r->read_at = now_s();
    list_view_clamp(&r->base.list, r->n);
}

static void fini(screen_t *s)
{
    free(((runs_screen_t *)s)->list);
}

static reaction_t show(screen_t *s, app_t *a)
{
    reread((runs_screen_t *)s, a);
    return REACT_CLAMP;
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)a;
    return ((const runs_screen_t *)s)->n;
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)a;
    const runs_status_t *r = &((const runs_screen_t *)s)->list[i];
    snprintf(buf, n, "%s %s %s", r->name, runs_state_name(r->state), r->s.case_path);
}

/* ------------------------------------------------------------ drawing */

static void when(long long t, const char *fmt, char *buf, size_t n)
{
    time_t s = (time_t)t;
    struct tm tm;
    if (t <= 0 || !localtime_r(&s, &tm))
        snprintf(buf, n, "-");
    else
        strftime(buf, n, fmt, &tm);
}

static void fields(const runs_status_t *r, char *gen, char *best, char *eta, size_t n)
{
    const run_progress_t *p = &r->s.p;
    if (!r->have_progress)
        snprintf(gen, n, "-");
    else if (p->kind == RUN_ENUMERATE)
        snprintf(gen, n, "%.0f %%",
                 p->designs > 0 ? 100.0 * (double)p->evaluations / p->designs : 0.0);
    else
        snprintf(gen, n, "%d/%d", p->generation < 0 ? 0 : p->generation, p->generations);
    size_t k = (size_t)snprintf(best, n, "%s", p->front_size > 0 ? "" : "-");
    for (int j = 0; p->front_size > 0 && j < p->m && k < n; j++)
        k += (size_t)snprintf(best + k, n - k, "%s%.4g", j ? " " : "", p->best[j]);
    if (r->state != RUNS_RUNNING || !isfinite(p->eta) || p->eta < 0)
        snprintf(eta, n, "-");
    else if (p->eta < 100)
        snprintf(eta, n, "%.0f s", p->eta);
    else if (p->eta < 6000)
        snprintf(eta, n, "%.0f min", p->eta / 60);
    else
        snprintf(eta, n, "%.1f h", p->eta / 3600);
}

static const char *case_of(const runs_status_t *r)
{
    const char *p = r->s.case_path, *slash = strrchr(p, '/');
    return !r->have_progress ? "-" : !p[0] ? "built-in" : slash ? slash + 1 : p;
}

static const char *host_of(const runs_status_t *r)
{
    return r->lock.host[0] ? r->lock.host : r->s.host[0] ? r->s.host : "-";
}

/* The selected run in full: its lines into line[], each at column
 * DETAIL_X[k]; returns how many. */
enum { DETAIL_LINES = 5, DETAIL_N = 1200 };
static const int detail_x[DETAIL_LINES] = {1, 3, 3, 3, 3};

static int detail_text(const runs_status_t *r, char line[DETAIL_LINES][DETAIL_N])
{
    char gen[64], best[128], eta[32], t0[32], t1[32];
    fields(r, gen, best, eta, sizeof gen);
    when(r->s.started, "%Y-%m-%d %H:%M:%S", t0, sizeof t0);
    when(r->s.updated, "%H:%M:%S", t1, sizeof t1);
    const run_progress_t *p = &r->s.p;
    int n = 0;
    snprintf(line[n++], DETAIL_N, "%s", r->dir);
    if (!r->have_progress) { /* no progress.cfg: no kind, case or pid to tell (it said pid 0) */
        if (r->lock_state != RUN_LOCK_FREE) {
            when(r->lock.started, "%Y-%m-%d %H:%M:%S", t0, sizeof t0);
            snprintf(line[n++], DETAIL_N, "%s: %s pid %ld on host %s holds its lock, started %s",
                     runs_state_name(r->state), r->lock.command[0] ? r->lock.command : "a run",
                     r->lock.pid, host_of(r), t0);
        } else
            snprintf(line[n++], DETAIL_N, "%s: no progress.cfg%s%s", runs_state_name(r->state),
                     r->s.note[0] ? ": " : "", r->s.note);
        return n;
    }
    snprintf(line[n++], DETAIL_N, "%s %s, case %.800s, host %s, pid %ld, started %s, updated %s",
             p->kind == RUN_ENUMERATE ? "enumerate" : "optimize", runs_state_name(r->state),
             r->s.case_path[0] ? r->s.case_path : "built-in", host_of(r),
             r->lock.pid ? r->lock.pid : r->s.pid, t0, t1);
    char hv[32] = "";
    if (run_progress_has_hv(p))
        snprintf(hv, sizeof hv, ", HV %.4g", p->hv);
    snprintf(line[n++], DETAIL_N, "progress %s, %ld evaluations (%ld unique), front %d%s, ETA %s",
             gen, p->evaluations, p->unique, p->front_size, hv, eta);
    snprintf(line[n++], DETAIL_N, "best %s", best);
    if (r->state == RUNS_STALE) {
        const char *why = r->lock_state == RUN_LOCK_STALE_BOOT ? "ran before this boot"
                          : r->lock_state == RUN_LOCK_FREE     ? "ended without its last word"
                                                               : "is gone";
        char from[48] = ""; /* what the kill lost */
        if (r->have_checkpoint && r->s.checkpoint_generation >= 0)
            snprintf(from, sizeof from, " from generation %d", r->s.checkpoint_generation);
        snprintf(line[n++], DETAIL_N, "stale: pid %ld (host %s) %s%s%s",
                 r->lock.pid ? r->lock.pid : r->s.pid, host_of(r), why,
                 r->have_checkpoint ? "; r resumes it" : "; no checkpoint: start it again", from);
    } else if (r->s.note[0]) {
        snprintf(line[n++], DETAIL_N, "%s", r->s.note);
    }
    return n;
}

static void draw(screen_t *s, app_t *a)
{
    runs_screen_t *r = (runs_screen_t *)s;
    if (r->read_at < 0 || now_s() - r->read_at >= 1.0)
        reread(r, a);
    int going = 0;
    for (int i = 0; i < r->n; i++)
        going += r->list[i].state == RUNS_RUNNING;
    /* the header, the selected run's lines: wrapped where the width is
     * short (a long runs folder, case path or note), the table between
     * them giving the lines */
    char head[1200];
    snprintf(head, sizeof head,
             "Runs in %s: %d, %d running (Enter attach, x stop, r resume, l load, d delete)",
             a->runs_folder, r->n, going);
    int y = 1 + app_print_wrap(1, 1, 3, head);
    if (!r->n) {
        app_print_wrap(y + 1, 2, 2,
                       "No runs yet: s on the Optimize screen starts one (it outlives the TUI).");
        return;
    }
    bool wide = COLS >= 110; /* the best values fit in the table */
    app_print(y, 1, "%-24s %-8s %-10s %-11s %-6s %-7s %-6s%s", "name", "state", "case", "started",
              "host", "gen", "ETA", wide ? " best" : "");
    list_view_t *lv = &s->list;
    char detail[DETAIL_LINES][DETAIL_N];
    int nd = detail_text(&r->list[lv->sel < 0 || lv->sel >= r->n ? 0 : lv->sel], detail), dl = 0;
    for (int k = 0; k < nd; k++)
        dl += app_wrap_count(detail_x[k], detail[k]);
    /* the list to the line above the detail's, which end before the status line's */
    int h = LINES - 3 - dl - 1 - (y + 1);
    list_view_frame_t f = list_view_draw(lv, r->n, y + 1, h > 1 ? h : 1, 1);
    for (int i = lv->top, row = f.y; i < lv->top + f.count; i++, row++) {
        const runs_status_t *x = &r->list[i];
        char gen[64], best[128], eta[32], t0[32];
        fields(x, gen, best, eta, sizeof gen);
        when(x->s.started, "%m-%d %H:%M", t0, sizeof t0);
        if (i == lv->sel)
            attron(A_REVERSE);
        if (x->state == RUNS_STALE || x->state == RUNS_FAILED)
            attron(app_attr_bad(a));
        app_print(row, 1, "%-24.24s %-8s %-10.10s %-11s %-6.6s %-7s %-6s%s%s", x->name,
                  runs_state_name(x->state), case_of(x), t0, host_of(x), gen, eta, wide ? " " : "",
                  wide ? best : "");
        if (x->state == RUNS_STALE || x->state == RUNS_FAILED)
            attroff(app_attr_bad(a));
        if (i == lv->sel)
            attroff(A_REVERSE);
    }
    nd = detail_text(&r->list[lv->sel], detail); /* list_view_draw may have moved it */
    for (int k = 0, row = LINES - 3 - dl; k < nd && row < LINES - 3; k++)
        row += app_print_wrap(row, detail_x[k], LINES - 3 - row, detail[k]);
}

/* ------------------------------------------------------------ keys */

static const runs_status_t *selected(screen_t *s)
{
    runs_screen_t *r = (runs_screen_t *)s;
    return r->n ? &r->list[s->list.sel] : NULL;
}

/* The selected run followed (resumed first when resume), then the screen
 * of key shown; a refusal stays here with its message (found by review: l
 * on a directory without progress.cfg attached it, Pareto emptied). */
static reaction_t follow_selected(screen_t *s, app_t *a, bool resume, int key)
{
    const runs_status_t *r = selected(s);
    if (!r)
        return REACT_NONE;
    reaction_t got = app_attach_run(a, r->dir, false, resume);
    ((runs_screen_t *)s)->read_at = -1; /* what it found there shown */
    /* attached: REACT_RANK, or REACT_EVAL when the run's case was loaded
     * (found by review: the screen stayed on Runs then) */
    return got & (REACT_RANK | REACT_EVAL) ? got | REACT_SHOW_OF(key) : got;
}

/* Enter: follow it on Optimize (and Pareto). */
static reaction_t k_attach(screen_t *s, app_t *a, int key)
{
    (void)key;
    return follow_selected(s, a, false, 'O');
}

/* l: its front into Pareto (followed as Enter does, shown on Pareto). */
static reaction_t k_load(screen_t *s, app_t *a, int key)
{
    (void)key;
    return follow_selected(s, a, false, 'P');
}

static reaction_t k_stop(screen_t *s, app_t *a, int key)
{
    (void)key;
    const runs_status_t *r = selected(s);
    err_t e = {0};
    if (!r)
        return REACT_NONE;
    if (follow_stop_dir(r->dir, &e))
        return app_fail(a, &e);
    app_say(a, false, "%s: stopping (SIGINT: it checkpoints, writes its files and ends)", r->name);
    ((runs_screen_t *)s)->read_at = -1;
    return REACT_DRAW;
}

static reaction_t k_resume(screen_t *s, app_t *a, int key)
{
    (void)key;
    const runs_status_t *r = selected(s);
    if (!r)
        return REACT_NONE;
    if (r->state != RUNS_STOPPED && r->state != RUNS_STALE) {
        app_say(a, true, "%s is %s: only a stopped or stale run resumes", r->name,
                runs_state_name(r->state));
        return REACT_DRAW;
    }
    if (!r->have_checkpoint || r->s.p.kind == RUN_ENUMERATE) {
        app_say(a, true,
                "%s has no checkpoint (an enumeration, or stopped in its first "
                "generation): it cannot resume",
                r->name);
        return REACT_DRAW;
    }
    if (a->opt->running) {
        app_say(a, true, "the followed run is running: one at a time here (x stops it)");
        return REACT_DRAW;
    }
    return follow_selected(s, a, true, 'O');
}

static reaction_t delete_yes(app_t *a, void *ctx, const char *dir)
{
    int kept = 0;
    err_t e = {0};
    if (runs_delete(a->runs_folder, dir, &kept, &e))
        return app_fail(a, &e);
    if (kept)
        app_say(a, false, "%s: the run's files deleted; %d other file%s kept there", dir, kept,
                kept == 1 ? "" : "s");
    else
        app_say(a, false, "deleted %s", dir);
    reread(ctx, a);
    return REACT_CLAMP;
}

static reaction_t k_delete(screen_t *s, app_t *a, int key)
{
    (void)key;
    const runs_status_t *r = selected(s);
    if (!r)
        return REACT_NONE;
    if (r->state == RUNS_RUNNING) {
        app_say(a, true, "%s is running: x stops it first", r->name);
        return REACT_DRAW;
    }
    char q[1200];
    snprintf(q, sizeof q, "delete the %s run %s and its files?", runs_state_name(r->state),
             r->name);
    app_confirm(a, q, delete_yes, s, r->dir);
    return REACT_DRAW;
}

static const screen_key_t keys[] = {
    {'\n', "Enter", "attach: follow the run on Optimize and Pareto", NULL, k_attach},
    {KEY_ENTER, NULL, NULL, NULL, k_attach},
    {'x', "x", "stop the run (SIGINT: it checkpoints, writes its files, ends)", NULL, k_stop},
    {'r', "r", "resume a stopped or stale optimization (in the background)", NULL, k_resume},
    {'l', "l", "load the run's front into Pareto", NULL, k_load},
    {'d', "d", "delete a run that does not run (asks first)", NULL, k_delete},
};

static int init(screen_t *s, const screen_set_t *set, err_t *e)
{
    (void)set;
    (void)e;
    ((runs_screen_t *)s)->read_at = -1;
    return SO_OK;
}

/* The runs going change their progress.cfg whether this terminal follows
 * them or not: a redraw each second re-reads them while one runs (found by
 * review: an unfollowed run's row stood still until the count changed). */
static double redraw_s(const screen_t *s, const app_t *a)
{
    const runs_screen_t *r = (const runs_screen_t *)s;
    int going = a->runs_going;
    for (int i = 0; i < r->n; i++)
        going += r->list[i].state == RUNS_RUNNING;
    return going > 0 ? 1.0 : 0.0;
}

const screen_ops_t screen_runs = {
    .name = "Runs",
    .fkey = 8,
    .letter = 'J',
    .what = "Runs screen: the runs in the background, attach, stop, resume, load, delete",
    .size = sizeof(runs_screen_t),
    .init = init,
    .fini = fini,
    .show = show,
    .draw = draw,
    .redraw_s = redraw_s,
    .rows = rows,
    .row_text = row_text,
    .keys = SCREEN_KEYS(keys),
};
