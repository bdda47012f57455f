/* picture_plot — a recorded plot (plot.h) drawn with cairo: the series'
 * styles and markers, legend, axes and ticks (picture.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "picture_impl.h"

/* ------------------------------------------------------------ series styles */

/* Each series its colour (Okabe and Ito's colour-blind safe palette, then
 * greys), width and dash pattern (in line widths; 0 = solid). */
typedef struct {
    double r, g, b, width;
    int ndash;
    double dash[6];
} style_t;

static const style_t styles[PLOT_MAX_SERIES] = {
    {0.000, 0.447, 0.698, 1.6, 0, {0}},                    /* 0 the design: blue, solid */
    {0.30, 0.30, 0.30, 1.0, 2, {5, 3}},                    /* 1 band: grey, dashed */
    {0.00, 0.00, 0.00, 1.0, 0, {0}},                       /* 2 nominal points: black */
    {0.835, 0.369, 0.000, 1.3, 4, {6, 2, 1.5, 2}},         /* 3 reference: vermillion, dash-dot */
    {0.80, 0.00, 0.00, 1.4, 0, {0}},                       /* 4 out of band: red */
    {0.55, 0.55, 0.55, 1.0, 2, {1, 2}},                    /* 5 P5-P95: grey, dotted */
    {0.000, 0.620, 0.451, 1.5, 2, {8, 3}},                 /* 6 overlay 1: green, long dash */
    {0.800, 0.475, 0.655, 1.5, 6, {6, 2, 1.5, 2, 1.5, 2}}, /* 7 overlay 2: purple, dash-dot-dot */
    {0.902, 0.624, 0.000, 1.5, 2, {3, 2}},                 /* 8 overlay 3: orange, short dash */
    {0.337, 0.706, 0.914, 1.5, 4, {1.5, 2, 8, 2}},         /* 9 overlay 4: sky blue, dot-dash */
    {0.45, 0.28, 0.10, 1.3, 0, {0}},                       /* 10 brown */
    {0.10, 0.10, 0.10, 1.3, 0, {0}},                       /* 11 near black */
};

static const style_t *style_of(int id)
{
    return &styles[id >= 0 && id < PLOT_MAX_SERIES ? id : 0];
}

