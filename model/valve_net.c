#include "valve_net.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>

#include "fluid.h"
#include "orifice.h"
#include "root.h"

struct valve_net {
    valve_path_t path[DIR_COUNT];
    double cd, re_cr, rho, nu;
    double p_open, p_full;
    double leak_coeff;       /* m^3/(s Pa) */
    gsl_root_fsolver *inner; /* the junction's Brent solves */
};

/* One direction's flows at a given junction load u (junction -> downstream). */
static double port_flow(const valve_net_t *n, const valve_path_t *p, double dp)
{
    double s = orifice_check_opening(n->p_open, n->p_full, dp);
    return orifice_flow(n->cd, n->re_cr, n->rho, n->nu, p->port_area * s, p->port_dh, dp);
}

static double bleed_flow(const valve_net_t *n, const valve_path_t *p, double u)
{
    if (p->bleed_resistance > 0.0) /* a passage: entry loss + laminar channel (orifice.h) */
        return orifice_passage_flow(n->cd, n->rho, p->bleed_resistance, p->bleed_area, u);
    return orifice_flow(n->cd, n->re_cr, n->rho, n->nu, p->bleed_area, p->bleed_dh, u);
}

/* Under the lifted stack: curtain area 2 pi a z, hydraulic diameter of a gap
 * 2z (§4); over a seat land of width L the gap is a laminar channel in
 * series (radial Poiseuille flow, L << a: R = 12 mu L / (2 pi a z^3),
 * orifice_passage_flow; model.md §4). */
static double curtain_flow(const valve_net_t *n, const valve_path_t *p, double z, double u)
{
    double area = 2.0 * M_PI * p->curtain_radius * z;
    if (p->land_coeff > 0.0 && z > 0.0)
        return orifice_passage_flow(n->cd, n->rho, p->land_coeff / (z * z * z), area, u);
    return orifice_flow(n->cd, n->re_cr, n->rho, n->nu, area, 2.0 * z, u);
}

static double disc_flow(const valve_net_t *n, const valve_path_t *p, double u, double *lift)
{
    double z = valve_stack_lift(&p->stack, u);
    if (lift)
        *lift = z;
    return curtain_flow(n, p, z, u);
}

struct junction_arg {
    const valve_net_t *n;
    const valve_path_t *p;
    double dp;
};

/* Flow balance at J: in through the port minus out through bleed and stack. */
static double junction_residual(double u, void *arg)
{
    const struct junction_arg *a = arg;
    return port_flow(a->n, a->p, a->dp - u) - bleed_flow(a->n, a->p, u) -
           disc_flow(a->n, a->p, u, NULL);
}

/* The junction's root: the load u to 1e-9 Pa + 1e-13 |u|. */
static const root_tol_t JUNCTION_TOL = {1e-9, 1e-13, 200};

double valve_net_path_flow(valve_net_t *n, direction_t dir, double dp, valve_net_state_t *st)
{
    const valve_path_t *p = &n->path[dir];
    double u = 0.0, q = 0.0;
    if (dp > 0.0) {
        struct junction_arg arg = {n, p, dp};
        gsl_function f = {junction_residual, &arg};
        double f0 = junction_residual(0.0, &arg);
        double f1 = junction_residual(dp, &arg);
        if (f0 <= 0.0)
            u = 0.0; /* check valve closed: no flow reaches J */
        else if (f1 >= 0.0)
            u = dp; /* nothing leaves J (no bleed, stack seated): J at upstream pressure */
        else if (root_brent(n->inner, &f, 0.0, dp, f0, f1, &JUNCTION_TOL, &u, NULL))
            return NAN; /* no junction pressure: the caller fails the design */
        q = port_flow(n, p, dp - u);
    }
    if (st) {
        double lift = 0.0;
        st->dir = dir;
        st->valve_flow = q;
        st->dp_port = dp > 0 ? dp - u : 0.0;
        st->dp_junction = u;
        st->bleed_flow = bleed_flow(n, p, u);
        st->disc_flow = disc_flow(n, p, u, &lift);
        st->lift = lift;
        st->stress = valve_stack_max_stress(&p->stack, u);
        st->critical_entry = valve_stack_critical_entry(&p->stack, u);
    }
    return q;
}

/* The path with its lifts given (valve dynamics, model.md §4.1): the check
 * valve's port open by `opening` (0..1, the fraction S of §4), the stack
 * lifted by z >= 0; the drop dp is signed (a valve still open when the
 * chambers' drop reverses passes the flow backwards).  Flow balance at J as
 * junction_residual: port(dp - u) = bleed(u) + curtain(z, u), decreasing in
 * u, so the root lies between 0 and dp. */
