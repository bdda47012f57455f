#include "fluid.h"

#include <math.h>

#include "units.h"

double fluid_oil_density(const fluid_params_t *f, double p)
{
    return f->density * exp((p - f->ref_pressure) / f->bulk_modulus); /* §2 */
}

double fluid_density(const fluid_params_t *f, double p)
{
    double v_gas = f->gas_mass_ratio * f->gas_constant * f->temperature / p;
    return (1.0 + f->gas_mass_ratio) / (1.0 / fluid_oil_density(f, p) + v_gas); /* §2 */
}

double fluid_bulk_modulus(const fluid_params_t *f, double p)
{
    double ro = fluid_oil_density(f, p);
    double zrt = f->gas_mass_ratio * f->gas_constant * f->temperature;
    /* §2: K_eff = [1/rho_o + zRT/p] / [1/(rho_o K) + zRT/p^2] */
    return (1.0 / ro + zrt / p) / (1.0 / (ro * f->bulk_modulus) + zrt / (p * p));
}

void fluid_state(const fluid_params_t *f, double p, fluid_state_t *out)
{
    /* the expressions of fluid_density and fluid_bulk_modulus, one exp */
    double ro = fluid_oil_density(f, p);
    double zrt = f->gas_mass_ratio * f->gas_constant * f->temperature;
    double v_gas = zrt / p;
    out->oil_density = ro;
    out->density = (1.0 + f->gas_mass_ratio) / (1.0 / ro + v_gas); /* §2 */
    out->bulk_modulus =
        (1.0 / ro + zrt / p) / (1.0 / (ro * f->bulk_modulus) + zrt / (p * p)); /* §2 */
}

double fluid_kinematic_viscosity_at(const fluid_params_t *f, double t)
{
    if (f->viscosity_slope == 0.0 || t == f->temperature)
        return f->kinematic_viscosity; /* the case's own value, bit for bit */
    /* ASTM D341 (Walther): Z = log10 log10(nu_cSt + 0.7) is linear in log10 T */
    double z0 = log10(log10(f->kinematic_viscosity / CST + 0.7));
    double z = z0 - f->viscosity_slope * log10(t / f->temperature);
    return (pow(10.0, pow(10.0, z)) - 0.7) * CST;
}

void fluid_at_temperature(const fluid_params_t *f, double t, fluid_params_t *out)
{
    *out = *f;
    out->kinematic_viscosity = fluid_kinematic_viscosity_at(f, t);
    out->temperature = t;
}

double fluid_dynamic_viscosity(const fluid_params_t *f)
{
    return f->density * f->kinematic_viscosity;
}

double fluid_gas_pressure_at_stroke(const damper_params_t *d, double x, double *volume)
{
    /* The rod leaving the tube (x > 0) frees A_rod x of volume that the gas fills. */
    double vg = d->gas_volume + d->rod_area * x;
    if (volume)
        *volume = vg;
    return d->gas_pressure * pow(d->gas_volume / vg, d->polytropic_index); /* p V^n = const */
}
