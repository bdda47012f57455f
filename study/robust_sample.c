/* robust_sample — one sample of the manufacturing scatter (robust.h,
 * robust_impl.h): the draws, the perturbed case and design, and its
 * quasi-static evaluation with the thickest disc's stress. */
#include <gsl/gsl_cdf.h>
#include <math.h>

#include "fluid.h"
#include "objectives.h"
#include "robust_impl.h"

double robust_value(const scatter_t *s, double nominal, double u)
{
    if (!(s->spread > 0))
        return nominal;
    switch (s->dist) {
    case SCATTER_UNIFORM:
        return nominal + s->spread * (2.0 * u - 1.0);
    case SCATTER_LOGNORMAL: {
        /* ln X ~ N(mu, w^2) with E X = nominal, sd X = spread:
         * w^2 = ln(1 + (spread / nominal)^2), mu = ln nominal - w^2 / 2 */
        if (!(nominal > 0))
            return nominal; /* no lognormal around 0: the value stays */
        double z = s->spread / nominal, w = sqrt(log1p(z * z));
        return nominal * exp(w * gsl_cdf_ugaussian_Pinv(u) - 0.5 * w * w);
    }
    case SCATTER_TRUNCATED_NORMAL: {
        /* the inverse CDF of the normal restricted to [0, inf) */
        double lo = gsl_cdf_ugaussian_P(-nominal / s->spread);
        return fmax(0.0, nominal + s->spread * gsl_cdf_ugaussian_Pinv(lo + u * (1.0 - lo)));
    }
    default:
        return nominal + s->spread * gsl_cdf_ugaussian_Pinv(u);
    }
}

double robust_below_zero(const scatter_t *s, double nominal)
{
    if (!(s->spread > 0) || s->dist == SCATTER_LOGNORMAL)
        return nominal < 0 ? 1.0 : 0.0;
    if (s->dist == SCATTER_UNIFORM)
        return fmin(1.0, fmax(0.0, (s->spread - nominal) / (2.0 * s->spread)));
    return gsl_cdf_ugaussian_P(-nominal / s->spread); /* normal; truncated: the mass cut off */
}

double robust_open_uniform(opt_rng_t *r)
{
    return ((double)(opt_rng_next(r) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

bool robust_perturb_valve(const tolerance_params_t *t, valve_geometry_t *g, const double *u)
{
    /* a normal or uniform preload below 0 is taken as 0 and counted
     * (robust_result_t.preload_clipped); lognormal and truncated_normal
     * cannot go below 0 */
    double z0 = robust_value(&t->p[TOL_PRELOAD], g->preload, u[0]);
    bool clipped = z0 < 0;
    g->preload = fmax(0.0, z0);
    g->port_area *= fmax(0.05, robust_value(&t->p[TOL_PORT_AREA], 1.0, u[1]));
    g->bleed_area *= fmax(0.0, robust_value(&t->p[TOL_BLEED_AREA], 1.0, u[2]));
    g->outer_radius = robust_value(&t->p[TOL_OUTER_RADIUS], g->outer_radius, u[3]);
    g->clamp_radius = robust_value(&t->p[TOL_CLAMP_RADIUS], g->clamp_radius, u[4]);
    return clipped;
}

void robust_at_temperature(const case_t *c, double t, case_t *cs)
{
    if (t == c->fluid.temperature)
        return; /* nominal: the case's values, bit for bit */
    fluid_at_temperature(&c->fluid, t, &cs->fluid);
    if (c->constraints.band_temperature > 0)
        cs->constraints.band_temperature += t - c->fluid.temperature;
}

bool robust_perturb_stack(const case_t *c, const design_t *d, int k, uint64_t seed, long i,
                          case_t *cs, design_t *ds, double *stress_scale)
{
    const tolerance_params_t *t = &c->tolerances;
    opt_rng_t r;
    opt_rng_seed(&r, seed, ROBUST_STREAM0 + (uint64_t)k, (uint64_t)i);
    /* each disc its own thickness: the stack bends as h_eq, the thickest
     * disc carries the highest stress (robust.h) */
    double h3 = 0.0, hmax = 0.0;
    for (int j = 0; j < d->discs[k]; j++) {
        double h =
            robust_value(&t->p[TOL_DISC_THICKNESS], d->thickness[k], robust_open_uniform(&r));
        h = fmax(h, 0.05 * d->thickness[k]);
        h3 += h * h * h;
        hmax = fmax(hmax, h);
    }
    double heq = cbrt(h3 / d->discs[k]);
    ds->thickness[k] = heq;
    *stress_scale = hmax / heq;
    double u[5];
    for (int j = 0; j < 5; j++)
        u[j] = robust_open_uniform(&r);
    return robust_perturb_valve(t, &cs->valve[k], u);
}

void robust_perturb_shared(const case_t *c, uint64_t seed, long i, case_t *cs)
{
    const tolerance_params_t *t = &c->tolerances;
    opt_rng_t r;
    opt_rng_seed(&r, seed, ROBUST_STREAM0 + ROBUST_STREAM_SHARED, (uint64_t)i);
    double ug = robust_open_uniform(&r), ut = robust_open_uniform(&r);
    cs->damper.gas_pressure = robust_value(&t->p[TOL_GAS_PRESSURE], c->damper.gas_pressure, ug);
    double temp = robust_value(&t->p[TOL_OIL_TEMP], c->fluid.temperature, ut);
    robust_at_temperature(c, fmax(temp, 0.5 * c->fluid.temperature), cs);
}

unsigned robust_sample(const case_t *c, const design_t *d, uint64_t seed, long i, case_t *cs,
                       design_t *ds, double stress_scale[DIR_COUNT])
{
    *cs = *c;
    *ds = *d;
    unsigned clipped = 0;
    for (int k = 0; k < DIR_COUNT; k++)
        clipped |= (unsigned)robust_perturb_stack(c, d, k, seed, i, cs, ds, &stress_scale[k]) << k;
    robust_perturb_shared(c, seed, i, cs);
    return clipped;
}

int robust_evaluate(const case_t *cs, const design_t *ds, const double stress_scale[DIR_COUNT],
                    eval_qs_t *out, err_t *e)
{
    int rc = evaluate_quasi_static(cs, ds, out, e);
    if (rc)
        return rc;
    /* the thickest disc's stress (robust.h): stresses, eps_S, the critical
     * stress, life and the stress constraint follow it */
    const objective_params_t *o = &cs->objectives;
    for (int k = 0; k < DIR_COUNT; k++) {
        /* only where the design's discs carry the stress: a listed stack's
         * fixed entry that is critical has its own thickness, which the
         * scatter of the design's discs does not make thicker (found by
         * review: its stress was scaled by the design discs' hmax / h_eq) */
        const shim_stack_t *st = &cs->valve[k].stack;
        for (int i = 0; i < out->n_stress_v; i++)
            if (st->n == 0 || st->entry[out->stress_entry[k][i]].design)
                out->stress[k][i] *= stress_scale[k];
        out->eps_s_valve[k] = objectives_stress_valve(out->stress[k], o->n_stress_v, o->stress_ref,
                                                      o->stress_tol, o->stress_alpha);
    }
    double hmax[DIR_COUNT];
    for (int k = 0; k < DIR_COUNT; k++)
        hmax[k] = ds->thickness[k] * stress_scale[k];
    evaluate_stress_verdict(cs, hmax, out);
    return SO_OK;
}
