/* Bands screen: the tolerance-band spreadsheet (Tables 4, 5). */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "case_io.h"

void draw_bands(app_t *a)
{
    static const char *const col[] = {"v [m/s]", "min [N]", "nominal", "max [N]", "tol %"};
    mvprintw(2, 1, "%-12s %2s", "direction", "#");
    for (int j = 0; j < 5; j++)
        mvprintw(2, 17 + 11 * j, "%10s", col[j]);
    mvprintw(2, 72, "model");
    int row = 0, y = 3;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < a->c->band[k].n; i++, row++) {
            if (y >= LINES - 3)
                break;
            const band_row_t *b = &a->c->band[k].row[i];
            double v[5] = {b->velocity, b->fmin, b->fnom, b->fmax, b->tol_pct};
            mvprintw(y, 1, "%-12s %2d", direction_name((direction_t)k), i + 1);
            for (int j = 0; j < 5; j++) {
                bool cur = row == a->sel[SCR_BANDS] && j == a->col;
                if (cur)
                    attron(A_REVERSE);
                mvprintw(y, 17 + 11 * j, "%10.6g", v[j]);
                if (cur)
                    attroff(A_REVERSE);
            }
            if (a->qs_ok && i < a->qs.n_band[k]) {
                bool in = a->qs.in_band[k][i];
                if (!in)
                    attron(attr_bad(a));
                mvprintw(y, 72, "%6.0f%s", a->qs.band_force[k][i], in ? " " : "!");
                if (!in)
                    attroff(attr_bad(a));
            }
            y++;
        }
}

band_row_t *band_at(app_t *a, int row, int *dir, int *idx)
{
    int n0 = a->c->band[0].n;
    *dir = row < n0 ? 0 : 1;
    *idx = row < n0 ? row : row - n0;
    return &a->c->band[*dir].row[*idx];
}

void done_band(app_t *a, const char *t)
{
    int dir, idx;
    char *end;
    double x = strtod(t, &end);
    if (end == t || *end || !isfinite(x)) {
        say(a, true, "'%s' is not a number", t);
        return;
    }
    case_t *c = malloc(sizeof *c);
    *c = *a->c;
    band_at(a, a->sel[SCR_BANDS], &dir, &idx);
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
    const band_t *bd = &c->band[dir];
    const char *why = NULL;
    if (!(b->velocity > 0))
        why = "velocities must be > 0 m/s";
    else if ((idx > 0 && !(b->velocity > bd->row[idx - 1].velocity)) ||
             (idx + 1 < bd->n && !(b->velocity < bd->row[idx + 1].velocity)))
        why = "velocities must increase";
    else if (!(b->fmin > 0 && b->fmin <= b->fnom && b->fnom <= b->fmax && b->fmin < b->fmax))
        why = "needs 0 < min <= nominal <= max";
    else if (!(b->tol_pct >= 0 && b->tol_pct <= 100))
        why = "tolerance must be 0..100 %";
    err_t e = {0};
    if (why)
        say(a, true, "refused: %s", why);
    else if (case_io_validate(c, &e))
        say(a, true, "refused: %s", e.msg);
    else {
        push_undo(a);
        *a->c = *c;
        evaluate(a);
        say(a, false, "%s row %d updated", direction_name((direction_t)dir), idx + 1);
    }
    free(c);
}

void k_add_row(app_t *a)
{
    int dir, idx;
    band_at(a, a->sel[SCR_BANDS], &dir, &idx);
    band_t *b = &a->c->band[dir];
    if (b->n >= CASE_MAX_BAND_ROWS) {
        say(a, true, "at most %d rows", CASE_MAX_BAND_ROWS);
        return;
    }
    push_undo(a);
    band_row_t r = b->row[idx];
    r.velocity = idx + 1 < b->n ? 0.5 * (r.velocity + b->row[idx + 1].velocity) : r.velocity * 1.25;
    memmove(&b->row[idx + 2], &b->row[idx + 1], sizeof(band_row_t) * (size_t)(b->n - idx - 1));
    b->row[idx + 1] = r;
    b->n++;
    a->sel[SCR_BANDS]++;
    evaluate(a);
    say(a, false, "row added: edit its velocity and forces");
}

void k_del_row(app_t *a)
{
    int dir, idx;
    band_at(a, a->sel[SCR_BANDS], &dir, &idx);
    band_t *b = &a->c->band[dir];
    if (b->n <= 1) {
        say(a, true, "refused: a band needs at least one row");
        return;
    }
    push_undo(a);
    memmove(&b->row[idx], &b->row[idx + 1], sizeof(band_row_t) * (size_t)(b->n - idx - 1));
    b->n--;
    if (a->sel[SCR_BANDS] >= rows_of(a))
        a->sel[SCR_BANDS] = rows_of(a) - 1;
    evaluate(a);
    say(a, false, "row deleted");
}