struct lifted_arg {
    const valve_net_t *n;
    const valve_path_t *p;
    double dp, opening, lift;
};

static double lifted_residual(double u, void *arg)
{
    const struct lifted_arg *a = arg;
    const valve_net_t *n = a->n;
    double port = orifice_flow(n->cd, n->re_cr, n->rho, n->nu, a->p->port_area * a->opening,
                               a->p->port_dh, a->dp - u);
    return port - bleed_flow(n, a->p, u) - curtain_flow(n, a->p, a->lift, u);
}

double valve_net_path_flow_lifted(valve_net_t *n, direction_t dir, double dp, double opening,
                                  double lift, double *junction)
{
    struct lifted_arg arg = {n, &n->path[dir], dp, opening, lift};
    double lo = fmin(0.0, dp), hi = fmax(0.0, dp), u = 0.0;
    if (dp != 0.0 && opening > 0.0) {
        gsl_function f = {lifted_residual, &arg};
        double flo = lifted_residual(lo, &arg), fhi = lifted_residual(hi, &arg);
        if (flo <= 0.0)
            u = lo;
        else if (fhi >= 0.0)
            u = hi;
        else if (root_brent(n->inner, &f, lo, hi, flo, fhi, &JUNCTION_TOL, &u, NULL))
            return NAN;
    }
    *junction = u; /* port closed: J at the downstream pressure, through the bleed */
    return bleed_flow(n, arg.p, u) + curtain_flow(n, arg.p, lift, u);
}

double valve_net_leak_coefficient(const valve_net_t *n)
{
    return n->leak_coeff;
}

void valve_net_check_ramp(const valve_net_t *n, double *p_open, double *p_full)
{
    *p_open = n->p_open;
    *p_full = n->p_full;
}

double valve_net_flow(valve_net_t *n, double dp, valve_net_state_t *st)
{
    double leak = n->leak_coeff * dp;
    double q = dp >= 0.0 ? valve_net_path_flow(n, DIR_REBOUND, dp, st)
                         : -valve_net_path_flow(n, DIR_COMPRESSION, -dp, st);
    if (st) {
        st->dp = dp;
        st->leak_flow = leak;
        st->flow = q + leak;
    }
    return q + leak;
}

/* Check valve + port (§4): the drop dp_p that passes qv > 0.  With the port
 * fully open (S = 1, dp_p >= p_full) the orifice law inverts in closed form:
 * q = k dp / (dp^2 + p_cr^2)^(1/4), k = C_d A_p sqrt(2/rho), gives
 * k^4 X^2 - q^4 X - q^4 p_cr^2 = 0 for X = dp^2; on the ramp, a safeguarded
 * Newton solve. */
/* On the check valve's ramp (p_open < dp_p < p_full) q_port(dp) = k S(dp) h(dp)
 * with S the smootherstep and h = dp (dp^2 + p_cr^2)^(-1/4), increasing.  A
 * Newton step on the analytic slope, kept inside the bracket [lo, hi] (which
 * f's sign narrows each step) and replaced by bisection when it leaves it or
 * does not halve the step, to the junction solve's tolerance (JUNCTION_TOL:
 * 1e-9 Pa + 1e-13 |dp|).  Hand-written rather than GSL's brent (or an
 * fdfsolver, which keeps no bracket: S' = 0 at both ends of the ramp): this
 * solve runs inside every residual of the outer one, and with it
 * `bench_robust 1 2000` went from 2.05e9 to 0.96e9 instructions (callgrind),
 * CPU median of
 * `bench_robust 5` 0.72 -> 0.42 s: GSL's brent needed ~8 iterations and its
 * per-iteration overhead (indirect calls, finiteness and interval tests) was
 * most of the cost; Newton from the fully-open closed form needs 2-3. */
