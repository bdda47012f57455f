/* shockopt eval, shockopt curves */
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
#include "evaluate.h"
#include "vibration.h"

int cli_load_case(const char *path, case_t *c)
{
    err_t e = {0};
    if (case_io_load(path, c, &e) != SO_OK) {
        fprintf(stderr, "shockopt: %s\n", e.msg);
        return e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_pick_design(const case_t *c, const char *levels_opt, const char *values_opt, design_t *d,
                    int level[CASE_NVARS], bool *have_levels, char *label, size_t label_len)
{
    err_t e = {0};
    int ref = case_find_design(c, c->reference_design);
    memcpy(level, c->design[ref].level, sizeof c->design[ref].level);
    *have_levels = true;
    snprintf(label, label_len, "%s", c->design[ref].name);
    if (levels_opt) {
        int k = case_find_design(c, levels_opt); /* a design name is accepted too */
        if (k >= 0) {
            memcpy(level, c->design[k].level, sizeof c->design[k].level);
            snprintf(label, label_len, "%s", c->design[k].name);
        } else if (case_parse_levels(c, levels_opt, level, &e) != SO_OK) {
            fprintf(stderr, "shockopt: %s\n", e.msg);
            return EXIT_USAGE;
        } else {
            snprintf(label, label_len, "[%s]", levels_opt);
        }
    }
    if (case_design_from_levels(c, level, d, &e) != SO_OK) {
        fprintf(stderr, "shockopt: %s\n", e.msg);
        return EXIT_USAGE;
    }
    if (values_opt) {
        if (case_parse_values(values_opt, d, &e) != SO_OK) {
            fprintf(stderr, "shockopt: %s\n", e.msg);
            return EXIT_USAGE;
        }
        *have_levels = false;
        snprintf(label, label_len, "values %s", values_opt);
    }
    return EXIT_OK;
}

static const char *df_mode_name(df_mode_t m)
{
    return m == DF_MEAN_ABS ? "mean_abs" : "signed_mean";
}

static const char *combine_name(combine_t c)
{
    return c == COMBINE_MAX ? "max" : "mean";
}

static int total_discs(const design_t *d)
{
    return d->discs[0] + d->discs[1];
}

static int distinct_thickness(const design_t *d)
{
    return d->thickness[0] == d->thickness[1] ? 1 : 2;
}

static void print_life(FILE *f, double life)
{
    if (isinf(life))
        fprintf(f, "infinite (at or below the endurance limit)");
    else
        fprintf(f, "%.3g cycles", life);
}

/* The vibration part of an evaluation (eq. 13). */
typedef struct {
    bool wanted, ok;
    double eps;
    sim_stats_t stats;
    char error[1024];
} psd_part_t;

static void report_psd_text(const case_t *c, const psd_part_t *p)
{
    const objective_params_t *o = &c->objectives;
    if (!p->wanted) {
        printf("  eps_PSD: not computed (--no-psd)\n");
        return;
    }
    if (!p->ok) {
        printf("  eps_PSD: FAILED: %s\n", p->error);
        return;
    }
    printf("  eps_PSD = %.6g   (eq. 13, %g-%g Hz step %g, tol %g dB, alpha %g, / %s, target %s)\n",
           p->eps, o->psd_f_lo, o->psd_f_hi, o->psd_f_step, o->psd_tol, o->psd_alpha,
           o->psd_norm == PSD_NORM_POINTS ? "points" : "span (b - a)",
           o->psd_target == PSD_TARGET_FILE ? o->psd_target_file : "baseline spectrum + offset");
    printf("  solver: %.3g s simulated, %ld steps, %ld right-hand sides (+%ld for Jacobians), "
           "%ld error-test / %ld convergence failures, %.3g s CPU\n",
           p->stats.simulated, p->stats.steps, p->stats.rhs_evals, p->stats.lin_rhs_evals,
           p->stats.err_test_fails, p->stats.conv_fails, p->stats.wall);
}

static void report_text(const case_t *c, const char *case_name, const char *label, const int *level,
                        bool have_levels, const eval_qs_t *r, const psd_part_t *psd)
{
    const design_t *d = &r->design;
    const objective_params_t *o = &c->objectives;
    printf("shockopt eval: case %s, design %s", case_name, label);
    if (have_levels)
        printf(" = [%d %d %d %d %d %d]", level[0], level[1], level[2], level[3], level[4],
               level[5]);
    printf("\n  compression stack %d x %.3g mm, rebound stack %d x %.3g mm, top mount s_F %.3g, "
           "s_x %.3g\n  %d discs in all, %d distinct thickness%s\n\n",
           d->discs[DIR_COMPRESSION], d->thickness[DIR_COMPRESSION] / MM, d->discs[DIR_REBOUND],
           d->thickness[DIR_REBOUND] / MM, d->force_factor, d->displacement_factor, total_discs(d),
           distinct_thickness(d), distinct_thickness(d) > 1 ? "es" : "");

    printf("Damping force%s against the tolerance bands (magnitudes)\n",
           c->damper.gas_force_compensation ? " (gas force compensated)" : "");
    printf("  %-12s %8s %9s %9s %9s %9s %8s  %s\n", "direction", "v [m/s]", "F [N]", "min [N]",
           "nom [N]", "max [N]", "dev [%]", "in band");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_band[k]; i++) {
            const band_row_t *b = &c->band[k].row[i];
            printf("  %-12s %8.3f %9.1f %9.1f %9.1f %9.1f %+8.2f  %s\n",
                   direction_name((direction_t)k), b->velocity, r->band_force[k][i], b->fmin,
                   b->fnom, b->fmax, r->deviation_pct[k][i], r->in_band[k][i] ? "yes" : "NO");
        }
    printf("\nDisc stress (critical = thickest disc of each stack)\n");
    printf("  %-12s %8s %13s %10s\n", "valve", "v [m/s]", "sigma [MPa]", "lift [mm]");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_stress_v; i++)
            printf("  %-12s %8.3f %13.1f %10.4f\n", direction_name((direction_t)k),
                   o->stress_velocity[i], r->stress[k][i] / MPA, r->lift[k][i] / MM);
    printf("\nCritical stress: %.1f MPa, %s valve, %.3g mm disc; fatigue life ",
           r->critical_stress / MPA, direction_name(r->critical_valve), r->critical_thickness / MM);
    print_life(stdout, r->life);
    printf("\n\nObjectives\n");
    printf("  eps_DF = %.6g   (eq. 11-12, %s, alpha %g, %s of rebound %.6g and compression "
           "%.6g)\n",
           r->eps_df, df_mode_name(o->df_mode), o->df_alpha, combine_name(o->df_combine),
           r->eps_df_dir[DIR_REBOUND], r->eps_df_dir[DIR_COMPRESSION]);
    printf("  eps_S  = %.6g   (eq. 14, alpha %g, tol %g MPa, ref %g MPa, %s of rebound %.6g "
           "and compression %.6g)\n",
           r->eps_s, o->stress_alpha, o->stress_tol / MPA, o->stress_ref / MPA,
           combine_name(o->stress_combine), r->eps_s_valve[DIR_REBOUND],
           r->eps_s_valve[DIR_COMPRESSION]);
    report_psd_text(c, psd);
    printf("\nConstraints\n");
    int npts = r->n_band[0] + r->n_band[1];
    printf("  forces in band:  %d of %d points%s%s\n", npts - r->n_out_of_band, npts,
           r->n_out_of_band ? " -- VIOLATED" : " -- ok",
           c->constraints.force_in_band ? "" : " (not enforced)");
    printf("  critical stress: %.1f MPa <= %.1f MPa -- %s\n", r->critical_stress / MPA,
           c->constraints.max_stress / MPA, r->stress_excess <= 0 ? "ok" : "VIOLATED");
    for (int k = 0; k < DIR_COUNT; k++)
        if (r->min_chamber_pressure[k] < 1.0 * BAR)
            printf("  warning: %s: a chamber pressure falls to %.2f bar (cavitation risk)\n",
                   direction_name((direction_t)k), r->min_chamber_pressure[k] / BAR);
    bool psd_ok = !psd->wanted || !psd->ok || c->constraints.max_psd_error <= 0 ||
                  psd->eps <= c->constraints.max_psd_error;
    if (psd->wanted && psd->ok && c->constraints.max_psd_error > 0)
        printf("  eps_PSD: %.4g <= %.4g -- %s\n", psd->eps, c->constraints.max_psd_error,
               psd_ok ? "ok" : "VIOLATED");
    printf("  design is %s\n", r->feasible && psd_ok ? "FEASIBLE" : "INFEASIBLE");
}

