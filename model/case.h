/* case — one shock-absorber study as plain data, SI units throughout.
 *
 * A case holds everything MODEL.md names: fluid and damper (paper Table 1),
 * valve geometry per direction, disc material, s-N curve, test rig (Table 2),
 * top mount, excitation, spectrum, solver settings, tolerance bands (Tables 4
 * and 5), the design space (eq. 15 / Table 7), named designs, objective
 * options (MODEL.md §0 D3-D7), constraints, optimizer settings and customer
 * preferences.  It is filled by src/case_io.c from a libconfig file; model/
 * only reads it.  Plain struct, freely copyable (no pointers), so a worker
 * thread can own a private copy. */
#ifndef SHOCKOPT_CASE_H
#define SHOCKOPT_CASE_H

#include <stdbool.h>

#include "err.h"

#define CASE_MAX_BAND_ROWS 32
#define CASE_MAX_LEVELS    64
#define CASE_MAX_DESIGNS   32
#define CASE_MAX_STRESS_V  8
#define CASE_MAX_SN_POINTS 32
#define CASE_NAME_LEN      64
#define CASE_PATH_LEN      512
#define CASE_NVARS         6
/* Physical limits every layer checks against (case schema, CLI, TUI). */
#define CASE_MAX_VELOCITY        20.0 /* m/s: band rows, stress velocities, curves */
#define CASE_MAX_DISCS           64   /* discs in one stack */
#define CASE_MAX_THICKNESS_MM    2.0  /* mm: one disc */
#define CASE_MAX_MOUNT_TRAVEL_MM 50.0 /* mm: a top-mount travel limit */
/* The thinnest disc a case may hold: below it the plate stress (~ 1/h^2)
 * leaves the doubles. */
#define CASE_MIN_THICKNESS_MM 0.01
#define CASE_MAX_MOUNT_FACTOR 100.0 /* top-mount force and displacement factors */
/* The smallest mount factor (as the thinnest disc): below it the mount
 * curve leaves the doubles. */
#define CASE_MIN_MOUNT_FACTOR 1e-3
#define CASE_MIN_TEMPERATURE  200.0 /* K: oil temperatures (operating, data, bands) */
#define CASE_MAX_TEMPERATURE  500.0 /* K */
#define CASE_MAX_SHIMS        50    /* entries of a listed stack (ReStackor lists up to 50) */

typedef enum { DIR_REBOUND = 0, DIR_COMPRESSION = 1, DIR_COUNT = 2 } direction_t;

typedef struct {
    double bulk_modulus;        /* K, Pa (Table 1) */
    double gas_mass_ratio;      /* zeta, - (Table 1) */
    double gas_constant;        /* R_s, J/(kg K) (MODEL.md D1) */
    double temperature;         /* T, K (Table 1) */
    double density;             /* rho0 at p_ref, kg/m^3 */
    double ref_pressure;        /* p0 of the density law, Pa */
    double kinematic_viscosity; /* nu, m^2/s, at temperature */
    double viscosity_slope;     /* Walther B of nu(T) (fluid.h); 0 = nu independent of T */
    /* issue 21: `temperature` is the operating oil temperature; the data the
     * properties at it come from (fluid.h, model.md §2): */
    double viscosity_reference; /* K at which kinematic_viscosity holds (0 = temperature) */
    double viscosity_40c;       /* nu at 40 C, m^2/s (0 = not given) */
    double viscosity_100c;      /* nu at 100 C, m^2/s (0 = not given: slope B) */
    int iso_vg;                 /* ISO 3448 grade = nu at 40 C in cSt (0 = not given) */
    double density_reference;   /* K at which density holds (0 = temperature) */
    double thermal_expansion;   /* alpha, 1/K: rho0(T) = rho0 exp(-alpha (T - T_rho)) */
    double cavitation_pressure; /* p_cav, Pa absolute: vapour / gas release, the chambers' floor */
} fluid_params_t;

