/* picture_impl — the picture's private state, shared by its surfaces and
 * text (picture.c) and the drawing of a plot (picture_plot.c); nothing
 * outside ui/picture*.c includes it. */
#ifndef SHOCKOPT_PICTURE_IMPL_H
#define SHOCKOPT_PICTURE_IMPL_H

#include <cairo.h>
#include <stdbool.h>
#include <stddef.h>

#include "picture.h"

/* The bytes a surface writes, kept until picture_write. */
typedef struct {
    unsigned char *b;
    size_t n, cap;
    bool failed;
} membuf_t;

/* Every text drawn, for the SVG's <title> (the first) and <desc>. */
typedef struct {
    char *s;
    size_t n, cap;
} textlog_t;

struct picture {
    picture_format_t fmt;
    double w, h;
    cairo_surface_t *surface;
    cairo_t *cr;
    membuf_t out;
    textlog_t text;
    char title[256];
    char caption[256]; /* appended to every plot's title (picture_plots_write) */
};

/* The font (DejaVu Sans, fontconfig's) at size, bold or not. */
void picture_font(cairo_t *cr, double size, bool bold);
double picture_text_width(cairo_t *cr, const char *s);
/* s at (x, y) (baseline) with the current font and colour, anchored left
 * (0), centred (0.5) or right (1); kept for an SVG's desc. */
void picture_put(picture_t *pic, double x, double y, double anchor, const char *s);

#endif
