/* shockopt eval --designs FILE.csv: a batch of designs, one CSV row each
 * (for scripts: Python, Jupyter, pymoo).  Each row of FILE gives a design by
 * its levels (x1..x6, as pareto.csv writes them) or by physical values on top
 * of the reference design (the columns of pareto.csv or the --values keys);
 * columns are found by header name.  Every row is checked before any design
 * is computed, a bad one named file:line:column.  The rows run on the thread
 * pool (opt/pool); they are written in input order, so the file does not
 * depend on the thread count. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_eval.h"
#include "csv.h"
#include "damper_problem.h"
#include "evaluate.h"
#include "pool.h"
#include "units.h"
#include "vibration.h"

/* The physical value columns: pareto.csv's name, then the --values key. */
static const char *const value_cols[CASE_NVARS][3] = {
    {"compression_thickness_mm", "h_c", NULL}, {"compression_discs", "n_c", NULL},
    {"rebound_thickness_mm", "h_r", NULL},     {"rebound_discs", "n_r", NULL},
    {"top_mount_force_factor", "s_F", NULL},   {"top_mount_displacement_factor", "s_x", NULL},
};
static const char *const level_cols[CASE_NVARS] = {"x1", "x2", "x3", "x4", "x5", "x6"};

typedef struct {
    int line; /* in the input file */
    bool have_levels;
    int level[CASE_NVARS];
    design_t d;
    /* results */
    eval_qs_t r;
    bool qs_ok; /* the quasi-static part's values hold (a failed rig run keeps them) */
    bool psd_ok;
    double eps_psd, eps_psd_se, mount_peak; /* mount_peak: the rig's peak mount travel, m */
    sim_tracking_t tracking;                /* the rig's test as carried out */
    int rc;
    char error[256];
} batch_row_t;

typedef struct {
    const case_t *c;
    const vibration_t *vib; /* NULL: no eps_PSD */
    batch_row_t *rows;
    int n;
} batch_job_t;

static int find(const csv_table_t *t, const char *const *names)
{
    return csv_table_find(t, names, NULL);
}

/* Row i's design from its level columns jx (all six); its value columns jv
 * (-1: not in the file; a blank cell) must agree, as rank's do: levels of
 * another design space are refused, not read as this case's. */
static int row_levels(const case_t *c, const csv_table_t *t, int i, const int *jx, const int *jv,
                      batch_row_t *b, err_t *e)
{
    for (int j = 0; j < CASE_NVARS; j++) {
        double v;
        if (csv_table_number(t, i, jx[j], 1, &v, e))
            return SO_ERR_INPUT;
        if (v < 1 || v > c->levels[j].n)
            return err_set_at(e, SO_ERR_INPUT, csv_table_path(t), b->line, level_cols[j],
                              "level %g is outside the case's levels 1..%d", v, c->levels[j].n);
        b->level[j] = (int)v;
        double got = jv[j] >= 0 ? csv_table_value(t, i, jv[j]) : NAN;
        if (isfinite(got) && case_check_level_value(c, j, b->level[j], got, csv_table_path(t),
                                                    b->line, csv_table_name(t, jv[j]), e))
            return SO_ERR_INPUT;
    }
    b->have_levels = true;
    return case_design_from_levels(c, b->level, &b->d, e);
}

/* Row i's design from its value columns jv (-1: not in the file, the
 * reference design's value stays), checked by case_parse_values. */
static int row_values(const csv_table_t *t, int i, const int *jv, const design_t *ref,
                      batch_row_t *b, err_t *e)
{
    b->d = *ref;
    b->have_levels = false;
    for (int j = 0; j < CASE_NVARS; j++) {
        if (jv[j] < 0)
            continue;
        double v;
        if (csv_table_number(t, i, jv[j], 0, &v, e))
            return SO_ERR_INPUT;
        char item[80], num[CLI_NUM_LEN];
        snprintf(item, sizeof item, "%s=%s", value_cols[j][1], cli_num(num, v));
        err_t ve = {0};
        if (case_parse_values(item, &b->d, &ve)) {
            const char *msg = strncmp(ve.msg, "--values: ", 10) ? ve.msg : ve.msg + 10;
            return err_set_at(e, SO_ERR_INPUT, csv_table_path(t), b->line, csv_table_name(t, jv[j]),
                              "%s", msg);
        }
    }
    return SO_OK;
}

