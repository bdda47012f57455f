/* plot — a pure text-plot rasterizer (no ncurses): axes with 1-2-5 ticks
 * whose density follows the plot's size, axis labels, a legend that wraps
 * onto as many rows as it needs, an optional grid and a note (e.g.
 * "computing…"), line and point series drawn into a character grid, with
 * braille dots (2 x 4 per cell) when the terminal speaks UTF-8, or one glyph
 * per series in ASCII / monochrome mode.  The UI blits the rows and colours
 * each cell by the series that drew it last (legend samples included); the
 * CLI (`shockopt plot`) prints the rows as they are.
 *
 * Drawing calls are recorded and rasterized by plot_render, which first lays
 * out the legend, ticks and margins from the plot's size. */
#ifndef SHOCKOPT_PLOT_H
#define SHOCKOPT_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h" /* CASE_NAME_LEN */

#define PLOT_MAX_SERIES 12
/* The bytes (NUL included) of a series' legend name: a design's name of up
 * to CASE_NAME_LEN with the words the plots put around it ("reference ",
 * "design ", " compression", " (endurance: right edge)"); and of the title,
 * the plot's words with five designs' names (plot --design A --design B
 * ...).  A longer one is shortened in the middle (plot_text_middle). */
#define PLOT_NAME_LEN  (CASE_NAME_LEN + 48)
#define PLOT_TITLE_LEN (128 + 5 * (CASE_NAME_LEN + 8))

typedef enum {
    PLOT_BRAILLE = 0, /* UTF-8: braille dots for lines, glyphs for points */
    PLOT_ASCII = 1,   /* 7-bit: every series by its glyph */
} plot_mode_t;

typedef struct plot plot_t;

/* Smallest plot: axes, one row of legend and a few data cells. */
#define PLOT_MIN_W 20
#define PLOT_MIN_H 6
/* Shortest plot worth drawing: its legend row, the x axis, tick labels and
 * label leave about five data rows, room for three y ticks; a screen with
 * fewer lines to give says so instead of drawing two unlabelled rows. */
#define PLOT_READABLE_H 10

/* A plot of w x h character cells (axes, labels and legend included);
 * NULL below PLOT_MIN_W x PLOT_MIN_H or without memory. */
plot_t *plot_create(int w, int h, plot_mode_t mode);
void plot_free(plot_t *p);
plot_mode_t plot_mode(const plot_t *p);

/* Texts may be UTF-8 (one column per character); in PLOT_ASCII mode callers
 * give 7-bit texts. */
void plot_set_title(plot_t *p, const char *title);
const char *plot_title(const plot_t *p);
void plot_set_labels(plot_t *p, const char *xlabel, const char *ylabel);
void plot_set_range(plot_t *p, double x0, double x1, double y0, double y1);
/* Dotted lines at the ticks, under the data. */
void plot_set_grid(plot_t *p, bool on);
/* A note at the top right of the data area, over the data ("" = none). */
void plot_set_note(plot_t *p, const char *note);

/* Declare a series: legend name and glyph (used in ASCII mode and for points).
 * The legend lists every declared series with a name, its sample drawn (and
 * coloured) as the series is: a line sample for series drawn by plot_line in
 * braille mode, the glyph otherwise. */
void plot_series(plot_t *p, int id, const char *name, char glyph);

/* Lines of series id carry its glyph as well (gnuplot's linespoints): at
 * each data point of a short line (a band's rows), every few cells along a
 * long one; so in braille mode, where every line is dots, curves are told
 * apart by glyph as well as by colour.  The legend sample is the line's
 * dash and the glyph.  (ASCII mode draws every line with its glyph anyway.) */
void plot_series_marks(plot_t *p, int id, bool on);
/* Does series id show marks (braille mode, a line, marks on)? */
bool plot_series_marked(const plot_t *p, int id);

void plot_line(plot_t *p, int id, const double *x, const double *y, int n);
void plot_points(plot_t *p, int id, const double *x, const double *y, int n);
/* One highlighted point: its glyph in a cell of its own, always on top. */
void plot_mark(plot_t *p, int id, double x, double y, char glyph);

/* Lay out legend, axes, ticks, labels and draw the series; call after drawing. */
void plot_render(plot_t *p);

int plot_width(const plot_t *p);
int plot_height(const plot_t *p);
/* Rows the legend (with title and y label) took at the last render. */
int plot_legend_rows(const plot_t *p);
/* Row r as a NUL-terminated UTF-8 (or ASCII) string. */
const char *plot_row(const plot_t *p, int r);
/* Series that drew cell (r, c) last, or -1 (axes, text, empty). */
int plot_cell_series(const plot_t *p, int r, int c);

/* ---- the recorded plot, for renderers other than the text raster ----
 * ui/picture draws the same drawing calls (the same series data, in data
 * coordinates) with cairo to PNG, SVG or PDF; nothing is computed twice. */
typedef enum { PLOT_OP_LINE, PLOT_OP_POINTS, PLOT_OP_MARK } plot_op_kind_t;
typedef struct {
    plot_op_kind_t kind;
    int series, n;
    char glyph;          /* PLOT_OP_MARK's own glyph, else 0 */
    const double *x, *y; /* n points; owned by the plot (valid until plot_free) */
} plot_op_t;
/* The drawing calls in the order drawn; op i < plot_op_count. */
int plot_op_count(const plot_t *p);
plot_op_t plot_op_at(const plot_t *p, int i);
void plot_get_range(const plot_t *p, double *x0, double *x1, double *y0, double *y1);
const char *plot_xlabel(const plot_t *p);
const char *plot_ylabel(const plot_t *p);
const char *plot_note(const plot_t *p);
bool plot_grid(const plot_t *p);
/* Series id's legend name, NULL when it is not declared or has no name
 * (plot_series), its glyph, whether marks are on (plot_series_marks, in any
 * mode) and whether it draws lines. */
const char *plot_series_name(const plot_t *p, int id);
char plot_series_glyph(const plot_t *p, int id);
bool plot_series_marks_on(const plot_t *p, int id);
bool plot_series_has_line(const plot_t *p, int id);

/* "Nice" ticks (1-2-5 x 10^k) covering [lo, hi] with at most max ticks,
 * and at least two when hi > lo and max >= 2 (a finer step, then its first
 * and last, when the step for max leaves fewer); returns the count written
 * to ticks (at most 16). */
int plot_ticks(double lo, double hi, int max, double *ticks);
/* A tick's label, the same in the text plot and the picture: a whole
 * number of up to six digits as it is (20000), else "%.4g". */
void plot_tick_label(char *b, size_t n, double v);
/* src into dst (n bytes) as it is when it fits in n - 1 bytes and cols
 * columns (UTF-8 characters), else shortened in the middle: its start and
 * its end, the end's the larger half, with "…" ("..." when ascii) between.
 * The ends are kept because designs' names differ there ("...-revA",
 * "...-revB"), where cutting the end gives two the same name. */
void plot_text_middle(char *dst, size_t n, const char *src, int cols, bool ascii);

#endif
