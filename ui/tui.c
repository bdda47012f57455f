/* tui — the loop of the terminal UI: input and the worker threads' answers
 * become reactions (reaction.h), applied once, then at most one frame is
 * drawn; nothing is drawn when nothing changed. */
#include "tui.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "app.h"
#include "case_io.h"
#include "files.h"
#include "keymap.h"
#include "runs.h"
#include "screen.h"
#include "text_wrap.h"

/* SIGHUP (the terminal or the connection gone) and SIGTERM: the loop ends
 * and writes the unsaved edits to a recovery file (files.h); a run goes on,
 * a process of its own.  A handler reaches static storage only: the signal
 * and the wake pipe's end that makes the loop look at once. */
static volatile sig_atomic_t hung_up;
static int hangup_wake = -1;

static void on_hangup(int sig)
{
    hung_up = sig;
    char b = 1;
    ssize_t r = hangup_wake >= 0 ? write(hangup_wake, &b, 1) : 0; /* a full pipe wakes it too */
    (void)r;
}

typedef struct {
    app_t *a;
    screen_set_t set;
    bool quit, curses;
    long frames, said; /* frames drawn; a->said at the last one */
    bool recover;      /* quit with unsaved edits where no question could be seen */
    double drawn_at;   /* now_s() of the last frame */
} tui_t;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The header's right part: the followed run's progress, the other runs
 * going.  A run's progress changes it at most TUI_HEADER_HZ times a second
 * (over SSH every change costs bytes: issue 20 item 7); anything else at
 * once. */
#define TUI_HEADER_HZ 10.0
static void header_right(app_t *a, char *right, size_t n)
{
    int others = a->runs_going - (a->opt->running ? 1 : 0);
    char more[32] = "";
    if (others > 0 && a->opt->running)
        snprintf(more, sizeof more, " +%d", others);
    else if (others > 0)
        snprintf(more, sizeof more, "%d run%s going (J)", others, others == 1 ? "" : "s");
    if (a->opt->running && a->opt->refining)
        snprintf(right, n, " refining %d/%d %c%s ", a->opt->refine_done, a->opt->refine_total,
                 app_spinner(a), more);
    else if (a->opt->running && !strcmp(a->opt->status, "starting")) /* its process sets up */
        snprintf(right, n, " starting the run %c%s ", app_spinner(a), more);
    else if (a->opt->running)
        snprintf(right, n, " optimizing gen %d %c%s ", a->opt->progress.generation, app_spinner(a),
                 more);
    else if (more[0])
        snprintf(right, n, " %s ", more);
    else
        right[0] = '\0';
    double t = now_s();
    bool live = a->opt->running && a->head_live;
    if (live && strcmp(right, a->head_shown) && t - a->head_at < 1.0 / TUI_HEADER_HZ) {
        snprintf(right, n, "%s", a->head_shown); /* the last one stays a little */
        return;
    }
    if (strcmp(right, a->head_shown))
        a->head_at = t;
    a->head_live = a->opt->running;
    snprintf(a->head_shown, sizeof a->head_shown, "%s", right);
}

/* The header: screen, case path (its start cut with "..." when it does not
 * fit), the operating oil temperature, design levels and, at the right, the
 * running optimization; never wider than the terminal. */
