/* simulate — the dynamic damper on the dyno or the rig, integrated with CVODE.
 *
 * Cost (issue 9, measured with perf on a 32 s record of #19): CVODE's own work
 * (dense LU and solves, vector operations) dominates; the right-hand side is a
 * small share.  So the state is kept small (the energy integrals W and D are
 * states only when asked for), the Jacobian is analytic (a difference-quotient
 * one costs n right-hand sides each time Newton needs a new one), and the BDF
 * order is capped (see SIM_BDF_MAX_ORDER).  The installed SUNDIALS is built
 * without optimization, so its vector, matrix and LU kernels are replaced by
 * compiled ones (cvode_kernels.h, with the figures).  The right-hand side and
 * its Jacobian are in sim_model.c. */
#include "simulate.h"

#include <cvode/cvode.h>
#include <gsl/gsl_eigen.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "cvode_compat.h"
#include "cvode_kernels.h"
#include "damper.h"
#include "rig.h"
#include "sim_model.h"
#include "units.h"

/* Absolute tolerances of the states the case does not set. */
/* The spool's: it is the servo valve's internal state, seen by the rod only
 * through the actuator flow.  At 1e-7 and 1e-4 1/s it set the step in a
 * quarter of the output samples (CVodeGetEstLocalErrors, #19, 32 s record);
 * 1e-5 and 1e-2 1/s: 8.6 % fewer steps, eps_PSD 0.137395 against 0.137456
 * before and 0.137089 at rtol 1e-7. */
#define ATOL_SPOOL      1e-5 /* spool position, fraction of full opening */
#define ATOL_SPOOL_RATE 1e-2 /* 1/s */
#define ATOL_IE_PER_POS 1e-2 /* error integral: atol_position times this, m s */
#define ATOL_ENERGY     1e-6 /* J */
/* The valve elements' lifts and rates (model.md §4.1).  A stack near its
 * opening pressure lifts by tenths of a micron: at the positions' 1e-9 m the
 * lift went unresolved (the 0.1 Hz dyno of #19 0.35 % off the quasi-static
 * force in compression, 0.09 % at 1e-11).  eps_PSD of #19: 0.125369 at
 * these, 0.125459 with the lifts' 1e-12, 0.125402 with the rates' 1e-8. */
#define ATOL_VALVE_LIFT 1e-11 /* m */
#define ATOL_VALVE_RATE 1e-6  /* m/s */

/* simulate_jacobian_check's central differences: a relative step, or a
 * thousand absolute tolerances for a state near 0 (plain ratios, no units). */
#define FD_STEP      1e-6 /* relative step (a ratio) */
#define FD_STEP_ATOL 1e-3 /* absolute tolerances per step (a ratio) */

/* Highest BDF order.  Orders 4 and 5 are not A(alpha)-stable near the imaginary
 * axis, where the lightly damped rig and top-mount modes sit: CVODE then rejects
 * more steps.  #19, 32 s record, rtol 1e-4: order 5 took 154.8 k steps, 220 k
 * right-hand sides, 6781 error-test failures and 18.6 k LU set-ups; order 3
 * 159.0 k steps, 208 k, 4561 and 15.6 k, about 10 % less time; eps_PSD
 * 0.1376 and 0.1375 against 0.1371 at rtol 1e-7 (bench_psd). */
#define SIM_BDF_MAX_ORDER 3

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    sim_ctx_t *s = user;
    const double *u = N_VGetArrayPointer(y);
    double *du = N_VGetArrayPointer(ydot);
    int rc = sim_rhs(s, t, u, du);
    for (int i = 0; !rc && i < s->n; i++)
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

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void *user, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    /* recoverable: CVODE retries with a smaller step */
    return sim_jac(user, t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(jac)) ? 1 : 0;
}

/* CVODE's errors (cvode_compat: SUNDIALS 6 and 7 alike) */
static void cv_error(void *user, const char *where, const char *msg)
{
    sim_result_t *r = user;
    /* keep the first (root-cause) message of a failure */
    if (!r->message[0])
        snprintf(r->message, sizeof r->message, "%s: %s", where, msg);
}

void simulate_default_options(const case_t *c, sim_mode_t mode, sim_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->mode = mode;
    o->damper = SIM_DAMPER_HYDRAULIC;
    o->out_rate = c->excitation.sample_rate;
    o->t_record = c->excitation.transient;
    o->t_end = c->excitation.transient + c->excitation.record;
    o->dyno_amplitude = 25 * MM;
    o->dyno_frequency = 1.0;
}