/* Every row of the file as a design; a message naming file:line on error. */
static int read_designs(const case_t *c, const design_t *ref, const char *path, batch_row_t **out,
                        int *n, err_t *e)
{
    csv_table_t *t;
    *out = NULL;
    if (csv_table_read(path, &t, e))
        return SO_ERR_INPUT;
    int jx[CASE_NVARS], jv[CASE_NVARS], nx = 0, nv = 0, rc = SO_OK;
    for (int j = 0; j < CASE_NVARS; j++) {
        const char *one[] = {level_cols[j], NULL};
        nx += (jx[j] = csv_table_has_header(t) ? find(t, one) : -1) >= 0;
        nv += (jv[j] = csv_table_has_header(t) ? find(t, value_cols[j]) : -1) >= 0;
    }
    if (!csv_table_has_header(t) || (nx == 0 && nv == 0))
        rc = err_set(e, SO_ERR_INPUT,
                     "%s: no design columns: name them x1..x6 (levels) or "
                     "compression_thickness_mm, compression_discs, rebound_thickness_mm, "
                     "rebound_discs, top_mount_force_factor, top_mount_displacement_factor "
                     "(or h_c, n_c, h_r, n_r, s_F, s_x) in a header line",
                     path);
    else if (nx > 0 && nx < CASE_NVARS)
        rc = err_set(e, SO_ERR_INPUT, "%s: levels need all six columns x1..x6 (%d of them found)",
                     path, nx);
    else if (csv_table_rows(t) == 0)
        rc = err_set(e, SO_ERR_INPUT, "%s: no data rows", path);
    *n = rc ? 0 : csv_table_rows(t);
    if (!rc && !(*out = calloc((size_t)*n, sizeof **out)))
        rc = err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    for (int i = 0; !rc && i < *n; i++) {
        batch_row_t *b = &(*out)[i];
        b->line = csv_table_line(t, i);
        /* levels when the file has them (a pareto.csv has both) */
        rc = nx ? row_levels(c, t, i, jx, jv, b, e) : row_values(t, i, jv, ref, b, e);
    }
    csv_table_free(t);
    if (rc) {
        free(*out);
        *out = NULL;
    }
    return rc;
}

static void eval_row(const batch_job_t *j, batch_row_t *b)
{
    err_t e = {0};
    b->eps_psd = b->eps_psd_se = b->mount_peak = NAN;
    b->qs_ok = (b->rc = evaluate_quasi_static(j->c, &b->d, &b->r, &e)) == SO_OK;
    if (b->qs_ok && j->vib) {
        vib_result_t vr = {0};
        if ((b->rc = vibration_evaluate(j->vib, j->c, &b->d, &vr, &e)) == SO_OK) {
            b->psd_ok = true;
            b->eps_psd = vr.eps;
            b->eps_psd_se = vr.eps_se;
            b->mount_peak = vr.mount_peak;
            b->tracking = vr.tracking;
        }
        vib_result_free(&vr);
    }
    if (b->rc)
        snprintf(b->error, sizeof b->error, "%.255s", e.msg);
}

/* Row i on a pool worker, its result stored in the row. */
static void row_job(void *arg, int worker, long i)
{
    (void)worker;
    const batch_job_t *j = arg;
    eval_row(j, &j->rows[i]);
}

static void put(FILE *f, double v)
{
    if (!isnan(v))
        cli_put_num(f, v);
    fputc(',', f);
}

static void write_rows(FILE *f, const batch_job_t *j)
{
    fputs("line,x1,x2,x3,x4,x5,x6,compression_thickness_mm,compression_discs,"
          "rebound_thickness_mm,rebound_discs,top_mount_force_factor,"
          "top_mount_displacement_factor,eps_df,eps_psd,eps_s,eps_psd_se,mount_travel_mm,"
          "critical_stress_MPa,fatigue_life_cycles,points_out_of_band,band_violation,"
          "stress_excess,feasible,error\n",
          f);
    for (int i = 0; i < j->n; i++) {
        const batch_row_t *b = &j->rows[i];
        const design_t *d = &b->d;
        fprintf(f, "%d,", b->line);
        for (int k = 0; k < CASE_NVARS; k++) {
            if (b->have_levels) /* blank for a design given by its values */
                fprintf(f, "%d", b->level[k]);
            fputc(',', f);
        }
        double dv[CASE_NVARS];
        dp_design_file_values(d, dv);
        for (int k = 0; k < CASE_NVARS; k++)
            put(f, dv[k]);
        const eval_qs_t *r = &b->r;
        const double out[] = {r->eps_df,     b->eps_psd,         r->eps_s,
                              b->eps_psd_se, b->mount_peak / MM, r->critical_stress / MPA,
                              r->life};
        /* a failed rig run keeps the quasi-static values, as a single eval
         * does (they were blank); its rig columns are NaN, blank */
        for (size_t k = 0; k < sizeof out / sizeof out[0]; k++)
            put(f, b->qs_ok ? out[k] : NAN);
        if (b->qs_ok) {
            fprintf(f, "%d,", r->n_out_of_band);
            put(f, r->band_violation);
            put(f, r->stress_excess);
        } else {
            fputs(",,,", f);
        }
        if (b->rc) {
            fputc(',', f); /* feasible blank: failed; the message quoted, its quotes doubled */
            csv_put_text(f, b->error, true);
            fputc('\n', f);
            continue;
        }
        /* a failed row is above; not judged (a rig limit under --no-psd): blank */
        dp_verdict_t v = dp_verdict(j->c, r->feasible, j->vib ? DP_RIG_RAN : DP_RIG_SKIPPED,
                                    b->eps_psd, b->mount_peak);
        if (v != DP_NOT_JUDGED)
            fprintf(f, "%d", v == DP_FEASIBLE);
        fputs(",\n", f);
    }
}

