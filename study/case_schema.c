/* case_schema — the schema's table and its value parsing and printing (case_schema.h).
 * Over 600 lines: the table is most of it, and one table is the point. */
#include "case_schema.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "opt_limits.h"
#include "units.h"

#define NUM(k, st, m, sc, lo, hi, fl, u, doc)                                                      \
    {                                                                                              \
        k, FT_DOUBLE, offsetof(st, m), sc, lo, hi, fl, u, NULL, 0, 0, doc                          \
    }
#define INT(k, st, m, lo, hi, doc)                                                                 \
    {                                                                                              \
        k, FT_INT, offsetof(st, m), 1, lo, hi, 0, "", NULL, 0, 0, doc                              \
    }
#define BOOL(k, st, m, doc)                                                                        \
    {                                                                                              \
        k, FT_BOOL, offsetof(st, m), 1, 0, 1, 0, "", NULL, 0, 0, doc                               \
    }
#define STR(k, st, m, doc)                                                                         \
    {                                                                                              \
        k, FT_STRING, offsetof(st, m), 1, 0, 0, 0, "", NULL, sizeof(((st *)0)->m), 0, doc          \
    }
#define OPT_ENUM(k, st, m, names, doc)                                                             \
    {                                                                                              \
        k, FT_ENUM, offsetof(st, m), 1, 0, 0, F_OPTIONAL, "", names, 0, 0, doc                     \
    }
#define ENUM(k, st, m, names, doc)                                                                 \
    {                                                                                              \
        k, FT_ENUM, offsetof(st, m), 1, 0, 0, 0, "", names, 0, 0, doc                              \
    }
#define ARR(k, st, m, cnt, sc, lo, hi, fl, u, doc)                                                 \
    {                                                                                              \
        k, FT_DARRAY, offsetof(st, m), sc, lo, hi, fl, u, NULL,                                    \
            sizeof(((st *)0)->m) / sizeof(double), offsetof(st, cnt), doc                          \
    }

static const field_t fluid_fields[] = {
    NUM("bulk_modulus_Pa", fluid_params_t, bulk_modulus, 1, CASE_BULK_MODULUS_MIN,
        CASE_BULK_MODULUS_MAX, 0, "Pa", "oil bulk modulus K"),
    NUM("gas_oil_mass_ratio", fluid_params_t, gas_mass_ratio, 1, CASE_GAS_MASS_RATIO_MIN,
        CASE_GAS_MASS_RATIO_MAX, 0, "-", "dissolved/entrained gas mass fraction zeta"),
    NUM("gas_constant_J_per_kgK", fluid_params_t, gas_constant, 1, 1, 1e5, 0, "J/(kg K)",
        "specific gas constant R_s (N2: 296.8)"),
    NUM("temperature_K", fluid_params_t, temperature, 1, 200, 500, 0, "K",
        "operating oil temperature T (the damper's and the gas's)"),
    NUM("density_kg_per_m3", fluid_params_t, density, 1, 500, 2000, 0, "kg/m^3",
        "oil density rho0 at the reference pressure"),
    NUM("reference_pressure_bar", fluid_params_t, ref_pressure, BAR, 0, 1000, 0, "bar",
        "reference pressure p0 of the density law"),
    NUM("kinematic_viscosity_cSt", fluid_params_t, kinematic_viscosity, CST, 0.1, 10000, 0, "cSt",
        "kinematic viscosity nu at viscosity_reference_K"),
    NUM("viscosity_temperature_slope", fluid_params_t, viscosity_slope, 1, 0, 10, F_OPTIONAL, "-",
        "Walther (ASTM D341) slope B of nu(T) (0 = nu constant)"),
    /* issue 21: the operating temperature apart from the data's */
    NUM("viscosity_reference_K", fluid_params_t, viscosity_reference, 1, CASE_MIN_TEMPERATURE,
        CASE_MAX_TEMPERATURE, F_OPTIONAL, "K",
        "temperature of kinematic_viscosity_cSt (absent: temperature_K as read)"),
    NUM("viscosity_40C_cSt", fluid_params_t, viscosity_40c, CST, 0, 10000, F_OPTIONAL, "cSt",
        "nu at 40 C (data sheet; 0 = not given); replaces kinematic_viscosity_cSt"),
    NUM("viscosity_100C_cSt", fluid_params_t, viscosity_100c, CST, 0, 10000, F_OPTIONAL, "cSt",
        "nu at 100 C (0 = not given): with the 40 C value the ASTM D341 line, B from both"),
    {"iso_vg", FT_INT, offsetof(fluid_params_t, iso_vg), 1, 0, 3200, F_OPTIONAL, "", NULL, 0, 0,
     "ISO 3448 viscosity grade: nu at 40 C in cSt (0 = not given)"},
    NUM("density_reference_K", fluid_params_t, density_reference, 1, CASE_MIN_TEMPERATURE,
        CASE_MAX_TEMPERATURE, F_OPTIONAL, "K",
        "temperature of density_kg_per_m3 (absent: temperature_K as read)"),
    NUM("thermal_expansion_per_K", fluid_params_t, thermal_expansion, 1, 0, 2e-3, F_OPTIONAL, "1/K",
        "oil volumetric expansion alpha: rho0 exp(-alpha dT) (0 = density constant)"),
    NUM("cavitation_pressure_bar", fluid_params_t, cavitation_pressure, BAR, 0, 1, F_OPTIONAL,
        "bar", "absolute floor of the chamber pressures: vapour / gas release (0 = vacuum)"),
};

