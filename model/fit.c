#include "fit.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "damper.h"
#include "valve_stack.h"

const char *const fit_param_names[FIT_NPARAMS] = {"outer_radius", "preload", "bleed_area",
                                                  "port_area"};

void fit_default_bounds(const valve_geometry_t *g, fit_problem_t *p)
{
    p->lo[FIT_OUTER_RADIUS] = g->load_radius + 0.5e-3;
    p->hi[FIT_OUTER_RADIUS] = g->load_radius + 20e-3;
    /* a listed face wider than the seat: the seat stays under it (model.md §5.2) */
    if (g->stack.n > 0 && g->stack.entry[0].diameter > 0)
        p->hi[FIT_OUTER_RADIUS] = fmin(p->hi[FIT_OUTER_RADIUS], 0.5 * g->stack.entry[0].diameter);
    p->lo[FIT_PRELOAD] = 0.0;
    p->hi[FIT_PRELOAD] = 0.2e-3;
    p->lo[FIT_BLEED_AREA] = 0.0;
    p->hi[FIT_BLEED_AREA] = 20e-6;
    p->lo[FIT_PORT_AREA] = 2e-6;
    p->hi[FIT_PORT_AREA] = 1000e-6;
}

static double *geom_slot(valve_geometry_t *g, int k)
{
    switch (k) {
    case FIT_OUTER_RADIUS:
        return &g->outer_radius;
    case FIT_PRELOAD:
        return &g->preload;
    case FIT_BLEED_AREA:
        return &g->bleed_area;
    default:
        return &g->port_area;
    }
}

/* Bounds by a smooth map: value = lo + (hi - lo) (1 + sin t) / 2. */
static double to_value(const fit_problem_t *p, int k, double t)
{
    return p->lo[k] + (p->hi[k] - p->lo[k]) * 0.5 * (1.0 + sin(t));
}

static double to_param(const fit_problem_t *p, int k, double v)
{
    double u = 2.0 * (v - p->lo[k]) / (p->hi[k] - p->lo[k]) - 1.0;
    u = fmin(fmax(u, -0.999), 0.999); /* start strictly inside */
    return asin(u);
}

struct fit_ctx {
    case_t *c; /* scratch copy whose valve geometry is varied */
    const fit_problem_t *p;
    int idx[FIT_NPARAMS], nfree;
    double *model_force; /* optional output */
};

static void apply(struct fit_ctx *x, const gsl_vector *t)
{
    valve_geometry_t *g = &x->c->valve[x->p->dir];
    for (int j = 0; j < x->nfree; j++)
        *geom_slot(g, x->idx[j]) = to_value(x->p, x->idx[j], gsl_vector_get(t, (size_t)j));
}

static int residuals(const gsl_vector *t, void *arg, gsl_vector *f)
{
    struct fit_ctx *x = arg;
    apply(x, t);
    damper_t *dm = NULL;
    double temp = x->p->temperature > 0 ? x->p->temperature : x->c->fluid.temperature;
    if (damper_create_at(x->c, &x->p->design, temp, &dm, NULL) != SO_OK)
        return GSL_EDOM;
    double sign = x->p->dir == DIR_REBOUND ? 1.0 : -1.0;
    int rc = GSL_SUCCESS;
    for (int i = 0; i < x->p->n; i++) {
        damper_point_t pt;
        if (damper_quasi_static(dm, sign * x->p->velocity[i], &pt, NULL) != SO_OK) {
            rc = GSL_EDOM;
            break;
        }
        double fm = fabs(pt.force);
        if (x->model_force)
            x->model_force[i] = fm;
        gsl_vector_set(f, (size_t)i, (fm - x->p->force[i]) / x->p->force[i]);
    }
    damper_free(dm);
    return rc;
}

/* The free parameters of p, in x->idx; refused when the fit is not posed. */
static int choose_free(const fit_problem_t *p, struct fit_ctx *x, err_t *e)
{
    for (int k = 0; k < FIT_NPARAMS; k++)
        if (p->use[k])
            x->idx[x->nfree++] = k;
    if (x->nfree == 0)
        return err_set(e, SO_ERR_INPUT, "no free parameter chosen");
    /* points at distinct velocities: a point given twice tells nothing new
     * (three copies of one point had "fitted" three parameters, rms 0 %) */
    int distinct = 0;
    for (int i = 0; i < p->n; i++) {
        int j = 0;
        while (j < i && p->velocity[j] != p->velocity[i])
            j++;
        distinct += j == i;
    }
    if (distinct < x->nfree)
        return err_set(e, SO_ERR_INPUT,
                       "%d point%s at %d distinct velocit%s cannot determine %d parameters", p->n,
                       p->n == 1 ? "" : "s", distinct, distinct == 1 ? "y" : "ies", x->nfree);
    for (int j = 0; j < x->nfree; j++) {
        int k = x->idx[j];
        if (!(p->lo[k] < p->hi[k]))
            return err_set(e, SO_ERR_INPUT, "the bounds of %s are empty", fit_param_names[k]);
    }
    return SO_OK;
}

