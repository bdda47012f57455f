/* robust — a design under manufacturing scatter (the case's tolerances
 * group): Monte Carlo yield with its standard error, per band point the
 * P5/P50/P95 force and the probability of being out of band, the P95
 * critical stress and the P5 fatigue life; variance-based sensitivity
 * (Sobol first-order and total indices, Saltelli/Jansen estimators, with
 * bootstrap intervals) and one-at-a-time elasticities at nominal.
 *
 * The quasi-static model is used (no rig): scatter moves forces and
 * stresses, which are what the production line must hold.
 *
 * Per-disc thickness scatter: the discs of a stack share one deflection, so
 * the stack bends like a uniform stack of h_eq = (mean h_i^3)^(1/3) (plate
 * stiffness D ~ h^3 adds), and disc i's bending stress is the uniform
 * stack's stress times h_i / h_eq (sigma = 6 M / h^2 with M ~ h^3 kappa):
 * the thickest disc is critical.
 *
 * Both studies run on the thread pool (opt/pool.h): a thread count outside
 * opt_limits.h's rule is SO_ERR_INPUT, a thread that cannot start SO_ERR_RUN.
 * The module's files, one seam each, are listed in robust_impl.h. */
#ifndef SHOCKOPT_ROBUST_H
#define SHOCKOPT_ROBUST_H

#include <stdint.h>

#include "case.h"
#include "evaluate.h"

typedef struct {
    long samples; /* Monte Carlo samples */
    uint64_t seed;
    int threads; /* opt_limits.h's rule (0: one per online core); results do not depend on it */
} robust_options_t;

typedef struct {
    long samples, failed;      /* failed: the model could not evaluate that sample */
    double yield, yield_se;    /* fraction with every band point inside, and its SE */
    double yield_lo, yield_hi; /* its 95 % interval (robust_wilson) */
    int n_band[DIR_COUNT];
    double f_p5[DIR_COUNT][CASE_MAX_BAND_ROWS], f_p50[DIR_COUNT][CASE_MAX_BAND_ROWS],
        f_p95[DIR_COUNT][CASE_MAX_BAND_ROWS];
    double p_out[DIR_COUNT][CASE_MAX_BAND_ROWS]; /* probability outside [min, max] */
    double stress_p95;                           /* critical stress, Pa */
    double life_p5;           /* cycles (INFINITY: at or below the endurance limit) */
    int worst_dir, worst_row; /* the band point most often out */
    /* the preload's scatter below zero, per valve: the samples whose normal or
     * uniform draw fell below 0 and were taken as 0, and the distribution's
     * probability below 0 (robust_below_zero: clipped for normal and uniform,
     * cut off and redistributed for truncated_normal, 0 for lognormal) */
    long preload_clipped[DIR_COUNT];
    double preload_below_zero[DIR_COUNT];
} robust_result_t;

/* Sample i of the scatter around (c, d): the perturbed case and design
 * (thickness h_eq per stack) and the stress factor h_max / h_eq per valve.
 * Each stack's deviations come from its own stream, the shared ones (gas
 * charge; oil temperature, with viscosity and gas pressure following it)
 * from a third: each a function of (seed, i) alone. */
unsigned robust_sample(const case_t *c, const design_t *d, uint64_t seed, long i, case_t *cs,
                       design_t *ds, double stress_scale[DIR_COUNT]);
/* The returned bits: 1 << k when valve k's preload draw was below 0 (taken
 * as 0: normal and uniform scatter). */

/* The probability that a parameter of nominal value nominal with scatter s
 * is drawn below 0 (normal, uniform); for truncated_normal the normal's mass
 * below 0 that the truncation cuts off; 0 for lognormal. */
double robust_below_zero(const scatter_t *s, double nominal);
/* Evaluate a perturbed sample: evaluate_quasi_static with the disc-stress
 * factor applied to stresses, life, eps_S and the stress constraint. */
int robust_evaluate(const case_t *cs, const design_t *ds, const double stress_scale[DIR_COUNT],
                    eval_qs_t *out, err_t *e);

int robust_run(const case_t *c, const design_t *d, const robust_options_t *o, robust_result_t *r,
               err_t *e);
