/* valve_net — the piston's flow network, one path per direction (MODEL.md §4).
 *
 * Each direction: upstream chamber -> check valve + port (area A_p S(dp)) ->
 * junction J -> bleed A_b in parallel with the disc stack (curtain 2 pi a z)
 * -> downstream chamber.  The piston-seal leakage is in parallel with both.
 * Every restriction is monotone in its pressure drop, so for a given total
 * drop the junction pressure is the unique root of a monotone equation
 * (bracketed, GSL Brent); for a given flow, the junction load that passes it
 * through bleed, stack, port and seal likewise (junction and port solved in
 * sequence, the port in closed form).
 *
 * A valve_net_t owns GSL solver workspaces: one per thread, never shared. */
#ifndef SHOCKOPT_VALVE_NET_H
#define SHOCKOPT_VALVE_NET_H

#include "case.h"
#include "units.h"
#include "valve_stack.h"

typedef struct {
    valve_stack_t stack;
    double port_area, port_dh;   /* m^2, m */
    double bleed_area, bleed_dh; /* m^2, m */
    double curtain_radius;       /* a, m */
    double bleed_resistance;     /* laminar R of the bleed's channel, Pa s/m^3 (0: orifice) */
    double land_coeff;           /* R z^3 of the seat land's gap, Pa s (0: a sharp edge) */
} valve_path_t;

/* What the network does at one operating point. */
typedef struct {
    double dp;          /* p_r - p_c, Pa (positive in rebound) */
    double flow;        /* total flow rebound -> compression chamber, m^3/s */
    double valve_flow;  /* through the active direction's valve, m^3/s (>= 0) */
    double leak_flow;   /* seal leakage, m^3/s (signed like dp) */
    double bleed_flow;  /* m^3/s (>= 0) */
    double disc_flow;   /* m^3/s (>= 0) */
    double dp_port;     /* across check valve + port, Pa (>= 0) */
    double dp_junction; /* junction -> downstream chamber = load on the stack, Pa (>= 0) */
    double lift;        /* disc-stack lift, m */
    double stress;      /* critical disc stress of the active stack, Pa */
    int critical_entry; /* the stack entry (valve_stack_t.entry) that sees it */
    direction_t dir;    /* active direction */
} valve_net_state_t;

typedef struct valve_net valve_net_t;

/* Build the network of a design (disc stacks from the design, the rest from the case). */
int valve_net_create(const case_t *c, const design_t *d, valve_net_t **out, err_t *e);
void valve_net_free(valve_net_t *n);

const valve_path_t *valve_net_path(const valve_net_t *n, direction_t dir);

/* Flow of one direction's valve for a drop dp >= 0 across it (0 for dp <= 0),
 * junction solved directly.  st (may be NULL) receives the details.  NaN if
 * the junction solve fails (a failed bracket: the caller fails the design). */
double valve_net_path_flow(valve_net_t *n, direction_t dir, double dp, valve_net_state_t *st);

/* One direction's path with the lifts given instead of their static laws
 * (valve dynamics, model.md §4.1): the check valve's port open by the fraction
 * `opening` (0..1: S of §4), the stack lifted by `lift` (m, >= 0), the drop dp
 * across the path signed (positive in the path's own direction).  Returns the
 * signed flow and sets *junction, the load on the stack (junction ->
 * downstream, Pa, signed); NaN when the junction solve fails.  At the static
 * lifts of the junction's load it is valve_net_path_flow. */
double valve_net_path_flow_lifted(valve_net_t *n, direction_t dir, double dp, double opening,
                                  double lift, double *junction);
/* The seal's leakage per Pa (m^3/(s Pa)) and the check valve's ramp (Pa). */
double valve_net_leak_coefficient(const valve_net_t *n);
void valve_net_check_ramp(const valve_net_t *n, double *p_open, double *p_full);

/* Total signed flow rebound -> compression for dp = p_r - p_c (direct solve;
 * NaN like valve_net_path_flow). */
double valve_net_flow(valve_net_t *n, double dp, valve_net_state_t *st);

/* Inverse: the dp that passes the total signed flow q; SO_ERR_RUN when no
 * path can pass it or a solve fails. */
int valve_net_dp_for_flow(valve_net_t *n, double q, valve_net_state_t *st, err_t *e);

/* ---- fast path: monotone look-up table of the total flow Q(dp) ----
 * Built once per design on a grid dense near dp = 0 (quadratic spacing up to
 * dp_max), interpolated with Steffen's monotone cubic (GSL), extended beyond
 * dp_max with the turbulent sqrt law.  Read-only after creation: safe to share
 * between threads. */
typedef struct valve_lut valve_lut_t;

/* Table range of the rig simulation: well past the largest drop a 5 m/s stroke
 * produces (beyond it the sqrt law takes over). */
#define VALVE_LUT_DP_MAX (400 * BAR)

int valve_lut_create(valve_net_t *n, int points, double dp_max, valve_lut_t **out, err_t *e);
void valve_lut_free(valve_lut_t *l);
/* Total signed flow and its derivative dQ/d(dp) (dqdp may be NULL). */
double valve_lut_flow(const valve_lut_t *l, double dp, double *dqdp);

#endif
