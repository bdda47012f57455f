#include "simulate.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "damper.h"
#include "fluid.h"
#include "rig.h"
#include "valve_net.h"

/* State layout.  Rig: damper pressures, top-mount deflection and rate, actuator
 * position and rate, chamber pressures, spool and rate, error integral, then
 * the two energy integrals.  Dyno: damper pressures and the energy integrals. */
enum { S_PR, S_PC, S_Y, S_YD, S_XA, S_XAD, S_PA, S_PB, S_XS, S_XSD, S_IE, S_W, S_D, S_RIG_N };
enum { D_PR, D_PC, D_W, D_D, S_DYNO_N };

/* Stiff link standing in for a locked damper: 4 kHz against m1, damping 0.2. */
#define LOCK_STIFFNESS 1e9

typedef struct {
    const case_t *c;
    const design_t *d;
    const sim_options_t *o;
    valve_net_t *net;
    valve_lut_t *lut;
    double a_reb;
    double y0;       /* static top-mount deflection */
    double f_static; /* F_d at rest */
    double lock_damping;
    char rhs_error[160];
} sim_ctx_t;

/* V_g = V_g0 (p_g0 / p_c)^(1/n); pow() is a measurable share of the right-hand
 * side, so the isothermal default skips it. */
static double gas_volume(const damper_params_t *p, double pc)
{
    double r = p->gas_pressure / pc;
    return p->gas_volume * (p->polytropic_index == 1.0 ? r : pow(r, 1.0 / p->polytropic_index));
}

/* Damper chamber model, MODEL.md §3: returns F_d and fills dp_r/dt, dp_c/dt, and
 * the dissipated power.  Returns -1 if a pressure left the physical range. */
static int damper_rhs(sim_ctx_t *s, double pr, double pc, double x, double xd, double *dpr,
                      double *dpc, double *fd, double *diss_power)
{
    const damper_params_t *p = &s->c->damper;
    const fluid_params_t *fl = &s->c->fluid;
    if (!(pr > 0.0) || !(pc > 0.0) || !isfinite(pr) || !isfinite(pc))
        return -1;
    double vr = p->rebound_volume - s->a_reb * x;
    double vg = gas_volume(p, pc);
    double vc = p->compression_volume + p->gas_volume + p->piston_area * x - vg;
    if (!(vr > 0.0) || !(vc > 0.0))
        return -1;
    double dp = pr - pc;
    double q = s->lut ? valve_lut_flow(s->lut, dp, NULL) : valve_net_flow(s->net, dp, NULL);
    double rho_r = fluid_density(fl, pr), rho_c = fluid_density(fl, pc);
    /* one mass flow leaves one chamber and enters the other: oil mass is conserved
     * exactly by the equations (§10 item 5); the mean density keeps it smooth */
    double mdot = 0.5 * (rho_r + rho_c) * q;
    double kr = fluid_bulk_modulus(fl, pr), kc = fluid_bulk_modulus(fl, pc);
    *dpr = kr / vr * (s->a_reb * xd - mdot / rho_r); /* §3 */
    *dpc =
        (mdot / rho_c - p->piston_area * xd) / (vc / kc + vg / (p->polytropic_index * pc)); /* §3 */
    double friction = damper_friction(p, xd);
    *fd = pr * s->a_reb - pc * p->piston_area + p->atmospheric_pressure * p->rod_area +
          friction; /* §3 */
    *diss_power = dp * q + friction * xd;
    return 0;
}

static double command(const sim_ctx_t *s, double t, double *rdot)
{
    if (s->o->command_fn)
        return s->o->command_fn(t, rdot, s->o->command_arg);
    if (s->o->excitation) {
        double r;
        excitation_eval(s->o->excitation, t, &r, rdot);
        return r;
    }
    *rdot = 0.0;
    return 0.0;
}

