/* keymap — the keys of every screen, the key bar and the dispatch of input
 * (keymap.h).  The tables here and each screen's own (screen_ops_t.keys)
 * generate Help and the key bar. */
#include "keymap.h"

#include <curses.h>
#include <stdio.h>
#include <string.h>

#include "compare.h"
#include "files.h"

/* ------------------------------------------------------------ the keys */

/* The list keys: the shown screen's list (a screen's own entry for the same
 * key comes first: Design pages its force table). */
static reaction_t k_nav(screen_t *s, app_t *a, int key)
{
    return screen_list_key(&s->list, screen_rows(s, a), key);
}

/* ---- `/` search in the shown screen's list */
typedef struct {
    const screen_t *s;
    const app_t *a;
} search_ctx_t;

static const char *row_text(void *ctx, int i, char *buf, int n)
{
    const search_ctx_t *x = ctx;
    buf[0] = '\0';
    if (x->s->ops->row_text)
        x->s->ops->row_text(x->s, x->a, i, buf, (size_t)n);
    return buf;
}

static reaction_t typed_search(app_t *a, void *ctx, const char *t)
{
    screen_t *s = ctx;
    snprintf(a->search, sizeof a->search, "%s", t);
    int n = screen_rows(s, a);
    search_ctx_t x = {s, a};
    if (n == 0 || !t[0])
        app_say(a, true, "nothing to search");
    else if (list_view_search(&s->list, n, t, row_text, &x))
        app_say(a, false, "/%s: row %d (/ Enter: the next)", t, s->list.sel + 1);
    else
        app_say(a, true, "/%s: not found", t);
    return REACT_DRAW;
}

static reaction_t k_search(screen_t *s, app_t *a, int key)
{
    (void)key;
    if (screen_rows(s, a) == 0) {
        app_say(a, true, "no list to search on this screen");
        return REACT_DRAW;
    }
    app_prompt(a, "search", a->search, typed_search, s);
    app_prompt_hint(a, "text in a row, any case; from the row after the selection, round the end");
    return REACT_DRAW;
}

static reaction_t k_grid(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    a->grid = !a->grid;
    app_say(a, false, "grid %s", a->grid ? "on" : "off");
    return REACT_PLOT;
}

static reaction_t k_undo(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return app_undo(a);
}

static reaction_t k_redo(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return app_redo(a);
}

static reaction_t k_save(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return files_save(a);
}

static reaction_t k_save_now(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return files_save_now(a);
}

static reaction_t k_open(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return files_open(a);
}

static reaction_t k_export(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return files_export(a);
}

static reaction_t k_picture(screen_t *s, app_t *a, int key)
{
    (void)key;
    return files_picture(a, s);
}

static reaction_t k_compare(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return compare_pick(a);
}

static reaction_t k_repaint(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)a;
    (void)key;
    return REACT_REPAINT;
}

/* q, F10, Ctrl-C and Ctrl-Q alike: unsaved edits are never lost without a
 * y; a running optimization is a process of its own and goes on (so the
 * question says, when there is one). */
static reaction_t k_quit(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    if (!app_modified(a))
        return REACT_QUIT;
    a->asking_quit = true;
    app_say(a, true, "unsaved changes%s: quit anyway? (y = quit, n = stay, s = save first)",
            a->opt->running ? " (an optimization is running: it goes on in the background)" : "");
    return REACT_DRAW;
}

static reaction_t k_none(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)a;
    (void)key;
    return REACT_NONE;
}

const screen_key_t keymap_nav[] = {
    {KEY_UP, "Up k", "move up", NULL, k_nav},
    {'k', NULL, NULL, NULL, k_nav},
    {KEY_DOWN, "Down j", "move down", NULL, k_nav},
    {'j', NULL, NULL, NULL, k_nav},
    {KEY_PPAGE, "PgUp", "page up", NULL, k_nav},
    {KEY_NPAGE, "PgDn", "page down", NULL, k_nav},
    {KEY_HOME, "Home g", "first row", NULL, k_nav},
    {'g', NULL, NULL, NULL, k_nav},
    {KEY_END, "End G", "last row", NULL, k_nav},
    {'G', NULL, NULL, NULL, k_nav},
    {'/', "/", "search the list: the next row with the text (/ Enter: again)", NULL, k_search},
};
const int keymap_nnav = (int)(sizeof keymap_nav / sizeof keymap_nav[0]);

