/* case_valve_dynamics — the valve_dynamics group (model.md §4.1, issue 21
 * item 5): the disc stacks and check valves as second-order elements.  An
 * optional group: absent (every key 0) or enabled = false, the valves follow
 * their static law at once, as the paper's model does.  A key at 0 that the
 * dynamics need is refused when they are enabled (valve_dyn_create). */
#include "case_schema.h"
#include "units.h"

#define VD(key, member, sc, hi, unit, doc)                                                         \
    {                                                                                              \
        key, FT_DOUBLE, offsetof(valve_dynamics_params_t, member), sc, 0, hi, 0, unit, NULL, 0, 0, \
            doc                                                                                    \
    }

const field_t case_schema_valve_dynamics_fields[CASE_SCHEMA_N_VALVE_DYNAMICS] = {
    {"enabled", FT_BOOL, offsetof(valve_dynamics_params_t, enabled), 1, 0, 1, 0, "", NULL, 0, 0,
     "lift states for the stacks and check valves (false: they follow the static law at once)"},
    VD("disc_density_kg_per_m3", disc_density, 1, 30000, "kg/m^3",
       "density of the discs and check plates (steel 7850)"),
    VD("added_mass_scale", added_mass_scale, 1, 10, "-",
       "oil added mass in units of Lamb's (1 = Lamb 1920 / Lamb 1932, 0 = in vacuo)"),
    VD("stack_damping_ratio", stack_damping_ratio, 1, 20, "-",
       "zeta of the disc stacks (stated viscous damping, fraction of critical)"),
    VD("check_damping_ratio", check_damping_ratio, 1, 20, "-",
       "zeta of the check valves (stated: the squeeze film under the plate, model.md §4.1)"),
    VD("seat_restitution", seat_restitution, 1, 1, "-",
       "coefficient of restitution of the seats and the check valve's stop"),
    VD("check_outer_diameter_mm", check_outer_diameter, MM, 400, "mm",
       "check-valve plate outer diameter"),
    VD("check_inner_diameter_mm", check_inner_diameter, MM, 400, "mm",
       "check-valve plate inner diameter"),
    VD("check_thickness_mm", check_thickness, MM, 5, "mm", "check-valve plate thickness"),
    VD("check_lift_mm", check_lift, MM, 10, "mm",
       "check-valve travel from its seat to its stop (full opening)"),
};
