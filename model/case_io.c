#include "case_io.h"

#include <errno.h>
#include <libconfig.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "default_case.h" /* generated: shockopt_default_case[] */

/* ------------------------------------------------------------------ schema */

enum { FT_DOUBLE, FT_INT, FT_BOOL, FT_STRING, FT_ENUM, FT_DARRAY, FT_NUM_OR_INF };
enum { F_LO_OPEN = 1, F_HI_OPEN = 2 };

typedef struct {
    const char *key;
    int type;
    size_t off;    /* offset inside the group's struct */
    double scale;  /* file unit -> SI */
    double lo, hi; /* allowed range in file units */
    int flags;
    const char *unit;         /* shown in messages */
    const char *const *names; /* FT_ENUM */
    size_t len;               /* FT_STRING buffer size, FT_DARRAY capacity */
    size_t count_off;         /* FT_DARRAY: offset of its int count */
    const char *doc;
} field_t;

typedef struct {
    const char *path; /* libconfig path, e.g. "valves.rebound" */
    size_t base;      /* offset of the group's struct inside case_t */
    const field_t *f;
    int n;
    const char *extra; /* a key handled by special code, or NULL */
    const char *doc;
} group_t;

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
#define ENUM(k, st, m, names, doc)                                                                 \
    {                                                                                              \
        k, FT_ENUM, offsetof(st, m), 1, 0, 0, 0, "", names, 0, 0, doc                              \
    }
#define ARR(k, st, m, cnt, sc, lo, hi, fl, u, doc)                                                 \
    {                                                                                              \
        k, FT_DARRAY, offsetof(st, m), sc, lo, hi, fl, u, NULL,                                    \
            sizeof(((st *)0)->m) / sizeof(double), offsetof(st, cnt), doc                          \
    }
#define LEN(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const double BAR = 1e5, MM = 1e-3, MM2 = 1e-6, MPA = 1e6;

static const field_t fluid_fields[] = {
    NUM("bulk_modulus_Pa", fluid_params_t, bulk_modulus, 1, 1e7, 1e11, 0, "Pa",
        "oil bulk modulus K"),
    NUM("gas_oil_mass_ratio", fluid_params_t, gas_mass_ratio, 1, 0, 1e-2, 0, "-",
        "dissolved/entrained gas mass fraction zeta"),
    NUM("gas_constant_J_per_kgK", fluid_params_t, gas_constant, 1, 1, 1e5, F_LO_OPEN, "J/(kg K)",
        "specific gas constant R_s (N2: 296.8)"),
    NUM("temperature_K", fluid_params_t, temperature, 1, 200, 500, 0, "K", "oil temperature T"),
    NUM("density_kg_per_m3", fluid_params_t, density, 1, 500, 2000, 0, "kg/m^3",
        "oil density rho0 at the reference pressure"),
    NUM("reference_pressure_bar", fluid_params_t, ref_pressure, BAR, 0, 1000, 0, "bar",
        "reference pressure p0 of the density law"),
    NUM("kinematic_viscosity_cSt", fluid_params_t, kinematic_viscosity, 1e-6, 0.1, 10000, 0, "cSt",
        "kinematic viscosity nu"),
};

static const field_t damper_fields[] = {
    NUM("rod_area_m2", damper_params_t, rod_area, 1, 0, 1e-2, F_LO_OPEN, "m^2", "A_rod"),
    NUM("piston_area_m2", damper_params_t, piston_area, 1, 0, 1e-1, F_LO_OPEN, "m^2",
        "A_com (A_reb = A_com - A_rod)"),
    NUM("rebound_volume_m3", damper_params_t, rebound_volume, 1, 0, 1e-1, F_LO_OPEN, "m^3", "V_r0"),
    NUM("compression_volume_m3", damper_params_t, compression_volume, 1, 0, 1e-1, F_LO_OPEN, "m^3",
        "V_c0"),
    NUM("moving_mass_kg", damper_params_t, moving_mass, 1, 0, 1000, F_LO_OPEN, "kg",
        "m1: top mount + piston-rod assembly"),
    NUM("gas_volume_m3", damper_params_t, gas_volume, 1, 0, 1e-1, F_LO_OPEN, "m^3", "V_g0"),
    NUM("gas_pressure_bar", damper_params_t, gas_pressure, BAR, 1.5, 500, 0, "bar",
        "initial gas pressure p_g0, absolute"),
    NUM("polytropic_index", damper_params_t, polytropic_index, 1, 1, 1.67, 0, "-",
        "gas polytropic index n (1 = isothermal)"),
    NUM("atmospheric_pressure_bar", damper_params_t, atmospheric_pressure, BAR, 0.5, 1.2, 0, "bar",
        "ambient pressure"),
    NUM("coulomb_friction_N", damper_params_t, coulomb_friction, 1, 0, 1000, 0, "N",
        "seal friction F_c"),
    NUM("friction_smoothing_velocity_m_per_s", damper_params_t, friction_smoothing_velocity, 1, 0,
        1, F_LO_OPEN, "m/s", "v_s of F_c tanh(v/v_s)"),
    NUM("viscous_friction_Ns_per_m", damper_params_t, viscous_friction, 1, 0, 1e4, 0, "N s/m",
        "c_f"),
    BOOL("gas_force_compensation", damper_params_t, gas_force_compensation,
         "subtract the static gas force from damping forces (dyno practice)"),
};

static const field_t restriction_fields[] = {
    NUM("discharge_coefficient", restriction_params_t, discharge_coefficient, 1, 0, 1, F_LO_OPEN,
        "-", "C_d of every orifice"),
    NUM("critical_reynolds", restriction_params_t, critical_reynolds, 1, 1, 1000, 0, "-",
        "Re_cr of the laminar-turbulent transition (10-150 typical)"),
    NUM("check_open_pressure_bar", restriction_params_t, check_open_pressure, BAR, 0, 50, 0, "bar",
        "check valve starts to open"),
    NUM("check_full_pressure_bar", restriction_params_t, check_full_pressure, BAR, 0, 50, F_LO_OPEN,
        "bar", "check valve fully open"),
    NUM("seal_diameter_mm", restriction_params_t, seal_diameter, MM, 0, 500, F_LO_OPEN, "mm",
        "piston seal diameter"),
    NUM("seal_clearance_um", restriction_params_t, seal_clearance, 1e-6, 0, 1000, 0, "um",
        "radial clearance of the piston seal"),
    NUM("seal_length_mm", restriction_params_t, seal_length, MM, 0, 100, F_LO_OPEN, "mm",
        "seal land length"),
};

static const field_t valve_fields[] = {
    NUM("outer_radius_mm", valve_geometry_t, outer_radius, MM, 0, 100, F_LO_OPEN, "mm",
        "a: seat / outer disc radius (fitted)"),
    NUM("clamp_radius_mm", valve_geometry_t, clamp_radius, MM, 0, 100, F_LO_OPEN, "mm",
        "b: clamp radius"),
    NUM("load_radius_mm", valve_geometry_t, load_radius, MM, 0, 100, F_LO_OPEN, "mm",
        "r0: pressure acts on r0..a"),
    NUM("preload_mm", valve_geometry_t, preload, MM, 0, 5, 0, "mm", "z0: stack preload"),
    NUM("bleed_area_mm2", valve_geometry_t, bleed_area, MM2, 0, 1000, 0, "mm^2",
        "A_b: bleed orifice area"),
    NUM("port_area_mm2", valve_geometry_t, port_area, MM2, 0, 10000, F_LO_OPEN, "mm^2",
        "A_p: port + check valve area"),
};

static const field_t disc_fields[] = {
    NUM("youngs_modulus_GPa", disc_material_t, youngs_modulus, 1e9, 1, 1000, 0, "GPa", "E"),
    NUM("poisson_ratio", disc_material_t, poisson_ratio, 1, 0, 0.5, F_LO_OPEN | F_HI_OPEN, "-",
        "nu"),
    NUM("stress_factor", disc_material_t, stress_factor, 1, 0, 10, F_LO_OPEN, "-",
        "c_sigma: plate-theory correction (fitted)"),
    NUM("allowable_stress_MPa", disc_material_t, allowable_stress, MPA, 0, 10000, F_LO_OPEN, "MPa",
        "allowable stress (Table 3, D6)"),
};