/* The line of series id, lw units wide per style width. */
static void set_line(cairo_t *cr, int id, double lw)
{
    const style_t *s = style_of(id);
    double d[6];
    for (int i = 0; i < s->ndash; i++)
        d[i] = s->dash[i] * s->width * lw;
    cairo_set_source_rgb(cr, s->r, s->g, s->b);
    cairo_set_line_width(cr, s->width * lw);
    cairo_set_dash(cr, d, s->ndash, 0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, s->ndash ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
}

static void poly(cairo_t *cr, double x, double y, double r, int n, double a0)
{
    for (int i = 0; i < n; i++) {
        double a = a0 + 2 * M_PI * i / n;
        if (i)
            cairo_line_to(cr, x + r * cos(a), y - r * sin(a));
        else
            cairo_move_to(cr, x + r * cos(a), y - r * sin(a));
    }
    cairo_close_path(cr);
}

/* The marker of glyph g at (x, y), r units in radius, in series id's colour. */
static void marker(cairo_t *cr, int id, char g, double x, double y, double r)
{
    const style_t *s = style_of(id);
    cairo_save(cr);
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_source_rgb(cr, s->r, s->g, s->b);
    cairo_set_line_width(cr, fmax(0.8, r / 3.5));
    cairo_new_path(cr);
    bool fill = false;
    switch (g) {
    case '^':
        poly(cr, x, y, 1.2 * r, 3, M_PI / 2);
        break;
    case 'v':
        poly(cr, x, y, 1.2 * r, 3, -M_PI / 2);
        break;
    case '%':
        cairo_rectangle(cr, x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r);
        break;
    case '&':
        poly(cr, x, y, 1.15 * r, 4, 0);
        break;
    case 'o':
        cairo_arc(cr, x, y, r, 0, 2 * M_PI);
        break;
    case '@':
        cairo_arc(cr, x, y, r, 0, 2 * M_PI), fill = true;
        break;
    case '!': /* out of band: a thick ring with a dot */
        cairo_set_line_width(cr, fmax(1.2, r / 2.2));
        cairo_arc(cr, x, y, 1.25 * r, 0, 2 * M_PI);
        cairo_stroke(cr);
        cairo_arc(cr, x, y, 0.35 * r, 0, 2 * M_PI), fill = true;
        break;
    case '=':
    case '-':
        cairo_move_to(cr, x - r, y), cairo_line_to(cr, x + r, y);
        break;
    case '.':
    case ':':
        cairo_arc(cr, x, y, 0.45 * r, 0, 2 * M_PI), fill = true;
        break;
    case 'x':
        cairo_move_to(cr, x - r, y - r), cairo_line_to(cr, x + r, y + r);
        cairo_move_to(cr, x - r, y + r), cairo_line_to(cr, x + r, y - r);
        break;
    case '+':
        cairo_move_to(cr, x - r, y), cairo_line_to(cr, x + r, y);
        cairo_move_to(cr, x, y - r), cairo_line_to(cr, x, y + r);
        break;
    default: /* '*' and the rest: an asterisk */
        for (int i = 0; i < 3; i++) {
            double a = M_PI / 2 + i * M_PI / 3;
            cairo_move_to(cr, x - r * cos(a), y - r * sin(a));
            cairo_line_to(cr, x + r * cos(a), y + r * sin(a));
        }
    }
    if (fill)
        cairo_fill(cr);
    else
        cairo_stroke(cr);
    cairo_restore(cr);
}

/* ------------------------------------------------------------ a plot */

/* The largest font of a plot of PICTURE_BASE_W x PICTURE_BASE_H units (the
 * default --size) and above. */
#define PICTURE_FS_MAX 13.0
#define PICTURE_BASE_W 800.0
#define PICTURE_BASE_H 500.0

/* The data area of a plot in picture units, and its data range. */
typedef struct {
    double ax, ay, aw, ah;
    double x0, x1, y0, y1;
} frame_t;

/* Data to picture units; far-off points are clamped (as the text raster
 * does) so that cairo's fixed-point coordinates hold them. */
static double px_of(const frame_t *f, double x)
{
    return fmax(-1e5, fmin(1e5, f->ax + (x - f->x0) / (f->x1 - f->x0) * f->aw));
}
static double py_of(const frame_t *f, double y)
{
    return fmax(-1e5, fmin(1e5, f->ay + f->ah - (y - f->y0) / (f->y1 - f->y0) * f->ah));
}

/* The legend sample of series id at (x, y) (its middle left), sw long. */
static void sample(cairo_t *cr, const plot_t *p, int id, double x, double y, double sw, double fs)
{
    bool line = plot_series_has_line(p, id);
    if (line) {
        set_line(cr, id, fs / 9);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x + sw, y);
        cairo_stroke(cr);
    }
    if (!line || plot_series_marks_on(p, id))
        marker(cr, id, plot_series_glyph(p, id), x + sw / 2, y, 0.32 * fs);
}

/* The legend from (x, y), w wide: every named series with its sample,
 * wrapping; returns its height (draw false: only measures). */
static double legend(picture_t *pic, const plot_t *p, double x, double y, double w, double fs,
                     bool draw)
{
    cairo_t *cr = pic->cr;
    picture_font(cr, fs, false);
    double sw = 2.6 * fs, row = 1.35 * fs, cx = x, cy = y;
    int n = 0;
    for (int id = 0; id < PLOT_MAX_SERIES; id++) {
        const char *full = plot_series_name(p, id);
        if (!full)
            continue;
        /* a name wider than the legend is shortened in the middle (its end
         * tells designs apart), a character at a time until it fits */
        char name[PLOT_NAME_LEN];
        snprintf(name, sizeof name, "%s", full);
        for (int cols = (int)strlen(full) - 1;
             cols > 4 && sw + 0.4 * fs + picture_text_width(cr, name) > w; cols--)
            plot_text_middle(name, sizeof name, full, cols, false);
        double ew = sw + 0.4 * fs + picture_text_width(cr, name);
        if (n++ && cx + ew > x + w) {
            cx = x;
            cy += row;
        }
        if (draw) {
            sample(cr, p, id, cx, cy + 0.65 * row, sw, fs);
            cairo_set_source_rgb(cr, 0, 0, 0);
            picture_put(pic, cx + sw + 0.4 * fs, cy + 0.65 * row + 0.35 * fs, 0, name);
        }
        cx += ew + 1.2 * fs;
    }
    return n ? cy - y + row : 0;
}

