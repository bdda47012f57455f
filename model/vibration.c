#include "vibration.h"

#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "objectives.h"

/* Standard errors of eps_PSD (issue 9): the delete-one-segment jackknife over
 * the Welch segments of the record (Thomson & Chave 1991, "Jackknifed error
 * estimates for spectra").  eps (eq. 13, MODEL.md §8-9) is recomputed M times,
 * each time from the levels A_f (and, for the baseline target, the target
 * A_ref, random too and from the same segments) averaged over all segments but
 * one; var = (M-1)/M sum (eps_(s) - mean)^2.
 * Why the jackknife rather than batch means: eq. 13 is a nonlinear function
 * (10 log10 of a mean, |.|, sgn) of the segment averages, so eps of a batch is
 * biased against eps of the record and the spread of batch values does not
 * scale to the record by 1/sqrt(B); a 2 s record has only 7 segments, too few
 * to form batches.  The jackknife linearizes the statistic around the
 * whole-record value and needs no batch size.  Why segments: they are the
 * units of the Welch average, the same time windows for every design on the
 * same excitation, so two designs pair segment by segment.  Half-overlapping
 * Hann segments correlate weakly (1/36 per bin, ~0.04 for a 5-bin band); the
 * jackknife treats them as independent, so its variance is multiplied by
 * Welch's (1967) correction, spectrum_jackknife_factor (1.08 here).
 * Measured (bench_psd_se, paper case, 3 designs, Gaussian): rms SE / seed sd =
 * 0.96-1.0 at 8 s (31 segments, 40 seeds), 1.0 at 4 s, 1.18 at 2 s (7
 * segments, 80 seeds: conservative, Efron-Stein); a segment bootstrap was
 * tried and overestimated more at 2 s (1.45 vs 1.34 on seeds 1-20). */

#define VIB_MAX_RHO 16

struct vibration {
    excitation_t *ex;
    bool has_target;
    psd_levels_t target;
    sim_stats_t target_stats;
    sim_tracking_t target_tracking; /* the baseline's run (zeros when the target is a file) */
    vib_record_t target_rec;        /* baseline target only (segments 0 for a file) */
    int nrho;
    double rho[VIB_MAX_RHO]; /* segment-lag correlations of one band's power */
};

void vib_record_free(vib_record_t *r)
{
    free(r->band);
    r->band = NULL;
    r->segments = r->points = 0;
}

void vib_result_free(vib_result_t *r)
{
    vib_record_free(&r->rec);
}

const excitation_t *vibration_excitation(const vibration_t *v)
{
    return v->ex;
}

const psd_levels_t *vibration_target(const vibration_t *v)
{
    return v->has_target ? &v->target : NULL;
}

const sim_stats_t *vibration_target_stats(const vibration_t *v)
{
    return &v->target_stats;
}

const sim_tracking_t *vibration_target_tracking(const vibration_t *v)
{
    return &v->target_tracking;
}

int vibration_target_warning(const case_t *c, const sim_tracking_t *t, char *buf, size_t n)
{
    char w[768];
    if (n > 0)
        buf[0] = '\0';
    if (!sim_tracking_warning(t, w, sizeof w))
        return 0;
    snprintf(buf, n, "PSD target (baseline design %s): %s", c->objectives.baseline, w);
    return 1;
}

/* Simulate, Welch, levels A_f; rec (may be NULL) gets the per-segment bands,
 * mount_peak and tracking (may be NULL) the top mount's peak deflection and
 * how well the rig carried out its command. */
