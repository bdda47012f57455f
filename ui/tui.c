#include "tui.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case_io.h"
#include "damper.h"
#include "damper_problem.h"
#include "evaluate.h"
#include "fatigue.h"
#include "jobs.h"
#include "plot.h"

enum { SCR_HELP, SCR_DESIGN, SCR_BANDS, SCR_MODEL, SCR_OPT, SCR_PARETO, SCR_PLOTS, NSCR };
static const char *const screen_name[NSCR] = {"Help",     "Design", "Bands", "Model",
                                              "Optimize", "Pareto", "Plots"};
enum { PLOT_FORCE, PLOT_PSD, PLOT_STRESS, PLOT_SN, NPLOTS };
enum { C_HEAD = 1, C_BAD, C_GOOD, C_BAR, C_SERIES }; /* colour pairs; series from C_SERIES */
#define MAX_UNDO 64
#define MIN_W    80
#define MIN_H    24

typedef struct {
    case_t c;
    int level[CASE_NVARS];
} snap_t;

struct app;
typedef void (*edit_fn)(struct app *a, const char *text);

typedef struct app {
    case_t *c;
    char path[512];
    bool dirty;
    int level[CASE_NVARS];
    design_t d;
    eval_qs_t qs;
    bool qs_ok;
    char qs_err[512];
    /* background */
    int wake[2];
    jobs_t *jobs;
    long psd_seq, psd_seen;
    psd_result_t psd;
    bool psd_current;
    opt_settings_t opt_set;
    opt_status_t *opt;
    long opt_seen;
    /* Pareto ranking */
    int nrank;
    int order[JOBS_MAX_FRONT];
    double dist[JOBS_MAX_FRONT], score[JOBS_MAX_FRONT];
    int mink; /* 0: c = 1, 1: c = 2, 2: c = inf */
    bool rank_vs_design, normalize;
    double weight[3];
    /* UI state */
    int screen, sel[NSCR], col, top[NSCR], plot_kind;
    bool editing;
    char edit[160], edit_label[160];
    int edit_len;
    edit_fn edit_done;
    bool asking_quit;
    char status[512];
    bool status_bad;
    bool ascii, mono, mouse, quit;
    int spin;
    snap_t *undo[MAX_UNDO], *redo[MAX_UNDO];
    int nundo, nredo;
} app_t;

/* ------------------------------------------------------------ helpers */

static void say(app_t *a, bool bad, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void say(app_t *a, bool bad, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(a->status, sizeof a->status, fmt, ap);
    va_end(ap);
    a->status_bad = bad;
}

static void clear_stack(snap_t **s, int *n)
{
    for (int i = 0; i < *n; i++)
        free(s[i]);
    *n = 0;
}

static snap_t *snapshot(const app_t *a)
{
    snap_t *s = malloc(sizeof *s);
    if (s) {
        s->c = *a->c;
        memcpy(s->level, a->level, sizeof s->level);
    }
    return s;
}

/* Before every change: remember the state for undo; a new change drops redo. */
static void push_undo(app_t *a)
{
    snap_t *s = snapshot(a);
    if (!s)
        return;
    if (a->nundo == MAX_UNDO) {
        free(a->undo[0]);
        memmove(a->undo, a->undo + 1, sizeof(snap_t *) * (MAX_UNDO - 1));
        a->nundo--;
    }
    a->undo[a->nundo++] = s;
    clear_stack(a->redo, &a->nredo);
    a->dirty = true;
}

/* Quasi-static verdict now; eps_PSD requested from the worker. */
static void evaluate(app_t *a)
{
    err_t e = {0};
    a->qs_ok = case_design_from_levels(a->c, a->level, &a->d, &e) == SO_OK &&
               evaluate_quasi_static(a->c, &a->d, &a->qs, &e) == SO_OK;
    if (!a->qs_ok)
        snprintf(a->qs_err, sizeof a->qs_err, "%.511s", e.msg);
    a->psd_seq++;
    a->psd_current = false;
    if (a->qs_ok)
        jobs_psd_request(a->jobs, a->c, &a->d, a->psd_seq);
}

static void restore(app_t *a, snap_t **from, int *nfrom, snap_t **to, int *nto, const char *what)
{
    if (*nfrom == 0) {
        say(a, true, "nothing to %s", what);
        return;
    }
    snap_t *cur = snapshot(a);
    snap_t *s = from[--*nfrom];
    *a->c = s->c;
    memcpy(a->level, s->level, sizeof a->level);
    free(s);
    if (cur && *nto < MAX_UNDO)
        to[(*nto)++] = cur;
    else
        free(cur);
    a->dirty = true;
    evaluate(a);
    say(a, false, "%s done", what);
}

static void prompt(app_t *a, const char *label, const char *initial, edit_fn done)
{
    a->editing = true;
    snprintf(a->edit_label, sizeof a->edit_label, "%.159s", label);
    snprintf(a->edit, sizeof a->edit, "%.159s", initial);
    a->edit_len = (int)strlen(a->edit);
    a->edit_done = done;
}

static int attr_series(const app_t *a, int s)
{
    if (a->mono)
        return s == 1 ? A_BOLD : s == 3 ? A_UNDERLINE : 0;
    return COLOR_PAIR(C_SERIES + s % 6);
}

static int attr_bad(const app_t *a)
{
    return a->mono ? A_REVERSE | A_BOLD : COLOR_PAIR(C_BAD) | A_BOLD;
}

/* ------------------------------------------------------------ plots */

static void blit(app_t *a, plot_t *p, int y, int x)
{
    for (int r = 0; r < plot_height(p); r++) {
        const char *s = plot_row(p, r);
        move(y + r, x);
        for (int c = 0; c < plot_width(p) && *s; c++) {
            int len = ((unsigned char)*s & 0xE0) == 0xE0 ? 3 : 1;
            int ser = plot_cell_series(p, r, c);
            if (ser >= 0)
                attron(attr_series(a, ser));
            addnstr(s, len);
            if (ser >= 0)
                attroff(attr_series(a, ser));
            s += len;
        }
    }
}

/* A range around [lo, hi] with a margin, never empty (one point, equal values). */
static void pad_range(double *lo, double *hi)
{
    double span = *hi - *lo, mag = fmax(fabs(*lo), fabs(*hi));
    double pad = fmax(0.05 * span, fmax(0.02 * mag, 1e-12));
    *lo -= pad;
    *hi += pad;
}

/* Monochrome plots draw every series with its own glyph (braille dots of
 * different series would look alike without colour). */
static plot_t *new_plot(const app_t *a, int w, int h)
{
    return plot_create(w, h, a->ascii || a->mono ? PLOT_ASCII : PLOT_BRAILLE);
}

static int force_curve(const case_t *c, const design_t *d, double *v, double *f, int n)
{
    damper_t *dm = NULL;
    if (damper_create(c, d, &dm, NULL))
        return 0;
    int k = 0;
    for (int i = 0; i < n; i++) {
        damper_point_t p;
        double vi = -2.0 + 4.0 * i / (n - 1);
        if (damper_quasi_static(dm, vi, &p, NULL))
            continue;
        v[k] = vi;
        f[k++] = p.force;
    }
    damper_free(dm);
    return k;
}

static void plot_force(app_t *a, plot_t *p)
{
    double v[101], f[101], vr[101], fr[101];
    int n = force_curve(a->c, &a->d, v, f, 101);
    int ref = case_find_design(a->c, a->c->reference_design), nr = 0;
    design_t rd;
    if (ref >= 0 && !case_design_from_levels(a->c, a->c->design[ref].level, &rd, NULL))
        nr = force_curve(a->c, &rd, vr, fr, 101);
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
    double v[2][41], s[2][41], hi = a->c->constraints.max_stress * 1e-6;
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
                              : q.net.stress * 1e-6;
            }
        damper_free(dm);
    }
    plot_set_range(p, 0, 2.5, 0, hi * 1.1);
    double ax[2] = {0, 2.5}, ay[2] = {hi, hi}, ey[2];
    ey[0] = ey[1] = a->c->sn.endurance_stress * 1e-6;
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
        y[n++] = sig * 1e-6;
    }
    plot_set_title(p, "s-N curve with the design's critical disc");
    plot_set_labels(p, "log10 N [cycles]", "sigma [MPa]");
    plot_series(p, 0, "s-N", '*');
    plot_series(p, 1, "endurance", '-');
    plot_series(p, 2, "design", '@');
    plot_set_range(p, 3, 9, sn->endurance_stress * 0.8e-6, sn->endurance_stress * 1.9e-6);
    double ex[2] = {log10(sn->endurance_cycles), 9}, ey[2];
    ey[0] = ey[1] = sn->endurance_stress * 1e-6;
    plot_line(p, 1, ex, ey, 2);
    plot_line(p, 0, x, y, n);
    if (a->qs_ok)
        plot_mark(p, 2, isfinite(a->qs.life) ? log10(a->qs.life) : 8.95,
                  a->qs.critical_stress * 1e-6, '@');
}