static const field_t fatigue_fields[] = {
    NUM("endurance_stress_MPa", sn_curve_t, endurance_stress, MPA, 0, 10000, F_LO_OPEN, "MPa",
        "sigma_D"),
    NUM("endurance_cycles", sn_curve_t, endurance_cycles, 1, 1, 1e15, 0, "cycles", "N_D"),
    NUM("exponent", sn_curve_t, exponent, 1, 1, 100, 0, "-", "k of N = N_D (sigma_D/sigma)^k"),
};

static const field_t rig_fields[] = {
    NUM("p_gain_per_mm", rig_params_t, p_gain, 1e3, 0, 100, 0, "1/mm",
        "P: spool fraction per mm of position error"),
    NUM("i_gain_per_mm_s", rig_params_t, i_gain, 1e3, 0, 1000, 0, "1/(mm s)", "I"),
    NUM("d_gain_s_per_mm", rig_params_t, d_gain, 1e3, 0, 10, 0, "s/mm", "D"),
    NUM("ff_gain_s_per_mm", rig_params_t, ff_gain, 1e3, 0, 10, 0, "s/mm",
        "FF: on the command velocity"),
    NUM("dp_feedback_per_Pa", rig_params_t, dp_feedback, 1, 0, 1e-6, 0, "1/Pa",
        "K_dp: delta-p stabilization (D9)"),
    NUM("output_scale", rig_params_t, output_scale, 1, 0, 100, F_LO_OPEN, "-",
        "controller output multiplier"),
    NUM("bulk_modulus_Pa", rig_params_t, bulk_modulus, 1, 1e7, 1e11, 0, "Pa",
        "actuator oil bulk modulus"),
    NUM("rod_diameter_mm", rig_params_t, rod_diameter, MM, 0, 1000, F_LO_OPEN, "mm",
        "actuator rod diameter"),
    NUM("chamber_volume_m3", rig_params_t, chamber_volume, 1, 0, 1, F_LO_OPEN, "m^3",
        "V_A0 = V_B0"),
    NUM("piston_area_mm2", rig_params_t, piston_area, MM2, 0, 1e6, F_LO_OPEN, "mm^2",
        "A, each side"),
    NUM("piston_mass_kg", rig_params_t, piston_mass, 1, 0, 1e4, F_LO_OPEN, "kg", "m_a"),
    NUM("piston_friction_Ns_per_m", rig_params_t, piston_friction, 1, 0, 1e6, 0, "N s/m", "c_a"),
    NUM("leak_coefficient_m3_per_sPa", rig_params_t, leak_coefficient, 1, 0, 1e-8, 0, "m^3/(s Pa)",
        "C_L cross-piston leakage"),
    NUM("valve_flow_gain_m3_per_s_sqrtPa", rig_params_t, valve_flow_gain, 1, 0, 1e-3, F_LO_OPEN,
        "m^3/(s sqrt(Pa))", "K_v of the servo valve"),
    NUM("supply_pressure_bar", rig_params_t, supply_pressure, BAR, 1, 1000, 0, "bar", "p_s"),
    NUM("tank_pressure_bar", rig_params_t, tank_pressure, BAR, 0, 100, 0, "bar", "p_T"),
    NUM("valve_frequency_Hz", rig_params_t, valve_frequency, 1, 1, 10000, 0, "Hz",
        "spool natural frequency"),
    NUM("valve_damping", rig_params_t, valve_damping, 1, 0, 10, F_LO_OPEN, "-",
        "spool damping ratio"),
};

static const field_t top_mount_fields[] = {
    NUM("stiffness_N_per_mm", top_mount_params_t, stiffness, 1e3, 0, 1e6, F_LO_OPEN, "N/mm",
        "k0 of the reference curve"),
    NUM("nonlinear_travel_mm", top_mount_params_t, nonlinear_travel, MM, 0, 100, F_LO_OPEN, "mm",
        "delta0: F = k0 d (1 + (d/delta0)^2)"),
    NUM("damping_Ns_per_m", top_mount_params_t, damping, 1, 0, 1e6, 0, "N s/m", "c_tm"),
};

static const field_t excitation_fields[] = {
    INT("seed", excitation_params_t, seed, 0, 2147483647, "random command seed"),
    NUM("sigma_mm", excitation_params_t, sigma, MM, 0, 100, F_LO_OPEN, "mm",
        "command standard deviation (D10: 10 mm p-p = 6 sigma)"),
    NUM("cutoff_Hz", excitation_params_t, cutoff, 1, 0, 1000, F_LO_OPEN, "Hz",
        "Butterworth low-pass corner"),
    INT("filter_order", excitation_params_t, filter_order, 2, 8, "Butterworth order (even)"),
    NUM("sample_rate_Hz", excitation_params_t, sample_rate, 1, 256, 65536, 0, "Hz",
        "output sample rate"),
    NUM("preroll_s", excitation_params_t, preroll, 1, 0, 100, 0, "s", "filter pre-roll"),
    NUM("fade_in_s", excitation_params_t, fade_in, 1, 0, 100, 0, "s", "raised-cosine fade-in"),
    NUM("transient_s", excitation_params_t, transient, 1, 0, 100, 0, "s",
        "dropped before the record"),
    NUM("record_s", excitation_params_t, record, 1, 0, 3600, F_LO_OPEN, "s",
        "analysed record length"),
};

static const char *const spectrum_outputs[] = {"rod", "actuator", NULL};
static const field_t spectrum_fields[] = {
    INT("segment_samples", spectrum_params_t, segment, 64, 1 << 20, "Welch segment length"),
    NUM("overlap", spectrum_params_t, overlap, 1, 0, 0.9, 0, "-", "Welch overlap fraction"),
    NUM("band_halfwidth_Hz", spectrum_params_t, band_halfwidth, 1, 0, 100, F_LO_OPEN, "Hz",
        "A_f averages bins within +- this of f"),
    ENUM("output", spectrum_params_t, output, spectrum_outputs,
         "acceleration analysed: rod | actuator"),
};

static const field_t solver_fields[] = {
    NUM("rtol", solver_params_t, rtol, 1, 1e-12, 1e-1, 0, "-", "CVODE relative tolerance"),
    NUM("atol_pressure_Pa", solver_params_t, atol_pressure, 1, 0, 1e5, F_LO_OPEN, "Pa",
        "absolute tolerance of pressures"),
    NUM("atol_position_m", solver_params_t, atol_position, 1, 0, 1, F_LO_OPEN, "m",
        "absolute tolerance of positions"),
    NUM("atol_velocity_m_per_s", solver_params_t, atol_velocity, 1, 0, 10, F_LO_OPEN, "m/s",
        "absolute tolerance of velocities"),
    INT("max_steps", solver_params_t, max_steps, 1, 100000000, "CVODE step limit per output"),
    NUM("max_step_s", solver_params_t, max_step, 1, 0, 10, 0, "s", "largest step (0 = none)"),
    INT("lut_points", solver_params_t, lut_points, 16, 100000, "valve look-up table size"),
};

static const char *const df_modes[] = {"signed_mean", "mean_abs", NULL};
static const char *const combines[] = {"mean", "max", NULL};
static const char *const psd_norms[] = {"span", "points", NULL};
static const char *const psd_targets[] = {"baseline", "file", NULL};
static const field_t objective_fields[] = {
    ENUM("df_mode", objective_params_t, df_mode, df_modes,
         "eq. 11: signed_mean (D3 default) | mean_abs"),
    NUM("df_alpha", objective_params_t, df_alpha, 1, 0, 10, F_LO_OPEN, "-", "alpha of eq. 11"),
    ENUM("df_combine", objective_params_t, df_combine, combines,
         "rebound + compression: mean | max"),
    NUM("psd_low_Hz", objective_params_t, psd_f_lo, 1, 0, 10000, F_LO_OPEN, "Hz", "a of eq. 13"),
    NUM("psd_high_Hz", objective_params_t, psd_f_hi, 1, 0, 10000, F_LO_OPEN, "Hz", "b of eq. 13"),
    NUM("psd_step_Hz", objective_params_t, psd_f_step, 1, 0, 1000, F_LO_OPEN, "Hz",
        "frequency step of eq. 13"),
    NUM("psd_tol_dB", objective_params_t, psd_tol, 1, 0, 100, F_LO_OPEN, "dB", "tol_PSD"),
    NUM("psd_alpha", objective_params_t, psd_alpha, 1, 0, 10, F_LO_OPEN, "-", "alpha of eq. 13"),
    ENUM("psd_norm", objective_params_t, psd_norm, psd_norms,
         "divide by span (b - a, as printed) | points (D4)"),
    ENUM("psd_target", objective_params_t, psd_target, psd_targets,
         "baseline design's spectrum + offset | file"),
    STR("psd_target_file", objective_params_t, psd_target_file,
        "target spectrum CSV (Hz, dB) when psd_target = \"file\""),
    NUM("psd_target_offset_dB", objective_params_t, psd_target_offset, 1, -100, 100, 0, "dB",
        "added to the baseline spectrum (Table 3: -3 dB)"),
    STR("baseline", objective_params_t, baseline, "design whose spectrum is the PSD target"),
    ARR("stress_velocities_m_per_s", objective_params_t, stress_velocity, n_stress_v, 1, 0, 20,
        F_LO_OPEN, "m/s", "velocities of eq. 14"),
    NUM("stress_tol_MPa", objective_params_t, stress_tol, MPA, 0, 10000, F_LO_OPEN, "MPa",
        "tol_STRESS"),
    NUM("stress_ref_MPa", objective_params_t, stress_ref, MPA, 0, 10000, 0, "MPa", "sigma_ref"),
    NUM("stress_alpha", objective_params_t, stress_alpha, 1, 0, 10, F_LO_OPEN, "-",
        "alpha of eq. 14 (D5: 1; 2 as printed)"),
    ENUM("stress_combine", objective_params_t, stress_combine, combines,
         "rebound + compression valves: max (critical) | mean"),
};