/* The output arrays; work and dissipation come last (only with energy). */
#define N_OUTPUTS 13
static void output_arrays(sim_result_t *r, double **a[N_OUTPUTS])
{
    double **all[N_OUTPUTS] = {&r->t,          &r->command,  &r->actuator,      &r->extension,
                               &r->velocity,   &r->rod_acc,  &r->act_acc,       &r->force,
                               &r->p_rebound,  &r->oil_mass, &r->p_compression, &r->work,
                               &r->dissipation};
    memcpy(a, all, sizeof all);
}

_Static_assert(SIM_VALVE_ELEMENTS == VALVE_DYN_ELEMENTS, "one lift output per element");

double sim_tracking_amplitude_db(const sim_tracking_t *t)
{
    return t && t->samples > 0 && t->command_rms > 0
               ? 20.0 * log10(t->actuator_rms / t->command_rms)
               : NAN;
}

void sim_tracking_describe(const sim_tracking_t *t, char *buf, size_t n)
{
    if (n > 0)
        buf[0] = '\0';
    if (!t || t->samples < 1 || !(t->command_rms > 0))
        return;
    snprintf(buf, n,
             "amplitude %+.2f dB of the command's rms, tracking error %.3g of it, servo valve at "
             "full opening %.3g %% and load pressure beyond %.0f %% of the supply %.3g %% of "
             "the record",
             sim_tracking_amplitude_db(t), t->error_rms / t->command_rms, 100.0 * t->saturated,
             100.0 * SIM_LOAD_PRESSURE_SHARE, 100.0 * t->starved);
}

int sim_tracking_warning(const sim_tracking_t *t, char *buf, size_t n)
{
    if (n > 0)
        buf[0] = '\0';
    if (!t || t->samples < 1 || !(t->command_rms > 0))
        return 0;
    double db = sim_tracking_amplitude_db(t);
    bool amp = !(fabs(db) <= SIM_AMPLITUDE_TOL_DB), sat = t->saturated > SIM_LIMIT_SHARE,
         starved = t->starved > SIM_LIMIT_SHARE;
    if (!amp && !sat && !starved)
        return 0;
    /* every number: the ones within their limits tell which cause it is */
    snprintf(buf, n,
             "the rig did not carry out its command: amplitude %+.2f dB of the command's rms "
             "(limit +-%.1f dB), servo valve at full opening %.1f %% and load pressure beyond "
             "%.0f %% of the supply %.1f %% of the record (limits %.0f %%); the spectrum is of "
             "another test than the one asked for: check rig.supply_pressure_bar, "
             "rig.valve_flow_gain_m3_per_s_sqrtPa and the controller's gains",
             db, SIM_AMPLITUDE_TOL_DB, 100.0 * t->saturated, 100.0 * SIM_LOAD_PRESSURE_SHARE,
             100.0 * t->starved, 100.0 * SIM_LIMIT_SHARE);
    return 1;
}

void sim_result_free(sim_result_t *r)
{
    double **a[N_OUTPUTS];
    output_arrays(r, a);
    for (int i = 0; i < N_OUTPUTS; i++) {
        free(*a[i]);
        *a[i] = NULL;
    }
    for (int i = 0; i < SIM_VALVE_ELEMENTS; i++) {
        free(r->valve_lift[i]);
        r->valve_lift[i] = NULL;
    }
    r->n = 0;
}

/* The outputs of accelerations_only: their indices in output_arrays. */
static const int ACC_OUTPUTS[] = {0, 5, 6, 7};

static int alloc_outputs(sim_result_t *r, int n, const sim_options_t *o, bool lifts)
{
    for (int i = 0; lifts && i < SIM_VALVE_ELEMENTS; i++)
        if (!(r->valve_lift[i] = calloc((size_t)n, sizeof(double))))
            return -1;
    double **a[N_OUTPUTS];
    output_arrays(r, a);
    bool rod = o->rod_acc_only && o->mode == SIM_RIG;
    bool few = (o->accelerations_only || rod) && o->mode == SIM_RIG;
    int m = rod         ? 1
            : few       ? (int)(sizeof ACC_OUTPUTS / sizeof ACC_OUTPUTS[0])
            : o->energy ? N_OUTPUTS
                        : N_OUTPUTS - 2;
    for (int j = 0; j < m; j++) {
        int i = rod ? ACC_OUTPUTS[1] : few ? ACC_OUTPUTS[j] : j; /* ACC_OUTPUTS[1]: rod_acc */
        *a[i] = calloc((size_t)n, sizeof(double));
        if (!*a[i])
            return -1;
    }
    return 0;
}