int eval_batch(const eval_batch_args_t *a)
{
    case_t *c = malloc(sizeof *c);
    batch_job_t j = {0};
    vibration_t *vib = NULL;
    opt_pool_t *pool = NULL;
    FILE *f = NULL;
    cli_out_t out = {0};
    bool complete = false;
    err_t e = {0};
    int rc;
    if (!c)
        return cli_error("eval", "out of memory"), EXIT_RUN;
    design_t ref;
    int level[CASE_NVARS];
    bool have;
    char label[256];
    if ((rc = cli_load_case_set("eval", a->case_path, a->sets, c)) ||
        (rc = cli_pick_design_ex("eval", c, NULL, NULL, &ref, level, &have, label, sizeof label)))
        goto cleanup;
    if (read_designs(c, &ref, a->designs, &j.rows, &j.n, &e)) {
        cli_error("eval", "%s", e.msg);
        rc = e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
        goto cleanup;
    }
    if (!a->no_psd && vibration_create(c, true, &vib, &e)) {
        cli_error("eval", "eps_PSD: %s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    char w[900];
    if (vib && vibration_target_warning(c, vibration_target_tracking(vib), w, sizeof w))
        fprintf(stderr, "shockopt eval: warning: %s\n", w);
    if (opt_pool_create((int)a->threads, &pool, &e)) {
        cli_error("eval", "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    if ((rc = cli_out_open(&out, a->out, "eval")))
        goto cleanup;
    f = out.f;
    j.c = c;
    j.vib = vib;
    opt_pool_for(pool, j.n, row_job, &j);
    char dl[1100];
    snprintf(dl, sizeof dl, "%d designs from %s", j.n, a->designs);
    if ((rc = cli_csv_header(f, a->cmd, a->case_path, c, dl, a->argc, a->argv)))
        goto cleanup;
    write_rows(f, &j);
    complete = true; /* failed designs are rows with their error */
    int failed = 0, first = -1;
    for (int i = 0; i < j.n; i++)
        if (j.rows[i].rc != 0 && failed++ == 0)
            first = i;
    fprintf(stderr, "shockopt eval: %d designs from %s, %d failed%s%.256s%s\n", j.n, a->designs,
            failed, failed ? " (see the error column; the first: " : "",
            failed ? j.rows[first].error : "", failed ? ")" : "");
    /* the designs' own rig runs that did not carry out the test: counted,
     * the first said */
    int untested = 0, first_untested = -1;
    for (int i = 0; i < j.n; i++)
        if (j.rows[i].psd_ok && sim_tracking_warning(&j.rows[i].tracking, w, sizeof w) &&
            untested++ == 0)
            first_untested = i;
    if (untested) {
        sim_tracking_warning(&j.rows[first_untested].tracking, w, sizeof w);
        fprintf(stderr,
                "shockopt eval: warning: the rig test of %d of %d designs was not carried out as "
                "asked (the first: line %d: %s)\n",
                untested, j.n, j.rows[first_untested].line, w);
    }
    int unjudged = 0;
    for (int i = 0; !vib && i < j.n; i++) /* --no-psd */
        unjudged += !j.rows[i].rc &&
                    dp_verdict(c, j.rows[i].r.feasible, DP_RIG_SKIPPED, NAN, NAN) == DP_NOT_JUDGED;
    if (unjudged) {
        char why[400];
        dp_verdict_reason(c, DP_NOT_JUDGED, why, sizeof why);
        fprintf(stderr,
                "shockopt eval: warning: feasibility of %d design%s not judged (the feasible "
                "column blank): %s\n",
                unjudged, unjudged > 1 ? "s" : "", why);
    }
    rc = failed ? EXIT_RUN : EXIT_OK;
cleanup:;
    int wr = cli_out_close(&out, complete);
    rc = rc ? rc : wr;
    opt_pool_free(pool);
    vibration_free(vib);
    free(j.rows);
    free(c);
    return rc;
}