static const field_t damper_fields[] = {
    NUM("rod_area_m2", damper_params_t, rod_area, 1, 1e-6, 1e-2, 0, "m^2", "A_rod"),
    NUM("piston_area_m2", damper_params_t, piston_area, 1, 1e-6, 1e-1, 0, "m^2",
        "A_com (A_reb = A_com - A_rod)"),
    NUM("rebound_volume_m3", damper_params_t, rebound_volume, 1, 1e-9, 1e-1, 0, "m^3", "V_r0"),
    NUM("compression_volume_m3", damper_params_t, compression_volume, 1, 1e-9, 1e-1, 0, "m^3",
        "V_c0"),
    NUM("moving_mass_kg", damper_params_t, moving_mass, 1, 1e-3, 1000, 0, "kg",
        "m1: top mount + piston-rod assembly"),
    NUM("gas_volume_m3", damper_params_t, gas_volume, 1, 1e-9, 1e-1, 0, "m^3", "V_g0"),
    NUM("gas_pressure_bar", damper_params_t, gas_pressure, BAR, 1.5, 500, 0, "bar",
        "initial gas pressure p_g0, absolute"),
    NUM("polytropic_index", damper_params_t, polytropic_index, 1, 1, 1.67, 0, "-",
        "gas polytropic index n (1 = isothermal)"),
    NUM("atmospheric_pressure_bar", damper_params_t, atmospheric_pressure, BAR, 0.5, 1.2, 0, "bar",
        "ambient pressure"),
    NUM("coulomb_friction_N", damper_params_t, coulomb_friction, 1, 0, CASE_FRICTION_MAX_N, 0, "N",
        "seal friction F_c"),
    NUM("friction_smoothing_velocity_m_per_s", damper_params_t, friction_smoothing_velocity, 1,
        CASE_SMOOTHING_MIN, CASE_SMOOTHING_MAX, 0, "m/s", "v_s of F_c tanh(v/v_s)"),
    NUM("viscous_friction_Ns_per_m", damper_params_t, viscous_friction, 1, 0, 1e4, 0, "N s/m",
        "c_f"),
    BOOL("gas_force_compensation", damper_params_t, gas_force_compensation,
         "subtract the static gas force from damping forces (dyno practice)"),
    NUM("gas_charge_temperature_K", damper_params_t, gas_charge_temperature, 1,
        CASE_MIN_TEMPERATURE, CASE_MAX_TEMPERATURE, F_OPTIONAL, "K",
        "temperature of gas_pressure_bar and gas_volume_m3 (absent: fluid.temperature_K as read)"),
};

static const field_t restriction_fields[] = {
    NUM("discharge_coefficient", restriction_params_t, discharge_coefficient, 1, 0.01, 1, 0, "-",
        "C_d of every orifice"),
    NUM("critical_reynolds", restriction_params_t, critical_reynolds, 1, 1, 1000, 0, "-",
        "Re_cr of the laminar-turbulent transition (10-150 typical)"),
    NUM("check_open_pressure_bar", restriction_params_t, check_open_pressure, BAR, 0,
        CASE_CHECK_MAX_BAR, 0, "bar", "check valve starts to open"),
    NUM("check_full_pressure_bar", restriction_params_t, check_full_pressure, BAR,
        CASE_CHECK_FULL_MIN_BAR, CASE_CHECK_MAX_BAR, 0, "bar", "check valve fully open"),
    NUM("seal_diameter_mm", restriction_params_t, seal_diameter, MM, 1, 500, 0, "mm",
        "piston seal diameter"),
    NUM("seal_clearance_um", restriction_params_t, seal_clearance, UM, 0, 1000, 0, "um",
        "radial clearance of the piston seal"),
    NUM("seal_length_mm", restriction_params_t, seal_length, MM, 0.01, 100, 0, "mm",
        "seal land length"),
};

static const field_t valve_fields[] = {
    NUM("outer_radius_mm", valve_geometry_t, outer_radius, MM, 0.1, 100, 0, "mm",
        "a: seat / outer disc radius (fitted)"),
    NUM("clamp_radius_mm", valve_geometry_t, clamp_radius, MM, 0.1, 100, 0, "mm",
        "b: clamp radius"),
    NUM("load_radius_mm", valve_geometry_t, load_radius, MM, 0.1, 100, 0, "mm",
        "r0: pressure acts on r0..a"),
    NUM("preload_mm", valve_geometry_t, preload, MM, 0, 5, 0, "mm", "z0: stack preload"),
    NUM("bleed_area_mm2", valve_geometry_t, bleed_area, MM2, 0, 1000, 0, "mm^2",
        "A_b: bleed orifice area"),
    NUM("port_area_mm2", valve_geometry_t, port_area, MM2, 0.01, 10000, 0, "mm^2",
        "A_p: port + check valve area"),
    NUM("stress_factor", valve_geometry_t, stress_factor, 1, 0, 10, F_OPTIONAL, "-",
        "c_sigma of this stack (fitted per valve; 0 or absent = disc.stress_factor)"),
    NUM("bleed_length_mm", valve_geometry_t, bleed_length, MM, 0, 100, F_OPTIONAL, "mm",
        "laminar channel length of the bleed (0 or absent = a sharp-edged orifice)"),
    NUM("bleed_slot_height_mm", valve_geometry_t, bleed_slot_height, MM, 0, 10, F_OPTIONAL, "mm",
        "height of a notch bleed, width = area / height (0 or absent = a round hole)"),
    NUM("seat_land_mm", valve_geometry_t, seat_land, MM, 0, 20, F_OPTIONAL, "mm",
        "radial width of the seat land: the lift gap's laminar length (0 or absent = sharp)"),
};