static int ramp_drop_for_flow(const valve_net_t *n, const valve_path_t *p, double qv, double x0,
                              double *dpp)
{
    double lo = n->p_open, hi = n->p_full, w = hi - lo;
    double kr = n->re_cr * n->nu / (n->cd * p->port_dh);
    double pcr2 = 0.25 * n->rho * n->rho * kr * kr * kr * kr; /* p_cr^2 */
    double x = x0 > lo && x0 < hi ? x0 : 0.5 * (lo + hi), step_old = hi - lo;
    for (int it = 0; it < 100; it++) {
        double f = port_flow(n, p, x) - qv;
        if (f == 0.0)
            break;
        if (f < 0.0)
            lo = x;
        else
            hi = x;
        double t = (x - n->p_open) / w, s = orifice_check_opening(n->p_open, n->p_full, x);
        double ds = 30.0 * t * t * (t - 1.0) * (t - 1.0) / w;
        double r = 1.0 / sqrt(sqrt(x * x + pcr2)), h = x * r;
        double dh = r * (1.0 - 0.5 * x * x / (x * x + pcr2));
        double k = n->cd * p->port_area * sqrt(2.0 / n->rho);
        double df = k * (ds * h + s * dh);
        double dx = df > 0.0 ? f / df : NAN;
        double tol = JUNCTION_TOL.epsabs + JUNCTION_TOL.epsrel * fabs(x);
        if (fabs(dx) <= tol) { /* converged: the last step is below the tolerance */
            x -= dx;
            break;
        }
        double xn = x - dx;
        if (!(xn > lo && xn < hi) || fabs(dx) > 0.5 * step_old)
            xn = 0.5 * (lo + hi);
        step_old = fabs(xn - x);
        x = xn;
        if (hi - lo <= tol)
            break;
        if (it == 99)
            return SO_ERR_RUN;
    }
    *dpp = x;
    return SO_OK;
}

static int port_drop_for_flow(valve_net_t *n, const valve_path_t *p, double qv, double *dpp)
{
    if (!(p->port_area > 0.0 && p->port_dh > 0.0))
        return SO_ERR_RUN;
    double k = n->cd * p->port_area * sqrt(2.0 / n->rho);
    double kr = n->re_cr * n->nu / (n->cd * p->port_dh);
    double pcr = 0.5 * n->rho * kr * kr; /* p_cr of §4, as orifice_flow */
    double q4 = qv * qv * qv * qv, k4 = k * k * k * k;
    double dp = sqrt((q4 + sqrt(q4 * q4 + 4.0 * k4 * q4 * pcr * pcr)) / (2.0 * k4));
    if (dp >= n->p_full || !(n->p_full > n->p_open)) {
        *dpp = fmax(dp, n->p_open); /* a step ramp opens fully at p_open */
        return SO_OK;
    }
    return ramp_drop_for_flow(n, p, qv, dp, dpp);
}

/* The direction's balance as a function of the junction load u: the valve
 * flow qv(u) = bleed(u) + stack(u) needs the port drop dp_p(qv), the seal
 * leaks at u + dp_p, and together they pass q.  Monotone increasing in u. */
struct seq_arg {
    valve_net_t *n;
    const valve_path_t *p;
    double q;   /* total flow magnitude */
    double qv;  /* at the last u: valve flow */
    double dpp; /* and port drop */
    int rc;
};

static double seq_residual(double u, void *arg)
{
    struct seq_arg *a = arg;
    a->qv = bleed_flow(a->n, a->p, u) + disc_flow(a->n, a->p, u, NULL);
    a->dpp = a->n->p_open; /* no flow: the check valve holds up to p_open */
    if (a->qv > 0.0 && port_drop_for_flow(a->n, a->p, a->qv, &a->dpp)) {
        a->rc = SO_ERR_RUN;
        a->dpp = a->n->p_full;
    }
    return a->qv + a->n->leak_coeff * (u + a->dpp) - a->q;
}

/* The details of an operating point from its junction load and port drop. */
static void fill_state(const valve_net_t *n, direction_t dir, double u, double dpp, double qv,
                       valve_net_state_t *st)
{
    const valve_path_t *p = &n->path[dir];
    double sign = dir == DIR_REBOUND ? 1.0 : -1.0, lift = 0.0, dp = u + dpp;
    st->dir = dir;
    st->dp = sign * dp;
    st->valve_flow = qv;
    st->leak_flow = sign * n->leak_coeff * dp;
    st->flow = sign * qv + st->leak_flow;
    st->dp_port = dpp;
    st->dp_junction = u;
    st->bleed_flow = bleed_flow(n, p, u);
    st->disc_flow = disc_flow(n, p, u, &lift);
    st->lift = lift;
    st->stress = valve_stack_max_stress(&p->stack, u);
    st->critical_entry = valve_stack_critical_entry(&p->stack, u);
}

/* Junction and port in sequence (§4): one Brent solve over the junction load
 * u, each trial solving the port in closed form (Brent only on the check
 * valve's ramp), instead of a solve for dp around a junction solve per trial
 * dp.  bench_eval, #19: 229 -> 90 us per evaluation (2.5x); dp, forces and
 * stresses equal to the nested solve within 1e-9. */
