/* cell_grid — the cell cursor of a table screen (cell_grid.h). */
#include "cell_grid.h"

#include <curses.h>
#include <stdarg.h>
#include <stdio.h>

#include "app.h"
#include "screen.h"

int cell_grid_x(const cell_grid_t *g, int j)
{
    return g->x0 + g->w * j;
}

int cell_grid_at(const cell_grid_t *g, int x)
{
    if (x < g->x0)
        return -1;
    int j = (x - g->x0) / g->w;
    return j < g->n ? j : g->n - 1;
}

reaction_t cell_grid_key(const cell_grid_t *g, int *col, int key)
{
    int step = key == KEY_LEFT || key == 'h' ? -1 : key == KEY_RIGHT || key == 'l' ? 1 : 0;
    int c = *col + step;
    if (!step || c < 0 || c >= g->n)
        return REACT_NONE;
    *col = c;
    return REACT_DRAW;
}

reaction_t cell_grid_mouse(const cell_grid_t *g, int *col, list_view_t *lv, int rows, int y, int x,
                           int wheel)
{
    bool hit;
    reaction_t r = screen_list_mouse(lv, rows, y, wheel, &hit);
    int j = cell_grid_at(g, x);
    if (hit && j >= 0 && j != *col) {
        *col = j;
        r |= REACT_DRAW;
    }
    return r;
}

void cell_grid_print(const cell_grid_t *g, int y, int j, bool cursor, const char *fmt, ...)
{
    char buf[128];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (cursor)
        attron(A_REVERSE);
    app_print(y, cell_grid_x(g, j), "%s", buf);
    if (cursor)
        attroff(A_REVERSE);
}