static void csv_row(const char *section, const char *dir, double v, const char *qty, double value,
                    const char *unit, const band_row_t *b, int in_band, double dev)
{
    printf("%s,%s,", section, dir);
    if (isfinite(v))
        csv_put_double(stdout, v);
    printf(",%s,", qty);
    if (isinf(value))
        printf("inf");
    else
        csv_put_double(stdout, value);
    printf(",%s,", unit);
    if (b) {
        csv_put_double(stdout, b->fmin);
        putchar(',');
        csv_put_double(stdout, b->fnom);
        putchar(',');
        csv_put_double(stdout, b->fmax);
        printf(",%d,", in_band);
        csv_put_double(stdout, dev);
    } else {
        printf(",,,,");
    }
    putchar('\n');
}

static void report_csv(const case_t *c, const eval_qs_t *r, const psd_part_t *psd)
{
    printf("section,direction,velocity_m_per_s,quantity,value,unit,min,nominal,max,in_band,"
           "deviation_pct\n");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_band[k]; i++) {
            const band_row_t *b = &c->band[k].row[i];
            csv_row("band", direction_name((direction_t)k), b->velocity, "force",
                    r->band_force[k][i], "N", b, r->in_band[k][i], r->deviation_pct[k][i]);
        }
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_stress_v; i++) {
            double v = c->objectives.stress_velocity[i];
            csv_row("stress", direction_name((direction_t)k), v, "stress", r->stress[k][i] / MPA,
                    "MPa", NULL, 0, 0);
            csv_row("stress", direction_name((direction_t)k), v, "lift", r->lift[k][i] / MM, "mm",
                    NULL, 0, 0);
        }
    for (int k = 0; k < DIR_COUNT; k++) {
        csv_row("objective", direction_name((direction_t)k), NAN, "eps_df", r->eps_df_dir[k], "-",
                NULL, 0, 0);
        csv_row("objective", direction_name((direction_t)k), NAN, "eps_s", r->eps_s_valve[k], "-",
                NULL, 0, 0);
    }
    csv_row("objective", "", NAN, "eps_df", r->eps_df, "-", NULL, 0, 0);
    csv_row("objective", "", NAN, "eps_s", r->eps_s, "-", NULL, 0, 0);
    if (psd->wanted && psd->ok) {
        csv_row("objective", "", NAN, "eps_psd", psd->eps, "-", NULL, 0, 0);
        csv_row("solver", "", NAN, "simulated", psd->stats.simulated, "s", NULL, 0, 0);
        csv_row("solver", "", NAN, "steps", (double)psd->stats.steps, "-", NULL, 0, 0);
        csv_row("solver", "", NAN, "rhs_evals", (double)psd->stats.rhs_evals, "-", NULL, 0, 0);
        csv_row("solver", "", NAN, "err_test_fails", (double)psd->stats.err_test_fails, "-", NULL,
                0, 0);
        csv_row("solver", "", NAN, "conv_fails", (double)psd->stats.conv_fails, "-", NULL, 0, 0);
    }
    csv_row("summary", direction_name(r->critical_valve), NAN, "critical_stress",
            r->critical_stress / MPA, "MPa", NULL, 0, 0);
    csv_row("summary", direction_name(r->critical_valve), NAN, "fatigue_life", r->life, "cycles",
            NULL, 0, 0);
    csv_row("constraint", "", NAN, "points_out_of_band", r->n_out_of_band, "-", NULL, 0, 0);
    csv_row("constraint", "", NAN, "band_violation", r->band_violation, "-", NULL, 0, 0);
    csv_row("constraint", "", NAN, "stress_excess", r->stress_excess, "-", NULL, 0, 0);
    csv_row("constraint", "", NAN, "feasible", r->feasible, "-", NULL, 0, 0);
}