static const field_t constraint_fields[] = {
    BOOL("force_in_band", constraint_params_t, force_in_band, "every band force inside [min, max]"),
    NUM("max_stress_MPa", constraint_params_t, max_stress, MPA, 0, 10000, F_LO_OPEN, "MPa",
        "critical disc stress limit"),
    NUM("max_psd_error", constraint_params_t, max_psd_error, 1, 0, 1e6, 0, "-",
        "eps_PSD limit (0 = off)"),
};

static const field_t optimizer_fields[] = {
    INT("population", optimizer_params_t, population, 4, 5000, "population size"),
    INT("generations", optimizer_params_t, generations, 1, 1000000, "generation limit"),
    INT("seed", optimizer_params_t, seed, 0, 2147483647, "random seed"),
    INT("threads", optimizer_params_t, threads, 0, 1024, "worker threads (0 = all cores)"),
    NUM("pareto_fraction", optimizer_params_t, pareto_fraction, 1, 0, 1, F_LO_OPEN, "-",
        "share of the population kept on the first front (gamultiobj)"),
    NUM("crossover_fraction", optimizer_params_t, crossover_fraction, 1, 0, 1, 0, "-",
        "offspring made by crossover"),
    NUM("mutation_rate", optimizer_params_t, mutation_rate, 1, 0, 1, 0, "-",
        "per-variable mutation probability (0 = 1/n)"),
    INT("max_evaluations", optimizer_params_t, max_evaluations, 0, 2147483647,
        "unique evaluation limit (0 = none)"),
    NUM("max_time_s", optimizer_params_t, max_time, 1, 0, 1e7, 0, "s", "time limit (0 = none)"),
    INT("stall_generations", optimizer_params_t, stall_generations, 1, 1000000,
        "hypervolume stall window"),
    NUM("hv_tolerance", optimizer_params_t, hv_tolerance, 1, 0, 1, 0, "-",
        "relative hypervolume change counted as a stall"),
    BOOL("seed_weighted_sum", optimizer_params_t, seed_weighted_sum,
         "seed the population with weighted-sum optima"),
};

static const field_t preference_fields[] = {
    {"minkowski_c", FT_NUM_OR_INF, offsetof(preference_params_t, minkowski_c), 1, 0, 1000,
     F_LO_OPEN, "-", NULL, 0, 0, "c of eq. 10: 1, 2, ... or \"inf\" (Chebyshev)"},
    STR("reference", preference_params_t, reference,
        "reference point of eq. 10: \"utopia\" or a design name"),
    BOOL("normalize", preference_params_t, normalize, "normalize objectives by ideal-nadir"),
    NUM("weight_total_discs", preference_params_t, weight_total_discs, 1, 0, 1000, 0, "-",
        "preference for fewer discs (cost)"),
    NUM("weight_distinct_thickness", preference_params_t, weight_distinct_thickness, 1, 0, 1000, 0,
        "-", "preference for one disc thickness (standardization)"),
    NUM("weight_fatigue_life", preference_params_t, weight_fatigue_life, 1, 0, 1000, 0, "-",
        "preference for fatigue life"),
};

#define G(path, member, fields, extra, doc)                                                        \
    {                                                                                              \
        path, offsetof(case_t, member), fields, LEN(fields), extra, doc                            \
    }
static const group_t groups[] = {
    G("fluid", fluid, fluid_fields, NULL, "oil and emulsion (Table 1, MODEL.md §2)"),
    G("damper", damper, damper_fields, NULL, "chambers, gas, friction (Table 1, MODEL.md §3)"),
    G("restrictions", restriction, restriction_fields, NULL, "orifices (MODEL.md §4)"),
    G("valves.rebound", valve[DIR_REBOUND], valve_fields, NULL, "rebound valve"),
    G("valves.compression", valve[DIR_COMPRESSION], valve_fields, NULL, "compression valve"),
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
};

static const char *const root_keys[] = {
    "fluid",      "damper",      "restrictions", "valves",      "disc",
    "fatigue",    "rig",         "top_mount",    "excitation",  "spectrum",
    "solver",     "bands",       "design_space", "designs",     "reference_design",
    "objectives", "constraints", "optimizer",    "preferences", NULL};

static const char *const var_keys[CASE_NVARS] = {
    "compression_thickness_mm", "compression_discs",
    "rebound_thickness_mm",     "rebound_discs",
    "top_mount_force_factor",   "top_mount_displacement_factor"};

static const char *const band_keys[] = {"velocity_m_per_s", "min_N", "nominal_N", "max_N",
                                        "tolerance_pct",    NULL};
static const char *const design_keys[] = {"name", "levels", "note", NULL};
static const char *const sn_point_keys[] = {"stress_MPa", "cycles", NULL};

/* ------------------------------------------------------------ load context */

typedef struct {
    const char *file; /* name used in messages */
    err_t *e;
} ctx_t;

static const char *src_file(const ctx_t *x, const config_setting_t *s)
{
    const char *f = s ? config_setting_source_file(s) : NULL;
    return f ? f : x->file;
}

static int line_of(const config_setting_t *s)
{
    int l = s ? config_setting_source_line(s) : 0;
    return l > 0 ? l : 1;
}

/* Full dotted path of a setting, e.g. "bands.rebound.[2].min_N". */
static void path_of(const config_setting_t *s, char *buf, size_t n)
{
    const config_setting_t *chain[32];
    int k = 0;
    for (const config_setting_t *p = s; p && !config_setting_is_root(p) && k < 32;
         p = config_setting_parent(p))
        chain[k++] = p;
    buf[0] = '\0';
    size_t len = 0;
    for (int i = k - 1; i >= 0; i--) {
        const char *nm = config_setting_name(chain[i]);
        char piece[96];
        if (nm)
            snprintf(piece, sizeof piece, "%s%s", len ? "." : "", nm);
        else
            snprintf(piece, sizeof piece, "[%d]", config_setting_index(chain[i]));
        len += (size_t)snprintf(buf + len, len < n ? n - len : 0, "%s", piece);
    }
}