/* The tracking sums of one output sample (integrate takes the roots).  Every
 * SIM_TRACKING_EVERY-th sample only: at every one, the command's spline and
 * the controller cost 3 % of a rig run (bench_vs psd_ms, 5 pairs: B/A
 * 1.032); every 8th (512 Hz on a command below 30 Hz) 1 024 samples of a 2 s
 * record still resolve the 1 % limits. */
static void track(sim_ctx_t *s, sim_result_t *r, double t, const double *u)
{
    sim_tracking_t *tr = &r->tracking;
    const rig_params_t *rg = &s->c->rig;
    double rdot, ref = sim_command(s, t, &rdot), err = ref - u[S_XA];
    tr->error_rms += err * err;
    tr->command_rms += ref * ref;
    tr->actuator_rms += u[S_XA] * u[S_XA];
    tr->starved += fabs(u[S_PA] - u[S_PB]) >
                   SIM_LOAD_PRESSURE_SHARE * (rg->supply_pressure - rg->tank_pressure);
    tr->saturated += fabs(sim_rig_control(s, ref, rdot, u)) > 1.0;
    tr->samples++;
}

/* Store one output sample from the state u at time t. */
static void record(sim_ctx_t *s, sim_result_t *r, int k, double t, const double *u)
{
    double du[SIM_STATES_MAX] = {0}, fd = 0, acc = 0; /* zeros if the state is not evaluable */
    if (r->t)                                         /* NULL: rod_acc_only */
        r->t[k] = t;
    for (int i = 0; r->valve_lift[0] && i < SIM_VALVE_ELEMENTS; i++)
        r->valve_lift[i][k] = u[s->iv + 2 * i];
    if (s->o->mode == SIM_DYNO) {
        double x, xd;
        sim_dyno_stroke(s, t, &x, &xd);
        sim_dyno_rhs(t, u, du, s, &fd);
        r->command[k] = x;
        r->extension[k] = x;
        r->velocity[k] = xd;
        r->p_rebound[k] = sim_chamber_pressure(s, u[D_PR]);
        r->p_compression[k] = sim_chamber_pressure(s, u[D_PC]);
        r->oil_mass[k] = sim_oil_mass(s, u[D_PR], u[D_PC], x);
    } else {
        double act_acc = 0;
        if (sim_rig_outputs(t, u, s, &fd, &acc, &act_acc)) /* the force balance now */
            fd = acc = act_acc = 0;
        r->rod_acc[k] = acc;
        r->mount_peak = fmax(r->mount_peak, fabs(u[S_Y] - s->y0)); /* every rig run */
        if (k % SIM_TRACKING_EVERY == 0)
            track(s, r, t, u);
        if (!r->act_acc) /* rod_acc_only */
            return;
        r->act_acc[k] = act_acc;
        r->force[k] = fd;
        if (!r->command) /* accelerations_only */
            return;
        double rdot;
        r->command[k] = sim_command(s, t, &rdot);
        r->actuator[k] = u[S_XA];
        r->extension[k] = (u[S_Y] - s->y0) - u[S_XA];
        r->velocity[k] = u[S_YD] - u[S_XAD];
        r->p_rebound[k] = sim_chamber_pressure(s, u[S_PR]);
        r->p_compression[k] = sim_chamber_pressure(s, u[S_PC]);
        r->oil_mass[k] = sim_oil_mass(s, u[S_PR], u[S_PC], r->extension[k]);
    }
    if (s->iw >= 0) {
        r->work[k] = u[s->iw + E_W];
        r->dissipation[k] = u[s->iw + E_D];
    }
    r->force[k] = fd;
}