static void eval_usage(FILE *f)
{
    fprintf(f,
            "usage: shockopt eval [-c CASE] [--design L1,..,L6 | --design NAME] [--values "
            "K=V,...] [--csv]\n\n"
            "Evaluate one design against the case: the damping force at every band velocity\n"
            "(force, min / nominal / max, inside or not, deviation from nominal), the critical\n"
            "disc stress of each valve at the stress velocities, the fatigue life, eps_DF\n"
            "(eq. 11-12), eps_S (eq. 14) and the constraints.\n\n"
            "  -c, --case FILE     case file (default: the built-in paper case)\n"
            "  -d, --design LEVELS 1-based level indices x1..x6 as in eq. 15, e.g. 3,7,3,4,1,8,\n"
            "                      or the name of a design in the case (e.g. 19)\n"
            "  -v, --values LIST   physical values on top of the design: h_c, h_r (mm), n_c,\n"
            "                      n_r (discs), s_F, s_x, e.g. h_c=0.2,n_c=7,h_r=0.2,n_r=4\n"
            "      --csv           the same data as CSV (tidy: one value per row)\n"
            "      --no-psd        skip eps_PSD (the rig simulations of the design and the\n"
            "                      baseline), for a quick quasi-static check\n"
            "  -h, --help          this text\n\n"
            "Without --design the case's reference_design is used.\n"
            "Exit status: 0 ok (whether or not the design is feasible), 1 the evaluation\n"
            "failed (e.g. the solver: the report still shows the quasi-static part), 2 bad\n"
            "usage or input.\n");
}