/* valves.*.stack: one entry of a listed stack (model.md §5.2), from the seat
 * outwards; the entry with design = true takes its thickness and count from
 * the design (x1, x2 compression; x3, x4 rebound) and may not give them. */
const field_t case_schema_shim_fields[] = {
    NUM("diameter_mm", shim_entry_t, diameter, MM, 1, 400, F_OPTIONAL, "mm",
        "outer diameter (absent: the seat's, 2 x outer_radius_mm)"),
    NUM("thickness_mm", shim_entry_t, thickness, MM, CASE_MIN_THICKNESS_MM, CASE_MAX_THICKNESS_MM,
        F_OPTIONAL, "mm", "disc thickness (not on the design entry)"),
    {"count", FT_INT, offsetof(shim_entry_t, count), 1, 1, CASE_MAX_DISCS, F_OPTIONAL, "", NULL, 0,
     0, "discs of this diameter and thickness (not on the design entry)"},
    {"design", FT_BOOL, offsetof(shim_entry_t, design), 1, 0, 1, F_OPTIONAL, "", NULL, 0, 0,
     "thickness and count are the design's (x1, x2 compression; x3, x4 rebound)"},
};
const int case_schema_n_shim_fields = LEN(case_schema_shim_fields);

static const field_t disc_fields[] = {
    NUM("youngs_modulus_GPa", disc_material_t, youngs_modulus, GPA, 1, 1000, 0, "GPa", "E"),
    NUM("poisson_ratio", disc_material_t, poisson_ratio, 1, 0.01, 0.5, F_HI_OPEN, "-", "nu"),
    NUM("stress_factor", disc_material_t, stress_factor, 1, 0.01, 10, 0, "-",
        "c_sigma: plate-theory correction of a valve without its own (fitted)"),
    NUM("allowable_stress_MPa", disc_material_t, allowable_stress, MPA, 1, 10000, 0, "MPa",
        "allowable stress (Table 3, D6): the most constraints.max_stress_MPa may be"),
};

static const field_t fatigue_fields[] = {
    NUM("endurance_stress_MPa", sn_curve_t, endurance_stress, MPA, 1, 10000, 0, "MPa", "sigma_D"),
    NUM("endurance_cycles", sn_curve_t, endurance_cycles, 1, 1, 1e15, 0, "cycles", "N_D"),
    NUM("exponent", sn_curve_t, exponent, 1, 1, 100, 0, "-", "k of N = N_D (sigma_D/sigma)^k"),
};

static const field_t rig_fields[] = {
    NUM("p_gain_per_mm", rig_params_t, p_gain, PER_MM, 0, 100, 0, "1/mm",
        "P: spool fraction per mm of position error"),
    NUM("i_gain_per_mm_s", rig_params_t, i_gain, PER_MM, 0, 1000, 0, "1/(mm s)", "I"),
    NUM("d_gain_s_per_mm", rig_params_t, d_gain, PER_MM, 0, 10, 0, "s/mm", "D"),
    NUM("ff_gain_s_per_mm", rig_params_t, ff_gain, PER_MM, 0, 10, 0, "s/mm",
        "FF: on the command velocity"),
    /* range, not a unit: K_dp is 1e-8 /Pa in the shipped case */
    NUM("dp_feedback_per_Pa", rig_params_t, dp_feedback, 1, 0, 1e-6, 0, "1/Pa",
        "K_dp: delta-p stabilization (D9)"),
    NUM("output_scale", rig_params_t, output_scale, 1, 1e-3, 100, 0, "-",
        "controller output multiplier"),
    NUM("bulk_modulus_Pa", rig_params_t, bulk_modulus, 1, 1e7, 1e11, 0, "Pa",
        "actuator oil bulk modulus"),
    NUM("rod_diameter_mm", rig_params_t, rod_diameter, MM, 1, 1000, 0, "mm",
        "actuator rod diameter (Table 2, for the record: the model uses piston_area_mm2)"),
    NUM("chamber_volume_m3", rig_params_t, chamber_volume, 1, 1e-9, 1, 0, "m^3", "V_A0 = V_B0"),
    NUM("piston_area_mm2", rig_params_t, piston_area, MM2, 1, 1e6, 0, "mm^2", "A, each side"),
    NUM("piston_mass_kg", rig_params_t, piston_mass, 1, 1e-3, 1e4, 0, "kg", "m_a"),
    NUM("piston_friction_Ns_per_m", rig_params_t, piston_friction, 1, 0, 1e6, 0, "N s/m", "c_a"),
    NUM("leak_coefficient_m3_per_sPa", rig_params_t, leak_coefficient, 1, 0, 1e-8, 0, "m^3/(s Pa)",
        "C_L cross-piston leakage"),
    NUM("valve_flow_gain_m3_per_s_sqrtPa", rig_params_t, valve_flow_gain, 1, 1e-12, 1e-3, 0,
        "m^3/(s sqrt(Pa))", "K_v of the servo valve"),
    NUM("supply_pressure_bar", rig_params_t, supply_pressure, BAR, 1, 1000, 0, "bar", "p_s"),
    NUM("tank_pressure_bar", rig_params_t, tank_pressure, BAR, 0, 100, 0, "bar", "p_T"),
    NUM("valve_frequency_Hz", rig_params_t, valve_frequency, 1, 1, 10000, 0, "Hz",
        "spool natural frequency"),
    NUM("valve_damping", rig_params_t, valve_damping, 1, 1e-3, 10, 0, "-", "spool damping ratio"),
};

