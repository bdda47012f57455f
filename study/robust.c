/* robust — the Monte Carlo run (robust_run, robust.h); the module's other
 * seams are in robust_sample.c, robust_yield.c, robust_sobol.c and
 * robust_sens.c (robust_impl.h lists them). */
#include "robust.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pool.h"

typedef struct {
    const case_t *c;
    const design_t *d;
    uint64_t seed;
    eval_qs_t *res;
    unsigned char *ok, *clipped; /* clipped: robust_sample's bits */
    case_t **scratch;            /* one per worker: case_t is large, not on a thread's stack */
    void (*progress)(void *arg); /* after each sample (may be NULL) */
    void *progress_arg;
} mc_t;

/* The Monte Carlo reports the critical stress and the life, which read the
 * highest stress velocity alone (paper §6, evaluate_stress_verdict); eq. 14's
 * other velocities feed eps_S only, which it does not report: they are
 * skipped (3 of the paper case's 18 operating points per sample). */
static void top_stress_only(case_t *cs)
{
    objective_params_t *o = &cs->objectives;
    int top = 0;
    for (int i = 1; i < o->n_stress_v; i++)
        if (o->stress_velocity[i] > o->stress_velocity[top])
            top = i;
    if (o->n_stress_v > 1) {
        o->stress_velocity[0] = o->stress_velocity[top];
        o->n_stress_v = 1;
    }
}

/* Sample i, stored at i (the pool's contract: any thread count, same bits). */
static void mc_one(void *arg, int worker, long i)
{
    const mc_t *m = arg;
    case_t *cs = m->scratch[worker];
    design_t ds;
    double scale[DIR_COUNT];
    m->clipped[i] = (unsigned char)robust_sample(m->c, m->d, m->seed, i, cs, &ds, scale);
    top_stress_only(cs);
    m->ok[i] = robust_evaluate(cs, &ds, scale, &m->res[i], NULL) == SO_OK;
    if (m->progress)
        m->progress(m->progress_arg);
}

void robust_wilson(long in, long n, double z, double *lo, double *hi)
{
    /* E. B. Wilson, "Probable inference, the law of succession, and
     * statistical inference", JASA 22 (1927) 209-212 */
    double N = (double)n, p = (double)in / N, z2n = z * z / N;
    double mid = (p + z2n / 2) / (1 + z2n);
    double half = z / (1 + z2n) * sqrt(p * (1 - p) / N + z2n / (4 * N));
    *lo = fmax(0.0, mid - half);
    *hi = fmin(1.0, mid + half);
}

/* GSL's interpolated quantile, (1 - d) v[i] + d v[i + 1] at i + d = p (n - 1),
 * except where a neighbour is infinite (a life below the endurance limit):
 * GSL's 0 * inf made "-nan cycles" whenever p (n - 1) was whole, as at
 * 1001 samples (found by review).  A weight on an infinite neighbour gives
 * infinity; none (d = 0) the sample itself. */
static double quantile(double *v, long n, double p)
{
    gsl_sort(v, 1, (size_t)n);
    double at = p * (double)(n - 1);
    long i = (long)floor(at);
    if (i >= n - 1 || at == (double)i)
        return v[i < n - 1 ? i : n - 1];
    if (isinf(v[i]) || isinf(v[i + 1]))
        return isinf(v[i]) ? v[i] : v[i + 1];
    return gsl_stats_quantile_from_sorted_data(v, 1, (size_t)n, p);
}

/* The band statistics of the evaluated samples (v: n doubles of scratch). */
static void band_stats(const case_t *c, const mc_t *m, long n, long good, double *v,
                       robust_result_t *r)
{
    double worst = -1.0;
    for (int k = 0; k < DIR_COUNT; k++) {
        r->n_band[k] = c->band[k].n;
        for (int b = 0; b < c->band[k].n; b++) {
            long k_out = 0, j = 0;
            for (long i = 0; i < n; i++)
                if (m->ok[i]) {
                    v[j++] = m->res[i].band_force[k][b];
                    k_out += !m->res[i].in_band[k][b];
                }
            /* a sample the model cannot evaluate counts as out */
            r->p_out[k][b] = (double)(k_out + (n - good)) / (double)n;
            r->f_p5[k][b] = quantile(v, j, 0.05);
            r->f_p50[k][b] = quantile(v, j, 0.50);
            r->f_p95[k][b] = quantile(v, j, 0.95);
            if (r->p_out[k][b] > worst) {
                worst = r->p_out[k][b];
                r->worst_dir = k;
                r->worst_row = b;
            }
        }
    }
}

