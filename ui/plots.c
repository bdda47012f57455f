#include "plots.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "damper.h"
#include "fatigue.h"
#include "fv_curve.h"
#include "plots_impl.h"
#include "units.h"

/* A range around [lo, hi] with a margin, never empty. */
void plots_pad(double *lo, double *hi)
{
    double span = *hi - *lo, mag = fmax(fabs(*lo), fabs(*hi));
    double m = fmax(0.05 * span, fmax(0.02 * mag, 1e-12));
    *lo -= m;
    *hi += m;
}

bool plots_ascii(const plot_t *p)
{
    return plot_mode(p) == PLOT_ASCII;
}

int plots_force_curve(const case_t *c, const design_t *d, double vmax, double *v, double *f, int n)
{
    damper_t *dm = NULL;
    damper_point_t *pt = n >= 2 ? malloc(sizeof *pt * (size_t)n) : NULL;
    bool *solved = n >= 2 ? malloc(sizeof *solved * (size_t)n) : NULL;
    int k = 0;
    if (pt && solved && evaluate_band_damper(c, d, &dm, NULL) == SO_OK) {
        fv_curve_sweep(dm, vmax, n, pt, solved, NULL); /* the failed points are left out */
        for (int i = 0; i < n; i++)
            if (solved[i]) {
                v[k] = pt[i].velocity;
                f[k++] = pt[i].force;
            }
    }
    damper_free(dm);
    free(pt);
    free(solved);
    return k;
}

double plots_band_vmax(const case_t *c)
{
    double v = 0;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < c->band[k].n; i++)
            v = fmax(v, c->band[k].row[i].velocity);
    return v > 0 ? PLOTS_ZOOM_MARGIN * v : plots_force_vmax(c);
}

/* The force plot's velocity half-range: the zoom's or the whole one. */
static double force_vmax(const plots_input_t *in)
{
    return in->zoom ? plots_band_vmax(in->c) : plots_force_vmax(in->c);
}

double plots_force_vmax(const case_t *c)
{
    double vmax = 2.0;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < c->band[k].n; i++)
            vmax = fmax(vmax, 1.05 * c->band[k].row[i].velocity);
    return vmax;
}

void plots_grow(double *lo, double *hi, const double *y, int n)
{
    for (int i = 0; i < n; i++)
        if (isfinite(y[i])) {
            *lo = fmin(*lo, y[i]);
            *hi = fmax(*hi, y[i]);
        }
}

/* One band's polyline of a quantity (signed: compression below zero). */
typedef enum { Q_MIN, Q_MAX, Q_NOM, Q_P5, Q_P95 } band_q_t;

static int band_line(const plots_input_t *in, int k, band_q_t q, double *x, double *y)
{
    const band_t *b = &in->c->band[k];
    double s = k == DIR_REBOUND ? 1 : -1;
    int n = 0;
    for (int i = 0; i < b->n; i++) {
        const band_row_t *r = &b->row[i];
        double v = q == Q_MIN ? r->fmin : q == Q_MAX ? r->fmax : q == Q_NOM ? r->fnom : NAN;
        if (q == Q_P5 || q == Q_P95) {
            if (!in->robust || i >= in->robust->n_band[k])
                continue;
            v = q == Q_P5 ? in->robust->f_p5[k][i] : in->robust->f_p95[k][i];
        }
        x[n] = s * r->velocity;
        y[n++] = s * v;
    }
    return n;
}

char plots_overlay_glyph(int i)
{
    static const char g[PLOTS_MAX_OVERLAY] = {'^', 'v', '%', '&'};
    return i >= 0 && i < PLOTS_MAX_OVERLAY ? g[i] : '?';
}

int plots_overlay_series(int i)
{
    return 6 + i; /* after the force plot's six */
}

void plots_design_name(const plots_input_t *in, const char *suffix, char *buf, size_t n)
{
    snprintf(buf, n, "design%s%s%s", in->d_name ? " " : "", in->d_name ? in->d_name : "", suffix);
}

void plots_ref_name(const plots_input_t *in, const char *suffix, char *buf, size_t n)
{
    snprintf(buf, n, "reference %s%s", in->ref_name ? in->ref_name : "", suffix);
}

int plots_overlay_count(const plots_input_t *in)
{
    return in->n_overlay < PLOTS_MAX_OVERLAY ? in->n_overlay : PLOTS_MAX_OVERLAY;
}