static int check_options(const case_t *c, const sim_options_t *o, err_t *e)
{
    fluid_params_t fl;
    damper_params_t op; /* the gas side at the operating temperature */
    const damper_params_t *dp = &op;
    int rc = damper_operating_at(c, c->fluid.temperature, &fl, &op, e);
    if (rc)
        return rc;
    if (!(o->t_end > 0) || !(o->out_rate > 0) || o->t_record < 0 || o->t_record > o->t_end)
        return err_set(e, SO_ERR_INPUT,
                       "simulation: need t_end > 0, out_rate > 0 and "
                       "0 <= t_record <= t_end");
    if (o->mode == SIM_DYNO && !(o->dyno_amplitude > 0 && o->dyno_frequency > 0))
        return err_set(e, SO_ERR_INPUT, "dyno: amplitude and frequency must be > 0");
    if (o->mode == SIM_DYNO) {
        /* the stroke must stay inside the damper: rebound chamber and gas volume */
        double a_reb = dp->piston_area - dp->rod_area;
        double travel = fmin(dp->rebound_volume / a_reb, dp->gas_volume / dp->rod_area);
        double stroke = o->dyno_amplitude + 2.0 * fabs(o->pulse_velocity) * 5 * MS / M_PI;
        if (stroke >= 0.9 * travel)
            return err_set(e, SO_ERR_INPUT,
                           "dyno: stroke amplitude %.1f mm exceeds the damper's travel (%.1f mm "
                           "to the end of the rebound chamber or gas volume): lower the "
                           "amplitude or raise the frequency",
                           stroke / MM, 0.9 * travel / MM);
    }
    if (o->mode == SIM_RIG && !o->excitation && !o->command_fn && !o->initial_actuator_velocity)
        return err_set(e, SO_ERR_INPUT, "rig simulation without a command");
    return SO_OK;
}

/* The model's side of a run: valve network, look-up table, static deflection. */
static int ctx_init(sim_ctx_t *s, const case_t *c, const design_t *d, const sim_options_t *o,
                    err_t *e)
{
    const damper_params_t *dp = &s->damper;
    int rc;
    memset(s, 0, sizeof *s);
    s->c = c;
    s->d = d;
    s->o = o;
    if ((rc = sim_ctx_operating(s, e)))
        return rc;
    s->a_reb = dp->piston_area - dp->rod_area;
    s->f_static = o->damper == SIM_DAMPER_NONE ? 0.0 : damper_static_gas_force(dp, 0.0);
    s->lock_damping = 0.4 * sqrt(LOCK_STIFFNESS * dp->moving_mass);
    int base = o->mode == SIM_DYNO ? S_DYNO_N : S_RIG_N;
    bool dyn = c->valve_dynamics.enabled && o->damper == SIM_DAMPER_HYDRAULIC;
    s->iv = dyn ? base : -1;
    base += dyn ? VALVE_DYN_STATES : 0;
    s->n = o->energy ? base + E_N : base;
    s->iw = o->energy ? base : -1;
    if ((rc = valve_net_create(c, d, &s->net, e)))
        return rc;
    if (dyn && (rc = valve_dyn_create(c, s->net, &s->vd, e)))
        return rc;
    if (!dyn && !o->direct_valves &&
        (rc = valve_lut_create(s->net, c->solver.lut_points, VALVE_LUT_DP_MAX, &s->lut, e)))
        return rc;
    if (o->mode == SIM_RIG && o->damper != SIM_DAMPER_NONE)
        return top_mount_deflection(&c->top_mount, d, -s->f_static, &s->y0, e);
    return SO_OK;
}