/* ------------------------------------------------------------ screens */

static const char *const var_label[CASE_NVARS] = {
    "x1 compression disc thickness", "x2 compression disc count", "x3 rebound disc thickness",
    "x4 rebound disc count",         "x5 top-mount force factor", "x6 top-mount displacement"};

static void var_value(const app_t *a, int v, char *buf, size_t n)
{
    double val = a->c->levels[v].value[a->level[v] - 1];
    if (v == VAR_HC || v == VAR_HR)
        snprintf(buf, n, "%.3g mm", val * 1e3);
    else if (v == VAR_NC || v == VAR_NR)
        snprintf(buf, n, "%d discs", (int)lround(val));
    else
        snprintf(buf, n, "%.3g", val);
}

static void draw_design(app_t *a)
{
    int y = 2;
    mvprintw(y++, 1, "Design variables (eq. 15)     level      value");
    for (int v = 0; v < CASE_NVARS; v++, y++) {
        char val[32];
        var_value(a, v, val, sizeof val);
        if (v == a->sel[SCR_DESIGN])
            attron(A_REVERSE);
        mvprintw(y, 1, "%-30s %2d/%-2d  %-12s", var_label[v], a->level[v], a->c->levels[v].n, val);
        if (v == a->sel[SCR_DESIGN])
            attroff(A_REVERSE);
    }
    int x = 52;
    y = 2;
    if (!a->qs_ok) {
        attron(attr_bad(a));
        mvprintw(y, x, "evaluation failed");
        attroff(attr_bad(a));
        mvprintw(y + 1, x, "%.27s", a->qs_err);
    } else {
        const eval_qs_t *q = &a->qs;
        mvprintw(y++, x, "discs %d, thicknesses %d", a->d.discs[0] + a->d.discs[1],
                 a->d.thickness[0] == a->d.thickness[1] ? 1 : 2);
        mvprintw(y++, x, "eps_DF  = %.5g", q->eps_df);
        mvprintw(y++, x, "eps_S   = %.5g", q->eps_s);
        if (a->psd_current && a->psd.ok)
            mvprintw(y++, x, "eps_PSD = %.5g", a->psd.eps);
        else if (a->psd_current)
            mvprintw(y++, x, "eps_PSD failed");
        else
            mvprintw(y++, x, "eps_PSD %c computing", "|/-\\"[a->spin % 4]);
        /* both valves at the highest stress velocity; the critical one marked */
        int top = 0;
        for (int i = 1; i < q->n_stress_v; i++)
            if (a->c->objectives.stress_velocity[i] > a->c->objectives.stress_velocity[top])
                top = i;
        mvprintw(y++, x, "sigma %s%.0f/%s%.0f MPa", q->critical_valve == DIR_REBOUND ? "*r " : "r ",
                 q->stress[DIR_REBOUND][top] * 1e-6,
                 q->critical_valve == DIR_COMPRESSION ? "*c " : "c ",
                 q->stress[DIR_COMPRESSION][top] * 1e-6);
        if (isinf(q->life))
            mvprintw(y++, x, "life: endurance");
        else
            mvprintw(y++, x, "life %.3g cycles", q->life);
        if (!q->feasible)
            attron(attr_bad(a));
        mvprintw(y++, x, "%s", q->feasible ? "FEASIBLE" : "INFEASIBLE");
        if (!q->feasible)
            attroff(attr_bad(a));
    }
    y = 10;
    mvprintw(y++, 1, "v [m/s]  rebound F [N]   min    max       compression F [N]  min    max");
    for (int i = 0; i < CASE_MAX_BAND_ROWS && y < LINES - 3; i++, y++) {
        bool any = false;
        for (int k = 0; k < DIR_COUNT; k++) {
            if (i >= a->c->band[k].n)
                continue;
            any = true;
            const band_row_t *b = &a->c->band[k].row[i];
            int x0 = k ? 39 : 1;
            mvprintw(y, x0, "%-6.3g", b->velocity);
            if (a->qs_ok) {
                bool in = a->qs.in_band[k][i];
                if (!in)
                    attron(attr_bad(a));
                mvprintw(y, x0 + 8, "%7.1f%s", a->qs.band_force[k][i], in ? " " : "!");
                if (!in)
                    attroff(attr_bad(a));
            }
            mvprintw(y, x0 + 19, "%6.1f %6.1f", b->fmin, b->fmax);
        }
        if (!any)
            break;
    }
}