void plots_overlay_declare(plot_t *p, const plots_input_t *in)
{
    char name[PLOTS_NAME_BUF];
    for (int i = 0; i < in->n_overlay && i < PLOTS_MAX_OVERLAY; i++) {
        snprintf(name, sizeof name, "design %s", in->overlay_name[i] ? in->overlay_name[i] : "");
        plot_series(p, plots_overlay_series(i), name, plots_overlay_glyph(i));
        plot_series_marks(p, plots_overlay_series(i), true);
    }
}

/* The force plot's curves: the design, the reference and the overlays, on
 * N velocities each; counts in nf[], the y range grown to hold them. */
enum { FORCE_N = 161 };
typedef struct {
    double v[2 + PLOTS_MAX_OVERLAY][FORCE_N], f[2 + PLOTS_MAX_OVERLAY][FORCE_N];
    int n[2 + PLOTS_MAX_OVERLAY];
} force_curves_t;

static void force_curves(const plots_input_t *in, double vmax, force_curves_t *fc, double *lo,
                         double *hi)
{
    const design_t *d[2 + PLOTS_MAX_OVERLAY] = {in->d, in->ref};
    int m = 2;
    for (int i = 0; i < in->n_overlay && i < PLOTS_MAX_OVERLAY; i++)
        d[m++] = in->overlay[i];
    for (int k = 0; k < m; k++) {
        fc->n[k] = d[k] ? plots_force_curve(in->c, d[k], vmax, fc->v[k], fc->f[k], FORCE_N) : 0;
        plots_grow(lo, hi, fc->f[k], fc->n[k]);
    }
}

/* d's force at the sweep's n velocities over [-vmax, vmax] (NaN where a
 * point fails); the velocities into v when not NULL. */
static void force_grid(const case_t *c, const design_t *d, double vmax, int n, double *v, double *f)
{
    damper_t *dm = NULL;
    damper_point_t *pt = malloc(sizeof *pt * (size_t)n);
    bool *solved = malloc(sizeof *solved * (size_t)n);
    for (int i = 0; i < n; i++)
        f[i] = NAN;
    if (pt && solved && evaluate_band_damper(c, d, &dm, NULL) == SO_OK) {
        fv_curve_sweep(dm, vmax, n, pt, solved, NULL);
        for (int i = 0; i < n; i++) {
            f[i] = solved[i] ? pt[i].force : NAN;
            if (v)
                v[i] = pt[i].velocity;
        }
    }
    damper_free(dm);
    free(pt);
    free(solved);
}

/* The difference view of plots_force (in->ref set). */
static void force_difference(plot_t *p, const plots_input_t *in, force_curves_t *fc)
{
    double vmax = force_vmax(in), *fr = fc->f[1], lo = 0, hi = 0;
    int no = in->n_overlay < PLOTS_MAX_OVERLAY ? in->n_overlay : PLOTS_MAX_OVERLAY;
    force_grid(in->c, in->ref, vmax, FORCE_N, fc->v[0], fr);
    const design_t *d[1 + PLOTS_MAX_OVERLAY] = {in->d};
    for (int i = 0; i < no; i++)
        d[1 + i] = in->overlay[i];
    for (int k = 0; k < 1 + no; k++) {
        double *f = fc->f[k ? 1 + k : 0];
        force_grid(in->c, d[k], vmax, FORCE_N, NULL, f);
        for (int i = 0; i < FORCE_N; i++)
            f[i] -= fr[i]; /* NaN where either failed */
        plots_grow(&lo, &hi, f, FORCE_N);
    }
    /* the band and the out-of-band points less the reference's force there */
    eval_qs_t rq;
    bool have_rq = evaluate_quasi_static(in->c, in->ref, &rq, NULL) == SO_OK;
    double bx[DIR_COUNT][CASE_MAX_BAND_ROWS], by[3][DIR_COUNT][CASE_MAX_BAND_ROWS];
    for (int k = 0; have_rq && k < DIR_COUNT; k++) {
        double s = k == DIR_REBOUND ? 1 : -1;
        for (int i = 0; i < in->c->band[k].n && i < rq.n_band[k]; i++) {
            const band_row_t *r = &in->c->band[k].row[i];
            bx[k][i] = s * r->velocity;
            by[0][k][i] = s * (r->fmin - rq.band_force[k][i]);
            by[1][k][i] = s * (r->fnom - rq.band_force[k][i]);
            by[2][k][i] = s * (r->fmax - rq.band_force[k][i]);
        }
        for (int q = 0; q < 3; q++)
            plots_grow(&lo, &hi, by[q][k], rq.n_band[k]);
    }
    plots_pad(&lo, &hi);
    char name[PLOTS_NAME_BUF];
    snprintf(name, sizeof name, "force less the reference %s's (compression < 0)%s",
             in->ref_name ? in->ref_name : "", in->zoom ? ", band velocities" : "");
    plot_set_title(p, name);
    plot_set_labels(p, "v [m/s]", plots_ascii(p) ? "F - F_ref [N]" : "F − F_ref [N]");
    plot_set_range(p, -vmax, vmax, lo, hi);
    plot_set_grid(p, in->grid);
    plots_design_name(in, "", name, sizeof name);
    plot_series(p, 0, name, '*');
    plot_series(p, 1, "band min/max", '+');
    plot_series_marks(p, 1, true);
    plot_series(p, 2, "nominal", 'x');
    plots_ref_name(in, " (0)", name, sizeof name);
    plot_series(p, PLOTS_REF_SERIES, name, PLOTS_REF_GLYPH);
    plot_series_marks(p, PLOTS_REF_SERIES, true);
    plots_overlay_declare(p, in);
    double zx[2] = {-vmax, vmax}, zy[2] = {0, 0};
    plot_line(p, PLOTS_REF_SERIES, zx, zy, 2);
    for (int k = 0; have_rq && k < DIR_COUNT; k++) {
        plot_line(p, 1, bx[k], by[0][k], rq.n_band[k]);
        plot_line(p, 1, bx[k], by[2][k], rq.n_band[k]);
    }
    for (int i = 0; i < no; i++)
        plot_line(p, plots_overlay_series(i), fc->v[0], fc->f[2 + i], FORCE_N);
    plot_line(p, 0, fc->v[0], fc->f[0], FORCE_N);
    for (int k = 0; have_rq && k < DIR_COUNT; k++)
        plot_points(p, 2, bx[k], by[1][k], rq.n_band[k]);
}