int valve_net_dp_for_flow(valve_net_t *n, double q, valve_net_state_t *st, err_t *e)
{
    direction_t dir = q >= 0.0 ? DIR_REBOUND : DIR_COMPRESSION;
    struct seq_arg a = {n, &n->path[dir], fabs(q), 0.0, 0.0, SO_OK};
    double u = 0.0, dpp = 0.0, qv = 0.0;
    if (a.q > 0.0 && n->leak_coeff * n->p_open >= a.q) {
        dpp = a.q / n->leak_coeff; /* check valve closed: the seal passes it all */
    } else if (a.q > 0.0) {
        gsl_function f = {seq_residual, &a};
        /* r(0) = leak p_open - q < 0 (checked above); hi doubles from 1 bar
         * until r(hi) > 0.  Both ends' residuals are handed to the solve for
         * its bracket check.  (Taking the last hi with r <= 0 as the lower end
         * saves another 6 % of the instructions but moves the 17-digit
         * eps_DF that test_cli compares.) */
        double hi = 1.0 * BAR, flo = n->leak_coeff * n->p_open - a.q, fhi;
        while ((fhi = seq_residual(hi, &a)) <= 0.0) {
            hi *= 2.0;
            if (hi > 1e6 * BAR)
                return err_set(e, SO_ERR_RUN,
                               "%s valve cannot pass %.4g m^3/s below 1e6 bar "
                               "(no open path: check port, bleed and disc geometry)",
                               direction_name(dir), a.q);
        }
        a.rc = SO_OK;
        err_t why; /* the solve's reason: read only when it failed */
        int rc = root_brent(n->inner, &f, 0.0, hi, flo, fhi, &JUNCTION_TOL, &u, &why);
        seq_residual(u, &a); /* the flows at the root */
        if (rc || a.rc)
            return err_set(e, SO_ERR_RUN,
                           "%s valve: no junction pressure found for %.4g m^3/s (bracket "
                           "0..%.4g bar): %s",
                           direction_name(dir), a.q, hi / BAR,
                           rc ? why.msg : "no check-valve port drop passes the flow");
        dpp = a.dpp;
        qv = a.qv;
    }
    if (st)
        fill_state(n, dir, u, dpp, qv, st);
    return SO_OK;
}

const valve_path_t *valve_net_path(const valve_net_t *n, direction_t dir)
{
    return &n->path[dir];
}

int valve_net_create(const case_t *c, const design_t *d, valve_net_t **out, err_t *e)
{
    int rc = SO_OK;
    valve_net_t *n = calloc(1, sizeof *n);
    if (!n)
        return err_set(e, SO_ERR_RUN, "out of memory");
    const restriction_params_t *r = &c->restriction;
    fluid_params_t fl; /* the oil at its operating temperature (fluid.h) */
    fluid_at_temperature(&c->fluid, c->fluid.temperature, &fl);
    n->cd = r->discharge_coefficient;
    n->re_cr = r->critical_reynolds;
    n->rho = fl.density;
    n->nu = fl.kinematic_viscosity;
    n->p_open = r->check_open_pressure;
    n->p_full = r->check_full_pressure;
    /* Q_l = pi D c^3 dp / (12 mu L) per unit dp (§4) */
    n->leak_coeff = orifice_seal_leakage(r->seal_diameter, r->seal_clearance, r->seal_length,
                                         fluid_dynamic_viscosity(&fl), 1.0);
    for (int k = 0; k < DIR_COUNT; k++) {
        const valve_geometry_t *g = &c->valve[k];
        valve_path_t *p = &n->path[k];
        rc = valve_stack_init_design(&p->stack, g, &c->disc, d->discs[k], d->thickness[k], e);
        if (rc) {
            err_prefix(e, "%s valve", direction_name((direction_t)k));
            goto cleanup;
        }
        p->port_area = g->port_area;
        p->port_dh = orifice_hole_diameter(g->port_area);
        p->bleed_area = g->bleed_area;
        p->bleed_dh = orifice_hole_diameter(g->bleed_area);
        p->bleed_resistance = orifice_laminar_resistance(
            fluid_dynamic_viscosity(&fl), g->bleed_area, g->bleed_length, g->bleed_slot_height);
        /* R z^3 of the seat land's gap, Pa s m^3/m^3 (curtain_flow) */
        p->land_coeff =
            12.0 * fluid_dynamic_viscosity(&fl) * g->seat_land / (2.0 * M_PI * g->outer_radius);
        p->curtain_radius = g->outer_radius;
    }
    n->inner = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!n->inner) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    *out = n;
    return SO_OK;
