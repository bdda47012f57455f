#include "objectives.h"

#include <math.h>

double objectives_pow(double x, double alpha)
{
    if (alpha == 1.0)
        return x;
    if (alpha == floor(alpha) && fabs(alpha) < 64)
        return pow(x, alpha); /* integer power keeps the sign of x^alpha */
    return copysign(pow(fabs(x), alpha), x);
}

static double sgn(double x)
{
    return (x > 0) - (x < 0);
}

double objectives_df_direction(const band_t *band, const double *force, df_mode_t mode,
                               double alpha)
{
    int k = band->n;
    double sum = 0.0;
    for (int v = 0; v < k; v++) {
        const band_row_t *r = &band->row[v];
        double beta = fabs(r->fmax - r->fmin); /* eq. 12 with magnitudes (D7) */
        if (mode == DF_MEAN_ABS)
            sum += pow(fabs(force[v] - r->fnom) / beta, alpha);
        else /* eq. 11 */
            sum += objectives_pow((force[v] - r->fmax) / beta, alpha) +
                   objectives_pow((force[v] - r->fmin) / beta, alpha);
    }
    if (mode == DF_MEAN_ABS)
        return sum / k;
    return fabs(sum / (2.0 * k)); /* D3: outer absolute value */
}

double objectives_combine(double a, double b, combine_t how)
{
    return how == COMBINE_MAX ? fmax(a, b) : 0.5 * (a + b);
}

double objectives_stress_valve(const double *sigma, int k, double sigma_ref, double tol,
                               double alpha)
{
    double sum = 0.0;
    for (int v = 0; v < k; v++) {
        double d = sigma[v] - sigma_ref;
        sum += sgn(d) * objectives_pow(d / tol, alpha); /* eq. 14 */
    }
    return fabs(sum / k);
}

double objectives_psd(const double *a_db, const double *ref_db, int n, double span_hz,
                      double tol_db, double alpha, psd_norm_t norm)
{
    return objectives_psd_sided(a_db, ref_db, n, span_hz, tol_db, alpha, norm, PSD_TWO_SIDED);
}

double objectives_psd_sided(const double *a_db, const double *ref_db, int n, double span_hz,
                            double tol_db, double alpha, psd_norm_t norm, psd_sided_t sided)
{
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        double d = a_db[i] - ref_db[i];
        if (sided == PSD_LOUDER)
            sum += d > 0 ? pow(d / tol_db, alpha) : 0.0; /* one-sided eq. 13 */
        else
            sum += sgn(d) * objectives_pow(d / tol_db, alpha); /* eq. 13 */
    }
    double div = norm == PSD_NORM_POINTS ? (double)n : span_hz;
    return fabs(sum / div);
}

double objectives_band_violation(const band_t *band, const double *force, int *n_out)
{
    double g = 0.0;
    int out = 0;
    for (int v = 0; v < band->n; v++) {
        const band_row_t *r = &band->row[v];
        double beta = fabs(r->fmax - r->fmin);
        double ex = 0.0;
        if (force[v] > r->fmax)
            ex = (force[v] - r->fmax) / beta;
        else if (force[v] < r->fmin)
            ex = (r->fmin - force[v]) / beta;
        if (ex > 0) {
            g += ex;
            out++;
        }
    }
    if (n_out)
        *n_out = out;
    return g;
}
