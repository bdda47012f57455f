/* valve_stack — a clamped stack of thin annular discs as Roark plates.
 *
 * Roark's Formulas, Table 11.2 case 2L: annular plate, inner edge fixed at b,
 * outer edge free at a, uniform pressure q on r0..a (MODEL.md §5).  Discs of
 * one diameter bend together without friction, so the stack's flexural
 * rigidity is the sum of the discs' and each disc carries the share
 * h_i^3 / sum h^3 of the root moment. */
#ifndef SHOCKOPT_VALVE_STACK_H
#define SHOCKOPT_VALVE_STACK_H

#include "case.h"

#define VALVE_STACK_MAX_DISCS 64

typedef struct {
    double a, b, r0;                 /* m */
    double E, nu;                    /* Pa, - */
    double c_sigma;                  /* empirical stress factor (§5) */
    double preload;                  /* z0, m */
    int n;                           /* number of discs */
    double h[VALVE_STACK_MAX_DISCS]; /* m */
    /* derived */
    double sum_h3; /* sum h_i^3, m^3 */
    double D;      /* stack rigidity E sum h^3 / (12 (1 - nu^2)), N m */
    double k_y;    /* y_a = k_y q a^4 / D (signed, Roark) */
    double k_m;    /* M_rb = k_m q a^2 (signed) */
} valve_stack_t;

/* Roark coefficients for b/a, r0/a and nu: y_a = k_y q a^4 / D and
 * M_rb = k_m q a^2 (both negative for a downward load in Roark's signs). */
int valve_stack_roark(double a, double b, double r0, double nu, double *k_y, double *k_m, err_t *e);

/* The c_sigma of a stack on valve g: the valve's own, else the material's. */
double valve_stack_c_sigma(const valve_geometry_t *g, const disc_material_t *m);

/* Set up a stack of n discs with thicknesses h[0..n-1] on a valve geometry. */
int valve_stack_init(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m, int n,
                     const double *h, err_t *e);

/* Convenience: n identical discs of thickness h. */
int valve_stack_init_uniform(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m,
                             int n, double h, err_t *e);

/* Free-edge deflection |y_a| under pressure q (Pa), m. */
double valve_stack_deflection(const valve_stack_t *s, double q);

/* Lift off the seat, max(0, |y_a| - z0), m. */
double valve_stack_lift(const valve_stack_t *s, double q);

/* Clamp stress of disc i, c_sigma 6 |M_rb| h_i / sum h^3, Pa. */
double valve_stack_disc_stress(const valve_stack_t *s, int i, double q);

/* Highest disc stress in the stack (the thickest disc), Pa. */
double valve_stack_max_stress(const valve_stack_t *s, double q);

/* Index of the critical (thickest) disc. */
int valve_stack_critical_disc(const valve_stack_t *s);

/* Pressure at which the stack starts to lift (|y_a| = z0), Pa. */
double valve_stack_opening_pressure(const valve_stack_t *s);

#endif
