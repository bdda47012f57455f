/* fit — calibrate one direction's unknown valve geometry by bounded nonlinear
 * least squares (GSL multifit_nlinear, trust region) to target forces: a
 * band's nominal curve or a measured force-velocity table. */
#ifndef SHOCKOPT_FIT_H
#define SHOCKOPT_FIT_H

#include "case.h"

enum { FIT_OUTER_RADIUS = 0, FIT_PRELOAD, FIT_BLEED_AREA, FIT_PORT_AREA, FIT_NPARAMS };

#define FIT_MAX_POINTS 256

typedef struct {
    direction_t dir;
    bool use[FIT_NPARAMS];                   /* which geometry values are free */
    double lo[FIT_NPARAMS], hi[FIT_NPARAMS]; /* bounds, SI */
    int n;
    double velocity[FIT_MAX_POINTS]; /* m/s, magnitudes */
    double force[FIT_MAX_POINTS];    /* N, magnitudes */
    design_t design;                 /* the stack the targets were measured with */
    double temperature; /* K of the oil the targets hold at (a band's: its band temperature);
                         * 0: fluid.temperature */
    int max_iter;
} fit_problem_t;

typedef struct {
    valve_geometry_t before, after;
    double model_force[FIT_MAX_POINTS];  /* N at the fitted values */
    double residual_pct[FIT_MAX_POINTS]; /* 100 (F_model - F_target)/F_target */
    double rms_pct, max_abs_pct;
    int iterations;
    const char *stop_reason;
    bool converged; /* GSL's step or gradient test met, not its iteration limit */
    /* a free value on its bound (within FIT_AT_BOUND of the range): the fit
     * wanted beyond it, and the residuals say so, not a stationary point */
    bool at_bound[FIT_NPARAMS];
} fit_result_t;

#define FIT_AT_BOUND 1e-6

extern const char *const fit_param_names[FIT_NPARAMS];

/* Default bounds that keep the geometry physical for valve g. */
void fit_default_bounds(const valve_geometry_t *g, fit_problem_t *p);

/* Fit; on success c->valve[p->dir] holds the fitted geometry. */
int fit_valve(case_t *c, const fit_problem_t *p, fit_result_t *r, err_t *e);

/* c_sigma of direction dir's valve (valves.<dir>.stress_factor) that makes
 * its critical disc stress equal target (Pa) at velocity v (m/s); sigma is
 * linear in c_sigma. */
int fit_stress_factor(const case_t *c, const design_t *d, direction_t dir, double v, double target,
                      double *c_sigma, err_t *e);

#endif
