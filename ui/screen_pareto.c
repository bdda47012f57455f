/* Pareto screen (F6, P): the front's projections (the third objective as
 * glyph and colour, the selection marked, the case's named designs '#' —
 * on the eps_DF-eps_S projection those off the front too, at their
 * quasi-static objectives — and the pinned ones with their glyphs) and the
 * table ranked by the case's preferences (c, n, w edit them; r ranks from
 * the Design screen's design instead), each row's mark and name; Enter
 * loads a design into Design; p pins the selected row over the plots
 * (pins.h), x unpins all; v reads a doubt CSV (`shockopt doubt --csv`),
 * whose verdict per design ("holds", "leaves with ...") the table shows in
 * a last column instead of the names. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "doubt.h"
#include "pins.h"
#include "screen.h"

#define NAMED_GLYPH '#' /* a named design of the case on the front */

/* The screen with the doubt CSV it shows (v). */
typedef struct {
    screen_t base;
    doubt_verdicts_t doubt;
    char doubt_file[512];
    /* the case's named designs and the pins that are not on the front, with
     * their quasi-static eps_DF and eps_S (as the front's), for the
     * eps_DF-eps_S projection; computed for the app's plot_version */
    bool off_valid;
    long off_for;
    int noff;
    struct {
        int design, pin; /* the case's design index or -1, the pin or -1 */
        double f[2];
    } off[CASE_MAX_DESIGNS + PLOTS_MAX_OVERLAY];
    plot_t *shown[SCREEN_MAX_PLOTS]; /* I's projections (plots) */
    int nshown;
} pareto_screen_t;

/* I's projections freed (plots). */
static void free_shown(pareto_screen_t *ps)
{
    for (int k = 0; k < ps->nshown; k++)
        plot_free(ps->shown[k]);
    ps->nshown = 0;
}

static void fini(screen_t *s)
{
    doubt_verdicts_free(&((pareto_screen_t *)s)->doubt);
    free_shown((pareto_screen_t *)s);
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    return a->nrank;
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    const double *x = a->opt->x + (size_t)a->order[i] * CASE_NVARS;
    snprintf(buf, n, "%d %d %d %d %d %d", (int)x[0] + 1, (int)x[1] + 1, (int)x[2] + 1,
             (int)x[3] + 1, (int)x[4] + 1, (int)x[5] + 1);
}

/* Shown: ranked anew (the front and the settings may have changed). */
static reaction_t show(screen_t *s, app_t *a)
{
    (void)s;
    (void)a;
    return REACT_RANK;
}

/* Front point i's 1-based levels. */
static void front_levels(const app_t *a, int i, int level[CASE_NVARS])
{
    const double *x = a->opt->x + (size_t)i * CASE_NVARS;
    for (int j = 0; j < CASE_NVARS; j++)
        level[j] = (int)x[j] + 1;
}

/* The case's named designs off the front, evaluated (quasi-static) once
 * for each plot_version; none when the first objective is not eps_DF. */
static bool on_front(const app_t *a, const int level[CASE_NVARS])
{
    int l[CASE_NVARS];
    for (int i = 0; i < a->opt->n; i++) {
        front_levels(a, i, l);
        if (!memcmp(l, level, sizeof l))
            return true;
    }
    return false;
}

/* Level off the front into ps->off (design k of the case or -1, pin p or
 * -1) with its quasi-static objectives, when it evaluates. */
static void add_off(pareto_screen_t *ps, const app_t *a, const int level[CASE_NVARS], int k, int p)
{
    design_t d;
    eval_qs_t q;
    if (on_front(a, level) || case_design_from_levels(a->c, level, &d, NULL) ||
        evaluate_quasi_static(a->c, &d, &q, NULL))
        return;
    ps->off[ps->noff].design = k;
    ps->off[ps->noff].pin = p;
    ps->off[ps->noff].f[0] = q.eps_df;
    ps->off[ps->noff++].f[1] = q.eps_s;
}

static void off_front(pareto_screen_t *ps, const app_t *a)
{
    if (ps->off_valid && ps->off_for == a->plot_version)
        return;
    ps->off_valid = true;
    ps->off_for = a->plot_version;
    ps->noff = 0;
    if (a->c->optimizer.yield_objective) /* the front's first objective is not eps_DF */
        return;
    for (int k = 0; k < a->c->n_designs; k++)
        add_off(ps, a, a->c->design[k].level, k, pins_find(a, a->c->design[k].level));
    for (int p = 0; p < a->npin; p++)
        if (!pins_case_name(a->c, a->pin_level[p]))
            add_off(ps, a, a->pin_level[p], -1, p);
}

