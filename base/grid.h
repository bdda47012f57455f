/* grid — the points of a uniform grid: the one formula of every sweep (the
 * force-velocity curve, `shockopt sweep`'s A:B:N axes).  Header-only: one
 * expression, inlined where a sweep runs. */
#ifndef SHOCKOPT_GRID_H
#define SHOCKOPT_GRID_H

/* Point i of n >= 2 on [lo, hi]: (lo (n-1-i) + hi i) / (n-1), and lo and hi
 * themselves at the ends (the formula rounds there: 0.1 x 6 / 6 is
 * 0.10000000000000002, found by review of `sweep 0.1:0.7:7`); for lo = -hi
 * and odd n exactly 0 in the middle; 0.05 prints as 0.05, not
 * 0.04999999999999982. */
static inline double grid_point(double lo, double hi, long i, long n)
{
    if (i <= 0)
        return lo;
    if (i >= n - 1)
        return hi;
    return (lo * (double)(n - 1 - i) + hi * (double)i) / (double)(n - 1);
}

#endif
