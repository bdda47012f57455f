/* plots_more — the plots of a design besides the force plot (plots.h):
 * the PSD against the target, the stress and the s-N plots. */
#include "plots.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "damper.h"
#include "fatigue.h"
#include "plots_impl.h"
#include "units.h"

/* Spectrum l less r, in dB, into out; NULL when either is missing or their
 * frequencies differ (they are the same case's bands). */
static const psd_levels_t *less_ref(const psd_levels_t *l, const psd_levels_t *r, psd_levels_t *out)
{
    if (!l || !r || l->n <= 0 || l->n != r->n)
        return NULL;
    for (int i = 0; i < l->n; i++) {
        if (fabs(l->freq[i] - r->freq[i]) > 1e-9 * fmax(1.0, fabs(r->freq[i])))
            return NULL;
        out->freq[i] = l->freq[i];
        out->db[i] = l->db[i] - r->db[i];
    }
    out->n = l->n;
    return out;
}

/* The PSD plot's spectra: as given, or (difference) less the reference's. */
typedef struct {
    const psd_levels_t *l, *t, *r, *o[PLOTS_MAX_OVERLAY];
    psd_levels_t dl, dt, dr, dov[PLOTS_MAX_OVERLAY]; /* the difference view's */
    bool diff;
} psd_curves_t;

static void psd_curves(const plots_input_t *in, psd_curves_t *pc)
{
    int no = plots_overlay_count(in);
    pc->l = in->levels;
    pc->t = in->target;
    pc->r = in->ref_levels && in->ref_levels->n > 0 ? in->ref_levels : NULL;
    for (int i = 0; i < no; i++)
        pc->o[i] = in->overlay_levels[i];
    pc->diff = in->difference && pc->r;
    if (!pc->diff)
        return;
    pc->l = less_ref(pc->l, pc->r, &pc->dl);
    pc->t = less_ref(pc->t, pc->r, &pc->dt);
    for (int i = 0; i < no; i++)
        pc->o[i] = less_ref(pc->o[i], pc->r, &pc->dov[i]);
    pc->r = less_ref(pc->r, pc->r, &pc->dr); /* the zero line */
}

/* The PSD plot's title, labels, legend and note. */
static void psd_frame(plot_t *p, const plots_input_t *in, const psd_curves_t *pc)
{
    char name[PLOTS_NAME_BUF];
    bool a = plots_ascii(p);
    if (pc->diff) {
        snprintf(name, sizeof name, "rod acceleration A_f less the reference %s's",
                 in->ref_name ? in->ref_name : "");
        plot_set_title(p, name);
        plot_set_labels(p, "f [Hz]", a ? "L - L_ref [dB]" : "L − L_ref [dB]");
    } else {
        plot_set_title(p, "rod acceleration A_f vs target (eq. 13)");
        plot_set_labels(p, "f [Hz]", a ? "L [dB re 1 (m/s^2)^2/Hz]" : "L [dB re 1 (m/s²)²/Hz]");
    }
    plot_set_grid(p, in->grid);
    /* a stale curve is shown as what it is: the previous design's */
    plots_design_name(in, "", name, sizeof name);
    plot_series(p, 0, in->psd_stale ? "previous design" : name, in->psd_stale ? '.' : '*');
    plot_series(p, 1, "target", '+');
    if (in->ref) { /* declared while its spectrum computes: the legend names it */
        plots_ref_name(in, pc->diff ? " (0)" : "", name, sizeof name);
        plot_series(p, PLOTS_REF_SERIES, name, PLOTS_REF_GLYPH);
        plot_series_marks(p, PLOTS_REF_SERIES, true);
    }
    plots_overlay_declare(p, in);
    if (in->psd_stale)
        plot_set_note(p, a ? "eps_PSD computing..." : "ε_PSD computing…");
    else if (in->psd_failed)
        plot_set_note(p, "simulation failed");
    else if (in->difference && !pc->diff)
        plot_set_note(p, a ? "L - L_ref: the reference's spectrum computing..."
                           : "L − L_ref: the reference's spectrum computing…");
}

