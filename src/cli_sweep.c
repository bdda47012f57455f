/* shockopt sweep: evaluate one design over a grid of case values (--set
 * KEY=A:B:N or KEY=V1,V2,...; several keys make a grid) into one tidy CSV,
 * one row per point.  Points run on the thread pool (opt/pool); the rows are
 * written in grid order, so the file is the same for any thread count. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "cli.h"
#include "cli_progress.h"
#include "damper_problem.h"
#include "evaluate.h"
#include "grid.h"
#include "pool.h"
#include "units.h"
#include "vibration.h"

enum { SWEEP_MAX_KEYS = 8, SWEEP_MAX_VALUES = 1000, SWEEP_MAX_POINTS = 100000 };

typedef struct {
    char key[160];
    int n;
    double v[SWEEP_MAX_VALUES];
} sweep_axis_t;

typedef struct {
    double eps_df, eps_s, eps_psd, eps_psd_se, mount_travel, stress, life;
    int out_of_band, feasible, rc; /* feasible -1: not judged (a rig limit, --no-psd) */
    bool qs_ok;                    /* the quasi-static values hold (a failed rig run keeps them) */
    /* the rig's test as carried out: the point's target (its baseline's run)
     * and the design's (zeros without the rig) */
    sim_tracking_t target_tracking, tracking;
    char error[256];
} sweep_row_t;

typedef struct {
    const case_t *base;
    const design_t *design;
    const sweep_axis_t *axis;
    int n_axes, n_points, psd;
    sweep_row_t *rows;
    case_t **scratch; /* one per pool worker: case_t is large, not on a thread's stack */
    cli_progress_t progress;
} sweep_job_t;

/* KEY=A:B:N or KEY=V1,V2,...; 0 = not a sweep (a plain --set). */
static int parse_axis(const char *arg, sweep_axis_t *ax, err_t *e)
{
    const char *eq = strchr(arg, '=');
    if (!eq || (size_t)(eq - arg) >= sizeof ax->key)
        return err_set(e, SO_ERR_INPUT, "--set '%s': expected KEY=VALUE", arg);
    const char *val = eq + 1;
    if (!strchr(val, ':') && !strchr(val, ','))
        return -1;
    snprintf(ax->key, sizeof ax->key, "%.*s", (int)(eq - arg), arg);
    if (cli_field_lookup(ax->key, e) < 0)
        return err_prefix(e, "--set %s", arg);
    char *end;
    if (strchr(val, ':')) {
        double a = strtod(val, &end), b;
        long n;
        if (*end != ':' || (b = strtod(end + 1, &end), *end != ':') ||
            (n = strtol(end + 1, &end, 10), *end) || n < 1 || n > SWEEP_MAX_VALUES ||
            !isfinite(a) || !isfinite(b) || (n == 1 && a != b))
            return err_set(e, SO_ERR_INPUT,
                           "--set %s: expected A:B:N with N in 1..%d (e.g. 10:40:7)", arg,
                           SWEEP_MAX_VALUES);
        ax->n = (int)n;
        for (long i = 0; i < n; i++)
            ax->v[i] = n == 1 ? a : grid_point(a, b, i, n);
        return SO_OK;
    }
    ax->n = 0;
    for (const char *s = val;; s = end + 1) {
        if (ax->n == SWEEP_MAX_VALUES)
            return err_set(e, SO_ERR_INPUT, "--set %s: more than %d values", arg, SWEEP_MAX_VALUES);
        ax->v[ax->n++] = strtod(s, &end);
        if (end == s || (*end && *end != ','))
            return err_set(e, SO_ERR_INPUT, "--set %s: expected numbers separated by commas", arg);
        if (!*end)
            break;
    }
    return SO_OK;
}

/* The case at grid point p (axis 0 slowest). */
static int point_case(const sweep_job_t *j, int p, case_t *c, err_t *e)
{
    *c = *j->base;
    int stride = j->n_points;
    for (int k = 0; k < j->n_axes; k++) {
        stride /= j->axis[k].n;
        int i = (p / stride) % j->axis[k].n;
        char item[256], num[CLI_NUM_LEN];
        snprintf(item, sizeof item, "%s=%s", j->axis[k].key, cli_num(num, j->axis[k].v[i]));
        if (cli_apply_set(c, item, e))
            return SO_ERR_INPUT;
    }
    return case_io_validate(c, e) ? err_prefix(e, "point %d", p + 1) : SO_OK;
}

