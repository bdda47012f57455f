/* Bands screen (F3, B): the tolerance-band spreadsheet (Tables 4, 5), one
 * row a band point with its model force; Enter edits the cell, a and d add
 * and delete rows. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bands.h"
#include "case_io.h"
#include "cell_grid.h"
#include "screen.h"

typedef struct {
    screen_t base; /* the rows: rebound, then compression */
    int col;       /* the cell: velocity, min, nominal, max, tol % */
} bands_screen_t;

/* The layout, for drawing and for the mouse (layout_of): the rows from
 * line ROWS_Y, column j of the NCOLS cells (cell_grid) col_w wide (11 at
 * 80 columns, up to 16 on a wide terminal); the model force at model_x,
 * wide: its deviation from the nominal and its margin to the nearer limit
 * after it. */
enum { ROWS_Y = 3, NCOLS = 5, COL_W = 11, CELLS_X = 17, MODEL_X = 72, WIDE_COLS = 120 };

typedef struct {
    bool wide;
    int col_w, model_x;
} bands_layout_t;

static bands_layout_t layout_of(void)
{
    if (COLS < WIDE_COLS)
        return (bands_layout_t){false, COL_W, MODEL_X};
    int w = (COLS - CELLS_X - 40) / NCOLS;
    w = w < COL_W ? COL_W : w > 16 ? 16 : w;
    return (bands_layout_t){true, w, CELLS_X + NCOLS * w + 2};
}

/* The cells of layout l. */
static cell_grid_t grid_of(const bands_layout_t *l)
{
    return (cell_grid_t){CELLS_X, l->col_w, NCOLS};
}

static band_row_t *row_at(const app_t *a, int row, int *dir, int *idx)
{
    int n0 = a->c->band[0].n;
    *dir = row < n0 ? 0 : 1;
    *idx = row < n0 ? row : row - n0;
    return &a->c->band[*dir].row[*idx];
}

static double tol_of(const band_row_t *b);
static void tol_text(const band_row_t *b, bool ascii, char *buf, size_t n);
static void tol_text_fmt(const band_row_t *b, bool ascii, bool full, char *buf, size_t n);

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    return a->c->band[0].n + a->c->band[1].n;
}

/* Row `row`'s model force at line y (wide: its deviation from the nominal
 * and the margin to the nearer limit, negative outside the band). */
static void draw_model(const app_t *a, const bands_layout_t *l, const band_row_t *b, int k, int i,
                       int y)
{
    if (!a->qs_ok || i >= a->qs.n_band[k])
        return;
    bool in = a->qs.in_band[k][i];
    double f = a->qs.band_force[k][i];
    if (!in)
        attron(app_attr_bad(a));
    app_print(y, l->model_x, "%6.0f%s", f, in ? " " : "!");
    if (l->wide) {
        double margin = fmin(f - b->fmin, b->fmax - f);
        app_print(y, l->model_x + 8, "%+8.1f %+9.1f",
                  b->fnom > 0 ? 100 * (f - b->fnom) / b->fnom : 0, margin);
    }
    if (!in)
        attroff(app_attr_bad(a));
}

static void draw(screen_t *s, app_t *a)
{
    int cur_col = ((bands_screen_t *)s)->col;
    bands_layout_t l = layout_of();
    static const char *const col[NCOLS] = {"v [m/s]", "min [N]", "nominal", "max [N]", "tol %"};
    app_print(ROWS_Y - 1, 1, "%-12s %2s", "direction", "#");
    cell_grid_t g = grid_of(&l);
    for (int j = 0; j < NCOLS; j++)
        app_print(ROWS_Y - 1, cell_grid_x(&g, j), "%*s", l.col_w - 1, col[j]);
    app_print(ROWS_Y - 1, l.model_x, "%s", l.wide ? " model   F-nom %  margin N" : "model");
    list_view_t *lv = &s->list;
    list_view_frame_t f = list_view_draw(lv, rows(s, a), ROWS_Y, LINES - 6, 1);
    int labels = 0; /* rows whose tol_pct label differs from min/max */
    for (int r = 0; r < f.count; r++) {
        int row = lv->top + r, y = f.y + r, k, i;
        const band_row_t *b = row_at(a, row, &k, &i);
        double v[4] = {b->velocity, b->fmin, b->fnom, b->fmax};
        app_print(y, 1, "%-12s %2d", direction_name((direction_t)k), i + 1);
        for (int j = 0; j < NCOLS; j++) {
            bool cur = row == lv->sel && j == cur_col;
            if (j < 4) {
                cell_grid_print(&g, y, j, cur, "%*.6g", l.col_w - 1, v[j]);
            } else { /* the tolerance min and max really give, not the file's label */
                char t[32];
                tol_text(b, a->ascii, t, sizeof t);
                cell_grid_print(&g, y, j, cur, "%*s", l.col_w - 1, t);
            }
        }
        if (fabs(b->tol_pct - tol_of(b)) > 0.05)
            labels++;
        draw_model(a, &l, b, k, i, y);
    }
    if (labels > 0)
        app_print(LINES - 3, 1,
                  "tol %% is from min/max; the case's tol_pct label differs on %d row%s "
                  "(unused)",
                  labels, labels > 1 ? "s" : "");
}