/* x ticks whose labels fit the area's width (at most 16). */
static int x_ticks(cairo_t *cr, const frame_t *f, double fs, double *t)
{
    int n = 0;
    for (int max = (int)fmax(2, fmin(12, f->aw / (4 * fs))); max >= 2; max--) {
        n = plot_ticks(f->x0, f->x1, max, t);
        double used = 0;
        char b[32];
        for (int i = 0; i < n; i++) {
            plot_tick_label(b, sizeof b, t[i]);
            used += picture_text_width(cr, b) + 1.5 * fs;
        }
        if (used <= f->aw)
            break;
    }
    return n;
}

/* Grid lines (under the data) or tick marks and labels (over it). */
static void axes(picture_t *pic, const plot_t *p, const frame_t *f, const double *xt, int nx,
                 const double *yt, int ny, double fs, bool grid)
{
    cairo_t *cr = pic->cr;
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_set_line_width(cr, grid ? 0.5 * fs / 9 : fs / 9);
    cairo_set_source_rgb(cr, grid ? 0.85 : 0, grid ? 0.85 : 0, grid ? 0.85 : 0);
    double tk = grid ? 0 : 0.45 * fs;
    for (int i = 0; i < nx; i++) {
        double x = px_of(f, xt[i]);
        cairo_move_to(cr, x, f->ay + f->ah);
        cairo_line_to(cr, x, grid ? f->ay : f->ay + f->ah - tk);
    }
    for (int i = 0; i < ny; i++) {
        double y = py_of(f, yt[i]);
        cairo_move_to(cr, f->ax, y);
        cairo_line_to(cr, grid ? f->ax + f->aw : f->ax + tk, y);
    }
    cairo_stroke(cr);
    if (grid)
        return;
    cairo_rectangle(cr, f->ax, f->ay, f->aw, f->ah);
    cairo_stroke(cr);
    picture_font(cr, fs, false);
    char b[32];
    for (int i = 0; i < nx; i++) {
        plot_tick_label(b, sizeof b, xt[i]);
        picture_put(pic, px_of(f, xt[i]), f->ay + f->ah + 1.25 * fs, 0.5, b);
    }
    for (int i = 0; i < ny; i++) {
        plot_tick_label(b, sizeof b, yt[i]);
        picture_put(pic, f->ax - 0.4 * fs, py_of(f, yt[i]) + 0.35 * fs, 1, b);
    }
    picture_put(pic, f->ax + f->aw / 2, f->ay + f->ah + 2.7 * fs, 0.5, plot_xlabel(p));
    cairo_save(cr);
    cairo_move_to(cr, 0, 0); /* the y label, rotated, left of the tick labels */
    double yl = 0;
    for (int i = 0; i < ny; i++) {
        plot_tick_label(b, sizeof b, yt[i]);
        yl = fmax(yl, picture_text_width(cr, b));
    }
    cairo_translate(cr, f->ax - yl - 0.9 * fs, f->ay + f->ah / 2);
    cairo_rotate(cr, -M_PI / 2);
    picture_put(pic, 0, 0, 0.5, plot_ylabel(p));
    cairo_restore(cr);
}

/* One recorded drawing call, clipped to the data area; a line of a series
 * with marks carries its marker at each vertex of a short line, at about
 * nine places along a long one (each series at its own phase). */