/* The coupled rig of MODEL.md §7. */
static int rig_rhs(double t, const double *u, double *du, sim_ctx_t *s, double *rod_acc,
                   double *fd_out)
{
    const rig_params_t *r = &s->c->rig;
    const design_t *d = s->d;
    double x = (u[S_Y] - s->y0) - u[S_XA], xd = u[S_YD] - u[S_XAD];
    double fd = 0.0, pw = 0.0;
    du[S_PR] = du[S_PC] = 0.0;
    switch (s->o->damper) {
    case SIM_DAMPER_HYDRAULIC:
        if (damper_rhs(s, u[S_PR], u[S_PC], x, xd, &du[S_PR], &du[S_PC], &fd, &pw))
            return -1;
        break;
    case SIM_DAMPER_LOCKED:
        fd = s->f_static + LOCK_STIFFNESS * x + s->lock_damping * xd;
        break;
    case SIM_DAMPER_NONE:
        break;
    }
    double ftm = top_mount_force(&s->c->top_mount, d, u[S_Y], u[S_YD]);
    double yacc = (-ftm - fd) / s->c->damper.moving_mass; /* m1 y'' = -F_tm - F_d */

    double rdot, ref = command(s, t, &rdot);
    double err = ref - u[S_XA], errd = rdot - u[S_XAD];
    double dpab = u[S_PA] - u[S_PB];
    double ctl = r->output_scale * (r->p_gain * err + r->i_gain * u[S_IE] + r->d_gain * errd +
                                    r->ff_gain * rdot - r->dp_feedback * dpab); /* §7, D9 */
    double sat = ctl > 1.0 ? 1.0 : ctl < -1.0 ? -1.0 : ctl;
    double wv = 2.0 * M_PI * r->valve_frequency;
    if (s->o->spool_blocked) {
        du[S_XS] = du[S_XSD] = 0.0;
    } else {
        du[S_XS] = u[S_XSD];
        du[S_XSD] = wv * wv * (sat - u[S_XS]) - 2.0 * r->valve_damping * wv * u[S_XSD];
    }
    double qa, qb;
    rig_valve_flows(r, s->o->spool_blocked ? 0.0 : u[S_XS], u[S_PA], u[S_PB], &qa, &qb);
    double a = r->piston_area;
    double va = r->chamber_volume + a * u[S_XA], vb = r->chamber_volume - a * u[S_XA];
    if (!(va > 0) || !(vb > 0))
        return -1;
    double leak = r->leak_coefficient * dpab;
    du[S_PA] = r->bulk_modulus / va * (qa - a * u[S_XAD] - leak);
    du[S_PB] = r->bulk_modulus / vb * (-qb + a * u[S_XAD] + leak);
    du[S_XA] = u[S_XAD];
    du[S_XAD] = (a * dpab - r->piston_friction * u[S_XAD] + fd) / r->piston_mass;
    du[S_Y] = u[S_YD];
    du[S_YD] = yacc;
    du[S_IE] = err;
    du[S_W] = fd * xd;
    du[S_D] = pw;
    if (rod_acc)
        *rod_acc = yacc;
    if (fd_out)
        *fd_out = fd;
    return 0;
}

static void dyno_stroke(const sim_ctx_t *s, double t, double *x, double *xd)
{
    double w = 2.0 * M_PI * s->o->dyno_frequency, a = s->o->dyno_amplitude;
    *x = a * sin(w * t);
    *xd = a * w * cos(w * t);
    if (s->o->pulse_velocity != 0.0) {
        /* a 5 ms half-sine velocity pulse at t = 10 ms: a violent rebound blow */
        const double t0 = 0.01, tp = 0.005;
        double vp = s->o->pulse_velocity;
        if (t > t0 && t < t0 + tp) {
            *xd += vp * sin(M_PI * (t - t0) / tp);
            *x += vp * tp / M_PI * (1.0 - cos(M_PI * (t - t0) / tp));
        } else if (t >= t0 + tp) {
            *x += 2.0 * vp * tp / M_PI;
        }
    }
}

static int dyno_rhs(double t, const double *u, double *du, sim_ctx_t *s, double *fd_out)
{
    double x, xd, fd, pw;
    dyno_stroke(s, t, &x, &xd);
    if (damper_rhs(s, u[D_PR], u[D_PC], x, xd, &du[D_PR], &du[D_PC], &fd, &pw))
        return -1;
    du[D_W] = fd * xd;
    du[D_D] = pw;
    if (fd_out)
        *fd_out = fd;
    return 0;
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    sim_ctx_t *s = user;
    const double *u = N_VGetArrayPointer(y);
    double *du = N_VGetArrayPointer(ydot);
    int rc =
        s->o->mode == SIM_DYNO ? dyno_rhs(t, u, du, s, NULL) : rig_rhs(t, u, du, s, NULL, NULL);
    sunindextype n = N_VGetLength(y);
    for (sunindextype i = 0; !rc && i < n; i++)
        if (!isfinite(du[i]))
            rc = -1;
    if (rc) {
        snprintf(s->rhs_error, sizeof s->rhs_error,
                 "right-hand side not evaluable at t = %.6g s (pressure <= 0, volume <= 0 or "
                 "NaN)",
                 t);
        return 1; /* recoverable: CVODE retries with a smaller step */
    }
    return 0;
}

