/* Bands screen: the tolerance-band spreadsheet (Tables 4, 5). */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "bands.h"
#include "case_io.h"

void screen_bands_draw(app_t *a)
{
    static const char *const col[] = {"v [m/s]", "min [N]", "nominal", "max [N]", "tol %"};
    app_print(2, 1, "%-12s %2s", "direction", "#");
    for (int j = 0; j < 5; j++)
        app_print(2, 17 + 11 * j, "%10s", col[j]);
    app_print(2, 72, "model");
    list_view_t *lv = &a->list[SCR_BANDS];
    list_view_frame_t f = list_view_draw(lv, app_rows_of(a, SCR_BANDS), 3, LINES - 6, 1);
    int labels = 0; /* rows whose tol_pct label differs from min/max */
    for (int r = 0; r < f.count; r++) {
        int row = lv->top + r, y = f.y + r, k, i;
        const band_row_t *b = screen_bands_row_at(a, row, &k, &i);
        double v[4] = {b->velocity, b->fmin, b->fnom, b->fmax};
        app_print(y, 1, "%-12s %2d", direction_name((direction_t)k), i + 1);
        for (int j = 0; j < 5; j++) {
            bool cur = row == lv->sel && j == a->col;
            if (cur)
                attron(A_REVERSE);
            if (j < 4) {
                app_print(y, 17 + 11 * j, "%10.6g", v[j]);
            } else { /* the tolerance min and max really give, not the file's label */
                char t[32];
                screen_bands_tol_text(b, a->ascii, t, sizeof t);
                app_print(y, 17 + 11 * j, "%10s", t);
            }
            if (cur)
                attroff(A_REVERSE);
            if (j == 4 && fabs(b->tol_pct - screen_bands_tol(b)) > 0.05)
                labels++;
        }
        if (a->qs_ok && i < a->qs.n_band[k]) {
            bool in = a->qs.in_band[k][i];
            if (!in)
                attron(app_attr_bad(a));
            app_print(y, 72, "%6.0f%s", a->qs.band_force[k][i], in ? " " : "!");
            if (!in)
                attroff(app_attr_bad(a));
        }
    }
    if (labels > 0)
        app_print(LINES - 3, 1,
                  "tol %% is from min/max; the case's tol_pct label differs on %d row%s "
                  "(unused)",
                  labels, labels > 1 ? "s" : "");
}

/* The half-width of [min, max] around nominal, in per cent: what the band
 * really allows (a band written as +-10 % with a label of 15 shows 10). */
double screen_bands_tol(const band_row_t *b)
{
    return b->fnom > 0 ? 100.0 * (b->fmax - b->fmin) / (2.0 * b->fnom) : 0.0;
}

/* "±10.0" for a band symmetric around nominal, "-8.0/+12.0" otherwise. */
void screen_bands_tol_text(const band_row_t *b, bool ascii, char *buf, size_t n)
{
    if (!(b->fnom > 0)) {
        snprintf(buf, n, "-");
        return;
    }
    double lo = 100.0 * (b->fnom - b->fmin) / b->fnom, hi = 100.0 * (b->fmax - b->fnom) / b->fnom;
    if (fabs(lo - hi) < 0.05)
        snprintf(buf, n, "%s%.1f", ascii ? "+-" : "\u00b1", 0.5 * (lo + hi));
    else
        snprintf(buf, n, "-%.1f/+%.1f", lo, hi);
}

band_row_t *screen_bands_row_at(app_t *a, int row, int *dir, int *idx)
{
    int n0 = a->c->band[0].n;
    *dir = row < n0 ? 0 : 1;
    *idx = row < n0 ? row : row - n0;
    return &a->c->band[*dir].row[*idx];
}