/* Residuals and model forces at the solution t into r. */
static int final_residuals(struct fit_ctx *x, const gsl_vector *t, fit_result_t *r, err_t *e)
{
    const fit_problem_t *p = x->p;
    gsl_vector *f = gsl_vector_alloc((size_t)p->n);
    if (!f)
        return err_set(e, SO_ERR_RUN, "out of memory");
    x->model_force = r->model_force;
    if (residuals(t, x, f) != GSL_SUCCESS) {
        gsl_vector_free(f);
        return err_set(e, SO_ERR_RUN, "the model fails at the fitted values");
    }
    double ss = 0.0;
    for (int i = 0; i < p->n; i++) {
        double rp = 100.0 * gsl_vector_get(f, (size_t)i);
        r->residual_pct[i] = rp;
        ss += rp * rp;
        r->max_abs_pct = fmax(r->max_abs_pct, fabs(rp));
    }
    r->rms_pct = sqrt(ss / p->n);
    gsl_vector_free(f);
    return SO_OK;
}

int fit_valve(case_t *c, const fit_problem_t *p, fit_result_t *r, err_t *e)
{
    gsl_multifit_nlinear_workspace *w = NULL;
    gsl_vector *t0 = NULL;
    struct fit_ctx x = {0};
    case_t *scratch = malloc(sizeof *scratch);
    if (!scratch)
        return err_set(e, SO_ERR_RUN, "out of memory");
    *scratch = *c;
    x.c = scratch;
    x.p = p;
    int rc = choose_free(p, &x, e);
    if (rc)
        goto cleanup;
    memset(r, 0, sizeof *r);
    r->before = c->valve[p->dir];

    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    fp.trs = gsl_multifit_nlinear_trs_lmaccel;
    fp.h_df = 1e-6; /* forward-difference step, relative: the model is smooth */
    gsl_multifit_nlinear_fdf fdf = {0};
    fdf.f = residuals;
    fdf.df = NULL; /* finite differences: each residual needs nested root solves */
    fdf.n = (size_t)p->n;
    fdf.p = (size_t)x.nfree;
    fdf.params = &x;
    w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, fdf.n, fdf.p);
    t0 = gsl_vector_alloc(fdf.p);
    if (!w || !t0) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    for (int j = 0; j < x.nfree; j++)
        gsl_vector_set(t0, (size_t)j,
                       to_param(p, x.idx[j], *geom_slot(&scratch->valve[p->dir], x.idx[j])));
    gsl_multifit_nlinear_init(t0, &fdf, w);
    int info = 0;
    size_t max_iter = (size_t)(p->max_iter > 0 ? p->max_iter : 200);
    int status = gsl_multifit_nlinear_driver(max_iter, 1e-10, 1e-10, 1e-12, NULL, NULL, &info, w);
    r->iterations = (int)gsl_multifit_nlinear_niter(w);
    /* GSL's driver says GSL_EMAXITER too when its first step makes no
     * progress (the start already fits: a model's own curve), with info
     * GSL_ENOPROG; only a run to the limit is no convergence */
    bool stuck = status == GSL_EMAXITER && info == GSL_ENOPROG;
    r->converged = status == GSL_SUCCESS || stuck;
    r->stop_reason = stuck                   ? "no step lowers the residuals"
                     : status != GSL_SUCCESS ? gsl_strerror(status)
                     : info == 1             ? "small step"
                                             : "small gradient";
    if (status != GSL_SUCCESS && status != GSL_EMAXITER) {
        rc = err_set(e, SO_ERR_RUN, "fit failed: %s", gsl_strerror(status));
        goto cleanup;
    }
    if ((rc = final_residuals(&x, gsl_multifit_nlinear_position(w), r, e)))
        goto cleanup;
    r->after = scratch->valve[p->dir];
    for (int k = 0; k < FIT_NPARAMS; k++) {
        double v = *geom_slot(&r->after, k), tol = FIT_AT_BOUND * (p->hi[k] - p->lo[k]);
        r->at_bound[k] = p->use[k] && (v - p->lo[k] <= tol || p->hi[k] - v <= tol);
    }
    c->valve[p->dir] = r->after;
cleanup:
    if (w)
        gsl_multifit_nlinear_free(w);
    if (t0)
        gsl_vector_free(t0);
    free(scratch);
    return rc;
}

int fit_stress_factor(const case_t *c, const design_t *d, direction_t dir, double v, double target,
                      double *c_sigma, err_t *e)
{
    damper_t *dm = NULL;
    int rc = damper_create(c, d, &dm, e);
    if (rc)
        return rc;
    damper_point_t pt;
    rc = damper_quasi_static(dm, dir == DIR_REBOUND ? fabs(v) : -fabs(v), &pt, e);
    if (!rc) {
        if (!(pt.net.stress > 0))
            rc = err_set(e, SO_ERR_RUN, "no disc stress at %g m/s: cannot scale c_sigma", v);
        else
            *c_sigma = valve_stack_c_sigma(&c->valve[dir], &c->disc) * target /
                       pt.net.stress; /* sigma ~ c_sigma */
    }
    damper_free(dm);
    return rc;
}