static const field_t top_mount_fields[] = {
    NUM("stiffness_N_per_mm", top_mount_params_t, stiffness, N_PER_MM, 1e-3, 1e6, 0, "N/mm",
        "k0 of the reference curve"),
    NUM("nonlinear_travel_mm", top_mount_params_t, nonlinear_travel, MM, 1e-3, 100, 0, "mm",
        "delta0: F = k0 d (1 + (d/delta0)^2)"),
    NUM("damping_Ns_per_m", top_mount_params_t, damping, 1, 0, CASE_MOUNT_DAMPING_MAX, 0, "N s/m",
        "c_tm"),
};

static const char *const excitation_kinds[] = {"gaussian", "multisine", NULL};
static const field_t excitation_fields[] = {
    OPT_ENUM("kind", excitation_params_t, kind, excitation_kinds,
             "gaussian (D10, default) | multisine (random phases, flat to the cutoff, period = "
             "record)"),
    INT("seed", excitation_params_t, seed, 0, 2147483647, "random command seed"),
    NUM("sigma_mm", excitation_params_t, sigma, MM, 1e-3, 100, 0, "mm",
        "command standard deviation (D10: 10 mm p-p = 6 sigma)"),
    NUM("cutoff_Hz", excitation_params_t, cutoff, 1, 0.1, 1000, 0, "Hz",
        "Butterworth low-pass corner"),
    INT("filter_order", excitation_params_t, filter_order, 2, 8, "Butterworth order (even)"),
    NUM("sample_rate_Hz", excitation_params_t, sample_rate, 1, 256, 65536, 0, "Hz",
        "output sample rate"),
    NUM("preroll_s", excitation_params_t, preroll, 1, 0, 100, 0, "s", "filter pre-roll"),
    NUM("fade_in_s", excitation_params_t, fade_in, 1, 0, 100, 0, "s", "raised-cosine fade-in"),
    NUM("transient_s", excitation_params_t, transient, 1, 0, 100, 0, "s",
        "dropped before the record"),
    NUM("record_s", excitation_params_t, record, 1, 1e-3, 3600, 0, "s", "analysed record length"),
    NUM("long_record_s", excitation_params_t, long_record_s, 1, 0, 3600, F_OPTIONAL, "s",
        "front re-evaluation record (multi-fidelity; 0 or absent = off)"),
};

static const char *const spectrum_outputs[] = {"rod", "actuator", NULL};
static const field_t spectrum_fields[] = {
    INT("segment_samples", spectrum_params_t, segment, 64, 1 << 20, "Welch segment length"),
    NUM("overlap", spectrum_params_t, overlap, 1, 0, 0.9, 0, "-", "Welch overlap fraction"),
    NUM("band_halfwidth_Hz", spectrum_params_t, band_halfwidth, 1, 1e-3, 100, 0, "Hz",
        "A_f averages bins within +- this of f"),
    ENUM("output", spectrum_params_t, output, spectrum_outputs,
         "acceleration analysed: rod | actuator"),
};

static const field_t solver_fields[] = {
    NUM("rtol", solver_params_t, rtol, 1, 1e-12, 1e-1, 0, "-", "CVODE relative tolerance"),
    NUM("atol_pressure_Pa", solver_params_t, atol_pressure, 1, 1e-9, 1e5, 0, "Pa",
        "absolute tolerance of pressures"),
    NUM("atol_position_m", solver_params_t, atol_position, 1, 1e-15, 1, 0, "m",
        "absolute tolerance of positions"),
    NUM("atol_velocity_m_per_s", solver_params_t, atol_velocity, 1, 1e-15, 10, 0, "m/s",
        "absolute tolerance of velocities"),
    INT("max_steps", solver_params_t, max_steps, 1, 100000000, "CVODE step limit per output"),
    NUM("max_step_s", solver_params_t, max_step, 1, 0, 10, 0, "s", "largest step (0 = none)"),
    INT("lut_points", solver_params_t, lut_points, 16, 100000, "valve look-up table size"),
};