/* [lo, hi] grown to hold v with a 5 % margin. */
static void grow_to(double *lo, double *hi, double v)
{
    double m = 0.05 * (fmax(*hi, v) - fmin(*lo, v));
    if (v < *lo)
        *lo = v - m;
    if (v > *hi)
        *hi = v + m;
}

/* "named 19 3": the legend name of the named designs marked, into buf. */
static void add_name(char *buf, size_t n, const char *name)
{
    if (strlen(buf) + strlen(name) + 2 < n)
        snprintf(buf + strlen(buf), n - strlen(buf), " %s", name);
}

/* On projection (i0, i1): the case's named designs ('#') and the pinned
 * ones (their glyphs) on the front; on the eps_DF-eps_S projection those
 * off the front too (the range grown to hold them); the selection
 * (sel >= 0) over them. */
static void mark_projection(const pareto_screen_t *ps, const app_t *a, plot_t *pl, int i0, int i1,
                            int sel)
{
    const opt_status_t *o = a->opt;
    char named[48] = "named";
    int level[CASE_NVARS], m = o->m;
    bool df_s = i0 == 0 && i1 == DP_F_S(m) && ps->noff > 0;
    for (int i = 0; i < o->n; i++) {
        front_levels(a, i, level);
        const char *name = pins_case_name(a->c, level);
        if (name && pins_find(a, level) < 0)
            add_name(named, sizeof named, name);
    }
    for (int j = 0; df_s && j < ps->noff; j++)
        if (ps->off[j].pin < 0)
            add_name(named, sizeof named, a->c->design[ps->off[j].design].name);
    for (int i = 0; i < o->n; i++) {
        front_levels(a, i, level);
        int k = pins_find(a, level);
        if (k >= 0)
            plots_front_mark(pl, m, o->f + (size_t)i * m, i0, i1, plots_overlay_series(k),
                             a->pin_name[k], plots_overlay_glyph(k));
        else if (pins_case_name(a->c, level))
            plots_front_mark(pl, m, o->f + (size_t)i * m, i0, i1, 3, named, NAMED_GLYPH);
    }
    double x0, x1, y0, y1;
    plot_get_range(pl, &x0, &x1, &y0, &y1);
    for (int j = 0; df_s && j < ps->noff; j++) {
        int p = ps->off[j].pin;
        if (p >= 0)
            plots_front_mark(pl, 2, ps->off[j].f, 0, 1, plots_overlay_series(p), a->pin_name[p],
                             plots_overlay_glyph(p));
        else
            plots_front_mark(pl, 2, ps->off[j].f, 0, 1, 3, named, NAMED_GLYPH);
        grow_to(&x0, &x1, ps->off[j].f[0]);
        grow_to(&y0, &y1, ps->off[j].f[1]);
    }
    if (df_s)
        plot_set_range(pl, x0, x1, y0, y1);
    if (sel >= 0 && sel < o->n) /* series 2: plots_front_of's "selected" */
        plot_mark(pl, 2, o->f[(size_t)sel * m + i0], o->f[(size_t)sel * m + i1], '@');
}

/* The projections: three of a three-objective front, side by side (one
 * column spare at the right), else one; about half of the lines, the
 * table the rest. */
static int projections(const app_t *a)
{
    return a->opt->m == 3 ? 3 : 1;
}

static int projection_w(int np)
{
    return np == 3 ? (COLS - 2) / 3 - 1 : COLS - 3;
}

static int projection_h(void)
{
    int h = (LINES - 4) / 2;
    return h < PLOT_READABLE_H ? PLOT_READABLE_H : h;
}

/* Projection k of the front, w x h, the selection marked, rendered (the
 * screen's off-front designs up to date: off_front); NULL with e set. */
