/* cli_picture — the picture outputs of plot and report (ui/picture): the
 * --format and --size options, declared once, and the output checked
 * before anything is computed. */
#ifndef SHOCKOPT_CLI_PICTURE_H
#define SHOCKOPT_CLI_PICTURE_H

#include <stdbool.h>

#include "cli_options.h"
#include "picture.h"

/* --format text|png|svg|pdf|html (an index into those words, -1 when not given)
 * and --size WxH (picture units: pixels of a PNG, points of an SVG or PDF). */
extern const cli_option_t cli_opt_format, cli_opt_size;
/* The words of a plot's --format (cli_use_t.words): html left out. */
extern const char *const cli_picture_plot_formats[];
enum { CLI_FORMAT_TEXT = 0 }; /* then picture_format_t + 1, then html */

/* *fmt of an HTML page (a document with its plots as inline SVGs: report). */
enum { CLI_PICTURE_HTML = PICTURE_PDF + 1 };
/* What a command's output may be besides a picture. */
enum { CLI_ACCEPT_TEXT = 1, CLI_ACCEPT_HTML = 2 };

/* The output of a command that draws pictures: the format --format gives
 * (format >= 0) or out's extension names (.png, .svg, .pdf, .html), else
 * text when accept has CLI_ACCEPT_TEXT, else PDF.  *fmt: a
 * picture_format_t, CLI_PICTURE_HTML (only with CLI_ACCEPT_HTML), or -1 for
 * text.  A file format needs out, which must not contradict --format (nor
 * --format text a picture's or a page's extension); every out but "-" must
 * name a file whose directory takes a new one.  EXIT_OK, or EXIT_USAGE with
 * the message printed. */
int cli_picture_target(const char *sub, int format, const char *out, unsigned accept, int *fmt);
/* --size "WxH" (NULL: def_w x def_h) into *w, *h: EXIT_OK or EXIT_USAGE. */
int cli_picture_size(const char *sub, const char *size, double def_w, double def_h, double *w,
                     double *h);

#endif
