#include "vibration.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "objectives.h"

struct vibration {
    excitation_t *ex;
    bool has_target;
    psd_levels_t target;
    sim_stats_t target_stats;
};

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

int vibration_levels(const vibration_t *v, const case_t *c, const design_t *d, psd_levels_t *out,
                     spectrum_t *full, sim_stats_t *stats, err_t *e)
{
    sim_options_t o;
    simulate_default_options(c, SIM_RIG, &o);
    o.excitation = v->ex;
    sim_result_t r;
    int rc = simulate_run(c, d, &o, &r, e);
    if (stats)
        *stats = r.stats;
    if (rc) {
        sim_result_free(&r);
        return rc;
    }
    const double *sig = c->spectrum.output == SPEC_OUT_ACTUATOR ? r.act_acc : r.rod_acc;
    spectrum_t s;
    rc = spectrum_welch(sig, r.n, o.out_rate, c->spectrum.segment, c->spectrum.overlap, &s, e);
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
    if (full && !rc)
        *full = s;
    else
        spectrum_free(&s);
    return rc;
}

double vibration_objective(const case_t *c, const psd_levels_t *a, const psd_levels_t *target)
{
    const objective_params_t *o = &c->objectives;
    return objectives_psd(a->db, target->db, a->n, o->psd_f_hi - o->psd_f_lo, o->psd_tol,
                          o->psd_alpha, o->psd_norm);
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
    FILE *f = fopen(path, "r");
    if (!f)
        return err_set(e, SO_ERR_INPUT, "target spectrum %s: cannot open: %s", path,
                       strerror(errno));
    double hz[4096], db[4096];
    int n = 0, line = 0, rc = SO_OK;
    char buf[512];
    while (fgets(buf, sizeof buf, f)) {
        line++;
        if (buf[0] == '#' || buf[0] == '\n')
            continue;
        double a, b;
        if (sscanf(buf, "%lf , %lf", &a, &b) != 2) {
            if (n == 0)
                continue; /* header */
            rc = err_set(e, SO_ERR_INPUT, "%s:%d: expected Hz,dB", path, line);
            goto cleanup;
        }
        if (n >= 4096 || (n > 0 && !(a > hz[n - 1]))) {
            rc = err_set(e, SO_ERR_INPUT, "%s:%d: frequencies must increase (at most 4096 rows)",
                         path, line);
            goto cleanup;
        }
        hz[n] = a;
        db[n++] = b;
    }
    const objective_params_t *o = &c->objectives;
    out->n = 0;
    for (double fq = o->psd_f_lo;
         fq <= o->psd_f_hi + 1e-9 * o->psd_f_step && out->n < VIB_MAX_POINTS;
         fq = o->psd_f_lo + out->n * o->psd_f_step) {
        if (n < 2 || fq < hz[0] - 1e-9 || fq > hz[n - 1] + 1e-9) {
            rc = err_set(e, SO_ERR_INPUT, "%s: does not cover %g Hz (needs %g..%g Hz)", path, fq,
                         o->psd_f_lo, o->psd_f_hi);
            goto cleanup;
        }
        int k = 1;
        while (k < n - 1 && hz[k] < fq)
            k++;
        double t = (fq - hz[k - 1]) / (hz[k] - hz[k - 1]);
        out->freq[out->n] = fq;
        out->db[out->n++] = db[k - 1] + t * (db[k] - db[k - 1]);
    }
cleanup:
    fclose(f);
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
            rc = vibration_levels(v, c, &d, &v->target, NULL, &v->target_stats, e);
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
    free(v);
}
