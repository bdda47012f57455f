/* valve_dyn — the valves' lifts as second-order elements (model.md §4.1). */
#include "valve_dyn.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdlib.h>

#include "fluid.h"
#include "orifice.h"
#include "roark.h"
#include "units.h"

/* Lamb (1920), "On the vibrations of an elastic plate in contact with
 * water", Proc. R. Soc. A 98, 205-216: the fundamental mode of a clamped
 * circular plate with one face on a fluid half-space has its kinetic energy
 * raised by beta = Gamma (rho_f / rho_s) (a / h), Gamma = 0.6689 (the added
 * virtual mass incremental factor). */
#define LAMB_PLATE_FACTOR 0.6689
/* Gauss-Legendre points per interval of the shape integrals (GSL glfixed;
 * the integrands are polynomials in r and r ln r: 1e-12 relative at 20). */
#define SHAPE_POINTS 20

struct valve_dyn {
    valve_net_t *net;
    valve_element_t el[DIR_COUNT][VALVE_DYN_KINDS];
    double p_open, p_full; /* the check valve's ramp, Pa */
    double leak_coeff;     /* m^3/(s Pa) */
};

/* The static deflection shape of §5.1 (Roark Table 11.2 case 2L at radius r,
 * q = D = 1): y(r) = M_rb r^2 F2 + Q_b r^3 F3 - r^4 G11, with M_rb = k_m a^2
 * and Q_b = (a^2 - r0^2) / (2b) (model.md §5.1). */
typedef struct {
    double a, b, r0, m_rb, q_b, y_a;
} plate_shape_t;

static double shape_y(const plate_shape_t *p, double r)
{
    double x = p->b / r, l = log(r / p->b);
    double g11 = r > p->r0 ? roark_g11(p->r0 / r, log(r / p->r0)) : 0.0;
    return p->m_rb * r * r * roark_f2(x, l) + p->q_b * r * r * r * roark_f3(x, l) -
           r * r * r * r * g11;
}

/* phi(r) = y(r) / y(a): the shape normalized to the lift at the seat. */
typedef struct {
    const plate_shape_t *p;
    int power; /* 1: integrand phi 2 pi r, 2: phi^2 2 pi r */
} shape_arg_t;

static double shape_integrand(double r, void *arg)
{
    const shape_arg_t *s = arg;
    double phi = shape_y(s->p, r) / s->p->y_a;
    return (s->power == 2 ? phi * phi : phi) * 2.0 * M_PI * r;
}

/* int_lo^hi phi^power 2 pi r dr, split at r0 (where the load starts). */
static double shape_integral(const plate_shape_t *p, const gsl_integration_glfixed_table *t,
                             int power, double lo, double hi)
{
    shape_arg_t arg = {p, power};
    gsl_function f = {shape_integrand, &arg};
    double mid = fmin(fmax(p->r0, lo), hi);
    return gsl_integration_glfixed(&f, lo, mid, t) + gsl_integration_glfixed(&f, mid, hi, t);
}

/* Damping of a linear spring-dashpot contact with restitution e: the
 * half-cycle of contact returns e = exp(-pi zeta / sqrt(1 - zeta^2)) of the
 * speed (Goldsmith, Impact, 1960, §2.2), so zeta = -ln e / sqrt(pi^2 + ln^2 e);
 * e = 0 is the critically damped, plastic limit. */
static double contact_damping_ratio(double e)
{
    if (!(e > 0.0))
        return 1.0;
    double l = log(e);
    return -l / sqrt(M_PI * M_PI + l * l);
}

static void finish_element(valve_element_t *el, const valve_dynamics_params_t *p, double zeta)
{
    el->damping = 2.0 * zeta * sqrt(el->stiffness * el->mass);
    el->seat_stiffness = el->area * VALVE_DYN_SEAT_PRESSURE / VALVE_DYN_SEAT_GIVE;
    el->seat_damping =
        2.0 * contact_damping_ratio(p->seat_restitution) * sqrt(el->seat_stiffness * el->mass);
}

/* A stack by Rayleigh's method with its static deflection shape phi
 * (Rayleigh, The Theory of Sound, 1877, §88; Timoshenko, Young & Weaver,
 * Vibration Problems in Engineering, 1974, §1.7): the pressure's work gives
 * the generalized area A = int_r0^a phi 2 pi r dr, the kinetic energy the
 * modal mass m = rho_s sum_i h_i int_b^a_i phi^2 2 pi r dr, and the static
 * law k x = A q(x) the stiffness.  The oil adds Lamb's beta on each face. */