/* A press picks the row and the cell under it, the wheel scrolls. */
static reaction_t mouse(screen_t *s, app_t *a, int y, int x, int wheel)
{
    bands_layout_t l = layout_of(); /* the geometry draw used */
    cell_grid_t g = grid_of(&l);
    return cell_grid_mouse(&g, &((bands_screen_t *)s)->col, &s->list, rows(s, a), y, x, wheel);
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    int dir, idx;
    const band_row_t *b = row_at(a, i, &dir, &idx);
    snprintf(buf, n, "%s %d %g %g %g %g", direction_name((direction_t)dir), idx + 1, b->velocity,
             b->fmin, b->fnom, b->fmax);
}

/* The half-width of [min, max] around nominal, in per cent: what the band
 * really allows (a band written as +-10 % with a label of 15 shows 10). */
static double tol_of(const band_row_t *b)
{
    double lo, hi;
    return bands_tolerance(b, &lo, &hi) ? 0.5 * (lo + hi) : 0.0;
}

/* "±10.0" for a band symmetric around nominal, "-8.0/+12.0" otherwise
 * (digits: "%.1f", or "%.10g" for the prompt). */
static void tol_text_fmt(const band_row_t *b, bool ascii, bool full, char *buf, size_t n)
{
    double lo, hi;
    if (!bands_tolerance(b, &lo, &hi))
        snprintf(buf, n, "-");
    else if (full && fabs(lo - hi) < 1e-9 * fmax(lo, 1.0))
        snprintf(buf, n, "%.10g", 0.5 * (lo + hi));
    else if (full)
        snprintf(buf, n, "-%.10g/+%.10g", lo, hi);
    else if (fabs(lo - hi) < 0.05)
        snprintf(buf, n, "%s%.1f", ascii ? "+-" : "\u00b1", 0.5 * (lo + hi));
    else
        snprintf(buf, n, "-%.1f/+%.1f", lo, hi);
}

static void tol_text(const band_row_t *b, bool ascii, char *buf, size_t n)
{
    tol_text_fmt(b, ascii, false, buf, n);
}

/* A number, all of t; false otherwise. */
static bool number(const char *t, double *x)
{
    char *end;
    *x = strtod(t, &end);
    return end != t && !*end && isfinite(*x);
}

/* The tolerance typed: "10" (or "+-10", "±10") a symmetric band, "-8/+12"
 * (or "8/12") an asymmetric one; false when it is neither. */
static bool parse_tol(const char *t, double *lo, double *hi)
{
    if (!strncmp(t, "+-", 2))
        t += 2;
    else if (!strncmp(t, "\u00b1", strlen("\u00b1")))
        t += strlen("\u00b1");
    const char *slash = strchr(t, '/');
    if (!slash)
        return number(t, lo) && (*hi = *lo, *lo >= 0);
    char a[64];
    snprintf(a, sizeof a, "%.*s", (int)(slash - t), t);
    const char *b = slash[1] == '+' ? slash + 2 : slash + 1;
    return number(a[0] == '-' ? a + 1 : a, lo) && number(b, hi) && *lo >= 0 && *hi >= 0;
}

