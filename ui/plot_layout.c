/* plot_layout — the text around a plot's data: legend (wrapping), title,
 * axes with 1-2-5 ticks and their labels, the note, and the UTF-8 rows of
 * the finished raster (plot.h; the raster of the data is plot.c's). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_impl.h"
#include "utf8.h"

int plot_ticks(double lo, double hi, int max, double *ticks)
{
    if (!(hi > lo) || max < 2)
        return 0;
    if (max > 16)
        max = 16;
    static const double nice[] = {1, 2, 5, 10};
    double raw = (hi - lo) / (max - 1), mag = pow(10, floor(log10(raw)));
    int k = 0;
    while (k < 3 && nice[k] * mag < raw)
        k++;
    /* The step for max ticks can leave one tick or none when the range does
     * not start on a multiple of it ([0.3, 2.9] at max 2: step 5, no tick;
     * [-1e-5, 3.3]: only 0): a finer step then, until two (an axis with one
     * label tells no scale), and of more than max its first and last, the
     * range's ends labelled.  A step under half the range always gives two
     * (and at most six); the bound only guards a range too narrow for the
     * doubles. */
    int n = 0;
    for (int finer = 0; finer < 64 && n < 2; finer++) {
        double step = nice[k] * mag;
        n = 0;
        for (double t = ceil(lo / step - 1e-9) * step;
             t <= hi + 1e-9 * step && n < (finer ? 16 : max); t += step)
            ticks[n++] = fabs(t) < 1e-12 * step ? 0.0 : t;
        if (--k < 0) {
            k = 2;
            mag /= 10;
        }
    }
    if (n > max) {
        ticks[1] = ticks[n - 1];
        n = 2;
    }
    return n;
}

/* Next code point of UTF-8 text (a stray byte stands for itself). */
static uint32_t utf8_next(const char **s)
{
    const unsigned char *u = (const unsigned char *)*s;
    int n = (int)utf8_len(*s);
    uint32_t cp = n == 1 ? u[0] : n == 2 ? u[0] & 0x1Fu : n == 3 ? u[0] & 0x0Fu : u[0] & 0x07u;
    for (int i = 1; i < n; i++)
        cp = (cp << 6) | (u[i] & 0x3Fu);
    *s += n;
    return cp;
}

int plot_text_cols(const char *s)
{
    int n = 0;
    while (*s) {
        s += (int)utf8_len(s);
        n++;
    }
    return n;
}

/* The start of the UTF-8 character before end (not before s). */
static const char *utf8_prev(const char *s, const char *end)
{
    const char *q = end - 1;
    for (int k = 0; k < 3 && q > s && ((unsigned char)*q & 0xC0) == 0x80; k++)
        q--;
    return q + (int)utf8_len(q) == end ? q : end - 1;
}

void plot_text_middle(char *dst, size_t n, const char *src, int cols, bool ascii)
{
    if (n == 0)
        return;
    size_t len = strlen(src);
    if (len < n && plot_text_cols(src) <= cols) {
        memcpy(dst, src, len + 1);
        return;
    }
    const char *dots = ascii ? "..." : "\xE2\x80\xA6" /* U+2026 */;
    int dcols = ascii ? 3 : 1;
    size_t bytes = n - 1 > strlen(dots) ? n - 1 - strlen(dots) : 0; /* for both ends */
    int room = cols - dcols > 0 ? cols - dcols : 0;
    /* the end: the larger half of the room, whole characters */
    const char *tail = src + len;
    int tc = 0;
    while (tail > src && tc < (room + 1) / 2) {
        const char *q = utf8_prev(src, tail);
        if ((size_t)(src + len - q) > (bytes + 1) / 2)
            break;
        tail = q;
        tc++;
    }
    /* the start: what is left */
    size_t tb = (size_t)(src + len - tail), hb = 0;
    for (int hc = 0; hc < room - tc && src + hb < tail;) {
        size_t k = utf8_len(src + hb);
        if (hb + k + tb > bytes)
            break;
        hb += k;
        hc++;
    }
    if (hb + strlen(dots) + tb >= n) { /* no room for the dots: the start alone */
        memcpy(dst, src, hb);
        dst[hb] = '\0';
        return;
    }
    memcpy(dst, src, hb);
    memcpy(dst + hb, dots, strlen(dots));
    memcpy(dst + hb + strlen(dots), tail, tb + 1);
}