cleanup:
    valve_net_free(n);
    return rc;
}

void valve_net_free(valve_net_t *n)
{
    if (!n)
        return;
    for (int k = 0; k < DIR_COUNT; k++)
        valve_stack_free(&n->path[k].stack);
    if (n->inner)
        gsl_root_fsolver_free(n->inner);
    free(n);
}

/* ---------------- look-up table ---------------- */

struct valve_lut {
    int n;
    double dp_max;
    double *dp;           /* grid, 0..dp_max */
    double *q[DIR_COUNT]; /* total flow magnitude per direction on the grid */
    gsl_interp *interp[DIR_COUNT];
    double leak_coeff;
};

int valve_lut_create(valve_net_t *net, int points, double dp_max, valve_lut_t **out, err_t *e)
{
    int rc = SO_OK;
    if (points < 16 || !(dp_max > 0))
        return err_set(e, SO_ERR_INPUT, "look-up table needs >= 16 points and dp_max > 0");
    valve_lut_t *l = calloc(1, sizeof *l);
    if (!l)
        return err_set(e, SO_ERR_RUN, "out of memory");
    l->n = points;
    l->dp_max = dp_max;
    l->leak_coeff = net->leak_coeff;
    l->dp = malloc(sizeof(double) * (size_t)points);
    for (int k = 0; k < DIR_COUNT; k++)
        l->q[k] = malloc(sizeof(double) * (size_t)points);
    if (!l->dp || !l->q[0] || !l->q[1]) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    for (int i = 0; i < points; i++) {
        double t = (double)i / (points - 1);
        l->dp[i] = dp_max * t * t; /* dense near 0, where the valves open */
    }
    for (int k = 0; k < DIR_COUNT; k++) {
        for (int i = 0; i < points; i++) {
            l->q[k][i] = valve_net_path_flow(net, (direction_t)k, l->dp[i], NULL) +
                         net->leak_coeff * l->dp[i];
            if (!isfinite(l->q[k][i])) {
                rc = err_set(e, SO_ERR_RUN, "%s valve: no junction pressure at %.4g bar",
                             direction_name((direction_t)k), l->dp[i] / BAR);
                goto cleanup;
            }
        }
        l->interp[k] = gsl_interp_alloc(gsl_interp_steffen, (size_t)points);
        if (!l->interp[k] ||
            gsl_interp_init(l->interp[k], l->dp, l->q[k], (size_t)points) != GSL_SUCCESS) {
            rc = err_set(e, SO_ERR_RUN, "cannot build the valve look-up table");
            goto cleanup;
        }
    }
    *out = l;
    return SO_OK;
cleanup:
    valve_lut_free(l);
    return rc;
}

void valve_lut_free(valve_lut_t *l)
{
    if (!l)
        return;
    for (int k = 0; k < DIR_COUNT; k++) {
        if (l->interp[k])
            gsl_interp_free(l->interp[k]);
        free(l->q[k]);
    }
    free(l->dp);
    free(l);
}

double valve_lut_flow(const valve_lut_t *l, double dp, double *dqdp)
{
    direction_t k = dp >= 0.0 ? DIR_REBOUND : DIR_COMPRESSION;
    double x = fabs(dp), q, dq;
    if (x <= l->dp_max) {
        /* The grid is dp_i = dp_max (i/(n-1))^2, so the interval of x is known
         * without a search: handed to GSL as a local accelerator's cache, it
         * skips the bisection (gsl_interp_accel_find checks the hint and
         * searches only when it is wrong).  gsl_interp_eval_e: no error
         * handler on the hot path, x is in range. */
        size_t i = (size_t)(sqrt(x / l->dp_max) * (l->n - 1));
        gsl_interp_accel acc = {i < (size_t)l->n - 1 ? i : (size_t)l->n - 2, 0, 0};
        gsl_interp_eval_e(l->interp[k], l->dp, l->q[k], x, &acc, &q);
        dq = 0.0;
        if (dqdp)
            gsl_interp_eval_deriv_e(l->interp[k], l->dp, l->q[k], x, &acc, &dq);
    } else {
        /* beyond the table: turbulent sqrt law on the valve part, linear leak */
        double qv = l->q[k][l->n - 1] - l->leak_coeff * l->dp_max;
        double r = sqrt(x / l->dp_max);
        q = qv * r + l->leak_coeff * x;
        dq = 0.5 * qv / (l->dp_max * r) + l->leak_coeff;
    }
    if (dqdp)
        *dqdp = dq;
    return k == DIR_REBOUND ? q : -q;
}
