#include "plot.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    uint8_t dots; /* braille bits */
    char glyph;   /* a point glyph; 0 = none */
    signed char series;
    uint8_t grid;  /* a grid dot (shown only where nothing else is) */
    uint32_t text; /* axis / label character (Unicode code point), 0 = none */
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
    char title[256], xlabel[96], ylabel[96], note[64];
    bool grid;
    char names[PLOT_MAX_SERIES][48];
    char glyphs[PLOT_MAX_SERIES];
    bool declared[PLOT_MAX_SERIES], has_line[PLOT_MAX_SERIES];
    op_t *ops;
    int nops, capops;
    int top;       /* legend rows above the data area */
    int lm;        /* left margin (y tick labels) */
    int pw, ph;    /* data area in cells, from row top, column lm + 1 */
    cell_t *cells; /* h x w */
    char **rows;   /* rendered */
};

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
    snprintf(p->title, sizeof p->title, "%s", t);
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
    snprintf(p->names[id], sizeof p->names[id], "%s", name);
    p->glyphs[id] = glyph;
    p->declared[id] = true;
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

static cell_t *cell(plot_t *p, int r, int c)
{
    return &p->cells[(size_t)r * p->w + c];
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
    return cell(p, p->top + (int)(sy / sub_y(p)), p->lm + 1 + (int)(sx / sub_x(p)));
}

