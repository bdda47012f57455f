/* shockopt robust, sensitivity: a design under manufacturing scatter
 * (study/robust; the case's tolerances group). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "cli.h"
#include "cli_progress.h"
#include "robust.h"
#include "units.h"

typedef struct {
    const char *case_path, *design, *values, *out;
    long samples, boots, threads, seed;
    int csv, quiet;
    const char *cmd;
    cli_sets_t sets;
} robust_args_t;

#define ROBUST_COMMON                                                                              \
    {&cli_opt_case, CLI_AT(robust_args_t, case_path)},                                             \
        {&cli_opt_design, CLI_AT(robust_args_t, design)},                                          \
    {                                                                                              \
        &cli_opt_values, CLI_AT(robust_args_t, values)                                             \
    }

static const cli_use_t robust_options[] = {
    ROBUST_COMMON,
    {&cli_opt_samples, CLI_AT(robust_args_t, samples),
     .help = "Monte Carlo samples (default 10000)"},
    {&cli_opt_seed, CLI_AT(robust_args_t, seed), .help = "random seed (default 1)"},
    {&cli_opt_threads, CLI_AT(robust_args_t, threads),
     .help = "worker threads (0: all cores); threads give identical results for a seed"},
    {&cli_opt_csv, CLI_AT(robust_args_t, csv), .help = "per band point as CSV"},
    {&cli_opt_set, CLI_AT(robust_args_t, sets)},
    {&cli_opt_out, CLI_AT(robust_args_t, out)},
    {&cli_opt_quiet, CLI_AT(robust_args_t, quiet)},
    {.opt = NULL}};

static const cli_option_t opt_boot = {.type = CLI_INT,
                                      .name = "boot",
                                      .argh = "B",
                                      .help = "bootstrap resamples (default 200)",
                                      .i = {0, 100000000}};
static const cli_use_t sensitivity_options[] = {
    ROBUST_COMMON,
    {&cli_opt_samples, CLI_AT(robust_args_t, samples), .help = "base samples (default 1024)"},
    {&cli_opt_seed, CLI_AT(robust_args_t, seed), .help = "random seed (default 1)"},
    {&cli_opt_threads, CLI_AT(robust_args_t, threads)},
    {&opt_boot, CLI_AT(robust_args_t, boots)},
    {&cli_opt_csv, CLI_AT(robust_args_t, csv), .help = "the indices as CSV"},
    {&cli_opt_set, CLI_AT(robust_args_t, sets)},
    {&cli_opt_out, CLI_AT(robust_args_t, out)},
    {.opt = NULL}};

static int parse_args(int argc, char **argv, const cli_command_t *cmd, robust_args_t *a)
{
    a->cmd = cmd->name;
    return cli_parse(cmd, argc, argv, a, NULL);
}

static int load(const robust_args_t *a, case_t *c, design_t *d, char *label, size_t n)
{
    int rc = cli_load_case_set(a->cmd, a->case_path, &a->sets, c);
    if (rc)
        return rc;
    int level[CASE_NVARS];
    bool have;
    return cli_pick_design_ex(a->cmd, c, a->design, a->values, d, level, &have, label, n);
}

static const char *scatter_name(int dist)
{
    static const char *const names[] = {"normal", "uniform", "lognormal", "truncated_normal"};
    return dist >= 0 && dist < 4 ? names[dist] : "?";
}

/* The preload's scatter below zero, stated and counted per valve (a preload
 * cannot be negative: normal and uniform draws below 0 are taken as 0, a
 * truncated normal cuts that mass off, a lognormal has none). */
static void report_preload(FILE *out, const case_t *c, const robust_result_t *r)
{
    const scatter_t *s = &c->tolerances.p[TOL_PRELOAD];
    if (!(s->spread > 0))
        return;
    fprintf(out, "  preload %s, spread %.3g um:", scatter_name(s->dist), s->spread / UM);
    for (int k = 0; k < DIR_COUNT; k++) {
        fprintf(out, "%s %s %.3g um ", k ? ";" : "", direction_name((direction_t)k),
                c->valve[k].preload / UM);
        if (s->dist == SCATTER_LOGNORMAL)
            fprintf(out, "(never below 0)");
        else if (s->dist == SCATTER_TRUNCATED_NORMAL)
            fprintf(out, "(truncated at 0: %.1f %% of the normal cut off)",
                    100 * r->preload_below_zero[k]);
        else
            fprintf(out, "(P(< 0) %.1f %%: %ld of %ld samples taken as 0)",
                    100 * r->preload_below_zero[k], r->preload_clipped[k], r->samples);
    }
    fputc('\n', out);
}