static void cv_error_handler(int code, const char *module, const char *function, char *msg,
                             void *user)
{
    sim_result_t *r = user;
    (void)code;
    /* keep the first (root-cause) message of a failure */
    if (!r->message[0])
        snprintf(r->message, sizeof r->message, "%s/%s: %s", module, function, msg);
}

void simulate_default_options(const case_t *c, sim_mode_t mode, sim_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->mode = mode;
    o->damper = SIM_DAMPER_HYDRAULIC;
    o->out_rate = c->excitation.sample_rate;
    o->t_record = c->excitation.transient;
    o->t_end = c->excitation.transient + c->excitation.record;
    o->dyno_amplitude = 0.025;
    o->dyno_frequency = 1.0;
}

void sim_result_free(sim_result_t *r)
{
    double **arrays[] = {&r->t,          &r->command,       &r->actuator, &r->extension,
                         &r->velocity,   &r->rod_acc,       &r->act_acc,  &r->force,
                         &r->p_rebound,  &r->p_compression, &r->oil_mass, &r->work,
                         &r->dissipation};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) {
        free(*arrays[i]);
        *arrays[i] = NULL;
    }
    r->n = 0;
}

static int alloc_outputs(sim_result_t *r, int n)
{
    double **arrays[] = {&r->t,          &r->command,       &r->actuator, &r->extension,
                         &r->velocity,   &r->rod_acc,       &r->act_acc,  &r->force,
                         &r->p_rebound,  &r->p_compression, &r->oil_mass, &r->work,
                         &r->dissipation};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) {
        *arrays[i] = calloc((size_t)n, sizeof(double));
        if (!*arrays[i])
            return -1;
    }
    return 0;
}

static double oil_mass(const sim_ctx_t *s, double pr, double pc, double x)
{
    const damper_params_t *p = &s->c->damper;
    double vr = p->rebound_volume - s->a_reb * x;
    double vg = gas_volume(p, pc);
    double vc = p->compression_volume + p->gas_volume + p->piston_area * x - vg;
    return fluid_density(&s->c->fluid, pr) * vr + fluid_density(&s->c->fluid, pc) * vc;
}

/* Store one output sample from the state u at time t. */
static void record(sim_ctx_t *s, sim_result_t *r, int k, double t, const double *u)
{
    double du[S_RIG_N] = {0}, fd = 0, acc = 0; /* zeros if the state is not evaluable */
    r->t[k] = t;
    if (s->o->mode == SIM_DYNO) {
        double x, xd;
        dyno_stroke(s, t, &x, &xd);
        dyno_rhs(t, u, du, s, &fd);
        r->command[k] = x;
        r->extension[k] = x;
        r->velocity[k] = xd;
        r->p_rebound[k] = u[D_PR];
        r->p_compression[k] = u[D_PC];
        r->oil_mass[k] = oil_mass(s, u[D_PR], u[D_PC], x);
        r->work[k] = u[D_W];
        r->dissipation[k] = u[D_D];
    } else {
        rig_rhs(t, u, du, s, &acc, &fd); /* the force balance at this instant */
        double rdot;
        r->command[k] = command(s, t, &rdot);
        r->actuator[k] = u[S_XA];
        r->extension[k] = (u[S_Y] - s->y0) - u[S_XA];
        r->velocity[k] = u[S_YD] - u[S_XAD];
        r->rod_acc[k] = acc;
        r->act_acc[k] = du[S_XAD];
        r->p_rebound[k] = u[S_PR];
        r->p_compression[k] = u[S_PC];
        r->oil_mass[k] = oil_mass(s, u[S_PR], u[S_PC], r->extension[k]);
        r->work[k] = u[S_W];
        r->dissipation[k] = u[S_D];
    }
    r->force[k] = fd;
}

