#include "plot.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    uint8_t dots; /* braille bits */
    char glyph;   /* a point glyph or text; 0 = none */
    signed char series;
    char text; /* axis / label character */
} cell_t;

struct plot {
    int w, h;
    plot_mode_t mode;
    double x0, x1, y0, y1;
    char title[128], xlabel[64], ylabel[64];
    char names[PLOT_MAX_SERIES][32];
    char glyphs[PLOT_MAX_SERIES];
    int declared[PLOT_MAX_SERIES];
    int lm;        /* left margin (y tick labels) */
    int pw, ph;    /* data area in cells */
    cell_t *cells; /* h x w */
    char **rows;   /* rendered */
};

plot_t *plot_create(int w, int h, plot_mode_t mode)
{
    if (w < 20 || h < 6)
        return NULL;
    plot_t *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->w = w;
    p->h = h;
    p->mode = mode;
    p->x0 = p->y0 = 0;
    p->x1 = p->y1 = 1;
    p->lm = 8;
    p->pw = w - p->lm - 1;
    p->ph = h - 4;
    p->cells = calloc((size_t)w * h, sizeof(cell_t));
    p->rows = calloc((size_t)h, sizeof(char *));
    if (!p->cells || !p->rows) {
        plot_free(p);
        return NULL;
    }
    for (int i = 0; i < w * h; i++)
        p->cells[i].series = -1;
    return p;
}

void plot_free(plot_t *p)
{
    if (!p)
        return;
    for (int r = 0; p->rows && r < p->h; r++)
        free(p->rows[r]);
    free(p->rows);
    free(p->cells);
    free(p);
}

void plot_set_title(plot_t *p, const char *t)
{
    snprintf(p->title, sizeof p->title, "%s", t);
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

void plot_series(plot_t *p, int id, const char *name, char glyph)
{
    if (id < 0 || id >= PLOT_MAX_SERIES)
        return;
    snprintf(p->names[id], sizeof p->names[id], "%s", name);
    p->glyphs[id] = glyph;
    p->declared[id] = 1;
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

static void set_dot(plot_t *p, int id, long sx, long sy, int as_glyph)
{
    long nx = (long)p->pw * sub_x(p), ny = (long)p->ph * sub_y(p);
    if (sx < 0 || sy < 0 || sx >= nx || sy >= ny)
        return;
    int r = 1 + (int)(sy / sub_y(p)), c = p->lm + 1 + (int)(sx / sub_x(p));
    cell_t *k = cell(p, r, c);
    if (p->mode == PLOT_BRAILLE && !as_glyph) {
        static const uint8_t bit[2][4] = {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}};
        k->dots |= bit[sx % 2][sy % 4];
    } else {
        k->glyph = p->glyphs[id] ? p->glyphs[id] : '*';
    }
    k->series = (signed char)id;
}

void plot_line(plot_t *p, int id, const double *x, const double *y, int n)
{
    long px = 0, py = 0;
    int have = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            have = 0;
            continue;
        }
        long sx, sy;
        to_sub(p, x[i], y[i], &sx, &sy);
        if (!have) {
            set_dot(p, id, sx, sy, 0);
        } else {
            /* Bresenham between sub-pixels (off-area dots are dropped) */
            long dx = labs(sx - px), dy = -labs(sy - py), stx = px < sx ? 1 : -1,
                 sty = py < sy ? 1 : -1, err = dx + dy, cx = px, cy = py;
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
        px = sx;
        py = sy;
        have = 1;
    }
}

void plot_points(plot_t *p, int id, const double *x, const double *y, int n)
{
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i]))
            continue;
        long sx, sy;
        to_sub(p, x[i], y[i], &sx, &sy);
        set_dot(p, id, sx, sy, 1);
    }
}

void plot_mark(plot_t *p, int id, double x, double y, char glyph)
{
    if (!isfinite(x) || !isfinite(y))
        return;
    long sx, sy;
    to_sub(p, x, y, &sx, &sy);
    long nx = (long)p->pw * sub_x(p), ny = (long)p->ph * sub_y(p);
    if (sx < 0 || sy < 0 || sx >= nx || sy >= ny)
        return;
    cell_t *k = cell(p, 1 + (int)(sy / sub_y(p)), p->lm + 1 + (int)(sx / sub_x(p)));
    k->glyph = glyph;
    k->dots = 0;
    k->series = (signed char)id;
}

