/* shockopt simulate, psd, dyno: the vibration engine on the command line. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"
#include "case_io.h"
#include "cli.h"
#include "dyno_loop.h"
#include "csv.h"
#include "damper.h"
#include "simulate.h"
#include "vibration.h"

typedef struct {
    const char *case_path, *levels, *values, *out, *loops;
    cli_sets_t sets;
    double stroke; /* dyno stroke amplitude, m */
    double freq;   /* dyno frequency, Hz (0 = from the stroke and velocity) */
    int cycles;
    bool full;
} vib_opts_t;

/* What the three commands take (each its own list below). */
#define VIB_COMMON                                                                                 \
    {&cli_opt_case, CLI_AT(vib_opts_t, case_path)}, {&cli_opt_design, CLI_AT(vib_opts_t, levels)}, \
        {&cli_opt_values, CLI_AT(vib_opts_t, values)},                                             \
    {                                                                                              \
        &cli_opt_set, CLI_AT(vib_opts_t, sets)                                                     \
    }

static const cli_use_t simulate_options[] = {
    VIB_COMMON, {&cli_opt_out, CLI_AT(vib_opts_t, out)}, {.opt = NULL}};

static const cli_option_t opt_full = {.type = CLI_FLAG,
                                      .name = "full",
                                      .help =
                                          "every Welch bin (Hz, PSD in (m/s^2)^2/Hz, dB); needs no "
                                          "target"};
static const cli_use_t psd_options[] = {VIB_COMMON,
                                        {&opt_full, CLI_AT(vib_opts_t, full)},
                                        {&cli_opt_out, CLI_AT(vib_opts_t, out)},
                                        {.opt = NULL}};

static const cli_option_t opt_stroke = {.type = CLI_NUMBER,
                                        .name = "stroke-mm",
                                        .argh = "A",
                                        .help = "stroke amplitude (default 25 mm)",
                                        .flags = CLI_F_OPEN_LO,
                                        .d = {0, 200, "mm", MM}};
static const cli_option_t opt_frequency = {.type = CLI_NUMBER,
                                           .name = "frequency",
                                           .argh = "HZ",
                                           .help = "a fixed frequency instead of v / (2 pi A); the "
                                                   "amplitude follows",
                                           .flags = CLI_F_OPEN_LO,
                                           .d = {0, 200, "Hz", 1}};
static const cli_option_t opt_cycles = {.type = CLI_INT,
                                        .name = "cycles",
                                        .argh = "N",
                                        .help = "cycles per velocity (default 3)",
                                        .i = {2, 100}};
static const cli_use_t dyno_options[] = {VIB_COMMON,
                                         {&opt_stroke, CLI_AT(vib_opts_t, stroke)},
                                         {&opt_frequency, CLI_AT(vib_opts_t, freq)},
                                         {&opt_cycles, CLI_AT(vib_opts_t, cycles)},
                                         {&cli_opt_loops, CLI_AT(vib_opts_t, loops)},
                                         {&cli_opt_out, CLI_AT(vib_opts_t, out)},
                                         {.opt = NULL}};

static int parse(int argc, char **argv, const cli_command_t *cmd, vib_opts_t *v)
{
    *v = (vib_opts_t){.stroke = 0.025, .cycles = 3};
    return cli_parse(cmd, argc, argv, v, NULL);
}

static int load_case_design(const vib_opts_t *v, const char *cmd, case_t *c, design_t *d,
                            char *label, size_t len)
{
    int rc = cli_load_case_set(cmd, v->case_path, &v->sets, c);
    if (rc)
        return rc;
    int level[CASE_NVARS];
    bool have;
    char name[256];
    if ((rc = cli_pick_design_ex(cmd, c, v->levels, v->values, d, level, &have, name, sizeof name)))
        return rc;
    dp_design_label(name, have ? level : NULL, label, len);
    return EXIT_OK;
}

/* The '#' lines that say what made the file (cli_csv_header). */
static int header(FILE *f, const cli_command_t *cmd, const vib_opts_t *v, const case_t *c,
                  const char *label, int argc, char **argv)
{
    return cli_csv_header(f, cmd, v->case_path, c, label, argc, argv);
}