static const char *const df_modes[] = {"signed_mean", "mean_abs", NULL};
static const char *const combines[] = {"mean", "max", NULL};
static const char *const psd_norms[] = {"span", "points", NULL};
static const char *const psd_targets[] = {"baseline", "file", NULL};
static const char *const psd_sides[] = {"two_sided", "louder", NULL};
static const field_t objective_fields[] = {
    ENUM("df_mode", objective_params_t, df_mode, df_modes,
         "eq. 11: signed_mean (D3 default) | mean_abs"),
    NUM("df_alpha", objective_params_t, df_alpha, 1, 1e-3, 10, 0, "-",
        "alpha of eq. 11: a whole one the printed power (an even one squares the signed "
        "deviations), any other sgn(x)|x|^alpha, so the two differ at even alpha"),
    ENUM("df_combine", objective_params_t, df_combine, combines,
         "rebound + compression: mean | max"),
    NUM("psd_low_Hz", objective_params_t, psd_f_lo, 1, 1e-3, 10000, 0, "Hz", "a of eq. 13"),
    NUM("psd_high_Hz", objective_params_t, psd_f_hi, 1, 1e-3, 10000, 0, "Hz", "b of eq. 13"),
    NUM("psd_step_Hz", objective_params_t, psd_f_step, 1, 1e-3, 1000, 0, "Hz",
        "frequency step of eq. 13"),
    NUM("psd_tol_dB", objective_params_t, psd_tol, 1, 1e-3, 100, 0, "dB", "tol_PSD"),
    NUM("psd_alpha", objective_params_t, psd_alpha, 1, 1e-3, 10, 0, "-",
        "alpha of eq. 13: a whole one the printed power, any other sgn(x)|x|^alpha (as df_alpha)"),
    OPT_ENUM("psd_sided", objective_params_t, psd_sided, psd_sides,
             "eq. 13 as printed: two_sided (default) | louder (only bands above the target)"),
    ENUM("psd_norm", objective_params_t, psd_norm, psd_norms,
         "divide by span (b - a, as printed) | points (D4)"),
    ENUM("psd_target", objective_params_t, psd_target, psd_targets,
         "baseline design's spectrum + offset | file"),
    STR("psd_target_file", objective_params_t, psd_target_file,
        "target spectrum CSV (Hz, dB) when psd_target = \"file\""),
    NUM("psd_target_offset_dB", objective_params_t, psd_target_offset, 1, -100, 100, 0, "dB",
        "added to the baseline spectrum (Table 3: -3 dB)"),
    STR("baseline", objective_params_t, baseline, "design whose spectrum is the PSD target"),
    ARR("stress_velocities_m_per_s", objective_params_t, stress_velocity, n_stress_v, 1, 1e-4,
        CASE_MAX_VELOCITY, 0, "m/s", "velocities of eq. 14"),
    NUM("stress_tol_MPa", objective_params_t, stress_tol, MPA, 1e-3, 10000, 0, "MPa", "tol_STRESS"),
    NUM("stress_ref_MPa", objective_params_t, stress_ref, MPA, 0, 10000, 0, "MPa", "sigma_ref"),
    NUM("stress_alpha", objective_params_t, stress_alpha, 1, 1e-3, 10, 0, "-",
        "alpha of eq. 14 (D5: 1; 2 as printed)"),
    ENUM("stress_combine", objective_params_t, stress_combine, combines,
         "rebound + compression valves: max (critical) | mean"),
};

static const field_t constraint_fields[] = {
    BOOL("force_in_band", constraint_params_t, force_in_band, "every band force inside [min, max]"),
    NUM("max_stress_MPa", constraint_params_t, max_stress, MPA, 1e-3, 10000, 0, "MPa",
        "critical disc stress limit (at most disc.allowable_stress_MPa)"),
    NUM("max_psd_error", constraint_params_t, max_psd_error, 1, 0, 1e6, 0, "-",
        "eps_PSD limit (0 = off)"),
    NUM("band_temperature_K", constraint_params_t, band_temperature, 1, 0, CASE_MAX_TEMPERATURE,
        F_OPTIONAL, "K",
        "oil temperature the bands hold at: band forces, eps_DF, band check (0 = "
        "fluid.temperature_K)"),
    NUM("mount_travel_mm", constraint_params_t, mount_travel, MM, 0, CASE_MAX_MOUNT_TRAVEL_MM,
        F_OPTIONAL, "mm",
        "limit of the top mount's peak travel on the rig, from its static deflection, over "
        "the record eps_PSD is from (0 or absent = none)"),
};