static int stack_element(const valve_stack_t *s, const valve_dynamics_params_t *p, double rho_f,
                         const gsl_integration_glfixed_table *t, valve_element_t *el, err_t *e)
{
    double k_y, k_m;
    int rc = valve_stack_roark(s->a, s->b, s->r0, s->nu, &k_y, &k_m, e);
    if (rc)
        return rc;
    plate_shape_t sh = {
        s->a, s->b, s->r0, k_m * s->a * s->a, (s->a * s->a - s->r0 * s->r0) / (2.0 * s->b), 0.0};
    sh.y_a = shape_y(&sh, s->a);
    double m = 0.0, whole = 0.0, h = 0.0;
    for (int k = 0; k < s->n_entries; k++) {
        const valve_stack_entry_t *en = &s->entry[k];
        double r = fmin(en->radius, s->a), th = en->count * en->thickness;
        m += p->disc_density * th * shape_integral(&sh, t, 2, s->b, r);
        whole += p->disc_density * th * M_PI * (en->radius * en->radius - s->b * s->b);
        h += th;
    }
    double beta = 2.0 * LAMB_PLATE_FACTOR * (rho_f / p->disc_density) * (s->a / h); /* two faces */
    const double dz = 1e-6; /* a micron: the law's first segment (linear from the seat) */
    el->dry_mass = m;
    el->disc_mass = whole;
    el->mass = m * (1.0 + p->added_mass_scale * beta);
    el->area = shape_integral(&sh, t, 1, s->r0, s->a);
    el->stiffness = el->area *
                    (valve_stack_pressure_for_lift(s, dz) - valve_stack_pressure_for_lift(s, 0)) /
                    dz;
    el->travel = INFINITY;
    finish_element(el, p, p->stack_damping_ratio);
    return SO_OK;
}

/* The check valve: a rigid plate on the port (the pressure acts on A_p) held
 * by a spring that opens it from p_open at its seat to p_full at its stop
 * (§4's ramp); the oil adds a disc's added mass (8/3) rho_f R^3 (Lamb,
 * Hydrodynamics, 6th ed., 1932, §108: a disc moving broadside, the hole
 * neglected: an upper bound). */
static void check_element(const valve_path_t *path, const valve_dynamics_params_t *p, double rho_f,
                          double p_open, double p_full, valve_element_t *el)
{
    double ro = 0.5 * p->check_outer_diameter, ri = 0.5 * p->check_inner_diameter;
    el->dry_mass = el->disc_mass =
        p->disc_density * M_PI * (ro * ro - ri * ri) * p->check_thickness;
    el->mass = el->dry_mass + p->added_mass_scale * 8.0 / 3.0 * rho_f * ro * ro * ro;
    el->area = path->port_area;
    el->stiffness = el->area * (p_full - p_open) / p->check_lift;
    el->travel = p->check_lift;
    finish_element(el, p, p->check_damping_ratio);
}

static int check_params(const valve_dynamics_params_t *p, double p_open, double p_full, err_t *e)
{
    if (!(p->disc_density > 0 && p->check_thickness > 0 && p->check_lift > 0 &&
          p->check_outer_diameter > p->check_inner_diameter))
        return err_set(e, SO_ERR_INPUT,
                       "valve_dynamics.enabled needs disc_density_kg_per_m3 > 0, "
                       "check_thickness_mm > 0, check_lift_mm > 0 and check_outer_diameter_mm > "
                       "check_inner_diameter_mm");
    if (!(p_full > p_open))
        return err_set(e, SO_ERR_INPUT,
                       "valve_dynamics: the check valve's spring needs "
                       "restrictions.check_full_pressure_bar > check_open_pressure_bar");
    return SO_OK;
}

int valve_dyn_create(const case_t *c, valve_net_t *n, valve_dyn_t **out, err_t *e)
{
    const valve_dynamics_params_t *p = &c->valve_dynamics;
    valve_dyn_t *v = calloc(1, sizeof *v);
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(SHAPE_POINTS);
    int rc = SO_OK;
    if (!v || !t) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto done;
    }
    v->net = n;
    v->leak_coeff = valve_net_leak_coefficient(n);
    valve_net_check_ramp(n, &v->p_open, &v->p_full);
    if ((rc = check_params(p, v->p_open, v->p_full, e)))
        goto done;
    fluid_params_t fl; /* the oil at its operating temperature, as valve_net */
    fluid_at_temperature(&c->fluid, c->fluid.temperature, &fl);
    for (int k = 0; k < DIR_COUNT; k++) {
        const valve_path_t *path = valve_net_path(n, (direction_t)k);
        rc = stack_element(&path->stack, p, fl.density, t, &v->el[k][VALVE_DYN_STACK], e);
        if (rc) {
            err_prefix(e, "%s valve", direction_name((direction_t)k));
            goto done;
        }
        check_element(path, p, fl.density, v->p_open, v->p_full, &v->el[k][VALVE_DYN_CHECK]);
    }