static plot_t *projection(const screen_t *s, app_t *a, int k, int w, int h, err_t *e)
{
    const opt_status_t *o = a->opt;
    int m = o->m, sel = a->nrank > 0 ? a->order[s->list.sel < 0 ? 0 : s->list.sel] : -1;
    int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    plot_t *pl = app_new_plot(a, w, h, e);
    if (!pl)
        return NULL;
    plots_front_of(pl, m, o->n, o->f, pairs[k][0], m == 3 ? pairs[k][1] : 1, sel, a->grid,
                   a->c->optimizer.yield_objective);
    mark_projection((const pareto_screen_t *)s, a, pl, pairs[k][0], m == 3 ? pairs[k][1] : 1, sel);
    plot_render(pl);
    return pl;
}

/* The front's projections from line 2, the selection marked. */
static void draw_projections(const screen_t *s, app_t *a)
{
    int np = projections(a), w = projection_w(np);
    for (int k = 0; k < np; k++) {
        err_t e = {0};
        plot_t *pl = projection(s, a, k, w, projection_h(), &e);
        if (!pl) {
            app_print(2, 1 + k * (w + 1), "%.*s", w, e.msg);
            continue;
        }
        app_blit(a, pl, 2, 1 + k * (w + 1));
        plot_free(pl);
    }
}

/* I: the projections as draw_projections draws them, kept in ps->shown
 * until the next I (or fini), as front.png; the first titled with the
 * front's size (the screen has no room for a title). */
static int plots(screen_t *s, app_t *a, const plot_t **p, char *name, char *caption, size_t n)
{
    pareto_screen_t *ps = (pareto_screen_t *)s;
    caption[0] = '\0'; /* its titles say what they are */
    free_shown(ps);
    if (a->opt->n == 0)
        return 0;
    off_front(ps, a);
    int np = projections(a);
    for (int k = 0; k < np; k++) {
        err_t e = {0};
        plot_t *pl = projection(s, a, k, projection_w(np), projection_h(), &e);
        if (!pl) {
            free_shown(ps);
            return 0;
        }
        p[ps->nshown] = ps->shown[ps->nshown] = pl;
        ps->nshown++;
    }
    char title[96];
    snprintf(title, sizeof title, "Pareto front, %d designs", a->opt->n);
    plot_set_title(ps->shown[0], title);
    snprintf(name, n, "front");
    return ps->nshown;
}

/* From line y: how the table is ranked and which record its eps_PSD is
 * from, each wrapped (at 80 columns a refine note takes two lines); returns
 * the last line used. */
static int draw_how_ranked(const app_t *a, int y)
{
    const opt_status_t *o = a->opt;
    const preference_params_t *pr = &a->c->preferences;
    char from[96], line[600];
    if (a->rank_vs_design)
        snprintf(from, sizeof from, "the Design screen's design");
    else if (case_find_design(a->c, pr->reference) >= 0)
        snprintf(from, sizeof from, "design %s", pr->reference);
    else
        snprintf(from, sizeof from, "utopia");
    snprintf(line, sizeof line,
             "ranked by Minkowski c=%g from %s, %snormalized, preference weights %g/%g/%g",
             pr->minkowski_c, from, pr->normalize ? "" : "not ", pr->weight_total_discs,
             pr->weight_distinct_thickness, pr->weight_fatigue_life);
    y += app_print_wrap(y, 1, 2, line) - 1;
    if (o->m == 3) { /* which record the eps_PSD column comes from (issue 9) */
        if (o->refined)
            snprintf(line, sizeof line,
                     "eps_PSD at the %g s record: the front re-evaluated (%ld feasible "
                     "screened at %g s)",
                     o->psd_record_s, o->refine_screened, a->c->excitation.record);
        else if (o->refining)
            snprintf(line, sizeof line, "eps_PSD at the %g s record; re-evaluating at %g s (%d/%d)",
                     o->psd_record_s, a->c->excitation.long_record_s, o->refine_done,
                     o->refine_total);
        else
            snprintf(line, sizeof line, "eps_PSD at the %g s record (short: not re-evaluated%s%s)",
                     o->psd_record_s, o->refine_note[0] ? "; " : "", o->refine_note);
        y += app_print_wrap(y + 1, 1, 3, line);
    }
    return y;
}

/* Front point i's mark: its pin's glyph, '#' for a design of the case, or
 * ' '; *name: the case's name of it (NULL: none). */
static char row_mark(const app_t *a, int i, const char **name)
{
    int level[CASE_NVARS];
    front_levels(a, i, level);
    int k = pins_find(a, level);
    *name = pins_case_name(a->c, level);
    return k >= 0 ? plots_overlay_glyph(k) : *name ? NAMED_GLYPH : ' ';
}

