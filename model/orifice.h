/* orifice — the hydraulic restrictions of MODEL.md §4. */
#ifndef SHOCKOPT_ORIFICE_H
#define SHOCKOPT_ORIFICE_H

#include "case.h"

/* Sharp-edged orifice with a smooth laminar-turbulent transition (Simscape
 * "fixed orifice" form):  Q = Cd A sqrt(2/rho) dp / (dp^2 + p_cr^2)^(1/4),
 * p_cr = (rho/2) (Re_cr nu / (Cd D_H))^2.  Odd in dp, linear near 0, sqrt(dp)
 * for large dp.  A in m^2, D_H in m, dp in Pa; returns m^3/s.  A <= 0 gives 0. */
double orifice_flow(double cd, double re_cr, double rho, double nu, double area, double d_h,
                    double dp);

/* Hydraulic diameter of a round hole of area A: sqrt(4A/pi). */
double orifice_hole_diameter(double area);

/* Check-valve opening S(dp): 0 below p_open, 1 above p_full, C2 quintic ramp
 * (smootherstep) between; 0 for dp <= 0 (the valve blocks reverse flow). */
double orifice_check_opening(double p_open, double p_full, double dp);

/* Laminar leakage through the piston-seal annulus: Q = pi D c^3 dp / (12 mu L). */
double orifice_seal_leakage(double diameter, double clearance, double length, double mu, double dp);

#endif