void plots_psd(plot_t *p, const plots_input_t *in)
{
    psd_curves_t *pc = malloc(sizeof *pc);
    if (!pc) {
        plot_set_note(p, "out of memory");
        return;
    }
    psd_curves(in, pc);
    psd_frame(p, in, pc);
    int no = plots_overlay_count(in);
    const psd_levels_t *all[3 + PLOTS_MAX_OVERLAY] = {pc->l, pc->t, pc->r};
    for (int i = 0; i < no; i++)
        all[3 + i] = pc->o[i];
    double f0 = in->c->objectives.psd_f_lo, f1 = in->c->objectives.psd_f_hi;
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 3 + no - 1; k >= 0; k--) /* the frequencies of the design's, else any */
        if (all[k] && all[k]->n > 0) {
            plots_grow(&lo, &hi, all[k]->db, all[k]->n);
            f0 = all[k]->freq[0];
            f1 = all[k]->freq[all[k]->n - 1];
        }
    if (!(hi >= lo)) {
        lo = -30;
        hi = 10;
    }
    plots_pad(&lo, &hi);
    plot_set_range(p, f0, f1, lo, hi);
    /* the target and the reference under the designs, the design on top */
    static const int series[3] = {0, 1, PLOTS_REF_SERIES};
    for (int k = 1; k < 3 + no; k++) {
        int id = k < 3 ? series[k] : plots_overlay_series(k - 3);
        if (all[k] && all[k]->n > 0)
            plot_line(p, id, all[k]->freq, all[k]->db, all[k]->n);
    }
    if (pc->l && pc->l->n > 0)
        plot_line(p, 0, pc->l->freq, pc->l->db, pc->l->n);
    free(pc);
}

double plots_stress_vmax(const case_t *c)
{
    double vmax = plots_force_vmax(c);
    for (int i = 0; i < c->objectives.n_stress_v; i++)
        vmax = fmax(vmax, c->objectives.stress_velocity[i]);
    return vmax;
}

/* The critical disc stress of d's valve k (0 rebound, 1 compression) on n
 * speeds 0..vmax (NaN where it fails); the highest into *hi. */
static void stress_curve(const case_t *c, const design_t *d, int k, double vmax, double *v,
                         double *s, int n, double *hi)
{
    damper_t *dm = NULL;
    int ok = damper_create(c, d, &dm, NULL) == SO_OK;
    for (int i = 0; i < n; i++) {
        damper_point_t q;
        v[i] = vmax * i / (n - 1);
        s[i] =
            !ok || damper_quasi_static(dm, k ? -v[i] : v[i], &q, NULL) ? NAN : q.net.stress / MPA;
        if (isfinite(s[i]))
            *hi = fmax(*hi, s[i]);
    }
    damper_free(dm);
}

/* The designs drawn beside the design on the stress and s-N plots: the
 * reference (series ref_id, its glyph), then the overlays; their count. */
typedef struct {
    const design_t *d;
    char name[PLOTS_NAME_BUF];
    int id;
    char glyph;
} other_t;

static int others(const plots_input_t *in, int ref_id, other_t *o)
{
    int n = 0;
    if (in->ref) {
        o[n] = (other_t){in->ref, "", ref_id, PLOTS_REF_GLYPH};
        plots_ref_name(in, "", o[n].name, sizeof o[n].name);
        n++;
    }
    for (int i = 0; i < plots_overlay_count(in); i++) {
        o[n] = (other_t){in->overlay[i], "", plots_overlay_series(i), plots_overlay_glyph(i)};
        snprintf(o[n].name, sizeof o[n].name, "design %s",
                 in->overlay_name[i] ? in->overlay_name[i] : "");
        n++;
    }
    return n;
}

/* The highest speed eq. 14 uses (its point on the stress plot). */
static double stress_vtop(const case_t *c)
{
    double vtop = 0;
    for (int i = 0; i < c->objectives.n_stress_v; i++)
        vtop = fmax(vtop, c->objectives.stress_velocity[i]);
    return vtop;
}

/* The endurance line's series: 10 (brown, solid), one no other plot's
 * design, band or reference takes (the reference is PLOTS_REF_SERIES, as on
 * every plot: a picture draws it in the reference's vermillion dash-dot). */
