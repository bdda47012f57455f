/* shockopt rank: re-rank a pareto.csv with other preferences. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case_io.h"
#include "cli.h"
#include "cli_run.h"
#include "damper_problem.h"
#include "enumerate.h"
#include "nsga2.h"
#include "pareto.h"
#include "rank.h"

/* -------------------------------------------------------------------- rank */

typedef struct {
    const char *case_path, *cexp, *ref, *weights, *wsum, *out, *file;
    cli_sets_t sets;
    int no_norm;
} rank_args_t;

static const cli_option_t opt_c = {.type = CLI_STRING,
                                   .name = "c",
                                   .argh = "C",
                                   .help = "Minkowski exponent of eq. 10: 1, 2, ... or inf"};
static const cli_option_t opt_ref = {
    .type = CLI_STRING,
    .name = "ref",
    .argh = "REF",
    .help = "the reference point: utopia, the name of a design in the case, or objective values "
            "v1,v2[,v3]"};
static const cli_option_t opt_no_normalize = {
    .type = CLI_FLAG,
    .name = "no-normalize",
    .help = "distances in the objectives' own units (default: each objective divided by the "
            "span from REF to the front's worst value)"};
static const cli_option_t opt_weights = {
    .type = CLI_STRING,
    .name = "weights",
    .argh = "W1,W2,W3",
    .help = "preference weights: total discs, distinct thicknesses, fatigue life"};
static const cli_option_t opt_weighted_sum = {
    .type = CLI_STRING,
    .name = "weighted-sum",
    .argh = "W1,W2[,W3[,W4]]",
    .help = "rank by the weighted sum of the (normalized) objectives instead (eq. 2)"};

static const cli_use_t rank_options[] = {{&cli_opt_case, CLI_AT(rank_args_t, case_path)},
                                         {&cli_opt_set, CLI_AT(rank_args_t, sets)},
                                         {&opt_c, CLI_AT(rank_args_t, cexp)},
                                         {&opt_ref, CLI_AT(rank_args_t, ref)},
                                         {&opt_no_normalize, CLI_AT(rank_args_t, no_norm)},
                                         {&opt_weights, CLI_AT(rank_args_t, weights)},
                                         {&opt_weighted_sum, CLI_AT(rank_args_t, wsum)},
                                         {&cli_opt_out, CLI_AT(rank_args_t, out)},
                                         {.opt = NULL}};

/* Options into *a; EXIT_OK to go on, CLI_DONE after --help, else the exit code. */
static int rank_parse_args(int argc, char **argv, rank_args_t *a)
{
    *a = (rank_args_t){0};
    int first, rc = cli_parse(&cli_cmd_rank, argc, argv, a, &first);
    if (rc)
        return rc;
    if (first != argc - 1)
        return cli_usage_error("rank", first < argc ? "one PARETO.csv, not several"
                                                    : "which PARETO.csv? (e.g. DIR/pareto.csv)");
    a->file = argv[first];
    if (!strcmp(a->file, "-"))
        return cli_file_in_dash("rank", "PARETO.csv");
    return EXIT_OK;
}

/* One preference of the case from an option's text, by the case's own
 * field and rule (range, "inf"): --c and --weights are the case's keys, so
 * they take what the case file takes (found by review: NaN, -5, 1junk and
 * c 0.0001 passed here while the case refused them). */
static int set_preference(case_t *c, const char *key, const char *text, const char *option)
{
    err_t e = {0};
    int i = case_io_field_find("preferences", key);
    if (i < 0 || case_io_field_parse(c, i, text, &e))
        return cli_usage_error("rank", "%s '%s': %s", option, text,
                               e.msg[0] ? e.msg : "no such preference");
    return EXIT_OK;
}

