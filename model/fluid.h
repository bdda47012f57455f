/* fluid — oil-gas emulsion (MODEL.md §2) and the gas spring (§3). */
#ifndef SHOCKOPT_FLUID_H
#define SHOCKOPT_FLUID_H

#include "case.h"

/* Pure-oil density rho_o(p) = rho0 exp((p - p0)/K), kg/m^3. */
double fluid_oil_density(const fluid_params_t *f, double p);

/* Emulsion density rho(p) = (1 + zeta) / (1/rho_o + zeta R_s T / p), kg/m^3. */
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

/* Kinematic viscosity at oil temperature t (K), m^2/s, by Walther's
 * equation as standardized in ASTM D341 ("Standard practice for viscosity-
 * temperature charts for liquid petroleum products"):
 *   log10 log10(nu_cSt + 0.7) = A - B log10(T / K),
 * a straight line on the D341 chart.  B = f->viscosity_slope; A puts the line
 * through the case's point (f->temperature, f->kinematic_viscosity), so at
 * the case's temperature the result is exactly the case's viscosity (and with
 * B = 0 it is that viscosity at every temperature: the paper's constant-
 * temperature oil).  The 0.7 form holds for nu >= 2 cSt (the loader refuses a
 * slope below that).  Density is kept as the case's (its thermal expansion,
 * ~0.07 %/K for mineral oil, is outside the model). */
double fluid_kinematic_viscosity_at(const fluid_params_t *f, double t);

/* The fluid at oil temperature t: temperature (the emulsion's gas term, §2)
 * and kinematic viscosity (fluid_kinematic_viscosity_at) follow t. */
void fluid_at_temperature(const fluid_params_t *f, double t, fluid_params_t *out);

/* Dynamic viscosity mu = rho0 nu, Pa s. */
double fluid_dynamic_viscosity(const fluid_params_t *f);

/* Gas pressure of the compensation chamber with the rod extended by x (oil taken
 * as incompressible for this static relation): V_g = V_g0 + A_rod x,
 * p_g = p_g0 (V_g0 / V_g)^n.  Returns Pa; *volume gets V_g when non-NULL. */
double fluid_gas_pressure_at_stroke(const damper_params_t *d, double x, double *volume);

#endif
