/* shockopt doubt: the front and its near misses under the model's doubt
 * (study/doubt; the case's model_uncertainty group).  The designs come from
 * a front file (--front DIR/pareto.csv, the near misses from
 * DIR/evaluations.csv beside it) or from the case's own enumeration, run
 * here as `shockopt enumerate` runs it (the multi-fidelity front).  The
 * report is cli_doubt_report.c's. */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cli_doubt.h"
#include "cli_progress.h"
#include "cli_run.h"
#include "pareto.h"
#include "run.h"

static const cli_option_t opt_near = {.type = CLI_INT,
                                      .name = "near",
                                      .argh = "N",
                                      .help =
                                          "at most N near misses (default 40; 0: the front alone)",
                                      .i = {0, 100000}};

static const cli_option_t opt_fixed_target = {
    .type = CLI_FLAG,
    .name = "fixed-target",
    .help = "the nominal model's PSD target for every variant (default: the baseline design's "
            "spectrum re-run under each variant, as a measured target would have been "
            "reproduced by that model)"};

static const cli_use_t doubt_options[] = {
    {&cli_opt_case, CLI_AT(doubt_args_t, case_path)},
    {&cli_opt_front, CLI_AT(doubt_args_t, front),
     .help = "the front to doubt: a pareto.csv (its near misses from evaluations.csv beside it); "
             "default: the case's enumeration, run first"},
    {&opt_near, CLI_AT(doubt_args_t, near)},
    {&cli_opt_no_psd, CLI_AT(doubt_args_t, no_psd),
     .help = "eps_DF and eps_S only (the quasi-static model: the rig's parameters change "
             "nothing then)"},
    {&opt_fixed_target, CLI_AT(doubt_args_t, fixed_target)},
    {&cli_opt_threads, CLI_AT(doubt_args_t, threads)},
    {&cli_opt_set, CLI_AT(doubt_args_t, sets)},
    {&cli_opt_json, CLI_AT(doubt_args_t, json)},
    {&cli_opt_csv, CLI_AT(doubt_args_t, csv),
     .help = "the CSV on standard output instead of the report"},
    {&cli_opt_out, CLI_AT(doubt_args_t, out),
     .help = "write the CSV (a row per variant and design, with each design's verdict: the "
             "TUI's Pareto screen reads it with v) to FILE; the report still on standard "
             "output"},
    {&cli_opt_quiet, CLI_AT(doubt_args_t, quiet)},
    {.opt = NULL}};

/* a and b the same in the variables of mask (bit j: x_j) */
static bool same_in(const double *a, const double *b, uint64_t mask)
{
    for (int j = 0; j < CASE_NVARS; j++)
        if ((mask >> j & 1) && a[j] != b[j])
            return false;
    return true;
}

static bool in_list(const double *x, const double *list, int n, uint64_t mask)
{
    for (int i = 0; i < n; i++)
        if (same_in(x, list + (size_t)i * CASE_NVARS, mask))
            return true;
    return false;
}

/* Add design x to the set (front first, then near misses). */
static int add(doubt_set_t *s, const double *x, int *cap)
{
    if (s->n == *cap) {
        int nc = *cap ? 2 * *cap : 64;
        double *nx = realloc(s->x, sizeof(double) * (size_t)nc * CASE_NVARS);
        if (!nx)
            return SO_ERR_RUN;
        s->x = nx;
        *cap = nc;
    }
    memcpy(s->x + (size_t)s->n * CASE_NVARS, x, sizeof(double) * CASE_NVARS);
    s->n++;
    return SO_OK;
}

/* The near misses of candidates (x, f, cv: cv 0 feasible; has_long: the
 * refine re-ran it): the refine's contenders off the front when there are
 * any, else the second non-dominated layer of the feasible designs. */