static void draw_header(app_t *a, const char *screen)
{
    char right[64], tail[96], path[600];
    header_right(a, right, sizeof right);
    char oil[32]; /* the operating oil temperature, where the line has room for it */
    snprintf(oil, sizeof oil, " | oil %.0f K", a->c->fluid.temperature);
    int fixed = 0;
    for (int with_oil = 1; with_oil >= 0; with_oil--) {
        snprintf(tail, sizeof tail, "%s%s | design [%d %d %d %d %d %d]",
                 app_modified(a) ? " (modified)" : "", with_oil ? oil : "", a->level[0],
                 a->level[1], a->level[2], a->level[3], a->level[4], a->level[5]);
        fixed = 1 + (int)strlen("shockopt  | ") + (int)strlen(screen) + (int)strlen(tail) +
                (int)strlen(right) + 1;
        if (COLS - fixed > 3)
            break;
    }
    const char *p = a->path[0] ? a->path : "built-in paper case";
    int room = COLS - fixed, len = (int)strlen(p);
    /* the run's status has its own place at the right: the left part fits
     * before it, giving up the path's start ("..."), then the path, then
     * "shockopt " (it drew "| desi optimizing gen 39" over the levels) */
    int avail = COLS - 2 - (int)strlen(right);
    char left[sizeof path + sizeof tail + 64];
    if (len > room && room >= 7)
        snprintf(path, sizeof path, "...%s", p + len - (room - 3));
    else
        snprintf(path, sizeof path, "%s", len > room ? "" : p);
    if (path[0])
        snprintf(left, sizeof left, "shockopt %s | %s%s", screen, path, tail);
    else if ((int)strlen("shockopt ") + (int)strlen(screen) + (int)strlen(tail) <= avail)
        snprintf(left, sizeof left, "shockopt %s%s", screen, tail);
    else
        snprintf(left, sizeof left, "%s%s", screen, tail);
    attron(a->mono ? A_REVERSE : COLOR_PAIR(C_HEAD));
    mvhline(0, 0, ' ', COLS);
    app_print(0, 1, "%s", left);
    if (right[0] && (int)strlen(right) < COLS - 2)
        mvaddstr(0, COLS - 1 - (int)strlen(right), right);
    attroff(a->mono ? A_REVERSE : COLOR_PAIR(C_HEAD));
}

/* Lines last..first (upwards from line y) of text wrapped at width from
 * column x, each line cleared first; at most max lines, the last of them
 * ending "... (m: whole)" when more would follow.  Returns the lines used. */
static int draw_wrapped_up(const char *text, int y, int x, int width, int max)
{
    int n = text_wrap_count(text, width), used = n < max ? n : max;
    for (int k = 0; k < used; k++) {
        size_t off, len;
        int line = y - (used - 1 - k);
        text_wrap_line(text, width, k, &off, &len);
        move(line, 0);
        clrtoeol();
        if (k == used - 1 && n > used) {
            size_t cut = text_wrap_bytes(text + off, width - 14); /* room for the mark */
            mvprintw(line, x, "%.*s... (m: whole)", (int)(cut < len ? cut : len), text + off);
        } else {
            mvprintw(line, x, "%.*s", (int)len, text + off);
        }
    }
    return used;
}

/* The prompt's label on the line above the key bar, its hint above it,
 * both whole: a label wider than half the line wraps in half the line's
 * columns (the editor keeps the other half), its last line before the
 * editor, the others above it; a long hint wraps above them.  Returns the
 * width of the label's part on the prompt line. */
static int draw_prompt(const app_t *a)
{
    int w = COLS / 2, n = text_wrap_count(a->edit_label, w);
    for (int k = 0; k < n - 1; k++) {
        size_t o, l;
        int y = LINES - 2 - (n - 1) + k;
        text_wrap_line(a->edit_label, w, k, &o, &l);
        move(y, 0);
        clrtoeol();
        mvprintw(y, 0, "%.*s", (int)l, a->edit_label + o);
    }
    if (a->edit_hint[0])
        draw_wrapped_up(a->edit_hint, LINES - 3 - (n - 1), 1, COLS - 2, 3);
    size_t off, len;
    text_wrap_line(a->edit_label, w, n - 1, &off, &len);
    mvprintw(LINES - 2, 0, "%.*s: ", (int)len, a->edit_label + off);
    return text_wrap_cols(a->edit_label + off, len);
}

/* The status line, whole: a message wider than the line wraps onto the
 * two lines above it (over the screen's last lines while it is shown);
 * longer ones end "... (m: whole)", the m log has all of it. */
static void draw_status(const app_t *a)
{
    if (!a->status[0])
        return;
    if (a->status_bad)
        attron(app_attr_bad(a));
    draw_wrapped_up(a->status, LINES - 2, 0, COLS - 1, 3);
    if (a->status_bad)
        attroff(app_attr_bad(a));
}

/* The screens do not fit: a notice is drawn in their place. */
static bool too_small(void)
{
    return COLS < MIN_W || LINES < MIN_H;
}