static int run_record(const vibration_t *v, const case_t *c, const design_t *d, psd_levels_t *out,
                      spectrum_t *full, vib_record_t *rec, sim_stats_t *stats, double *mount_peak,
                      sim_tracking_t *tracking, err_t *e)
{
    if (rec)
        memset(rec, 0, sizeof *rec);
    sim_options_t o;
    simulate_default_options(c, SIM_RIG, &o);
    o.excitation = v->ex;
    /* the Welch input only: no page faults for the rest (rod_acc alone: psd
     * of the paper case at 32 s, 4 210 -> 2 670 page faults, ~10 us each here) */
    o.accelerations_only = true;
    o.rod_acc_only = c->spectrum.output != SPEC_OUT_ACTUATOR;
    o.check_stability = true; /* a ringing loop is no measurement of the design */
    sim_result_t r;
    int rc = simulate_run(c, d, &o, &r, e);
    if (stats)
        *stats = r.stats;
    if (mount_peak)
        *mount_peak = r.mount_peak;
    if (tracking)
        *tracking = r.tracking;
    if (rc) {
        sim_result_free(&r);
        return rc;
    }
    const double *sig = c->spectrum.output == SPEC_OUT_ACTUATOR ? r.act_acc : r.rod_acc;
    spectrum_t s;
    rc =
        rec ? spectrum_welch_segments(sig, r.n, o.out_rate, c->spectrum.segment,
                                      c->spectrum.overlap, &s, e)
            : spectrum_welch(sig, r.n, o.out_rate, c->spectrum.segment, c->spectrum.overlap, &s, e);
    sim_result_free(&r);
    if (rc)
        return rc;
    const objective_params_t *ob = &c->objectives;
    out->n = spectrum_band_levels(&s, ob->psd_f_lo, ob->psd_f_hi, ob->psd_f_step,
                                  c->spectrum.band_halfwidth, out->freq, out->db, VIB_MAX_POINTS);
    for (int i = 0; i < out->n; i++)
        if (!isfinite(out->db[i])) {
            rc = err_set(e, SO_ERR_INPUT,
                         "no spectrum bin within %g Hz of %g Hz (segment too short?)",
                         c->spectrum.band_halfwidth, out->freq[i]);
            break;
        }
    if (!rc && rec) {
        rec->band = malloc(sizeof(double) * (size_t)s.segments * (size_t)out->n);
        if (!rec->band)
            rc = err_set(e, SO_ERR_RUN, "out of memory");
        else {
            rec->segments = s.segments;
            rec->points =
                spectrum_segment_bands(&s, ob->psd_f_lo, ob->psd_f_hi, ob->psd_f_step,
                                       c->spectrum.band_halfwidth, rec->band, out->n, NULL);
            rec->var_factor = spectrum_jackknife_factor(v->rho, v->nrho, s.segments);
        }
    }
    if (full && !rc)
        *full = s;
    else
        spectrum_free(&s);
    return rc;
}

int vibration_levels(const vibration_t *v, const case_t *c, const design_t *d, psd_levels_t *out,
                     spectrum_t *full, sim_stats_t *stats, err_t *e)
{
    return run_record(v, c, d, out, full, NULL, stats, NULL, NULL, e);
}

double vibration_objective(const case_t *c, const psd_levels_t *a, const psd_levels_t *target)
{
    const objective_params_t *o = &c->objectives;
    return objectives_psd_sided(a->db, target->db, a->n, o->psd_f_hi - o->psd_f_lo, o->psd_tol,
                                o->psd_alpha, o->psd_norm, o->psd_sided);
}

/* A_f from the record's segments weighted by w (0 or 1: the jackknife's deletion). */
static void weighted_levels(const vib_record_t *r, const double *w, double *db)
{
    double wsum = 0;
    for (int s = 0; s < r->segments; s++)
        wsum += w[s];
    for (int i = 0; i < r->points; i++) {
        double sum = 0;
        for (int s = 0; s < r->segments; s++)
            sum += w[s] * r->band[(size_t)s * r->points + i];
        db[i] = 10.0 * log10(fmax(sum / wsum, 1e-300)); /* A_f, MODEL.md §8 */
    }
}

/* eq. 13 of record r with segment weights w, against the target with the same
 * weights (baseline: the same segments of the same excitation) or the fixed
 * file target. */
static double weighted_eps(const vibration_t *v, const case_t *c, const vib_record_t *r,
                           const double *w)
{
    psd_levels_t a, t;
    a.n = t.n = r->points;
    weighted_levels(r, w, a.db);
    if (v->target_rec.segments) {
        weighted_levels(&v->target_rec, w, t.db);
        for (int i = 0; i < t.n; i++)
            t.db[i] += c->objectives.psd_target_offset; /* as vibration_create */
    } else {
        memcpy(t.db, v->target.db, sizeof(double) * (size_t)t.n);
    }
    return vibration_objective(c, &a, &t);
}

static int check_record(const vibration_t *v, const vib_record_t *r, err_t *e)
{
    if (!v->has_target)
        return err_set(e, SO_ERR_INPUT, "eps_PSD needs a target spectrum");
    if (!r->band || r->segments < 2 || r->points != v->target.n)
        return err_set(e, SO_ERR_INPUT,
                       "a standard error needs a record of >= 2 Welch segments at the %d target "
                       "points (have %d segments, %d points)",
                       v->target.n, r->segments, r->points);
    if (v->target_rec.segments && v->target_rec.segments != r->segments)
        return err_set(e, SO_ERR_INPUT,
                       "record has %d segments, the target's %d: not the same excitation",
                       r->segments, v->target_rec.segments);
    return SO_OK;
}