static const field_t optimizer_fields[] = {
    INT("population", optimizer_params_t, population, OPT_MIN_POPULATION, OPT_MAX_POPULATION,
        "population size"),
    INT("generations", optimizer_params_t, generations, 1, OPT_MAX_GENERATIONS, "generation limit"),
    INT("seed", optimizer_params_t, seed, 0, 2147483647, "random seed"),
    INT("threads", optimizer_params_t, threads, OPT_MIN_THREADS, OPT_MAX_THREADS,
        "worker threads (0 = all cores)"),
    NUM("pareto_fraction", optimizer_params_t, pareto_fraction, 1, 0.01, 1, 0, "-",
        "share of the population kept on the first front (gamultiobj)"),
    NUM("crossover_fraction", optimizer_params_t, crossover_fraction, 1, 0, 1, 0, "-",
        "offspring made by crossover"),
    NUM("mutation_rate", optimizer_params_t, mutation_rate, 1, 0, 1, 0, "-",
        "per-variable mutation probability (0 = 1/n)"),
    INT("max_evaluations", optimizer_params_t, max_evaluations, 0, 2147483647,
        "unique evaluation limit (0 = none)"),
    NUM("max_time_s", optimizer_params_t, max_time, 1, 0, 1e7, 0, "s", "time limit (0 = none)"),
    INT("stall_generations", optimizer_params_t, stall_generations, 1, OPT_MAX_GENERATIONS,
        "hypervolume stall window, in generations since the progress box was fixed or "
        "last widened (it widens when a front design lies beyond it)"),
    NUM("hv_tolerance", optimizer_params_t, hv_tolerance, 1, 0, 1, 0, "-",
        "relative hypervolume change counted as a stall"),
    NUM("refine_margin_se", optimizer_params_t, refine_margin_se, 1, 0, 10, F_OPTIONAL, "-",
        "paired standard errors of eps_PSD within which a design is re-evaluated with the "
        "front (0 or absent = 2)"),
    {"refine_race", FT_BOOL, offsetof(optimizer_params_t, refine_race), 1, 0, 1, F_OPTIONAL, "",
     NULL, 0, 0,
     "the refinement races the screened designs by stack pair from record_s over records 4 "
     "times longer to long_record_s (paired SEs, a family-wise chance of 0.05 of dropping a "
     "front design; enumerate --race's rule) instead of running those within refine_margin_se "
     "at the long record"},
    BOOL("seed_weighted_sum", optimizer_params_t, seed_weighted_sum,
         "seed the population with weighted-sum optima"),
    NUM("min_yield", optimizer_params_t, min_yield, 1, 0, 1, F_OPTIONAL, "-",
        "robust optimization: least yield under the tolerances (0 or absent = off)"),
    {"yield_samples", FT_INT, offsetof(optimizer_params_t, yield_samples), 1, 0, 1000000,
     F_OPTIONAL, "", NULL, 0, 0, "Monte Carlo samples of that yield (0 or absent = 1000)"},
    {"yield_objective", FT_BOOL, offsetof(optimizer_params_t, yield_objective), 1, 0, 1, F_OPTIONAL,
     "", NULL, 0, 0, "first objective 1 - yield (yield_loss) instead of eps_DF"},
    {"no_psd", FT_BOOL, offsetof(optimizer_params_t, no_psd), 1, 0, 1, F_OPTIONAL, "", NULL, 0, 0,
     "optimize and enumerate without eps_PSD (eps_DF and eps_S: quasi-static, fast), as --no-psd"},
    {"travel_objective", FT_BOOL, offsetof(optimizer_params_t, travel_objective), 1, 0, 1,
     F_OPTIONAL, "", NULL, 0, 0,
     "a fourth objective: the top mount's peak travel on the rig (needs the rig: not with "
     "no_psd)"},
};

static const field_t preference_fields[] = {
    {"minkowski_c", FT_NUM_OR_INF, offsetof(preference_params_t, minkowski_c), 1, 0.1, 20, 0, "-",
     NULL, 0, 0, "c of eq. 10: 1, 2, ... or \"inf\" (Chebyshev)"},
    STR("reference", preference_params_t, reference,
        "reference point of eq. 10: \"utopia\" or a design name"),
    BOOL("normalize", preference_params_t, normalize,
         "divide each objective by the span from the reference point to the front's worst value"),
    NUM("weight_total_discs", preference_params_t, weight_total_discs, 1, 0, 1000, 0, "-",
        "preference for fewer discs (cost)"),
    NUM("weight_distinct_thickness", preference_params_t, weight_distinct_thickness, 1, 0, 1000, 0,
        "-", "preference for one disc thickness (standardization)"),
    NUM("weight_fatigue_life", preference_params_t, weight_fatigue_life, 1, 0, 1000, 0, "-",
        "preference for fatigue life"),
};

static const char *const scatter_dists[] = {"normal", "uniform", "lognormal", "truncated_normal",
                                            NULL};
#define SCATTER_DOC                                                                                \
    "normal (spread = sigma) | uniform (spread = half-width) | lognormal (mean = nominal, "        \
    "spread = sd; never negative) | truncated_normal (normal conditioned on >= 0)"
#define TOL(name, k, sc, hi, u, doc)                                                               \
    ENUM(name "_dist", tolerance_params_t, p[k].dist, scatter_dists, SCATTER_DOC),                 \
        NUM(name "_" u, tolerance_params_t, p[k].spread, sc, 0, hi, 0, u, doc)
static const field_t tolerance_fields[] = {
    TOL("disc_thickness", TOL_DISC_THICKNESS, UM, 100, "um", "each disc's thickness"),
    TOL("preload", TOL_PRELOAD, UM, 1000, "um", "stack preload z0"),
    TOL("port_area", TOL_PORT_AREA, 0.01, 50, "pct", "port area, % of nominal"),
    TOL("bleed_area", TOL_BLEED_AREA, 0.01, 50, "pct", "bleed area, % of nominal"),
    TOL("outer_radius", TOL_OUTER_RADIUS, UM, 1000, "um", "seat / outer disc radius a"),
    TOL("clamp_radius", TOL_CLAMP_RADIUS, UM, 1000, "um", "clamp radius b"),
    TOL("gas_pressure", TOL_GAS_PRESSURE, BAR, 50, "bar", "initial gas pressure"),
    OPT_ENUM("oil_temperature_dist", tolerance_params_t, p[TOL_OIL_TEMP].dist, scatter_dists,
             SCATTER_DOC),
    NUM("oil_temperature_K", tolerance_params_t, p[TOL_OIL_TEMP].spread, 1, 0, 100, F_OPTIONAL, "K",
        "oil temperature at the test (viscosity and gas pressure follow); absent = 0"),
};