int cli_eval(int argc, char **argv)
{
    static const struct option opts[] = {{"case", required_argument, NULL, 'c'},
                                         {"design", required_argument, NULL, 'd'},
                                         {"values", required_argument, NULL, 'v'},
                                         {"csv", no_argument, NULL, 'C'},
                                         {"no-psd", no_argument, NULL, 'P'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    const char *case_path = NULL, *levels = NULL, *values = NULL;
    int csv = 0, no_psd = 0, ch;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:d:v:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'd':
            levels = optarg;
            break;
        case 'v':
            values = optarg;
            break;
        case 'C':
            csv = 1;
            break;
        case 'P':
            no_psd = 1;
            break;
        case 'h':
            eval_usage(stdout);
            return EXIT_OK;
        default:
            eval_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "shockopt eval: unexpected argument '%s'\n", argv[optind]);
        return EXIT_USAGE;
    }
    int rc = EXIT_OK;
    case_t *c = malloc(sizeof *c);
    if (!c)
        return EXIT_RUN;
    if ((rc = cli_load_case(case_path, c)))
        goto cleanup;
    design_t d;
    int level[CASE_NVARS];
    bool have_levels;
    char label[256];
    if ((rc = cli_pick_design(c, levels, values, &d, level, &have_levels, label, sizeof label)))
        goto cleanup;
    eval_qs_t r;
    err_t e = {0};
    if (evaluate_quasi_static(c, &d, &r, &e) != SO_OK) {
        fprintf(stderr, "shockopt eval: design %s failed: %s\n", label, e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    psd_part_t psd = {.wanted = !no_psd};
    if (psd.wanted) {
        vibration_t *vib = NULL;
        err_t pe = {0};
        psd.ok = vibration_create(c, true, &vib, &pe) == SO_OK &&
                 vibration_eps_psd(vib, c, &d, &psd.eps, NULL, &psd.stats, &pe) == SO_OK;
        if (!psd.ok) {
            snprintf(psd.error, sizeof psd.error, "%s", pe.msg);
            fprintf(stderr, "shockopt eval: design %s: eps_PSD failed: %s\n", label, pe.msg);
            rc = pe.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        }
        vibration_free(vib);
    }
    if (csv)
        report_csv(c, &r, &psd);
    else
        report_text(c, case_path ? case_path : "built-in (paper)", label, level, have_levels, &r,
                    &psd);
cleanup:
    free(c);
    return rc;
}

static void curves_usage(FILE *f)
{
    fprintf(f, "usage: shockopt curves [-c CASE] [--design LEVELS|NAME] [--values K=V,...]\n"
               "                       [--vmax M_PER_S] [--points N]\n\n"
               "Write the quasi-static force-velocity characteristic of a design as CSV on a\n"
               "uniform velocity grid from -vmax (compression) to +vmax (rebound): force,\n"
               "pressure drop, junction pressure, disc lift, critical disc stress, flow.\n\n"
               "  -c, --case FILE   case file (default: built-in)\n"
               "  -d, --design ...  as for eval\n"
               "  -v, --values ...  as for eval\n"
               "      --vmax V      largest speed, m/s (default 2.5, range (0, 20])\n"
               "      --points N    grid points (default 201, range 3..100001)\n"
               "  -h, --help        this text\n");
}

int cli_curves(int argc, char **argv)
{
    static const struct option opts[] = {{"case", required_argument, NULL, 'c'},
                                         {"design", required_argument, NULL, 'd'},
                                         {"values", required_argument, NULL, 'v'},
                                         {"vmax", required_argument, NULL, 'V'},
                                         {"points", required_argument, NULL, 'n'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    const char *case_path = NULL, *levels = NULL, *values = NULL;
    double vmax = 2.5;
    long npts = 201;
    int ch;
    char *end;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:d:v:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'd':
            levels = optarg;
            break;
        case 'v':
            values = optarg;
            break;
        case 'V':
            vmax = strtod(optarg, &end);
            if (*end || !(vmax > 0 && vmax <= 20)) {
                fprintf(stderr, "shockopt curves: --vmax '%s' must be in (0, 20] m/s\n", optarg);
                return EXIT_USAGE;
            }
            break;
        case 'n':
            npts = strtol(optarg, &end, 10);
            if (*end || npts < 3 || npts > 100001) {
                fprintf(stderr, "shockopt curves: --points '%s' must be in 3..100001\n", optarg);
                return EXIT_USAGE;
            }
            break;
        case 'h':
            curves_usage(stdout);
            return EXIT_OK;
        default:
            curves_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "shockopt curves: unexpected argument '%s'\n", argv[optind]);
        return EXIT_USAGE;
    }
    int rc = EXIT_OK;
    damper_t *dm = NULL;
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    if (!c)
        return EXIT_RUN;
    if ((rc = cli_load_case(case_path, c)))
        goto cleanup;
    design_t d;
    int level[CASE_NVARS];
    bool have_levels;
    char label[256];
    if ((rc = cli_pick_design(c, levels, values, &d, level, &have_levels, label, sizeof label)))
        goto cleanup;
    if (damper_create(c, &d, &dm, &e) != SO_OK) {
        fprintf(stderr, "shockopt curves: %s\n", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    printf("velocity_m_per_s,force_N,dp_bar,dp_junction_bar,lift_mm,stress_MPa,flow_l_per_min,"
           "p_rebound_bar,p_compression_bar\n");
    for (long i = 0; i < npts; i++) {
        double v = -vmax + 2.0 * vmax * (double)i / (double)(npts - 1);
        damper_point_t pt;
        if (damper_quasi_static(dm, v, &pt, &e) != SO_OK) {
            fprintf(stderr, "shockopt curves: %s\n", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        double vals[] = {v,
                         pt.force,
                         pt.net.dp / BAR,
                         pt.net.dp_junction / BAR,
                         pt.net.lift / MM,
                         pt.net.stress / MPA,
                         pt.net.flow / LPM,
                         pt.p_rebound / BAR,
                         pt.p_compression / BAR};
        for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++) {
            if (k)
                putchar(',');
            csv_put_double(stdout, vals[k]);
        }
        putchar('\n');
    }
cleanup:
    damper_free(dm);
    free(c);
    return rc;
}