/* The edit of cell col of b from the text typed (bands_edit_row's rules). */
static int set_cell(band_row_t *b, int col, const char *t, err_t *e)
{
    double x, hi;
    if (col == BAND_TOLERANCE) {
        if (!parse_tol(t, &x, &hi))
            return err_set(e, SO_ERR_INPUT,
                           "'%s' is not a tolerance (10 for -+10 %%, -8/+12 for -8 %% and +12 %%)",
                           t);
        return bands_set_tolerance(b, x, hi, e);
    }
    if (!number(t, &x))
        return err_set(e, SO_ERR_INPUT, "'%s' is not a number", t);
    return bands_edit_row(b, (band_field_t)col, x, e);
}

static reaction_t typed(app_t *a, void *ctx, const char *t)
{
    bands_screen_t *bs = ctx;
    int dir, idx;
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    if (!c) {
        err_set(&e, SO_ERR_RUN, "out of memory: the band is unchanged");
        return app_fail(a, &e);
    }
    *c = *a->c;
    row_at(a, bs->base.list.sel, &dir, &idx);
    band_row_t *b = &c->band[dir].row[idx];
    reaction_t r = REACT_DRAW;
    if (set_cell(b, bs->col, t, &e) || bands_check_row(&c->band[dir], idx, NULL, &e) ||
        case_io_validate(c, &e)) { /* which row: the list may have scrolled (review) */
        app_say(a, true, "refused: %s band row %d: %s", direction_name((direction_t)dir), idx + 1,
                e.msg);
    } else if (app_push_undo(a, &e)) {
        app_fail(a, &e);
    } else {
        *a->c = *c;
        char tol[32], aim[96] = "";
        tol_text(b, a->ascii, tol, sizeof tol);
        /* eq. 11 measures from min and max: the signed eps_DF aims at the
         * band's middle, which is the nominal only in a symmetric band */
        double mid = 0.5 * (b->fmin + b->fmax);
        if (a->c->objectives.df_mode == DF_SIGNED_MEAN &&
            fabs(mid - b->fnom) > 1e-9 * fabs(b->fnom))
            snprintf(aim, sizeof aim, "; eq. 11 aims at %g", mid);
        if (bs->col == BAND_MIN || bs->col == BAND_MAX) /* what the edit did to the band */
            app_say(a, false, "%s row %d %s %g N: nominal %g N kept, tolerance %s %%%s",
                    direction_name((direction_t)dir), idx + 1, bs->col == BAND_MIN ? "min" : "max",
                    bs->col == BAND_MIN ? b->fmin : b->fmax, b->fnom, tol, aim);
        else
            app_say(a, false, "%s row %d updated: %g / %g / %g N, tolerance %s %%%s",
                    direction_name((direction_t)dir), idx + 1, b->fmin, b->fnom, b->fmax, tol, aim);
        r = REACT_EVAL;
    }
    free(c);
    return r;
}

/* Enter: the cell's editor, prefilled, the rule of its column above it. */
static reaction_t k_enter(screen_t *s, app_t *a, int key)
{
    (void)key;
    int dir, idx, col = ((bands_screen_t *)s)->col;
    const band_row_t *b = row_at(a, s->list.sel, &dir, &idx);
    double v[NCOLS] = {b->velocity, b->fmin, b->fnom, b->fmax, tol_of(b)};
    static const char *const name[NCOLS] = {"velocity m/s", "min N", "nominal N", "max N", "tol %"};
    static const char *const hint[NCOLS] = {
        "velocity in (0, 20] m/s, above the row before and below the row after",
        "min > 0, up to the nominal (eps_DF's target: kept)",
        "nominal: min and max keep their distances from it in %",
        "max from the nominal up (the nominal, eps_DF's target, is kept)",
        "tolerance %: 10 = nominal -+10 % (0 < x < 100), -8/+12 = -8 % and +12 %"};
    char init[64], label[160];
    if (col == BAND_TOLERANCE) /* an asymmetric band's two sides: Enter keeps them */
        tol_text_fmt(b, a->ascii, true, init, sizeof init);
    else
        snprintf(init, sizeof init, "%.10g", v[col]);
    snprintf(label, sizeof label, "%s row %d %s", direction_name((direction_t)dir), idx + 1,
             name[col]);
    app_prompt(a, label, init, typed, s);
    app_prompt_hint(a, hint[col]);
    return REACT_DRAW;
}

static reaction_t k_column(screen_t *s, app_t *a, int key)
{
    (void)a;
    bands_layout_t l = layout_of();
    cell_grid_t g = grid_of(&l);
    return cell_grid_key(&g, &((bands_screen_t *)s)->col, key);
}