int plot_ticks(double lo, double hi, int max, double *ticks)
{
    if (!(hi > lo) || max < 2)
        return 0;
    double raw = (hi - lo) / (max - 1), mag = pow(10, floor(log10(raw))), step = mag;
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

static void put_text(plot_t *p, int r, int c, const char *s, int series)
{
    for (; *s && c < p->w; s++, c++) {
        if (c < 0)
            continue;
        cell_t *k = cell(p, r, c);
        k->text = *s;
        k->dots = 0;
        k->glyph = 0;
        k->series = (signed char)series;
    }
}

static void fmt_tick(char *b, size_t n, double v)
{
    snprintf(b, n, "%.4g", v);
}

void plot_render(plot_t *p)
{
    /* axes */
    int axis_row = p->h - 3;
    for (int r = 1; r < axis_row; r++)
        cell(p, r, p->lm)->text = '|';
    for (int c = p->lm; c < p->w; c++)
        cell(p, axis_row, c)->text = '-';
    cell(p, axis_row, p->lm)->text = '+';
    double t[16];
    char b[32];
    int n = plot_ticks(p->y0, p->y1, p->ph > 12 ? 6 : 4, t);
    for (int i = 0; i < n; i++) {
        int r = 1 + (int)lround((p->y1 - t[i]) / (p->y1 - p->y0) * (p->ph - 1));
        fmt_tick(b, sizeof b, t[i]);
        int len = (int)strlen(b);
        put_text(p, r, p->lm - len > 0 ? p->lm - len : 0, b, -1);
        cell(p, r, p->lm)->text = '+';
    }
    n = plot_ticks(p->x0, p->x1, p->pw > 50 ? 8 : 5, t);
    int last_end = -1;
    for (int i = 0; i < n; i++) {
        int c = p->lm + 1 + (int)lround((t[i] - p->x0) / (p->x1 - p->x0) * (p->pw - 1));
        cell(p, axis_row, c)->text = '+';
        fmt_tick(b, sizeof b, t[i]);
        int len = (int)strlen(b), start = c - len / 2;
        if (start <= last_end)
            continue; /* labels never overlap */
        if (start + len > p->w)
            start = p->w - len;
        put_text(p, axis_row + 1, start, b, -1);
        last_end = start + len;
    }
    int xl = (int)strlen(p->xlabel);
    put_text(p, p->h - 1, p->lm + 1 + (p->pw - xl) / 2, p->xlabel, -1);
    /* title row: y label, title, legend */
    char head[256];
    snprintf(head, sizeof head, "%s%s%s", p->ylabel, p->ylabel[0] && p->title[0] ? "   " : "",
             p->title);
    put_text(p, 0, 0, head, -1);
    int c = (int)strlen(head) + 3;
    for (int id = 0; id < PLOT_MAX_SERIES; id++) {
        if (!p->declared[id] || !p->names[id][0])
            continue;
        char g[2] = {p->glyphs[id] ? p->glyphs[id] : '*', 0};
        if (c + 3 + (int)strlen(p->names[id]) > p->w)
            break;
        put_text(p, 0, c, g, id);
        put_text(p, 0, c + 2, p->names[id], -1);
        c += 4 + (int)strlen(p->names[id]);
    }
    /* strings */
    for (int r = 0; r < p->h; r++) {
        free(p->rows[r]);
        p->rows[r] = malloc((size_t)p->w * 3 + 1);
        char *o = p->rows[r];
        for (int k = 0; k < p->w; k++) {
            const cell_t *q = cell(p, r, k);
            if (q->glyph) {
                *o++ = q->glyph;
            } else if (q->dots) {
                unsigned cp = 0x2800u + q->dots; /* U+2800 braille patterns, 3 UTF-8 bytes */
                *o++ = (char)(0xE0 | (cp >> 12));
                *o++ = (char)(0x80 | ((cp >> 6) & 0x3F));
                *o++ = (char)(0x80 | (cp & 0x3F));
            } else {
                *o++ = q->text ? q->text : ' ';
            }
        }
        *o = '\0';
    }
}

int plot_width(const plot_t *p)
{
    return p->w;
}

int plot_height(const plot_t *p)
{
    return p->h;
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