static void eval_point(const sweep_job_t *j, int p, case_t *c, sweep_row_t *row)
{
    err_t e = {0};
    eval_qs_t r;
    vibration_t *vib = NULL;
    vib_result_t vr = {0};
    row->eps_psd = row->eps_psd_se = row->mount_travel = NAN;
    row->qs_ok = false;
    if ((row->rc = point_case(j, p, c, &e)) ||
        (row->rc = evaluate_quasi_static(c, j->design, &r, &e)))
        goto fail;
    row->eps_df = r.eps_df;
    row->eps_s = r.eps_s;
    row->stress = r.critical_stress / MPA;
    row->life = r.life;
    row->out_of_band = r.n_out_of_band;
    row->qs_ok = true;
    /* a failed rig run is a failed point (its error); -1: not judged */
    dp_verdict_t v = dp_verdict(c, r.feasible, DP_RIG_SKIPPED, NAN, NAN);
    row->feasible = v == DP_NOT_JUDGED ? -1 : v == DP_FEASIBLE;
    if (j->psd) {
        if ((row->rc = vibration_create(c, true, &vib, &e)))
            goto fail;
        row->target_tracking = *vibration_target_tracking(vib);
        if ((row->rc = vibration_evaluate(vib, c, j->design, &vr, &e)))
            goto fail;
        row->tracking = vr.tracking;
        row->eps_psd = vr.eps;
        row->eps_psd_se = vr.eps_se;
        row->mount_travel = vr.mount_peak / MM;
        row->feasible = dp_verdict(c, r.feasible, DP_RIG_RAN, vr.eps, vr.mount_peak) == DP_FEASIBLE;
    }
fail:
    if (row->rc)
        snprintf(row->error, sizeof row->error, "%.255s", e.msg);
    vib_result_free(&vr);
    vibration_free(vib);
}

/* Point p on a pool worker, its row stored at p. */
static void point_job(void *arg, int worker, long p)
{
    sweep_job_t *j = arg;
    eval_point(j, (int)p, j->scratch[worker], &j->rows[p]);
    cli_progress_step(&j->progress);
}