/* The ranked table from line y + 1: heading, rows, each its mark and the
 * case's name of it (with a doubt CSV its verdict instead of the name). */
static void draw_table(screen_t *s, app_t *a, int y)
{
    const opt_status_t *o = a->opt;
    const pareto_screen_t *ps = (const pareto_screen_t *)s;
    int m = o->m;
    app_print(y + 1, 1, "rank  score   dist  levels            %8s%s   %s",
              plots_objective_label(m, 0, a->c->optimizer.yield_objective),
              m == 3 ? "  eps_PSD    eps_S" : "    eps_S", ps->doubt.n ? "  doubt" : " name");
    list_view_t *lv = &s->list;
    list_view_frame_t f = list_view_draw(lv, a->nrank, y + 2, LINES - 5 - y, 1);
    for (int r = lv->top, ly = f.y; r < lv->top + f.count; r++, ly++) {
        int i = a->order[r];
        const double *x = o->x + (size_t)i * CASE_NVARS;
        if (r == lv->sel)
            attron(A_REVERSE);
        const char *name;
        char line[200], mark = row_mark(a, i, &name); /* levels up to two digits keep the columns */
        int len = snprintf(line, sizeof line, "%4d %6.3f %6.3f %2d %2d %2d %2d %2d %2d ", r + 1,
                           a->score[i], a->dist[i], (int)x[0] + 1, (int)x[1] + 1, (int)x[2] + 1,
                           (int)x[3] + 1, (int)x[4] + 1, (int)x[5] + 1);
        for (int j = 0; j < m && len > 0 && len < (int)sizeof line - 12; j++)
            len += snprintf(line + len, sizeof line - (size_t)len, " %8.4g", o->f[i * m + j]);
        if (len > 0 && len < (int)sizeof line - 12)
            len += snprintf(line + len, sizeof line - (size_t)len, "  %c", mark);
        int room = COLS - 5 - len;
        if (!ps->doubt.n && name && len > 0 && len < (int)sizeof line - 12 && room > 0)
            snprintf(line + len, sizeof line - (size_t)len, " %.*s", room, name);
        if (ps->doubt.n) { /* the verdict, cut to the screen */
            const char *v = doubt_verdict_of(&ps->doubt, x);
            int room = COLS - 3 - len;
            if (room > 3)
                snprintf(line + len, sizeof line - (size_t)len, "  %.*s", room - 2,
                         v ? v : "(not in the file)");
        }
        app_print(ly, 1, "%s", line);
        if (r == lv->sel)
            attroff(A_REVERSE);
    }
}

static void draw(screen_t *s, app_t *a)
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
    int h = projection_h();
    char pins[400];
    pins_describe(a, pins, sizeof pins);
    app_print(1, 1, "%s", pins);
    off_front((pareto_screen_t *)s, a);
    draw_projections(s, a);
    int y = draw_how_ranked(a, 2 + h);
    const pareto_screen_t *ps = (const pareto_screen_t *)s;
    if (ps->doubt.n)
        app_print(++y, 1, "doubt: %d designs' verdicts from %s (v: another file)", ps->doubt.n,
                  ps->doubt_file);
    draw_table(s, a, y);
}

/* Enter: the selected design into Design, shown there. */
static reaction_t k_load(screen_t *s, app_t *a, int key)
{
    (void)key;
    if (a->nrank == 0)
        return REACT_NONE;
    err_t e = {0};
    if (app_push_undo(a, &e))
        return app_fail(a, &e);
    const double *x = a->opt->x + (size_t)a->order[s->list.sel] * CASE_NVARS;
    for (int j = 0; j < CASE_NVARS; j++)
        a->level[j] = (int)x[j] + 1;
    app_say(a, false, "Pareto design #%d loaded into Design", s->list.sel + 1);
    return REACT_EVAL | REACT_SHOW_OF(SCREEN_START_KEY);
}

/* p: the selected row pinned over the plots, or unpinned. */
static reaction_t k_pin(screen_t *s, app_t *a, int key)
{
    (void)key;
    if (a->nrank == 0)
        return REACT_NONE;
    int level[CASE_NVARS];
    front_levels(a, a->order[s->list.sel < 0 ? 0 : s->list.sel], level);
    return pins_toggle(a, level);
}

static reaction_t k_unpin(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return pins_clear(a);
}