done:
    if (t)
        gsl_integration_glfixed_table_free(t);
    if (rc) {
        free(v);
        return rc;
    }
    *out = v;
    return SO_OK;
}

void valve_dyn_free(valve_dyn_t *v)
{
    free(v);
}

const valve_element_t *valve_dyn_element(const valve_dyn_t *v, direction_t dir, int kind)
{
    return &v->el[dir][kind];
}

void valve_dyn_rest(const valve_dyn_t *v, double *w)
{
    for (int k = 0; k < DIR_COUNT; k++) {
        const valve_stack_t *s = &valve_net_path(v->net, (direction_t)k)->stack;
        const valve_element_t *st = &v->el[k][VALVE_DYN_STACK], *ck = &v->el[k][VALVE_DYN_CHECK];
        /* k_s x = A (0 - q(0)): the preload presses each into its seat */
        w[VALVE_DYN_LIFT(k, VALVE_DYN_STACK)] =
            -st->area * valve_stack_pressure_for_lift(s, 0.0) / st->seat_stiffness;
        w[VALVE_DYN_LIFT(k, VALVE_DYN_CHECK)] = -ck->area * v->p_open / ck->seat_stiffness;
        w[VALVE_DYN_LIFT(k, VALVE_DYN_STACK) + 1] = w[VALVE_DYN_LIFT(k, VALVE_DYN_CHECK) + 1] = 0.0;
    }
}

double valve_dyn_lift(const double *w, direction_t dir, int kind)
{
    return fmax(w[VALVE_DYN_LIFT(dir, kind)], 0.0);
}

/* The seat below x = 0 and the stop above x = travel: a spring-dashpot that
 * pushes only (a contact cannot pull), N. */
static double contact_force(const valve_element_t *el, double x, double xd)
{
    double f = 0.0;
    if (x < 0.0)
        f = fmax(0.0, -el->seat_stiffness * x - el->seat_damping * xd);
    else if (x > el->travel)
        f = fmin(0.0, -el->seat_stiffness * (x - el->travel) - el->seat_damping * xd);
    return f;
}

/* m x'' = A (p - q(x)) - c x' + F_seat: the element's acceleration, m/s^2. */
static double element_accel(const valve_element_t *el, double load, double hold, double x,
                            double xd)
{
    return (el->area * (load - hold) - el->damping * xd + contact_force(el, x, xd)) / el->mass;
}

double valve_dyn_eval(valve_dyn_t *v, double dp, const double *w, double *dw)
{
    double q = v->leak_coeff * dp;
    for (int k = 0; k < DIR_COUNT; k++) {
        const int is = VALVE_DYN_LIFT(k, VALVE_DYN_STACK), ic = VALVE_DYN_LIFT(k, VALVE_DYN_CHECK);
        const valve_element_t *ck = &v->el[k][VALVE_DYN_CHECK];
        double sign = k == DIR_REBOUND ? 1.0 : -1.0, dpp = sign * dp, u;
        double opening = orifice_check_opening(0.0, 1.0, w[ic] / ck->travel); /* S of §4 */
        double qp =
            valve_net_path_flow_lifted(v->net, (direction_t)k, dpp, opening, fmax(w[is], 0.0), &u);
        if (!isfinite(qp))
            return NAN;
        q += sign * qp;
        if (!dw)
            continue;
        /* the stack, loaded by the junction, held by its static law (§5) */
        const valve_stack_t *s = &valve_net_path(v->net, (direction_t)k)->stack;
        double hold = valve_stack_pressure_for_lift(s, w[is]);
        dw[is] = w[is + 1];
        dw[is + 1] = element_accel(&v->el[k][VALVE_DYN_STACK], u, hold, w[is], w[is + 1]);
        /* the check valve, loaded by its port's drop, held by the ramp's spring */
        double xi = fmin(fmax(w[ic] / ck->travel, 0.0), 1.0);
        hold = v->p_open + (v->p_full - v->p_open) * xi;
        dw[ic] = w[ic + 1];
        dw[ic + 1] = element_accel(ck, dpp - u, hold, w[ic], w[ic + 1]);
    }
    return q;
}