/* Yield, band statistics, P95 stress and P5 life of the n samples. */
static int summarize(const case_t *c, const mc_t *m, long n, double *v, robust_result_t *r,
                     err_t *e)
{
    long good = 0, in = 0;
    for (long i = 0; i < n; i++) {
        good += m->ok[i];
        in += m->ok[i] && m->res[i].n_out_of_band == 0;
    }
    r->samples = n;
    r->failed = n - good;
    /* a sample the model cannot evaluate counts against the yield */
    r->yield = (double)in / (double)n;
    r->yield_se = sqrt(r->yield * (1.0 - r->yield) / (double)(n - 1));
    robust_wilson(in, n, ROBUST_Z95, &r->yield_lo, &r->yield_hi);
    if (good == 0)
        return err_set(e, SO_ERR_RUN, "no sample could be evaluated");
    band_stats(c, m, n, good, v, r);
    long j = 0;
    for (long i = 0; i < n; i++)
        if (m->ok[i])
            v[j++] = m->res[i].critical_stress;
    r->stress_p95 = quantile(v, j, 0.95);
    j = 0;
    for (long i = 0; i < n; i++)
        if (m->ok[i])
            v[j++] = m->res[i].life;
    r->life_p5 = quantile(v, j, 0.05);
    for (int k = 0; k < DIR_COUNT; k++) { /* the preload below 0: stated and counted */
        r->preload_below_zero[k] =
            robust_below_zero(&c->tolerances.p[TOL_PRELOAD], c->valve[k].preload);
        for (long i = 0; i < n; i++)
            r->preload_clipped[k] += (m->clipped[i] >> k) & 1;
    }
    return SO_OK;
}

int robust_run(const case_t *c, const design_t *d, const robust_options_t *o, robust_result_t *r,
               err_t *e)
{
    return robust_run_progress(c, d, o, NULL, NULL, r, e);
}

int robust_run_progress(const case_t *c, const design_t *d, const robust_options_t *o,
                        void (*progress)(void *arg), void *arg, robust_result_t *r, err_t *e)
{
    memset(r, 0, sizeof *r);
    long n = o->samples;
    if (n < 2 || n > 100000000L)
        return err_set(e, SO_ERR_INPUT, "samples %ld out of range (allowed 2..100000000)", n);
    opt_pool_t *pool = NULL;
    int rc = opt_pool_create(o->threads, &pool, e);
    if (rc)
        return rc;
    /* the pool wakes workers 0..min(n, threads) - 1 only */
    int nw = opt_pool_threads(pool) < n ? opt_pool_threads(pool) : (int)n;
    mc_t m = {c,
              d,
              o->seed,
              malloc(sizeof(eval_qs_t) * (size_t)n),
              calloc((size_t)n, 1),
              calloc((size_t)n, 1),
              calloc((size_t)nw, sizeof(case_t *)),
              progress,
              arg};
    double *v = malloc(sizeof(double) * (size_t)n);
    for (int w = 0; m.scratch && w < nw && (m.scratch[w] = malloc(sizeof(case_t))); w++)
        ;
    if (!m.res || !m.ok || !m.clipped || !v || !m.scratch || !m.scratch[nw - 1]) {
        rc = err_set(e, SO_ERR_RUN, "out of memory for %ld samples", n);
        goto cleanup;
    }
    opt_pool_for(pool, n, mc_one, &m);
    rc = summarize(c, &m, n, v, r, e);
cleanup:
    for (int w = 0; m.scratch && w < nw; w++)
        free(m.scratch[w]);
    free(m.scratch);
    free(m.res);
    free(m.ok);
    free(m.clipped);
    free(v);
    opt_pool_free(pool);
    return rc;
}