static int fail(const ctx_t *x, const config_setting_t *s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fail(const ctx_t *x, const config_setting_t *s, const char *fmt, ...)
{
    char msg[768], path[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    path_of(s, path, sizeof path);
    return err_set(x->e, SO_ERR_INPUT, "%s:%d: %s: %s", src_file(x, s), line_of(s),
                   path[0] ? path : "(top level)", msg);
}

static int edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int d[64][64];
    for (int i = 0; i <= la; i++)
        d[i][0] = i;
    for (int j = 0; j <= lb; j++)
        d[0][j] = j;
    for (int i = 1; i <= la; i++)
        for (int j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
            d[i][j] = c < del ? (c < ins ? c : ins) : (del < ins ? del : ins);
        }
    return d[la][lb];
}

/* Reject members of group s whose names are not in keys[] (or extra). */
static int check_unknown(const ctx_t *x, const config_setting_t *s, const char *const *keys,
                         int nkeys, const char *extra)
{
    int n = config_setting_length(s);
    for (int i = 0; i < n; i++) {
        const config_setting_t *m = config_setting_get_elem(s, (unsigned)i);
        const char *nm = config_setting_name(m);
        if (!nm)
            continue;
        int known = extra && !strcmp(nm, extra);
        const char *best = NULL;
        int bestd = 4;
        for (int k = 0; !known && (nkeys < 0 ? keys[k] != NULL : k < nkeys); k++) {
            if (!strcmp(nm, keys[k]))
                known = 1;
            int dd = edit_distance(nm, keys[k]);
            if (dd < bestd) {
                bestd = dd;
                best = keys[k];
            }
        }
        if (!known) {
            if (best)
                return fail(x, m, "unknown key (did you mean '%s'?)", best);
            return fail(x, m, "unknown key");
        }
    }
    return SO_OK;
}

static const char *type_name(int t)
{
    switch (t) {
    case CONFIG_TYPE_GROUP:
        return "a group { }";
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        return "an integer";
    case CONFIG_TYPE_FLOAT:
        return "a number";
    case CONFIG_TYPE_STRING:
        return "a string";
    case CONFIG_TYPE_BOOL:
        return "true/false";
    case CONFIG_TYPE_ARRAY:
        return "an array [ ]";
    case CONFIG_TYPE_LIST:
        return "a list ( )";
    default:
        return "unknown";
    }
}

static int is_number(const config_setting_t *s)
{
    int t = config_setting_type(s);
    return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 || t == CONFIG_TYPE_FLOAT;
}

static double num_value(const config_setting_t *s)
{
    int t = config_setting_type(s);
    if (t == CONFIG_TYPE_FLOAT)
        return config_setting_get_float(s);
    return (double)config_setting_get_int64(s);
}

static void range_text(const field_t *f, char *buf, size_t n)
{
    snprintf(buf, n, "%c%g, %g%c%s%s", (f->flags & F_LO_OPEN) ? '(' : '[', f->lo, f->hi,
             (f->flags & F_HI_OPEN) ? ')' : ']', strcmp(f->unit, "-") ? " " : "",
             strcmp(f->unit, "-") ? f->unit : "");
}

static int check_range(const ctx_t *x, const config_setting_t *s, const field_t *f, double v)
{
    int lo_ok = (f->flags & F_LO_OPEN) ? v > f->lo : v >= f->lo;
    int hi_ok = (f->flags & F_HI_OPEN) ? v < f->hi : v <= f->hi;
    if (!isfinite(v) || !lo_ok || !hi_ok) {
        char r[128];
        range_text(f, r, sizeof r);
        return fail(x, s, "value %g is out of range (allowed %s)", v, r);
    }
    return SO_OK;
}

static int require(const ctx_t *x, const config_setting_t *group, const char *key,
                   config_setting_t **out)
{
    *out = config_setting_get_member(group, key);
    if (!*out)
        return fail(x, group, "missing key '%s'", key);
    return SO_OK;
}

static int need_type(const ctx_t *x, const config_setting_t *s, int ok, const char *want)
{
    if (!ok)
        return fail(x, s, "expected %s, found %s", want, type_name(config_setting_type(s)));
    return SO_OK;
}

static int load_field(const ctx_t *x, const config_setting_t *g, const field_t *f, char *base)
{
    config_setting_t *s;
    int rc = require(x, g, f->key, &s);
    if (rc)
        return rc;
    void *dst = base + f->off;
    switch (f->type) {
    case FT_NUM_OR_INF:
        if (config_setting_type(s) == CONFIG_TYPE_STRING) {
            const char *t = config_setting_get_string(s);
            if (strcmp(t, "inf") != 0)
                return fail(x, s, "expected a number or \"inf\", found \"%s\"", t);
            *(double *)dst = INFINITY;
            return SO_OK;
        }
        /* otherwise a number like any other */
        __attribute__((fallthrough));
    case FT_DOUBLE: {
        if ((rc = need_type(x, s, is_number(s),
                            f->type == FT_NUM_OR_INF ? "a number or \"inf\"" : "a number")))
            return rc;
        double v = num_value(s);
        if ((rc = check_range(x, s, f, v)))
            return rc;
        *(double *)dst = v * f->scale;
        return SO_OK;
    }
    case FT_INT: {
        int t = config_setting_type(s);
        if ((rc = need_type(x, s, t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64, "an integer")))
            return rc;
        long long v = config_setting_get_int64(s);
        if (v < f->lo || v > f->hi)
            return fail(x, s, "value %lld is out of range (allowed %.0f..%.0f)", v, f->lo, f->hi);
        *(int *)dst = (int)v;
        return SO_OK;
    }
    case FT_BOOL:
        if ((rc = need_type(x, s, config_setting_type(s) == CONFIG_TYPE_BOOL, "true or false")))
            return rc;
        *(bool *)dst = config_setting_get_bool(s) != 0;
        return SO_OK;
    case FT_STRING: {
        if ((rc = need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING, "a string")))
            return rc;
        const char *t = config_setting_get_string(s);
        if (strlen(t) >= f->len)
            return fail(x, s, "string longer than %zu characters", f->len - 1);
        strcpy((char *)dst, t);
        return SO_OK;
    }
    case FT_ENUM: {
        if ((rc = need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING, "a string")))
            return rc;
        const char *t = config_setting_get_string(s);
        char allowed[256] = "";
        for (int k = 0; f->names[k]; k++) {
            if (!strcmp(t, f->names[k])) {
                *(int *)dst = k;
                return SO_OK;
            }
            size_t l = strlen(allowed);
            snprintf(allowed + l, sizeof allowed - l, "%s\"%s\"", k ? ", " : "", f->names[k]);
        }
        return fail(x, s, "\"%s\" is not allowed (allowed: %s)", t, allowed);
    }
    case FT_DARRAY: {
        int t = config_setting_type(s);
        if ((rc = need_type(x, s, t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST,
                            "an array [ ] of numbers")))
            return rc;
        int n = config_setting_length(s);
        if (n < 1 || (size_t)n > f->len)
            return fail(x, s, "needs 1..%zu values, found %d", f->len, n);
        double *arr = dst;
        for (int i = 0; i < n; i++) {
            const config_setting_t *el = config_setting_get_elem(s, (unsigned)i);
            if ((rc = need_type(x, el, is_number(el), "a number")))
                return rc;
            double v = num_value(el);
            if ((rc = check_range(x, el, f, v)))
                return rc;
            arr[i] = v * f->scale;
        }
        *(int *)(base + f->count_off) = n;
        return SO_OK;
    }
    }
    return fail(x, s, "internal: unknown field type");
}

static int load_group(const ctx_t *x, const config_t *cfg, const group_t *g, case_t *c)
{
    config_setting_t *s = config_lookup(cfg, g->path);
    if (!s) {
        /* name the enclosing group's line when it exists */
        char parent[64];
        snprintf(parent, sizeof parent, "%s", g->path);
        char *dot = strrchr(parent, '.');
        config_setting_t *p = NULL;
        if (dot) {
            *dot = '\0';
            p = config_lookup(cfg, parent);
        }
        if (p)
            return fail(x, p, "missing group '%s'", dot + 1);
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing group '%s' (%s)", x->file, g->path,
                       g->doc);
    }
    int rc = need_type(x, s, config_setting_is_group(s), "a group { }");
    if (rc)
        return rc;
    const char *keys[64];
    for (int i = 0; i < g->n; i++)
        keys[i] = g->f[i].key;
    if ((rc = check_unknown(x, s, keys, g->n, g->extra)))
        return rc;
    for (int i = 0; i < g->n; i++)
        if ((rc = load_field(x, s, &g->f[i], (char *)c + g->base)))
            return rc;
    return SO_OK;
}

static int get_num(const ctx_t *x, const config_setting_t *g, const char *key, double *v)
{
    config_setting_t *s;
    int rc = require(x, g, key, &s);
    if (rc)
        return rc;
    if ((rc = need_type(x, s, is_number(s), "a number")))
        return rc;
    *v = num_value(s);
    if (!isfinite(*v))
        return fail(x, s, "not a finite number");
    return SO_OK;
}