/* Standard error of eps(a) - eps(b) (b NULL: of eps(a)). */
static int jackknife(const vibration_t *v, const case_t *c, const vib_record_t *a,
                     const vib_record_t *b, double *se, err_t *e)
{
    int rc = check_record(v, a, e);
    if (!rc && b) {
        rc = check_record(v, b, e);
        if (!rc && b->segments != a->segments)
            rc = err_set(e, SO_ERR_INPUT, "cannot pair records of %d and %d segments", a->segments,
                         b->segments);
    }
    if (rc)
        return rc;
    int m = a->segments;
    double *w = malloc(sizeof(double) * (size_t)m);
    if (!w)
        return err_set(e, SO_ERR_RUN, "out of memory");
    double *theta = malloc(sizeof(double) * (size_t)m);
    if (!theta) {
        free(w);
        return err_set(e, SO_ERR_RUN, "out of memory");
    }
    double mean = 0, ss = 0;
    for (int s = 0; s < m; s++) { /* delete segment s */
        for (int j = 0; j < m; j++)
            w[j] = j != s;
        theta[s] = weighted_eps(v, c, a, w) - (b ? weighted_eps(v, c, b, w) : 0.0);
        mean += theta[s] / m;
    }
    for (int s = 0; s < m; s++)
        ss += (theta[s] - mean) * (theta[s] - mean);
    *se = sqrt((m - 1.0) / m * ss * a->var_factor);
    free(theta);
    free(w);
    return SO_OK;
}

int vibration_record_segments(const case_t *c)
{
    return vibration_record_segments_at(c, c->excitation.record);
}

int vibration_record_segments_at(const case_t *c, double record_s)
{
    sim_options_t o;
    simulate_default_options(c, SIM_RIG, &o);
    o.t_end = o.t_record + record_s; /* the rig's run at that record (simulate_default_options) */
    return spectrum_welch_count(simulate_output_count(&o), c->spectrum.segment,
                                c->spectrum.overlap);
}

int vibration_eps_se(const vibration_t *v, const case_t *c, const vib_record_t *r, double *se,
                     err_t *e)
{
    return jackknife(v, c, r, NULL, se, e);
}

int vibration_paired_diff(const vibration_t *v, const case_t *c, const vib_result_t *a,
                          const vib_result_t *b, double *diff, double *se, err_t *e)
{
    int rc = jackknife(v, c, &a->rec, &b->rec, se, e);
    if (!rc)
        *diff = a->eps - b->eps;
    return rc;
}

int vibration_evaluate(const vibration_t *v, const case_t *c, const design_t *d, vib_result_t *out,
                       err_t *e)
{
    memset(out, 0, sizeof *out);
    out->eps = out->eps_se = NAN;
    int rc = run_record(v, c, d, &out->levels, NULL, &out->rec, &out->stats, &out->mount_peak,
                        &out->tracking, e);
    if (rc || !v->has_target)
        return rc;
    out->eps = vibration_objective(c, &out->levels, &v->target);
    if (out->rec.segments < 2)
        return SO_OK; /* one Welch segment: eps is defined, its standard error is not (NAN) */
    return vibration_eps_se(v, c, &out->rec, &out->eps_se, e);
}

int vibration_eps_psd(const vibration_t *v, const case_t *c, const design_t *d, double *eps,
                      psd_levels_t *levels, sim_stats_t *stats, err_t *e)
{
    if (!v->has_target)
        return err_set(e, SO_ERR_INPUT, "eps_PSD needs a target spectrum");
    psd_levels_t local, *lv = levels ? levels : &local;
    int rc = vibration_levels(v, c, d, lv, NULL, stats, e);
    if (rc)
        return rc;
    *eps = vibration_objective(c, lv, &v->target);
    return SO_OK;
}