void screen_bands_done(app_t *a, const char *t)
{
    int dir, idx;
    char *end;
    double x = strtod(t, &end);
    if (end == t || *end || !isfinite(x)) {
        app_say(a, true, "'%s' is not a number", t);
        return;
    }
    case_t *c = malloc(sizeof *c);
    if (!c) {
        app_say(a, true, "out of memory");
        return;
    }
    *c = *a->c;
    screen_bands_row_at(a, a->list[SCR_BANDS].sel, &dir, &idx);
    band_row_t *b = &c->band[dir].row[idx];
    switch (a->col) {
    case 0:
        b->velocity = x;
        break;
    case 1:
    case 3: /* min or max: nominal in the middle, tolerance the half-width */
        if (a->col == 1)
            b->fmin = x;
        else
            b->fmax = x;
        b->fnom = 0.5 * (b->fmin + b->fmax);
        b->tol_pct = b->fnom > 0 ? 100 * (b->fmax - b->fmin) / (2 * b->fnom) : 0;
        break;
    case 2: { /* nominal: the band keeps its relative width */
        double h = b->fnom > 0 ? (b->fmax - b->fmin) / (2 * b->fnom) : 0.1;
        b->fnom = x;
        b->fmin = x * (1 - h);
        b->fmax = x * (1 + h);
        break;
    }
    default: /* tolerance: min/max = nominal -+ tol */
        b->tol_pct = x;
        b->fmin = b->fnom * (1 - x / 100);
        b->fmax = b->fnom * (1 + x / 100);
        break;
    }
    err_t e = {0};
    if (bands_check_row(&c->band[dir], idx, NULL, &e))
        app_say(a, true, "refused: %s", e.msg);
    else if (case_io_validate(c, &e))
        app_say(a, true, "refused: %s", e.msg);
    else {
        app_push_undo(a);
        *a->c = *c;
        app_evaluate(a);
        app_say(a, false, "%s row %d updated", direction_name((direction_t)dir), idx + 1);
    }
    free(c);
}

/* A row between two rows takes their mean velocity and forces; after the
 * last it extends the last two rows' line (or copies a single row) at 1.25x
 * the velocity, kept below CASE_MAX_VELOCITY.  Either way it is a band the
 * neighbours already imply, not a copy that the design misses at once. */
static band_row_t new_row(const band_t *b, int idx)
{
    const band_row_t *p = &b->row[idx];
    band_row_t r = *p;
    if (idx + 1 < b->n) {
        const band_row_t *q = &b->row[idx + 1];
        r.velocity = 0.5 * (p->velocity + q->velocity);
        r.fmin = 0.5 * (p->fmin + q->fmin);
        r.fnom = 0.5 * (p->fnom + q->fnom);
        r.fmax = 0.5 * (p->fmax + q->fmax);
    } else {
        r.velocity = fmin(p->velocity * 1.25, 0.5 * (p->velocity + CASE_MAX_VELOCITY));
        if (idx > 0) {
            const band_row_t *o = &b->row[idx - 1];
            double t = (r.velocity - p->velocity) / (p->velocity - o->velocity);
            r.fmin = p->fmin + t * (p->fmin - o->fmin);
            r.fnom = p->fnom + t * (p->fnom - o->fnom);
            r.fmax = p->fmax + t * (p->fmax - o->fmax);
        }
    }
    r.tol_pct = r.fnom > 0 ? 100 * (r.fmax - r.fmin) / (2 * r.fnom) : 0;
    return r;
}

void screen_bands_add_row(app_t *a)
{
    int dir, idx;
    screen_bands_row_at(a, a->list[SCR_BANDS].sel, &dir, &idx);
    band_t b = a->c->band[dir];
    if (b.n >= CASE_MAX_BAND_ROWS) {
        app_say(a, true, "at most %d rows", CASE_MAX_BAND_ROWS);
        return;
    }
    band_row_t r = new_row(&b, idx);
    memmove(&b.row[idx + 2], &b.row[idx + 1], sizeof(band_row_t) * (size_t)(b.n - idx - 1));
    b.row[idx + 1] = r;
    b.n++;
    err_t e = {0};
    int bad;
    if (bands_check(&b, &bad, NULL, &e)) {
        app_say(a, true, "refused: row %d: %s", bad + 1, e.msg);
        return;
    }
    app_push_undo(a);
    a->c->band[dir] = b;
    a->list[SCR_BANDS].sel++;
    app_clamp(a);
    app_evaluate(a);
    app_say(a, false, "row added between its neighbours: edit its velocity and forces");
}

void screen_bands_del_row(app_t *a)
{
    int dir, idx;
    screen_bands_row_at(a, a->list[SCR_BANDS].sel, &dir, &idx);
    band_t *b = &a->c->band[dir];
    if (b->n <= 1) {
        app_say(a, true, "refused: a band needs at least one row");
        return;
    }
    app_push_undo(a);
    memmove(&b->row[idx], &b->row[idx + 1], sizeof(band_row_t) * (size_t)(b->n - idx - 1));
    b->n--;
    app_clamp(a);
    app_evaluate(a);
    app_say(a, false, "row deleted");
}
