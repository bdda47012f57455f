/* fluid — oil-gas emulsion (MODEL.md §2), the gas spring (§3) and the oil's
 * properties at its operating temperature (model.md §2). */
#ifndef SHOCKOPT_FLUID_H
#define SHOCKOPT_FLUID_H

#include "case.h"

/* Pure-oil density rho_o(p) = rho0 exp((p - p0)/K), kg/m^3. */
double fluid_oil_density(const fluid_params_t *f, double p);

/* Emulsion density rho(p) = (1 + zeta) / (1/rho_o + zeta R_s T / (p - p_cav)), kg/m^3:
 * the free gas's bubbles hold gas and oil vapour, so the gas is at p - p_cav
 * (Dalton; Brennen, "Cavitation and Bubble Dynamics", 1995, ch. 2: a bubble
 * holds vapour at p_v and non-condensable gas, p = p_v + p_gas; surface
 * tension neglected).  With
 * p_cav = 0 it is Table 1's emulsion; as p falls to p_cav the bubbles grow
 * without bound: the chamber cavitates at p_cav and never below it. */
double fluid_density(const fluid_params_t *f, double p);

/* Effective bulk modulus K_eff(p) = rho dp/drho of the emulsion, Pa (MODEL.md §2). */
double fluid_bulk_modulus(const fluid_params_t *f, double p);

/* rho_o, rho and K_eff at one pressure from one exp: the same bits as
 * fluid_oil_density, fluid_density and fluid_bulk_modulus (the right-hand
 * side needs all three per chamber; exp was ~3 % of a rig run). */
typedef struct {
    double oil_density, density, bulk_modulus; /* kg/m^3, kg/m^3, Pa */
} fluid_state_t;
void fluid_state(const fluid_params_t *f, double p, fluid_state_t *out);

/* The line nu(T) on the chart of ASTM D341 ("Standard practice for
 * viscosity-temperature charts for liquid petroleum products"), Walther's
 * equation  log10 log10(nu_cSt + 0.7) = A - B log10(T / K), as a point
 * (t_ref, nu_ref) and the slope B.  One rule for the case's three ways of
 * giving it: the 40 C value (viscosity_40c, or the ISO 3448 grade iso_vg,
 * which is the 40 C midpoint in cSt) and the 100 C value give point and slope
 * (the two points of an oil's data sheet); a 40 C value alone takes the slope
 * viscosity_slope; otherwise kinematic_viscosity at viscosity_reference (0:
 * at temperature) with viscosity_slope (B = 0: nu independent of T, the
 * paper's constant-temperature oil).  The 0.7 form holds for nu >= 2 cSt:
 * the loader refuses data and temperatures below that. */
#define FLUID_D341_MIN_NU (2.0e-6) /* m^2/s: 2 cSt, the 0.7 form's lower end (ASTM D341) */
/* m^2/s: 20 000 cSt, about where a damper oil stops flowing (its pour point,
 * -50 to -60 C for the paper's oil by D341: 6 550 cSt at 223 K, 35 000 at
 * 213 K): colder, a Newtonian oil is no model of the damper */
#define FLUID_MAX_NU (2.0e-2)
typedef struct {
    double t_ref;  /* K */
    double nu_ref; /* m^2/s at t_ref */
    double slope;  /* Walther B */
} fluid_viscosity_line_t;
void fluid_viscosity_line(const fluid_params_t *f, fluid_viscosity_line_t *out);

/* Kinematic viscosity at oil temperature t (K) on that line, m^2/s; at the
 * line's point exactly nu_ref. */
double fluid_kinematic_viscosity_at(const fluid_params_t *f, double t);

/* Density rho0 at the reference pressure p0 and oil temperature t, kg/m^3:
 * rho0(t) = rho0 exp(-alpha (t - T_rho)), a constant volumetric expansion
 * coefficient alpha = thermal_expansion (V = V_ref exp(alpha dT)), T_rho =
 * density_reference (0: temperature); exactly rho0 at T_rho or for alpha = 0. */
double fluid_density_at(const fluid_params_t *f, double t);

/* The same oil at operating temperature t, its data restated at t: the
 * viscosity as the point (t, nu(t)) on the same D341 line (the 40 / 100 C
 * data then cleared), the density as rho0(t) at reference t, and t the
 * emulsion's gas temperature (§2).  With t the references, the input's
 * values bit for bit.  The model calls it with f->temperature (the case's
 * operating temperature); robust with a sampled test temperature. */
void fluid_at_temperature(const fluid_params_t *f, double t, fluid_params_t *out);

/* Dynamic viscosity mu = rho0 nu, Pa s, of a fluid at its references. */
double fluid_dynamic_viscosity(const fluid_params_t *f);

/* The gas charge at oil temperature t: the damper's gas_pressure and
 * gas_volume hold at gas_charge_temperature T_c (0: f->temperature).  At t
 * the oil (V_r0 + V_c0 at T_c, mass fixed) has grown by
 * dV = (V_r0 + V_c0) (exp(alpha (t - T_c)) - 1) into the gas side, and the
 * sealed gas (ideal, mass fixed) follows: V_g = V_g0 - dV,
 * p_g = p_g0 (t / T_c) (V_g0 / V_g); the compression chamber holds V_c0 + dV.
 * out gets d with those values (and T_c = t); at t = T_c, d bit for bit.
 * SO_ERR_INPUT when the oil's expansion fills the gas volume. */
int fluid_gas_at_temperature(const fluid_params_t *f, const damper_params_t *d, double t,
                             damper_params_t *out, err_t *e);

/* Gas pressure of the compensation chamber with the rod extended by x (oil taken
 * as incompressible for this static relation): V_g = V_g0 + A_rod x,
 * p_g = p_g0 (V_g0 / V_g)^n.  Returns Pa; *volume gets V_g when non-NULL. */
double fluid_gas_pressure_at_stroke(const damper_params_t *d, double x, double *volume);

#endif