static int load_bands(const ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *b = config_lookup(cfg, "bands");
    if (!b)
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing group 'bands' (Tables 4 and 5)", x->file);
    int rc = need_type(x, b, config_setting_is_group(b), "a group { }");
    static const char *const dirs[] = {"rebound", "compression", NULL};
    if (rc || (rc = check_unknown(x, b, dirs, -1, NULL)))
        return rc;
    for (int k = 0; k < DIR_COUNT; k++) {
        config_setting_t *l;
        if ((rc = require(x, b, dirs[k], &l)))
            return rc;
        if ((rc = need_type(x, l, config_setting_is_list(l), "a list ( ) of band rows")))
            return rc;
        int n = config_setting_length(l);
        if (n < 1 || n > CASE_MAX_BAND_ROWS)
            return fail(x, l, "needs 1..%d rows, found %d", CASE_MAX_BAND_ROWS, n);
        band_t *band = &c->band[k];
        band->n = n;
        for (int i = 0; i < n; i++) {
            config_setting_t *r = config_setting_get_elem(l, (unsigned)i);
            if ((rc = need_type(x, r, config_setting_is_group(r),
                                "a row { velocity_m_per_s = ...; min_N = ...; ... }")))
                return rc;
            if ((rc = check_unknown(x, r, band_keys, -1, NULL)))
                return rc;
            band_row_t *row = &band->row[i];
            if ((rc = get_num(x, r, "velocity_m_per_s", &row->velocity)) ||
                (rc = get_num(x, r, "min_N", &row->fmin)) ||
                (rc = get_num(x, r, "nominal_N", &row->fnom)) ||
                (rc = get_num(x, r, "max_N", &row->fmax)) ||
                (rc = get_num(x, r, "tolerance_pct", &row->tol_pct)))
                return rc;
            if (!(row->velocity > 0 && row->velocity <= 20))
                return fail(x, config_setting_get_member(r, "velocity_m_per_s"),
                            "velocity %g m/s out of range (allowed (0, 20] m/s, a magnitude)",
                            row->velocity);
            if (i > 0 && !(row->velocity > band->row[i - 1].velocity))
                return fail(x, config_setting_get_member(r, "velocity_m_per_s"),
                            "velocities must increase: %g m/s after %g m/s", row->velocity,
                            band->row[i - 1].velocity);
            if (!(row->fmin > 0))
                return fail(x, config_setting_get_member(r, "min_N"),
                            "force %g N must be > 0 (forces are magnitudes in both "
                            "directions, D7)",
                            row->fmin);
            if (!(row->fmin < row->fmax))
                return fail(x, config_setting_get_member(r, "max_N"),
                            "band max %g N must be greater than min %g N", row->fmax, row->fmin);
            if (!(row->fnom >= row->fmin && row->fnom <= row->fmax))
                return fail(x, config_setting_get_member(r, "nominal_N"),
                            "nominal %g N outside [min, max] = [%g, %g] N", row->fnom, row->fmin,
                            row->fmax);
            if (!(row->tol_pct >= 0 && row->tol_pct <= 100))
                return fail(x, config_setting_get_member(r, "tolerance_pct"),
                            "value %g out of range (allowed [0, 100] %%)", row->tol_pct);
        }
    }
    return SO_OK;
}

static int load_design_space(const ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *g = config_lookup(cfg, "design_space");
    if (!g)
        return err_set(x->e, SO_ERR_INPUT,
                       "%s:1: missing group 'design_space' (levels of x1..x6, eq. 15)", x->file);
    int rc = need_type(x, g, config_setting_is_group(g), "a group { }");
    if (rc || (rc = check_unknown(x, g, var_keys, CASE_NVARS, NULL)))
        return rc;
    for (int v = 0; v < CASE_NVARS; v++) {
        config_setting_t *a;
        if ((rc = require(x, g, var_keys[v], &a)))
            return rc;
        int t = config_setting_type(a);
        if ((rc = need_type(x, a, t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST,
                            "an array [ ] of levels")))
            return rc;
        int n = config_setting_length(a);
        if (n < 1 || n > CASE_MAX_LEVELS)
            return fail(x, a,
                        "needs 1..%d levels, found %d (an empty level list leaves "
                        "nothing to choose)",
                        CASE_MAX_LEVELS, n);
        int is_count = v == VAR_NC || v == VAR_NR;
        int is_thick = v == VAR_HC || v == VAR_HR;
        c->levels[v].n = n;
        for (int i = 0; i < n; i++) {
            config_setting_t *el = config_setting_get_elem(a, (unsigned)i);
            int et = config_setting_type(el);
            if (is_count) {
                if ((rc = need_type(x, el, et == CONFIG_TYPE_INT || et == CONFIG_TYPE_INT64,
                                    "an integer disc count")))
                    return rc;
                long long k = config_setting_get_int64(el);
                if (k < 1 || k > 64)
                    return fail(x, el, "disc count %lld out of range (allowed 1..64)", k);
                c->levels[v].value[i] = (double)k;
            } else {
                if ((rc = need_type(x, el, is_number(el), "a number")))
                    return rc;
                double val = num_value(el);
                double hi = is_thick ? 2.0 : 100.0;
                if (!(val > 0 && val <= hi))
                    return fail(x, el, "level %g out of range (allowed (0, %g] %s)", val, hi,
                                is_thick ? "mm" : "");
                c->levels[v].value[i] = is_thick ? val * MM : val;
            }
        }
    }
    return SO_OK;
}

static int load_designs(const ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *l = config_lookup(cfg, "designs");
    if (!l)
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing list 'designs'", x->file);
    int rc = need_type(x, l, config_setting_is_list(l), "a list ( ) of designs");
    if (rc)
        return rc;
    int n = config_setting_length(l);
    if (n < 1 || n > CASE_MAX_DESIGNS)
        return fail(x, l, "needs 1..%d designs, found %d", CASE_MAX_DESIGNS, n);
    c->n_designs = n;
    for (int i = 0; i < n; i++) {
        config_setting_t *d = config_setting_get_elem(l, (unsigned)i);
        named_design_t *nd = &c->design[i];
        if ((rc = need_type(x, d, config_setting_is_group(d),
                            "a design { name = ...; levels = [...]; }")))
            return rc;
        if ((rc = check_unknown(x, d, design_keys, -1, NULL)))
            return rc;
        config_setting_t *s;
        if ((rc = require(x, d, "name", &s)) ||
            (rc = need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING, "a string")))
            return rc;
        const char *nm = config_setting_get_string(s);
        if (!nm[0] || strlen(nm) >= sizeof nd->name)
            return fail(x, s, "design name must have 1..%zu characters", sizeof nd->name - 1);
        for (int j = 0; j < i; j++)
            if (!strcmp(c->design[j].name, nm))
                return fail(x, s, "design name \"%s\" is used twice", nm);
        strcpy(nd->name, nm);
        nd->note[0] = '\0';
        if ((s = config_setting_get_member(d, "note"))) {
            if ((rc = need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING, "a string")))
                return rc;
            const char *t = config_setting_get_string(s);
            if (strlen(t) >= sizeof nd->note)
                return fail(x, s, "note longer than %zu characters", sizeof nd->note - 1);
            strcpy(nd->note, t);
        }
        if ((rc = require(x, d, "levels", &s)))
            return rc;
        int t = config_setting_type(s);
        if ((rc = need_type(x, s, t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST,
                            "an array of 6 level indices")))
            return rc;
        if (config_setting_length(s) != CASE_NVARS)
            return fail(x, s, "needs %d level indices (x1..x6), found %d", CASE_NVARS,
                        config_setting_length(s));
        for (int v = 0; v < CASE_NVARS; v++) {
            config_setting_t *el = config_setting_get_elem(s, (unsigned)v);
            int et = config_setting_type(el);
            if ((rc = need_type(x, el, et == CONFIG_TYPE_INT || et == CONFIG_TYPE_INT64,
                                "an integer level index")))
                return rc;
            long long k = config_setting_get_int64(el);
            if (k < 1 || k > c->levels[v].n)
                return fail(x, el, "level x%d = %lld is outside design_space.%s (allowed 1..%d)",
                            v + 1, k, var_keys[v], c->levels[v].n);
            nd->level[v] = (int)k;
        }
    }
    return SO_OK;
}

