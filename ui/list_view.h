/* list_view — one scrolling list: a selection, the first visible row, "more"
 * markers when the rows do not fit, and the keys every list shares
 * (Up/Down/k/j, PgUp/PgDn, Home/End, g/G).  Every list of the TUI (Bands
 * rows, the Design force table, Model fields, the Pareto table, Help, the
 * message log) is one of these; the screen only says how many rows it has and
 * which lines they may use. */
#ifndef SHOCKOPT_LIST_VIEW_H
#define SHOCKOPT_LIST_VIEW_H

#include <stdbool.h>

typedef struct {
    int sel;      /* selected row, 0..n-1 (0 when the list is empty) */
    int top;      /* first visible row */
    int page;     /* rows visible at the last layout (PgUp/PgDn step) */
    int y, count; /* where the rows went at the last draw (mouse clicks) */
} list_view_t;

/* Rows to draw: rows top..top+count-1 at lines y, y+1, ... */
typedef struct {
    int y, count;
} list_view_frame_t;

/* Keep sel in 0..n-1 and top in range; call on every change of the rows. */
void list_view_clamp(list_view_t *lv, int n);
/* Move the selection: Up/Down/k/j, PgUp/PgDn, Home/End/g/G.  Returns true
 * when ch is one of these keys (handled, even at an end of the list). */
bool list_view_key(list_view_t *lv, int n, int ch);
/* Lay n rows into the h lines from line y, scrolling so the selection is
 * visible; when they do not fit, the first and last lines hold the
 * "N more above / below" markers (drawn from column x, ASCII).  Draws the
 * markers with ncurses and returns where the rows go. */
list_view_frame_t list_view_draw(list_view_t *lv, int n, int y, int h, int x);

/* A click on screen line y: selects the row drawn there; false when no row
 * of the last draw is on that line. */
bool list_view_click(list_view_t *lv, int n, int y);
/* The mouse wheel: d rows down (d < 0: up), the view with the selection. */
void list_view_wheel(list_view_t *lv, int n, int d);

/* Text of row i for a search (into buf, n bytes). */
typedef const char *(*list_view_text_fn)(void *ctx, int i, char *buf, int n);
/* `/` search: the first row after the selection (wrapping round) whose text
 * contains needle, ignoring case, becomes the selection; returns false (the
 * selection unchanged) when no row matches. */
bool list_view_search(list_view_t *lv, int n, const char *needle, list_view_text_fn text,
                      void *ctx);

#endif