typedef struct {
    double rod_area;                    /* A_rod, m^2 */
    double piston_area;                 /* A_com, m^2 */
    double rebound_volume;              /* V_r0, m^3 */
    double compression_volume;          /* V_c0, m^3 */
    double moving_mass;                 /* m1, kg */
    double gas_volume;                  /* V_g0, m^3 */
    double gas_pressure;                /* p_g0 absolute, Pa (D2) */
    double polytropic_index;            /* n, - */
    double atmospheric_pressure;        /* Pa */
    double coulomb_friction;            /* F_c, N */
    double friction_smoothing_velocity; /* v_s, m/s */
    double viscous_friction;            /* c_f, N s/m */
    bool gas_force_compensation;        /* subtract the static gas force (dyno) */
    /* K at which gas_pressure and gas_volume hold (the charge), 0 = the oil's
     * temperature: at another oil temperature the sealed gas and the oil's
     * expansion move them (fluid_gas_at_temperature) */
    double gas_charge_temperature;
} damper_params_t;

typedef struct {
    double discharge_coefficient; /* C_d */
    double critical_reynolds;     /* Re_cr */
    double check_open_pressure;   /* ramp start, Pa */
    double check_full_pressure;   /* ramp end, Pa */
    double seal_diameter;         /* piston seal diameter, m */
    double seal_clearance;        /* radial clearance c, m */
    double seal_length;           /* L, m */
} restriction_params_t;

/* One entry of a listed stack (model.md §5.2): count discs of one diameter
 * and thickness, from the seat outwards. */
typedef struct {
    double diameter;  /* outer diameter, m; 0 = the seat's, 2 outer_radius */
    double thickness; /* m (0 on the design entry) */
    int count;        /* discs (0 on the design entry) */
    bool design;      /* thickness and count are the design's x1, x2 (x3, x4) */
} shim_entry_t;

/* n = 0: no list, the design's n x h discs at the outer radius (the paper's
 * stacks, model.md §5.1). */
typedef struct {
    int n;
    shim_entry_t entry[CASE_MAX_SHIMS];
} shim_stack_t;

typedef struct {
    double outer_radius; /* a: seat / outer disc radius, m */
    double clamp_radius; /* b: clamp radius, m */
    double load_radius;  /* r0: pressure acts on r0..a, m */
    double preload;      /* z0, m */
    double bleed_area;   /* A_b, m^2 */
    double port_area;    /* A_p, m^2 */
    /* c_sigma of this valve's stack (MODEL.md §5), fitted per valve (issue 9:
     * one shared value gave #19's compression 913 MPa against Table 9's 875);
     * 0 = disc_material_t.stress_factor (valve_stack_c_sigma) */
    double stress_factor;
    /* the bleed as a passage (orifice_passage_flow, issue 21): its laminar
     * channel's length (0 = a sharp-edged orifice) and, for a notch, its
     * height (0 = a round hole of area bleed_area) */
    double bleed_length;      /* m */
    double bleed_slot_height; /* m */
    /* radial width of the seat land under the stack's outer edge: the lift
     * gap is a laminar channel that long (0 = a sharp edge), m */
    double seat_land;
    shim_stack_t stack; /* the discs, listed (n = 0: the design's alone) */
} valve_geometry_t;

typedef struct {
    double youngs_modulus;   /* E, Pa */
    double poisson_ratio;    /* nu */
    double stress_factor;    /* c_sigma (MODEL.md §5) of a valve without its own */
    double allowable_stress; /* Pa (Table 3, D6) */
} disc_material_t;

typedef struct {
    double endurance_stress;                 /* sigma_D, Pa */
    double endurance_cycles;                 /* N_D */
    double exponent;                         /* k */
    int n_points;                            /* optional measured table (0 = use the power law) */
    double point_stress[CASE_MAX_SN_POINTS]; /* Pa, increasing */
    double point_cycles[CASE_MAX_SN_POINTS]; /* cycles, non-increasing */
} sn_curve_t;

typedef struct {
    double p_gain, i_gain, d_gain, ff_gain; /* Table 2, MODEL.md D9 */
    double dp_feedback;                     /* K_dp, 1/Pa */
    double output_scale;                    /* controller output multiplier */
    double bulk_modulus;                    /* Pa */
    double rod_diameter;                    /* m */
    double chamber_volume;                  /* V_A0 = V_B0, m^3 */
    double piston_area;                     /* A, m^2 */
    double piston_mass;                     /* m_a, kg */
    double piston_friction;                 /* c_a, N s/m */
    double leak_coefficient;                /* C_L, m^3/(s Pa) */
    double valve_flow_gain;                 /* K_v, m^3/(s sqrt(Pa)) */
    double supply_pressure;                 /* p_s, Pa */
    double tank_pressure;                   /* p_T, Pa */
    double valve_frequency;                 /* omega_v / 2pi, Hz */
    double valve_damping;                   /* zeta_v */
} rig_params_t;

