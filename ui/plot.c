/* plot — the recorded drawing calls and their raster (plot.h); the legend,
 * axes and text around the data are plot_layout.c's. */
#include "plot_impl.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A line with marks carries its glyph at each data point when it has at most
 * MARK_VERTICES of them (a band's rows), else every MARK_EVERY cells along
 * its path, each series starting at its own phase (two curves that lie on
 * each other still show both glyphs). */
enum { MARK_VERTICES = 24, MARK_EVERY = 8 };

plot_t *plot_create(int w, int h, plot_mode_t mode)
{
    if (w < PLOT_MIN_W || h < PLOT_MIN_H)
        return NULL;
    plot_t *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->w = w;
    p->h = h;
    p->mode = mode;
    p->x1 = p->y1 = 1;
    p->cells = calloc((size_t)w * h, sizeof(cell_t));
    p->rows = calloc((size_t)h, sizeof(char *));
    if (!p->cells || !p->rows) {
        plot_free(p);
        return NULL;
    }
    return p;
}

void plot_free(plot_t *p)
{
    if (!p)
        return;
    for (int r = 0; p->rows && r < p->h; r++)
        free(p->rows[r]);
    for (int i = 0; i < p->nops; i++) {
        free(p->ops[i].x);
        free(p->ops[i].y);
    }
    free(p->ops);
    free(p->rows);
    free(p->cells);
    free(p);
}

plot_mode_t plot_mode(const plot_t *p)
{
    return p->mode;
}

void plot_set_title(plot_t *p, const char *t)
{
    plot_text_middle(p->title, sizeof p->title, t, (int)sizeof p->title, p->mode == PLOT_ASCII);
}

const char *plot_title(const plot_t *p)
{
    return p->title;
}

void plot_set_labels(plot_t *p, const char *xl, const char *yl)
{
    snprintf(p->xlabel, sizeof p->xlabel, "%s", xl);
    snprintf(p->ylabel, sizeof p->ylabel, "%s", yl);
}

void plot_set_range(plot_t *p, double x0, double x1, double y0, double y1)
{
    if (!(x1 > x0)) {
        x0 -= 0.5;
        x1 = x0 + 1;
    }
    if (!(y1 > y0)) {
        y0 -= 0.5;
        y1 = y0 + 1;
    }
    p->x0 = x0;
    p->x1 = x1;
    p->y0 = y0;
    p->y1 = y1;
}

void plot_set_grid(plot_t *p, bool on)
{
    p->grid = on;
}

void plot_set_note(plot_t *p, const char *note)
{
    snprintf(p->note, sizeof p->note, "%s", note);
}

void plot_series(plot_t *p, int id, const char *name, char glyph)
{
    if (id < 0 || id >= PLOT_MAX_SERIES)
        return;
    plot_text_middle(p->names[id], sizeof p->names[id], name, (int)sizeof p->names[id],
                     p->mode == PLOT_ASCII);
    p->glyphs[id] = glyph;
    p->declared[id] = true;
}

void plot_series_marks(plot_t *p, int id, bool on)
{
    if (id >= 0 && id < PLOT_MAX_SERIES)
        p->marks[id] = on;
}

bool plot_series_marked(const plot_t *p, int id)
{
    return id >= 0 && id < PLOT_MAX_SERIES && p->marks[id] && p->mode == PLOT_BRAILLE &&
           p->has_line[id];
}

/* Record a drawing call; the raster is made by plot_render. */
static void record(plot_t *p, int kind, int id, const double *x, const double *y, int n, char g)
{
    if (id < 0 || id >= PLOT_MAX_SERIES || n <= 0)
        return;
    if (p->nops == p->capops) {
        int cap = p->capops ? 2 * p->capops : 16;
        op_t *o = realloc(p->ops, sizeof *o * (size_t)cap);
        if (!o)
            return;
        p->ops = o;
        p->capops = cap;
    }
    op_t *o = &p->ops[p->nops];
    o->x = malloc(sizeof(double) * (size_t)n);
    o->y = malloc(sizeof(double) * (size_t)n);
    if (!o->x || !o->y) {
        free(o->x);
        free(o->y);
        return;
    }
    memcpy(o->x, x, sizeof(double) * (size_t)n);
    memcpy(o->y, y, sizeof(double) * (size_t)n);
    o->kind = kind;
    o->id = id;
    o->n = n;
    o->glyph = g;
    p->nops++;
    if (kind == OP_LINE)
        p->has_line[id] = true;
}

void plot_line(plot_t *p, int id, const double *x, const double *y, int n)
{
    record(p, OP_LINE, id, x, y, n, 0);
}

void plot_points(plot_t *p, int id, const double *x, const double *y, int n)
{
    record(p, OP_POINTS, id, x, y, n, 0);
}

void plot_mark(plot_t *p, int id, double x, double y, char glyph)
{
    record(p, OP_MARK, id, &x, &y, 1, glyph);
}

/* sub-pixel resolution of the data area */
static int sub_x(const plot_t *p)
{
    return p->mode == PLOT_BRAILLE ? 2 : 1;
}
static int sub_y(const plot_t *p)
{
    return p->mode == PLOT_BRAILLE ? 4 : 1;
}

static void to_sub(const plot_t *p, double x, double y, long *sx, long *sy)
{
    double nx = p->pw * sub_x(p), ny = p->ph * sub_y(p);
    *sx = lround((x - p->x0) / (p->x1 - p->x0) * (nx - 1));
    *sy = lround((p->y1 - y) / (p->y1 - p->y0) * (ny - 1));
}

/* The data cell of sub-pixel (sx, sy), or NULL outside the data area. */
static cell_t *sub_cell(plot_t *p, long sx, long sy)
{
    long nx = (long)p->pw * sub_x(p), ny = (long)p->ph * sub_y(p);
    if (sx < 0 || sy < 0 || sx >= nx || sy >= ny)
        return NULL;
    return plot_cell(p, p->top + (int)(sy / sub_y(p)), p->lm + 1 + (int)(sx / sub_x(p)));
}

static void set_dot(plot_t *p, int id, long sx, long sy, int as_glyph)
{
    cell_t *k = sub_cell(p, sx, sy);
    if (!k)
        return;
    if (p->mode == PLOT_BRAILLE && !as_glyph && k->mark)
        return; /* a marked line's glyph stays over the lines drawn after it */
    k->mark = 0;
    if (p->mode == PLOT_BRAILLE && !as_glyph) {
        static const uint8_t bit[2][4] = {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}};
        k->dots |= bit[sx % 2][sy % 4];
        k->glyph = 0;
    } else {
        k->glyph = p->glyphs[id] ? p->glyphs[id] : '*';
    }
    k->series = (signed char)id;
}