enum { STRESS_N = 51, STRESS_ENDURANCE = 10 };

void plots_stress(plot_t *p, const plots_input_t *in)
{
    /* the speeds eq. 14 uses are all on it (2.5 m/s in the paper's case) */
    double vmax = plots_stress_vmax(in->c), v[STRESS_N], s[2][STRESS_N];
    double os[1 + PLOTS_MAX_OVERLAY][2][STRESS_N];
    double allow = in->c->constraints.max_stress / MPA, endur = in->c->sn.endurance_stress / MPA;
    plot_set_title(p, "critical disc stress vs rod speed");
    plot_set_labels(p, "|v| [m/s]", plots_ascii(p) ? "sigma [MPa]" : "σ [MPa]");
    plot_set_grid(p, in->grid);
    other_t o[1 + PLOTS_MAX_OVERLAY];
    int no = others(in, PLOTS_REF_SERIES, o);
    char name[PLOTS_NAME_BUF];
    /* with others the valves say whose they are */
    if (no)
        plots_design_name(in, " rebound", name, sizeof name);
    plot_series(p, 0, no ? name : "rebound", '*');
    if (no)
        plots_design_name(in, " compression", name, sizeof name);
    plot_series(p, 1, no ? name : "compression", 'x');
    plot_series(p, 2, "allowable", '=');
    plot_series(p, STRESS_ENDURANCE, "endurance", '-');
    double hi = fmax(allow, endur), vtop = stress_vtop(in->c);
    for (int k = 0; k < 2; k++)
        stress_curve(in->c, in->d, k, vmax, v, s[k], STRESS_N, &hi);
    for (int i = 0; i < no; i++) { /* both valves of each, one series */
        plot_series(p, o[i].id, o[i].name, o[i].glyph);
        plot_series_marks(p, o[i].id, true);
        for (int k = 0; k < 2; k++)
            stress_curve(in->c, o[i].d, k, vmax, v, os[i][k], STRESS_N, &hi);
    }
    bool eq14 = in->qs && isfinite(in->qs->critical_stress);
    if (eq14) { /* eq. 14's point, as Design quotes it */
        snprintf(name, sizeof name, "eq. 14: %.0f MPa at %.3g m/s", in->qs->critical_stress / MPA,
                 vtop);
        plot_series(p, 4, name, '@');
        hi = fmax(hi, in->qs->critical_stress / MPA);
    }
    plot_set_range(p, 0, vmax, 0, hi * 1.08);
    double ax[2] = {0, vmax}, ay[2] = {allow, allow}, ey[2] = {endur, endur};
    plot_line(p, 2, ax, ay, 2);
    plot_line(p, STRESS_ENDURANCE, ax, ey, 2);
    for (int i = no - 1; i >= 0; i--) /* the reference lowest */
        for (int k = 0; k < 2; k++)
            plot_line(p, o[i].id, v, os[i][k], STRESS_N);
    plot_line(p, 0, v, s[0], STRESS_N);
    plot_line(p, 1, v, s[1], STRESS_N);
    if (eq14)
        plot_mark(p, 4, vtop, in->qs->critical_stress / MPA, '@');
}

/* The s-N curve of the case: n points (log10 life, MPa). */
static int sn_curve(const sn_curve_t *sn, double *x, double *y, int max)
{
    int n = 0;
    for (int i = 0; i < max; i++) {
        double sig = sn->endurance_stress * (1.0 + 0.8 * i / (max - 1.0));
        double life = fatigue_life(sn, sig);
        if (!isfinite(life))
            continue;
        x[n] = log10(life);
        y[n++] = sig / MPA;
    }
    return n;
}

/* The s-N plot's x axis (log10 N): 10^3..10^9 unless a life lies outside.
 * An infinite life is drawn at the right edge (less SN_EDGE), a finite
 * one where it is: the axis reaches below the shortest and past the
 * longest life and N_D by SN_MARGIN, to whole decades, so that no finite
 * life is drawn at the edge an infinite one is (a 401-cycle design was
 * named and not drawn; 10^8.97 was drawn at 10^8.95 as if infinite). */
