/* shockopt eval: one design or several side by side (the reports: cli_eval_report.c) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"
#include "case_io.h"
#include "cli.h"
#include "cli_eval.h"
#include "csv.h"
#include "damper.h"
#include "evaluate.h"
#include "vibration.h"

/* ------------------------------------------------------------ eval */

enum { EVAL_MAX_DESIGNS = 32 };

typedef struct {
    const char *case_path, *values, *out;
    cli_list_t levels; /* --design, repeated: side by side */
    cli_sets_t sets;
    int csv, json, no_psd;
    const char *designs; /* --designs FILE: a batch (cli_eval_batch.c) */
    long threads;
} eval_args_t;

static const cli_option_t opt_designs = {
    .type = CLI_STRING,
    .name = "designs",
    .argh = "FILE",
    .flags = CLI_F_FILE_IN,
    .help = "a batch: every row of FILE.csv a design, by its levels (columns x1..x6) or its values "
            "(the "
            "columns of pareto.csv, compression_thickness_mm ..., or h_c, n_c, h_r, n_r, s_F, s_x; "
            "missing ones from the reference design), found by header name (a pareto.csv works); "
            "writes "
            "one CSV row per design (line, levels, values, objectives, eps_psd_se, stress, life, "
            "constraints, feasible, error)"};

static const cli_use_t eval_options[] = {
    {&cli_opt_case, CLI_AT(eval_args_t, case_path)},
    {&cli_opt_design, CLI_AT(eval_args_t, levels),
     .help = "six 1-based level numbers as in eq. 15 (3,7,3,4,1,8 or \"3 7 3 4 1 8\") or the "
             "name of a design in the case (e.g. 19); repeated: the designs side by side with "
             "delta columns (CSV: a design column)",
     .max = EVAL_MAX_DESIGNS},
    {&cli_opt_values, CLI_AT(eval_args_t, values)},
    {&cli_opt_set, CLI_AT(eval_args_t, sets)},
    {&cli_opt_csv, CLI_AT(eval_args_t, csv),
     .help = "the same data as CSV (tidy: one value per row)"},
    {&cli_opt_json, CLI_AT(eval_args_t, json),
     .help = "the results as JSON (NaN and infinite values are null)"},
    {&cli_opt_no_psd, CLI_AT(eval_args_t, no_psd),
     .help = "skip eps_PSD (the rig simulations of the design and the baseline), for a quick "
             "quasi-static check"},
    {&opt_designs, CLI_AT(eval_args_t, designs)},
    {&cli_opt_threads, CLI_AT(eval_args_t, threads),
     .help = "worker threads for a batch (0: all cores; default 1; the same file for any N)"},
    {&cli_opt_out, CLI_AT(eval_args_t, out)},
    {.opt = NULL}};

static int eval_parse(int argc, char **argv, eval_args_t *a)
{
    *a = (eval_args_t){.threads = -1}; /* -1: not given */
    int rc = cli_parse(&cli_cmd_eval, argc, argv, a, NULL);
    if (rc)
        return rc;
    if (a->csv && a->json)
        return cli_usage_error("eval", "--csv and --json exclude each other");
    if (a->designs && (a->levels.n || a->values || a->json))
        return cli_usage_error("eval", "--designs FILE gives the designs (one CSV row each): "
                                       "without --design, --values and --json");
    if (a->threads >= 0 && !a->designs)
        return cli_usage_error("eval", "--threads applies to a batch (--designs FILE)");
    if (a->values && a->levels.n > 1)
        return cli_usage_error("eval", "--values applies to one design: give one --design");
    return EXIT_OK;
}

/* Evaluate one design (quasi-static, then eps_PSD on vib when given); vr
 * keeps its vibration record for the pairing (free with vib_result_free). */