/* The force plot's series: the design, the band, its nominal, the
 * reference (when drawn), the out-of-band marks, the envelope, the overlays. */
static void force_series(plot_t *p, const plots_input_t *in, int nr)
{
    char name[PLOTS_NAME_BUF];
    plots_design_name(in, "", name, sizeof name);
    plot_series(p, 0, name, '*');
    /* the band and the reference carry their glyphs on their lines: in
     * braille they are not told apart from the design by colour alone */
    plot_series(p, 1, "band min/max", '+');
    plot_series_marks(p, 1, true);
    plot_series(p, 2, "nominal", 'x');
    plots_ref_name(in, "", name, sizeof name);
    if (nr) {
        plot_series(p, PLOTS_REF_SERIES, name, PLOTS_REF_GLYPH);
        plot_series_marks(p, PLOTS_REF_SERIES, true);
    }
    int out = 0; /* the legend names the marks only when there are some */
    for (int k = 0; in->qs && k < DIR_COUNT; k++)
        for (int i = 0; i < in->c->band[k].n && i < in->qs->n_band[k]; i++)
            out += !in->qs->in_band[k][i];
    if (out)
        plot_series(p, 4, "out of band", '!');
    if (in->robust)
        plot_series(p, 5, "P5-P95 (scatter)", ':');
    plots_overlay_declare(p, in);
}

