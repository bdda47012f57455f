/* evaluate — one design's quasi-static verdict: band forces, disc stresses,
 * fatigue life, eps_DF (eq. 11-12), eps_S (eq. 14) and the constraints.
 * This is the fast, deterministic part of a design's evaluation (no ODEs);
 * the optimizer, the CLI and the TUI all call it. */
#ifndef SHOCKOPT_EVALUATE_H
#define SHOCKOPT_EVALUATE_H

#include "case.h"
#include "damper.h"

typedef struct {
    design_t design;
    /* damping force at each band velocity, per direction (magnitudes, N) */
    int n_band[DIR_COUNT];
    double band_force[DIR_COUNT][CASE_MAX_BAND_ROWS];
    bool in_band[DIR_COUNT][CASE_MAX_BAND_ROWS];
    double deviation_pct[DIR_COUNT][CASE_MAX_BAND_ROWS]; /* (F - F_nom)/F_nom */
    double min_chamber_pressure[DIR_COUNT];              /* lowest absolute pressure seen, Pa */
    /* critical disc stress of each valve at the stress velocities, Pa */
    int n_stress_v;
    double stress[DIR_COUNT][CASE_MAX_STRESS_V];
    double lift[DIR_COUNT][CASE_MAX_STRESS_V];      /* m */
    int stress_entry[DIR_COUNT][CASE_MAX_STRESS_V]; /* the stack entry that sees it */
    double critical_stress; /* highest velocity, most stressed valve (paper §6), Pa */
    direction_t critical_valve;
    double critical_thickness; /* m, the critical disc (of one diameter: the thickest) */
    int critical_entry;        /* its entry in the critical valve's stack (model.md §5.2) */
    double life;               /* cycles at the critical stress (INFINITY = endurance) */
    double eps_df_dir[DIR_COUNT], eps_df;
    double eps_s_valve[DIR_COUNT], eps_s;
    /* constraints (<= 0 is satisfied) */
    int n_out_of_band;
    double band_violation; /* sum of normalized excess over all points */
    double stress_excess;  /* (sigma_crit - allowable) / allowable */
    bool feasible;
    /* cavitation (issue 21, damper.h): the lowest speed at which a chamber
     * reaches fluid.cavitation_pressure (INFINITY: none), and the band points
     * at or above it.  Such a point is out of band whatever its force (the
     * floor's): it adds (|F_demand| - |F|)/beta, the force the chamber cannot
     * give, to band_violation, and counts in n_out_of_band. */
    double cavitation_velocity[DIR_COUNT]; /* m/s */
    bool cavitating[DIR_COUNT][CASE_MAX_BAND_ROWS];
    int n_cavitating;
    double band_temperature; /* K: the oil temperature of the band forces */
} eval_qs_t;

int evaluate_quasi_static(const case_t *c, const design_t *d, eval_qs_t *out, err_t *e);

/* The oil temperature of the band forces, K: constraints.band_temperature,
 * 0 there meaning fluid.temperature (the operating one). */
double evaluate_band_temperature(const case_t *c);
/* The damper at that temperature: what the bands are checked against, so
 * also what a curve drawn with the bands or fitted to them must be (found by
 * review: the fit and the plots used the operating temperature). */
int evaluate_band_damper(const case_t *c, const design_t *d, damper_t **out, err_t *e);

/* From out->stress and out->eps_s_valve: eps_S, the critical valve and
 * stress (paper §6: highest velocity, most stressed valve), life and the
 * stress constraint.  thickness: the critical disc of each valve (m); a
 * listed stack's critical entry other than the design's gives its own.  Part
 * of every evaluation; exported for callers that rescale the stresses
 * (study/robust: the thickest disc of a scattered stack). */
void evaluate_stress_verdict(const case_t *c, const double thickness[DIR_COUNT], eval_qs_t *out);

/* Each direction's band forces, stresses and objectives depend only on that
 * direction's stack, valve, band and the case's fluid, damper and objective
 * settings: a qs_cache_t keeps them, keyed by those values (not pointers, so
 * an edited case simply misses).  Thread-safe: one cache may serve a thread
 * pool, and a hit returns exactly the bits a recomputation gives. */
typedef struct qs_cache qs_cache_t;
int qs_cache_create(qs_cache_t **out, err_t *e);
void qs_cache_free(qs_cache_t *cache);
/* Look-ups answered from the cache and computed (per direction). */
void qs_cache_stats(qs_cache_t *cache, long *hits, long *misses);

/* evaluate_quasi_static through a cache (NULL: no cache). */
int evaluate_quasi_static_cached(const case_t *c, const design_t *d, qs_cache_t *cache,
                                 eval_qs_t *out, err_t *e);

/* The same with a caller-owned damper (built for d), to avoid re-allocation. */
int evaluate_quasi_static_with(const case_t *c, const design_t *d, damper_t *dm, eval_qs_t *out,
                               err_t *e);

#endif
