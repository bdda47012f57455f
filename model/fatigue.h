/* fatigue — disc life from the s-N (Woehler) curve (MODEL.md §6). */
#ifndef SHOCKOPT_FATIGUE_H
#define SHOCKOPT_FATIGUE_H

#include "case.h"

/* Cycles to failure at stress amplitude sigma (Pa).  Power law
 * N = N_D (sigma_D / sigma)^k above sigma_D, INFINITY at or below it; or, when
 * the curve has measured points, log-log interpolation between them (infinite
 * below the lowest stress: the lowest test point plays sigma_D's part, so a
 * table should end at its run-out stress; the last segment extended above
 * the highest). */
double fatigue_life(const sn_curve_t *sn, double sigma);

/* A life under one cycle: the curve extended far past its data says the
 * disc fails at once (a static failure), which the reports say in words
 * rather than as a fraction of a cycle (found by review: "6.62e-07 cycles"). */
#define FATIGUE_STATIC_CYCLES 1.0
static inline int fatigue_static_failure(double life)
{
    return life < FATIGUE_STATIC_CYCLES;
}

#endif