static int add_near(doubt_set_t *s, int *cap, long near, const double *x, const double *f,
                    const double *cv, const bool *has_long, int n, int m, err_t *e)
{
    int *rank = malloc(sizeof(int) * (size_t)(n ? n : 1)), rc = SO_OK, found = 0;
    bool any_long = false;
    for (int i = 0; i < n; i++)
        any_long |= has_long && has_long[i];
    if (!rank)
        return err_set(e, SO_ERR_RUN, "doubt: out of memory");
    if (!any_long && pareto_sort(f, cv, n, m, rank, e) < 0)
        rc = SO_ERR_RUN;
    for (int i = 0; !rc && i < n; i++) {
        const double *xi = x + (size_t)i * CASE_NVARS;
        bool pick = any_long ? has_long[i] : rank[i] == 1 && cv[i] == 0;
        /* without the rig the top mount changes no objective or constraint
         * (the problem's obj_vars: DP_STACK_VARS), so a design whose stacks
         * are in the set already is that design to every variant (found by
         * review: 40 near misses were 20 mount copies of 2 stack pairs) */
        if (!pick || in_list(xi, s->x, s->n, s->with_rig ? ~(uint64_t)0 : DP_STACK_VARS))
            continue;
        if (found++ < near && add(s, xi, cap))
            rc = err_set(e, SO_ERR_RUN, "doubt: out of memory");
    }
    free(rank);
    s->near_found = found;
    snprintf(s->near_rule, sizeof s->near_rule, "%s",
             any_long ? "the long-record contenders off the front: within "
                        "optimizer.refine_margin_se paired standard errors of it"
                      : "the next non-dominated layer of the feasible designs");
    return rc;
}

static const char *const x_cols[CASE_NVARS] = {"x1", "x2", "x3", "x4", "x5", "x6"};

/* DIR/evaluations.csv beside the front: its designs as near-miss candidates. */
static int near_from_evaluations(const char *front, doubt_set_t *s, int *cap, long near, err_t *e)
{
    char dir[1024], path[1100];
    snprintf(dir, sizeof dir, "%s", front);
    snprintf(path, sizeof path, "%s/evaluations.csv", dirname(dir));
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(s->near_rule, sizeof s->near_rule, "none: no evaluations.csv beside the front");
        return SO_OK;
    }
    csv_table_t *t;
    if (csv_table_read_text(path, &t, e)) /* its status column is text */
        return SO_ERR_INPUT;
    int n = csv_table_rows(t), m = s->with_rig ? 3 : 2, jx[CASE_NVARS], jf[3] = {0}, jl, jfe = 0,
        rc = 0;
    const char *f0[] = {"eps_df", "yield_loss", NULL}, *f1[] = {"eps_psd", NULL},
               *f2[] = {"eps_s", NULL}, *fl[] = {"eps_psd_long", NULL}, *fe[] = {"feasible", NULL};
    for (int j = 0; !rc && j < CASE_NVARS; j++)
        rc = (jx[j] = csv_table_find(t, (const char *[]){x_cols[j], NULL}, e)) < 0;
    if (!rc)
        rc = (jf[0] = csv_table_find(t, f0, e)) < 0 || (jf[1] = csv_table_find(t, f1, e)) < 0 ||
             (jf[2] = csv_table_find(t, f2, e)) < 0 || (jfe = csv_table_find(t, fe, e)) < 0;
    jl = rc ? -1 : csv_table_find(t, fl, NULL);
    double *x = malloc(sizeof(double) * (size_t)(n ? n : 1) * (CASE_NVARS + 4));
    bool *has_long = calloc((size_t)(n ? n : 1), sizeof(bool));
    if (!rc && (!x || !has_long))
        rc = err_set(e, SO_ERR_RUN, "doubt: out of memory");
    double *f = x + (size_t)(n ? n : 1) * CASE_NVARS, *cv = f + (size_t)(n ? n : 1) * 3;
    for (int i = 0; !rc && i < n; i++) {
        for (int j = 0; j < CASE_NVARS; j++)
            x[(size_t)i * CASE_NVARS + j] = csv_table_value(t, i, jx[j]) - 1;
        int k = 0;
        for (int j = 0; j < 3; j++)
            if (j != 1 || m == 3)
                f[(size_t)i * m + k++] = csv_table_value(t, i, jf[j]);
        if (m == 3 && jl >= 0 && !isnan(csv_table_value(t, i, jl))) {
            f[(size_t)i * m + 1] = csv_table_value(t, i, jl);
            has_long[i] = true;
        }
        bool ok = csv_table_value(t, i, jfe) == 1;
        for (int j = 0; j < m; j++)
            ok &= !isnan(f[(size_t)i * m + j]);
        cv[i] = ok ? 0 : 1;
        has_long[i] &= ok;
    }
    if (!rc)
        rc = add_near(s, cap, near, x, f, cv, has_long, n, m, e);
    free(x);
    free(has_long);
    csv_table_free(t);
    return rc ? (e->code ? e->code : SO_ERR_INPUT) : SO_OK;
}

