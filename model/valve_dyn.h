/* valve_dyn — the valves' lifts as second-order elements (model.md §4.1,
 * issue 21 item 5).
 *
 * Each direction's disc stack and check valve is a mass on its spring with
 * a seat:  m x'' + c x' = A (p - q(x)) + F_seat(x, x'),  where p is the
 * pressure that loads it (the stack: the junction's load; the check valve:
 * the drop across its port), q(x) the pressure that holds it at lift x in
 * the static law (the stack: the inverse of its law, valve_stack.h; the
 * check valve: the ramp of §4, linear in its lift to a stop), A the
 * generalized pressure area and m the modal mass (Rayleigh's method with the
 * static deflection shape, plus the oil's added mass).  At rest x = q^-1(p):
 * the static network of §4 exactly, so the quasi-static curve is the
 * zero-frequency limit.  The flows come from the lifts
 * (valve_net_path_flow_lifted).
 *
 * States per element: lift x (m; negative = pressed into the seat) and its
 * rate.  Owned by one run (it uses the network's solver workspace). */
#ifndef SHOCKOPT_VALVE_DYN_H
#define SHOCKOPT_VALVE_DYN_H

#include "case.h"
#include "valve_net.h"

enum { VALVE_DYN_STACK = 0, VALVE_DYN_CHECK = 1, VALVE_DYN_KINDS = 2 };
#define VALVE_DYN_ELEMENTS (DIR_COUNT * VALVE_DYN_KINDS)
#define VALVE_DYN_STATES   (2 * VALVE_DYN_ELEMENTS)
/* The state of element (dir, kind): lift at VALVE_DYN_LIFT, rate after it. */
#define VALVE_DYN_LIFT(dir, kind) (2 * ((dir)*VALVE_DYN_KINDS + (kind)))

/* The seat (and the check valve's stop) as a stiff penalty spring: it gives
 * VALVE_DYN_SEAT_GIVE under VALVE_DYN_SEAT_PRESSURE on the element's area,
 * k_s = A p_s / delta_s (a micron at 100 bar: a stack on its seat under the
 * largest reverse drop, ~30 bar, gives 0.3 um, below a tenth of a percent
 * of its working lifts; the flow sees max(x, 0), so the seat never leaks),
 * with the damping of the seat's restitution (valve_dynamics.seat_restitution). */
#define VALVE_DYN_SEAT_PRESSURE 1e7  /* Pa */
#define VALVE_DYN_SEAT_GIVE     1e-6 /* m */

typedef struct {
    double mass;           /* m, kg: modal disc mass + oil added mass */
    double dry_mass;       /* the discs' share alone, kg */
    double disc_mass;      /* the discs' whole mass, kg (dry_mass / modal fraction) */
    double area;           /* A, m^2: generalized pressure area */
    double stiffness;      /* k = A dq/dx at the seat, N/m */
    double damping;        /* c = 2 zeta sqrt(k m), N s/m */
    double seat_stiffness; /* k_s, N/m */
    double seat_damping;   /* c_s from the restitution, N s/m */
    double travel;         /* the check valve's stop, m (INFINITY: a stack) */
} valve_element_t;

typedef struct valve_dyn valve_dyn_t;

/* The elements of a design's network n (borrowed: it must outlive the
 * result); SO_ERR_INPUT when the case's valve_dynamics lacks a value. */
int valve_dyn_create(const case_t *c, valve_net_t *n, valve_dyn_t **out, err_t *e);
void valve_dyn_free(valve_dyn_t *v);

const valve_element_t *valve_dyn_element(const valve_dyn_t *v, direction_t dir, int kind);

/* At rest with no drop: every element on its seat under its preload. */
void valve_dyn_rest(const valve_dyn_t *v, double *w);

/* Total signed flow rebound -> compression (both paths and the seal) for the
 * chamber drop dp = p_r - p_c with the element states w; dw (may be NULL)
 * receives their rates.  NaN when a junction solve fails. */
double valve_dyn_eval(valve_dyn_t *v, double dp, const double *w, double *dw);

/* The lift the flow sees, max(x, 0), of element (dir, kind) in w, m. */
double valve_dyn_lift(const double *w, direction_t dir, int kind);

#endif