/* The '#' lines that say what made the CSV (cli_csv_header). */
static void csv_header(FILE *out, const cli_command_t *cmd, const robust_args_t *a, const case_t *c,
                       const char *label, int argc, char **argv)
{
    char settings[CLI_SETTINGS_LEN];
    cli_settings(cmd, argc, argv, settings, sizeof settings);
    dp_records_about_write(out,
                           &(dp_records_about_t){a->cmd, a->case_path, c, label, (long long)a->seed,
                                                 settings, NULL, 0},
                           NULL);
}

/* Comma and a number as every CSV writes it (csv_format_double). */
static void put(FILE *out, double v)
{
    fputc(',', out);
    cli_put_num(out, v);
}

/* --csv: a row per band point, with the design's yield, its SE and Wilson
 * interval, the P95 stress and the P5 life on every row (a '#' line alone,
 * at 6 digits, was dropped by `pd.read_csv(comment='#')`: found by review),
 * and the preload as a '#' line. */
static void write_csv(FILE *out, const robust_args_t *a, const case_t *c, const char *label,
                      const robust_result_t *r, int argc, char **argv)
{
    csv_header(out, &cli_cmd_robust, a, c, label, argc, argv);
    fprintf(out, "direction,velocity_m_per_s,min_N,max_N,f_p5_N,f_p50_N,f_p95_N,p_out,yield,"
                 "yield_se,yield_lo95,yield_hi95,stress_p95_MPa,life_p5_cycles,samples,failed\n");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int b = 0; b < r->n_band[k]; b++) {
            const band_row_t *row = &c->band[k].row[b];
            fputs(direction_name((direction_t)k), out);
            const double v[] = {row->velocity,  row->fmin,          row->fmax,
                                r->f_p5[k][b],  r->f_p50[k][b],     r->f_p95[k][b],
                                r->p_out[k][b], r->yield,           r->yield_se,
                                r->yield_lo,    r->yield_hi,        r->stress_p95 / MPA,
                                r->life_p5,     (double)r->samples, (double)r->failed};
            for (size_t q = 0; q < sizeof v / sizeof v[0]; q++)
                put(out, v[q]);
            fputc('\n', out);
        }
    char y[CLI_NUM_LEN], se[CLI_NUM_LEN], st[CLI_NUM_LEN], lf[CLI_NUM_LEN], lo[CLI_NUM_LEN],
        hi[CLI_NUM_LEN];
    fprintf(out,
            "# yield %s, se %s, samples %ld, failed %ld, stress_p95_MPa %s, life_p5 %s, "
            "yield_lo95 %s, yield_hi95 %s\n",
            cli_num(y, r->yield), cli_num(se, r->yield_se), r->samples, r->failed,
            cli_num(st, r->stress_p95 / MPA), cli_num(lf, r->life_p5), cli_num(lo, r->yield_lo),
            cli_num(hi, r->yield_hi));
    fprintf(out,
            "# preload %s: below 0 with probability rebound %.6g, compression %.6g; "
            "samples taken as 0: rebound %ld, compression %ld\n",
            scatter_name(c->tolerances.p[TOL_PRELOAD].dist), r->preload_below_zero[DIR_REBOUND],
            r->preload_below_zero[DIR_COMPRESSION], r->preload_clipped[DIR_REBOUND],
            r->preload_clipped[DIR_COMPRESSION]);
}

