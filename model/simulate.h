/* simulate — the dynamic damper, alone on a sinusoidal dyno or coupled to the
 * servo-hydraulic rig and top mount, integrated with SUNDIALS CVODE (BDF,
 * Newton, dense direct linear solver, analytic Jacobian).  MODEL.md §3, §4, §7.
 *
 * Every run owns its SUNContext, solver memory, valve network and look-up
 * table, so runs on different threads never share mutable state.  A solver
 * failure (too much work, error-test or convergence failures, a right-hand
 * side that cannot be evaluated) is returned as SO_ERR_RUN with CVODE's flag
 * name and message; it never aborts the process. */
#ifndef SHOCKOPT_SIMULATE_H
#define SHOCKOPT_SIMULATE_H

#include <stdbool.h>

#include "case.h"
#include "excitation.h"

typedef enum {
    SIM_RIG = 0, /* damper + top mount + servo-hydraulic actuator, closed loop */
    SIM_DYNO = 1 /* damper alone, stroke x = A sin(2 pi f t) imposed */
} sim_mode_t;

typedef enum {
    SIM_DAMPER_HYDRAULIC = 0, /* the model of §3-4 */
    SIM_DAMPER_LOCKED = 1,    /* a stiff link (rig checks, §10 item 9) */
    SIM_DAMPER_NONE = 2       /* no damper: bare actuator, top mount unloaded */
} sim_damper_t;

/* A position command other than the random excitation (e.g. a sine for the
 * controller test): returns r(t), sets *rdot. */
typedef double (*sim_command_fn)(double t, double *rdot, void *arg);

typedef struct {
    sim_mode_t mode;
    sim_damper_t damper;
    bool spool_blocked;             /* rig: spool held at null (open loop) */
    const excitation_t *excitation; /* rig: the random command (or command_fn) */
    sim_command_fn command_fn;
    void *command_arg;
    double t_end;                     /* s */
    double out_rate;                  /* Hz, output sample rate */
    double t_record;                  /* outputs are stored from this time on */
    double dyno_amplitude;            /* m */
    double dyno_frequency;            /* Hz */
    double initial_actuator_velocity; /* rig: x_a'(0), m/s (free-vibration tests) */
    double pulse_velocity;   /* dyno: add a rebound pulse of this peak speed (m/s), 0 = none */
    bool direct_valves;      /* evaluate the valve network directly, not by look-up table
                                (then CVODE's difference-quotient Jacobian) */
    bool energy;             /* also integrate W and D (sim_result_t.work, .dissipation) */
    bool stock_kernels;      /* SUNDIALS' own vector, dense-matrix and dense-solver kernels
                                instead of cvode_kernels' (same bits, slower: for tests) */
    bool accelerations_only; /* rig: store only t, rod_acc, act_acc and force (eps_PSD);
                                the others (work, dissipation too) stay NULL; the
                                same bits in those four */
    bool rod_acc_only;       /* rig: store rod_acc alone (eps_PSD's Welch input), every
                                other output NULL, the same bits: three arrays less
                                to fault in per run (8 bytes a sample each) */
    bool valve_lifts;        /* with valve dynamics: also store the elements' lift states */
    bool check_stability;    /* rig: refuse a loop unstable at rest (SIM_UNSTABLE_GROWTH) */
} sim_options_t;

/* check_stability: the rig loop linearized at its starting equilibrium (the
 * analytic Jacobian's eigenvalues; with valve dynamics, which have none, a
 * central-difference one's) may
 * have no mode growing faster than this (1/s: e-fold in 1 000 s; a stable
 * loop's slowest modes are ~1e-11 from 0, round-off) */
#define SIM_UNSTABLE_GROWTH 1e-3

/* The valve elements with lift states (valve_dyn.h: stack and check valve,
 * rebound then compression). */
#define SIM_VALVE_ELEMENTS 4

/* Defaults for a mode: the case's excitation timing and output rate. */
void simulate_default_options(const case_t *c, sim_mode_t mode, sim_options_t *o);
/* The output samples a run with o stores: t_record to t_end at out_rate. */
int simulate_output_count(const sim_options_t *o);

typedef struct {
    long steps, rhs_evals, lin_rhs_evals, jac_evals, err_test_fails, conv_fails, lin_setups;
    double simulated; /* s */
    double wall;      /* s of CPU time in CVODE */
} sim_stats_t;

/* How well the rig carried out its command over the stored samples (a test
 * engineer's first check: a rig that cannot follow its command measures a
 * test other than the one asked for). */