typedef struct {
    double stiffness;        /* k0, N/m */
    double nonlinear_travel; /* delta0, m */
    double damping;          /* c_tm, N s/m */
} top_mount_params_t;

/* Manufacturing scatter of one parameter (study/robust): a distribution and
 * its spread (normal: sigma; uniform: half-width), 0 = no scatter. */
/* normal: spread = sigma; uniform: spread = half-width; lognormal: mean =
 * the nominal value, spread = the standard deviation (never negative);
 * truncated_normal: the normal conditioned on a value >= 0 (study/robust) */
typedef enum {
    SCATTER_NORMAL = 0,
    SCATTER_UNIFORM = 1,
    SCATTER_LOGNORMAL = 2,
    SCATTER_TRUNCATED_NORMAL = 3
} scatter_dist_t;
typedef struct {
    int dist;      /* scatter_dist_t */
    double spread; /* SI, or a fraction for the relative ones */
} scatter_t;

typedef enum {
    TOL_DISC_THICKNESS, /* m, each disc of each stack independently */
    TOL_PRELOAD,        /* m, per valve */
    TOL_PORT_AREA,      /* fraction of the nominal area, per valve */
    TOL_BLEED_AREA,     /* fraction of the nominal area, per valve */
    TOL_OUTER_RADIUS,   /* m, per valve */
    TOL_CLAMP_RADIUS,   /* m, per valve */
    TOL_GAS_PRESSURE,   /* Pa */
    TOL_OIL_TEMP,       /* K: oil (and gas) temperature at the test, both stacks */
    TOL_COUNT
} tolerance_param_t;

typedef struct {
    scatter_t p[TOL_COUNT];
} tolerance_params_t;
/* Model doubt (study/doubt, `shockopt doubt`): the low and high values of
 * the model's uncertain parameters, SI, each re-run one at a time on the
 * front.  A parameter with both values 0 is not varied (the group absent:
 * none is).  The check valve's ramp is a pair per side: the opening
 * pressure in low/high[UNC_CHECK_RAMP], the full-open one in check_full_*. */
typedef enum {
    UNC_TOP_MOUNT_DAMPING,  /* top_mount.damping_Ns_per_m, N s/m */
    UNC_FRICTION_SMOOTHING, /* damper.friction_smoothing_velocity_m_per_s, m/s */
    UNC_SEAL_FRICTION,      /* damper.coulomb_friction_N, N */
    UNC_CHECK_RAMP,         /* restrictions.check_open/full_pressure_bar, Pa */
    UNC_BULK_MODULUS,       /* fluid.bulk_modulus_Pa, Pa */
    UNC_GAS_MASS_RATIO,     /* fluid.gas_oil_mass_ratio (entrained gas), - */
    UNC_COUNT
} uncertain_param_t;

typedef struct {
    double low[UNC_COUNT], high[UNC_COUNT];
    double check_full_low, check_full_high; /* Pa: the ramp's end on each side */
} model_uncertainty_params_t;

/* Kind of random command (MODEL.md §7 D10 Gaussian; multisine: issue 9). */
typedef enum {
    EXC_GAUSSIAN = 0, /* filtered Gaussian noise (D10), the default when the key is absent */
    EXC_MULTISINE = 1 /* random-phase multisine, flat amplitude, period = record */
} excitation_kind_t;

typedef struct {
    excitation_kind_t kind;
    int seed;
    double sigma;  /* position command standard deviation, m */
    double cutoff; /* Hz */
    int filter_order;
    double sample_rate;   /* Hz */
    double preroll;       /* filter pre-roll, s */
    double fade_in;       /* s */
    double transient;     /* dropped before the record, s */
    double record;        /* analysed record length, s */
    double long_record_s; /* re-evaluation record of the front (study/refine), s; 0 = off */
} excitation_params_t;

