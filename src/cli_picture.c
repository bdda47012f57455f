/* cli_picture — --format, --size and the picture's output (cli_picture.h). */
#include "cli_picture.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "cli.h"

/* --format's words: text, picture_format_names in their order, html (a
 * report's web page: a plot's --format takes cli_picture_plot_formats) */
static const char *const formats[] = {"text", "png", "svg", "pdf", "html", NULL};
const char *const cli_picture_plot_formats[] = {"text", "png", "svg", "pdf", NULL};

enum { PICTURE_SIZE_LO = 160, PICTURE_SIZE_HI = 8000 };
#define CLI_PICTURE_STR_(x) #x
#define CLI_PICTURE_STR(x)  CLI_PICTURE_STR_(x)

/* "WxH", each PICTURE_SIZE_LO..PICTURE_SIZE_HI. */
static int size_parse(const char *s, long *w, long *h)
{
    char *end;
    *w = strtol(s, &end, 10);
    if (end == s || (*end != 'x' && *end != 'X'))
        return -1;
    const char *t = end + 1;
    *h = strtol(t, &end, 10);
    if (end == t || *end)
        return -1;
    return *w >= PICTURE_SIZE_LO && *w <= PICTURE_SIZE_HI && *h >= PICTURE_SIZE_LO &&
                   *h <= PICTURE_SIZE_HI
               ? 0
               : -1;
}

static int size_check(const char *arg, char *msg, size_t len)
{
    long w, h;
    if (!size_parse(arg, &w, &h))
        return 0;
    snprintf(msg, len, "--size '%s' must be WxH, each %d..%d (e.g. 800x500)", arg, PICTURE_SIZE_LO,
             PICTURE_SIZE_HI);
    return -1;
}

const cli_option_t cli_opt_format = {
    .type = CLI_CHOICE,
    .name = "format",
    .help = "text (the default: on standard output), or a picture: png, svg or pdf, written to "
            "-o FILE (whose extension also picks the format)",
    .words = formats};
const cli_option_t cli_opt_size = {
    .type = CLI_STRING,
    .name = "size",
    .argh = "WxH",
    .help =
        "a picture's size: pixels of a PNG, points of an SVG "
        "or PDF (default " CLI_PICTURE_STR(PICTURE_PLOT_W) "x" CLI_PICTURE_STR(PICTURE_PLOT_H) ")",
    .check = size_check};

/* The format out's extension names: a picture_format_t, CLI_PICTURE_HTML
 * (.html, .htm) or -1. */
static int format_of_path(const char *out)
{
    if (!out || !strcmp(out, "-"))
        return -1;
    const char *dot = strrchr(out, '.');
    if (dot && (!strcasecmp(dot, ".html") || !strcasecmp(dot, ".htm")))
        return CLI_PICTURE_HTML;
    return picture_format_of_path(out);
}

/* Extensions of picture formats cairo does not write here: -o plot.jpg
 * would otherwise get the text plot under a picture's name. */
static const char *foreign_picture(const char *out)
{
    static const char *const ext[] = {".jpg",  ".jpeg", ".gif", ".bmp", ".tif", ".tiff",
                                      ".webp", ".eps",  ".ps",  ".emf", ".wmf"};
    const char *dot = out ? strrchr(out, '.') : NULL;
    for (size_t i = 0; dot && i < sizeof ext / sizeof *ext; i++)
        if (!strcasecmp(dot, ext[i]))
            return ext[i];
    return NULL;
}

int cli_picture_target(const char *sub, int format, const char *out, unsigned accept, int *fmt)
{
    int ext = format_of_path(out);
    const char *foreign = ext < 0 ? foreign_picture(out) : NULL;
    if (foreign && format > CLI_FORMAT_TEXT)
        return cli_usage_error(sub, "--format %s, but -o %s names a %s file", formats[format], out,
                               foreign + 1);
    if (foreign)
        return cli_usage_error(sub, "-o %s: %s pictures are not written; png, svg or pdf%s", out,
                               foreign + 1, accept & CLI_ACCEPT_HTML ? " (or html)" : "");
    *fmt = format > CLI_FORMAT_TEXT ? format - 1 : format == CLI_FORMAT_TEXT ? -1 : ext;
    if (*fmt == CLI_PICTURE_HTML && !(accept & CLI_ACCEPT_HTML))
        return cli_usage_error(sub, "html is a report's format (shockopt report -o FILE.html); "
                                    "a plot is text, png, svg or pdf");
    if (*fmt < 0 && !(accept & CLI_ACCEPT_TEXT)) {
        /* no format given and none named: a name with another extension is
         * refused, not given a PDF (found by review: report -o r.txt) */
        const char *base = out ? strrchr(out, '/') : NULL, *dot;
        dot = out ? strrchr(base ? base + 1 : out, '.') : NULL;
        if (format < 0 && dot && dot[1])
            return cli_usage_error(sub,
                                   "-o %s: a %s file is no page of %s: name it .pdf, .svg, "
                                   ".png%s, or give --format",
                                   out, dot + 1, sub, accept & CLI_ACCEPT_HTML ? " or .html" : "");
        *fmt = PICTURE_PDF;
    }
    if (*fmt < 0 && ext >= 0) /* --format text: the extension names another */
        return cli_usage_error(sub, "--format text, but -o %s names a %s file", out,
                               formats[ext + 1]);
    if (*fmt < 0) /* text: standard output, or -o FILE checked as a picture's is */
        return !out || !strcmp(out, "-") ? EXIT_OK : cli_out_check(sub, out);
    const char *name = formats[*fmt + 1];
    if (!out || !strcmp(out, "-"))
        return cli_usage_error(sub, "a %s %s is written to a file: give -o FILE.%s", name,
                               *fmt == CLI_PICTURE_HTML ? "page" : "picture", name);
    if (ext >= 0 && ext != *fmt)
        return cli_usage_error(sub, "--format %s, but -o %s names a %s file", name, out,
                               formats[ext + 1]);
    return cli_out_check(sub, out);
}

int cli_picture_size(const char *sub, const char *size, double def_w, double def_h, double *w,
                     double *h)
{
    long iw, ih;
    *w = def_w;
    *h = def_h;
    if (!size)
        return EXIT_OK;
    if (size_parse(size, &iw, &ih))
        return cli_usage_error(sub, "--size '%s' must be WxH, each %d..%d", size, PICTURE_SIZE_LO,
                               PICTURE_SIZE_HI);
    *w = (double)iw;
    *h = (double)ih;
    return EXIT_OK;
}
