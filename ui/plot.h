/* plot — a pure text-plot rasterizer (no ncurses): axes with 1-2-5 ticks and
 * units, a legend, line and point series drawn into a character grid, with
 * braille dots (2 x 4 per cell) when the terminal speaks UTF-8, or one glyph
 * per series in ASCII / monochrome mode.  The UI blits the rows and colours
 * each cell by the series that drew it last. */
#ifndef SHOCKOPT_PLOT_H
#define SHOCKOPT_PLOT_H

#define PLOT_MAX_SERIES 8

typedef enum {
    PLOT_BRAILLE = 0, /* UTF-8: braille dots for lines, glyphs for points */
    PLOT_ASCII = 1,   /* 7-bit: every series by its glyph */
} plot_mode_t;

typedef struct plot plot_t;

/* A plot of w x h character cells (axes, labels and legend included). */
plot_t *plot_create(int w, int h, plot_mode_t mode);
void plot_free(plot_t *p);

void plot_set_title(plot_t *p, const char *title);
void plot_set_labels(plot_t *p, const char *xlabel, const char *ylabel);
void plot_set_range(plot_t *p, double x0, double x1, double y0, double y1);
/* Range from the data of the series drawn so far is not kept: callers give it. */

/* Declare a series: legend name and glyph (used in ASCII mode and for points). */
void plot_series(plot_t *p, int id, const char *name, char glyph);

void plot_line(plot_t *p, int id, const double *x, const double *y, int n);
void plot_points(plot_t *p, int id, const double *x, const double *y, int n);
/* One highlighted point: its glyph in a cell of its own, always on top. */
void plot_mark(plot_t *p, int id, double x, double y, char glyph);

/* Lay out axes, ticks, labels and legend; call after drawing. */
void plot_render(plot_t *p);

int plot_width(const plot_t *p);
int plot_height(const plot_t *p);
/* Row r as a NUL-terminated UTF-8 (or ASCII) string. */
const char *plot_row(const plot_t *p, int r);
/* Series that drew cell (r, c) last, or -1 (axes, text, empty). */
int plot_cell_series(const plot_t *p, int r, int c);

/* "Nice" ticks (1-2-5 x 10^k) covering [lo, hi] with at most max ticks;
 * returns the count written to ticks. */
int plot_ticks(double lo, double hi, int max, double *ticks);

#endif