#define G(path, member, fields, extra, doc)                                                        \
    {                                                                                              \
        path, offsetof(case_t, member), fields, LEN(fields), extra, doc, 0                         \
    }
const group_t case_schema_groups[] = {
    G("fluid", fluid, fluid_fields, NULL, "oil and emulsion (Table 1, MODEL.md §2)"),
    G("damper", damper, damper_fields, NULL, "chambers, gas, friction (Table 1, MODEL.md §3)"),
    G("restrictions", restriction, restriction_fields, NULL, "orifices (MODEL.md §4)"),
    G("valves.rebound", valve[DIR_REBOUND], valve_fields, "stack", "rebound valve"),
    G("valves.compression", valve[DIR_COMPRESSION], valve_fields, "stack", "compression valve"),
    G("disc", disc, disc_fields, NULL, "disc material (MODEL.md §5)"),
    G("fatigue", sn, fatigue_fields, "points", "s-N curve (MODEL.md §6)"),
    G("rig", rig, rig_fields, NULL, "servo-hydraulic test rig (Table 2, MODEL.md §7)"),
    G("top_mount", top_mount, top_mount_fields, NULL, "top mount reference curve (§7)"),
    G("excitation", excitation, excitation_fields, NULL, "random position command (§7)"),
    G("spectrum", spectrum, spectrum_fields, NULL, "Welch PSD (§8)"),
    G("solver", solver, solver_fields, NULL, "CVODE and look-up tables"),
    G("objectives", objectives, objective_fields, NULL, "eq. 11-14 options (§9)"),
    G("constraints", constraints, constraint_fields, NULL, "Table 3 acceptable values"),
    G("optimizer", optimizer, optimizer_fields, NULL, "NSGA-II settings"),
    G("preferences", preferences, preference_fields, NULL, "ranking (eq. 10, §6)"),
    {"tolerances", offsetof(case_t, tolerances), tolerance_fields, LEN(tolerance_fields), NULL,
     "manufacturing scatter for robust / sensitivity (0 = off; optional group)", 1},
    {"model_uncertainty", offsetof(case_t, model_uncertainty), case_schema_uncertainty_fields,
     CASE_SCHEMA_N_UNCERTAINTY, NULL,
     "model doubt: each uncertain parameter's low and high value (both 0: not varied; optional)",
     1},
    {"valve_dynamics", offsetof(case_t, valve_dynamics), case_schema_valve_dynamics_fields,
     CASE_SCHEMA_N_VALVE_DYNAMICS, NULL, "valve lift dynamics (model.md §4.1; optional)", 1},
};

const int case_schema_ngroups = LEN(case_schema_groups);

/* The scalar top-level keys: edited like a group's fields (case_io_field_*, --set),
 * read and written by their own code (case_check.c, case_write.c) with their rules. */
static const field_t root_fields[] = {
    STR("reference_design", case_t, reference_design,
        "the case's design: the default --design, the one the TUI compares with (in 'designs')"),
};
const group_t case_schema_root = {"", 0, root_fields, LEN(root_fields), NULL, "top-level keys", 0};

const char *const case_schema_root_keys[] = {
    "fluid",        "damper",     "restrictions",      "valves",         "disc",        "fatigue",
    "rig",          "top_mount",  "excitation",        "spectrum",       "solver",      "bands",
    "design_space", "designs",    "reference_design",  "objectives",     "constraints", "optimizer",
    "preferences",  "tolerances", "model_uncertainty", "valve_dynamics", NULL};

const char *const case_schema_var_keys[CASE_NVARS] = {
    "compression_thickness_mm", "compression_discs",
    "rebound_thickness_mm",     "rebound_discs",
    "top_mount_force_factor",   "top_mount_displacement_factor"};

/* --------------------------------------------------------- value printing */

void case_schema_range_text(const field_t *f, char *buf, size_t n)
{
    /* a field that takes inf says so: "allowed [0.1, 20]" hid it (found by review) */
    snprintf(buf, n, "%c%g, %g%c%s%s%s", (f->flags & F_LO_OPEN) ? '(' : '[', f->lo, f->hi,
             (f->flags & F_HI_OPEN) ? ')' : ']', strcmp(f->unit, "-") ? " " : "",
             strcmp(f->unit, "-") ? f->unit : "", f->type == FT_NUM_OR_INF ? " or inf" : "");
}

int case_schema_in_range(const field_t *f, double v)
{
    int lo_ok = (f->flags & F_LO_OPEN) ? v > f->lo : v >= f->lo;
    int hi_ok = (f->flags & F_HI_OPEN) ? v < f->hi : v <= f->hi;
    /* a subnormal (in the file's unit or in SI) loses its digits in the
     * arithmetic downstream: it becomes 0 or divides to inf */
    double si = v * f->scale;
    int normal = v == 0 || (fabs(v) >= DBL_MIN && fabs(si) >= DBL_MIN);
    return isfinite(v) && isfinite(si) && lo_ok && hi_ok && normal;
}

