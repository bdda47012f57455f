/* rank — pick from a front: Minkowski distance (eq. 10), preferences,
 * weighted sum (eq. 2). */
#ifndef OPT_RANK_H
#define OPT_RANK_H

/* D_i = (sum_j |P_ij - P0_j|^c)^(1/c) for each of the n solutions (m objectives,
 * row-major), c > 0 or INFINITY (Chebyshev).  With normalize, each objective is
 * first scaled by the front's ideal-nadir range (P0 too). */
void rank_minkowski(const double *f, int n, int m, const double *p0, double c, int normalize,
                    double *d);

/* The same normalized by the span from the reference point to the front's
 * farthest value in each objective (its nadir when p0 is the ideal side, e.g.
 * utopia): each term |f_ij - p0_j| / max_i |f_ij - p0_j| lies in [0, 1], so
 * D_i in [0, 1] m^(1/c), and changing an objective's unit (scaling it and
 * p0_j alike) changes nothing.  An objective with zero span counts 0.
 * (Scaling by the front's ideal-nadir range, as rank_minkowski does, puts a
 * far reference point far outside [0, 1]: its distance then swamps the
 * others.) */
void rank_minkowski_normalized(const double *f, int n, int m, const double *p0, double c,
                               double *d);

/* Order (indices, ascending score) of n scores; ties keep index order. */
void rank_order(const double *score, int n, int *order);

/* Weighted sum of the objectives (eq. 2), optionally normalized as above. */
void rank_weighted_sum(const double *f, int n, int m, const double *w, int normalize, double *s);

#endif