/* Bresenham between sub-pixels (off-area dots are dropped). */
static void raster_segment(plot_t *p, int id, long px, long py, long sx, long sy)
{
    long dx = labs(sx - px), dy = -labs(sy - py), stx = px < sx ? 1 : -1, sty = py < sy ? 1 : -1,
         err = dx + dy, cx = px, cy = py;
    for (long steps = 0; steps < 100000; steps++) {
        set_dot(p, id, cx, cy, 0);
        if (cx == sx && cy == sy)
            break;
        long e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            cx += stx;
        }
        if (e2 <= dx) {
            err += dx;
            cy += sty;
        }
    }
}

/* Far-off points are clamped to a band around the area so that a segment
 * leaving the plot keeps its direction and Bresenham stays short. */
static long clamp_sub(long v, long n)
{
    return v < -n ? -n : v > 2 * n ? 2 * n : v;
}

static void raster_op(plot_t *p, const op_t *o)
{
    long nx = (long)p->pw * sub_x(p), ny = (long)p->ph * sub_y(p);
    long px = 0, py = 0;
    int have = 0;
    for (int i = 0; i < o->n; i++) {
        if (!isfinite(o->x[i]) || !isfinite(o->y[i])) {
            have = 0;
            continue;
        }
        long sx, sy;
        to_sub(p, o->x[i], o->y[i], &sx, &sy);
        if (o->kind == OP_MARK) {
            cell_t *k = sub_cell(p, sx, sy);
            if (k) {
                k->glyph = o->glyph;
                k->dots = 0;
                k->mark = 0;
                k->series = (signed char)o->id;
            }
        } else if (o->kind == OP_POINTS) {
            set_dot(p, o->id, sx, sy, 1);
        } else {
            sx = clamp_sub(sx, nx);
            sy = clamp_sub(sy, ny);
            if (!have)
                set_dot(p, o->id, sx, sy, 0);
            else
                raster_segment(p, o->id, px, py, sx, sy);
            px = sx;
            py = sy;
            have = 1;
        }
    }
}
/* The glyph of a marked line's series in the data cell at (fx, fy) (cell
 * units from the data area's top left), when that is inside the area. */
static void put_mark(plot_t *p, int id, double fx, double fy)
{
    long cx = lround(fx), cy = lround(fy);
    if (cx < 0 || cy < 0 || cx >= p->pw || cy >= p->ph)
        return;
    cell_t *k = plot_cell(p, p->top + (int)cy, p->lm + 1 + (int)cx);
    *k = (cell_t){
        .glyph = p->glyphs[id] ? p->glyphs[id] : '*', .series = (signed char)id, .mark = 1};
}

