/* shockopt simulate, psd, dyno, compare: the vibration engine on the command line. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"
#include "case_io.h"
#include "cli.h"
#include "csv.h"
#include "damper.h"
#include "simulate.h"
#include "vibration.h"

/* Options shared by these commands. */
typedef struct {
    const char *case_path, *levels, *values, *out, *measured, *loops;
    double stroke; /* dyno stroke amplitude, m */
    double freq;   /* dyno frequency, Hz (0 = from the stroke and velocity) */
    int cycles;
    bool full;
    const char *kind;
} vib_opts_t;

static int parse(int argc, char **argv, const char *cmd, void (*usage)(FILE *), vib_opts_t *v)
{
    static const struct option opts[] = {{"case", required_argument, NULL, 'c'},
                                         {"design", required_argument, NULL, 'd'},
                                         {"values", required_argument, NULL, 'v'},
                                         {"out", required_argument, NULL, 'o'},
                                         {"measured", required_argument, NULL, 'm'},
                                         {"loops", required_argument, NULL, 'l'},
                                         {"stroke-mm", required_argument, NULL, 's'},
                                         {"frequency", required_argument, NULL, 'f'},
                                         {"cycles", required_argument, NULL, 'n'},
                                         {"kind", required_argument, NULL, 'k'},
                                         {"full", no_argument, NULL, 'F'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    memset(v, 0, sizeof *v);
    v->stroke = 0.025;
    v->cycles = 3;
    int ch;
    char *end;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:d:v:o:m:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            v->case_path = optarg;
            break;
        case 'd':
            v->levels = optarg;
            break;
        case 'v':
            v->values = optarg;
            break;
        case 'o':
            v->out = optarg;
            break;
        case 'm':
            v->measured = optarg;
            break;
        case 'l':
            v->loops = optarg;
            break;
        case 'k':
            v->kind = optarg;
            break;
        case 'F':
            v->full = true;
            break;
        case 's':
            v->stroke = strtod(optarg, &end) * MM;
            if (*end || !(v->stroke > 0 && v->stroke <= 0.2)) {
                fprintf(stderr, "shockopt %s: --stroke-mm must be in (0, 200] mm\n", cmd);
                return EXIT_USAGE;
            }
            break;
        case 'f':
            v->freq = strtod(optarg, &end);
            if (*end || !(v->freq > 0 && v->freq <= 200)) {
                fprintf(stderr, "shockopt %s: --frequency must be in (0, 200] Hz\n", cmd);
                return EXIT_USAGE;
            }
            break;
        case 'n':
            v->cycles = (int)strtol(optarg, &end, 10);
            if (*end || v->cycles < 2 || v->cycles > 100) {
                fprintf(stderr, "shockopt %s: --cycles must be in 2..100\n", cmd);
                return EXIT_USAGE;
            }
            break;
        case 'h':
            usage(stdout);
            return -1;
        default:
            usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "shockopt %s: unexpected argument '%s'\n", cmd, argv[optind]);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

static int load_case_design(const vib_opts_t *v, case_t *c, design_t *d, char *label, size_t len)
{
    int rc = cli_load_case(v->case_path, c);
    if (rc)
        return rc;
    int level[CASE_NVARS];
    bool have;
    return cli_pick_design(c, v->levels, v->values, d, level, &have, label, len);
}

static FILE *open_out(const char *path, const char *cmd)
{
    if (!path || !strcmp(path, "-"))
        return stdout;
    FILE *f = fopen(path, "w");
    if (!f)
        fprintf(stderr, "shockopt %s: %s: %s\n", cmd, path, strerror(errno));
    return f;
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

static void simulate_usage(FILE *f)
{
    fprintf(f, "usage: shockopt simulate [-c CASE] [--design ...] [--values ...] [--out FILE]\n\n"
               "Simulate the design on the servo-hydraulic rig under the case's random command\n"
               "and write the time series as CSV (stdout, or --out FILE): time, command,\n"
               "actuator position, rod acceleration, damper force, chamber pressures.\n"
               "Solver statistics go to stderr.\n");
}

int cli_simulate(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, "simulate", simulate_usage, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    vibration_t *vib = NULL;
    sim_result_t r = {0};
    err_t e = {0};
    design_t d;
    char label[256];
    FILE *f = NULL;
    if (!c)
        return EXIT_RUN;
    if ((rc = load_case_design(&v, c, &d, label, sizeof label)))
        goto cleanup;
    if (vibration_create(c, false, &vib, &e)) {
        fprintf(stderr, "shockopt simulate: %s\n", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    sim_options_t o;
    simulate_default_options(c, SIM_RIG, &o);
    o.excitation = vibration_excitation(vib);
    o.t_record = 0.0;
    if (simulate_run(c, &d, &o, &r, &e)) {
        fprintf(stderr, "shockopt simulate: design %s failed: %s\n", label, e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (!(f = open_out(v.out, "simulate"))) {
        rc = EXIT_USAGE;
        goto cleanup;
    }
    fprintf(f, "time_s,command_m,actuator_m,extension_m,rod_acceleration_m_per_s2,"
               "actuator_acceleration_m_per_s2,damper_force_N,p_rebound_bar,p_compression_bar\n");
    for (int i = 0; i < r.n; i++) {
        const double row[] = {r.t[i],         r.command[i],         r.actuator[i],
                              r.extension[i], r.rod_acc[i],         r.act_acc[i],
                              r.force[i],     r.p_rebound[i] / BAR, r.p_compression[i] / BAR};
        for (size_t k = 0; k < sizeof row / sizeof row[0]; k++) {
            if (k)
                fputc(',', f);
            csv_put_double(f, row[k]);
        }
        fputc('\n', f);
    }
    print_stats(stderr, "simulate", &r.stats);
cleanup:
    if (f && f != stdout && fclose(f) != 0) {
        fprintf(stderr, "shockopt simulate: %s: write error\n", v.out);
        rc = EXIT_RUN;
    }
    sim_result_free(&r);
    vibration_free(vib);
    free(c);
    return rc;
}

/* ----------------------------------------------------------------- psd */

static void psd_usage(FILE *f)
{
    fprintf(f,
            "usage: shockopt psd [-c CASE] [--design ...] [--values ...] [--full] [--out FILE]\n\n"
            "Piston-rod acceleration spectrum of the design on the rig: A_f in dB at the\n"
            "eq. 13 frequencies with the target spectrum and eps_PSD, as CSV (Hz, dB,\n"
            "target dB).  --full writes every Welch bin (Hz, PSD in (m/s^2)^2/Hz, dB).\n");
}

int cli_psd(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, "psd", psd_usage, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    vibration_t *vib = NULL;
    err_t e = {0};
    design_t d;
    char label[256];
    FILE *f = NULL;
    spectrum_t full = {0};
    if (!c)
        return EXIT_RUN;
    if ((rc = load_case_design(&v, c, &d, label, sizeof label)))
        goto cleanup;
    if (vibration_create(c, !v.full, &vib, &e)) {
        fprintf(stderr, "shockopt psd: %s\n", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    psd_levels_t lv;
    sim_stats_t st;
    if (vibration_levels(vib, c, &d, &lv, v.full ? &full : NULL, &st, &e)) {
        fprintf(stderr, "shockopt psd: design %s failed: %s\n", label, e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (!(f = open_out(v.out, "psd"))) {
        rc = EXIT_USAGE;
        goto cleanup;
    }
    if (v.full) {
        fprintf(f, "frequency_Hz,psd_m2_per_s4_Hz,level_dB\n");
        for (int k = 0; k < full.nbins; k++) {
            csv_put_double(f, full.freq[k]);
            fputc(',', f);
            csv_put_double(f, full.psd[k]);
            fputc(',', f);
            csv_put_double(f, 10 * log10(fmax(full.psd[k], 1e-300)));
            fputc('\n', f);
        }
    } else {
        const psd_levels_t *t = vibration_target(vib);
        fprintf(f, "frequency_Hz,level_dB,target_dB\n");
        for (int i = 0; i < lv.n; i++) {
            csv_put_double(f, lv.freq[i]);
            fputc(',', f);
            csv_put_double(f, lv.db[i]);
            fputc(',', f);
            csv_put_double(f, t->db[i]);
            fputc('\n', f);
        }
        fprintf(stderr, "eps_PSD = %.6g\n", vibration_objective(c, &lv, t));
    }
    print_stats(stderr, "psd", &st);
cleanup:
    if (f && f != stdout)
        fclose(f);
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

/* Sine stroke with peak velocity vmax: force at the last cycle's x = 0 crossings. */
static int dyno_point(const case_t *c, const design_t *d, const vib_opts_t *v, double vmax,
                      dyno_point_t *p, FILE *loops, err_t *e)
{
    sim_options_t o;
    simulate_default_options(c, SIM_DYNO, &o);
    o.dyno_frequency = v->freq > 0 ? v->freq : vmax / (2 * M_PI * v->stroke);
    o.dyno_amplitude = vmax / (2 * M_PI * o.dyno_frequency);
    o.out_rate = 400.0 * o.dyno_frequency; /* 400 samples per cycle */
    o.t_end = v->cycles / o.dyno_frequency;
    o.t_record = (v->cycles - 1) / o.dyno_frequency;
    sim_result_t r;
    int rc = simulate_run(c, d, &o, &r, e);
    if (rc) {
        sim_result_free(&r);
        return rc;
    }
    double comp = c->damper.gas_force_compensation ? r.static_force : 0.0;
    /* samples 0 and 200 of the last cycle are the x = 0 crossings: rebound then compression */
    p->velocity = vmax;
    p->force[DIR_REBOUND] = r.force[0] - comp;
    p->force[DIR_COMPRESSION] = r.force[r.n / 2] - comp;
    if (loops)
        for (int i = 0; i < r.n; i++)
            fprintf(loops, "%.6g,%.6g,%.8g,%.8g,%.8g\n", vmax, o.dyno_frequency,
                    r.extension[i] / MM, r.velocity[i], r.force[i] - comp);
    sim_result_free(&r);
    return SO_OK;
}

static void dyno_usage(FILE *f)
{
    fprintf(f, "usage: shockopt dyno [-c CASE] [--design ...] [--values ...] [--stroke-mm A]\n"
               "                     [--frequency HZ] [--cycles N] [--loops FILE] [--out FILE]\n\n"
               "Run the damper alone on a sinusoidal dyno at each band velocity, as a damper\n"
               "dyno does: stroke amplitude A (default 25 mm) and frequency v / (2 pi A), or a\n"
               "fixed --frequency with the amplitude following.  Writes the force at peak\n"
               "velocity of the last cycle, per direction, beside the quasi-static force (CSV);\n"
               "--loops FILE writes the force-displacement loops (velocity point, frequency,\n"
               "displacement mm, velocity m/s, force N).\n");
}

int cli_dyno(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, "dyno", dyno_usage, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    damper_t *dm = NULL;
    err_t e = {0};
    design_t d;
    char label[256];
    FILE *f = NULL, *loops = NULL;
    if (!c)
        return EXIT_RUN;
    if ((rc = load_case_design(&v, c, &d, label, sizeof label)))
        goto cleanup;
    if (!(f = open_out(v.out, "dyno")) || (v.loops && !(loops = open_out(v.loops, "dyno")))) {
        rc = EXIT_USAGE;
        goto cleanup;
    }
    if (damper_create(c, &d, &dm, &e)) {
        fprintf(stderr, "shockopt dyno: %s\n", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    if (loops)
        fprintf(loops, "velocity_point_m_per_s,frequency_Hz,displacement_mm,velocity_m_per_s,"
                       "force_N\n");
    fprintf(f, "velocity_m_per_s,rebound_force_N,rebound_quasi_static_N,compression_force_N,"
               "compression_quasi_static_N\n");
    /* the union of both bands' velocities */
    double vel[2 * CASE_MAX_BAND_ROWS];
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
    for (int i = 0; i < nv; i++) {
        dyno_point_t p;
        if (dyno_point(c, &d, &v, vel[i], &p, loops, &e)) {
            fprintf(stderr, "shockopt dyno: %s at %g m/s: %s\n", label, vel[i], e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        damper_point_t qr, qc;
        if (damper_quasi_static(dm, vel[i], &qr, &e) || damper_quasi_static(dm, -vel[i], &qc, &e)) {
            fprintf(stderr, "shockopt dyno: %s\n", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        fprintf(f, "%.6g,%.8g,%.8g,%.8g,%.8g\n", vel[i], p.force[DIR_REBOUND], qr.force,
                p.force[DIR_COMPRESSION], qc.force);
    }
cleanup:
    if (f && f != stdout)
        fclose(f);
    if (loops && loops != stdout)
        fclose(loops);
    damper_free(dm);
    free(c);
    return rc;
}

/* ------------------------------------------------------------- compare */

static void compare_usage(FILE *f)
{
    fprintf(f, "usage: shockopt compare --measured FILE.csv [--kind force|psd] [-c CASE]\n"
               "                        [--design ...] [--values ...]\n\n"
               "Compare the model with a measurement, as the paper's Table 8 and Fig. 14 do:\n"
               "  force: FILE has velocity_m_per_s, force_N (signed: rebound > 0); the model is\n"
               "         the quasi-static characteristic at the same velocities;\n"
               "  psd:   FILE has frequency_Hz, level_dB; the model is the rod-acceleration\n"
               "         spectrum (A_f averaged over +- band_halfwidth_Hz around each frequency).\n"
               "Prints the error per point, the percentage fit 100 (1 - |y - m| / |y - mean(y)|)\n"
               "(normalized RMS, as MATLAB's compare) and the correlation coefficient.\n"
               "The kind defaults to psd when the first column looks like frequencies > 20.\n");
}

/* max - min of v[0..n) */
static double spread(const double *v, int n)
{
    double lo = v[0], hi = v[0];
    for (int i = 1; i < n; i++) {
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
    }
    return hi - lo;
}

int cli_compare(int argc, char **argv)
{
    vib_opts_t v;
    int rc = parse(argc, argv, "compare", compare_usage, &v);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    if (!v.measured) {
        fprintf(stderr, "shockopt compare: --measured FILE is required\n");
        return EXIT_USAGE;
    }
    enum { MAXP = 8192 };
    case_t *c = malloc(sizeof *c);
    double *x = malloc(sizeof(double) * MAXP), *y = malloc(sizeof(double) * MAXP);
    double *m = calloc(MAXP, sizeof(double));
    damper_t *dm = NULL;
    vibration_t *vib = NULL;
    spectrum_t full = {0};
    err_t e = {0};
    design_t d;
    char label[256];
    int n = 0;
    if (!c || !x || !y || !m) {
        rc = EXIT_RUN;
        goto cleanup;
    }
    if ((rc = load_case_design(&v, c, &d, label, sizeof label)))
        goto cleanup;
    double *cols[2] = {x, y};
    if (csv_read_table(v.measured, 2, cols, MAXP, &n, &e)) {
        fprintf(stderr, "shockopt compare: %s\n", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    /* the fit divides by the spread of the measurement, the correlation by
     * both spreads: one row or a constant column has neither */
    if (n < 2 || spread(y, n) == 0) {
        fprintf(stderr,
                "shockopt compare: %s: %s: fit and correlation need at least 2 rows with "
                "different measured values\n",
                v.measured, n < 2 ? (n ? "one row" : "no rows") : "every measured value is equal");
        rc = EXIT_USAGE;
        goto cleanup;
    }
    bool psd = v.kind ? !strcmp(v.kind, "psd") : x[0] > 20.0;
    if (v.kind && strcmp(v.kind, "psd") && strcmp(v.kind, "force")) {
        fprintf(stderr, "shockopt compare: --kind must be force or psd\n");
        rc = EXIT_USAGE;
        goto cleanup;
    }
    if (psd) {
        if (vibration_create(c, false, &vib, &e)) {
            fprintf(stderr, "shockopt compare: %s\n", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        psd_levels_t lv;
        if (vibration_levels(vib, c, &d, &lv, &full, NULL, &e)) {
            fprintf(stderr, "shockopt compare: %s\n", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        for (int i = 0; i < n; i++) {
            double sum = 0;
            int cnt = 0;
            for (int k = 0; k < full.nbins; k++)
                if (fabs(full.freq[k] - x[i]) <= c->spectrum.band_halfwidth + 1e-9) {
                    sum += full.psd[k];
                    cnt++;
                }
            if (!cnt) {
                fprintf(stderr, "shockopt compare: %s: %g Hz is outside the spectrum\n", v.measured,
                        x[i]);
                rc = EXIT_USAGE;
                goto cleanup;
            }
            m[i] = 10 * log10(fmax(sum / cnt, 1e-300));
        }
    } else {
        if (damper_create(c, &d, &dm, &e)) {
            fprintf(stderr, "shockopt compare: %s\n", e.msg);
            rc = EXIT_USAGE;
            goto cleanup;
        }
        for (int i = 0; i < n; i++) {
            damper_point_t p;
            if (damper_quasi_static(dm, x[i], &p, &e)) {
                fprintf(stderr, "shockopt compare: %s\n", e.msg);
                rc = EXIT_RUN;
                goto cleanup;
            }
            m[i] = p.force;
        }
    }
    if (spread(m, n) == 0) {
        fprintf(stderr,
                "shockopt compare: %s: the model gives %g at every point: no correlation to "
                "report (measure at different %s)\n",
                v.measured, m[0], psd ? "frequencies" : "velocities");
        rc = EXIT_USAGE;
        goto cleanup;
    }
    double my = 0, mm = 0;
    for (int i = 0; i < n; i++) {
        my += y[i];
        mm += m[i];
    }
    my /= n;
    mm /= n;
    double se = 0, sv = 0, sxy = 0, sxx = 0, syy = 0;
    printf("%s,measured,model,error,error_pct\n", psd ? "frequency_Hz" : "velocity_m_per_s");
    for (int i = 0; i < n; i++) {
        double err = m[i] - y[i];
        se += err * err;
        sv += (y[i] - my) * (y[i] - my);
        sxy += (y[i] - my) * (m[i] - mm);
        sxx += (m[i] - mm) * (m[i] - mm);
        syy += (y[i] - my) * (y[i] - my);
        printf("%.8g,%.8g,%.8g,%.6g,%.6g\n", x[i], y[i], m[i], err,
               y[i] != 0 ? 100 * err / fabs(y[i]) : NAN);
    }
    double fit = sv > 0 ? 100.0 * (1.0 - sqrt(se / sv)) : (se == 0 ? 100.0 : -INFINITY);
    double corr = sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : NAN;
    printf("# design %s vs %s (%s, %d points): fit %.4f %%, correlation %.6f, rms error %.6g "
           "%s\n",
           label, v.measured, psd ? "spectrum" : "force-velocity", n, fit, corr, sqrt(se / n),
           psd ? "dB" : "N");
cleanup:
    spectrum_free(&full);
    vibration_free(vib);
    damper_free(dm);
    free(c);
    free(x);
    free(y);
    free(m);
    return rc;
}