/* c, n and w edit the case's preferences group (undoable, saved with the
 * case, the settings `shockopt rank` reads); r is the screen's own. */
static reaction_t edit_pref(app_t *a, const char *key, const char *text)
{
    return app_edit_field(a, case_io_field_find("preferences", key), text) ? REACT_DRAW
                                                                           : REACT_EVAL;
}

static reaction_t k_mink(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    double c = a->c->preferences.minkowski_c;
    return edit_pref(a, "minkowski_c", c == 1.0 ? "2" : c == 2.0 ? "inf" : "1");
}

static reaction_t k_ref(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    a->rank_vs_design = !a->rank_vs_design;
    return REACT_RANK;
}

static reaction_t k_norm(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return edit_pref(a, "normalize", a->c->preferences.normalize ? "no" : "yes");
}

static reaction_t typed_weights(app_t *a, void *ctx, const char *t)
{
    (void)ctx;
    double w[3];
    char tail;
    if (sscanf(t, "%lf,%lf,%lf%c", &w[0], &w[1], &w[2], &tail) != 3) {
        app_say(a, true, "weights: three numbers separated by commas, e.g. 1,1,1");
        return REACT_DRAW;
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
    return app_edit_fields(a, 3, field, tp) ? REACT_DRAW : REACT_EVAL; /* the case's own check */
}

static reaction_t k_weights(screen_t *s, app_t *a, int key)
{
    (void)key;
    const preference_params_t *pr = &a->c->preferences;
    char init[96];
    snprintf(init, sizeof init, "%g,%g,%g", pr->weight_total_discs, pr->weight_distinct_thickness,
             pr->weight_fatigue_life);
    app_prompt(a, "preference weights: discs,thicknesses,life", init, typed_weights, s);
    app_prompt_hint(a, "the case's preferences group (saved with it); each weight >= 0");
    return REACT_DRAW;
}

/* v: a doubt CSV's verdicts beside the table. */
static reaction_t typed_doubt(app_t *a, void *ctx, const char *t)
{
    pareto_screen_t *ps = ctx;
    doubt_verdicts_t v;
    err_t e = {0};
    if (doubt_read_csv(t, &v, &e)) {
        app_say(a, true, "%s", e.msg);
        return REACT_DRAW;
    }
    doubt_verdicts_free(&ps->doubt);
    ps->doubt = v;
    snprintf(ps->doubt_file, sizeof ps->doubt_file, "%s", t);
    app_say(a, false, "doubt: %d designs' verdicts from %s", v.n, t);
    return REACT_DRAW;
}

static reaction_t k_doubt(screen_t *s, app_t *a, int key)
{
    (void)key;
    pareto_screen_t *ps = (pareto_screen_t *)s;
    app_prompt(a, "doubt CSV", ps->doubt_file[0] ? ps->doubt_file : "doubt.csv", typed_doubt, s);
    app_prompt_hint(a, "shockopt doubt --front DIR/pareto.csv --csv -o DIR/doubt.csv");
    app_prompt_paths(a);
    return REACT_DRAW;
}

static const screen_key_t keys[] = {
    {'\n', "Enter", "load the selected design into the Design screen", NULL, k_load},
    {KEY_ENTER, NULL, NULL, NULL, k_load},
    {'p', "p", "pin (unpin) the selected design over the plots (its glyph; this session)", "Pin",
     k_pin},
    {'x', "x", "unpin every pinned design", NULL, k_unpin},
    {'c', "c", "Minkowski c: 1, 2, inf (the case's preferences, saved)", NULL, k_mink},
    {'r', "r", "reference point: the case's (utopia or a design) / the Design screen's", NULL,
     k_ref},
    {'n', "n", "normalize objectives by the front's range: on / off", NULL, k_norm},
    {'w', "w", "preference weights (discs, thicknesses, life; saved)", NULL, k_weights},
    {'v', "v", "read a doubt CSV (shockopt doubt --csv): each design's verdict in the table", NULL,
     k_doubt},
};

const screen_ops_t screen_pareto = {
    .name = "Pareto",
    .fkey = 6,
    .letter = 'P',
    .what = "Pareto screen: projections and ranked table",
    .bar = "Pareto",
    .size = sizeof(pareto_screen_t),
    .fini = fini,
    .show = show,
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .plots = plots,
    .keys = SCREEN_KEYS(keys),
};
