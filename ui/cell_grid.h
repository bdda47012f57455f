/* cell_grid — the cell cursor of a table screen (Bands, Stacks): the rows
 * are the screen's list_view, the cells n columns w wide from screen column
 * x0.  The cursor's column moves with Left/Right (h/l), a click picks the
 * cell under it, the cursor's cell is drawn reversed: one rule for every
 * table, as list_view is one for every list. */
#ifndef SHOCKOPT_CELL_GRID_H
#define SHOCKOPT_CELL_GRID_H

#include <stdbool.h>

#include "list_view.h"
#include "reaction.h"

typedef struct {
    int x0, w, n; /* first cell's screen column, cell width, cells */
} cell_grid_t;

/* The screen column of cell j. */
int cell_grid_x(const cell_grid_t *g, int j);
/* The cell under screen column x: -1 left of the cells, the last beyond them. */
int cell_grid_at(const cell_grid_t *g, int x);
/* Left/h one cell back, Right/l one on: REACT_DRAW when *col moved,
 * REACT_NONE at an end (or for another key). */
reaction_t cell_grid_key(const cell_grid_t *g, int *col, int key);
/* A mouse event on the table of rows rows: the list's (screen_list_mouse),
 * and a press on a row picks the cell under x too. */
reaction_t cell_grid_mouse(const cell_grid_t *g, int *col, list_view_t *lv, int rows, int y, int x,
                           int wheel);
/* Cell j of the row at line y, printed with fmt; reversed when cursor. */
void cell_grid_print(const cell_grid_t *g, int y, int j, bool cursor, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

#endif
