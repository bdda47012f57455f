/* sim_model — the state, right-hand side and analytic Jacobian of the dyno and
 * rig ODEs (MODEL.md §3, §4, §7).  Internal to simulate.c (and its tests
 * through simulate_jacobian_check); no solver in here. */
#ifndef SHOCKOPT_SIM_MODEL_H
#define SHOCKOPT_SIM_MODEL_H

#include <stdbool.h>

#include "simulate.h"
#include "valve_dyn.h"
#include "valve_net.h"

/* State layout.  Rig: damper pressures, top-mount deflection and rate, actuator
 * position and rate, chamber pressures, spool and rate, error integral.  Dyno:
 * the damper pressures.  With sim_options_t.energy the two energy integrals
 * W = int F_d x' dt and D = int (dp Q + friction x') dt follow. */
enum { S_PR, S_PC, S_Y, S_YD, S_XA, S_XAD, S_PA, S_PB, S_XS, S_XSD, S_IE, S_RIG_N };
enum { D_PR, D_PC, S_DYNO_N };
enum { E_W, E_D, E_N }; /* offsets of the energy integrals after the base state */
/* With valve dynamics (model.md §4.1) their VALVE_DYN_STATES follow the base
 * state, before the energy integrals. */
#define SIM_STATES_MAX (S_RIG_N + VALVE_DYN_STATES + E_N)

/* Stiff link standing in for a locked damper: 4 kHz against m1, damping 0.2. */
#define LOCK_STIFFNESS 1e9

/* One run's model: the case, design and options, the valve network and
 * table, derived constants and the last command value (mutable: one run, one
 * thread). */
typedef struct {
    const case_t *c;
    const design_t *d;
    const sim_options_t *o;
    valve_net_t *net;
    valve_lut_t *lut;
    valve_dyn_t *vd; /* the valves' lifts as states (NULL: their static laws at once) */
    int n;           /* states */
    int iv;          /* index of the valve states, -1 without valve dynamics */
    int iw;          /* index of W (D follows), -1 without energy integrals */
    double a_reb;
    double y0;       /* static top-mount deflection */
    double f_static; /* F_d at rest */
    double lock_damping;
    bool cmd_valid; /* the last command evaluated: r(cmd_t), r'(cmd_t) */
    double cmd_t, cmd_r, cmd_rdot;
    char rhs_error[160];
    fluid_params_t fluid;   /* the oil at the operating temperature (damper_operating_at) */
    damper_params_t damper; /* the damper's gas side at it */
} sim_ctx_t;

/* Fill s->fluid and s->damper from s->c (damper_operating_at). */
int sim_ctx_operating(sim_ctx_t *s, err_t *e);

/* The damper chambers' states are their pressures down to p_cav + SIM_CAVITY_SCALE;
 * below, the state goes on linearly while the pressure falls exponentially
 * to the floor: p = p_cav + w exp((u - p_cav - w) / w), w = SIM_CAVITY_SCALE
 * (C1 at the switch).  A change of variables leaves the solution unchanged;
 * it lets CVODE's error control see a cavitating chamber: there the
 * pressure sits a few Pa above p_cav (the emulsion's bubbles take the
 * volume, fluid.h) while the state's absolute tolerance is ~100 Pa, and the
 * oil mass that a few Pa carry went unchecked (2 % lost over three dyno
 * cycles at 15 bar, then CVODE failed; every rig run at 5 bar failed).  In
 * the log region the state resolves (p - p_cav) to atol / w relative; above
 * it the bits are those of the pressure state. */
#define SIM_CAVITY_SCALE 1e5 /* Pa */
double sim_chamber_pressure(const sim_ctx_t *s, double u);
double sim_chamber_state(const sim_ctx_t *s, double p);

/* du = f(t, u); -1 if the state is not evaluable (pressure or volume <= 0). */
int sim_rhs(sim_ctx_t *s, double t, const double *u, double *du);

/* df/du at (t, u), column-major n x n (SUNDIALS' dense layout); -1 with
 * valve dynamics (CVODE's difference quotients stand in). */
int sim_jac(sim_ctx_t *s, double t, const double *u, double *jac);

/* The rig's right-hand side, also giving the rod acceleration and F_d. */
int sim_rig_rhs(double t, const double *u, double *du, sim_ctx_t *s, double *rod_acc,
                double *fd_out);

/* An output sample's F_d, rod and actuator accelerations (the force balance,
 * without the chamber rates); zeros and -1 if the state is not evaluable. */
int sim_rig_outputs(double t, const double *u, sim_ctx_t *s, double *fd, double *rod_acc,
                    double *act_acc);

/* The dyno's, also giving F_d; the imposed stroke x(t), x'(t). */
int sim_dyno_rhs(double t, const double *u, double *du, const sim_ctx_t *s, double *fd_out);
void sim_dyno_stroke(const sim_ctx_t *s, double t, double *x, double *xd);

/* The position command r(t), r'(t) (the last value cached in s). */
double sim_command(sim_ctx_t *s, double t, double *rdot);

/* The rig controller's output at state u for command r(t), r'(t), before the
 * spool's saturation to [-1, 1] (MODEL.md §7). */
double sim_rig_control(const sim_ctx_t *s, double ref, double rdot, const double *u);

/* Oil mass rho(p_r) V_r + rho(p_c) V_c at extension x, kg, from the chambers'
 * states ur, uc (sim_chamber_pressure). */
double sim_oil_mass(const sim_ctx_t *s, double ur, double uc, double x);

#endif
