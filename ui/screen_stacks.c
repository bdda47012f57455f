/* Stacks screen (F9, K): the valves' disc stacks from the seat outwards
 * (model.md §5.2), each entry's diameter, thickness and count with its disc
 * stress at the top stress velocity for the design on screen, the critical
 * disc marked; Enter edits a cell, a adds a disc entry after the cursor, d
 * deletes one.  The design entry's thickness and count are the design
 * variables (the Design screen); a crossover (ring) shim is an entry
 * narrower than a disc on each side. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "cell_grid.h"
#include "screen.h"
#include "units.h"

typedef struct {
    screen_t base; /* the rows: the rebound stack's entries, then the compression's */
    int col;       /* the cell: diameter, thickness, count */
    /* the views of the case and design they were made for (made again when
     * either changes: a view runs the quasi-static model) */
    case_stack_view_t view[DIR_COUNT];
    int view_rc[DIR_COUNT];
    char view_err[DIR_COUNT][256];
    case_t *seen;
    int seen_level[CASE_NVARS];
    bool have;
} stacks_screen_t;

/* The layout, for drawing and for the mouse: rows from ROWS_Y, the NCOLS
 * cells (cell_grid) COL_W wide, then the entry's note and its stress. */
enum { ROWS_Y = 3, NCOLS = 3, COL_W = 11, CELLS_X = 17, NOTE_X = CELLS_X + NCOLS * COL_W + 1 };
enum { NOTE_W = 16, SIGMA_X = NOTE_X + NOTE_W + 1 }; /* the stress ends at column 76 */

static const cell_grid_t grid = {CELLS_X, COL_W, NCOLS};

static void fini(screen_t *s)
{
    free(((stacks_screen_t *)s)->seen);
}

/* The views of the case on screen, made again when it or the design changed. */
static void refresh_views(stacks_screen_t *ss, const app_t *a)
{
    if (!ss->seen && !(ss->seen = malloc(sizeof *ss->seen)))
        return;
    if (ss->have && !memcmp(ss->seen, a->c, sizeof *a->c) &&
        !memcmp(ss->seen_level, a->level, sizeof ss->seen_level))
        return;
    *ss->seen = *a->c;
    memcpy(ss->seen_level, a->level, sizeof ss->seen_level);
    design_t d;
    err_t e = {0};
    int rc = case_design_from_levels(a->c, a->level, &d, &e);
    for (int k = 0; k < DIR_COUNT; k++) {
        if (!rc)
            ss->view_rc[k] = case_stack_view(a->c, &d, (direction_t)k, &ss->view[k], &e);
        else
            ss->view_rc[k] = rc;
        if (ss->view_rc[k]) {
            ss->view[k].n = 0;
            snprintf(ss->view_err[k], sizeof ss->view_err[k], "%.250s", e.msg);
        }
    }
    ss->have = true;
}

/* The rows of the views; a view is a cache of the case (made again when the
 * case changed), so counting them may make them. */
static int rows(const screen_t *s, const app_t *a)
{
    stacks_screen_t *ss = (stacks_screen_t *)s;
    refresh_views(ss, a);
    return ss->view[0].n + ss->view[1].n;
}

/* Row r's valve and entry. */
static const case_stack_row_t *row_at(const stacks_screen_t *ss, int r, int *k, int *i)
{
    int n0 = ss->view[0].n;
    *k = r < n0 ? 0 : 1;
    *i = r < n0 ? r : r - n0;
    return &ss->view[*k].row[*i];
}

static void draw_row(const stacks_screen_t *ss, const app_t *a, int row, int y, bool sel)
{
    int k, i;
    const case_stack_row_t *en = row_at(ss, row, &k, &i);
    const case_stack_view_t *v = &ss->view[k];
    double cell[NCOLS] = {en->diameter / MM, en->thickness / MM, en->count};
    app_print(y, 1, "%-12s %2d", direction_name((direction_t)k), i + 1);
    for (int j = 0; j < NCOLS; j++)
        cell_grid_print(&grid, y, j, sel && j == ss->col, j == 2 ? "%10.0f" : "%10.4g", cell[j]);
    char note[64] = "";
    if (en->design)
        snprintf(note, sizeof note, "design x%d x%d", (k == DIR_REBOUND ? VAR_HR : VAR_HC) + 1,
                 (k == DIR_REBOUND ? VAR_HR : VAR_HC) + 2);
    else if (en->crossover)
        snprintf(note, sizeof note, "ring %.3g mm gap", en->count * en->thickness / MM);
    app_print(y, NOTE_X, "%-*.*s", NOTE_W, NOTE_W, note);
    if (isfinite(en->sigma)) {
        bool crit = i == v->critical, over = en->sigma > a->c->constraints.max_stress;
        if (over)
            attron(app_attr_bad(a));
        app_print(y, SIGMA_X, "%8.1f%s", en->sigma / MPA, crit ? " *" : "");
        if (over)
            attroff(app_attr_bad(a));
    }
}