/* Keys wait while the terminal is too small now: its own size (TIOCGWINSZ),
 * not curses' COLS and LINES, which change only when the KEY_RESIZE queued
 * behind a key is read; a key typed just after the terminal grew would be
 * dropped otherwise (a probe of the monkey test under load was). */
static bool keys_wait(void)
{
    struct winsize w;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0 && w.ws_row > 0)
        return w.ws_col < MIN_W || w.ws_row < MIN_H;
    return too_small();
}

/* One frame: the header, the shown screen, the prompt or the status line,
 * the key bar; cause (key, job, tick, start) goes to the trace. */
static void draw(tui_t *t, const char *cause)
{
    app_t *a = t->a;
    app_trace(a, "frame %ld %s", ++t->frames, cause);
    t->drawn_at = now_s();
    t->said = a->said;
    erase();
    if (too_small()) {
        mvprintw(0, 0, "terminal too small: %dx%d", COLS, LINES);
        mvprintw(1, 0, "shockopt needs %dx%d", MIN_W, MIN_H);
        mvprintw(2, 0, "keys are ignored until then (q quits)");
        refresh();
        return;
    }
    screen_t *s = screen_set_current(&t->set);
    draw_header(a, s->ops->name);
    s->ops->draw(s, a);
    move(LINES - 2, 0);
    clrtoeol();
    if (a->editing) {
        int lw = draw_prompt(a);
        keymap_draw_bar(&t->set, a);
        line_edit_draw(&a->edit, LINES - 2, lw + 2, COLS - lw - 3);
        curs_set(1);
        refresh();
        return;
    }
    curs_set(0);
    draw_status(a);
    keymap_draw_bar(&t->set, a);
    refresh();
}

/* The answers of the worker threads since the last look. */
static reaction_t collect(app_t *a)
{
    reaction_t r = REACT_NONE;
    psd_result_t p;
    if (jobs_psd_result(a->jobs, &a->psd_seen, &p)) {
        if (p.seq == a->psd_seq) { /* older answers were superseded by newer edits */
            a->psd = p;
            a->psd_current = true;
            if (!p.ok)
                app_say(a, true, "eps_PSD failed: %s", p.error);
            r |= REACT_PLOT;
        }
    }
    long extra = jobs_psd_extra_version(a->jobs); /* the plots' other spectra */
    if (extra != a->psd_extra_seen) {
        a->psd_extra_seen = extra;
        r |= REACT_PLOT;
    }
    if (jobs_robust_result(a->jobs, &a->robust_seen, &a->robust)) {
        a->robust_have = a->robust.seq == a->robust_req;
        if (a->robust_have && !a->robust.ok)
            app_say(a, true, "robust yield failed: %s", a->robust.error);
        r |= REACT_PLOT;
    }
    if (jobs_long_result(a->jobs, &a->long_seen, &a->longrec)) {
        a->long_have = a->longrec.seq == a->long_req;
        if (a->long_have && !a->longrec.ok)
            app_say(a, true, "eps_PSD at the long record failed: %s", a->longrec.error);
        else if (a->long_have)
            app_say(a, false, "eps_PSD at the %g s record: %.4f", a->longrec.record_s,
                    a->longrec.eps);
        r |= REACT_DRAW;
    }
    if (jobs_sens_result(a->jobs, &a->sens_seen, a->sens)) {
        a->sens_have = a->sens->seq == a->sens_req;
        if (a->sens_have && !a->sens->ok)
            app_say(a, true, "sensitivity failed: %s", a->sens->error);
        else if (a->sens_have)
            app_say(a, false, "sensitivity done: Left/Right show the other outputs");
        r |= REACT_CLAMP;
    }
    bool was = a->opt->running;
    if (follow_status(a->follow, &a->opt_seen, a->opt)) {
        r |= REACT_RANK;
        /* a failed run's front stays in its directory; an empty one is no front */
        bool ended = was && !a->opt->running && a->opt->saw_running;
        if (was && !a->opt->running && a->opt->start_failed) /* kept in m, marked */
            app_say(a, true, "optimization not started: %s", a->opt->status);
        else if (ended && (a->opt->failed || a->opt->n == 0)) {
            app_say(a, a->opt->failed, "optimization: %s", a->opt->status);
        } else if (ended) {
            a->autosave[0] = '\0';
            app_autosave_front(a);
            if (a->autosave[0])
                app_say(a, false, "optimization: %s; front saved in %s/", a->opt->status,
                        a->autosave);
        }
    }
    return r;
}

