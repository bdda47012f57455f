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
 * analytic Jacobian's eigenvalues; none without one: valve dynamics) may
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
    double static_force;    /* F_d at rest (the static gas force), N */
    damper_params_t damper; /* the run's damper (its gas at the operating temperature): the
                             * static gas force at a stroke, damper_static_gas_force */
    double mount_peak;      /* rig: the top mount's peak travel max |delta - delta0| over the
                               stored samples, from its static deflection delta0 under the gas
                               force (MODEL.md §7), m; 0 for the dyno */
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
