/* objectives — the paper's error metrics, eq. 11-14, with MODEL.md §0 options.
 *
 * Powers follow the printed formulas literally: eq. 11 raises the signed
 * ratio to alpha; eq. 13 and 14 multiply sgn(d) by (d/tol)^alpha, which for
 * alpha = 1 is |d|/tol and for alpha = 2 a signed square.  For a non-integer
 * alpha, x^alpha is taken as the odd extension sgn(x)|x|^alpha. */
#ifndef SHOCKOPT_OBJECTIVES_H
#define SHOCKOPT_OBJECTIVES_H

#include "case.h"

/* x^alpha: exact for integer alpha (sign included), odd extension otherwise. */
double objectives_pow(double x, double alpha);

/* eq. 11-12 for one direction.  force[i] are magnitudes (D7) at the band's
 * velocities.  DF_SIGNED_MEAN (D3 default): |1/(2k) sum[((F-Fmax)/b)^a +
 * ((F-Fmin)/b)^a]|, b = |Fmax - Fmin|; DF_MEAN_ABS: 1/k sum |F-Fnom|^a / b^a. */
double objectives_df_direction(const band_t *band, const double *force, df_mode_t mode,
                               double alpha);

/* Rebound and compression combined (mean or max). */
double objectives_combine(double a, double b, combine_t how);

/* eq. 14 for one valve: |1/k sum sgn(s - s_ref) ((s - s_ref)/tol)^a|, sigma in Pa. */
double objectives_stress_valve(const double *sigma, int k, double sigma_ref, double tol,
                               double alpha);

/* eq. 13: |1/N sum_f sgn(A - A_ref) ((A - A_ref)/tol)^a| with N = b - a (Hz,
 * PSD_NORM_SPAN, as printed) or the number of points (PSD_NORM_POINTS, D4). */
double objectives_psd(const double *a_db, const double *ref_db, int n, double span_hz,
                      double tol_db, double alpha, psd_norm_t norm);

/* eq. 13 with the side option: PSD_TWO_SIDED is objectives_psd (the literal
 * eq. 13); PSD_LOUDER counts only bands louder than the target,
 * 1/N sum_f max(0, (A - A_ref)/tol)^a (quieter than the target is no error,
 * so no cancellation and no outer absolute value is needed). */
double objectives_psd_sided(const double *a_db, const double *ref_db, int n, double span_hz,
                            double tol_db, double alpha, psd_norm_t norm, psd_sided_t sided);

/* Band constraint: sum over points of the out-of-band excess / b (0 when
 * every point is inside); *n_out gets the number of points outside. */
double objectives_band_violation(const band_t *band, const double *force, int *n_out);

#endif