/* Initial state and absolute tolerances. */
static void initial_state(const sim_ctx_t *s, double *u, double *at)
{
    const case_t *c = s->c;
    const damper_params_t *dp = &s->damper;
    const solver_params_t *sp = &c->solver;
    if (s->o->mode == SIM_DYNO) {
        u[D_PR] = u[D_PC] = sim_chamber_state(s, dp->gas_pressure);
        at[D_PR] = at[D_PC] = sp->atol_pressure;
    } else {
        const rig_params_t *rg = &c->rig;
        /* start at equilibrium: the actuator carries -F_d, the spool is at null with
         * the controller integral preset to hold it there (§7) */
        double dpab = -s->f_static / rg->piston_area;
        double pm = 0.5 * (rg->supply_pressure + rg->tank_pressure);
        u[S_PR] = u[S_PC] = sim_chamber_state(s, dp->gas_pressure);
        u[S_Y] = s->y0;
        u[S_YD] = 0.0;
        u[S_XA] = 0.0;
        u[S_XAD] = s->o->initial_actuator_velocity;
        u[S_PA] = pm + 0.5 * dpab;
        u[S_PB] = pm - 0.5 * dpab;
        u[S_XS] = u[S_XSD] = 0.0;
        u[S_IE] = rg->i_gain > 0 ? rg->dp_feedback * dpab / rg->i_gain : 0.0;
        if (s->o->damper == SIM_DAMPER_LOCKED)
            u[S_YD] = s->o->initial_actuator_velocity; /* m1 moves with the locked damper */
        at[S_PR] = at[S_PC] = at[S_PA] = at[S_PB] = sp->atol_pressure;
        at[S_Y] = at[S_XA] = sp->atol_position;
        at[S_YD] = at[S_XAD] = sp->atol_velocity;
        at[S_XS] = ATOL_SPOOL;
        at[S_XSD] = ATOL_SPOOL_RATE;
        at[S_IE] = sp->atol_position * ATOL_IE_PER_POS;
    }
    if (s->iv >= 0) {
        valve_dyn_rest(s->vd, u + s->iv);
        for (int i = 0; i < VALVE_DYN_STATES; i += 2) {
            at[s->iv + i] = ATOL_VALVE_LIFT;
            at[s->iv + i + 1] = ATOL_VALVE_RATE;
        }
    }
    if (s->iw >= 0) {
        u[s->iw + E_W] = u[s->iw + E_D] = 0.0;
        at[s->iw + E_W] = at[s->iw + E_D] = ATOL_ENERGY;
    }
}

/* A run's solver objects; freed by run_close whatever was created. */
typedef struct {
    sim_ctx_t s;
    cvc_errors_t errors; /* CVODE's messages to the result (cv_error) */
    SUNContext ctx;
    N_Vector y, atol;
    SUNMatrix jac;
    SUNLinearSolver ls;
    void *mem;
} sim_run_t;

/* SUNDIALS examples' check_flag: a negative return is a failure. */
static int check_flag(int flag, const char *call, err_t *e)
{
    return flag < 0 ? err_set(e, SO_ERR_RUN, "CVODE: %s failed (flag %d)", call, flag) : SO_OK;
}

/* CVODE: BDF, Newton, dense direct solver with the analytic Jacobian (when the
 * valves come from the table, whose derivative is exact: with direct_valves the
 * network has no derivative and CVODE's difference quotients stand in). */
static int cvode_setup(sim_run_t *run, err_t *e)
{
    const solver_params_t *sp = &run->s.c->solver;
    int rc;
    if (!(run->mem = CVodeCreate(CV_BDF, run->ctx)))
        return err_set(e, SO_ERR_RUN, "CVodeCreate failed");
    void *mem = run->mem;
    if ((rc = cvc_cvode_errors(mem, &run->errors, e)) ||
        (rc = check_flag(CVodeInit(mem, cv_rhs, 0.0, run->y), "CVodeInit", e)) ||
        (rc = check_flag(CVodeSVtolerances(mem, sp->rtol, run->atol), "CVodeSVtolerances", e)) ||
        (rc = check_flag(CVodeSetUserData(mem, &run->s), "CVodeSetUserData", e)) ||
        (rc = check_flag(CVodeSetMaxNumSteps(mem, sp->max_steps), "CVodeSetMaxNumSteps", e)) ||
        (rc = check_flag(CVodeSetMaxOrd(mem, SIM_BDF_MAX_ORDER), "CVodeSetMaxOrd", e)))
        return rc;
    if (sp->max_step > 0 &&
        (rc = check_flag(CVodeSetMaxStep(mem, sp->max_step), "CVodeSetMaxStep", e)))
        return rc;
    if (run->s.o->stock_kernels) {
        run->jac = SUNDenseMatrix(run->s.n, run->s.n, run->ctx);
        run->ls = run->jac ? SUNLinSol_Dense(run->y, run->jac, run->ctx) : NULL;
    } else {
        run->jac = cvk_dense_matrix(run->s.n, run->ctx);
        run->ls = run->jac ? cvk_dense_solver(run->s.n, run->ctx) : NULL;
    }
    if (!run->ls)
        return err_set(e, SO_ERR_RUN, "CVODE dense linear solver: out of memory");
    if ((rc = check_flag(CVodeSetLinearSolver(mem, run->ls, run->jac), "CVodeSetLinearSolver", e)))
        return rc;
    if (run->s.lut && (rc = check_flag(CVodeSetJacFn(mem, cv_jac), "CVodeSetJacFn", e)))
        return rc;
    return SO_OK;
}