const screen_key_t keymap_global[] = {
    {'#', "#", "grid on the plots: on / off", NULL, k_grid},
    {'u', "u", "undo", "Undo", k_undo},
    {'U', "U", "redo", NULL, k_redo},
    {'S', "S", "save the case (atomic; the design on screen is kept as \"edited\")", "Save",
     k_save},
    {'C', "C", "compare with: the reference of Design's d ref and the plots (y: the case's)", NULL,
     k_compare},
    {'R', "R", "read (open) a case file", NULL, k_open},
    {'E', "E", "export curves.csv and pareto.csv", NULL, k_export},
    {'I', "I",
     "write the plot shown (Plots, Pareto, Optimize) as a picture: .png, .svg or .pdf by the "
     "name's extension (asks before overwriting)",
     NULL, k_picture},
    {19, "^S", "save the case to its file (no prompt once it has one)", NULL, k_save_now},
    {12, "^L", "redraw the screen", NULL, k_repaint},
    {'q', "q F10 ^C", "quit (asks when edits are unsaved: y, n, s; a run goes on)", "Quit", k_quit},
    {KEY_F(10), NULL, NULL, NULL, k_quit},
    {3, NULL, NULL, NULL, k_quit},
    {17, "^Q", "quit, as q", NULL, k_quit},
    {27, "Esc", "cancel a prompt or a question (Backspace edits, see Enter)", NULL, k_none},
    /* not keys of their own: what the other inputs do */
    {SCREEN_KEY_DOC, "y n s",
     "answers: y = yes (quit, overwrite), n or any other key = no, s = save first", NULL, NULL},
    {SCREEN_KEY_DOC, "prompt", "^U ^K ^W kill, Left Right Home End ^A ^E ^B ^F, Backspace Del ^D",
     NULL, NULL},
    {SCREEN_KEY_DOC, "prompt typing",
     "the value opens selected: a character replaces it, an editing key keeps it", NULL, NULL},
    {SCREEN_KEY_DOC, "prompt Up Down", "earlier entries of the same prompt (this session)", NULL,
     NULL},
    {SCREEN_KEY_DOC, "prompt Tab", "completes a file name (Open, Save, Export, Picture)", NULL,
     NULL},
    {SCREEN_KEY_DOC, "mouse",
     "wheel scrolls a list, a click selects its row (Bands: the cell); key bar", NULL, NULL},
};
const int keymap_nglobal = (int)(sizeof keymap_global / sizeof keymap_global[0]);

/* ------------------------------------------------------------ key bar */

/* One item of the key bar: its keys ("F2D": the F-key plain, flen bytes,
 * then the letter bold; or "u"), its label, and what a click does. */
typedef struct {
    char keys[16];
    int flen;
    const char *label;
    int screen;              /* >= 0: shows that screen */
    const screen_key_t *key; /* else: runs this key */
} bar_item_t;

/* Item i of key table t (its entries with a bar label), counting down. */
static bool bar_key(const screen_key_t *t, int n, int *i, bar_item_t *b)
{
    for (int k = 0; k < n; k++)
        if (t[k].bar && (*i)-- == 0) {
            *b = (bar_item_t){"", 0, t[k].bar, -1, &t[k]};
            snprintf(b->keys, sizeof b->keys, "%.*s", (int)strcspn(t[k].name, " "), t[k].name);
            return true;
        }
    return false;
}

/* Bar item i: the screens, the global keys, the shown screen's own. */
static bool bar_item(const screen_set_t *set, int i, bar_item_t *b)
{
    for (int k = 0; k < set->n; k++) {
        const screen_ops_t *o = set->screen[k]->ops;
        if (o->bar && i-- == 0) {
            *b = (bar_item_t){"", 0, o->bar, k, NULL};
            int w = o->fkey ? snprintf(b->keys, sizeof b->keys, "F%d", o->fkey) : 0;
            b->flen = w > 0 ? w : 0;
            snprintf(b->keys + b->flen, sizeof b->keys - (size_t)b->flen, "%c", o->letter);
            return true;
        }
    }
    const screen_ops_t *cur = screen_set_current(set)->ops;
    return bar_key(set->global, set->nglobal, &i, b) || bar_key(cur->keys, cur->nkeys, &i, b);
}

/* Width of an item: keys, label, one space (htop style). */
static int bar_width(const bar_item_t *b)
{
    return (int)strlen(b->keys) + (int)strlen(b->label) + 1;
}

/* F-keys plain, their letters bold (vt100 has no F5..F10), labels in the
 * bar's colour; items that do not fit are left out, the last needs no
 * trailing space. */
void keymap_draw_bar(const screen_set_t *set, const app_t *a)
{
    int x = 0, y = LINES - 1;
    move(y, 0);
    clrtoeol();
    bar_item_t b;
    for (int i = 0; bar_item(set, i, &b); i++) {
        if (x + bar_width(&b) - 1 > COLS - 1)
            break;
        int kl = (int)strlen(b.keys);
        mvprintw(y, x, "%.*s", b.flen, b.keys);
        attron(A_BOLD);
        mvprintw(y, x + b.flen, "%s", b.keys + b.flen);
        attroff(A_BOLD);
        attron(a->mono ? A_REVERSE : COLOR_PAIR(C_BAR));
        mvprintw(y, x + kl, "%s", b.label);
        attroff(a->mono ? A_REVERSE : COLOR_PAIR(C_BAR));
        x += bar_width(&b);
    }
}

/* A click on the key bar at column x: what the item there does. */
static reaction_t bar_click(screen_set_t *set, app_t *a, int x)
{
    bar_item_t b;
    for (int i = 0, at = 0; bar_item(set, i, &b); i++) {
        int w = bar_width(&b);
        if (at + w - 1 > COLS - 1)
            break;
        if (x >= at && x < at + w)
            return b.screen >= 0 ? screen_set_show(set, a, b.screen)
                                 : b.key->fn(screen_set_current(set), a, b.key->key);
        at += w;
    }
    return REACT_NONE;
}

