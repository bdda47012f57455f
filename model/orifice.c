#include "orifice.h"

#include <math.h>

double orifice_flow(double cd, double re_cr, double rho, double nu, double area, double d_h,
                    double dp)
{
    if (area <= 0.0 || d_h <= 0.0)
        return 0.0;
    double k = re_cr * nu / (cd * d_h);
    double p_cr = 0.5 * rho * k * k;
    /* §4: Q = Cd A sqrt(2/rho) dp / (dp^2 + p_cr^2)^(1/4) */
    return cd * area * sqrt(2.0 / rho) * dp / sqrt(sqrt(dp * dp + p_cr * p_cr));
}

double orifice_hole_diameter(double area)
{
    return area > 0.0 ? sqrt(4.0 * area / M_PI) : 0.0;
}

double orifice_check_opening(double p_open, double p_full, double dp)
{
    if (dp <= p_open)
        return 0.0;
    if (dp >= p_full)
        return 1.0;
    double t = (dp - p_open) / (p_full - p_open);
    return t * t * t * (t * (6.0 * t - 15.0) + 10.0); /* smootherstep, C2 */
}

double orifice_seal_leakage(double diameter, double clearance, double length, double mu, double dp)
{
    /* plane Poiseuille flow in a thin annulus */
    return M_PI * diameter * clearance * clearance * clearance * dp / (12.0 * mu * length);
}