static void draw_bands(app_t *a)
{
    static const char *const col[] = {"v [m/s]", "min [N]", "nominal", "max [N]", "tol %"};
    mvprintw(2, 1, "%-12s %2s", "direction", "#");
    for (int j = 0; j < 5; j++)
        mvprintw(2, 17 + 11 * j, "%10s", col[j]);
    mvprintw(2, 72, "model");
    int row = 0, y = 3;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < a->c->band[k].n; i++, row++) {
            if (y >= LINES - 3)
                break;
            const band_row_t *b = &a->c->band[k].row[i];
            double v[5] = {b->velocity, b->fmin, b->fnom, b->fmax, b->tol_pct};
            mvprintw(y, 1, "%-12s %2d", direction_name((direction_t)k), i + 1);
            for (int j = 0; j < 5; j++) {
                bool cur = row == a->sel[SCR_BANDS] && j == a->col;
                if (cur)
                    attron(A_REVERSE);
                mvprintw(y, 17 + 11 * j, "%10.6g", v[j]);
                if (cur)
                    attroff(A_REVERSE);
            }
            if (a->qs_ok && i < a->qs.n_band[k]) {
                bool in = a->qs.in_band[k][i];
                if (!in)
                    attron(attr_bad(a));
                mvprintw(y, 72, "%6.0f%s", a->qs.band_force[k][i], in ? " " : "!");
                if (!in)
                    attroff(attr_bad(a));
            }
            y++;
        }
}

static void draw_model(app_t *a)
{
    int n = case_io_field_count(), h = LINES - 5;
    int *top = &a->top[SCR_MODEL], sel = a->sel[SCR_MODEL];
    if (sel < *top)
        *top = sel;
    if (sel >= *top + h)
        *top = sel - h + 1;
    const char *group = "";
    for (int i = *top, y = 2; i < n && y < LINES - 3; i++, y++) {
        case_field_info_t info;
        char val[64];
        case_io_field_info(i, &info);
        case_io_field_format(a->c, i, val, sizeof val);
        if (strcmp(group, info.group) || i == *top)
            mvprintw(y, 1, "%-12.12s", info.group);
        group = info.group;
        if (i == sel)
            attron(A_REVERSE);
        mvprintw(y, 14, "%-34.34s %12.12s %-8.8s", info.key, val, info.unit);
        if (i == sel)
            attroff(A_REVERSE);
        if (i == sel)
            mvprintw(LINES - 3, 1, "%.*s  allowed %s", COLS - 14, info.doc, info.range);
    }
}

static const char *const opt_field[] = {"population", "generations", "seed", "threads",
                                        "objectives"};

static void draw_opt(app_t *a)
{
    mvprintw(2, 1, "NSGA-II settings");
    for (int i = 0; i < 5; i++) {
        char v[64];
        switch (i) {
        case 0:
            snprintf(v, sizeof v, "%d", a->opt_set.population);
            break;
        case 1:
            snprintf(v, sizeof v, "%d", a->opt_set.generations);
            break;
        case 2:
            snprintf(v, sizeof v, "%lu", a->opt_set.seed);
            break;
        case 3:
            snprintf(v, sizeof v, "%d%s", a->opt_set.threads, a->opt_set.threads ? "" : " (all)");
            break;
        default:
            snprintf(v, sizeof v, "%s",
                     a->opt_set.with_psd ? "eps_DF, eps_PSD, eps_S" : "eps_DF, eps_S (no rig)");
            break;
        }
        if (i == a->sel[SCR_OPT])
            attron(A_REVERSE);
        mvprintw(3 + i, 3, "%-12s %-28s", opt_field[i], v);
        if (i == a->sel[SCR_OPT])
            attroff(A_REVERSE);
    }
    const optimizer_params_t *op = &a->c->optimizer;
    mvprintw(8, 3, "stopping: generations above, stall %d gens (HV tol %g), time %s, evals %s",
             op->stall_generations, op->hv_tolerance, op->max_time > 0 ? "limited" : "no limit",
             op->max_evaluations > 0 ? "limited" : "no limit");
    const opt_status_t *o = a->opt;
    const opt_progress_t *p = &o->progress;
    mvprintw(9, 1, "Run: %s", o->running ? "RUNNING" : o->status[0] ? o->status : "not started");
    mvprintw(10, 3, "generation %d, %ld evaluations (%ld unique), front %d", p->generation,
             p->evaluations, p->unique, o->n);
    mvprintw(11, 3, "hypervolume %.5g, elapsed %.1f s, ETA %.0f s", p->hv, p->elapsed, p->eta);
    if (o->n > 0) {
        plot_t *pl = new_plot(a, 60, LINES - 16);
        if (pl) {
            double x[JOBS_MAX_FRONT], y[JOBS_MAX_FRONT];
            double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
            for (int i = 0; i < o->n; i++) {
                x[i] = o->f[i * o->m];
                y[i] = o->f[i * o->m + o->m - 1];
                x0 = fmin(x0, x[i]);
                x1 = fmax(x1, x[i]);
                y0 = fmin(y0, y[i]);
                y1 = fmax(y1, y[i]);
            }
            plot_set_title(pl, "front so far");
            plot_set_labels(pl, "eps_DF", "eps_S");
            pad_range(&x0, &x1);
            pad_range(&y0, &y1);
            plot_set_range(pl, x0, x1, y0, y1);
            plot_series(pl, 0, "front", 'o');
            plot_points(pl, 0, x, y, o->n);
            plot_render(pl);
            blit(a, pl, 13, 1);
            plot_free(pl);
        }
    }
}

static void rank_front(app_t *a)
{
    const opt_status_t *o = a->opt;
    a->nrank = o->n;
    if (o->n == 0)
        return;
    dp_results_t r = {0};
    r.c = a->c;
    r.m = o->m;
    r.n = o->n;
    r.x = o->x;
    r.f = o->f;
    r.g = o->g;
    r.minkowski_c = a->mink == 0 ? 1.0 : a->mink == 1 ? 2.0 : INFINITY;
    r.normalize = a->normalize;
    memcpy(r.weight, a->weight, sizeof r.weight);
    if (a->rank_vs_design && a->qs_ok) {
        r.p0[0] = a->qs.eps_df;
        r.p0[o->m - 1] = a->qs.eps_s;
        if (o->m == 3)
            r.p0[1] = a->psd_current && a->psd.ok ? a->psd.eps : 0.0;
    }
    dp_rank(&r, a->dist, a->score, a->order);
    if (a->sel[SCR_PARETO] >= o->n)
        a->sel[SCR_PARETO] = o->n - 1;
}