/* The points on a pool of threads workers, each with its scratch case. */
static int run_points(sweep_job_t *j, long threads)
{
    opt_pool_t *pool = NULL;
    err_t e = {0};
    if (opt_pool_create((int)threads, &pool, &e)) {
        cli_error("sweep", "%s", e.msg);
        return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    /* the pool wakes workers 0..min(points, threads) - 1 only */
    int nw = opt_pool_threads(pool) < j->n_points ? opt_pool_threads(pool) : j->n_points, w = 0;
    int rc = (j->scratch = calloc((size_t)nw, sizeof *j->scratch)) ? EXIT_OK : EXIT_RUN;
    for (; !rc && w < nw; w++)
        if (!(j->scratch[w] = malloc(sizeof(case_t))))
            rc = EXIT_RUN;
    if (rc)
        cli_error("sweep", "out of memory for %d points", j->n_points);
    else
        opt_pool_for(pool, j->n_points, point_job, j);
    for (int i = 0; j->scratch && i < nw; i++)
        free(j->scratch[i]);
    free(j->scratch);
    j->scratch = NULL;
    opt_pool_free(pool);
    return rc;
}

static void write_rows(FILE *f, const sweep_job_t *j)
{
    for (int k = 0; k < j->n_axes; k++)
        fprintf(f, "%s,", j->axis[k].key);
    fprintf(f, "eps_df,eps_s,eps_psd,eps_psd_se,mount_travel_mm,critical_stress_MPa,"
               "fatigue_life_cycles,points_out_of_band,feasible,error\n");
    for (int p = 0; p < j->n_points; p++) {
        const sweep_row_t *r = &j->rows[p];
        int stride = j->n_points;
        for (int k = 0; k < j->n_axes; k++) {
            stride /= j->axis[k].n;
            cli_put_num(f, j->axis[k].v[(p / stride) % j->axis[k].n]);
            fputc(',', f);
        }
        const double v[] = {r->eps_df,       r->eps_s,  r->eps_psd, r->eps_psd_se,
                            r->mount_travel, r->stress, r->life};
        /* a point whose rig run failed keeps its quasi-static values, as a
         * single eval does (they were blank); feasible blank (failed) */
        for (int k = 0; k < 7; k++) {
            if (r->qs_ok && !isnan(v[k]))
                cli_put_num(f, v[k]);
            fputc(',', f);
        }
        if (r->qs_ok)
            fprintf(f, "%d,", r->out_of_band);
        else
            fputc(',', f);
        if (!r->rc && r->feasible >= 0) /* not judged (-1) or failed: blank */
            fprintf(f, "%d", r->feasible);
        fputc(',', f);
        if (r->rc) /* the message quoted, its quotes doubled */
            csv_put_text(f, r->error, true);
        fputc('\n', f);
    }
}

/* The points whose rig did not carry out the test as asked (the target's
 * run, the design's): counted on stderr, the first named with its warning
 * (sim_tracking_warning), as eval warns of its one target. */
static void sweep_say_untested(const sweep_job_t *j)
{
    static const char *const what[] = {"PSD target's (baseline's)", "design's"};
    for (int k = 0; k < 2; k++) {
        int n = 0, first = -1;
        char w[768];
        for (int p = 0; p < j->n_points; p++) {
            const sweep_row_t *r = &j->rows[p];
            if (sim_tracking_warning(k ? &r->tracking : &r->target_tracking, w, sizeof w) &&
                n++ == 0)
                first = p;
        }
        if (!n)
            continue;
        const sweep_row_t *r = &j->rows[first];
        sim_tracking_warning(k ? &r->tracking : &r->target_tracking, w, sizeof w);
        fprintf(stderr,
                "shockopt sweep: warning: the %s rig test was not carried out as asked at %d of "
                "%d points (the first: point %d: %s)\n",
                what[k], n, j->n_points, first + 1, w);
    }
}

typedef struct {
    const char *case_path, *design, *out;
    cli_list_t items; /* every --set, in order: swept keys and plain values */
    cli_sets_t sets;  /* the plain ones */
    sweep_axis_t *axis;
    int n_axes, no_psd, quiet;
    long threads;
} sweep_args_t;

static const cli_use_t sweep_options[] = {
    {&cli_opt_case, CLI_AT(sweep_args_t, case_path)},
    {&cli_opt_design, CLI_AT(sweep_args_t, design)},
    {&cli_opt_set, CLI_AT(sweep_args_t, items), .argh = "KEY=A:B:N",
     .help = "N values from A to B (file units), e.g. damper.gas_pressure_bar=10:40:7; "
             "KEY=V1,V2 the listed values; KEY=V one value for every point (as in eval); "
             "several swept keys make a grid (first key slowest)"},
    {&cli_opt_no_psd, CLI_AT(sweep_args_t, no_psd),
     .help = "skip eps_PSD (quasi-static only: fast)"},
    {&cli_opt_threads, CLI_AT(sweep_args_t, threads),
     .help = "worker threads (0: all cores; default 1); the file does not depend on N"},
    {&cli_opt_out, CLI_AT(sweep_args_t, out)},
    {&cli_opt_quiet, CLI_AT(sweep_args_t, quiet),
     .help = "no progress and no summary on stderr (errors and failed points still)"},
    {.opt = NULL}};

/* The --set arguments: a swept key (A:B:N or a list) or a plain value. */
static int sweep_parse(int argc, char **argv, sweep_args_t *a)
{
    err_t e = {0};
    int rc = cli_parse(&cli_cmd_sweep, argc, argv, a, NULL);
    if (rc)
        return rc;
    for (int i = 0; i < a->items.n; i++) {
        if (a->n_axes == SWEEP_MAX_KEYS)
            return cli_usage_error("sweep", "at most %d swept keys", SWEEP_MAX_KEYS);
        int r = parse_axis(a->items.item[i], &a->axis[a->n_axes], &e);
        if (r > 0)
            return cli_usage_error("sweep", "%s", e.msg);
        if (r == 0)
            a->n_axes++;
        else
            a->sets.item[a->sets.n++] = a->items.item[i];
    }
    if (!a->n_axes)
        return cli_usage_error("sweep", "nothing to sweep: give --set KEY=A:B:N");
    return EXIT_OK;
}

/* The job of the grid: its points (at most SWEEP_MAX_POINTS), each checked
 * like a case file (on pc) before any is computed. */
static int sweep_grid(const sweep_args_t *a, const case_t *c, const design_t *d, case_t *pc,
                      sweep_job_t *j)
{
    long np = 1;
    for (int k = 0; k < a->n_axes; k++)
        if ((np *= a->axis[k].n) > SWEEP_MAX_POINTS)
            return cli_usage_error("sweep", "more than %d points", SWEEP_MAX_POINTS);
    j->base = c;
    j->design = d;
    j->axis = a->axis;
    j->n_axes = a->n_axes;
    j->n_points = (int)np;
    j->psd = !a->no_psd;
    for (int p = 0; p < j->n_points; p++) {
        err_t e = {0};
        if (point_case(j, p, pc, &e)) {
            cli_error("sweep", "%s", e.msg);
            return EXIT_USAGE;
        }
    }
    return EXIT_OK;
}

int cli_sweep(int argc, char **argv)
{
    sweep_args_t a = {.threads = 1};
    sweep_job_t j = {0};
    case_t *c = malloc(sizeof *c), *pc = malloc(sizeof *pc);
    a.axis = calloc(SWEEP_MAX_KEYS, sizeof *a.axis);
    int rc;
    FILE *f = NULL;
    cli_out_t out = {0};
    bool complete = false;
    if (!c || !pc || !a.axis) {
        cli_error("sweep", "out of memory");
        rc = EXIT_RUN;
        goto cleanup;
    }
    if ((rc = sweep_parse(argc, argv, &a))) {
        rc = rc < 0 ? EXIT_OK : rc;
        goto cleanup;
    }
    if ((rc = cli_load_case_set("sweep", a.case_path, &a.sets, c)))
        goto cleanup;
    design_t d;
    int level[CASE_NVARS];
    bool have;
    char label[256];
    if ((rc =
             cli_pick_design_ex("sweep", c, a.design, NULL, &d, level, &have, label, sizeof label)))
        goto cleanup;
    if ((rc = sweep_grid(&a, c, &d, pc, &j)))
        goto cleanup;
    if ((rc = cli_out_open(&out, a.out, "sweep")))
        goto cleanup;
    f = out.f;
    if (!(j.rows = calloc((size_t)j.n_points, sizeof *j.rows)) ||
        cli_progress_init(&j.progress, "sweep", "points", j.n_points, a.quiet)) {
        rc = EXIT_RUN;
        goto cleanup;
    }
    rc = run_points(&j, a.threads);
    cli_progress_end(&j.progress);
    if (rc)
        goto cleanup;
    char dl[300];
    dp_design_label(label, have ? level : NULL, dl, sizeof dl);
    if ((rc = cli_csv_header(f, &cli_cmd_sweep, a.case_path, c, dl, argc, argv)))
        goto cleanup;
    write_rows(f, &j);
    complete = true; /* failed points are rows with their error */
    int failed = 0, first = -1;
    for (int p = 0; p < j.n_points; p++)
        if (j.rows[p].rc != 0 && failed++ == 0)
            first = p;
    if (!a.quiet || failed)
        fprintf(stderr, "sweep: %d points of design %s, %d failed%s%.256s%s\n", j.n_points, label,
                failed, failed ? " (see the error column; the first: " : "",
                failed ? j.rows[first].error : "", failed ? ")" : "");
    sweep_say_untested(&j);
    int unjudged = 0;
    for (int p = 0; p < j.n_points; p++)
        unjudged += !j.rows[p].rc && j.rows[p].feasible < 0;
    if (unjudged) { /* a swept limit: the base case may have none to name */
        char why[400], limits[200];
        if (dp_rig_limits(c, limits, sizeof limits))
            dp_verdict_reason(c, DP_NOT_JUDGED, why, sizeof why);
        else
            snprintf(why, sizeof why,
                     "the swept constraints.mount_travel_mm or "
                     "constraints.max_psd_error need the rig run: eps_PSD not "
                     "computed (--no-psd)");
        fprintf(stderr,
                "shockopt sweep: warning: feasibility of %d point%s not judged (the feasible "
                "column blank): %s\n",
                unjudged, unjudged > 1 ? "s" : "", why);
    }
    rc = failed ? EXIT_RUN : EXIT_OK;
cleanup:;
    int wr = cli_out_close(&out, complete);
    rc = rc ? rc : wr;
    free(j.rows);
    free(a.axis);
    free(pc);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_sweep = {
    .name = "sweep",
    .summary = "one design over a grid of case values (--set KEY=A:B:N), tidy CSV",
    .run = cli_sweep,
    .about = "Evaluate one design (default: the case's reference design) at every point of a\n"
             "grid of case values and write one CSV row per point: the swept values, then\n"
             "eps_df, eps_s, eps_psd, eps_psd_se, critical stress, fatigue life, points out of\n"
             "band, feasible and an error (blank when the point evaluated).\n",
    .options = sweep_options,
    .notes = "Progress goes to stderr: on a terminal one line rewritten in place, in a pipe\n"
             "at most one line per percent (--quiet: none).  Every point is checked like a\n"
             "case file before any is computed.\n"};