typedef enum { SPEC_OUT_ROD = 0, SPEC_OUT_ACTUATOR = 1 } spectrum_output_t;

typedef struct {
    int segment;           /* Welch segment length, samples */
    double overlap;        /* 0..0.9 */
    double band_halfwidth; /* Hz */
    spectrum_output_t output;
} spectrum_params_t;

typedef struct {
    double rtol;
    double atol_pressure; /* Pa */
    double atol_position; /* m */
    double atol_velocity; /* m/s */
    int max_steps;        /* per output interval */
    double max_step;      /* s, 0 = no limit */
    int lut_points;       /* valve look-up table size */
} solver_params_t;

typedef struct {
    double velocity; /* m/s, magnitude */
    double fmin;     /* N, magnitude (D7) */
    double fnom;     /* N */
    double fmax;     /* N */
    double tol_pct;  /* label only (D8) */
} band_row_t;

typedef struct {
    int n;
    band_row_t row[CASE_MAX_BAND_ROWS];
} band_t;

/* The six design variables, eq. 15: x1 h_c, x2 n_c, x3 h_r, x4 n_r, x5 s_F, x6 s_x. */
enum { VAR_HC = 0, VAR_NC, VAR_HR, VAR_NR, VAR_SF, VAR_SX };

typedef struct {
    int n;
    double value[CASE_MAX_LEVELS]; /* SI (m for thickness, count as double) */
} levels_t;

typedef struct {
    char name[CASE_NAME_LEN];
    int level[CASE_NVARS]; /* 1-based, as in eq. 15 */
    char note[CASE_NAME_LEN * 2];
} named_design_t;

typedef enum { DF_SIGNED_MEAN = 0, DF_MEAN_ABS = 1 } df_mode_t;
typedef enum { COMBINE_MEAN = 0, COMBINE_MAX = 1 } combine_t;
typedef enum { PSD_NORM_SPAN = 0, PSD_NORM_POINTS = 1 } psd_norm_t;
typedef enum { PSD_TARGET_BASELINE = 0, PSD_TARGET_FILE = 1 } psd_target_t;
/* eq. 13 as printed (both signs of A - A_ref count) or one-sided: only bands
 * louder than the target count (quieter is no error). */
typedef enum { PSD_TWO_SIDED = 0, PSD_LOUDER = 1 } psd_sided_t;

typedef struct {
    df_mode_t df_mode; /* D3 */
    double df_alpha;
    combine_t df_combine;                  /* rebound + compression */
    double psd_f_lo, psd_f_hi, psd_f_step; /* Hz */
    double psd_tol;                        /* dB */
    double psd_alpha;
    psd_norm_t psd_norm;   /* D4 */
    psd_sided_t psd_sided; /* eq. 13 literal (default) | one-sided */
    psd_target_t psd_target;
    char psd_target_file[CASE_PATH_LEN];
    double psd_target_offset;     /* dB added to the baseline spectrum */
    char baseline[CASE_NAME_LEN]; /* design name for the PSD target */
    int n_stress_v;
    double stress_velocity[CASE_MAX_STRESS_V]; /* m/s */
    double stress_tol;                         /* Pa */
    double stress_ref;                         /* Pa */
    double stress_alpha;                       /* D5 */
    combine_t stress_combine;
} objective_params_t;

typedef struct {
    bool force_in_band;
    double max_stress;       /* Pa */
    double max_psd_error;    /* 0 = off */
    double band_temperature; /* K: oil temperature the bands hold at (0 = fluid.temperature) */
    double mount_travel;     /* m: limit of the top mount's peak travel on the rig (0 = none) */
} constraint_params_t;

typedef struct {
    int population;
    int generations;
    int seed;
    int threads; /* 0 = all cores */
    double pareto_fraction;
    double crossover_fraction;
    double mutation_rate;
    int max_evaluations; /* 0 = no limit */
    double max_time;     /* s, 0 = no limit */
    int stall_generations;
    double hv_tolerance;
    bool seed_weighted_sum;
    double refine_margin_se; /* paired SEs within which a design ties with the front; 0 = 2 */
    bool refine_race;        /* the refinement races the screened designs (dp_race_refine) */
    double min_yield;        /* robust optimization: least yield under tolerances; 0 = off */
    int yield_samples;       /* Monte Carlo samples of that yield; 0 = 1000 */
    bool yield_objective;    /* first objective 1 - yield instead of eps_DF */
    bool no_psd;             /* objectives eps_DF and eps_S only (the rig not run), as --no-psd */
    bool travel_objective;   /* a fourth objective: the top mount's peak travel on the rig */
} optimizer_params_t;