static void draw_pareto(app_t *a)
{
    const opt_status_t *o = a->opt;
    if (o->n == 0) {
        mvprintw(3, 2, "No front yet: start an optimization on the Optimize screen (F5, s).");
        return;
    }
    int m = o->m, sel = a->order[a->sel[SCR_PARETO] < 0 ? 0 : a->sel[SCR_PARETO]];
    static const char *const name3[3] = {"eps_DF", "eps_PSD", "eps_S"};
    static const char *const name2[2] = {"eps_DF", "eps_S"};
    const char *const *nm = m == 3 ? name3 : name2;
    int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}}, np = m == 3 ? 3 : 1;
    int w = np == 3 ? 26 : 60, h = 10;
    for (int k = 0; k < np; k++) {
        plot_t *pl = new_plot(a, w, h);
        if (!pl)
            continue;
        int i0 = pairs[k][0], i1 = m == 3 ? pairs[k][1] : 1, third = 3 - i0 - i1;
        double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, zmid = 0;
        double zs[JOBS_MAX_FRONT];
        for (int i = 0; i < o->n; i++) {
            x0 = fmin(x0, o->f[i * m + i0]);
            x1 = fmax(x1, o->f[i * m + i0]);
            y0 = fmin(y0, o->f[i * m + i1]);
            y1 = fmax(y1, o->f[i * m + i1]);
            zs[i] = m == 3 ? o->f[i * m + third] : 0;
            zmid += zs[i] / o->n;
        }
        plot_set_labels(pl, nm[i0], nm[i1]);
        pad_range(&x0, &x1);
        pad_range(&y0, &y1);
        plot_set_range(pl, x0, x1, y0, y1);
        /* the third objective as colour and glyph: below or above its mean */
        plot_series(pl, 0, m == 3 ? "low" : "", 'o');
        plot_series(pl, 1, m == 3 ? "high" : "", 'x');
        for (int i = 0; i < o->n; i++) {
            double px = o->f[i * m + i0], py = o->f[i * m + i1];
            plot_points(pl, zs[i] <= zmid ? 0 : 1, &px, &py, 1);
        }
        plot_mark(pl, 2, o->f[sel * m + i0], o->f[sel * m + i1], '@');
        plot_render(pl);
        blit(a, pl, 2, 1 + k * (w + 1));
        plot_free(pl);
    }
    static const char *const cname[3] = {"1", "2", "inf"};
    mvprintw(12, 1, "ranked by Minkowski c=%s from %s, %snormalized, preference weights %g/%g/%g",
             cname[a->mink], a->rank_vs_design ? "the Design" : "utopia",
             a->normalize ? "" : "not ", a->weight[0], a->weight[1], a->weight[2]);
    mvprintw(13, 1, "rank  score   dist  levels         %s",
             m == 3 ? "  eps_DF  eps_PSD    eps_S" : "  eps_DF    eps_S");
    int h2 = LINES - 17, *top = &a->top[SCR_PARETO];
    if (a->sel[SCR_PARETO] < *top)
        *top = a->sel[SCR_PARETO];
    if (a->sel[SCR_PARETO] >= *top + h2)
        *top = a->sel[SCR_PARETO] - h2 + 1;
    for (int r = *top, y = 14; r < a->nrank && y < LINES - 3; r++, y++) {
        int i = a->order[r];
        const double *x = o->x + (size_t)i * CASE_NVARS;
        if (r == a->sel[SCR_PARETO])
            attron(A_REVERSE);
        mvprintw(y, 1, "%4d %6.3f %6.3f  %d %d %d %d %d %d  ", r + 1, a->score[i], a->dist[i],
                 (int)x[0] + 1, (int)x[1] + 1, (int)x[2] + 1, (int)x[3] + 1, (int)x[4] + 1,
                 (int)x[5] + 1);
        for (int j = 0; j < m; j++)
            printw(" %8.4g", o->f[i * m + j]);
        if (r == a->sel[SCR_PARETO])
            attroff(A_REVERSE);
    }
}

static void draw_plots(app_t *a)
{
    plot_t *p = new_plot(a, COLS - 2, LINES - 5);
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
    blit(a, p, 2, 1);
    plot_free(p);
}

/* ------------------------------------------------------------ keys */

typedef struct {
    int key;
    const char *name;
    int screen; /* -1: every screen */
    const char *what;
    void (*fn)(app_t *a);
    const char *bar; /* label in the key bar, or NULL */
} keydef_t;

static void go(app_t *a, int s)
{
    a->screen = s;
    if (s == SCR_PARETO)
        rank_front(a);
}
static void k_help(app_t *a)
{
    go(a, SCR_HELP);
}
static void k_design(app_t *a)
{
    go(a, SCR_DESIGN);
}
static void k_bands(app_t *a)
{
    go(a, SCR_BANDS);
}
static void k_model(app_t *a)
{
    go(a, SCR_MODEL);
}
static void k_opt(app_t *a)
{
    go(a, SCR_OPT);
}
static void k_pareto(app_t *a)
{
    go(a, SCR_PARETO);
}
static void k_plots(app_t *a)
{
    go(a, SCR_PLOTS);
}

static int help_lines(void);

static int rows_of(const app_t *a)
{
    switch (a->screen) {
    case SCR_HELP:
        return help_lines() - (LINES - 6) + 1;
    case SCR_DESIGN:
        return CASE_NVARS;
    case SCR_BANDS:
        return a->c->band[0].n + a->c->band[1].n;
    case SCR_MODEL:
        return case_io_field_count();
    case SCR_OPT:
        return 5;
    case SCR_PARETO:
        return a->nrank;
    default:
        return 0;
    }
}

static void k_up(app_t *a)
{
    if (a->sel[a->screen] > 0)
        a->sel[a->screen]--;
}
static void k_down(app_t *a)
{
    if (a->sel[a->screen] < rows_of(a) - 1)
        a->sel[a->screen]++;
}
static void k_pgup(app_t *a)
{
    for (int i = 0; i < 10; i++)
        k_up(a);
}
static void k_pgdn(app_t *a)
{
    for (int i = 0; i < 10; i++)
        k_down(a);
}

static void step_level(app_t *a, int d)
{
    int v = a->sel[SCR_DESIGN], nl = a->level[v] + d;
    if (nl < 1 || nl > a->c->levels[v].n) {
        say(a, true, "%s: level %d is outside 1..%d", var_label[v], nl, a->c->levels[v].n);
        return;
    }
    push_undo(a);
    a->level[v] = nl;
    evaluate(a);
    say(a, false, "%s -> level %d", var_label[v], nl);
}
static void k_plus(app_t *a)
{
    step_level(a, +1);
}
static void k_minus(app_t *a)
{
    step_level(a, -1);
}

static void k_left(app_t *a)
{
    if (a->screen == SCR_DESIGN)
        k_minus(a);
    else if (a->screen == SCR_BANDS && a->col > 0)
        a->col--;
    else if (a->screen == SCR_PLOTS)
        a->plot_kind = (a->plot_kind + NPLOTS - 1) % NPLOTS;
}
static void k_right(app_t *a)
{
    if (a->screen == SCR_DESIGN)
        k_plus(a);
    else if (a->screen == SCR_BANDS && a->col < 4)
        a->col++;
    else if (a->screen == SCR_PLOTS)
        a->plot_kind = (a->plot_kind + 1) % NPLOTS;
}

/* Design: a typed level number, or a value in the variable's unit. */
static void done_design(app_t *a, const char *t)
{
    int v = a->sel[SCR_DESIGN];
    char *end;
    double x = strtod(t, &end);
    if (end == t || *end) {
        say(a, true, "'%s' is not a number", t);
        return;
    }
    int lv = -1;
    double scale = (v == VAR_HC || v == VAR_HR) ? 1e-3 : 1.0;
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
        say(a, true, "%s: %s is neither a level 1..%d nor one of its values", var_label[v], t,
            a->c->levels[v].n);
        return;
    }
    push_undo(a);
    a->level[v] = lv;
    evaluate(a);
    say(a, false, "%s -> level %d", var_label[v], lv);
}