int vibration_read_target(const case_t *c, const char *path, psd_levels_t *out, err_t *e)
{
    /* base/csv: regular files only, a size cap, finite numbers, lines of any
     * length; columns by name when the file has a header */
    csv_table_t *t;
    int rc = csv_table_read(path, &t, e);
    if (rc)
        return err_prefix(e, "target spectrum");
    static const char *const hz_names[] = {"frequency_Hz", "frequency", "freq", "f", "Hz", NULL};
    static const char *const db_names[] = {"level_dB", "level", "dB", "psd_dB", NULL};
    int jh = 0, jd = 1, n = csv_table_rows(t);
    if (csv_table_has_header(t) &&
        ((jh = csv_table_find(t, hz_names, e)) < 0 || (jd = csv_table_find(t, db_names, e)) < 0))
        rc = SO_ERR_INPUT;
    else if (csv_table_cols(t) < 2)
        rc = err_set(e, SO_ERR_INPUT, "%s: expected two columns, Hz and dB", path);
    double *hz = malloc(sizeof(double) * (size_t)(n ? n : 1));
    double *db = malloc(sizeof(double) * (size_t)(n ? n : 1));
    if (!rc && (!hz || !db))
        rc = err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    for (int i = 0; !rc && i < n; i++) {
        if ((rc = csv_table_number(t, i, jh, 0, &hz[i], e)) ||
            (rc = csv_table_number(t, i, jd, 0, &db[i], e)))
            break;
        if (i > 0 && !(hz[i] > hz[i - 1]))
            rc = err_set_at(e, SO_ERR_INPUT, path, csv_table_line(t, i), csv_table_name(t, jh),
                            "frequencies must increase");
    }
    const objective_params_t *o = &c->objectives;
    out->n = 0;
    for (double fq = o->psd_f_lo;
         !rc && fq <= o->psd_f_hi + 1e-9 * o->psd_f_step && out->n < VIB_MAX_POINTS;
         fq = o->psd_f_lo + out->n * o->psd_f_step) {
        if (n < 2 || fq < hz[0] - 1e-9 || fq > hz[n - 1] + 1e-9) {
            rc = err_set(e, SO_ERR_INPUT, "%s: does not cover %g Hz (needs %g..%g Hz)", path, fq,
                         o->psd_f_lo, o->psd_f_hi);
            break;
        }
        int k = 1;
        while (k < n - 1 && hz[k] < fq)
            k++;
        double w = (fq - hz[k - 1]) / (hz[k] - hz[k - 1]);
        out->freq[out->n] = fq;
        out->db[out->n++] = db[k - 1] + w * (db[k] - db[k - 1]);
    }
    free(hz);
    free(db);
    csv_table_free(t);
    return rc;
}

int vibration_create(const case_t *c, bool with_target, vibration_t **out, err_t *e)
{
    vibration_t *v = calloc(1, sizeof *v);
    if (!v)
        return err_set(e, SO_ERR_RUN, "out of memory");
    /* the command covers the run plus a margin for the output grid */
    int rc = excitation_create(&c->excitation,
                               c->excitation.transient + c->excitation.record + 0.01, &v->ex, e);
    if (rc)
        goto fail;
    /* bins per eq. 13 band, as spectrum_band_levels selects them at f_lo */
    int bins = 0, seg = c->spectrum.segment;
    for (int k = 0; k <= seg / 2; k++)
        bins += fabs(k * c->excitation.sample_rate / seg - c->objectives.psd_f_lo) <=
                c->spectrum.band_halfwidth + 1e-9;
    v->nrho = spectrum_overlap_rho(seg, c->spectrum.overlap, bins, v->rho, VIB_MAX_RHO);
    if (with_target) {
        const objective_params_t *o = &c->objectives;
        if (o->psd_target == PSD_TARGET_FILE) {
            rc = vibration_read_target(c, o->psd_target_file, &v->target, e);
        } else {
            int k = case_find_design(c, o->baseline);
            design_t d;
            if (k < 0) {
                rc =
                    err_set(e, SO_ERR_INPUT, "baseline design \"%s\" not in the case", o->baseline);
                goto fail;
            }
            if ((rc = case_design_from_levels(c, c->design[k].level, &d, e)))
                goto fail;
            rc = run_record(v, c, &d, &v->target, NULL, &v->target_rec, &v->target_stats, NULL,
                            &v->target_tracking, e);
            if (rc)
                err_prefix(e, "baseline design %s", o->baseline);
            for (int i = 0; !rc && i < v->target.n; i++)
                v->target.db[i] += o->psd_target_offset; /* Table 3: 3 dB lower */
        }
        if (rc)
            goto fail;
        v->has_target = true;
    }
    *out = v;
    return SO_OK;
fail:
    vibration_free(v);
    return rc;
}

void vibration_free(vibration_t *v)
{
    if (!v)
        return;
    excitation_free(v->ex);
    vib_record_free(&v->target_rec);
    free(v);
}