static int set_from_file(const case_t *c, const doubt_args_t *a, doubt_set_t *s, err_t *e)
{
    double *x, *f, *g;
    int m, cap = 0;
    int n = dp_read_pareto(a->front, c, &x, &f, &g, &m, e);
    if (n < 0)
        return SO_ERR_INPUT;
    s->with_rig = m >= 3 && !a->no_psd;
    s->record_s = c->excitation.record;
    csv_table_t *t;
    if (s->with_rig && !csv_table_read(a->front, &t, NULL)) {
        int j = csv_table_find(t, (const char *[]){"psd_record_s", NULL}, NULL);
        double r = j >= 0 && csv_table_rows(t) ? csv_table_value(t, 0, j) : NAN;
        if (r > 0)
            s->record_s = r;
        csv_table_free(t);
    }
    int rc = SO_OK;
    for (int i = 0; !rc && i < n; i++)
        rc = add(s, x + (size_t)i * CASE_NVARS, &cap) ? err_set(e, SO_ERR_RUN, "out of memory")
                                                      : SO_OK;
    s->nfront = s->n;
    snprintf(s->source, sizeof s->source, "%s", a->front);
    free(x);
    free(f);
    free(g);
    if (!rc && a->near > 0)
        rc = near_from_evaluations(a->front, s, &cap, a->near, e);
    return rc;
}

/* The run's evaluations as near-miss candidates. */
static int near_from_run(const run_t *r, const doubt_set_t *front, doubt_set_t *s, int *cap,
                         long near, err_t *e)
{
    const opt_memo_t *memo = run_memo(r);
    const dp_refined_t *ref = run_refined(r);
    int n = opt_memo_count(memo), m = s->with_rig ? 3 : 2, rc;
    size_t nn = (size_t)(n ? n : 1);
    double *x = malloc(sizeof(double) * nn * (CASE_NVARS + m + 1));
    bool *has_long = calloc(nn, sizeof(bool));
    if (!x || !has_long) {
        free(x);
        free(has_long);
        return err_set(e, SO_ERR_RUN, "doubt: out of memory");
    }
    double *f = x + nn * CASE_NVARS, *cv = f + nn * m;
    for (int i = 0; i < n; i++) {
        memcpy(x + (size_t)i * CASE_NVARS, opt_memo_x(memo, i), sizeof(double) * CASE_NVARS);
        memcpy(f + (size_t)i * m, opt_memo_f(memo, i), sizeof(double) * (size_t)m);
        double v = opt_memo_status(memo, i) ? INFINITY : 0;
        for (int j = 0; j < DP_NCON; j++)
            v += DP_G_CARRIED(j) ? 0 : fmax(0.0, opt_memo_g(memo, i)[j]);
        cv[i] = v;
        int k = ref ? dp_refined_find(ref, opt_memo_x(memo, i)) : -1;
        has_long[i] = k >= 0 && !ref->status[k] && v == 0;
        if (k >= 0 && has_long[i])
            f[(size_t)i * m + 1] = ref->eps[k];
    }
    (void)front;
    rc = add_near(s, cap, near, x, f, cv, has_long, n, m, e);
    free(x);
    free(has_long);
    return rc;
}