static band_row_t *band_at(app_t *a, int row, int *dir, int *idx)
{
    int n0 = a->c->band[0].n;
    *dir = row < n0 ? 0 : 1;
    *idx = row < n0 ? row : row - n0;
    return &a->c->band[*dir].row[*idx];
}

static void done_band(app_t *a, const char *t)
{
    int dir, idx;
    char *end;
    double x = strtod(t, &end);
    if (end == t || *end || !isfinite(x)) {
        say(a, true, "'%s' is not a number", t);
        return;
    }
    case_t *c = malloc(sizeof *c);
    *c = *a->c;
    band_at(a, a->sel[SCR_BANDS], &dir, &idx);
    band_row_t *b = &c->band[dir].row[idx];
    switch (a->col) {
    case 0:
        b->velocity = x;
        break;
    case 1:
    case 3: /* min or max: nominal in the middle, tolerance the half-width */
        if (a->col == 1)
            b->fmin = x;
        else
            b->fmax = x;
        b->fnom = 0.5 * (b->fmin + b->fmax);
        b->tol_pct = b->fnom > 0 ? 100 * (b->fmax - b->fmin) / (2 * b->fnom) : 0;
        break;
    case 2: { /* nominal: the band keeps its relative width */
        double h = b->fnom > 0 ? (b->fmax - b->fmin) / (2 * b->fnom) : 0.1;
        b->fnom = x;
        b->fmin = x * (1 - h);
        b->fmax = x * (1 + h);
        break;
    }
    default: /* tolerance: min/max = nominal -+ tol */
        b->tol_pct = x;
        b->fmin = b->fnom * (1 - x / 100);
        b->fmax = b->fnom * (1 + x / 100);
        break;
    }
    const band_t *bd = &c->band[dir];
    const char *why = NULL;
    if (!(b->velocity > 0))
        why = "velocities must be > 0 m/s";
    else if ((idx > 0 && !(b->velocity > bd->row[idx - 1].velocity)) ||
             (idx + 1 < bd->n && !(b->velocity < bd->row[idx + 1].velocity)))
        why = "velocities must increase";
    else if (!(b->fmin > 0 && b->fmin <= b->fnom && b->fnom <= b->fmax && b->fmin < b->fmax))
        why = "needs 0 < min <= nominal <= max";
    else if (!(b->tol_pct >= 0 && b->tol_pct <= 100))
        why = "tolerance must be 0..100 %";
    err_t e = {0};
    if (why)
        say(a, true, "refused: %s", why);
    else if (case_io_validate(c, &e))
        say(a, true, "refused: %s", e.msg);
    else {
        push_undo(a);
        *a->c = *c;
        evaluate(a);
        say(a, false, "%s row %d updated", direction_name((direction_t)dir), idx + 1);
    }
    free(c);
}

static void done_model(app_t *a, const char *t)
{
    case_t *c = malloc(sizeof *c);
    *c = *a->c;
    err_t e = {0};
    if (case_io_field_parse(c, a->sel[SCR_MODEL], t, &e) || case_io_validate(c, &e)) {
        say(a, true, "%s", e.msg);
    } else {
        push_undo(a);
        *a->c = *c;
        evaluate(a);
        say(a, false, "updated");
    }
    free(c);
}

static void done_opt(app_t *a, const char *t)
{
    int i = a->sel[SCR_OPT];
    char *end;
    long v = strtol(t, &end, 10);
    static const long lo[] = {4, 1, 0, 0}, hi[] = {10000, 100000, 2147483647, 256};
    if (i == 4) {
        bool yes = !strcmp(t, "3") || !strcmp(t, "yes") || !strcmp(t, "psd");
        bool no = !strcmp(t, "2") || !strcmp(t, "no");
        if (!yes && !no) {
            say(a, true, "objectives: 3 (with eps_PSD) or 2 (quasi-static only)");
            return;
        }
        a->opt_set.with_psd = yes;
        return;
    }
    if (end == t || *end || v < lo[i] || v > hi[i]) {
        say(a, true, "%s: '%s' refused: allowed %ld..%ld", opt_field[i], t, lo[i], hi[i]);
        return;
    }
    if (i == 0)
        a->opt_set.population = (int)v;
    else if (i == 1)
        a->opt_set.generations = (int)v;
    else if (i == 2)
        a->opt_set.seed = (unsigned long)v;
    else
        a->opt_set.threads = (int)v;
}

static void k_enter(app_t *a)
{
    char init[64] = "", label[160];
    switch (a->screen) {
    case SCR_DESIGN:
        snprintf(label, sizeof label, "%s: level 1..%d or value", var_label[a->sel[SCR_DESIGN]],
                 a->c->levels[a->sel[SCR_DESIGN]].n);
        prompt(a, label, "", done_design);
        break;
    case SCR_BANDS: {
        int dir, idx;
        band_row_t *b = band_at(a, a->sel[SCR_BANDS], &dir, &idx);
        double v[5] = {b->velocity, b->fmin, b->fnom, b->fmax, b->tol_pct};
        static const char *const col[] = {"velocity m/s", "min N", "nominal N", "max N", "tol %"};
        snprintf(init, sizeof init, "%.10g", v[a->col]);
        snprintf(label, sizeof label, "%s row %d %s", direction_name((direction_t)dir), idx + 1,
                 col[a->col]);
        prompt(a, label, init, done_band);
        break;
    }
    case SCR_MODEL: {
        case_field_info_t info;
        case_io_field_info(a->sel[SCR_MODEL], &info);
        case_io_field_format(a->c, a->sel[SCR_MODEL], init, sizeof init);
        snprintf(label, sizeof label, "%.40s.%.50s [%.60s]", info.group, info.key, info.range);
        prompt(a, label, init, done_model);
        break;
    }
    case SCR_OPT:
        prompt(a, opt_field[a->sel[SCR_OPT]], "", done_opt);
        break;
    case SCR_PARETO: {
        if (a->nrank == 0)
            break;
        const double *x = a->opt->x + (size_t)a->order[a->sel[SCR_PARETO]] * CASE_NVARS;
        push_undo(a);
        for (int j = 0; j < CASE_NVARS; j++)
            a->level[j] = (int)x[j] + 1;
        evaluate(a);
        go(a, SCR_DESIGN);
        say(a, false, "Pareto design #%d loaded into Design", a->sel[SCR_PARETO] + 1);
        break;
    }
    default:
        break;
    }
}

static void k_add_row(app_t *a)
{
    int dir, idx;
    band_at(a, a->sel[SCR_BANDS], &dir, &idx);
    band_t *b = &a->c->band[dir];
    if (b->n >= CASE_MAX_BAND_ROWS) {
        say(a, true, "at most %d rows", CASE_MAX_BAND_ROWS);
        return;
    }
    push_undo(a);
    band_row_t r = b->row[idx];
    r.velocity = idx + 1 < b->n ? 0.5 * (r.velocity + b->row[idx + 1].velocity) : r.velocity * 1.25;
    memmove(&b->row[idx + 2], &b->row[idx + 1], sizeof(band_row_t) * (size_t)(b->n - idx - 1));
    b->row[idx + 1] = r;
    b->n++;
    a->sel[SCR_BANDS]++;
    evaluate(a);
    say(a, false, "row added: edit its velocity and forces");
}