typedef struct {
    double minkowski_c;            /* > 0; INFINITY for Chebyshev */
    char reference[CASE_NAME_LEN]; /* "utopia" or a design name */
    bool normalize;
    double weight_total_discs;
    double weight_distinct_thickness;
    double weight_fatigue_life;
} preference_params_t;

/* Valve dynamics (issue 21 item 5, model.md §4.1): each disc stack and each
 * check valve as a second-order element with a seat contact.  Absent or
 * enabled = false: the valves open and close at once (the static network of
 * §4, the paper's model). */
typedef struct {
    bool enabled;
    double disc_density;         /* rho_s of the discs, kg/m^3 */
    double added_mass_scale;     /* oil added mass in units of Lamb's (0 = in vacuo) */
    double stack_damping_ratio;  /* zeta of the disc stacks, - */
    double check_damping_ratio;  /* zeta of the check valves, - */
    double seat_restitution;     /* e of the seat (and the check valve's stop), - */
    double check_outer_diameter; /* check-valve plate, m */
    double check_inner_diameter; /* m */
    double check_thickness;      /* m */
    double check_lift;           /* its travel to full opening (the stop), m */
} valve_dynamics_params_t;

typedef struct case_s {
    fluid_params_t fluid;
    damper_params_t damper;
    restriction_params_t restriction;
    valve_geometry_t valve[DIR_COUNT];
    disc_material_t disc;
    sn_curve_t sn;
    rig_params_t rig;
    top_mount_params_t top_mount;
    excitation_params_t excitation;
    spectrum_params_t spectrum;
    solver_params_t solver;
    band_t band[DIR_COUNT];
    levels_t levels[CASE_NVARS];
    int n_designs;
    named_design_t design[CASE_MAX_DESIGNS];
    char reference_design[CASE_NAME_LEN];
    objective_params_t objectives;
    constraint_params_t constraints;
    optimizer_params_t optimizer;
    preference_params_t preferences;
    tolerance_params_t tolerances;
    model_uncertainty_params_t model_uncertainty;
    valve_dynamics_params_t valve_dynamics;
} case_t;

/* A design in physical terms (MODEL.md §1). */
typedef struct {
    double thickness[DIR_COUNT]; /* m, per disc (uniform stacks) */
    int discs[DIR_COUNT];
    double force_factor;        /* s_F */
    double displacement_factor; /* s_x */
} design_t;

const char *direction_name(direction_t d);

/* Levels (1-based, eq. 15) -> physical design; SO_ERR_INPUT if out of range. */
int case_design_from_levels(const case_t *c, const int level[CASE_NVARS], design_t *out, err_t *e);

/* A file's value of design variable var (0-based: x1..x6) beside its level
 * (1-based), in the file's unit (mm for a thickness, a count, a factor),
 * against the case's value of that level (to 1e-9 relative): a file's levels
 * are read only where its values agree, else the file was made with another
 * design space (rank, eval --designs).  SO_OK, or SO_ERR_INPUT at path:line:
 * column naming the file's value, the level and the case's value. */
int case_check_level_value(const case_t *c, int var, int level, double value, const char *path,
                           int line, const char *column, err_t *e);

/* Find a named design; returns its index or -1. */
int case_find_design(const case_t *c, const char *name);

/* Parse "3,7,3,4,1,8" into 1-based levels and check them against the case. */
int case_parse_levels(const case_t *c, const char *text, int level[CASE_NVARS], err_t *e);

/* Parse "h_c=0.2,n_c=7,h_r=0.2,n_r=4,s_f=0.1,s_x=0.8" (thickness in mm) starting from
 * *out (keys not given keep their value). */
int case_parse_values(const char *text, design_t *out, err_t *e);

#endif
