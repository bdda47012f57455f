/* Model screen (F4, M): every case parameter with its unit and allowed
 * range, grouped; Enter edits one with the loader's own rules. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "screen.h"

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    (void)a;
    return case_io_field_count();
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    (void)a;
    case_field_info_t info;
    case_io_field_info(i, &info);
    snprintf(buf, n, "%s.%s %s", info.group, info.key, info.doc);
}

/* The layout: the group column as wide as the longest group (up to a
 * quarter of the width), the key column what the value and unit leave; on a
 * wide terminal the key column as wide as the longest key, a wider value
 * and after the unit the allowed range and the meaning. */
enum { WIDE_COLS = 120 };

typedef struct {
    int gw, kx, kw, vw,
        dx; /* group width, key column and width, value width, doc column (0: none) */
} model_layout_t;

static model_layout_t layout_of(void)
{
    int gw = 1, keyw = 1;
    for (int i = 0; i < case_io_field_count(); i++) {
        case_field_info_t info;
        case_io_field_info(i, &info);
        gw = (int)strlen(info.group) > gw ? (int)strlen(info.group) : gw;
        keyw = (int)strlen(info.key) > keyw ? (int)strlen(info.key) : keyw;
    }
    if (gw > COLS / 4)
        gw = COLS / 4;
    model_layout_t l = {gw, 1 + gw + 1, 0, 12, 0};
    if (COLS < WIDE_COLS) {
        l.kw = COLS - 1 - l.kx - 1 - 12 - 1 - 8;
        return l;
    }
    l.kw = keyw < 40 ? keyw : 40;
    l.vw = 24;
    l.dx = l.kx + l.kw + 1 + l.vw + 1 + 8 + 2;
    return l;
}

static void draw(screen_t *s, app_t *a)
{
    list_view_t *lv = &s->list;
    /* the selected parameter's meaning and range under the list, whole:
     * wrapped, up to four lines (the longest, a refine setting's, needs
     * four at 80 columns), the list giving them the lines */
    char about[640] = "";
    if (lv->sel >= 0 && lv->sel < case_io_field_count()) {
        case_field_info_t info;
        case_io_field_info(lv->sel, &info);
        snprintf(about, sizeof about, "%s  allowed %s", info.doc, info.range);
    }
    int nl = app_wrap_count(1, about);
    nl = nl < 4 ? nl : 4;
    list_view_frame_t f = list_view_draw(lv, case_io_field_count(), 2, LINES - 4 - nl, 1);
    model_layout_t l = layout_of();
    const char *group = "";
    for (int r = 0; r < f.count; r++) {
        int i = lv->top + r, y = f.y + r;
        case_field_info_t info;
        char val[64];
        case_io_field_info(i, &info);
        case_io_field_format(a->c, i, val, sizeof val);
        if (strcmp(group, info.group) || r == 0) /* the top-level keys: group "" */
            app_print(y, 1, "%-*.*s", l.gw, l.gw, info.group[0] ? info.group : "(top)");
        group = info.group;
        if (i == lv->sel)
            attron(A_REVERSE);
        app_print(y, l.kx, "%-*.*s %*.*s %-8.8s", l.kw, l.kw, info.key, l.vw, l.vw, val, info.unit);
        if (i == lv->sel)
            attroff(A_REVERSE);
        if (l.dx)
            app_print(y, l.dx, "%-22s %s", info.range, info.doc);
    }
    app_print_wrap(LINES - 2 - nl, 1, nl, about);
}

static reaction_t typed(app_t *a, void *ctx, const char *t)
{
    const screen_t *s = ctx;
    return app_edit_field(a, s->list.sel, t) ? REACT_DRAW : REACT_EVAL;
}

/* Enter: the parameter's editor, prefilled, its range and meaning above. */
static reaction_t k_enter(screen_t *s, app_t *a, int key)
{
    (void)key;
    char init[64], label[160], hint[256];
    case_field_info_t info;
    case_io_field_info(s->list.sel, &info);
    case_io_field_format(a->c, s->list.sel, init, sizeof init);
    snprintf(label, sizeof label, "%.40s%s%.50s %.60s", info.group, info.group[0] ? "." : "",
             info.key, info.range); /* a top-level key (group "") without the dot */
    app_prompt(a, label, init, typed, s);
    snprintf(hint, sizeof hint, "allowed %.60s %.20s: %.150s", info.range, info.unit, info.doc);
    app_prompt_hint(a, hint);
    return REACT_DRAW;
}

static const screen_key_t keys[] = {
    {'\n', "Enter", "edit the parameter (its range is checked as in a case file)", NULL, k_enter},
    {KEY_ENTER, NULL, NULL, NULL, k_enter},
};

const screen_ops_t screen_model = {
    .name = "Model",
    .fkey = 4,
    .letter = 'M',
    .what = "Model screen: the case's model parameters",
    .bar = "Model",
    .size = sizeof(screen_t),
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .keys = SCREEN_KEYS(keys),
};