static void draw_op(cairo_t *cr, const plot_t *p, const frame_t *f, const plot_op_t *o, double fs)
{
    double r = 0.32 * fs;
    if (o->kind == PLOT_OP_LINE) {
        set_line(cr, o->series, fs / 9);
        bool have = false;
        for (int i = 0; i < o->n; i++) {
            if (!isfinite(o->x[i]) || !isfinite(o->y[i])) {
                have = false;
                continue;
            }
            if (have)
                cairo_line_to(cr, px_of(f, o->x[i]), py_of(f, o->y[i]));
            else
                cairo_move_to(cr, px_of(f, o->x[i]), py_of(f, o->y[i]));
            have = true;
        }
        cairo_stroke(cr);
        if (!plot_series_marks_on(p, o->series))
            return;
    }
    int step = o->kind == PLOT_OP_LINE && o->n > 24 ? o->n / 9 : 1;
    char g = o->kind == PLOT_OP_MARK && o->glyph ? o->glyph : plot_series_glyph(p, o->series);
    for (int i = step > 1 ? (o->series * 3) % step : 0; i < o->n; i += step)
        if (isfinite(o->x[i]) && isfinite(o->y[i]))
            marker(cr, o->series, g, px_of(f, o->x[i]), py_of(f, o->y[i]),
                   o->kind == PLOT_OP_MARK ? 1.3 * r : r);
}

void picture_plot(picture_t *pic, const plot_t *p, double x, double y, double w, double h)
{
    cairo_t *cr = pic->cr;
    /* the font (and with it every line width and marker: fs / 9) from the
     * box, at most PICTURE_FS_MAX on the default 800x500 and as much larger
     * as the box is past it: a 3200x2000 PNG kept 13-pixel text */
    double grow = fmax(1, fmin(w / PICTURE_BASE_W, h / PICTURE_BASE_H));
    double fs = fmin(fmax(fmin(w / 55, h / 34), 6), PICTURE_FS_MAX * grow), ts = 1.1 * fs;
    cairo_save(cr);
    picture_font(cr, ts, true); /* the title, smaller until it fits */
    char title[600];
    snprintf(title, sizeof title, "%s%s%s", plot_title(p), pic->caption[0] ? ", " : "",
             pic->caption);
    double tw = picture_text_width(cr, title);
    if (tw > w)
        ts *= w / tw;
    cairo_set_source_rgb(cr, 0, 0, 0);
    picture_font(cr, ts, true);
    picture_put(pic, x + w / 2, y + 1.1 * fs, 0.5, title);
    if (!pic->title[0])
        snprintf(pic->title, sizeof pic->title, "%.255s", title);
    double top = y + 1.6 * fs;
    top += legend(pic, p, x + fs, top, w - 2 * fs, fs, false) + 0.4 * fs;
    frame_t f;
    plot_get_range(p, &f.x0, &f.x1, &f.y0, &f.y1);
    f.ay = top;
    f.ah = y + h - 3.2 * fs - top;
    double yt[16], xt[16], yl = 0;
    char b[32];
    int ny = plot_ticks(f.y0, f.y1, (int)fmax(2, fmin(12, f.ah / (2.2 * fs))), yt);
    picture_font(cr, fs, false);
    for (int i = 0; i < ny; i++) {
        plot_tick_label(b, sizeof b, yt[i]);
        yl = fmax(yl, picture_text_width(cr, b));
    }
    f.ax = x + yl + 2.2 * fs;
    f.aw = x + w - 1.6 * fs - f.ax;
    if (f.aw < 4 * fs || f.ah < 2 * fs) { /* no room: the title alone */
        cairo_restore(cr);
        return;
    }
    int nx = x_ticks(cr, &f, fs, xt);
    if (plot_grid(p))
        axes(pic, p, &f, xt, nx, yt, ny, fs, true);
    cairo_save(cr);
    cairo_rectangle(cr, f.ax, f.ay, f.aw, f.ah);
    cairo_clip(cr);
    for (int i = 0; i < plot_op_count(p); i++) {
        plot_op_t o = plot_op_at(p, i);
        draw_op(cr, p, &f, &o, fs);
    }
    cairo_restore(cr);
    axes(pic, p, &f, xt, nx, yt, ny, fs, false);
    legend(pic, p, x + fs, y + 1.6 * fs, w - 2 * fs, fs, true);
    if (plot_note(p)[0]) {
        cairo_set_source_rgb(cr, 0.6, 0, 0);
        picture_font(cr, fs, true);
        picture_put(pic, f.ax + f.aw - 0.5 * fs, f.ay + 1.3 * fs, 1, plot_note(p));
    }
    cairo_restore(cr);
}