static void k_del_row(app_t *a)
{
    int dir, idx;
    band_at(a, a->sel[SCR_BANDS], &dir, &idx);
    band_t *b = &a->c->band[dir];
    if (b->n <= 1) {
        say(a, true, "refused: a band needs at least one row");
        return;
    }
    push_undo(a);
    memmove(&b->row[idx], &b->row[idx + 1], sizeof(band_row_t) * (size_t)(b->n - idx - 1));
    b->n--;
    if (a->sel[SCR_BANDS] >= rows_of(a))
        a->sel[SCR_BANDS] = rows_of(a) - 1;
    evaluate(a);
    say(a, false, "row deleted");
}

static void k_start(app_t *a)
{
    if (a->opt->running) {
        say(a, true, "an optimization is already running (x stops it)");
        return;
    }
    if (jobs_opt_start(a->jobs, a->c, &a->opt_set))
        say(a, true, "cannot start the optimization");
    else
        say(a, false, "optimization started");
    a->opt->running = true;
}

static void k_stop(app_t *a)
{
    jobs_opt_stop(a->jobs);
    say(a, false, "stopping after the designs in evaluation");
}

static void k_mink(app_t *a)
{
    a->mink = (a->mink + 1) % 3;
    rank_front(a);
}
static void k_ref(app_t *a)
{
    a->rank_vs_design = !a->rank_vs_design;
    rank_front(a);
}
static void k_norm(app_t *a)
{
    a->normalize = !a->normalize;
    rank_front(a);
}

static void done_weights(app_t *a, const char *t)
{
    double w[3];
    if (sscanf(t, "%lf,%lf,%lf", &w[0], &w[1], &w[2]) != 3 || w[0] < 0 || w[1] < 0 || w[2] < 0) {
        say(a, true, "weights: three numbers >= 0, e.g. 1,1,1");
        return;
    }
    memcpy(a->weight, w, sizeof w);
    rank_front(a);
}
static void k_weights(app_t *a)
{
    char init[64];
    snprintf(init, sizeof init, "%g,%g,%g", a->weight[0], a->weight[1], a->weight[2]);
    prompt(a, "preference weights: discs,thicknesses,life", init, done_weights);
}

static void k_undo(app_t *a)
{
    restore(a, a->undo, &a->nundo, a->redo, &a->nredo, "undo");
}
static void k_redo(app_t *a)
{
    restore(a, a->redo, &a->nredo, a->undo, &a->nundo, "redo");
}

static void done_save(app_t *a, const char *t)
{
    err_t e = {0};
    /* the design on screen becomes the case's reference design */
    case_t *c = malloc(sizeof *c);
    *c = *a->c;
    int k = case_find_design(c, "edited");
    if (k < 0 && c->n_designs < CASE_MAX_DESIGNS)
        k = c->n_designs++;
    if (k >= 0) {
        snprintf(c->design[k].name, sizeof c->design[k].name, "edited");
        snprintf(c->design[k].note, sizeof c->design[k].note, "saved from the TUI");
        memcpy(c->design[k].level, a->level, sizeof a->level);
        snprintf(c->reference_design, sizeof c->reference_design, "edited");
    }
    if (case_io_save(t, c, &e)) {
        say(a, true, "%s", e.msg);
    } else {
        *a->c = *c;
        snprintf(a->path, sizeof a->path, "%.511s", t);
        a->dirty = false;
        say(a, false, "saved %s", t);
    }
    free(c);
}
static void k_save(app_t *a)
{
    prompt(a, "save case as", a->path[0] ? a->path : "shockopt-case.cfg", done_save);
}

static void load_design_of_case(app_t *a)
{
    int k = case_find_design(a->c, a->c->reference_design);
    memcpy(a->level, a->c->design[k < 0 ? 0 : k].level, sizeof a->level);
}

static void done_open(app_t *a, const char *t)
{
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (case_io_load_file(t, c, &e)) {
        say(a, true, "%s", e.msg);
    } else {
        push_undo(a);
        *a->c = *c;
        snprintf(a->path, sizeof a->path, "%.511s", t);
        load_design_of_case(a);
        evaluate(a);
        a->dirty = false;
        say(a, false, "opened %s", t);
    }
    free(c);
}
static void k_open(app_t *a)
{
    prompt(a, "open case file", a->path, done_open);
}