static int load_sn_points(const ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *l = config_lookup(cfg, "fatigue.points");
    c->sn.n_points = 0;
    if (!l)
        return SO_OK; /* optional: the power law alone */
    int rc = need_type(x, l, config_setting_is_list(l), "a list ( ) of s-N points");
    if (rc)
        return rc;
    int n = config_setting_length(l);
    if (n == 0)
        return SO_OK;
    if (n < 2 || n > CASE_MAX_SN_POINTS)
        return fail(x, l, "needs 0 or 2..%d points, found %d", CASE_MAX_SN_POINTS, n);
    for (int i = 0; i < n; i++) {
        config_setting_t *p = config_setting_get_elem(l, (unsigned)i);
        if ((rc = need_type(x, p, config_setting_is_group(p),
                            "a point { stress_MPa = ...; cycles = ...; }")) ||
            (rc = check_unknown(x, p, sn_point_keys, -1, NULL)))
            return rc;
        double s, nc;
        if ((rc = get_num(x, p, "stress_MPa", &s)) || (rc = get_num(x, p, "cycles", &nc)))
            return rc;
        if (!(s > 0) || !(nc >= 1))
            return fail(x, p, "stress must be > 0 MPa and cycles >= 1");
        if (i > 0 && !(s * MPA > c->sn.point_stress[i - 1]))
            return fail(x, p, "stresses must increase");
        if (i > 0 && !(nc <= c->sn.point_cycles[i - 1]))
            return fail(x, p, "cycles must not increase with stress");
        c->sn.point_stress[i] = s * MPA;
        c->sn.point_cycles[i] = nc;
    }
    c->sn.n_points = n;
    return SO_OK;
}

/* Rules that involve more than one key. */
static int cross_check(const ctx_t *x, const config_t *cfg, case_t *c)
{
    for (int k = 0; k < DIR_COUNT; k++) {
        const valve_geometry_t *g = &c->valve[k];
        char path[64];
        snprintf(path, sizeof path, "valves.%s.load_radius_mm", direction_name((direction_t)k));
        if (!(g->clamp_radius <= g->load_radius && g->load_radius < g->outer_radius))
            return fail(x, config_lookup(cfg, path),
                        "needs clamp radius b %g mm <= load radius r0 %g mm < outer radius a "
                        "%g mm",
                        g->clamp_radius / MM, g->load_radius / MM, g->outer_radius / MM);
    }
    const restriction_params_t *r = &c->restriction;
    if (!(r->check_open_pressure < r->check_full_pressure))
        return fail(x, config_lookup(cfg, "restrictions.check_full_pressure_bar"),
                    "must exceed check_open_pressure_bar (%g bar)", r->check_open_pressure / BAR);
    const damper_params_t *d = &c->damper;
    if (!(d->rod_area < d->piston_area))
        return fail(x, config_lookup(cfg, "damper.rod_area_m2"),
                    "rod area must be smaller than the piston area %g m^2", d->piston_area);
    const objective_params_t *o = &c->objectives;
    if (!(o->psd_f_lo < o->psd_f_hi))
        return fail(x, config_lookup(cfg, "objectives.psd_high_Hz"),
                    "must exceed psd_low_Hz (%g Hz)", o->psd_f_lo);
    if (o->psd_target == PSD_TARGET_FILE && !o->psd_target_file[0])
        return fail(x, config_lookup(cfg, "objectives.psd_target_file"),
                    "psd_target = \"file\" needs a file name");
    if (case_find_design(c, o->baseline) < 0)
        return fail(x, config_lookup(cfg, "objectives.baseline"),
                    "\"%s\" is not a design in 'designs'", o->baseline);
    config_setting_t *rd = config_lookup(cfg, "reference_design");
    if (!rd)
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing key 'reference_design'", x->file);
    int rc = need_type(x, rd, config_setting_type(rd) == CONFIG_TYPE_STRING, "a string");
    if (rc)
        return rc;
    const char *rn = config_setting_get_string(rd);
    if (strlen(rn) >= sizeof c->reference_design || case_find_design(c, rn) < 0)
        return fail(x, rd, "\"%s\" is not a design in 'designs'", rn);
    strcpy(c->reference_design, rn);
    const preference_params_t *p = &c->preferences;
    if (strcmp(p->reference, "utopia") != 0 && case_find_design(c, p->reference) < 0)
        return fail(x, config_lookup(cfg, "preferences.reference"),
                    "\"%s\" is neither \"utopia\" nor a design in 'designs'", p->reference);
    const excitation_params_t *ex = &c->excitation;
    if (!(ex->sample_rate > 4.0 * ex->cutoff))
        return fail(x, config_lookup(cfg, "excitation.sample_rate_Hz"),
                    "must exceed 4 x cutoff_Hz (%g Hz)", ex->cutoff);
    if (ex->filter_order % 2)
        return fail(x, config_lookup(cfg, "excitation.filter_order"),
                    "must be even (cascaded second-order sections)");
    if (!(o->psd_f_hi < 0.5 * ex->sample_rate))
        return fail(x, config_lookup(cfg, "objectives.psd_high_Hz"),
                    "must be below the Nyquist frequency %g Hz", 0.5 * ex->sample_rate);
    if ((double)c->spectrum.segment > ex->record * ex->sample_rate)
        return fail(x, config_lookup(cfg, "spectrum.segment_samples"),
                    "segment longer than the record (%g samples)", ex->record * ex->sample_rate);
    return SO_OK;
}

static int load_config(const ctx_t *x, config_t *cfg, case_t *out)
{
    /* Heap, not stack: case_t is large and this may run on a small thread stack. */
    case_t *c = calloc(1, sizeof *c);
    if (!c)
        return err_set(x->e, SO_ERR_RUN, "out of memory");
    int rc = check_unknown(x, config_root_setting(cfg), root_keys, -1, NULL);
    config_setting_t *valves = config_lookup(cfg, "valves");
    if (!rc && valves) {
        static const char *const dirs[] = {"rebound", "compression", NULL};
        rc = need_type(x, valves, config_setting_is_group(valves), "a group { }");
        if (!rc)
            rc = check_unknown(x, valves, dirs, -1, NULL);
    }
    for (int i = 0; !rc && i < LEN(groups); i++)
        rc = load_group(x, cfg, &groups[i], c);
    if (!rc)
        rc = load_sn_points(x, cfg, c);
    if (!rc)
        rc = load_bands(x, cfg, c);
    if (!rc)
        rc = load_design_space(x, cfg, c);
    if (!rc)
        rc = load_designs(x, cfg, c);
    if (!rc)
        rc = cross_check(x, cfg, c);
    if (!rc)
        *out = *c; /* all or nothing */
    free(c);
    return rc;
}

static int syntax_error(const ctx_t *x, const config_t *cfg)
{
    const char *f = config_error_file(cfg);
    return err_set(x->e, SO_ERR_INPUT, "%s:%d: syntax error: %s", f ? f : x->file,
                   config_error_line(cfg), config_error_text(cfg));
}

int case_io_load_string(const char *text, const char *name, case_t *out, err_t *e)
{
    ctx_t x = {name, e};
    config_t cfg;
    config_init(&cfg);
    config_set_auto_convert(&cfg, CONFIG_TRUE);
    int rc = config_read_string(&cfg, text) == CONFIG_TRUE ? load_config(&x, &cfg, out)
                                                           : syntax_error(&x, &cfg);
    config_destroy(&cfg);
    return rc;
}