/* Text from column c of row r; returns the column after it. */
int plot_put_text(plot_t *p, int r, int c, const char *s)
{
    while (*s) {
        uint32_t cp = utf8_next(&s);
        if (c >= 0 && c < p->w) {
            cell_t *k = plot_cell(p, r, c);
            *k = (cell_t){.text = cp, .series = -1};
        }
        c++;
    }
    return c;
}

/* The largest whole tick printed with all its digits (six): %.4g put 10 kN
 * forces as "1e+04, 2e+04". */
#define TICK_WHOLE_MAX 999999.0

void plot_tick_label(char *b, size_t n, double v)
{
    double r = nearbyint(v); /* a tick summed in steps may miss it by an ulp or so */
    if (fabs(r) <= TICK_WHOLE_MAX && fabs(v - r) <= 1e-9 * fmax(1.0, fabs(v)))
        snprintf(b, n, "%.0f", r == 0 ? 0.0 : r); /* no "-0" */
    else
        snprintf(b, n, "%.4g", v);
}

/* Legend sample of a series at (r, c): two braille line cells for a line
 * in braille mode, else the glyph; coloured as the series.  Returns its width. */
static int put_sample(plot_t *p, int r, int c, int id)
{
    int n = p->mode == PLOT_BRAILLE && p->has_line[id] ? 2 : 1;
    bool marked = plot_series_marked(p, id);
    for (int i = 0; i < n && c + i < p->w; i++) {
        cell_t *k = plot_cell(p, r, c + i);
        *k = (cell_t){.series = (signed char)id};
        if (n == 2 && !(marked && i == 1))
            k->dots = 0x12; /* the middle row of both columns: a short dash */
        else                /* a point's glyph, or a marked line's after its dash */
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
int plot_layout_legend(plot_t *p, bool draw)
{
    int r = 0, c = 0;
    if (p->ylabel[0]) {
        int at = flow(p, &r, &c, plot_text_cols(p->ylabel), 0);
        if (draw && r < p->top) /* a tiny plot keeps the legend rows it has room for */
            plot_put_text(p, r, at, p->ylabel);
    }
    char word[sizeof p->title];
    for (const char *s = p->title; *s;) {
        size_t n = strcspn(s, " ");
        if (n > 0) {
            /* a copy, not snprintf "%.*s": gcc -O1 takes s for NULL there */
            size_t m = n < sizeof word - 1 ? n : sizeof word - 1;
            memcpy(word, s, m);
            word[m] = '\0';
            /* three spaces between the y label and the title */
            int at = flow(p, &r, &c, plot_text_cols(word), s == p->title && p->ylabel[0] ? 3 : 1);
            if (draw && r < p->top)
                plot_put_text(p, r, at, word);
        }
        s += n + (s[n] == ' ');
    }
    for (int id = 0; id < PLOT_MAX_SERIES; id++) {
        if (!p->declared[id] || !p->names[id][0])
            continue;
        int sw = p->mode == PLOT_BRAILLE && p->has_line[id] ? 2 : 1;
        /* a name wider than a row (indented by one) is shortened in the
         * middle: its end tells designs apart */
        char name[PLOT_NAME_LEN];
        plot_text_middle(name, sizeof name, p->names[id], p->w - 2 - sw, p->mode == PLOT_ASCII);
        int at = flow(p, &r, &c, sw + 1 + plot_text_cols(name), 2);
        if (draw && r < p->top) {
            put_sample(p, r, at, id);
            plot_put_text(p, r, at + sw + 1, name);
        }
    }
    return r + 1;
}

/* Left margin and data area from the legend and the widest y tick label;
 * returns the y ticks. */
int plot_layout_area(plot_t *p, double *t)
{
    p->top = plot_layout_legend(p, false);
    int axis = p->h - 2 - (p->xlabel[0] ? 1 : 0); /* axis row, tick labels, x label */
    if (axis - p->top < 2)                        /* a tiny plot: the legend gives way */
        p->top = axis - 2 > 0 ? axis - 2 : 1;
    p->ph = axis - p->top;
    /* at most one tick every second row */
    int n = plot_ticks(p->y0, p->y1, p->ph / 2 + 1 < 2 ? 2 : p->ph / 2 + 1, t);
    int wide = 1;
    char b[32];
    for (int i = 0; i < n; i++) {
        plot_tick_label(b, sizeof b, t[i]);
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

void plot_draw_axes(plot_t *p, const double *yt, int ny)
{
    int axis = p->top + p->ph;
    char b[32];
    for (int r = p->top; r < axis; r++)
        plot_cell(p, r, p->lm)->text = '|';
    for (int c = p->lm; c < p->w; c++)
        plot_cell(p, axis, c)->text = '-';
    plot_cell(p, axis, p->lm)->text = '+';
    for (int i = 0; i < ny; i++) {
        int r = tick_row(p, yt[i]);
        plot_tick_label(b, sizeof b, yt[i]);
        plot_put_text(p, r, p->lm - (int)strlen(b), b);
        plot_cell(p, r, p->lm)->text = '+';
        for (int c = p->lm + 1; p->grid && c < p->w; c += 2)
            plot_cell(p, r, c)->grid = 1;
    }
    /* x ticks: as many as their labels leave room for, measured on the
     * tick labels themselves (not the axis ends: a range grown to -1e-5
     * has "-1.234e-05" there, which left room for one tick) */
    double t[16];
    int n = 0, last_end = -1;
    for (int max = p->pw / 4 + 1 < 16 ? p->pw / 4 + 1 : 16; max >= 2; max--) {
        n = plot_ticks(p->x0, p->x1, max, t);
        int lw = 0;
        for (int i = 0; i < n; i++) {
            plot_tick_label(b, sizeof b, t[i]);
            lw = (int)strlen(b) > lw ? (int)strlen(b) : lw;
        }
        /* three columns between labels */
        if (n < 2 || (t[1] - t[0]) / (p->x1 - p->x0) * (p->pw - 1) >= lw + 3)
            break;
    }
    for (int i = 0; i < n; i++) {
        int c = tick_col(p, t[i]);
        plot_cell(p, axis, c)->text = '+';
        for (int r = p->top; p->grid && r < axis; r++)
            plot_cell(p, r, c)->grid = 1;
        plot_tick_label(b, sizeof b, t[i]);
        int len = (int)strlen(b), start = c - len / 2;
        if (start + len > p->w)
            start = p->w - len;
        if (start <= last_end)
            continue; /* labels never overlap */
        plot_put_text(p, axis + 1, start, b);
        last_end = start + len;
    }
    int xl = plot_text_cols(p->xlabel);
    if (p->xlabel[0] && axis + 2 < p->h)
        plot_put_text(p, axis + 2, p->lm + 1 + (p->pw - xl > 0 ? (p->pw - xl) / 2 : 0), p->xlabel);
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

void plot_make_rows(plot_t *p)
{
    uint32_t dot = p->mode == PLOT_BRAILLE ? 0xB7u : '.'; /* grid: middle dot */
    for (int r = 0; r < p->h; r++) {
        free(p->rows[r]);
        p->rows[r] = malloc((size_t)p->w * 4 + 1);
        char *o = p->rows[r];
        if (!o)
            continue;
        for (int k = 0; k < p->w; k++) {
            const cell_t *q = plot_cell(p, r, k);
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