static int write_curves(FILE *f, const void *arg)
{
    const app_t *a = arg;
    double v[201], F[201];
    int n = force_curve(a->c, &a->d, v, F, 201);
    fprintf(f, "velocity_m_per_s,force_N\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "%.6g,%.10g\n", v[i], F[i]);
    return ferror(f) ? -1 : 0;
}

static void done_export(app_t *a, const char *dir)
{
    dp_results_t r = {0};
    r.c = a->c;
    r.m = a->opt->m ? a->opt->m : 2;
    r.n = a->opt->n;
    r.x = a->opt->x;
    r.f = a->opt->f;
    r.g = a->opt->g;
    r.minkowski_c = a->mink == 0 ? 1.0 : a->mink == 1 ? 2.0 : INFINITY;
    r.normalize = a->normalize;
    memcpy(r.weight, a->weight, sizeof r.weight);
    if (dp_write_atomic(dir, "curves.csv", write_curves, a) ||
        (r.n > 0 && dp_write_atomic(dir, "pareto.csv", dp_write_pareto, &r)))
        say(a, true, "%s: cannot write: %s", dir, strerror(errno));
    else
        say(a, false, "wrote %s/curves.csv%s", dir, r.n > 0 ? " and pareto.csv" : "");
}
static void k_export(app_t *a)
{
    prompt(a, "export CSV to directory", ".", done_export);
}

static void k_quit(app_t *a)
{
    if (a->dirty) {
        a->asking_quit = true;
        say(a, true, "unsaved changes: quit anyway? (y = quit, n = stay, s = save first)");
    } else {
        a->quit = true;
    }
}
static void k_redraw(app_t *a)
{
    (void)a;
    clearok(curscr, TRUE);
}

static const keydef_t keys[] = {
    {KEY_F(1), "F1 ?", -1, "help: this list (generated from the key table)", k_help, "Help"},
    {KEY_F(2), "F2 D", -1, "Design screen: the six design variables", k_design, "Design"},
    {KEY_F(3), "F3 B", -1, "Bands screen: tolerance bands (Tables 4, 5)", k_bands, "Bands"},
    {KEY_F(4), "F4 M", -1, "Model screen: the case's model parameters", k_model, "Model"},
    {KEY_F(5), "F5 O", -1, "Optimize screen: settings, start and stop", k_opt, "Optim"},
    {KEY_F(6), "F6 P", -1, "Pareto screen: projections and ranked table", k_pareto, "Pareto"},
    {KEY_F(7), "F7 L", -1, "Plots screen: force, PSD, stress, s-N", k_plots, "Plots"},
    {'?', NULL, -1, NULL, k_help, NULL},
    {'D', NULL, -1, NULL, k_design, NULL},
    {'B', NULL, -1, NULL, k_bands, NULL},
    {'M', NULL, -1, NULL, k_model, NULL},
    {'O', NULL, -1, NULL, k_opt, NULL},
    {'P', NULL, -1, NULL, k_pareto, NULL},
    {'L', NULL, -1, NULL, k_plots, NULL},
    {KEY_UP, "Up k", -1, "move up", k_up, NULL},
    {'k', NULL, -1, NULL, k_up, NULL},
    {KEY_DOWN, "Down j", -1, "move down", k_down, NULL},
    {'j', NULL, -1, NULL, k_down, NULL},
    {KEY_PPAGE, "PgUp", -1, "page up", k_pgup, NULL},
    {KEY_NPAGE, "PgDn", -1, "page down", k_pgdn, NULL},
    {KEY_LEFT, "Left h", -1, "previous level / column / plot", k_left, NULL},
    {'h', NULL, -1, NULL, k_left, NULL},
    {KEY_RIGHT, "Right l", -1, "next level / column / plot", k_right, NULL},
    {'l', NULL, -1, NULL, k_right, NULL},
    {'\t', "Tab", SCR_PLOTS, "next plot", k_right, NULL},
    {'+', "+", SCR_DESIGN, "next level of the selected variable", k_plus, NULL},
    {'-', "-", SCR_DESIGN, "previous level of the selected variable", k_minus, NULL},
    {'\n', "Enter", -1, "edit the selected value / load the Pareto design", k_enter, NULL},
    {KEY_ENTER, NULL, -1, NULL, k_enter, NULL},
    {'a', "a", SCR_BANDS, "add a band row after the cursor", k_add_row, NULL},
    {'d', "d", SCR_BANDS, "delete the band row", k_del_row, NULL},
    {'s', "s", SCR_OPT, "start the optimization (background threads)", k_start, NULL},
    {'x', "x", SCR_OPT, "stop the optimization (keeps what was found)", k_stop, NULL},
    {'c', "c", SCR_PARETO, "Minkowski c: 1, 2, inf", k_mink, NULL},
    {'r', "r", SCR_PARETO, "reference point: utopia / the Design screen's design", k_ref, NULL},
    {'n', "n", SCR_PARETO, "normalize objectives by the front's range: on / off", k_norm, NULL},
    {'w', "w", SCR_PARETO, "preference weights (discs, thicknesses, life)", k_weights, NULL},
    {'u', "u", -1, "undo", k_undo, "Undo"},
    {'U', "U", -1, "redo", k_redo, NULL},
    {'S', "S", -1, "save the case (atomic; the design becomes its reference)", k_save, "Save"},
    {'R', "R", -1, "read (open) a case file", k_open, NULL},
    {'E', "E", -1, "export curves.csv and pareto.csv", k_export, NULL},
    {12, "^L", -1, "redraw the screen", k_redraw, NULL},
    {'q', "q F10", -1, "quit (asks when there are unsaved edits)", k_quit, "Quit"},
    {KEY_F(10), NULL, -1, NULL, k_quit, NULL},
};
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

static int help_lines(void)
{
    int n = 0;
    for (int i = 0; i < NKEYS; i++)
        n += keys[i].name && keys[i].what;
    return n;
}

/* The key table itself, scrolled with the cursor keys when it is taller than
 * the terminal. */
static void draw_help(app_t *a)
{
    int rows = LINES - 6, n = help_lines(), top = a->sel[SCR_HELP];
    if (top > n - rows)
        top = n - rows > 0 ? n - rows : 0;
    mvprintw(2, 1, "Keys (screen-specific ones name their screen)%s",
             n > rows ? "   Up/Down scroll" : "");
    int y = 3, line = 0;
    for (int i = 0; i < NKEYS && y < LINES - 3; i++) {
        if (!keys[i].name || !keys[i].what || line++ < top)
            continue;
        mvprintw(y++, 3, "%-9s %-9s %.*s", keys[i].name,
                 keys[i].screen < 0 ? "" : screen_name[keys[i].screen], COLS - 25, keys[i].what);
    }
}

/* Width of a key-bar item: key name, label, one space (htop style). */
static int bar_width(const keydef_t *k)
{
    return (int)strcspn(k->name, " ") + (int)strlen(k->bar) + 1;
}

static void draw_keybar(app_t *a)
{
    int x = 0, y = LINES - 1;
    move(y, 0);
    clrtoeol();
    for (int i = 0; i < NKEYS; i++) {
        if (!keys[i].bar)
            continue;
        if (x + bar_width(&keys[i]) > COLS)
            break;
        int kl = (int)strcspn(keys[i].name, " ");
        mvprintw(y, x, "%.*s", kl, keys[i].name);
        attron(a->mono ? A_REVERSE : COLOR_PAIR(C_BAR));
        mvprintw(y, x + kl, "%s", keys[i].bar);
        attroff(a->mono ? A_REVERSE : COLOR_PAIR(C_BAR));
        x += bar_width(&keys[i]);
    }
}

static void draw(app_t *a)
{
    erase();
    if (COLS < MIN_W || LINES < MIN_H) {
        mvprintw(0, 0, "terminal too small: %dx%d", COLS, LINES);
        mvprintw(1, 0, "shockopt needs %dx%d", MIN_W, MIN_H);
        refresh();
        return;
    }
    attron(a->mono ? A_REVERSE : COLOR_PAIR(C_HEAD));
    mvhline(0, 0, ' ', COLS);
    mvprintw(0, 1, "shockopt %s | %s%s | design [%d %d %d %d %d %d]", screen_name[a->screen],
             a->path[0] ? a->path : "built-in paper case", a->dirty ? " (modified)" : "",
             a->level[0], a->level[1], a->level[2], a->level[3], a->level[4], a->level[5]);
    if (a->opt->running)
        mvprintw(0, COLS - 24, "optimizing gen %d %c", a->opt->progress.generation,
                 "|/-\\"[a->spin % 4]);
    attroff(a->mono ? A_REVERSE : COLOR_PAIR(C_HEAD));
    switch (a->screen) {
    case SCR_HELP:
        draw_help(a);
        break;
    case SCR_DESIGN:
        draw_design(a);
        break;
    case SCR_BANDS:
        draw_bands(a);
        break;
    case SCR_MODEL:
        draw_model(a);
        break;
    case SCR_OPT:
        draw_opt(a);
        break;
    case SCR_PARETO:
        draw_pareto(a);
        break;
    default:
        draw_plots(a);
        break;
    }
    move(LINES - 2, 0);
    clrtoeol();
    if (a->editing) {
        mvprintw(LINES - 2, 0, "%.*s: %s", COLS / 2, a->edit_label, a->edit);
    } else if (a->status[0]) {
        if (a->status_bad)
            attron(attr_bad(a));
        mvprintw(LINES - 2, 0, "%.*s", COLS - 1, a->status);
        if (a->status_bad)
            attroff(attr_bad(a));
    }
    draw_keybar(a);
    refresh();
}

static void edit_key(app_t *a, int ch)
{
    if (ch == 27) {
        a->editing = false;
        say(a, false, "cancelled");
    } else if (ch == '\n' || ch == KEY_ENTER) {
        a->editing = false;
        a->status[0] = '\0';
        if (a->edit_done)
            a->edit_done(a, a->edit);
    } else if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
        if (a->edit_len > 0)
            a->edit[--a->edit_len] = '\0';
    } else if (ch >= 32 && ch < 127 && a->edit_len < (int)sizeof a->edit - 1) {
        a->edit[a->edit_len++] = (char)ch;
        a->edit[a->edit_len] = '\0';
    }
}