/* Does the decimal text read back to si (and, with a field, inside its range)? */
static int reads_back(const char *text, double si, double scale, const field_t *f)
{
    double v = strtod(text, NULL);
    return v * scale == si && (!f || case_schema_in_range(f, v));
}

/* The shortest "%.*g" of a file-unit value near si / scale that reads back.
 * The quotient may be an ulp or two away from the value that was typed (1000
 * um -> 1e-3 m -> 1000.0000000000001), so its neighbours compete too. */
static void fmt_shortest(char *buf, size_t n, double si, double scale, const field_t *f)
{
    enum { ULPS = 8 };
    double y = si / scale, cand[2 * ULPS + 1];
    cand[0] = y;
    double up = y, dn = y;
    for (int i = 0; i < ULPS; i++) {
        up = nextafter(up, INFINITY);
        dn = nextafter(dn, -INFINITY);
        cand[1 + 2 * i] = up;
        cand[2 + 2 * i] = dn;
    }
    char lo[32], hi[32];
    for (int prec = 1; prec <= 17; prec++) {
        /* "%.*g" rounds exactly, so monotonically: dn and up alike, all alike */
        snprintf(lo, sizeof lo, "%.*g", prec, dn);
        snprintf(hi, sizeof hi, "%.*g", prec, up);
        for (int k = 0; k < (strcmp(lo, hi) ? 2 * ULPS + 1 : 1); k++) {
            snprintf(buf, n, "%.*g", prec, cand[k]);
            if (reads_back(buf, si, scale, f))
                return;
        }
    }
    /* none reads back (si has no file-unit double): the nearest one */
    snprintf(buf, n, "%.17g", y);
}

static void fmt_num(char *buf, size_t n, double si, double scale, const field_t *f)
{
    fmt_shortest(buf, n, si, scale, f);
    double y = strtod(buf, NULL);
    /* a plain decimal reads better than 8.7e+02 when it is as exact */
    if (strpbrk(buf, "eE") && fabs(y) >= 1e-3 && fabs(y) < 1e9) {
        char alt[64];
        for (int d = 0; d <= 12; d++) {
            snprintf(alt, sizeof alt, "%.*f", d, y);
            if (strtod(alt, NULL) == y) {
                if (strlen(alt) < n)
                    strcpy(buf, alt);
                break;
            }
        }
    }
    /* libconfig needs a '.' or an exponent to read a float */
    if (!strpbrk(buf, ".eE") && strlen(buf) + 3 < n)
        strcat(buf, ".0");
}

void case_schema_fmt_num(char *buf, size_t n, double si, double scale)
{
    fmt_num(buf, n, si, scale, NULL);
}

void case_schema_fmt_field(char *buf, size_t n, double si, const field_t *f)
{
    fmt_num(buf, n, si, f->scale, f);
}

void case_schema_put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* One value: in libconfig syntax (human = 0), or for people (human = 1: yes/no,
 * inf, strings unescaped, array items comma-separated); never a unit. */
void case_schema_put_value(FILE *f, const field_t *fd, const char *base, int human)
{
    const void *src = base + fd->off;
    char num[64];
    switch (fd->type) {
    case FT_DOUBLE:
        case_schema_fmt_field(num, sizeof num, *(const double *)src, fd);
        fputs(num, f);
        break;
    case FT_NUM_OR_INF:
        if (isinf(*(const double *)src))
            fputs(human ? "inf" : "\"inf\"", f);
        else {
            case_schema_fmt_field(num, sizeof num, *(const double *)src, fd);
            fputs(num, f);
        }
        break;
    case FT_INT:
        fprintf(f, "%d", *(const int *)src);
        break;
    case FT_BOOL:
        fputs(*(const bool *)src ? (human ? "yes" : "true") : (human ? "no" : "false"), f);
        break;
    case FT_STRING:
        if (human)
            fprintf(f, "\"%s\"", (const char *)src);
        else
            case_schema_put_string(f, (const char *)src);
        break;
    case FT_ENUM:
        if (human)
            fputs(fd->names[*(const int *)src], f);
        else
            case_schema_put_string(f, fd->names[*(const int *)src]);
        break;
    case FT_DARRAY: {
        int cnt = *(const int *)(base + fd->count_off);
        if (!human)
            fputc('[', f);
        for (int i = 0; i < cnt; i++) {
            case_schema_fmt_field(num, sizeof num, ((const double *)src)[i], fd);
            fprintf(f, "%s%s", i ? ", " : "", num);
        }
        if (!human)
            fputc(']', f);
        break;
    }
    }
}

const char *case_schema_unit_of(const field_t *fd)
{
    return strcmp(fd->unit, "-") ? fd->unit : "";
}

int case_schema_int_in_range(const field_t *f, long long v)
{
    return v >= f->lo && v <= f->hi;
}

void case_schema_int_range_text(const field_t *f, char *buf, size_t n)
{
    snprintf(buf, n, "%.0f..%.0f", f->lo, f->hi);
}
