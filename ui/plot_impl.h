/* plot_impl — the plot's private state, shared by the rasterizer (plot.c)
 * and the layout of its legend, axes and text (plot_layout.c); nothing
 * outside ui/plot*.c includes it. */
#ifndef SHOCKOPT_PLOT_IMPL_H
#define SHOCKOPT_PLOT_IMPL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "plot.h"

typedef struct {
    uint8_t dots; /* braille bits */
    char glyph;   /* a point glyph; 0 = none */
    signed char series;
    uint8_t grid;  /* a grid dot (shown only where nothing else is) */
    uint32_t text; /* axis / label character (Unicode code point), 0 = none */
    uint8_t mark;  /* the glyph is a marked line's: later lines' dots leave it */
} cell_t;

enum { OP_LINE, OP_POINTS, OP_MARK };

typedef struct {
    int kind, id, n;
    char glyph;
    double *x, *y;
} op_t;

struct plot {
    int w, h;
    plot_mode_t mode;
    double x0, x1, y0, y1;
    char title[PLOT_TITLE_LEN], xlabel[96], ylabel[96], note[64];
    bool grid;
    char names[PLOT_MAX_SERIES][PLOT_NAME_LEN];
    char glyphs[PLOT_MAX_SERIES];
    bool declared[PLOT_MAX_SERIES], has_line[PLOT_MAX_SERIES];
    bool marks[PLOT_MAX_SERIES]; /* lines carry the glyph (plot_series_marks) */
    op_t *ops;
    int nops, capops;
    int top;       /* legend rows above the data area */
    int lm;        /* left margin (y tick labels) */
    int pw, ph;    /* data area in cells, from row top, column lm + 1 */
    cell_t *cells; /* h x w */
    char **rows;   /* rendered */
};

static inline cell_t *plot_cell(plot_t *p, int r, int c)
{
    return &p->cells[(size_t)r * p->w + c];
}

/* plot_layout.c: the legend and margins from the plot's size (returns the
 * y ticks), the axes with their ticks and labels, the legend, text, and
 * the rows of the finished raster. */
int plot_layout_area(plot_t *p, double *yticks);
void plot_draw_axes(plot_t *p, const double *yticks, int ny);
int plot_layout_legend(plot_t *p, bool draw);
int plot_put_text(plot_t *p, int r, int c, const char *s);
int plot_text_cols(const char *s);
void plot_make_rows(plot_t *p);

#endif
