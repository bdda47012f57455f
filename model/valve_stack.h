/* valve_stack — a clamped stack of thin annular discs as Roark plates.
 *
 * One diameter (model.md §5.1): Roark's Formulas, Table 11.2 case 2L:
 * annular plate, inner edge fixed at b, outer edge free at a, uniform
 * pressure q on r0..a (MODEL.md §5).  Discs of one diameter bend together
 * without friction, so the stack's flexural rigidity is the sum of the
 * discs' and each disc carries the share h_i^3 / sum h^3 of the root moment.
 *
 * A listed stack (model.md §5.2: face discs, a crossover, smaller discs
 * behind, from the case's valves.*.stack): each run of discs of one
 * diameter is a plate of the stack_law (stacked plates in contact, the
 * crossover's gap closing); a disc's stress is its share of its plate's
 * largest radial moment. */
#ifndef SHOCKOPT_VALVE_STACK_H
#define SHOCKOPT_VALVE_STACK_H

#include "case.h"
#include "stack_law.h"

#define VALVE_STACK_MAX_DISCS 64

/* One entry of the stack as listed, the design's thickness and count in. */
typedef struct {
    double radius;    /* m */
    double thickness; /* m */
    int count;
    int layer; /* the plate it bends with (consecutive entries of one diameter) */
} valve_stack_entry_t;

typedef struct {
    double a, b, r0;                 /* m: seat (outer) radius, clamp, load radius */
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
    /* the entries (one per disc for valve_stack_init, the list for a listed
     * stack) and the plates they make */
    int n_entries, design_entry; /* design_entry: -1 when no design sets one */
    valve_stack_entry_t entry[VALVE_STACK_MAX_DISCS];
    int n_layers;
    double layer_h3[STACK_LAW_MAX_LAYERS];   /* sum count h^3 of each plate, m^3 */
    double layer_hmax[STACK_LAW_MAX_LAYERS]; /* its thickest disc, m */
    unsigned char disc_layer[VALVE_STACK_MAX_DISCS];
    stack_law_t *law; /* NULL: one diameter at the seat, the closed form of §5.1 */
} valve_stack_t;

/* Roark coefficients for b/a, r0/a and nu: y_a = k_y q a^4 / D and
 * M_rb = k_m q a^2 (both negative for a downward load in Roark's signs). */
int valve_stack_roark(double a, double b, double r0, double nu, double *k_y, double *k_m, err_t *e);

/* The c_sigma of a stack on valve g: the valve's own, else the material's. */
double valve_stack_c_sigma(const valve_geometry_t *g, const disc_material_t *m);

/* Set up a stack of n discs with thicknesses h[0..n-1] on a valve geometry
 * (one diameter, the outer radius; the valve's list is not read). */
int valve_stack_init(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m, int n,
                     const double *h, err_t *e);

/* Convenience: n identical discs of thickness h (one entry). */
int valve_stack_init_uniform(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m,
                             int n, double h, err_t *e);

/* The valve's stack for a design: its listed stack with the design entry's
 * thickness h and count n, or n x h at the outer radius without a list.
 * Call valve_stack_free when done (a listed stack owns its law). */
int valve_stack_init_design(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m,
                            int n, double h, err_t *e);
void valve_stack_free(valve_stack_t *s);

/* Free-edge deflection |y_a| under pressure q (Pa), m (a listed stack: the
 * face discs' deflection at the seat). */
double valve_stack_deflection(const valve_stack_t *s, double q);

/* Lift off the seat, max(0, |y_a| - z0), m. */
double valve_stack_lift(const valve_stack_t *s, double q);

/* Clamp stress of disc i, c_sigma 6 |M_rb| h_i / sum h^3, Pa (a listed
 * stack: the disc's share of its plate's largest moment). */
double valve_stack_disc_stress(const valve_stack_t *s, int i, double q);

/* Stress of one disc of entry k, Pa. */
double valve_stack_entry_stress(const valve_stack_t *s, int k, double q);

/* Highest disc stress in the stack, Pa. */
double valve_stack_max_stress(const valve_stack_t *s, double q);

/* Index of the thickest disc (the critical one of a stack of one diameter). */
int valve_stack_critical_disc(const valve_stack_t *s);

/* The entry whose discs see the highest stress under q. */
int valve_stack_critical_entry(const valve_stack_t *s, double q);

/* The inverse of valve_stack_lift: the pressure that lifts the stack by
 * z >= 0 (the deflection z + z0), Pa; at z = 0 the opening pressure. */
double valve_stack_pressure_for_lift(const valve_stack_t *s, double z);

/* Pressure at which the stack starts to lift (|y_a| = z0), Pa. */
double valve_stack_opening_pressure(const valve_stack_t *s);

#endif