static void run_close(sim_run_t *run)
{
    if (run->mem)
        CVodeFree(&run->mem);
    if (run->ls)
        SUNLinSolFree(run->ls);
    if (run->jac)
        SUNMatDestroy(run->jac);
    if (run->y)
        N_VDestroy(run->y);
    if (run->atol)
        N_VDestroy(run->atol);
    if (run->ctx)
        SUNContext_Free(&run->ctx);
    valve_lut_free(run->s.lut);
    valve_dyn_free(run->s.vd);
    valve_net_free(run->s.net);
}

/* Everything up to the first step; on failure the caller still calls run_close. */
static int run_open(sim_run_t *run, const case_t *c, const design_t *d, const sim_options_t *o,
                    sim_result_t *r, err_t *e)
{
    int rc;
    memset(run, 0, sizeof *run);
    if ((rc = check_options(c, o, e)) || (rc = ctx_init(&run->s, c, d, o, e)))
        return rc;
    r->static_force = run->s.f_static;
    r->damper = run->s.damper;
    run->errors = (cvc_errors_t){cv_error, r};
    if ((rc = cvc_context_create(&run->errors, &run->ctx, e)))
        return rc;
    run->y = N_VNew_Serial(run->s.n, run->ctx);
    run->atol = N_VNew_Serial(run->s.n, run->ctx);
    if (!run->y || !run->atol)
        return err_set(e, SO_ERR_RUN, "out of memory");
    initial_state(&run->s, N_VGetArrayPointer(run->y), N_VGetArrayPointer(run->atol));
    if (!o->stock_kernels)
        cvk_vector_ops(run->y); /* before CVodeInit: CVODE's clones inherit the table */
    return cvode_setup(run, e);
}

/* The run's counters (each getter checked, as SUNDIALS' examples do). */
static int collect_stats(void *mem, sim_result_t *r, err_t *e)
{
    sim_stats_t *st = &r->stats;
    int rc;
    if ((rc = check_flag(CVodeGetNumSteps(mem, &st->steps), "CVodeGetNumSteps", e)) ||
        (rc = check_flag(CVodeGetNumRhsEvals(mem, &st->rhs_evals), "CVodeGetNumRhsEvals", e)) ||
        (rc = check_flag(CVodeGetNumLinRhsEvals(mem, &st->lin_rhs_evals), "CVodeGetNumLinRhsEvals",
                         e)) ||
        (rc = check_flag(CVodeGetNumJacEvals(mem, &st->jac_evals), "CVodeGetNumJacEvals", e)) ||
        (rc = check_flag(CVodeGetNumErrTestFails(mem, &st->err_test_fails),
                         "CVodeGetNumErrTestFails", e)) ||
        (rc = check_flag(CVodeGetNumNonlinSolvConvFails(mem, &st->conv_fails),
                         "CVodeGetNumNonlinSolvConvFails", e)) ||
        (rc = check_flag(CVodeGetNumLinSolvSetups(mem, &st->lin_setups), "CVodeGetNumLinSolvSetups",
                         e)))
        return rc;
    return SO_OK;
}

int simulate_output_count(const sim_options_t *o)
{
    double dt = 1.0 / o->out_rate;
    return (int)floor(o->t_end / dt + 1e-9) - (int)ceil(o->t_record / dt - 1e-9) + 1;
}