static void print_stats(FILE *f, const char *what, const sim_stats_t *s)
{
    fprintf(f,
            "%s: %.3g s simulated, %ld steps, %ld right-hand sides (+%ld for Jacobians), %ld "
            "Jacobians, %ld error-test and %ld convergence failures, %.3g s CPU\n",
            what, s->simulated, s->steps, s->rhs_evals, s->lin_rhs_evals, s->jac_evals,
            s->err_test_fails, s->conv_fails, s->wall);
}

/* ------------------------------------------------------------ simulate */

/* How well the rig carried out the command of one run, and the warning when
 * it did not (sim_tracking_warning); nothing for a run that had none (a
 * target read from a file). */
static void print_tracking(FILE *f, const char *cmd, const char *what, const sim_tracking_t *t)
{
    char d[512], w[768];
    sim_tracking_describe(t, d, sizeof d);
    if (!d[0])
        return;
    fprintf(f, "rig, %s: %s\n", what, d);
    if (sim_tracking_warning(t, w, sizeof w))
        fprintf(f, "%s: warning: %s: %s\n", cmd, what, w);
}

int cli_simulate(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, &cli_cmd_simulate, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    vibration_t *vib = NULL;
    sim_result_t r = {0};
    err_t e = {0};
    design_t d;
    char label[256];
    cli_out_t out = {0};
    FILE *f = NULL;
    if (!c)
        return cli_error("simulate", "out of memory"), EXIT_RUN;
    if ((rc = load_case_design(&v, "simulate", c, &d, label, sizeof label)))
        goto cleanup;
    if (vibration_create(c, false, &vib, &e)) {
        cli_error("simulate", "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    sim_options_t o;
    simulate_default_options(c, SIM_RIG, &o);
    o.excitation = vibration_excitation(vib);
    o.t_record = 0.0;
    if (simulate_run(c, &d, &o, &r, &e)) {
        cli_error("simulate", "design %s failed: %s", label, e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if ((rc = cli_out_open(&out, v.out, "simulate")))
        goto cleanup;
    f = out.f;
    if ((rc = header(f, &cli_cmd_simulate, &v, c, label, argc, argv)))
        goto cleanup;
    fprintf(f, "time_s,command_m,actuator_m,extension_m,rod_acceleration_m_per_s2,"
               "actuator_acceleration_m_per_s2,damper_force_N,p_rebound_bar,p_compression_bar\n");
    for (int i = 0; i < r.n; i++) {
        const double row[] = {r.t[i],         r.command[i],         r.actuator[i],
                              r.extension[i], r.rod_acc[i],         r.act_acc[i],
                              r.force[i],     r.p_rebound[i] / BAR, r.p_compression[i] / BAR};
        for (size_t k = 0; k < sizeof row / sizeof row[0]; k++) {
            if (k)
                fputc(',', f);
            cli_put_num(f, row[k]);
        }
        fputc('\n', f);
    }
    print_tracking(stderr, "simulate", "the run", &r.tracking); /* the rig's: none on the dyno */
    print_stats(stderr, "simulate", &r.stats);
cleanup:
    if (f) {
        int wr = cli_out_close(&out, !rc);
        rc = rc ? rc : wr;
    }
    sim_result_free(&r);
    vibration_free(vib);
    free(c);
    return rc;
}

/* ----------------------------------------------------------------- psd */

static void put_row3(FILE *f, double a, double b, double c)
{
    cli_put_num(f, a);
    fputc(',', f);
    cli_put_num(f, b);
    fputc(',', f);
    cli_put_num(f, c);
    fputc('\n', f);
}

int cli_psd(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, &cli_cmd_psd, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    vibration_t *vib = NULL;
    err_t e = {0};
    design_t d;
    char label[256];
    cli_out_t out = {0};
    FILE *f = NULL;
    spectrum_t full = {0};
    vib_result_t vr = {0};
    if (!c)
        return cli_error("psd", "out of memory"), EXIT_RUN;
    if ((rc = load_case_design(&v, "psd", c, &d, label, sizeof label)))
        goto cleanup;
    if (vibration_create(c, !v.full, &vib, &e)) {
        cli_error("psd", "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    sim_stats_t st;
    int failed = v.full ? vibration_levels(vib, c, &d, &vr.levels, &full, &st, &e)
                        : vibration_evaluate(vib, c, &d, &vr, &e);
    if (failed) {
        cli_error("psd", "design %s failed: %s", label, e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (!v.full)
        st = vr.stats;
    if ((rc = cli_out_open(&out, v.out, "psd")))
        goto cleanup;
    f = out.f;
    if ((rc = header(f, &cli_cmd_psd, &v, c, label, argc, argv))) {
        cli_out_close(&out, false);
        goto cleanup;
    }
    if (v.full) {
        fprintf(f, "frequency_Hz,psd_m2_per_s4_Hz,level_dB\n");
        for (int k = 0; k < full.nbins; k++)
            put_row3(f, full.freq[k], full.psd[k], 10 * log10(fmax(full.psd[k], 1e-300)));
    } else {
        const psd_levels_t *t = vibration_target(vib);
        fprintf(f, "frequency_Hz,level_dB,target_dB\n");
        for (int i = 0; i < vr.levels.n; i++)
            put_row3(f, vr.levels.freq[i], vr.levels.db[i], t->db[i]);
        char a[CLI_NUM_LEN], b[CLI_NUM_LEN];
        fprintf(stderr,
                "eps_PSD = %.6g, eps_psd_se = %s (full precision %s), mount travel %.4g mm\n",
                vr.eps, cli_num(a, vr.eps_se), cli_num(b, vr.eps), vr.mount_peak / MM);
        print_tracking(stderr, "psd", "the design's run", &vr.tracking);
        print_tracking(stderr, "psd", "the target's (baseline's) run",
                       vibration_target_tracking(vib));
    }
    print_stats(stderr, "psd", &st);
    rc = cli_out_close(&out, true);
cleanup:
    vib_result_free(&vr);
    spectrum_free(&full);
    vibration_free(vib);
    free(c);
    return rc;
}

/* ---------------------------------------------------------------- dyno */

typedef struct {
    double velocity;
    double force[DIR_COUNT]; /* at peak velocity, gas-compensated per the case */
    double quasi_static[DIR_COUNT];
} dyno_point_t;

static void put_row(FILE *f, const double *row, int n)
{
    for (int k = 0; k < n; k++) {
        if (k)
            fputc(',', f);
        cli_put_num(f, row[k]);
    }
    fputc('\n', f);
}

/* Sine stroke with peak velocity vmax: force at the last cycle's x = 0 crossings. */
static int dyno_point(const case_t *c, const design_t *d, const vib_opts_t *v, double vmax,
                      dyno_point_t *p, FILE *loops, err_t *e)
{
    double hz = v->freq > 0 ? v->freq : vmax / (2 * M_PI * v->stroke);
    dyno_loop_t l;
    int rc = dyno_loop_run(c, d, vmax / (2 * M_PI * hz), hz, v->cycles, &l, e);
    if (rc)
        return rc;
    /* samples 0 and DYNO_LOOP_SAMPLES / 2 of the last cycle are the x = 0
     * crossings: rebound then compression */
    p->velocity = vmax;
    p->force[DIR_REBOUND] = l.f[0];
    p->force[DIR_COMPRESSION] = l.f[l.n / 2];
    if (loops)
        for (int i = 0; i < l.n; i++) {
            const double row[] = {vmax, hz, l.x[i] / MM, l.v[i], l.f[i]};
            put_row(loops, row, 5);
        }
    dyno_loop_free(&l);
    return SO_OK;
}

/* The union of both bands' velocities, ascending, into vel; their count. */
static int band_velocities(const case_t *c, double vel[2 * CASE_MAX_BAND_ROWS])
{
    int nv = 0;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < c->band[k].n; i++) {
            double x = c->band[k].row[i].velocity;
            int seen = 0;
            for (int j = 0; j < nv; j++)
                seen |= fabs(vel[j] - x) < 1e-12;
            if (!seen)
                vel[nv++] = x;
        }
    for (int i = 1; i < nv; i++)
        for (int j = i; j > 0 && vel[j] < vel[j - 1]; j--) {
            double t = vel[j];
            vel[j] = vel[j - 1];
            vel[j - 1] = t;
        }
    return nv;
}

int cli_dyno(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, &cli_cmd_dyno, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    damper_t *dm = NULL;
    err_t e = {0};
    design_t d;
    char label[256];
    cli_out_t out = {0}, lo = {0};
    FILE *f = NULL, *loops = NULL;
    if (!c)
        return cli_error("dyno", "out of memory"), EXIT_RUN;
    if ((rc = load_case_design(&v, "dyno", c, &d, label, sizeof label)))
        goto cleanup;
    if ((rc = cli_out_open(&out, v.out, "dyno")) ||
        (v.loops && (rc = cli_out_open(&lo, v.loops, "dyno"))))
        goto cleanup;
    f = out.f;
    loops = lo.f;
    if (damper_create(c, &d, &dm, &e)) {
        cli_error("dyno", "%s", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    if (loops) {
        if ((rc = header(loops, &cli_cmd_dyno, &v, c, label, argc, argv)))
            goto cleanup;
        fprintf(loops, "velocity_point_m_per_s,frequency_Hz,displacement_mm,velocity_m_per_s,"
                       "force_N\n");
    }
    if ((rc = header(f, &cli_cmd_dyno, &v, c, label, argc, argv)))
        goto cleanup;
    double vcav; /* the quasi-static columns are the floor's from there on (damper.h) */
    if (damper_cavitation_velocity(dm, DIR_COMPRESSION, &vcav, &e)) {
        cli_error("dyno", "%s", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    fprintf(f,
            "# cavitation: compression from %.4g m/s (the rebound chamber at the %g bar floor), "
            "rebound none\n",
            vcav, c->fluid.cavitation_pressure / BAR);
    fprintf(f, "velocity_m_per_s,rebound_force_N,rebound_quasi_static_N,compression_force_N,"
               "compression_quasi_static_N\n");
    double vel[2 * CASE_MAX_BAND_ROWS];
    int nv = band_velocities(c, vel);
    for (int i = 0; i < nv; i++) {
        dyno_point_t p;
        if (dyno_point(c, &d, &v, vel[i], &p, loops, &e)) {
            cli_error("dyno", "%s at %g m/s: %s", label, vel[i], e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        damper_point_t qr, qc;
        if (damper_quasi_static(dm, vel[i], &qr, &e) || damper_quasi_static(dm, -vel[i], &qc, &e)) {
            cli_error("dyno", "%s", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        const double row[] = {vel[i], p.force[DIR_REBOUND], qr.force, p.force[DIR_COMPRESSION],
                              qc.force};
        put_row(f, row, 5);
    }
cleanup : {
    int wr = cli_out_close(&out, !rc);
    rc = rc ? rc : wr;
    wr = cli_out_close(&lo, !rc);
    rc = rc ? rc : wr;
}
    damper_free(dm);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_simulate = {
    .name = "simulate",
    .summary = "time series of one rig simulation (CSV)",
    .run = cli_simulate,
    .about = "Simulate the design on the servo-hydraulic rig under the case's random command\n"
             "and write the time series as CSV (stdout, or --out FILE): time, command,\n"
             "actuator position, rod acceleration, damper force, chamber pressures.\n"
             "Solver statistics go to stderr.\n",
    .options = simulate_options};

const cli_command_t cli_cmd_psd = {
    .name = "psd",
    .summary = "rod-acceleration spectrum on the rig against the target (CSV)",
    .run = cli_psd,
    .about = "Piston-rod acceleration spectrum of the design on the rig: A_f in dB at the\n"
             "eq. 13 frequencies with the target spectrum, as CSV (Hz, dB, target dB);\n"
             "eps_PSD and its standard error eps_psd_se go to stderr.\n",
    .options = psd_options};

const cli_command_t cli_cmd_dyno = {
    .name = "dyno",
    .summary = "sinusoidal dyno: force at peak velocity and force-displacement loops",
    .run = cli_dyno,
    .about = "Run the damper alone on a sinusoidal dyno at each band velocity, as a damper\n"
             "dyno does: stroke amplitude A and frequency v / (2 pi A), or a fixed\n"
             "--frequency with the amplitude following.  Writes the force at peak velocity of\n"
             "the last cycle, per direction, beside the quasi-static force (CSV); --loops\n"
             "FILE writes the force-displacement loops (velocity point, frequency,\n"
             "displacement mm, velocity m/s, force N).\n",
    .options = dyno_options};
