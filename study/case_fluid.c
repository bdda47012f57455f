/* case_fluid — the case's temperature rules (issue 21, model.md §2): the
 * data's temperatures a file leaves out, and the checks that involve more
 * than one key (the viscosity law, the gas charge and the floor must hold at
 * the operating and the bands' temperatures). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#include "case_schema.h"
#include "damper.h"
#include "fluid.h"
#include "units.h"

/* ISO 3448 viscosity grades: the 40 C midpoint in cSt */
static const int iso_vg_grades[] = {2,   3,   5,   7,   10,  15,  22,   32,   46,   68,
                                    100, 150, 220, 320, 460, 680, 1000, 1500, 2200, 3200};

void case_fluid_resolve(case_t *c, int have_viscosity_ref, int have_density_ref, int have_gas_t)
{
    /* before these keys, every property was given at temperature_K */
    if (!have_viscosity_ref)
        c->fluid.viscosity_reference = c->fluid.temperature;
    if (!have_density_ref)
        c->fluid.density_reference = c->fluid.temperature;
    if (!have_gas_t)
        c->damper.gas_charge_temperature = c->fluid.temperature;
}

static int bad(const char **key, const char *k, err_t *why, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int bad(const char **key, const char *k, err_t *why, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    *key = k;
    return err_set(why, SO_ERR_INPUT, "%s", msg);
}

/* The data of nu(T) (fluid_viscosity_line). */
static int check_viscosity_data(const fluid_params_t *f, const char **key, err_t *why)
{
    int grade = 0;
    for (size_t i = 0; i < sizeof iso_vg_grades / sizeof iso_vg_grades[0]; i++)
        grade |= f->iso_vg == iso_vg_grades[i];
    if (f->iso_vg && !grade)
        return bad(key, "fluid.iso_vg", why,
                   "%d is not an ISO 3448 grade (2, 3, 5, 7, 10, 15, 22, 32, 46, 68, 100, ... "
                   "3200; 0 = not given)",
                   f->iso_vg);
    if (f->iso_vg && f->viscosity_40c > 0)
        return bad(key, "fluid.iso_vg", why,
                   "give the 40 C viscosity once: iso_vg %d or viscosity_40C_cSt %g", f->iso_vg,
                   f->viscosity_40c / CST);
    double nu40 = f->viscosity_40c > 0 ? f->viscosity_40c : f->iso_vg * CST;
    if (f->viscosity_40c > 0 && f->viscosity_40c < FLUID_D341_MIN_NU)
        return bad(key, "fluid.viscosity_40C_cSt", why,
                   "ASTM D341's law holds for nu >= 2 cSt (%g cSt)", f->viscosity_40c / CST);
    if (f->viscosity_100c > 0 && f->viscosity_100c < FLUID_D341_MIN_NU)
        return bad(key, "fluid.viscosity_100C_cSt", why,
                   "ASTM D341's law holds for nu >= 2 cSt (%g cSt)", f->viscosity_100c / CST);
    if (f->viscosity_100c > 0 && !(nu40 > 0))
        return bad(key, "fluid.viscosity_100C_cSt", why,
                   "needs the 40 C value too (viscosity_40C_cSt or iso_vg)");
    if (f->viscosity_100c > 0 && !(f->viscosity_100c < nu40))
        return bad(key, "fluid.viscosity_100C_cSt", why,
                   "%g cSt must be below the 40 C value %g cSt", f->viscosity_100c / CST,
                   nu40 / CST);
    if (!(nu40 > 0) && f->viscosity_slope > 0 && f->kinematic_viscosity < FLUID_D341_MIN_NU)
        return bad(key, "fluid.viscosity_temperature_slope", why,
                   "ASTM D341's law holds for nu >= 2 cSt (kinematic_viscosity_cSt is %g)",
                   f->kinematic_viscosity / CST);
    return SO_OK;
}

/* The laws at oil temperature t: nu(t) in D341's range, the gas charge at t
 * not filled by the oil and above the floor. */
static int check_at(const case_t *c, double t, const char *tkey, const char **key, err_t *why)
{
    fluid_viscosity_line_t l;
    fluid_viscosity_line(&c->fluid, &l);
    double nu = fluid_kinematic_viscosity_at(&c->fluid, t);
    if (l.slope > 0 && nu < FLUID_D341_MIN_NU)
        return bad(key, tkey, why,
                   "at %g K the oil's viscosity is %.3g cSt, below 2 cSt where ASTM D341's law "
                   "holds",
                   t, nu / CST);
    if (nu > FLUID_MAX_NU) /* found by review: 200 K read as 5.8e5 cSt, +1411 % force */
        return bad(key, tkey, why,
                   "at %g K the oil's viscosity is %.3g cSt, above %g cSt: past the oil's pour "
                   "point, where the model's Newtonian oil does not hold",
                   t, nu / CST, FLUID_MAX_NU / CST);
    fluid_params_t fl;
    damper_params_t dp;
    err_t e = {0};
    if (damper_operating_at(c, t, &fl, &dp, &e)) {
        *key = tkey;
        return err_set(why, SO_ERR_INPUT, "%s", e.msg);
    }
    if (!(dp.gas_pressure > c->fluid.cavitation_pressure)) {
        *key = "damper.gas_pressure_bar";
        return err_set(why, SO_ERR_INPUT,
                       "at %g K the gas charge is %.3g bar, not above "
                       "fluid.cavitation_pressure_bar (%.3g bar)",
                       t, dp.gas_pressure / BAR, c->fluid.cavitation_pressure / BAR);
    }
    return SO_OK;
}

int case_fluid_check(const case_t *c, const char **key, err_t *why)
{
    const fluid_params_t *f = &c->fluid;
    int rc = check_viscosity_data(f, key, why);
    if (rc)
        return rc;
    for (int k = 0; k < DIR_COUNT; k++) /* a notch is a channel: it needs its length */
        if (c->valve[k].bleed_slot_height > 0 && !(c->valve[k].bleed_length > 0))
            return bad(key,
                       k == DIR_REBOUND ? "valves.rebound.bleed_slot_height_mm"
                                        : "valves.compression.bleed_slot_height_mm",
                       why, "a notch of %g mm needs bleed_length_mm > 0 (its channel length)",
                       c->valve[k].bleed_slot_height / MM);
    double tb = c->constraints.band_temperature;
    if (tb > 0 && tb < CASE_MIN_TEMPERATURE)
        return bad(key, "constraints.band_temperature_K", why,
                   "%g K: 0 (the operating temperature) or %g..%g K", tb, CASE_MIN_TEMPERATURE,
                   CASE_MAX_TEMPERATURE);
    if ((rc = check_at(c, f->temperature, "fluid.temperature_K", key, why)))
        return rc;
    if (tb > 0 && (rc = check_at(c, tb, "constraints.band_temperature_K", key, why)))
        return rc;
    fluid_viscosity_line_t l;
    fluid_viscosity_line(f, &l);
    if (c->tolerances.p[TOL_OIL_TEMP].spread > 0 && !(l.slope > 0))
        return bad(key, "tolerances.oil_temperature_K", why,
                   "needs fluid.viscosity_temperature_slope > 0 or viscosity_100C_cSt (how "
                   "viscosity follows temperature)");
    return SO_OK;
}
