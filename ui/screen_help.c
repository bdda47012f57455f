/* Help screen (F1, ?): every key, generated from the key tables — the keys
 * that show each screen, the list keys, each screen's own keys (named with
 * their screen), the keys of every screen — as a list that scrolls, each
 * description wrapped to the width (text_wrap). */
#include <curses.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "screen.h"
#include "text_wrap.h"

typedef struct {
    char keys[16];
    const char *name, *screen, *what;
} help_line_t;

typedef struct {
    screen_t base;           /* its list: the wrapped rows */
    const screen_set_t *set; /* the keys it lists */
    int lines;               /* entries */
    help_line_t *line;       /* each entry (name NULL: the keys of a screen) */
    int name_w, indent;      /* the keys' column, the columns before the descriptions */
} help_t;

/* Entry *line of table t (those with a name and a text), counting down. */
static bool key_line(const screen_key_t *t, int n, const char *screen, int *line, help_line_t *h)
{
    for (int i = 0; i < n; i++)
        if (t[i].name && t[i].what && (*line)-- == 0) {
            *h = (help_line_t){"", t[i].name, screen, t[i].what};
            return true;
        }
    return false;
}

/* Help line `line`; false past the last. */
static bool help_line(const screen_set_t *set, int line, help_line_t *h)
{
    for (int i = 0; i < set->n; i++) {
        const screen_ops_t *o = set->screen[i]->ops;
        if (o->what && line-- == 0) {
            *h = (help_line_t){"", NULL, "", o->what};
            screen_keys_name(o, h->keys, sizeof h->keys);
            h->name = h->keys;
            return true;
        }
    }
    if (key_line(set->nav, set->nnav, "", &line, h))
        return true;
    for (int i = 0; i < set->n; i++) {
        const screen_ops_t *o = set->screen[i]->ops;
        if (key_line(o->keys, o->nkeys, o->name, &line, h))
            return true;
    }
    return key_line(set->global, set->nglobal, "", &line, h);
}

static const char *name_of(const help_line_t *l)
{
    return l->name ? l->name : l->keys;
}

/* The layout: from HELP_X the keys and the screen in columns at least
 * NAME_W and SCREEN_W wide, as wide as the widest of the table's (keys
 * without a screen may take its column; "Right Left" of "Sensitivity" once
 * pushed its description out of the column), then the description,
 * wrapped in the columns left, its rows under its first. */
enum { HELP_X = 3, NAME_W = 10, SCREEN_W = 10 };

/* The entries, made once (the key tables are const). */
static int init(screen_t *s, const screen_set_t *set, err_t *e)
{
    help_t *h = (help_t *)s;
    help_line_t l;
    h->set = set;
    while (help_line(set, h->lines, &l))
        h->lines++;
    h->line = calloc((size_t)h->lines + 1, sizeof *h->line);
    if (!h->line)
        return err_set(e, SO_ERR_RUN, "out of memory for %d help lines", h->lines);
    int sw = SCREEN_W, alone = 0; /* the screen column; keys without a screen */
    h->name_w = NAME_W;
    for (int i = 0; i < h->lines; i++) {
        const help_line_t *l = &h->line[i];
        help_line(set, i, &h->line[i]);
        if (l->name == l->keys) /* it points into its own copy */
            h->line[i].name = NULL;
        int nw = (int)strlen(name_of(l)) + 1, w = (int)strlen(l->screen) + 1;
        if (!l->screen[0]) /* they take the screen column's room */
            alone = nw > alone ? nw : alone;
        else
            h->name_w = nw > h->name_w ? nw : h->name_w;
        sw = w > sw ? w : sw;
    }
    h->indent = h->name_w + sw > alone ? h->name_w + sw : alone;
    return SO_OK;
}

static void fini(screen_t *s)
{
    free(((help_t *)s)->line);
}

/* The descriptions' width; without a screen (COLS 0: no terminal, as in a
 * unit test of the table) nothing wraps: a row per entry. */
static int text_width(void)
{
    return COLS > 0 ? COLS - 1 - HELP_X : 1 << 20;
}

/* Columns before every description. */
static int indent(const help_t *h)
{
    return h->indent;
}

/* Columns of entry l's keys (keys without a screen take its column's room). */
static int name_width(const help_t *h, const help_line_t *l)
{
    int nw = (int)strlen(name_of(l)) + 1;
    return nw > h->name_w ? nw : h->name_w;
}

static const char *what(const void *ctx, int i, int *width)
{
    const help_t *h = ctx;
    *width -= indent(h);
    return h->line[i].what;
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)a;
    const help_t *h = (const help_t *)s;
    return text_wrap_rows(h->lines, what, h, text_width());
}

/* `/` finds an entry by its first row, which stands for all of it. */
static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)a;
    const help_t *h = (const help_t *)s;
    int k, line;
    buf[0] = '\0';
    if (text_wrap_row(h->lines, what, h, text_width(), i, &k, &line) && line == 0)
        snprintf(buf, n, "%s %s %s", name_of(&h->line[k]), h->line[k].screen, h->line[k].what);
}

static void draw(screen_t *s, app_t *a)
{
    help_t *h = (help_t *)s;
    mvprintw(2, 1, "Keys (screen-specific ones name their screen)");
    list_view_t *lv = &s->list;
    int k, line, sel = -1;
    if (text_wrap_row(h->lines, what, h, text_width(), lv->sel, &k, &line))
        sel = k;        /* the selected entry: every row of it reversed */
    int keep = lv->sel; /* the view takes the selected entry's last row too */
    if (sel >= 0)
        lv->sel += text_wrap_count(h->line[sel].what, text_width() - indent(h)) - 1 - line;
    list_view_frame_t f = list_view_draw(lv, rows(s, a), 3, LINES - 6, HELP_X);
    lv->sel = keep;
    for (int r = 0; r < f.count; r++) {
        size_t off, len;
        if (!text_wrap_row(h->lines, what, h, text_width(), lv->top + r, &k, &line))
            break;
        const help_line_t *l = &h->line[k];
        int w = text_width() - indent(h), nw = name_width(h, l);
        if (!text_wrap_line(l->what, w, line, &off, &len))
            break;
        if (k == sel)
            attron(A_REVERSE);
        if (line == 0)
            app_print(f.y + r, HELP_X, "%-*s %-*s %.*s", nw - 1, name_of(l), indent(h) - nw - 1,
                      l->screen, (int)len, l->what + off);
        else
            app_print(f.y + r, HELP_X + indent(h), "%.*s", (int)len, l->what + off);
        if (k == sel)
            attroff(A_REVERSE);
    }
}

const screen_ops_t screen_help = {
    .name = "Help",
    .fkey = 1,
    .letter = '?',
    .what = "help: this list (generated from the key table)",
    .bar = "Help",
    .size = sizeof(help_t),
    .init = init,
    .fini = fini,
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
};
