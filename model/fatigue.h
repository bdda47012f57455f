/* fatigue — disc life from the s-N (Woehler) curve (MODEL.md §6). */
#ifndef SHOCKOPT_FATIGUE_H
#define SHOCKOPT_FATIGUE_H

#include "case.h"

/* Cycles to failure at stress amplitude sigma (Pa).  Power law
 * N = N_D (sigma_D / sigma)^k above sigma_D, INFINITY at or below it; or, when
 * the curve has measured points, log-log interpolation between them (infinite
 * below the lowest stress, the last segment extended above the highest). */
double fatigue_life(const sn_curve_t *sn, double sigma);

#endif