int case_io_load_file(const char *path, case_t *out, err_t *e)
{
    ctx_t x = {path, e};
    FILE *f = fopen(path, "r");
    if (!f)
        return err_set(e, SO_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    config_t cfg;
    config_init(&cfg);
    config_set_auto_convert(&cfg, CONFIG_TRUE);
    int rc =
        config_read(&cfg, f) == CONFIG_TRUE ? load_config(&x, &cfg, out) : syntax_error(&x, &cfg);
    config_destroy(&cfg);
    fclose(f);
    return rc;
}

const char *case_io_default_text(void)
{
    return shockopt_default_case;
}

int case_io_load_default(case_t *out, err_t *e)
{
    return case_io_load_string(shockopt_default_case, "<built-in paper case>", out, e);
}

int case_io_load(const char *path, case_t *out, err_t *e)
{
    return path ? case_io_load_file(path, out, e) : case_io_load_default(out, e);
}

/* ------------------------------------------------------------------ write */

/* libconfig 1.5's own writer prints floats with too few digits to read back
 * exactly, so the writer is ours.  fmt_num prints the shortest decimal y with
 * y * scale == si (the loader's conversion), so the round trip is exact. */
static void fmt_num(char *buf, size_t n, double si, double scale)
{
    double y = si / scale;
    if (scale != 1.0 && y * scale != si) {
        double up = y, dn = y;
        for (int i = 0; i < 8; i++) {
            up = nextafter(up, INFINITY);
            dn = nextafter(dn, -INFINITY);
            if (up * scale == si) {
                y = up;
                break;
            }
            if (dn * scale == si) {
                y = dn;
                break;
            }
        }
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, y);
        if (strtod(buf, NULL) == y)
            break;
    }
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

static void put_string(FILE *f, const char *s)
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
static void put_value(FILE *f, const field_t *fd, const char *base, int human)
{
    const void *src = base + fd->off;
    char num[64];
    switch (fd->type) {
    case FT_DOUBLE:
        fmt_num(num, sizeof num, *(const double *)src, fd->scale);
        fputs(num, f);
        break;
    case FT_NUM_OR_INF:
        if (isinf(*(const double *)src))
            fputs(human ? "inf" : "\"inf\"", f);
        else {
            fmt_num(num, sizeof num, *(const double *)src, fd->scale);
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
            put_string(f, (const char *)src);
        break;
    case FT_ENUM:
        if (human)
            fputs(fd->names[*(const int *)src], f);
        else
            put_string(f, fd->names[*(const int *)src]);
        break;
    case FT_DARRAY: {
        int cnt = *(const int *)(base + fd->count_off);
        if (!human)
            fputc('[', f);
        for (int i = 0; i < cnt; i++) {
            fmt_num(num, sizeof num, ((const double *)src)[i], fd->scale);
            fprintf(f, "%s%s", i ? ", " : "", num);
        }
        if (!human)
            fputc(']', f);
        break;
    }
    }
}

static const char *unit_of(const field_t *fd)
{
    return strcmp(fd->unit, "-") ? fd->unit : "";
}

static void write_field(FILE *f, const field_t *fd, const char *base, const char *indent)
{
    fprintf(f, "%s%s = ", indent, fd->key);
    put_value(f, fd, base, 0);
    fprintf(f, ";  # %s%s%s\n", fd->doc, unit_of(fd)[0] ? ", " : "", unit_of(fd));
}

static void write_group(FILE *f, const group_t *g, const case_t *c, const char *name,
                        const char *indent)
{
    char inner[16];
    snprintf(inner, sizeof inner, "%s  ", indent);
    fprintf(f, "%s# %s\n%s%s = {\n", indent, g->doc, indent, name);
    for (int i = 0; i < g->n; i++)
        write_field(f, &g->f[i], (const char *)c + g->base, inner);
    if (g->extra && !strcmp(g->extra, "points") && c->sn.n_points > 0) {
        char a[64], b[64];
        fprintf(f, "%spoints = (  # measured s-N points, log-log interpolated\n", inner);
        for (int i = 0; i < c->sn.n_points; i++) {
            fmt_num(a, sizeof a, c->sn.point_stress[i], MPA);
            fmt_num(b, sizeof b, c->sn.point_cycles[i], 1);
            fprintf(f, "%s  { stress_MPa = %s; cycles = %s; }%s\n", inner, a, b,
                    i + 1 < c->sn.n_points ? "," : "");
        }
        fprintf(f, "%s);\n", inner);
    }
    fprintf(f, "%s};\n", indent);
}

int case_io_write(FILE *f, const case_t *c, err_t *e)
{
    char a[64];
    fputs("# shockopt case file (libconfig syntax). Units are in the key names; values are\n"
          "# converted to SI on load. Written by shockopt.\n\n",
          f);
    for (int i = 0; i < LEN(groups); i++) {
        const group_t *g = &groups[i];
        if (!strcmp(g->path, "valves.rebound")) {
            fputs("# valve geometry per direction (MODEL.md §4-5)\nvalves = {\n", f);
            write_group(f, g, c, "rebound", "  ");
            write_group(f, &groups[i + 1], c, "compression", "  ");
            fputs("};\n\n", f);
            i++;
            continue;
        }
        write_group(f, g, c, g->path, "");
        fputc('\n', f);
    }
    fputs("# tolerance bands (Tables 4 and 5): force magnitudes in both directions (D7)\n"
          "bands = {\n",
          f);
    for (int k = 0; k < DIR_COUNT; k++) {
        const band_t *b = &c->band[k];
        fprintf(f, "  %s = (\n", direction_name((direction_t)k));
        for (int i = 0; i < b->n; i++) {
            const band_row_t *r = &b->row[i];
            char v[64], mn[64], nm[64], mx[64], tl[64];
            fmt_num(v, sizeof v, r->velocity, 1);
            fmt_num(mn, sizeof mn, r->fmin, 1);
            fmt_num(nm, sizeof nm, r->fnom, 1);
            fmt_num(mx, sizeof mx, r->fmax, 1);
            fmt_num(tl, sizeof tl, r->tol_pct, 1);
            fprintf(f,
                    "    { velocity_m_per_s = %s; min_N = %s; nominal_N = %s; max_N = %s; "
                    "tolerance_pct = %s; }%s\n",
                    v, mn, nm, mx, tl, i + 1 < b->n ? "," : "");
        }
        fprintf(f, "  );\n");
    }
    fputs("};\n\n# design space: the levels of x1..x6 (MODEL.md §1, eq. 15)\ndesign_space = {\n",
          f);
    for (int v = 0; v < CASE_NVARS; v++) {
        fprintf(f, "  %s = [", var_keys[v]);
        for (int i = 0; i < c->levels[v].n; i++) {
            double val = c->levels[v].value[i];
            if (v == VAR_NC || v == VAR_NR)
                fprintf(f, "%s%d", i ? ", " : "", (int)lround(val));
            else {
                fmt_num(a, sizeof a, val, (v == VAR_HC || v == VAR_HR) ? MM : 1);
                fprintf(f, "%s%s", i ? ", " : "", a);
            }
        }
        fputs("];\n", f);
    }
    fputs("};\n\n# named designs (1-based level indices, eq. 15)\ndesigns = (\n", f);
    for (int i = 0; i < c->n_designs; i++) {
        const named_design_t *d = &c->design[i];
        fputs("  { name = ", f);
        put_string(f, d->name);
        fputs("; levels = [", f);
        for (int v = 0; v < CASE_NVARS; v++)
            fprintf(f, "%s%d", v ? ", " : "", d->level[v]);
        fputs("]; note = ", f);
        put_string(f, d->note);
        fprintf(f, "; }%s\n", i + 1 < c->n_designs ? "," : "");
    }
    fputs(");\nreference_design = ", f);
    put_string(f, c->reference_design);
    fputs(";  # the design that eval, curves and the TUI start from\n", f);
    if (ferror(f))
        return err_set(e, SO_ERR_RUN, "write error: %s", strerror(errno));
    return SO_OK;
}

int case_io_save_ex(const char *path, const case_t *c,
                    int (*before_rename)(const char *tmp_path, void *arg), void *arg, err_t *e)
{
    char tmp[CASE_PATH_LEN + 32];
    if (snprintf(tmp, sizeof tmp, "%s.tmp.XXXXXX", path) >= (int)sizeof tmp)
        return err_set(e, SO_ERR_INPUT, "%s: path too long", path);
    int fd = mkstemp(tmp); /* same directory as path, so rename() is atomic */
    if (fd < 0)
        return err_set(e, SO_ERR_RUN, "%s: cannot create a temporary file: %s", path,
                       strerror(errno));
    int rc = SO_OK;
    fchmod(fd, 0644); /* mkstemp makes 0600; a case file is an ordinary document */
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        rc = err_set(e, SO_ERR_RUN, "%s: %s", tmp, strerror(errno));
        goto cleanup;
    }
    rc = case_io_write(f, c, e);
    if (!rc && (fflush(f) != 0 || fsync(fileno(f)) != 0))
        rc = err_set(e, SO_ERR_RUN, "%s: cannot write: %s", tmp, strerror(errno));
    if (fclose(f) != 0 && !rc)
        rc = err_set(e, SO_ERR_RUN, "%s: cannot close: %s", tmp, strerror(errno));
    if (!rc && before_rename && before_rename(tmp, arg) != 0)
        rc = err_set(e, SO_ERR_RUN, "%s: save interrupted before rename; %s unchanged", tmp, path);
    if (!rc && rename(tmp, path) != 0)
        rc = err_set(e, SO_ERR_RUN, "%s: cannot rename into place: %s", path, strerror(errno));
cleanup:
    if (rc)
        unlink(tmp);
    return rc;
}

int case_io_save(const char *path, const case_t *c, err_t *e)
{
    return case_io_save_ex(path, c, NULL, NULL, e);
}

/* ------------------------------------------------------------------- show */

void case_io_show(FILE *f, const case_t *c)
{
    for (int i = 0; i < LEN(groups); i++) {
        const group_t *g = &groups[i];
        fprintf(f, "%s -- %s\n", g->path, g->doc);
        for (int j = 0; j < g->n; j++) {
            char line[256];
            FILE *m = fmemopen(line, sizeof line, "w");
            if (!m)
                continue;
            put_value(m, &g->f[j], (const char *)c + g->base, 1);
            if (g->f[j].type == FT_DOUBLE || g->f[j].type == FT_DARRAY)
                fprintf(m, " %s", unit_of(&g->f[j]));
            fclose(m);
            fprintf(f, "  %-36s %-22s %s\n", g->f[j].key, line, g->f[j].doc);
        }
        if (g->extra && c->sn.n_points > 0) {
            fprintf(f, "  measured s-N points (MPa, cycles):");
            for (int k = 0; k < c->sn.n_points; k++)
                fprintf(f, " (%g, %g)", c->sn.point_stress[k] * 1e-6, c->sn.point_cycles[k]);
            fputc('\n', f);
        }
        fputc('\n', f);
    }
    for (int k = 0; k < DIR_COUNT; k++) {
        fprintf(f, "bands.%s -- tolerance band (force magnitudes)\n", direction_name(k));
        fprintf(f, "  %8s %9s %9s %9s %6s\n", "v [m/s]", "min [N]", "nom [N]", "max [N]", "tol %");
        for (int i = 0; i < c->band[k].n; i++) {
            const band_row_t *r = &c->band[k].row[i];
            fprintf(f, "  %8.3f %9.1f %9.1f %9.1f %6.1f\n", r->velocity, r->fmin, r->fnom, r->fmax,
                    r->tol_pct);
        }
        fputc('\n', f);
    }
    fprintf(f, "design_space -- levels of x1..x6 (eq. 15)\n");
    for (int v = 0; v < CASE_NVARS; v++) {
        fprintf(f, "  x%d %-30s", v + 1, var_keys[v]);
        for (int i = 0; i < c->levels[v].n; i++) {
            double val = c->levels[v].value[i];
            fprintf(f, " %g", (v == VAR_HC || v == VAR_HR) ? val * 1e3 : val);
        }
        fputc('\n', f);
    }
    fprintf(f, "\ndesigns (reference: %s)\n", c->reference_design);
    for (int i = 0; i < c->n_designs; i++) {
        const named_design_t *d = &c->design[i];
        design_t p;
        if (case_design_from_levels(c, d->level, &p, NULL) != SO_OK)
            continue;
        fprintf(f,
                "  %-8s [%d %d %d %d %d %d]  compression %d x %.3g mm, rebound %d x %.3g mm, "
                "s_F %g, s_x %g  %s\n",
                d->name, d->level[0], d->level[1], d->level[2], d->level[3], d->level[4],
                d->level[5], p.discs[DIR_COMPRESSION], p.thickness[DIR_COMPRESSION] * 1e3,
                p.discs[DIR_REBOUND], p.thickness[DIR_REBOUND] * 1e3, p.force_factor,
                p.displacement_factor, d->note);
    }
}

/* ------------------------------------------------- field access for editors */

/* The editable fields are the schema's scalar fields, in file order. */
static const field_t *field_at(int i, const group_t **g)
{
    for (int k = 0; k < LEN(groups); k++) {
        for (int j = 0; j < groups[k].n; j++) {
            if (groups[k].f[j].type == FT_DARRAY)
                continue;
            if (i-- == 0) {
                *g = &groups[k];
                return &groups[k].f[j];
            }
        }
    }
    return NULL;
}

int case_io_field_count(void)
{
    int n = 0;
    for (int k = 0; k < LEN(groups); k++)
        for (int j = 0; j < groups[k].n; j++)
            n += groups[k].f[j].type != FT_DARRAY;
    return n;
}

int case_io_field_info(int i, case_field_info_t *out)
{
    const group_t *g;
    const field_t *f = field_at(i, &g);
    if (!f)
        return -1;
    out->group = g->path;
    out->key = f->key;
    out->unit = strcmp(f->unit, "-") ? f->unit : "";
    out->doc = f->doc;
    switch (f->type) {
    case FT_DOUBLE:
    case FT_NUM_OR_INF:
        range_text(f, out->range, sizeof out->range);
        break;
    case FT_INT:
        snprintf(out->range, sizeof out->range, "%.0f..%.0f", f->lo, f->hi);
        break;
    case FT_BOOL:
        snprintf(out->range, sizeof out->range, "yes | no");
        break;
    case FT_ENUM: {
        out->range[0] = '\0';
        for (int k = 0; f->names[k]; k++) {
            size_t l = strlen(out->range);
            snprintf(out->range + l, sizeof out->range - l, "%s%s", k ? " | " : "", f->names[k]);
        }
        break;
    }
    default:
        snprintf(out->range, sizeof out->range, "text");
        break;
    }
    return 0;
}

int case_io_field_format(const case_t *c, int i, char *buf, size_t n)
{
    const group_t *g;
    const field_t *f = field_at(i, &g);
    if (!f)
        return -1;
    const char *base = (const char *)c + g->base;
    FILE *m = fmemopen(buf, n, "w");
    if (!m)
        return -1;
    put_value(m, f, base, 1);
    fclose(m);
    return 0;
}

int case_io_field_parse(case_t *c, int i, const char *text, err_t *e)
{
    const group_t *g;
    const field_t *f = field_at(i, &g);
    if (!f)
        return err_set(e, SO_ERR_INPUT, "no such field");
    char *base = (char *)c + g->base, *end;
    void *dst = base + f->off;
    char r[128];
    switch (f->type) {
    case FT_DOUBLE:
    case FT_NUM_OR_INF: {
        if (f->type == FT_NUM_OR_INF && !strcmp(text, "inf")) {
            *(double *)dst = INFINITY;
            return SO_OK;
        }
        errno = 0;
        double v = strtod(text, &end);
        range_text(f, r, sizeof r);
        int lo_ok = (f->flags & F_LO_OPEN) ? v > f->lo : v >= f->lo;
        int hi_ok = (f->flags & F_HI_OPEN) ? v < f->hi : v <= f->hi;
        if (end == text || *end || errno || !isfinite(v) || !lo_ok || !hi_ok)
            return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed %s", g->path, f->key,
                           text, r);
        *(double *)dst = v * f->scale;
        return SO_OK;
    }
    case FT_INT: {
        errno = 0;
        long v = strtol(text, &end, 10);
        if (end == text || *end || errno || v < f->lo || v > f->hi)
            return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed integers %.0f..%.0f",
                           g->path, f->key, text, f->lo, f->hi);
        *(int *)dst = (int)v;
        return SO_OK;
    }
    case FT_BOOL:
        if (!strcmp(text, "yes") || !strcmp(text, "true") || !strcmp(text, "1"))
            *(bool *)dst = true;
        else if (!strcmp(text, "no") || !strcmp(text, "false") || !strcmp(text, "0"))
            *(bool *)dst = false;
        else
            return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed yes or no", g->path,
                           f->key, text);
        return SO_OK;
    case FT_ENUM:
        for (int k = 0; f->names[k]; k++)
            if (!strcmp(text, f->names[k])) {
                *(int *)dst = k;
                return SO_OK;
            }
        case_field_info_t info;
        case_io_field_info(i, &info);
        return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed %s", g->path, f->key, text,
                       info.range);
    case FT_STRING:
        if (strlen(text) >= f->len)
            return err_set(e, SO_ERR_INPUT, "%s.%s: longer than %zu characters", g->path, f->key,
                           f->len - 1);
        strcpy((char *)dst, text);
        return SO_OK;
    }
    return err_set(e, SO_ERR_INPUT, "%s.%s cannot be edited here", g->path, f->key);
}

int case_io_validate(const case_t *c, err_t *e)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return err_set(e, SO_ERR_RUN, "out of memory");
    int rc = case_io_write(m, c, e);
    fclose(m);
    if (!rc) {
        case_t *tmp = malloc(sizeof *tmp);
        rc = tmp ? case_io_load_string(buf, "edited case", tmp, e) : SO_ERR_RUN;
        free(tmp);
    }
    free(buf);
    return rc;
}