typedef struct {
    double error_rms;    /* rms of command - actuator position, m */
    double command_rms;  /* rms of the command about 0, m */
    double actuator_rms; /* rms of the actuator position about 0, m */
    double starved;      /* fraction of the samples with the load pressure |p_A - p_B| beyond 2/3 of
                            p_s - p_T (the servo-valve sizing rule: its flow falls off there) */
    double saturated;    /* fraction of the samples with the controller's output beyond the
                            spool's full opening (|u| > 1: the valve gives all it has) */
    int samples;         /* output samples the figures are over: every SIM_TRACKING_EVERY-th */
} sim_tracking_t;
#define SIM_TRACKING_EVERY 8

/* The test as asked for: the achieved motion's rms within SIM_AMPLITUDE_TOL_DB
 * of the command's, the spool's command inside its full opening and the load
 * pressure inside SIM_LOAD_PRESSURE_SHARE of the supply each for all but
 * SIM_LIMIT_SHARE of the record; else sim_tracking_warning says the rig did
 * not carry it out.  Not the tracking error: the paper's 37 Hz loop on noise
 * up to 30 Hz leaves an rms error of 0.55 of the command's from phase lag
 * alone (#19 and the baseline on the paper case: amplitude 0.993 and 0.984,
 * never saturated or starved).  Measured on #19 (`psd --design 19 --set
 * rig.supply_pressure_bar=P`): 100 bar amplitude 0.92 (-0.7 dB, taken); 60 bar
 * 0.85 (-1.45 dB); 30 bar 0.72 and starved 2.8 %; 20 bar 0.64 and starved
 * 23 % (the valve cannot push #19's 1.3 kN). */
#define SIM_AMPLITUDE_TOL_DB    1.0
#define SIM_LOAD_PRESSURE_SHARE (2.0 / 3.0)
#define SIM_LIMIT_SHARE         0.01

/* The achieved motion's rms against the command's, dB (the amplitude the
 * warning judges; NAN without samples). */
double sim_tracking_amplitude_db(const sim_tracking_t *t);

/* The figures of t in words into buf (n bytes): amplitude in dB, tracking
 * error, the shares saturated and starved; "" for a run without any. */
void sim_tracking_describe(const sim_tracking_t *t, char *buf, size_t n);

/* 1 and a sentence in buf (n bytes) when t is beyond a limit above (what,
 * how much, against which limit, what to check); else 0, buf "". */
int sim_tracking_warning(const sim_tracking_t *t, char *buf, size_t n);

typedef struct {
    int n;                             /* stored samples */
    double *t;                         /* s */
    double *command;                   /* m (rig) or imposed stroke (dyno) */
    double *actuator;                  /* actuator position, m */
    double *extension;                 /* damper extension x, m */
    double *velocity;                  /* damper extension rate, m/s */
    double *rod_acc;                   /* piston-rod (m1) acceleration, m/s^2 */
    double *act_acc;                   /* actuator acceleration, m/s^2 */
    double *force;                     /* damper force F_d, N (tension positive, not compensated) */
    double *p_rebound, *p_compression; /* Pa absolute */
    double *oil_mass;                  /* rho(p_r) V_r + rho(p_c) V_c, kg */
    double *work;                      /* int F_d x' dt, J (NULL unless options.energy) */
    double *dissipation;               /* int (dp Q + friction x') dt, J (likewise) */
    /* lift states x of the valve elements, m (negative: pressed into the seat),
     * in valve_dyn.h's order; NULL unless options.valve_lifts and valve dynamics */
    double *valve_lift[SIM_VALVE_ELEMENTS];
    double static_force;     /* F_d at rest (the static gas force), N */
    damper_params_t damper;  /* the run's damper (its gas at the operating temperature): the
                              * static gas force at a stroke, damper_static_gas_force */
    double mount_peak;       /* rig: the top mount's peak travel max |delta - delta0| over the
                                stored samples, from its static deflection delta0 under the gas
                                force (MODEL.md §7), m; 0 for the dyno */
    sim_tracking_t tracking; /* rig: over the stored samples (every SIM_TRACKING_EVERY-th);
                                zeros for the dyno */
    sim_stats_t stats;
    int cvode_flag;    /* 0, or CVODE's failure flag */
    char message[512]; /* CVODE's flag name and message on failure */
} sim_result_t;

int simulate_run(const case_t *c, const design_t *d, const sim_options_t *o, sim_result_t *r,
                 err_t *e);
void sim_result_free(sim_result_t *r);

/* For tests: integrate to t_stop, then fill u with the state reached (*n states),
 * jac with the analytic Jacobian df/du the solver uses and jac_fd with its
 * central-difference estimate (both column-major n x n, n <= SIM_MAX_STATES). */
#define SIM_MAX_STATES 13
int simulate_jacobian_check(const case_t *c, const design_t *d, const sim_options_t *o,
                            double t_stop, int *n, double *u, double *jac, double *jac_fd,
                            err_t *e);

#endif