/* --c and --weights into the case's preferences (before dp_results_init). */
static int rank_apply_preferences(const rank_args_t *a, case_t *c)
{
    int rc = a->cexp ? set_preference(c, "minkowski_c", a->cexp, "--c") : EXIT_OK;
    if (rc || !a->weights)
        return rc;
    static const char *const keys[3] = {"weight_total_discs", "weight_distinct_thickness",
                                        "weight_fatigue_life"};
    char buf[256];
    int k = 0;
    if (strlen(a->weights) >= sizeof buf)
        return cli_usage_error("rank", "--weights: too long");
    strcpy(buf, a->weights);
    /* each comma a field, empty ones too (strtok would merge "1,,1,1" to 3) */
    for (char *t = buf, *end; t && k < 4; t = end ? end + 1 : NULL) {
        if ((end = strchr(t, ',')))
            *end = '\0';
        if (k++ < 3 && (rc = set_preference(c, keys[k - 1], t, "--weights")))
            return rc;
    }
    if (k != 3)
        return cli_usage_error("rank", "--weights '%s' needs three numbers, e.g. 1,1,1",
                               a->weights);
    return EXIT_OK;
}

/* The numbers of a comma-separated list, exactly n, each finite: SO_OK. */
static int parse_numbers(const char *text, int n, double *out)
{
    const char *s = text;
    for (int k = 0; k < n; k++) {
        char *end;
        errno = 0;
        out[k] = strtod(s, &end);
        if (end == s || errno || !isfinite(out[k]) || (k < n - 1 ? *end != ',' : *end != '\0'))
            return SO_ERR_INPUT;
        s = end + 1;
    }
    return SO_OK;
}

/* --ref (objective values or utopia; a design name was set in the case
 * before dp_results_init) and --no-normalize onto r. */
static int rank_apply_options(const rank_args_t *a, int named, int m, dp_results_t *r)
{
    if (a->ref && !named && strcmp(a->ref, "utopia")) {
        if (parse_numbers(a->ref, m, r->p0))
            return cli_usage_error("rank",
                                   "--ref '%s': utopia, a design name or %d comma-separated "
                                   "finite objective values",
                                   a->ref, m);
        if (m == 4)
            r->p0[DP_F_TRAVEL] *= MM; /* the mount travel in mm, as pareto.csv gives it */
    } else if (a->ref && !strcmp(a->ref, "utopia")) {
        memset(r->p0, 0, sizeof r->p0);
    }
    if (a->no_norm)
        r->normalize = 0;
    return EXIT_OK;
}

/* eq. 2: the weighted sum replaces the distance; no preference terms.  The
 * columns of pareto.csv's objectives: eps_PSD blank without the rig. */
static int rank_weighted_sum_write(const rank_args_t *a, const dp_results_t *r, const char *comment,
                                   cli_out_t *o)
{
    int n = r->n, m = r->m;
    double w[4] = {0, 0, 0, 0};
    if (parse_numbers(a->wsum, m, w) || w[0] < 0 || w[1] < 0 || w[2] < 0 || w[3] < 0)
        return cli_usage_error("rank", "--weighted-sum '%s' needs %d weights (finite, >= 0)",
                               a->wsum, m);
    double *s = malloc(sizeof(double) * (size_t)(n ? n : 1));
    int *order = malloc(sizeof(int) * (size_t)(n ? n : 1));
    int rc = EXIT_OK;
    if (s)
        rank_weighted_sum(r->f, n, m, w, r->normalize, s);
    if (!s || !order || dp_rank_order(s, n, order, NULL)) {
        cli_error("rank", "out of memory for %d rows", n);
        rc = EXIT_RUN;
    } else if (!(rc = cli_out_open(o, a->out, "rank"))) {
        fputs(comment, o->f);
        fprintf(o->f, "rank,weighted_sum,x1,x2,x3,x4,x5,x6,eps_df,eps_psd,eps_s%s\n",
                m == 4 ? ",mount_travel_mm" : "");
        for (int b = 0; b < n; b++) {
            int i = order[b];
            fprintf(o->f, "%d,", b + 1);
            cli_put_num(o->f, s[i]);
            for (int j = 0; j < CASE_NVARS; j++)
                fprintf(o->f, ",%d", (int)r->x[(size_t)i * CASE_NVARS + j] + 1);
            const double *fi = r->f + (size_t)i * m;
            double row[4] = {fi[0], m >= 3 ? fi[1] : NAN, fi[DP_F_S(m)],
                             m == 4 ? fi[DP_F_TRAVEL] / MM : NAN};
            for (int j = 0; j < (m == 4 ? 4 : 3); j++) {
                fputc(',', o->f);
                if (!isnan(row[j]))
                    cli_put_num(o->f, row[j]);
            }
            fputc('\n', o->f);
        }
    }
    free(s);
    free(order);
    return rc;
}

