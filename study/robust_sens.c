/* robust_sens — the damper as a model of its scatter parameters for the
 * sensitivity study (robust_damper_model, robust.h), and the one-at-a-time
 * elasticities at nominal. */
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

#include "robust_impl.h"

enum { PER_VALVE = 6, P_GAS = 2 * PER_VALVE, P_TEMPERATURE, N_PARAMS };
static const char *const param_names[N_PARAMS] = {"rebound.disc_thickness",
                                                  "rebound.preload",
                                                  "rebound.port_area",
                                                  "rebound.bleed_area",
                                                  "rebound.outer_radius",
                                                  "rebound.clamp_radius",
                                                  "compression.disc_thickness",
                                                  "compression.preload",
                                                  "compression.port_area",
                                                  "compression.bleed_area",
                                                  "compression.outer_radius",
                                                  "compression.clamp_radius",
                                                  "gas_pressure",
                                                  "oil_temperature"};

int robust_param_count(void)
{
    return N_PARAMS;
}

const char *robust_param_name(int j)
{
    return j >= 0 && j < N_PARAMS ? param_names[j] : "?";
}

int robust_damper_outputs(const case_t *c)
{
    return 2 + c->band[DIR_REBOUND].n + c->band[DIR_COMPRESSION].n;
}

static void outputs_of(const case_t *c, const eval_qs_t *q, double *y)
{
    int n = 0;
    y[n++] = q->eps_df;
    y[n++] = q->critical_stress;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int b = 0; b < c->band[k].n; b++)
            y[n++] = q->band_force[k][b];
}

/* The case and design at input u (k = N_PARAMS values in (0, 1)).  In the
 * sensitivity study a stack's discs move together (the strip's lot
 * thickness), so the stress factor is 1. */
static void damper_at(const case_t *c, const design_t *d, const double *u, case_t *cs, design_t *ds)
{
    const tolerance_params_t *t = &c->tolerances;
    *cs = *c;
    *ds = *d;
    for (int k = 0; k < DIR_COUNT; k++) {
        const double *uk = u + (k == DIR_REBOUND ? 0 : PER_VALVE);
        ds->thickness[k] = fmax(0.05 * d->thickness[k],
                                robust_value(&t->p[TOL_DISC_THICKNESS], d->thickness[k], uk[0]));
        robust_perturb_valve(t, &cs->valve[k], uk + 1);
    }
    cs->damper.gas_pressure =
        robust_value(&t->p[TOL_GAS_PRESSURE], c->damper.gas_pressure, u[P_GAS]);
    double temp = robust_value(&t->p[TOL_OIL_TEMP], c->fluid.temperature, u[P_TEMPERATURE]);
    robust_at_temperature(c, fmax(temp, 0.5 * c->fluid.temperature), cs);
}

int robust_damper_model(const double *u, double *y, void *arg)
{
    const robust_damper_t *m = arg;
    case_t *cs = malloc(sizeof *cs);
    if (!cs)
        return SO_ERR_RUN;
    design_t ds;
    eval_qs_t q;
    damper_at(m->c, m->d, u, cs, &ds);
    int rc = evaluate_quasi_static(cs, &ds, &q, NULL);
    if (!rc)
        outputs_of(cs, &q, y);
    free(cs);
    return rc;
}

/* Nominal value of parameter j, and a copy of the case/design with it set. */
static double *param_ref(case_t *c, design_t *d, int j)
{
    if (j == P_GAS)
        return &c->damper.gas_pressure;
    if (j == P_TEMPERATURE)
        return &c->fluid.temperature; /* the fluid law follows: robust_elasticities */
    int k = j < PER_VALVE ? DIR_REBOUND : DIR_COMPRESSION;
    switch (j % PER_VALVE) {
    case 0:
        return &d->thickness[k];
    case 1:
        return &c->valve[k].preload;
    case 2:
        return &c->valve[k].port_area;
    case 3:
        return &c->valve[k].bleed_area;
    case 4:
        return &c->valve[k].outer_radius;
    default:
        return &c->valve[k].clamp_radius;
    }
}

int robust_elasticities(const case_t *c, const design_t *d, double h, double *el, err_t *e)
{
    int ny = robust_damper_outputs(c);
    case_t *cs = malloc(sizeof *cs);
    double *yp = malloc(sizeof(double) * (size_t)ny), *ym = malloc(sizeof(double) * (size_t)ny);
    double *y0 = malloc(sizeof(double) * (size_t)ny);
    int rc = SO_OK;
    if (!cs || !yp || !ym || !y0) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    eval_qs_t q0;
    if ((rc = evaluate_quasi_static(c, d, &q0, e)))
        goto cleanup;
    outputs_of(c, &q0, y0);
    for (int j = 0; j < N_PARAMS && !rc; j++) {
        design_t ds;
        eval_qs_t q;
        double *y[2] = {yp, ym};
        for (int s = 0; s < 2 && !rc; s++) {
            *cs = *c;
            ds = *d;
            double *p = param_ref(cs, &ds, j);
            if (*p == 0.0) { /* no elasticity of a zero parameter (e.g. no preload) */
                for (int o = 0; o < ny; o++)
                    y[s][o] = NAN;
                continue;
            }
            *p *= s == 0 ? 1.0 + h : 1.0 - h;
            if (j == P_TEMPERATURE) { /* viscosity and gas charge at that temperature */
                double t = cs->fluid.temperature;
                cs->fluid = c->fluid;
                robust_at_temperature(c, t, cs);
            }
            if ((rc = evaluate_quasi_static(cs, &ds, &q, e)))
                break;
            outputs_of(cs, &q, y[s]);
        }
        for (int o = 0; o < ny && !rc; o++) {
            /* a kink at nominal (an |x| such as eps_DF of a design on its
             * nominal: found by review, -16 printed where either side's
             * slope is about +-1 300) has one-sided elasticities of opposite
             * sign and more than proportional: no single value says it */
            double up = (log(fabs(yp[o])) - log(fabs(y0[o]))) / log1p(h);
            double down = (log(fabs(y0[o])) - log(fabs(ym[o]))) / -log1p(-h);
            bool kink = up * down < 0 && fmin(fabs(up), fabs(down)) > ROBUST_KINK_ELASTICITY;
            el[j * ny + o] =
                kink ? NAN : (log(fabs(yp[o])) - log(fabs(ym[o]))) / (log1p(h) - log1p(-h));
        }
    }
cleanup:
    free(cs);
    free(yp);
    free(ym);
    free(y0);
    return rc;
}
