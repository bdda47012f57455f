/* rank — pick from a front: Minkowski distance (eq. 10), preferences,
 * weighted sum (eq. 2). */
#ifndef OPT_RANK_H
#define OPT_RANK_H

/* D_i = (sum_j |P_ij - P0_j|^c)^(1/c) for each of the n solutions (m objectives,
 * row-major), c > 0 or INFINITY (Chebyshev).  With normalize, each objective is
 * first scaled by the front's ideal-nadir range (P0 too). */
void rank_minkowski(const double *f, int n, int m, const double *p0, double c, int normalize,
                    double *d);

/* Order (indices, ascending score) of n scores; ties keep index order. */
void rank_order(const double *score, int n, int *order);

/* Weighted sum of the objectives (eq. 2), optionally normalized as above. */
void rank_weighted_sum(const double *f, int n, int m, const double *w, int normalize, double *s);

#endif