int cli_rank(int argc, char **argv)
{
    rank_args_t a;
    int rc = rank_parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    double *x = NULL, *f = NULL, *g = NULL;
    err_t e = {0};
    if (!c)
        return cli_error("rank", "out of memory"), EXIT_RUN;
    cli_out_t fo = {0};
    if ((rc = cli_load_case_set("rank", a.case_path, &a.sets, c)))
        goto cleanup;
    int m;
    int n = dp_read_pareto(a.file, c, &x, &f, &g, &m, &e);
    if (n < 0) {
        cli_error("rank", "%s", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    dp_results_t r;
    /* the record the front's eps_PSD is from (a refined front's: the long
     * one): the reference design is scored there, and the output says it
     * (found by review: P0 at record_s, psd_record_s 2 for a 32 s front) */
    double record = 0;
    if (dp_pareto_record(a.file, &record, &e)) {
        cli_error("rank", "%s", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    /* a named reference with eps_PSD needs the rig */
    int named = a.ref && case_find_design(c, a.ref) >= 0;
    if (named)
        snprintf(c->preferences.reference, sizeof c->preferences.reference, "%s", a.ref);
    if ((rc = rank_apply_preferences(&a, c)))
        goto cleanup;
    if (dp_results_init_at(&r, c, m, record, &e)) {
        cli_error("rank", "%s", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if ((rc = rank_apply_options(&a, named, m, &r)))
        goto cleanup;
    r.n = n;
    r.x = x;
    r.f = f;
    r.g = g;
    char comment[CLI_SETTINGS_LEN + 1024];
    if ((rc = cli_csv_header_text(comment, sizeof comment, &cli_cmd_rank, a.case_path, c, NULL,
                                  argc, argv)))
        goto cleanup;
    r.comment = comment;
    if (a.wsum)
        rc = rank_weighted_sum_write(&a, &r, comment, &fo);
    else if ((rc = cli_out_open(&fo, a.out, "rank")))
        ;
    else if (dp_write_pareto(fo.f, &r)) {
        cli_error("rank", "writing the ranking: %s", strerror(errno));
        rc = EXIT_RUN;
    }
cleanup:
    if (fo.f) {
        int wr = cli_out_close(&fo, !rc);
        rc = rc ? rc : wr;
    }
    free(x);
    free(f);
    free(g);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_rank = {
    .name = "rank",
    .summary = "re-rank a pareto.csv (Minkowski c, reference, preferences)",
    .run = cli_rank,
    .operands = "PARETO.csv",
    .about = "Re-rank a front written by optimize or enumerate without re-running: Minkowski\n"
             "distance (eq. 10) with exponent C from REF, each objective divided by the span\n"
             "from REF to the front's worst value (unless --no-normalize), plus the weighted\n"
             "customer preferences.  Defaults come from the case's preferences group.\n"
             "--weighted-sum ranks by the weighted sum of the (ideal-nadir normalized)\n"
             "objectives instead (eq. 2), the single-objective scan the paper compares with.\n"
             "Writes the ranked CSV to stdout (or -o/--out FILE).\n",
    .options = rank_options};