/* A reaction, applied once with what it implies: a new evaluation re-ranks
 * and replots, a new ranking clamps the lists.  Returns whether a frame is
 * due. */
static bool apply(tui_t *t, reaction_t r)
{
    app_t *a = t->a;
    if (r & REACT_SHOW) {
        int i = screen_set_find(&t->set, REACT_SHOW_KEY(r));
        if (i >= 0)
            r |= REACT_FLAGS(screen_set_show(&t->set, a, i)) & ~(reaction_t)REACT_SHOW;
    }
    if (r & REACT_EVAL) {
        app_evaluate(a);
        r |= REACT_RANK | REACT_PLOT;
    }
    if (r & REACT_RANK) {
        app_rank_front(a);
        r |= REACT_CLAMP;
    }
    if (r & REACT_CLAMP)
        screen_set_clamp(&t->set, a);
    if (r & REACT_PLOT)
        a->plot_version++;
    if (r & REACT_REPAINT)
        clearok(curscr, TRUE);
    if (r & REACT_QUIT)
        t->quit = true;
    return (REACT_FLAGS(r) & ~(reaction_t)REACT_QUIT) != 0 || a->said != t->said;
}

/* Raw-enough curses: keys for Ctrl-C/S/Q, colours unless refused, the mouse. */
static void start_curses(app_t *a, bool mono)
{
    if (!getenv("ESCDELAY"))
        set_escdelay(25); /* Esc answers at once, even over SSH */
    initscr();
    raw(); /* Ctrl-C, Ctrl-S, Ctrl-Q arrive as keys (no signal, no XON/XOFF) */
    noecho();
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE);
    curs_set(0);
    /* NO_COLOR (no-color.org): present and not empty means no colours */
    const char *no_color = getenv("NO_COLOR");
    a->mono = mono || !has_colors() || (no_color && no_color[0]);
    if (!a->mono) {
        start_color();
        use_default_colors();
        init_pair(C_HEAD, COLOR_BLACK, COLOR_CYAN);
        init_pair(C_BAD, COLOR_RED, -1);
        init_pair(C_GOOD, COLOR_GREEN, -1);
        init_pair(C_BAR, COLOR_BLACK, COLOR_CYAN);
        static const short sc[6] = {COLOR_YELLOW,  COLOR_CYAN, COLOR_GREEN,
                                    COLOR_MAGENTA, COLOR_RED,  COLOR_BLUE};
        for (int i = 0; i < 6; i++)
            init_pair((short)(C_SERIES + i), sc[i], -1);
    }
    if (a->mouse) {
        /* presses and releases (ignored), no click resolution (mouseinterval
         * 0): with the release outside the mask ncurses swallowed the key
         * typed right after a click */
        mouseinterval(0);
        mmask_t m = BUTTON1_PRESSED | BUTTON1_RELEASED | BUTTON4_PRESSED;
#ifdef BUTTON5_PRESSED
        m |= BUTTON5_PRESSED;
#endif
        mousemask(m, NULL);
    }
}

/* The state, the case, the worker thread, the screens, the curses
 * terminal: everything the loop needs, or a message why not. */