/* The marks of one line (see MARK_VERTICES). */
static void raster_marks(plot_t *p, const op_t *o)
{
    double sx = (p->pw - 1) / (p->x1 - p->x0), sy = (p->ph - 1) / (p->y1 - p->y0);
    double next = 1 + (o->id * 3) % MARK_EVERY, walked = 0, px = 0, py = 0;
    int have = 0;
    for (int i = 0; i < o->n; i++) {
        if (!isfinite(o->x[i]) || !isfinite(o->y[i])) {
            have = 0;
            continue;
        }
        double fx = (o->x[i] - p->x0) * sx, fy = (p->y1 - o->y[i]) * sy;
        if (o->n <= MARK_VERTICES) {
            put_mark(p, o->id, fx, fy);
            continue;
        }
        double d = have ? hypot(fx - px, fy - py) : 0;
        for (; have && walked + d >= next; next += MARK_EVERY) { /* on this segment */
            double t = d > 0 ? (next - walked) / d : 0;
            put_mark(p, o->id, px + t * (fx - px), py + t * (fy - py));
        }
        walked += d;
        px = fx;
        py = fy;
        have = 1;
    }
}

void plot_render(plot_t *p)
{
    for (int i = 0; i < p->w * p->h; i++)
        p->cells[i] = (cell_t){.series = -1};
    double yt[16];
    int ny = plot_layout_area(p, yt);
    plot_draw_axes(p, yt, ny);
    for (int i = 0; i < p->nops; i++) { /* in the order drawn; a line's marks with it */
        raster_op(p, &p->ops[i]);
        if (p->ops[i].kind == OP_LINE && plot_series_marked(p, p->ops[i].id))
            raster_marks(p, &p->ops[i]);
    }
    plot_layout_legend(p, true);
    if (p->note[0]) {
        int len = plot_text_cols(p->note), c = p->w - len - 1;
        plot_put_text(p, p->top, c > p->lm + 1 ? c : p->lm + 1, p->note);
    }
    plot_make_rows(p);
}

int plot_width(const plot_t *p)
{
    return p->w;
}

int plot_height(const plot_t *p)
{
    return p->h;
}

int plot_legend_rows(const plot_t *p)
{
    return p->top;
}

const char *plot_row(const plot_t *p, int r)
{
    return r >= 0 && r < p->h && p->rows[r] ? p->rows[r] : "";
}

int plot_cell_series(const plot_t *p, int r, int c)
{
    if (r < 0 || r >= p->h || c < 0 || c >= p->w)
        return -1;
    const cell_t *q = &p->cells[(size_t)r * p->w + c];
    return (q->dots || q->glyph) ? q->series : -1;
}

int plot_op_count(const plot_t *p)
{
    return p->nops;
}

plot_op_t plot_op_at(const plot_t *p, int i)
{
    if (i < 0 || i >= p->nops)
        return (plot_op_t){.kind = PLOT_OP_POINTS, .series = 0, .n = 0};
    const op_t *o = &p->ops[i];
    plot_op_kind_t k = o->kind == OP_LINE     ? PLOT_OP_LINE
                       : o->kind == OP_POINTS ? PLOT_OP_POINTS
                                              : PLOT_OP_MARK;
    return (plot_op_t){k, o->id, o->n, o->glyph, o->x, o->y};
}

void plot_get_range(const plot_t *p, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = p->x0;
    *x1 = p->x1;
    *y0 = p->y0;
    *y1 = p->y1;
}

const char *plot_xlabel(const plot_t *p)
{
    return p->xlabel;
}

const char *plot_ylabel(const plot_t *p)
{
    return p->ylabel;
}

const char *plot_note(const plot_t *p)
{
    return p->note;
}

bool plot_grid(const plot_t *p)
{
    return p->grid;
}

const char *plot_series_name(const plot_t *p, int id)
{
    if (id < 0 || id >= PLOT_MAX_SERIES || !p->declared[id] || !p->names[id][0])
        return NULL;
    return p->names[id];
}

char plot_series_glyph(const plot_t *p, int id)
{
    return id >= 0 && id < PLOT_MAX_SERIES && p->glyphs[id] ? p->glyphs[id] : '*';
}

bool plot_series_marks_on(const plot_t *p, int id)
{
    return id >= 0 && id < PLOT_MAX_SERIES && p->marks[id];
}

bool plot_series_has_line(const plot_t *p, int id)
{
    return id >= 0 && id < PLOT_MAX_SERIES && p->has_line[id];
}