/* A row between two rows takes their mean velocity and forces; after the
 * last it extends the last two rows' line (or copies a single row) at 1.25x
 * the velocity, kept below CASE_MAX_VELOCITY.  Either way it is a band the
 * neighbours already imply, not a copy that the design misses at once. */
static band_row_t new_row(const band_t *b, int idx)
{
    const band_row_t *p = &b->row[idx];
    band_row_t r = *p;
    if (idx + 1 < b->n) {
        const band_row_t *q = &b->row[idx + 1];
        r.velocity = 0.5 * (p->velocity + q->velocity);
        r.fmin = 0.5 * (p->fmin + q->fmin);
        r.fnom = 0.5 * (p->fnom + q->fnom);
        r.fmax = 0.5 * (p->fmax + q->fmax);
    } else {
        r.velocity = fmin(p->velocity * 1.25, 0.5 * (p->velocity + CASE_MAX_VELOCITY));
        if (idx > 0) {
            const band_row_t *o = &b->row[idx - 1];
            double t = (r.velocity - p->velocity) / (p->velocity - o->velocity);
            r.fmin = p->fmin + t * (p->fmin - o->fmin);
            r.fnom = p->fnom + t * (p->fnom - o->fnom);
            r.fmax = p->fmax + t * (p->fmax - o->fmax);
        }
    }
    r.tol_pct = r.fnom > 0 ? 100 * (r.fmax - r.fmin) / (2 * r.fnom) : 0;
    return r;
}

/* a: a row after the cursor, between its neighbours. */
static reaction_t k_add(screen_t *s, app_t *a, int key)
{
    (void)key;
    int dir, idx;
    row_at(a, s->list.sel, &dir, &idx);
    band_t b = a->c->band[dir];
    if (b.n >= CASE_MAX_BAND_ROWS) {
        app_say(a, true, "at most %d rows", CASE_MAX_BAND_ROWS);
        return REACT_DRAW;
    }
    band_row_t r = new_row(&b, idx);
    memmove(&b.row[idx + 2], &b.row[idx + 1], sizeof(band_row_t) * (size_t)(b.n - idx - 1));
    b.row[idx + 1] = r;
    b.n++;
    err_t e = {0};
    int bad;
    if (bands_check(&b, &bad, NULL, &e)) {
        app_say(a, true, "refused: row %d: %s", bad + 1, e.msg);
        return REACT_DRAW;
    }
    if (app_push_undo(a, &e))
        return app_fail(a, &e);
    a->c->band[dir] = b;
    s->list.sel++;
    app_say(a, false, "row added between its neighbours: edit its velocity and forces");
    return REACT_EVAL;
}

static reaction_t k_delete(screen_t *s, app_t *a, int key)
{
    (void)key;
    int dir, idx;
    row_at(a, s->list.sel, &dir, &idx);
    band_t *b = &a->c->band[dir];
    if (b->n <= 1) {
        app_say(a, true, "refused: a band needs at least one row");
        return REACT_DRAW;
    }
    err_t e = {0};
    if (app_push_undo(a, &e))
        return app_fail(a, &e);
    memmove(&b->row[idx], &b->row[idx + 1], sizeof(band_row_t) * (size_t)(b->n - idx - 1));
    b->n--;
    app_say(a, false, "row deleted");
    return REACT_EVAL; /* one row fewer: the loop clamps the cursor */
}

static const screen_key_t keys[] = {
    {KEY_LEFT, "Left Right", "the previous / next cell of the row (h l too)", NULL, k_column},
    {'h', NULL, NULL, NULL, k_column},
    {KEY_RIGHT, NULL, NULL, NULL, k_column},
    {'l', NULL, NULL, NULL, k_column},
    {'\n', "Enter", "edit the cell (Esc cancels)", NULL, k_enter},
    {KEY_ENTER, NULL, NULL, NULL, k_enter},
    {'a', "a", "add a band row after the cursor", "Add", k_add},
    {'d', "d", "delete the band row", "Delete", k_delete},
};

const screen_ops_t screen_bands = {
    .name = "Bands",
    .fkey = 3,
    .letter = 'B',
    .what = "Bands screen: tolerance bands (Tables 4, 5)",
    .bar = "Bands",
    .size = sizeof(bands_screen_t),
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .mouse = mouse,
    .keys = SCREEN_KEYS(keys),
};