static int eval_design(const case_t *c, const vibration_t *vib, const design_t *d, eval_one_t *one,
                       vib_result_t *vr)
{
    err_t e = {0};
    if (evaluate_quasi_static(c, d, &one->r, &e) != SO_OK) {
        cli_error("eval", "design %s failed: %s", one->label, e.msg);
        return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    one->qs_ok = true;
    if (!one->psd.wanted)
        return EXIT_OK;
    if (!vib) /* the target failed: cli_eval gave its reason to every design */
        return EXIT_RUN;
    one->psd.ok = vibration_evaluate(vib, c, d, vr, &e) == SO_OK;
    if (one->psd.ok) {
        one->psd.eps = vr->eps;
        one->psd.eps_se = vr->eps_se;
        one->psd.mount_peak = vr->mount_peak;
        one->psd.tracking = vr->tracking;
        one->psd.stats = vr->stats;
    }
    if (!one->psd.ok) {
        snprintf(one->psd.error, sizeof one->psd.error, "%s", e.msg);
        cli_error("eval", "design %s: eps_PSD failed: %s", one->label, e.msg);
        return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    return EXIT_OK;
}

/* Each design after the first against the first: the eps_PSD difference and
 * its paired standard error (model/vibration.c, the jackknife of the
 * per-segment differences; common random numbers cancel most of the error,
 * so it is neither the SEs' difference nor their root sum of squares). */
static void eval_pair(const case_t *c, const vibration_t *vib, eval_one_t *all,
                      const vib_result_t *vr, int n)
{
    for (int k = 1; k < n; k++) {
        psd_part_t *p = &all[k].psd;
        p->paired = true;
        p->delta = p->delta_se = NAN;
        double diff, se;
        if (vib && p->ok && all[0].psd.ok &&
            vibration_paired_diff(vib, c, &vr[k], &vr[0], &diff, &se, NULL) == SO_OK) {
            p->delta = diff;
            p->delta_se = se;
        } else if (p->ok && all[0].psd.ok) {
            p->delta = p->eps - all[0].psd.eps; /* a record too short to pair: no SE */
        }
    }
}

/* The report of the designs as the options ask: JSON, CSV, side by side or
 * text.  EXIT_OK, or EXIT_RUN with the message printed. */
static int eval_write(FILE *f, const eval_args_t *a, const case_t *c, const eval_one_t *all, int n,
                      int argc, char **argv)
{
    const char *case_name = !a->case_path                ? "built-in (paper)"
                            : !strcmp(a->case_path, "-") ? "<stdin>"
                                                         : a->case_path;
    if (a->json) {
        err_t e = {0};
        if (eval_report_json(f, c, case_name, all, n, &e)) {
            cli_error("eval", "%s", e.msg);
            return EXIT_RUN;
        }
    } else if (a->csv) {
        char dl[EVAL_MAX_DESIGNS * 40] = "";
        for (int k = 0, l = 0; k < n && l < (int)sizeof dl; k++) {
            char one[300];
            dp_design_label(all[k].label, all[k].have_levels ? all[k].level : NULL, one,
                             sizeof one);
            l += snprintf(dl + l, sizeof dl - (size_t)l, "%s%s", k ? "; " : "", one);
        }
        if (cli_csv_header(f, &cli_cmd_eval, a->case_path, c, dl, argc, argv))
            return EXIT_RUN;
        eval_report_csv_header(f, n > 1);
        for (int k = 0; k < n; k++)
            eval_report_csv(f, c, &all[k], n > 1 ? all[k].label : NULL);
    } else if (n > 1) {
        eval_report_side_by_side(f, c, case_name, all, n);
    } else {
        eval_report_text(f, c, case_name, &all[0]);
    }
    return EXIT_OK;
}

int cli_eval(int argc, char **argv)
{
    eval_args_t a;
    int rc = eval_parse(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    if (a.designs)
        return eval_batch(&(eval_batch_args_t){a.case_path, a.designs, a.out, &a.sets, a.no_psd,
                                               a.threads >= 0 ? a.threads : 1, argc, argv,
                                               &cli_cmd_eval});
    int n = a.levels.n ? a.levels.n : 1;
    case_t *c = malloc(sizeof *c);
    eval_one_t *all = calloc((size_t)n, sizeof *all);
    vib_result_t *vr = calloc((size_t)n, sizeof *vr);
    vibration_t *vib = NULL;
    if (!c || !all || !vr) {
        cli_error("eval", "out of memory");
        rc = EXIT_RUN;
        goto cleanup;
    }
    if ((rc = cli_load_case_set("eval", a.case_path, &a.sets, c)))
        goto cleanup;
    design_t d[EVAL_MAX_DESIGNS];
    for (int k = 0; k < n; k++)
        if ((rc = cli_pick_design_ex("eval", c, a.levels.n ? a.levels.item[k] : NULL, a.values,
                                     &d[k], all[k].level, &all[k].have_levels, all[k].label,
                                     sizeof all[k].label)))
            goto cleanup;
    if (!a.no_psd) {
        err_t pe = {0};
        if (vibration_create(c, true, &vib, &pe) != SO_OK) {
            cli_error("eval", "eps_PSD failed: %s", pe.msg);
            for (int k = 0; k < n; k++)
                snprintf(all[k].psd.error, sizeof all[k].psd.error, "%s", pe.msg);
            rc = pe.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        }
        char w[900];
        for (int k = 0; vib && k < n; k++) /* for the CSV's and JSON's target figures */
            all[k].psd.target_tracking = *vibration_target_tracking(vib);
        if (vib && vibration_target_warning(c, vibration_target_tracking(vib), w, sizeof w))
            fprintf(stderr, "shockopt eval: warning: %s\n", w);
    }
    for (int k = 0; k < n; k++) {
        all[k].psd.wanted = !a.no_psd;
        int r1 = eval_design(c, vib, &d[k], &all[k], &vr[k]);
        if (r1 && !all[k].qs_ok) { /* nothing to report */
            rc = r1;
            goto cleanup;
        }
        if (r1 && !rc)
            rc = r1;
    }
    if (n > 1)
        eval_pair(c, vib, all, vr, n);
    /* one design's text says it in its rig lines; the side-by-side table has
     * none (found by review) */
    for (int k = 0; (a.csv || a.json || n > 1) && k < n; k++) {
        char w[768];
        if (all[k].psd.ok && sim_tracking_warning(&all[k].psd.tracking, w, sizeof w))
            fprintf(stderr, "shockopt eval: warning: design %s: %s\n", all[k].label, w);
    }
    for (int k = 0; k < n; k++) /* a script reading CSV or JSON learns it here too */
        if (eval_verdict(c, &all[k]) == DP_NOT_JUDGED) {
            char why[400];
            dp_verdict_reason(c, DP_NOT_JUDGED, why, sizeof why);
            fprintf(stderr, "shockopt eval: warning: design %s: feasibility not judged: %s\n",
                    all[k].label, why);
        }
    cli_out_t o;
    int wr = cli_out_open(&o, a.out, "eval");
    if (wr) {
        rc = wr;
        goto cleanup;
    }
    int wrote = eval_write(o.f, &a, c, all, n, argc, argv);
    wr = cli_out_close(&o, !wrote);
    if (!rc)
        rc = wrote ? wrote : wr;
cleanup:
    for (int k = 0; vr && k < n; k++)
        vib_result_free(&vr[k]);
    free(vr);
    vibration_free(vib);
    free(all);
    free(c);
    return rc;
}

static const char *const eval_forms[] = {
    "--designs FILE.csv [-c CASE] [-s K=V]... [--no-psd] [-j N] [-o FILE]", NULL};

const cli_command_t cli_cmd_eval = {
    .name = "eval",
    .summary = "evaluate one design: band forces, stresses, life, objectives",
    .run = cli_eval,
    .forms = eval_forms,
    .about = "Evaluate designs against the case: the damping force at every band velocity\n"
             "(force, min / nominal / max, inside or not, deviation from nominal), the critical\n"
             "disc stress of each valve at the stress velocities, the fatigue life, eps_DF\n"
             "(eq. 11-12), eps_S (eq. 14), eps_PSD (eq. 13) with its standard error\n"
             "eps_psd_se, and the constraints.\n",
    .options = eval_options,
    .notes = "Without --design the case's reference_design is used.\n"
             "Exit status: 0 ok (whether or not the design is feasible), 1 the evaluation\n"
             "failed (e.g. the solver: the report still shows the quasi-static part), 2 bad\n"
             "usage or input.\n"};
