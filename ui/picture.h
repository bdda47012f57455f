/* picture — plots and text drawn with cairo as a picture: PNG (cairo's
 * image surface), SVG or PDF (its vector surfaces).  Cairo because one
 * Debian-packaged library (libcairo2) gives the three formats from one set
 * of drawing calls, with anti-aliased lines, dashes and embedded fonts
 * (fontconfig), and is what gnuplot's pngcairo/pdfcairo terminals use.
 *
 * A plot is drawn from its recorded drawing calls (plot.h: plot_op_at), the
 * same series data the text raster draws: nothing is computed a second
 * way.  Each series has its own colour and line style, its glyph becomes a
 * marker (overlay '^' a triangle, 'v' one pointing down, '%' a square, '&' a
 * diamond, 'o' a circle ...), and the legend names every declared series with
 * its sample; the axes carry the text plot's 1-2-5 ticks (plot_ticks) and
 * its labels with their units.
 *
 * cairo draws an SVG's text as glyph outlines; so that the SVG still says
 * what it shows (to a search, a screen reader or a test) every text drawn is
 * also written into its <title> and <desc> (SVG 1.1 §5.4).  The picture is
 * kept in memory and written atomically (base/atomic_file); a PDF's
 * creation date is SOURCE_DATE_EPOCH's when that is set (the same bytes
 * from two runs, as a PNG and an SVG always are).  Only ui/picture*.c
 * include cairo and fontconfig (tests/check_layers.sh). */
#ifndef SHOCKOPT_PICTURE_H
#define SHOCKOPT_PICTURE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "err.h"
#include "plot.h"

typedef enum { PICTURE_PNG, PICTURE_SVG, PICTURE_PDF } picture_format_t;

/* "png", "svg", "pdf" in picture_format_t's order, NULL-terminated. */
extern const char *const picture_format_names[];
/* The format a file name's extension names (.png, .svg, .pdf in any case), or -1. */
int picture_format_of_path(const char *path);
/* The same, or -1 with e set: a message naming path and the extensions a
 * picture may have (the TUI's I says it as it is). */
int picture_format_require(const char *path, err_t *e);

/* A plot's picture by default, in picture_create's units (pixels of a PNG,
 * points of an SVG or PDF): `plot --size`'s default and the TUI's I. */
#define PICTURE_PLOT_W 800
#define PICTURE_PLOT_H 500

typedef struct picture picture_t;

/* A picture of w x h units, (0, 0) at the top left: points (1/72 in) in an
 * SVG or a PDF, scale pixels each in a PNG (1: one pixel a unit; 150/72: a
 * page's points at 150 dpi).  SO_OK, or an error with e set. */
int picture_create(picture_format_t fmt, double w, double h, double scale, picture_t **out,
                   err_t *e);
void picture_free(picture_t *pic);

/* Plot p (recorded; plot_render is not needed) in the box (x, y, w, h). */
void picture_plot(picture_t *pic, const plot_t *p, double x, double y, double w, double h);
/* Text with its baseline at y from x, size units high; returns its width. */
double picture_text(picture_t *pic, double x, double y, double size, bool bold, const char *s);
/* The same wrapped at blanks to lines of at most w units (a word longer
 * than w breaks after its '/'s, a path at its directories, else stands
 * alone), each 1.25 size below the last; returns the height of the lines
 * after the first.  The first text drawn is the SVG's <title> whole. */
double picture_text_wrap(picture_t *pic, double x, double y, double w, double size, bool bold,
                         const char *s);
/* A table of rows x cols texts (cell[r * cols + c], NULL = empty) in the box
 * from (x, y), w wide: the first row bold, column 0 left aligned and the
 * others right aligned; the font shrinks until the widest column fits.
 * Returns the height used. */
double picture_table(picture_t *pic, double x, double y, double w, int rows, int cols,
                     const char *const *cell, double size);
/* Ends the page and starts another (PDF only: SO_ERR_INPUT for PNG and SVG). */
int picture_next_page(picture_t *pic, err_t *e);
/* Finishes the picture and writes it to path atomically: SO_OK, or an error
 * naming the file with e set. */
int picture_write(picture_t *pic, const char *path, err_t *e);

/* The step from shown plots to a picture file, of `shockopt plot -o` and
 * the TUI's I: plots p[0..n) side by side, each in a w x h box (the
 * picture n w x h, a pixel a unit in a PNG), drawn as picture_plot draws
 * them into a picture of format fmt and written to path atomically
 * (picture_write).  caption (NULL or ""): what the titles go on with
 * ("design 19 [3 7 3 4 1 8]": the TUI's plots name the design in its
 * header, a picture has none).  *bytes (may be NULL): the size of the file
 * written.  SO_OK, or an error naming the file with e set (nothing written
 * then). */
int picture_plots_write(const plot_t *const *p, int n, picture_format_t fmt, double w, double h,
                        const char *caption, const char *path, long long *bytes, err_t *e);

/* Finishes an SVG picture and writes it to f as an element to inline in an
 * HTML page: the XML declaration left out, its <title> and <desc> as in a
 * file, and every id (and every reference to one) begun with prefix so that
 * several SVGs in one document keep their own.  SO_OK, or an error with e
 * set (not an SVG; a failed write of f). */
int picture_svg_inline(picture_t *pic, FILE *f, const char *prefix, err_t *e);

/* Frees what cairo and fontconfig keep for the process (font caches and
 * configuration: cairo_debug_reset_static_data, FcFini) once no picture is
 * left; a command that drew pictures calls it before it returns (so that a
 * leak check sees only the program's own memory).  A later picture reloads
 * them. */
void picture_release_fonts(void);

#endif