/* robust_run, calling progress(arg) after each sample from the worker that
 * did it (a command's progress line: thread-safe, cheap). */
int robust_run_progress(const case_t *c, const design_t *d, const robust_options_t *o,
                        void (*progress)(void *arg), void *arg, robust_result_t *r, err_t *e);

/* The Wilson score interval of a yield of in of n samples at z standard
 * normal deviates (1.96: 95 %): where the SE says nothing (0 or n of n in,
 * SE 0) it still bounds the yield (0 of 30: up to 11.4 %). */
void robust_wilson(long in, long n, double z, double *lo, double *hi);
#define ROBUST_Z95 1.959963984540054

/* ---- per-stack yield (robust optimization, optimizer.min_yield) ----
 * The yield of robust_run (same samples and seed: the same value, bit for
 * bit, unless the model fails at a sample's stress point, which robust_run
 * counts as out and the band-only evaluation here never solves) from each
 * stack's in-band bits per sample, kept per stack (direction,
 * thickness, discs) so that a design space costs its distinct stacks, not
 * its designs (robust_yield.c says why the bits are joined per sample rather than
 * the two stacks' probabilities multiplied).  One cache per case c (kept by
 * pointer: c must not change while the cache lives); thread-safe, a stack is
 * computed once.  A sample the model cannot evaluate counts as out. */
typedef struct robust_yield_cache robust_yield_cache_t;
int robust_yield_cache_create(const case_t *c, long samples, uint64_t seed,
                              robust_yield_cache_t **out, err_t *e);
void robust_yield_cache_free(robust_yield_cache_t *y);
int robust_yield_cached(robust_yield_cache_t *y, const design_t *d, double *yield, err_t *e);

/* ---- sensitivity ---- */

/* The scatter parameters, per valve where it applies: "rebound.disc_thickness",
 * ..., "gas_pressure", "oil_temperature".  robust_param_count() of them. */
int robust_param_count(void);
const char *robust_param_name(int j);

/* A model y = f(u) of k inputs u in (0, 1) with ny outputs (returns 0 on
 * success).  May be called from several threads at once. */
typedef int (*robust_model_t)(const double *u, double *y, void *arg);

typedef struct {
    int k, ny;
    long n;    /* base samples (cost n (k + 2) model calls) */
    int boots; /* bootstrap resamples for the intervals */
    uint64_t seed;
    int threads; /* as robust_options_t's */
} sobol_options_t;

/* S1, ST, and their 95 % bootstrap intervals (lo, hi): each k x ny, row-major
 * [j * ny + o].  Base samples from GSL's Sobol sequence (quasi-Monte Carlo:
 * the estimators converge about as 1/n instead of 1/sqrt(n)), scrambled by a
 * seeded random shift (Cranley-Patterson) so that different seeds give
 * independent estimates.  S1: Saltelli 2010 (Var_j = mean f_B (f_ABj - f_A)),
 * ST: Jansen 1999 (mean (f_A - f_ABj)^2 / 2), both over Var(f_A, f_B). */
int robust_sobol(robust_model_t f, void *arg, const sobol_options_t *o, double *s1, double *st,
                 double *s1_lo, double *s1_hi, double *st_lo, double *st_hi, err_t *e);

/* The damper as a robust_model_t over the scatter parameters (u mapped
 * through each one's distribution; a parameter with no scatter is fixed):
 * outputs eps_DF, the critical stress (Pa), then every band force (rebound
 * rows, then compression rows).  robust_damper_outputs() of them. */
typedef struct {
    const case_t *c;
    const design_t *d;
} robust_damper_t;
int robust_damper_outputs(const case_t *c);
int robust_damper_model(const double *u, double *y, void *arg);

/* One-at-a-time elasticity d ln y / d ln p of every damper output to every
 * scatter parameter at nominal (central difference, relative step h).
 * el is robust_param_count() x robust_damper_outputs(c); NaN for a zero
 * parameter and at a kink: one-sided elasticities of opposite sign, both
 * beyond ROBUST_KINK_ELASTICITY in size (a smooth extremum's are near 0). */
#define ROBUST_KINK_ELASTICITY 1.0
int robust_elasticities(const case_t *c, const design_t *d, double h, double *el, err_t *e);

#endif