static void draw(screen_t *s, app_t *a)
{
    stacks_screen_t *ss = (stacks_screen_t *)s;
    refresh_views(ss, a);
    const case_stack_view_t *v = &ss->view[0];
    char at[40] = "", line[160];
    if (v->critical >= 0)
        snprintf(at, sizeof at, ", stresses at %.3g m/s", v->velocity);
    /* one line above the table: at 80 columns without the reference, which
     * cut the velocity ("stresses at 2" for 2.5 m/s) */
    for (int ref = 1; ref >= 0; ref--) {
        snprintf(line, sizeof line, "disc stacks, seat outwards%s: design [%d %d %d %d %d %d]%s",
                 ref ? " (model.md 5.2)" : "", a->level[0], a->level[1], a->level[2], a->level[3],
                 a->level[4], a->level[5], at);
        if (app_wrap_count(1, line) == 1)
            break;
    }
    app_print(1, 1, "%s", line);
    static const char *const head[NCOLS] = {"diam. mm", "thick. mm", "count"};
    app_print(ROWS_Y - 1, 1, "%-12s %2s", "valve", "#");
    for (int j = 0; j < NCOLS; j++)
        app_print(ROWS_Y - 1, cell_grid_x(&grid, j), "%10s", head[j]);
    app_print(ROWS_Y - 1, SIGMA_X, "%8s", a->ascii ? "sig MPa" : "\u03c3 MPa");
    list_view_t *lv = &s->list;
    list_view_frame_t f = list_view_draw(lv, rows(s, a), ROWS_Y, LINES - 7, 1);
    for (int r = 0; r < f.count; r++)
        draw_row(ss, a, lv->top + r, f.y + r, lv->top + r == lv->sel);
    int y = f.y + f.count + 1;
    if (v->critical >= 0 && y < LINES - 3) /* wrapped at words: 80 columns cut it (review) */
        y += app_print_wrap(y, 1, 3,
                            "* the critical disc of the valve (eq. 14); a ring shim narrower "
                            "than its neighbours leaves a gap");
    for (int k = 0; k < DIR_COUNT && y < LINES - 3; k++, y++) {
        const case_stack_view_t *w = &ss->view[k];
        if (ss->view_rc[k])
            app_print(y, 1, "%s stack: %s", direction_name((direction_t)k), ss->view_err[k]);
        else if (isfinite(w->gap_closing))
            app_print(y, 1, "%s: the crossover gap closes at %.4g bar junction pressure",
                      direction_name((direction_t)k), w->gap_closing / BAR);
        else if (w->critical < 0)
            app_print(y, 1, "%s: stresses not computed (%s)", direction_name((direction_t)k),
                      w->why);
        else
            y--;
    }
}

static reaction_t mouse(screen_t *s, app_t *a, int y, int x, int wheel)
{
    return cell_grid_mouse(&grid, &((stacks_screen_t *)s)->col, &s->list, rows(s, a), y, x, wheel);
}

static void row_text(const screen_t *s, const app_t *a, int r, char *buf, size_t n)
{
    (void)a;
    int k, i;
    const case_stack_row_t *en = row_at((const stacks_screen_t *)s, r, &k, &i);
    snprintf(buf, n, "%s %d %g %g %d%s", direction_name((direction_t)k), i + 1, en->diameter / MM,
             en->thickness / MM, en->count, en->design ? " design" : "");
}

/* One change of the case by op (an edit, an insert, a removal of valve k's
 * entry i), checked by the loader's rules, then kept with its undo. */
typedef int (*stack_op_t)(case_t *c, direction_t k, int i, int col, double x, err_t *e);

static reaction_t change(app_t *a, stack_op_t op, int k, int i, int col, double x, const char *done)
{
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    if (!c) {
        err_set(&e, SO_ERR_RUN, "out of memory: the stack is unchanged");
        return app_fail(a, &e);
    }
    *c = *a->c;
    reaction_t r = REACT_DRAW;
    if (op(c, (direction_t)k, i, col, x, &e) || case_io_validate(c, &e)) {
        app_say(a, true, "refused: %s", e.msg);
    } else if (app_push_undo(a, &e)) {
        app_fail(a, &e);
    } else {
        *a->c = *c;
        app_say(a, false, "%s stack entry %d %s", direction_name((direction_t)k), i + 1, done);
        r = REACT_EVAL;
    }
    free(c);
    return r;
}