void plots_force(plot_t *p, const plots_input_t *in)
{
    double vmax = force_vmax(in);
    force_curves_t *fc = malloc(sizeof *fc);
    if (!fc) {
        plot_set_note(p, "out of memory");
        return;
    }
    if (in->difference && in->ref) {
        force_difference(p, in, fc);
        free(fc);
        return;
    }
    /* the y-range holds the designs, the reference, the band and the
     * envelope: the band is never clipped when the design misses it */
    double lo = 0, hi = 0, bx[CASE_MAX_BAND_ROWS], by[CASE_MAX_BAND_ROWS];
    force_curves(in, vmax, fc, &lo, &hi);
    int n = fc->n[0], nr = fc->n[1];
    for (int k = 0; k < DIR_COUNT; k++)
        for (band_q_t q = Q_MIN; q <= Q_P95; q++)
            plots_grow(&lo, &hi, by, band_line(in, k, q, bx, by));
    plots_pad(&lo, &hi);
    plot_set_title(p, in->zoom ? "damping force vs rod velocity (compression < 0), band velocities"
                               : "damping force vs rod velocity (compression < 0)");
    plot_set_labels(p, "v [m/s]", "F [N]");
    plot_set_range(p, -vmax, vmax, lo, hi);
    plot_set_grid(p, in->grid);
    force_series(p, in, nr);
    /* drawing order: the reference and the band under the designs, the
     * nominal points and the out-of-band marks over them */
    if (nr)
        plot_line(p, PLOTS_REF_SERIES, fc->v[1], fc->f[1], nr);
    for (int k = 0; k < DIR_COUNT; k++) {
        int m = band_line(in, k, Q_MIN, bx, by);
        plot_line(p, 1, bx, by, m);
        m = band_line(in, k, Q_MAX, bx, by);
        plot_line(p, 1, bx, by, m);
        if (in->robust) {
            m = band_line(in, k, Q_P5, bx, by);
            plot_line(p, 5, bx, by, m);
            m = band_line(in, k, Q_P95, bx, by);
            plot_line(p, 5, bx, by, m);
        }
    }
    for (int i = 0; i < in->n_overlay && i < PLOTS_MAX_OVERLAY; i++)
        plot_line(p, plots_overlay_series(i), fc->v[2 + i], fc->f[2 + i], fc->n[2 + i]);
    plot_line(p, 0, fc->v[0], fc->f[0], n);
    for (int k = 0; k < DIR_COUNT; k++) {
        int m = band_line(in, k, Q_NOM, bx, by);
        plot_points(p, 2, bx, by, m);
    }
    for (int k = 0; in->qs && k < DIR_COUNT; k++) {
        double s = k == DIR_REBOUND ? 1 : -1;
        for (int i = 0; i < in->c->band[k].n && i < in->qs->n_band[k]; i++)
            if (!in->qs->in_band[k][i])
                plot_mark(p, 4, s * in->c->band[k].row[i].velocity, s * in->qs->band_force[k][i],
                          '!');
    }
    free(fc);
}
const char *plots_objective_name(int m, int i)
{
    return plots_objective_label(m, i, false);
}

const char *plots_objective_label(int m, int i, bool yield)
{
    static const char *const name3[3] = {"eps_DF", "eps_PSD", "eps_S"};
    static const char *const name2[2] = {"eps_DF", "eps_S"};
    if (yield && i % m == 0)
        return "1-yield";
    return m == 3 ? name3[i % 3] : name2[i % 2];
}

void plots_front(plot_t *p, int m, int n, const double *f, int i0, int i1, int sel, bool grid)
{
    plots_front_of(p, m, n, f, i0, i1, sel, grid, false);
}

void plots_front_of(plot_t *p, int m, int n, const double *f, int i0, int i1, int sel, bool grid,
                    bool yield)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, zmid = 0;
    int third = 3 - i0 - i1;
    for (int i = 0; i < n; i++) {
        x0 = fmin(x0, f[i * m + i0]);
        x1 = fmax(x1, f[i * m + i0]);
        y0 = fmin(y0, f[i * m + i1]);
        y1 = fmax(y1, f[i * m + i1]);
        zmid += m == 3 ? f[i * m + third] / n : 0;
    }
    if (n == 0)
        x0 = y0 = 0, x1 = y1 = 1;
    plots_pad(&x0, &x1);
    plots_pad(&y0, &y1);
    plot_set_labels(p, plots_objective_label(m, i0, yield), plots_objective_label(m, i1, yield));
    plot_set_range(p, x0, x1, y0, y1);
    plot_set_grid(p, grid);
    char lo[48], hi[48];
    if (m == 3) { /* the third objective as colour and glyph */
        snprintf(lo, sizeof lo, "%s low", plots_objective_label(m, third, yield));
        snprintf(hi, sizeof hi, "%s high", plots_objective_label(m, third, yield));
    } else {
        snprintf(lo, sizeof lo, "front");
        hi[0] = '\0';
    }
    plot_series(p, 0, lo, 'o');
    plot_series(p, 1, hi, 'x');
    if (sel >= 0 && sel < n)
        plot_series(p, 2, "selected", '@');
    for (int i = 0; i < n; i++) {
        double px = f[i * m + i0], py = f[i * m + i1];
        plot_points(p, m == 3 && f[i * m + third] > zmid ? 1 : 0, &px, &py, 1);
    }
    if (sel >= 0 && sel < n)
        plot_mark(p, 2, f[sel * m + i0], f[sel * m + i1], '@');
}

void plots_front_mark(plot_t *p, int m, const double *f, int i0, int i1, int id, const char *name,
                      char glyph)
{
    if (id < 3 || id >= PLOT_MAX_SERIES || i0 >= m || i1 >= m)
        return;
    plot_series(p, id, name, glyph);
    plot_mark(p, id, f[i0], f[i1], glyph);
}