/* Integrate from 0 to o->t_end, storing samples from o->t_record on. */
static int integrate(sim_run_t *run, sim_result_t *r, err_t *e)
{
    const sim_options_t *o = run->s.o;
    double dt = 1.0 / o->out_rate;
    int first = (int)ceil(o->t_record / dt - 1e-9);
    int last = (int)floor(o->t_end / dt + 1e-9);
    int nout = simulate_output_count(o), rc = SO_OK, k = 0;
    if (nout < 1 || alloc_outputs(r, nout, o, o->valve_lifts && run->s.iv >= 0))
        return err_set(e, SO_ERR_RUN, "out of memory for %d output samples", nout);
    clock_t c0 = clock();
    double t = 0.0;
    if (first == 0)
        record(&run->s, r, k++, 0.0, N_VGetArrayPointer(run->y));
    for (int i = first > 0 ? first : 1; i <= last; i++) {
        double tout = i * dt;
        int flag = CVode(run->mem, tout, run->y, &t, CV_NORMAL);
        if (flag < 0) {
            char *name = CVodeGetReturnFlagName(flag);
            char detail[400];
            snprintf(detail, sizeof detail, "%.399s",
                     r->message[0] ? r->message : run->s.rhs_error);
            snprintf(r->message, sizeof r->message, "%s: %s", name ? name : "CV_FAILURE", detail);
            free(name);
            r->cvode_flag = flag;
            /* the case's key that sets CVODE's step limit (its message says
             * "mxstep": found by a probe of bad inputs) */
            char hint[128] = ""; /* the call's span: the first one runs the transient */
            double from = i == (first > 0 ? first : 1) ? 0.0 : (i - 1) * dt;
            if (flag == CV_TOO_MUCH_WORK)
                snprintf(hint, sizeof hint,
                         " (solver.max_steps = %ld steps for the output span %g..%g s)",
                         (long)run->s.c->solver.max_steps, from, tout);
            rc = err_set(e, SO_ERR_RUN, "CVODE failed at t = %.6g s: %s%s", t, r->message, hint);
            break;
        }
        record(&run->s, r, k++, tout, N_VGetArrayPointer(run->y));
    }
    r->n = k;
    if (r->tracking.samples > 0) {
        sim_tracking_t *tr = &r->tracking;
        tr->error_rms = sqrt(tr->error_rms / tr->samples);
        tr->command_rms = sqrt(tr->command_rms / tr->samples);
        tr->actuator_rms = sqrt(tr->actuator_rms / tr->samples);
        tr->starved /= tr->samples;
        tr->saturated /= tr->samples;
    }
    r->stats.wall = (double)(clock() - c0) / CLOCKS_PER_SEC;
    r->stats.simulated = t;
    int rs = collect_stats(run->mem, r, rc ? NULL : e); /* a failure's message stays */
    return rc ? rc : rs;
}

/* Central differences of the right-hand side at (t, u) into jac (column-
 * major n x n), each state's step relative to its tolerance scale; -1 where
 * the right-hand side cannot be evaluated near u. */
static int fd_jacobian(sim_run_t *run, double t, const double *u, double *jac)
{
    sim_ctx_t *s = &run->s;
    const double *at = N_VGetArrayPointer(run->atol);
    int n = s->n, bad = 0;
    double up[SIM_STATES_MAX], fp[SIM_STATES_MAX], fm[SIM_STATES_MAX];
    for (int j = 0; !bad && j < n; j++) {
        double h = FD_STEP * fmax(fabs(u[j]), at[j] / FD_STEP_ATOL);
        memcpy(up, u, sizeof(double) * (size_t)n);
        up[j] = u[j] + h;
        bad = sim_rhs(s, t, up, fp);
        up[j] = u[j] - h;
        bad |= sim_rhs(s, t, up, fm);
        for (int i = 0; !bad && i < n; i++)
            jac[(size_t)j * (size_t)n + (size_t)i] = (fp[i] - fm[i]) / (2.0 * h);
    }
    return bad ? -1 : 0;
}

/* The rig loop at rest, linearized (check_stability): an unstable loop
 * rings in a limit cycle whose spectrum eps_PSD would read as the design's
 * (found by review: K_dp = 0, which MODEL.md §7 says is unstable, gave #19
 * eps_PSD 0.146 and "feasible", 42 dB at 94 Hz hidden by a target that rang
 * as much).  GSL's nonsymmetric eigensolver on the n x n Jacobian (n <= 21:
 * microseconds beside the run). */