/* The text report: yield, preload, a row per band point, stress and life. */
static void write_text(FILE *out, const robust_args_t *a, const case_t *c, const char *label,
                       const robust_result_t *r)
{
    fprintf(out, "design %s under scatter: %ld samples (seed %ld), %ld failed\n", label, r->samples,
            a->seed, r->failed);
    fprintf(out,
            "  yield %.1f %% +- %.1f %% (SE; 95 %% interval %.1f-%.1f %%; all band points "
            "inside)\n",
            100 * r->yield, 100 * r->yield_se, 100 * r->yield_lo, 100 * r->yield_hi);
    report_preload(out, c, r);
    fprintf(out, "  %-11s %7s %8s %8s %8s %8s %8s %7s\n", "direction", "v m/s", "min N", "max N",
            "P5 N", "P50 N", "P95 N", "P(out)");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int b = 0; b < r->n_band[k]; b++) {
            const band_row_t *row = &c->band[k].row[b];
            fprintf(out, "  %-11s %7.3f %8.1f %8.1f %8.1f %8.1f %8.1f %6.1f%%%s\n",
                    direction_name((direction_t)k), row->velocity, row->fmin, row->fmax,
                    r->f_p5[k][b], r->f_p50[k][b], r->f_p95[k][b], 100 * r->p_out[k][b],
                    k == r->worst_dir && b == r->worst_row ? "  <- worst" : "");
        }
    fprintf(out, "  critical stress P95 %.1f MPa (limit %.0f), fatigue life P5 ",
            r->stress_p95 / MPA, c->constraints.max_stress / MPA);
    if (isinf(r->life_p5))
        fprintf(out, "infinite (below the endurance limit)\n");
    else
        fprintf(out, "%.3g cycles\n", r->life_p5);
}

static void progress_step(void *arg)
{
    cli_progress_step(arg);
}