static void handle_key(app_t *a, int ch)
{
    if (a->editing) {
        edit_key(a, ch);
        return;
    }
    if (a->asking_quit) {
        a->asking_quit = false;
        if (ch == 'y')
            a->quit = true;
        else if (ch == 's')
            k_save(a);
        else
            say(a, false, "not quitting");
        return;
    }
    if (ch == KEY_RESIZE)
        return;
    if (ch == KEY_MOUSE && a->mouse) {
        MEVENT ev;
        if (getmouse(&ev) == OK && ev.y == LINES - 1) {
            int x = 0;
            for (int i = 0; i < NKEYS; i++) {
                if (!keys[i].bar)
                    continue;
                int w = bar_width(&keys[i]);
                if (ev.x >= x && ev.x < x + w) {
                    keys[i].fn(a);
                    return;
                }
                x += w;
            }
        } else if (ev.y >= 3 && a->screen == SCR_DESIGN && ev.y < 3 + CASE_NVARS) {
            a->sel[SCR_DESIGN] = ev.y - 3;
        }
        return;
    }
    for (int i = 0; i < NKEYS; i++)
        if (keys[i].key == ch && (keys[i].screen < 0 || keys[i].screen == a->screen)) {
            keys[i].fn(a);
            return;
        }
}

/* Results from the worker threads. */
static bool collect(app_t *a)
{
    bool changed = false;
    psd_result_t r;
    if (jobs_psd_result(a->jobs, &a->psd_seen, &r)) {
        if (r.seq == a->psd_seq) { /* older answers were superseded by newer edits */
            a->psd = r;
            a->psd_current = true;
            if (!r.ok)
                say(a, true, "eps_PSD failed: %s", r.error);
        }
        changed = true;
    }
    bool was = a->opt->running;
    if (jobs_opt_status(a->jobs, &a->opt_seen, a->opt)) {
        changed = true;
        if (a->screen == SCR_PARETO || !a->opt->running)
            rank_front(a);
        if (was && !a->opt->running)
            say(a, false, "optimization: %s", a->opt->status);
    }
    return changed;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: shockopt tui [-c CASE] [--ascii] [--mono] [--no-mouse]\n\n"
               "The terminal front end (also `shockopt` alone).  --ascii draws plots and\n"
               "marks with 7-bit characters (automatic in a non-UTF-8 locale); --mono uses\n"
               "no colours (automatic on a terminal without them).  ESCDELAY is 25 ms\n"
               "unless the environment sets it.\n");
}

int tui_main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"case", required_argument, NULL, 'c'}, {"ascii", no_argument, NULL, 'a'},
        {"mono", no_argument, NULL, 'm'},       {"no-mouse", no_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},       {NULL, 0, NULL, 0}};
    const char *case_path = NULL;
    bool ascii = false, mono = false, mouse = true;
    int ch;
    optind = 1;
    while (argc > 0 && (ch = getopt_long(argc, argv, "c:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'a':
            ascii = true;
            break;
        case 'm':
            mono = true;
            break;
        case 'n':
            mouse = false;
            break;
        case 'h':
            usage(stdout);
            return 0;
        default:
            usage(stderr);
            return 2;
        }
    }
    setlocale(LC_ALL, "");
    if (strcmp(nl_langinfo(CODESET), "UTF-8"))
        ascii = true;
    app_t *a = calloc(1, sizeof *a);
    if (!a)
        return 1;
    a->c = malloc(sizeof *a->c);
    a->opt = calloc(1, sizeof *a->opt);
    err_t e = {0};
    int rc = 0;
    if (!a->c || !a->opt || case_io_load(case_path, a->c, &e)) {
        fprintf(stderr, "shockopt: %s\n", e.msg[0] ? e.msg : "out of memory");
        rc = 2;
        goto cleanup;
    }
    if (case_path)
        snprintf(a->path, sizeof a->path, "%.511s", case_path);
    if (pipe(a->wake) || fcntl(a->wake[1], F_SETFL, O_NONBLOCK) ||
        fcntl(a->wake[0], F_SETFL, O_NONBLOCK) || !(a->jobs = jobs_create(a->wake[1]))) {
        fprintf(stderr, "shockopt: cannot start the worker thread\n");
        rc = 1;
        goto cleanup;
    }
    a->ascii = ascii;
    a->mouse = mouse;
    a->screen = SCR_DESIGN;
    a->mink = 1;
    a->normalize = a->c->preferences.normalize;
    a->weight[0] = a->c->preferences.weight_total_discs;
    a->weight[1] = a->c->preferences.weight_distinct_thickness;
    a->weight[2] = a->c->preferences.weight_fatigue_life;
    a->opt_set =
        (opt_settings_t){a->c->optimizer.population, a->c->optimizer.generations,
                         a->c->optimizer.threads, (unsigned long)a->c->optimizer.seed, true};
    load_design_of_case(a);
    evaluate(a);

    if (!getenv("ESCDELAY"))
        set_escdelay(25); /* Esc answers at once, even over SSH */
    initscr();
    cbreak();
    noecho();
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE);
    curs_set(0);
    a->mono = mono || !has_colors();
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
    if (a->mouse)
        mousemask(BUTTON1_CLICKED | BUTTON1_PRESSED, NULL);
    say(a, false, "F1 or ? for help; + / - change the selected variable");
    bool dirty = true;
    while (!a->quit) {
        if (dirty)
            draw(a);
        dirty = false;
        struct pollfd pf[2] = {{STDIN_FILENO, POLLIN, 0}, {a->wake[0], POLLIN, 0}};
        bool busy = !a->psd_current || a->opt->running;
        int n = poll(pf, 2, busy ? 120 : 1000);
        if (n > 0 && (pf[1].revents & POLLIN)) {
            char buf[64];
            ssize_t r = read(a->wake[0], buf, sizeof buf);
            (void)r;
        }
        if (collect(a))
            dirty = true;
        while ((ch = getch()) != ERR) {
            handle_key(a, ch);
            dirty = true;
        }
        if (busy) {
            a->spin++;
            dirty = true;
        }
    }
    endwin();
cleanup:
    jobs_free(a->jobs);
    if (a->wake[0] > 0) {
        close(a->wake[0]);
        close(a->wake[1]);
    }
    clear_stack(a->undo, &a->nundo);
    clear_stack(a->redo, &a->nredo);
    free(a->c);
    free(a->opt);
    free(a);
    return rc;
}