static int check_stability(sim_run_t *run, err_t *e)
{
    sim_ctx_t *s = &run->s;
    int n = s->n, rc = SO_OK;
    double jac[SIM_STATES_MAX * SIM_STATES_MAX];
    /* with valve dynamics there is no analytic Jacobian: central differences
     * (the valves at rest sit on their seats, a smooth contact).  #19 with
     * valve dynamics, 19 states: K_dp = 0 grows at 59.8 1/s at 94.4 Hz, 3e-8
     * at 94.7 1/s at 182.4 Hz (11 states, analytic: 58.1 at 94.6, 91.7 at
     * 181.6); 5e-9 .. 1.5e-8 at most 2.3e-11 1/s, as the analytic one's
     * round-off, far below SIM_UNSTABLE_GROWTH */
    if (sim_jac(s, 0.0, N_VGetArrayPointer(run->y), jac) &&
        fd_jacobian(run, 0.0, N_VGetArrayPointer(run->y), jac))
        return err_set(e, SO_ERR_RUN,
                       "rig stability check: the right-hand side cannot be "
                       "evaluated near the rest state");
    gsl_matrix *m = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
    gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
    if (!m || !ev || !w) {
        rc = err_set(e, SO_ERR_RUN, "rig stability check: out of memory");
        goto cleanup;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) /* the Jacobian is column-major */
            gsl_matrix_set(m, (size_t)i, (size_t)j, jac[j * n + i]);
    gsl_eigen_nonsymm_params(0, 1, w); /* balanced: the states' scales span 1e-3 .. 1e7 */
    if (gsl_eigen_nonsymm(m, ev, w) != GSL_SUCCESS) {
        rc = err_set(e, SO_ERR_RUN, "rig stability check: the eigenvalues did not converge");
        goto cleanup;
    }
    double grow = -INFINITY, im = 0;
    for (int i = 0; i < n; i++) {
        gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
        if (GSL_REAL(z) > grow) {
            grow = GSL_REAL(z);
            im = fabs(GSL_IMAG(z));
        }
    }
    if (grow > SIM_UNSTABLE_GROWTH)
        rc = err_set(e, SO_ERR_RUN,
                     "the rig loop is unstable at rest: a mode at %.1f Hz grows at %.3g 1/s "
                     "(x e in %.3g ms); its spectrum would be a limit cycle's, not the design's "
                     "(rig.dp_feedback_per_Pa %g /Pa, the PID gains and the actuator: MODEL.md "
                     "§7 gives K_dp = 1e-8 stable, 0 and above about 1.7e-8 not)",
                     im / (2 * M_PI), grow, 1e3 / grow, s->c->rig.dp_feedback);
cleanup:
    if (w)
        gsl_eigen_nonsymm_free(w);
    if (ev)
        gsl_vector_complex_free(ev);
    if (m)
        gsl_matrix_free(m);
    return rc;
}

int simulate_run(const case_t *c, const design_t *d, const sim_options_t *o, sim_result_t *r,
                 err_t *e)
{
    sim_run_t run;
    memset(r, 0, sizeof *r);
    int rc = run_open(&run, c, d, o, r, e);
    if (!rc && o->check_stability && o->mode == SIM_RIG)
        rc = check_stability(&run, e);
    if (!rc)
        rc = integrate(&run, r, e);
    run_close(&run);
    if (rc == SO_OK && r->cvode_flag == 0)
        r->message[0] = '\0';
    return rc;
}

int simulate_jacobian_check(const case_t *c, const design_t *d, const sim_options_t *o,
                            double t_stop, int *n, double *u, double *jac, double *jac_fd, err_t *e)
{
    sim_run_t run;
    sim_result_t r = {0};
    int rc = run_open(&run, c, d, o, &r, e);
    double t = 0.0;
    if (!rc && (run.s.vd || run.s.n > SIM_MAX_STATES)) /* the lifts have no analytic one */
        rc = err_set(e, SO_ERR_INPUT, "Jacobian check: %d states (at most %d), %s", run.s.n,
                     SIM_MAX_STATES, run.s.vd ? "valve dynamics" : "static valves");
    if (!rc && t_stop > 0 && CVode(run.mem, t_stop, run.y, &t, CV_NORMAL) < 0)
        rc = err_set(e, SO_ERR_RUN, "CVODE failed before t = %g s: %s", t_stop, r.message);
    if (!rc) {
        sim_ctx_t *s = &run.s;
        *n = s->n;
        memcpy(u, N_VGetArrayPointer(run.y), sizeof(double) * (size_t)s->n);
        if (sim_jac(s, t, u, jac))
            rc = err_set(e, SO_ERR_RUN, "Jacobian not evaluable at t = %g s", t);
        if (!rc && fd_jacobian(&run, t, u, jac_fd))
            rc = err_set(e, SO_ERR_RUN, "right-hand side not evaluable near the state");
    }
    run_close(&run);
    return rc;
}