/* The case's own enumeration (as `shockopt enumerate`, no file written). */
static int set_from_run(const doubt_args_t *a, doubt_set_t *s, err_t *e)
{
    atomic_int cancel = 0;
    run_options_t o;
    run_options_init(&o, RUN_ENUMERATE);
    o.case_path = a->case_path;
    for (int i = 0; i < a->sets.n && o.nsets < RUN_MAX_SETS; i++)
        o.sets[o.nsets++] = a->sets.item[i];
    o.threads = a->threads;
    o.no_psd = a->no_psd;
    o.cancel = &cancel;
    cli_front_t fe;
    cli_run_front("doubt", &fe, &o.events);
    if (a->quiet)
        o.events.progress = NULL, o.events.say = NULL;
    case_t *c = NULL;
    run_t *r = NULL;
    int rc = cli_run_create("doubt", &o, &c, &r), cap = 0;
    if (!rc && run_start(r, e))
        rc = e->code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    cli_run_catch_signals(&cancel);
    if (!rc && !(rc = cli_run_steps(&fe, r)))
        rc = cli_run_refine(&fe, r);
    cli_run_catch_signals(NULL);
    if (!rc && atomic_load(&cancel))
        rc = err_set(e, SO_ERR_RUN, "cancelled");
    if (!rc) {
        const double *x, *f, *g;
        int n = run_front(r, &x, &f, &g);
        const dp_refined_t *ref = run_refined(r);
        s->with_rig = dp_objectives(run_case(r), !a->no_psd && !run_case(r)->optimizer.no_psd) >= 3;
        s->record_s = ref ? ref->record_s : run_case(r)->excitation.record;
        for (int i = 0; !rc && i < n; i++)
            if (add(s, x + (size_t)i * CASE_NVARS, &cap))
                rc = err_set(e, SO_ERR_RUN, "doubt: out of memory");
        s->nfront = s->n;
        snprintf(s->source, sizeof s->source, "the case's enumeration (%s)",
                 ref ? "multi-fidelity: screened, the contenders re-run at the long record"
                     : "one record");
        if (!rc && a->near > 0)
            rc = near_from_run(r, s, s, &cap, a->near, e);
    }
    run_free(r);
    free(c);
    return rc;
}

static void progress_step(void *arg, int done, int total)
{
    (void)done;
    (void)total;
    cli_progress_step(arg);
}

int cli_doubt(int argc, char **argv)
{
    doubt_args_t a = {.near = 40, .threads = 0};
    int rc = cli_parse(&cli_cmd_doubt, argc, argv, &a, NULL);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    doubt_set_t s = {0};
    doubt_t *d = NULL;
    err_t e = {0};
    if (!c)
        return EXIT_RUN;
    if ((rc = cli_load_case_set("doubt", a.case_path, &a.sets, c)))
        goto done;
    if (doubt_variants(c, (doubt_variant_t[DOUBT_MAX_VARIANTS]){0}) < 2) {
        cli_error("doubt", "the case varies no model parameter: its model_uncertainty group is "
                           "absent or all 0 (`shockopt case default` shows one)");
        rc = EXIT_USAGE;
        goto done;
    }
    int src = a.front ? set_from_file(c, &a, &s, &e) : set_from_run(&a, &s, &e);
    if (src) {
        if (e.msg[0])
            cli_error("doubt", "%s", e.msg);
        rc = src == EXIT_USAGE || src == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto done;
    }
    if (s.nfront == 0) {
        cli_error("doubt", "the front is empty: nothing to doubt");
        rc = EXIT_RUN;
        goto done;
    }
    cli_progress_t pr;
    int nv = doubt_variants(c, (doubt_variant_t[DOUBT_MAX_VARIANTS]){0});
    if (cli_progress_init(&pr, "doubt", "variants", nv, a.quiet)) {
        rc = EXIT_RUN;
        goto done;
    }
    atomic_int cancel = 0; /* Ctrl-C or SIGTERM between designs: said, no report */
    doubt_options_t o = {s.with_rig, a.fixed_target, s.record_s, (int)a.threads,
                         &cancel,    progress_step,  &pr};
    cli_run_catch_signals(&cancel);
    int dr = doubt_run(c, s.x, s.n, s.nfront, &o, &d, &e);
    cli_run_catch_signals(NULL);
    cli_progress_end(&pr);
    if (dr && atomic_load(&cancel)) {
        cli_error("doubt", "cancelled during the %d variants of %d designs: no report written", nv,
                  s.n);
        rc = cli_run_exit_status(EXIT_OK);
        goto done;
    }
    if (dr) {
        cli_error("doubt", "%s", e.msg);
        rc = dr == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto done;
    }
    rc = cli_doubt_report(&a, c, &s, d, argc, argv);
done:
    doubt_free(d);
    free(s.x);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_doubt = {
    .name = "doubt",
    .summary = "which conclusions about the front hold under the model's doubt",
    .run = cli_doubt,
    .about =
        "Re-evaluates the front and its near misses with each uncertain model parameter of the\n"
        "case's model_uncertainty group at its low and at its high value, one at a time, on\n"
        "the front's record and the same seeded excitation (a paired comparison), and reports\n"
        "which front designs stay on the front, which leave, which near misses join, how the\n"
        "ranking (eq. 10 and the preferences) moves, and which conclusions hold.\n",
    .notes = "The front of a variant is that of the designs evaluated (front and near misses).\n",
    .options = doubt_options};