static void set_dot(plot_t *p, int id, long sx, long sy, int as_glyph)
{
    cell_t *k = sub_cell(p, sx, sy);
    if (!k)
        return;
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

int plot_ticks(double lo, double hi, int max, double *ticks)
{
    if (!(hi > lo) || max < 2)
        return 0;
    if (max > 16)
        max = 16;
    double raw = (hi - lo) / (max - 1), mag = pow(10, floor(log10(raw))), step = 10 * mag;
    static const double nice[] = {1, 2, 5, 10};
    for (int i = 0; i < 4; i++)
        if (nice[i] * mag >= raw) {
            step = nice[i] * mag;
            break;
        }
    int n = 0;
    for (double t = ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step && n < max; t += step)
        ticks[n++] = fabs(t) < 1e-12 * step ? 0.0 : t;
    return n;
}

int plot_utf8_len(const char *s)
{
    unsigned char b = (unsigned char)*s;
    int n = b < 0x80 ? 1 : b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC0 ? 2 : 1;
    for (int i = 1; i < n; i++)
        if (((unsigned char)s[i] & 0xC0) != 0x80)
            return 1;
    return n;
}

/* Next code point of UTF-8 text (a stray byte stands for itself). */
static uint32_t utf8_next(const char **s)
{
    const unsigned char *u = (const unsigned char *)*s;
    int n = plot_utf8_len(*s);
    uint32_t cp = n == 1 ? u[0] : n == 2 ? u[0] & 0x1Fu : n == 3 ? u[0] & 0x0Fu : u[0] & 0x07u;
    for (int i = 1; i < n; i++)
        cp = (cp << 6) | (u[i] & 0x3Fu);
    *s += n;
    return cp;
}

static int text_cols(const char *s)
{
    int n = 0;
    while (*s) {
        s += plot_utf8_len(s);
        n++;
    }
    return n;
}

/* Text from column c of row r; returns the column after it. */
static int put_text(plot_t *p, int r, int c, const char *s)
{
    while (*s) {
        uint32_t cp = utf8_next(&s);
        if (c >= 0 && c < p->w) {
            cell_t *k = cell(p, r, c);
            *k = (cell_t){.text = cp, .series = -1};
        }
        c++;
    }
    return c;
}

static void fmt_tick(char *b, size_t n, double v)
{
    snprintf(b, n, "%.4g", v);
}

/* Legend sample of a series at (r, c): two braille line cells for a line
 * in braille mode, else the glyph; coloured as the series.  Returns its width. */
static int put_sample(plot_t *p, int r, int c, int id)
{
    int n = p->mode == PLOT_BRAILLE && p->has_line[id] ? 2 : 1;
    for (int i = 0; i < n && c + i < p->w; i++) {
        cell_t *k = cell(p, r, c + i);
        *k = (cell_t){.series = (signed char)id};
        if (n == 2)
            k->dots = 0x12; /* the middle row of both columns: a short dash */
        else
            k->glyph = p->glyphs[id] ? p->glyphs[id] : '*';
    }
    return n;
}

/* Flow one item of width iw after column *c of row *r (gap columns
 * between items), wrapping to the next row (indented by one) when it does
 * not fit; returns its column. */
static int flow(const plot_t *p, int *r, int *c, int iw, int gap)
{
    int at = *c == 0 ? 0 : *c + gap;
    if (at + iw > p->w && *c > 0) {
        (*r)++;
        at = 1;
    }
    *c = at + iw;
    return at;
}

/* The y label, the title (word by word) and the legend (item by item) from
 * row 0, wrapping onto further rows; with draw false only counts the rows. */
static int layout_legend(plot_t *p, bool draw)
{
    int r = 0, c = 0;
    if (p->ylabel[0]) {
        int at = flow(p, &r, &c, text_cols(p->ylabel), 0);
        if (draw && r < p->top) /* a tiny plot keeps the legend rows it has room for */
            put_text(p, r, at, p->ylabel);
    }
    char word[sizeof p->title];
    for (const char *s = p->title; *s;) {
        size_t n = strcspn(s, " ");
        if (n > 0) {
            snprintf(word, sizeof word, "%.*s", (int)n, s);
            /* three spaces between the y label and the title */
            int at = flow(p, &r, &c, text_cols(word), s == p->title && p->ylabel[0] ? 3 : 1);
            if (draw && r < p->top)
                put_text(p, r, at, word);
        }
        s += n + (s[n] == ' ');
    }
    for (int id = 0; id < PLOT_MAX_SERIES; id++) {
        if (!p->declared[id] || !p->names[id][0])
            continue;
        int sw = p->mode == PLOT_BRAILLE && p->has_line[id] ? 2 : 1;
        int at = flow(p, &r, &c, sw + 1 + text_cols(p->names[id]), 2);
        if (draw && r < p->top) {
            put_sample(p, r, at, id);
            put_text(p, r, at + sw + 1, p->names[id]);
        }
    }
    return r + 1;
}

/* Left margin and data area from the legend and the widest y tick label;
 * returns the y ticks. */
static int layout_area(plot_t *p, double *t)
{
    p->top = layout_legend(p, false);
    int axis = p->h - 2 - (p->xlabel[0] ? 1 : 0); /* axis row, tick labels, x label */
    if (axis - p->top < 2)                        /* a tiny plot: the legend gives way */
        p->top = axis - 2 > 0 ? axis - 2 : 1;
    p->ph = axis - p->top;
    /* at most one tick every second row */
    int n = plot_ticks(p->y0, p->y1, p->ph / 2 + 1 < 2 ? 2 : p->ph / 2 + 1, t);
    int wide = 1;
    char b[32];
    for (int i = 0; i < n; i++) {
        fmt_tick(b, sizeof b, t[i]);
        wide = (int)strlen(b) > wide ? (int)strlen(b) : wide;
    }
    p->lm = wide < p->w / 3 ? wide : p->w / 3;
    p->pw = p->w - p->lm - 1;
    return n;
}

static int tick_col(const plot_t *p, double x)
{
    return p->lm + 1 + (int)lround((x - p->x0) / (p->x1 - p->x0) * (p->pw - 1));
}
static int tick_row(const plot_t *p, double y)
{
    return p->top + (int)lround((p->y1 - y) / (p->y1 - p->y0) * (p->ph - 1));
}

static void draw_axes(plot_t *p, const double *yt, int ny)
{
    int axis = p->top + p->ph;
    char b[32];
    for (int r = p->top; r < axis; r++)
        cell(p, r, p->lm)->text = '|';
    for (int c = p->lm; c < p->w; c++)
        cell(p, axis, c)->text = '-';
    cell(p, axis, p->lm)->text = '+';
    for (int i = 0; i < ny; i++) {
        int r = tick_row(p, yt[i]);
        fmt_tick(b, sizeof b, yt[i]);
        put_text(p, r, p->lm - (int)strlen(b), b);
        cell(p, r, p->lm)->text = '+';
        for (int c = p->lm + 1; p->grid && c < p->w; c += 2)
            cell(p, r, c)->grid = 1;
    }
    /* x ticks: as many as their labels leave room for */
    char lo[32], hi[32];
    fmt_tick(lo, sizeof lo, p->x0);
    fmt_tick(hi, sizeof hi, p->x1);
    int lw = (int)(strlen(lo) > strlen(hi) ? strlen(lo) : strlen(hi)) + 3;
    double t[16];
    int n = plot_ticks(p->x0, p->x1, p->pw / lw + 1, t), last_end = -1;
    for (int i = 0; i < n; i++) {
        int c = tick_col(p, t[i]);
        cell(p, axis, c)->text = '+';
        for (int r = p->top; p->grid && r < axis; r++)
            cell(p, r, c)->grid = 1;
        fmt_tick(b, sizeof b, t[i]);
        int len = (int)strlen(b), start = c - len / 2;
        if (start + len > p->w)
            start = p->w - len;
        if (start <= last_end)
            continue; /* labels never overlap */
        put_text(p, axis + 1, start, b);
        last_end = start + len;
    }
    int xl = text_cols(p->xlabel);
    if (p->xlabel[0] && axis + 2 < p->h)
        put_text(p, axis + 2, p->lm + 1 + (p->pw - xl > 0 ? (p->pw - xl) / 2 : 0), p->xlabel);
}

static void encode(char **o, uint32_t cp)
{
    char *s = *o;
    if (cp < 0x80) {
        *s++ = (char)cp;
    } else if (cp < 0x800) {
        *s++ = (char)(0xC0 | (cp >> 6));
        *s++ = (char)(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        *s++ = (char)(0xE0 | (cp >> 12));
        *s++ = (char)(0x80 | ((cp >> 6) & 0x3F));
        *s++ = (char)(0x80 | (cp & 0x3F));
    } else {
        *s++ = (char)(0xF0 | (cp >> 18));
        *s++ = (char)(0x80 | ((cp >> 12) & 0x3F));
        *s++ = (char)(0x80 | ((cp >> 6) & 0x3F));
        *s++ = (char)(0x80 | (cp & 0x3F));
    }
    *o = s;
}

static void make_rows(plot_t *p)
{
    uint32_t dot = p->mode == PLOT_BRAILLE ? 0xB7u : '.'; /* grid: middle dot */
    for (int r = 0; r < p->h; r++) {
        free(p->rows[r]);
        p->rows[r] = malloc((size_t)p->w * 4 + 1);
        char *o = p->rows[r];
        if (!o)
            continue;
        for (int k = 0; k < p->w; k++) {
            const cell_t *q = cell(p, r, k);
            if (q->glyph)
                *o++ = q->glyph;
            else if (q->dots)
                encode(&o, 0x2800u + q->dots); /* U+2800 braille patterns */
            else if (q->text)
                encode(&o, q->text);
            else if (q->grid)
                encode(&o, dot);
            else
                *o++ = ' ';
        }
        *o = '\0';
    }
}

void plot_render(plot_t *p)
{
    for (int i = 0; i < p->w * p->h; i++)
        p->cells[i] = (cell_t){.series = -1};
    double yt[16];
    int ny = layout_area(p, yt);
    draw_axes(p, yt, ny);
    for (int i = 0; i < p->nops; i++)
        raster_op(p, &p->ops[i]);
    layout_legend(p, true);
    if (p->note[0]) {
        int len = text_cols(p->note), c = p->w - len - 1;
        put_text(p, p->top, c > p->lm + 1 ? c : p->lm + 1, p->note);
    }
    make_rows(p);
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