static int op_edit(case_t *c, direction_t k, int i, int col, double x, err_t *e)
{
    return case_stack_edit(c, k, i, (case_stack_field_t)col, col == 2 ? x : x * MM, e);
}

static int op_insert(case_t *c, direction_t k, int i, int col, double x, err_t *e)
{
    (void)col, (void)x;
    return case_stack_insert(c, k, i, e);
}

static int op_remove(case_t *c, direction_t k, int i, int col, double x, err_t *e)
{
    (void)col, (void)x;
    return case_stack_remove(c, k, i, e);
}

static reaction_t typed(app_t *a, void *ctx, const char *t)
{
    stacks_screen_t *ss = ctx;
    int k, i;
    row_at(ss, ss->base.list.sel, &k, &i);
    char *end;
    double x = strtod(t, &end);
    if (end == t || *end || !isfinite(x)) {
        app_say(a, true, "refused: '%s' is not a number", t);
        return REACT_DRAW;
    }
    return change(a, op_edit, k, i, ss->col, x, "updated");
}

/* Enter: the cell's editor with its value, its rule above it. */
static reaction_t k_enter(screen_t *s, app_t *a, int key)
{
    (void)key;
    stacks_screen_t *ss = (stacks_screen_t *)s;
    if (rows(s, a) == 0)
        return REACT_NONE;
    int k, i;
    const case_stack_row_t *en = row_at(ss, s->list.sel, &k, &i);
    static const char *const name[NCOLS] = {"diameter mm", "thickness mm", "count"};
    static const char *const hint[NCOLS] = {
        "outer diameter 1..400 mm, above the clamp diameter",
        "disc thickness 0.01..2 mm (the design entry's: the Design screen, x1 x2 / x3 x4)",
        "discs of this diameter and thickness, 1..64 (the design entry's: the Design screen)"};
    double v[NCOLS] = {en->diameter / MM, en->thickness / MM, en->count};
    char init[64], label[128];
    snprintf(init, sizeof init, "%.10g", v[ss->col]);
    snprintf(label, sizeof label, "%s stack entry %d %s", direction_name((direction_t)k), i + 1,
             name[ss->col]);
    app_prompt(a, label, init, typed, s);
    app_prompt_hint(a, hint[ss->col]);
    return REACT_DRAW;
}

static reaction_t k_column(screen_t *s, app_t *a, int key)
{
    (void)a;
    return cell_grid_key(&grid, &((stacks_screen_t *)s)->col, key);
}

static reaction_t k_add(screen_t *s, app_t *a, int key)
{
    (void)key;
    if (rows(s, a) == 0)
        return REACT_NONE;
    int k, i;
    row_at((stacks_screen_t *)s, s->list.sel, &k, &i);
    reaction_t r = change(a, op_insert, k, i, 0, 0, "has a disc entry after it: edit its cells");
    if (r & REACT_EVAL)
        s->list.sel++;
    return r;
}

static reaction_t k_delete(screen_t *s, app_t *a, int key)
{
    (void)key;
    if (rows(s, a) == 0)
        return REACT_NONE;
    int k, i;
    row_at((stacks_screen_t *)s, s->list.sel, &k, &i);
    return change(a, op_remove, k, i, 0, 0, "deleted");
}

static const screen_key_t keys[] = {
    {KEY_LEFT, "Left Right", "the previous / next cell of the entry (h l too)", NULL, k_column},
    {'h', NULL, NULL, NULL, k_column},
    {KEY_RIGHT, NULL, NULL, NULL, k_column},
    {'l', NULL, NULL, NULL, k_column},
    {'\n', "Enter", "edit the cell (Esc cancels)", NULL, k_enter},
    {KEY_ENTER, NULL, NULL, NULL, k_enter},
    {'a', "a", "add a disc entry after the cursor (2 mm narrower, one disc)", "Add", k_add},
    {'d', "d", "delete the entry (not the design's)", "Delete", k_delete},
};

const screen_ops_t screen_stacks = {
    .name = "Stacks",
    .fkey = 9,
    .letter = 'K',
    .what = "Stacks screen: the valves' disc stacks, each entry's stress",
    .bar = NULL,
    .size = sizeof(stacks_screen_t),
    .fini = fini,
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .mouse = mouse,
    .keys = SCREEN_KEYS(keys),
};