/* ------------------------------------------------------------ input */

static reaction_t edit_key(app_t *a, int ch)
{
    if (ch == '\t' && a->edit_paths) {
        char list[400];
        int n = line_edit_complete_path(&a->edit, list, sizeof list);
        /* said above the prompt (the status line is the prompt now) */
        if (n < 0)
            snprintf(a->edit_hint, sizeof a->edit_hint, "Tab: cannot read that directory");
        else if (n == 0)
            snprintf(a->edit_hint, sizeof a->edit_hint, "Tab: no file matches");
        else if (n > 1)
            snprintf(a->edit_hint, sizeof a->edit_hint, "Tab: %d matches: %.200s", n, list);
        else
            a->edit_hint[0] = '\0';
        return REACT_DRAW;
    }
    line_edit_result_t r = line_edit_key(&a->edit, ch);
    if (r == LINE_EDIT_CANCEL) {
        a->editing = false;
        a->quit_after_save = false; /* "s = save first", then Esc: stay */
        app_say(a, false, "cancelled");
    } else if (r == LINE_EDIT_DONE) {
        a->editing = false;
        a->status[0] = '\0';
        char text[LINE_EDIT_MAX];
        memcpy(text, a->edit.buf, sizeof text); /* the callback may prompt again */
        if (a->edit.hist)                       /* before the callback, which may prompt again */
            line_edit_history_add(a->edit.hist, text);
        return REACT_DRAW | (a->edit_done ? a->edit_done(a, a->edit_ctx, text) : REACT_NONE);
    }
    return REACT_DRAW;
}

/* A pending question: y runs it, anything else (n, Esc, Ctrl-C) does not. */
static reaction_t confirm_key(app_t *a, int ch)
{
    app_answer_fn fn = a->confirm_fn;
    a->confirm_fn = NULL;
    if (ch == 'y' || ch == 'Y') {
        char arg[LINE_EDIT_MAX];
        memcpy(arg, a->confirm_arg, sizeof arg);
        return REACT_DRAW | fn(a, a->confirm_ctx, arg);
    }
    a->quit_after_save = false; /* "s = save first", then no overwrite: stay */
    app_say(a, false, "%s", a->confirm_no[0] ? a->confirm_no : "not done");
    return REACT_DRAW;
}

/* The answer to "quit anyway?": y quits, s saves first, anything else stays. */
static reaction_t quit_key(app_t *a, int ch)
{
    a->asking_quit = false;
    if (ch == 'y' || ch == 'Y')
        return REACT_QUIT;
    if (ch == 's' && app_modified(a)) {
        a->quit_after_save = true;
        return files_save(a);
    }
    app_say(a, false, "not quitting");
    return REACT_DRAW;
}

/* The key bar runs its item; over the screen a press or the wheel goes to
 * the shown screen (its mouse op, else its list); releases are ignored. */
static reaction_t mouse_event(screen_set_t *set, app_t *a)
{
    MEVENT ev;
    if (getmouse(&ev) != OK)
        return REACT_NONE;
    bool press = ev.bstate & (BUTTON1_PRESSED | BUTTON1_CLICKED);
    if (ev.y == LINES - 1)
        return press ? bar_click(set, a, ev.x) : REACT_NONE;
    int wheel = 0;
    if (ev.bstate & BUTTON4_PRESSED)
        wheel = -3;
#ifdef BUTTON5_PRESSED
    if (ev.bstate & BUTTON5_PRESSED)
        wheel = 3;
#endif
    if (!wheel && !press)
        return REACT_NONE; /* a release */
    screen_t *s = screen_set_current(set);
    if (s->ops->mouse)
        return s->ops->mouse(s, a, ev.y, ev.x, wheel);
    return screen_list_mouse(&s->list, screen_rows(s, a), ev.y, wheel, NULL);
}

reaction_t keymap_key(screen_set_t *set, app_t *a, int ch)
{
    if (ch == KEY_RESIZE) /* never an answer to a prompt or a question */
        return REACT_DRAW;
    if (ch == KEY_MOUSE && (a->editing || a->confirm_fn || a->asking_quit)) {
        MEVENT ev;
        (void)getmouse(&ev);
        return REACT_NONE;
    }
    if (a->editing)
        return edit_key(a, ch);
    if (a->confirm_fn)
        return confirm_key(a, ch);
    if (a->asking_quit)
        return quit_key(a, ch);
    if (ch == KEY_MOUSE)
        return a->mouse ? mouse_event(set, a) : REACT_NONE;
    screen_t *s = screen_set_current(set);
    const screen_key_t *k = screen_key_find(s->ops->keys, s->ops->nkeys, ch);
    if (!k)
        k = screen_key_find(set->nav, set->nnav, ch);
    if (k)
        return k->fn(s, a, ch);
    int shown = screen_set_find(set, ch);
    if (shown >= 0)
        return screen_set_show(set, a, shown);
    k = screen_key_find(set->global, set->nglobal, ch);
    return k ? k->fn(s, a, ch) : REACT_NONE;
}