int simulate_run(const case_t *c, const design_t *d, const sim_options_t *o, sim_result_t *r,
                 err_t *e)
{
    int rc = SO_OK;
    SUNContext ctx = NULL;
    N_Vector y = NULL, atol = NULL;
    SUNMatrix jac = NULL;
    SUNLinearSolver ls = NULL;
    void *mem = NULL;
    sim_ctx_t s = {0};
    memset(r, 0, sizeof *r);
    s.c = c;
    s.d = d;
    s.o = o;
    const damper_params_t *dp = &c->damper;
    const solver_params_t *sp = &c->solver;
    s.a_reb = dp->piston_area - dp->rod_area;
    s.f_static = o->damper == SIM_DAMPER_NONE ? 0.0 : damper_static_gas_force(dp, 0.0);
    s.lock_damping = 0.4 * sqrt(LOCK_STIFFNESS * dp->moving_mass);
    r->static_force = s.f_static;

    if (!(o->t_end > 0) || !(o->out_rate > 0) || o->t_record < 0 || o->t_record > o->t_end)
        return err_set(e, SO_ERR_INPUT,
                       "simulation: need t_end > 0, out_rate > 0 and "
                       "0 <= t_record <= t_end");
    if (o->mode == SIM_DYNO && !(o->dyno_amplitude > 0 && o->dyno_frequency > 0))
        return err_set(e, SO_ERR_INPUT, "dyno: amplitude and frequency must be > 0");
    if (o->mode == SIM_DYNO) {
        /* the stroke must stay inside the damper: rebound chamber and gas volume */
        double travel = fmin(dp->rebound_volume / s.a_reb, dp->gas_volume / dp->rod_area);
        double stroke = o->dyno_amplitude + 2.0 * fabs(o->pulse_velocity) * 0.005 / M_PI;
        if (stroke >= 0.9 * travel)
            return err_set(e, SO_ERR_INPUT,
                           "dyno: stroke amplitude %.1f mm exceeds the damper's travel (%.1f mm "
                           "to the end of the rebound chamber or gas volume): lower the "
                           "amplitude or raise the frequency",
                           stroke * 1e3, 0.9 * travel * 1e3);
    }
    if (o->mode == SIM_RIG && !o->excitation && !o->command_fn && !o->initial_actuator_velocity)
        return err_set(e, SO_ERR_INPUT, "rig simulation without a command");

    if ((rc = valve_net_create(c, d, &s.net, e)))
        goto cleanup;
    if (!o->direct_valves) {
        /* table range: well past the largest drop a 5 m/s stroke produces */
        if ((rc = valve_lut_create(s.net, sp->lut_points, 400e5, &s.lut, e)))
            goto cleanup;
    }
    if (o->mode == SIM_RIG && o->damper != SIM_DAMPER_NONE) {
        if ((rc = top_mount_deflection(&c->top_mount, d, -s.f_static, &s.y0, e)))
            goto cleanup;
    }

    int n = o->mode == SIM_DYNO ? S_DYNO_N : S_RIG_N;
    if (SUNContext_Create(NULL, &ctx)) {
        rc = err_set(e, SO_ERR_RUN, "SUNContext_Create failed");
        goto cleanup;
    }
    y = N_VNew_Serial(n, ctx);
    atol = N_VNew_Serial(n, ctx);
    if (!y || !atol) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    double *u = N_VGetArrayPointer(y), *at = N_VGetArrayPointer(atol);
    if (o->mode == SIM_DYNO) {
        u[D_PR] = u[D_PC] = dp->gas_pressure;
        u[D_W] = u[D_D] = 0.0;
        at[D_PR] = at[D_PC] = sp->atol_pressure;
        at[D_W] = at[D_D] = 1e-6;
    } else {
        const rig_params_t *rg = &c->rig;
        /* start at equilibrium: the actuator carries -F_d, the spool is at null with
         * the controller integral preset to hold it there (§7) */
        double dpab = -s.f_static / rg->piston_area;
        double pm = 0.5 * (rg->supply_pressure + rg->tank_pressure);
        u[S_PR] = u[S_PC] = dp->gas_pressure;
        u[S_Y] = s.y0;
        u[S_YD] = 0.0;
        u[S_XA] = 0.0;
        u[S_XAD] = o->initial_actuator_velocity;
        u[S_PA] = pm + 0.5 * dpab;
        u[S_PB] = pm - 0.5 * dpab;
        u[S_XS] = u[S_XSD] = 0.0;
        u[S_IE] = rg->i_gain > 0 ? rg->dp_feedback * dpab / rg->i_gain : 0.0;
        u[S_W] = u[S_D] = 0.0;
        if (o->damper == SIM_DAMPER_LOCKED)
            u[S_YD] = o->initial_actuator_velocity; /* m1 moves with the locked damper */
        at[S_PR] = at[S_PC] = at[S_PA] = at[S_PB] = sp->atol_pressure;
        at[S_Y] = at[S_XA] = sp->atol_position;
        at[S_YD] = at[S_XAD] = sp->atol_velocity;
        at[S_XS] = 1e-7;
        at[S_XSD] = 1e-4;
        at[S_IE] = sp->atol_position * 1e-2;
        at[S_W] = at[S_D] = 1e-6;
    }

    mem = CVodeCreate(CV_BDF, ctx);
    if (!mem || CVodeInit(mem, cv_rhs, 0.0, y) != CV_SUCCESS ||
        CVodeSVtolerances(mem, sp->rtol, atol) != CV_SUCCESS) {
        rc = err_set(e, SO_ERR_RUN, "CVODE set-up failed");
        goto cleanup;
    }
    CVodeSetErrHandlerFn(mem, cv_error_handler, r);
    CVodeSetUserData(mem, &s);
    CVodeSetMaxNumSteps(mem, sp->max_steps);
    if (sp->max_step > 0)
        CVodeSetMaxStep(mem, sp->max_step);
    /* Dense direct solver with CVODE's difference-quotient Jacobian: with at most
     * 13 states a DQ Jacobian costs 13 right-hand sides and is needed only when
     * Newton stalls, while an analytic one would have to differentiate the
     * valve table, the emulsion law and the saturating controller. */
    jac = SUNDenseMatrix(n, n, ctx);
    ls = SUNLinSol_Dense(y, jac, ctx);
    if (!jac || !ls || CVodeSetLinearSolver(mem, ls, jac) != CV_SUCCESS) {
        rc = err_set(e, SO_ERR_RUN, "CVODE linear solver set-up failed");
        goto cleanup;
    }

    double dt = 1.0 / o->out_rate;
    int first = (int)ceil(o->t_record / dt - 1e-9);
    int last = (int)floor(o->t_end / dt + 1e-9);
    int nout = last - first + 1;
    if (nout < 1 || alloc_outputs(r, nout)) {
        rc = err_set(e, SO_ERR_RUN, "out of memory for %d output samples", nout);
        goto cleanup;
    }
    clock_t c0 = clock();
    double t = 0.0;
    int k = 0;
    if (first == 0)
        record(&s, r, k++, 0.0, u);
    for (int i = first > 0 ? first : 1; i <= last; i++) {
        double tout = i * dt;
        int flag = CVode(mem, tout, y, &t, CV_NORMAL);
        if (flag < 0) {
            char *name = CVodeGetReturnFlagName(flag);
            char detail[400];
            snprintf(detail, sizeof detail, "%.399s", r->message[0] ? r->message : s.rhs_error);
            snprintf(r->message, sizeof r->message, "%s: %s", name ? name : "CV_FAILURE", detail);
            free(name);
            r->cvode_flag = flag;
            rc = err_set(e, SO_ERR_RUN, "CVODE failed at t = %.6g s: %s", t, r->message);
            break;
        }
        u = N_VGetArrayPointer(y);
        record(&s, r, k++, tout, u);
    }
    r->n = k;
    r->stats.wall = (double)(clock() - c0) / CLOCKS_PER_SEC;
    r->stats.simulated = t;
    CVodeGetNumSteps(mem, &r->stats.steps);
    CVodeGetNumRhsEvals(mem, &r->stats.rhs_evals);
    CVodeGetNumLinRhsEvals(mem, &r->stats.lin_rhs_evals);
    CVodeGetNumJacEvals(mem, &r->stats.jac_evals);
    CVodeGetNumErrTestFails(mem, &r->stats.err_test_fails);
    CVodeGetNumNonlinSolvConvFails(mem, &r->stats.conv_fails);
    CVodeGetNumLinSolvSetups(mem, &r->stats.lin_setups);
cleanup:
    if (mem)
        CVodeFree(&mem);
    if (ls)
        SUNLinSolFree(ls);
    if (jac)
        SUNMatDestroy(jac);
    if (y)
        N_VDestroy(y);
    if (atol)
        N_VDestroy(atol);
    if (ctx)
        SUNContext_Free(&ctx);
    valve_lut_free(s.lut);
    valve_net_free(s.net);
    if (rc == SO_OK && r->cvode_flag == 0)
        r->message[0] = '\0';
    return rc;
}
