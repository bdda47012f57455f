/* rig — servo-hydraulic test rig and top mount (MODEL.md §7, paper Table 2).
 * Pure functions of the state; the coupled ODE lives in simulate.c. */
#ifndef SHOCKOPT_RIG_H
#define SHOCKOPT_RIG_H

#include "case.h"

/* Signed square root regularized near 0: d / (d^2 + p_delta^2)^(1/4). */
double rig_sqrt_reg(double d, double p_delta);

/* d/dd of rig_sqrt_reg. */
double rig_sqrt_reg_slope(double d, double p_delta);

/* 4-way critically lapped servo valve, spool xs in [-1, 1]:
 * xs > 0: Q_A = K_v xs sqrt(p_s - p_A), Q_B = K_v xs sqrt(p_B - p_T); mirrored for xs < 0.
 * Q_A flows into chamber A, Q_B out of chamber B (m^3/s). */
void rig_valve_flows(const rig_params_t *r, double xs, double pa, double pb, double *qa,
                     double *qb);

/* Partial derivatives of rig_valve_flows (Q_A does not depend on p_B, nor Q_B on p_A). */
void rig_valve_flows_jac(const rig_params_t *r, double xs, double pa, double pb, double *qa_xs,
                         double *qa_pa, double *qb_xs, double *qb_pb);

/* Hydraulic stiffness K A^2 (1/V_A + 1/V_B) at actuator position xa, N/m. */
double rig_hydraulic_stiffness(const rig_params_t *r, double xa);

/* Top-mount force F = s_F F_ref(d / s_x) + c_tm d', F_ref(d) = k0 d (1 + (d/delta0)^2). */
double top_mount_force(const top_mount_params_t *t, const design_t *d, double delta, double ddelta);

/* Tangent stiffness dF/d(delta) at deflection delta, N/m. */
double top_mount_tangent_stiffness(const top_mount_params_t *t, const design_t *d, double delta);

/* Small-signal stiffness dF/d(delta) at delta = 0: s_F k0 / s_x, N/m. */
double top_mount_stiffness(const top_mount_params_t *t, const design_t *d);

/* Static deflection under a force (monotone cubic, solved by bracketing). */
int top_mount_deflection(const top_mount_params_t *t, const design_t *d, double force,
                         double *delta, err_t *e);

#endif