int cli_robust(int argc, char **argv)
{
    robust_args_t a = {.samples = 10000, .seed = 1};
    int rc = parse_args(argc, argv, &cli_cmd_robust, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    cli_out_t w = {0};
    case_t *c = malloc(sizeof *c);
    if (!c)
        return cli_error("robust", "out of memory"), EXIT_RUN;
    design_t d;
    char label[128];
    if ((rc = load(&a, c, &d, label, sizeof label)))
        goto done;
    robust_options_t o = {a.samples, (uint64_t)a.seed, (int)a.threads};
    robust_result_t r;
    err_t e = {0};
    cli_progress_t pr; /* the samples, as sweep's points */
    if (cli_progress_init(&pr, "robust", "samples", a.samples, a.quiet)) {
        rc = EXIT_RUN;
        goto done;
    }
    int failed = robust_run_progress(c, &d, &o, progress_step, &pr, &r, &e);
    cli_progress_end(&pr);
    if (failed) {
        fprintf(stderr, "shockopt robust: %s\n", e.msg);
        rc = e.code;
        goto done;
    }
    /* opened when there is something to write */
    if ((rc = cli_out_open(&w, a.out, a.cmd)))
        goto done;
    if (a.csv)
        write_csv(w.f, &a, c, label, &r, argc, argv);
    else
        write_text(w.f, &a, c, label, &r);
    rc = cli_out_close(&w, true);
done:
    cli_out_close(&w, false);
    free(c);
    return rc;
}

static const char *output_name(const case_t *c, int o, char *buf, size_t n)
{
    if (o == 0)
        return "eps_df";
    if (o == 1)
        return "critical_stress";
    o -= 2;
    int k = o < c->band[DIR_REBOUND].n ? DIR_REBOUND : DIR_COMPRESSION;
    int b = k == DIR_REBOUND ? o : o - c->band[DIR_REBOUND].n;
    snprintf(buf, n, "F_%s@%g", direction_name((direction_t)k), c->band[k].row[b].velocity);
    return buf;
}

int cli_sensitivity(int argc, char **argv)
{
    robust_args_t a = {.samples = 1024, .boots = 200, .seed = 1};
    int rc = parse_args(argc, argv, &cli_cmd_sensitivity, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    cli_out_t o = {0};
    case_t *c = malloc(sizeof *c);
    double *buf = NULL;
    if (!c)
        return cli_error("sensitivity", "out of memory"), EXIT_RUN;
    design_t d;
    char label[128];
    if ((rc = load(&a, c, &d, label, sizeof label)))
        goto done;
    int k = robust_param_count(), ny = robust_damper_outputs(c);
    size_t kn = (size_t)k * (size_t)ny;
    buf = malloc(sizeof(double) * kn * 7);
    if (!buf) {
        rc = EXIT_RUN;
        goto done;
    }
    double *s1 = buf, *st = buf + kn, *l1 = buf + 2 * kn, *h1 = buf + 3 * kn, *lt = buf + 4 * kn,
           *ht = buf + 5 * kn, *el = buf + 6 * kn;
    robust_damper_t m = {c, &d};
    sobol_options_t so = {k, ny, a.samples, (int)a.boots, (uint64_t)a.seed, (int)a.threads};
    err_t e = {0};
    if (robust_sobol(robust_damper_model, &m, &so, s1, st, l1, h1, lt, ht, &e) ||
        robust_elasticities(c, &d, 1e-3, el, &e)) {
        fprintf(stderr, "shockopt sensitivity: %s\n", e.msg);
        rc = e.code;
        goto done;
    }
    if ((rc = cli_out_open(&o, a.out, a.cmd)))
        goto done;
    FILE *out = o.f;
    char nb[64];
    if (a.csv) {
        csv_header(out, &cli_cmd_sensitivity, &a, c, label, argc, argv);
        fprintf(out, "output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,elasticity\n");
    }
    for (int o = 0; o < ny; o++) {
        const char *on = output_name(c, o, nb, sizeof nb);
        if (!a.csv)
            fprintf(out, "%s (design %s, %ld base samples)\n  %-26s %18s %18s %10s\n", on, label,
                    a.samples, "parameter", "S1 [95% CI]", "ST [95% CI]", "d ln/d ln");
        for (int j = 0; j < k; j++) {
            size_t i = (size_t)j * (size_t)ny + (size_t)o;
            if (a.csv) {
                fprintf(out, "%s,%s", on, robust_param_name(j));
                const double v[] = {s1[i], l1[i], h1[i], st[i], lt[i], ht[i], el[i]};
                for (size_t q = 0; q < sizeof v / sizeof v[0]; q++)
                    put(out, v[q]);
                fputc('\n', out);
            } else if (st[i] > 0.005 || fabs(el[i]) > 0.01 || (isnan(el[i]) && st[i] > 0)) {
                fprintf(out, "  %-26s %5.3f [%5.3f %5.3f] %5.3f [%5.3f %5.3f] ",
                        robust_param_name(j), s1[i], l1[i], h1[i], st[i], lt[i], ht[i]);
                if (isnan(el[i])) /* robust_elasticities: a kink at nominal (or p = 0) */
                    fprintf(out, "%10s\n", "n/a");
                else
                    fprintf(out, "%10.3f\n", el[i]);
            }
        }
        if (!a.csv)
            fprintf(out, "\n");
    }
    rc = cli_out_close(&o, true);
done:
    cli_out_close(&o, false);
    free(buf);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_robust = {
    .name = "robust",
    .summary = "yield and force percentiles under manufacturing scatter",
    .run = cli_robust,
    .about = "Monte Carlo over the case's tolerances (each disc's thickness, preload, port\n"
             "and bleed areas, radii, gas pressure, oil temperature) on the quasi-static\n"
             "model: yield (all band points inside) with its standard error, per band point\n"
             "P5/P50/P95 force and the probability of being out, P95 critical stress, P5\n"
             "fatigue life.  Threads give identical results for a seed.\n",
    .options = robust_options};

const cli_command_t cli_cmd_sensitivity = {
    .name = "sensitivity",
    .summary = "Sobol indices and elasticities w.r.t. the scatter",
    .run = cli_sensitivity,
    .about = "Variance-based sensitivity of eps_DF, the critical stress and each band force\n"
             "to the scatter parameters: Sobol first-order (S1, Saltelli 2010) and total (ST,\n"
             "Jansen) indices with 95 % bootstrap intervals, on a scrambled Sobol sequence\n"
             "(cost N (k + 2) evaluations, k = 14 parameters); and the one-at-a-time\n"
             "elasticities d ln y / d ln p at nominal.\n",
    .options = sensitivity_options};
