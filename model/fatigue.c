#include "fatigue.h"

#include <math.h>

double fatigue_life(const sn_curve_t *sn, double sigma)
{
    if (sn->n_points >= 2) {
        const double *s = sn->point_stress, *n = sn->point_cycles;
        int m = sn->n_points;
        /* below the table: its first point is the knee when it lies at or
         * past N_D (a run-out), else its first segment goes on down to
         * sigma_D (found by review: infinite life below any table's first
         * point made 1e6 cycles at 1010 MPa infinite at 1007) */
        if (sigma <= s[0] && (n[0] >= sn->endurance_cycles || sigma <= sn->endurance_stress))
            return INFINITY;
        int i = 1;
        while (i < m - 1 && sigma > s[i])
            i++;
        /* log-log interpolation on segment [i-1, i] (extended past either end) */
        double t = (log(sigma) - log(s[i - 1])) / (log(s[i]) - log(s[i - 1]));
        return exp(log(n[i - 1]) + t * (log(n[i]) - log(n[i - 1])));
    }
    if (sigma <= sn->endurance_stress)
        return INFINITY;
    return sn->endurance_cycles * pow(sn->endurance_stress / sigma, sn->exponent); /* §6 */
}