enum { SN_X_LO = 3, SN_X_HI = 9 };
#define SN_MARGIN 0.25
#define SN_EDGE   0.05

typedef struct {
    double lo, hi; /* the finite lives' log10 range, N_D's included */
} sn_span_t;

static void sn_span_add(sn_span_t *s, double life)
{
    if (isfinite(life) && life > 0) {
        s->lo = fmin(s->lo, log10(life));
        s->hi = fmax(s->hi, log10(life));
    }
}

static void sn_axis(const sn_span_t *s, double *x0, double *x1)
{
    *x0 = fmin(SN_X_LO, floor(s->lo - SN_MARGIN));
    *x1 = fmax(SN_X_HI, ceil(s->hi + SN_MARGIN));
}

/* A life on the s-N plot's axis ending at x1. */
static double sn_x(double life, double x1)
{
    /* an infinite life at the edge; none (0, NaN: no stress solved) not drawn */
    return isinf(life) && life > 0 ? x1 - SN_EDGE : life > 0 ? log10(life) : NAN;
}

void plots_sn(plot_t *p, const plots_input_t *in)
{
    const sn_curve_t *sn = &in->c->sn;
    double x[60], y[60], lo = sn->endurance_stress * 0.8 / MPA,
                         hi = sn->endurance_stress * 1.9 / MPA;
    int n = sn_curve(sn, x, y, 60);
    sn_span_t span = {INFINITY, -INFINITY};
    sn_span_add(&span, sn->endurance_cycles);
    for (int i = 0; i < n; i++) /* a table's curve may go past N_D */
        span.hi = fmax(span.hi, x[i]);
    plot_set_title(p, "s-N curve with the design's critical disc");
    plot_set_labels(p, "log10 N [cycles]", plots_ascii(p) ? "sigma [MPa]" : "σ [MPa]");
    plot_set_grid(p, in->grid);
    plot_series(p, 0, "s-N", '*');
    plot_series(p, 1, "endurance", '-');
    char name[PLOTS_NAME_BUF];
    if (in->qs) {
        plots_design_name(in, isfinite(in->qs->life) ? "" : " (endurance: right edge)", name,
                          sizeof name);
        plot_series(p, 2, name, '@');
        lo = fmin(lo, 0.95 * in->qs->critical_stress / MPA);
        hi = fmax(hi, 1.05 * in->qs->critical_stress / MPA);
        sn_span_add(&span, in->qs->life);
    }
    /* the reference's and the overlays' critical discs, each its glyph */
    other_t o[1 + PLOTS_MAX_OVERLAY];
    double olife[1 + PLOTS_MAX_OVERLAY], oy[1 + PLOTS_MAX_OVERLAY];
    int no = others(in, PLOTS_REF_SERIES, o);
    for (int i = 0; i < no; i++) {
        eval_qs_t q;
        olife[i] = oy[i] = NAN;
        if (evaluate_quasi_static(in->c, o[i].d, &q, NULL) != SO_OK)
            continue;
        snprintf(name, sizeof name, "%s%s", o[i].name, isfinite(q.life) ? "" : " (endurance)");
        plot_series(p, o[i].id, name, o[i].glyph);
        olife[i] = q.life;
        oy[i] = q.critical_stress / MPA;
        lo = fmin(lo, 0.95 * oy[i]);
        hi = fmax(hi, 1.05 * oy[i]);
        sn_span_add(&span, q.life);
    }
    double x0, x1;
    sn_axis(&span, &x0, &x1);
    plot_set_range(p, x0, x1, lo, hi);
    double ex[2] = {log10(sn->endurance_cycles), x1}, ey[2];
    ey[0] = ey[1] = sn->endurance_stress / MPA;
    plot_line(p, 1, ex, ey, 2);
    plot_line(p, 0, x, y, n);
    for (int i = 0; i < no; i++)
        if (isfinite(oy[i]))
            plot_mark(p, o[i].id, sn_x(olife[i], x1), oy[i], o[i].glyph);
    if (in->qs)
        plot_mark(p, 2, sn_x(in->qs->life, x1), in->qs->critical_stress / MPA, '@');
}