static int tui_open(tui_t *t, const tui_options_t *args, err_t *e)
{
    app_t *a = t->a = calloc(1, sizeof *t->a);
    if (!a)
        return err_set(e, SO_ERR_RUN, "out of memory");
    a->wake[0] = a->wake[1] = -1;
    if (!(a->c = malloc(sizeof *a->c)) || !(a->opt = calloc(1, sizeof *a->opt)) ||
        !(a->sens = calloc(1, sizeof *a->sens)))
        return err_set(e, SO_ERR_RUN, "out of memory");
    if (case_io_load(args->case_path, a->c, e))
        return SO_ERR_INPUT;
    if (args->case_path)
        snprintf(a->path, sizeof a->path, "%.511s", args->case_path);
    if (pipe(a->wake) || fcntl(a->wake[1], F_SETFL, O_NONBLOCK) ||
        fcntl(a->wake[0], F_SETFL, O_NONBLOCK) || fcntl(a->wake[0], F_SETFD, FD_CLOEXEC) ||
        fcntl(a->wake[1], F_SETFD, FD_CLOEXEC))
        return err_set(e, SO_ERR_RUN, "the wake-up pipe: %s", strerror(errno));
    if (jobs_create(a->wake[1], &a->jobs, e))
        return e->code;
    if (!(a->follow = follow_create(a->wake[1])))
        return err_set(e, SO_ERR_RUN, "the run follower: out of memory");
    if (runs_folder(args->runs_dir, true, a->runs_folder, sizeof a->runs_folder, e))
        return SO_ERR_INPUT;
    hangup_wake = a->wake[1];
    struct sigaction sa = {0};
    sa.sa_handler = on_hangup;
    sigaction(SIGHUP, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    const char *trace = getenv("SHOCKOPT_TUI_TRACE");
    if (trace && trace[0] && !(a->trace = fopen(trace, "ae")))
        return err_set(e, SO_ERR_RUN, "SHOCKOPT_TUI_TRACE: %s: %s", trace, strerror(errno));
    if (screen_set_create(&t->set, screens, screens_count, keymap_nav, keymap_nnav, keymap_global,
                          keymap_nglobal, e))
        return SO_ERR_RUN;
    int start = screen_set_find(&t->set, SCREEN_START_KEY);
    t->set.cur = start >= 0 ? start : 0;
    a->ascii = args->ascii || strcmp(nl_langinfo(CODESET), "UTF-8");
    a->mouse = args->mouse;
    app_load_design_of_case(a);
    app_mark_saved(a); /* the case as opened: undone back to it, not modified */
    for (int i = 0; i < args->nruns && a->nextra < 16; i++)
        snprintf(a->extra_runs[a->nextra++], sizeof a->extra_runs[0], "%s", args->runs[i]);
    if (args->nruns) { /* without -c the run's own case reads its front */
        runs_status_t *st = malloc(sizeof *st);
        int bad = !st || runs_read(args->runs[0], st, e);
        free(st);
        if (bad)
            return SO_ERR_INPUT;
        app_attach_run(a, args->runs[0], !args->case_path, false);
        app_clear_stack(a->undo, &a->nundo); /* the case it opened on: nothing to undo */
    }
    app_evaluate(a);
    a->runs_going = runs_count_running(a->runs_folder);
    start_curses(a, args->mono);
    t->curses = true;
    if (!args->nruns)
        app_say(a, false, "F1 or ? for help; + / - change the selected variable");
    files_recovery_offer(a); /* edits a hang-up saved */
    return SO_OK;
}

/* Wait for a key or a worker's answer (briefly while work runs: the
 * spinners turn), apply what came, draw a frame when one is due. */
static void tui_loop(tui_t *t)
{
    app_t *a = t->a;
    const char *cause = "start";
    while (!t->quit && !hung_up) {
        if (cause)
            draw(t, cause);
        cause = NULL;
        struct pollfd pf[2] = {{STDIN_FILENO, POLLIN, 0}, {a->wake[0], POLLIN, 0}};
        bool busy = !a->psd_current || a->opt->running || jobs_robust_busy(a->jobs) ||
                    jobs_sens_busy(a->jobs) || jobs_long_busy(a->jobs);
        const screen_t *shown = screen_set_current(&t->set);
        double every = shown->ops->redraw_s ? shown->ops->redraw_s(shown, a) : 0.0;
        int wait_ms = busy ? 120 : 1000;
        if (every > 0 && every * 1000 < wait_ms)
            wait_ms = (int)(every * 1000);
        int n = poll(pf, 2, wait_ms);
        if (n > 0 && (pf[1].revents & POLLIN)) {
            char buf[64];
            ssize_t r = read(a->wake[0], buf, sizeof buf);
            (void)r;
        }
        if (apply(t, collect(a)))
            cause = "job";
        int ch;
        while ((ch = getch()) != ERR) {
            /* behind the notice a key would act on a screen no one sees
             * (found by review: + and d changed the design and deleted a
             * band row at 20x5): only a resize and ^L go through */
            if (ch != KEY_RESIZE && ch != 12 && keys_wait()) {
                /* the quit keys still quit (a terminal that cannot grow must
                 * not hold the program): unsaved edits go to the recovery
                 * file, as on a hang-up, since no question can be seen */
                if (ch == 'q' || ch == KEY_F(10) || ch == 3 || ch == 17) {
                    t->quit = true;
                    t->recover = app_modified(a);
                    break;
                }
                app_trace(a, "key %d ignored: terminal too small", ch);
                continue;
            }
            reaction_t r = keymap_key(&t->set, a, ch);
            app_trace(a, "key %d reaction %#x", ch, r);
            if (apply(t, r))
                cause = "key";
        }
        if (busy) {
            a->spin++;
            cause = cause ? cause : "tick";
        }
        if (every > 0 && now_s() - t->drawn_at >= every)
            cause = cause ? cause : "shown screen's own";
        if (now_s() - a->runs_checked >= 2.0) { /* runs of other terminals, started or ended */
            int going = runs_count_running(a->runs_folder);
            a->runs_checked = now_s();
            if (going != a->runs_going) {
                a->runs_going = going;
                cause = cause ? cause : "runs";
            }
        }
    }
}

static void tui_close(tui_t *t)
{
    app_t *a = t->a;
    if (!a)
        return;
    if (t->curses)
        endwin();
    char dir[1024] = "";
    if (a->follow)
        follow_dir(a->follow, dir, sizeof dir);
    if (a->opt && a->opt->running && dir[0]) /* q, a hang-up: the run is its own process */
        fprintf(stderr,
                "shockopt: the optimization goes on in the background: %s (shockopt runs "
                "show|stop|wait)\n",
                dir);
    screen_set_free(&t->set);
    follow_free(a->follow);
    jobs_free(a->jobs);
    if (a->wake[0] >= 0) {
        close(a->wake[0]);
        close(a->wake[1]);
    }
    if (a->trace)
        fclose(a->trace);
    app_clear_stack(a->undo, &a->nundo);
    app_clear_stack(a->redo, &a->nredo);
    free(a->saved);
    free(a->c);
    free(a->rank_case);
    free(a->sens);
    free(a->opt);
    free(a);
}

/* After a hang-up: the unsaved edits to the recovery file, said on stderr
 * (a terminal that is gone drops it; a log keeps it). */
static void save_recovery(tui_t *t)
{
    app_t *a = t->a;
    char path[1200], why[64];
    err_t e = {0};
    if (!app_modified(a))
        return;
    if (hung_up)
        snprintf(why, sizeof why, "signal %d", (int)hung_up);
    else
        snprintf(why, sizeof why, "quit in a terminal too small to ask");
    if (files_recovery_write(a, path, sizeof path, &e))
        fprintf(stderr, "shockopt: %s: the unsaved edits are lost: %s\n", why, e.msg);
    else
        fprintf(stderr,
                "shockopt: %s: the unsaved edits are in %s (offered on the next open of the "
                "case)\n",
                why, path);
}

int tui_main(const tui_options_t *args)
{
    setlocale(LC_ALL, "");
    tui_t t = {0};
    err_t e = {0};
    int rc = tui_open(&t, args, &e);
    if (rc == SO_OK)
        tui_loop(&t);
    if (rc == SO_OK && (hung_up || t.recover)) {
        if (t.curses)
            endwin();
        t.curses = false;
        save_recovery(&t);
    }
    tui_close(&t);
    struct sigaction sa = {0};
    sa.sa_handler = SIG_DFL;
    sigaction(SIGHUP, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    hangup_wake = -1;
    if (rc != SO_OK)
        fprintf(stderr, "shockopt: %s\n", e.msg);
    return rc == SO_OK && hung_up ? 128 + hung_up : rc;
}
