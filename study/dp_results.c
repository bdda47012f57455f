/* dp_results — what shockopt writes about a front (damper_problem.h): the
 * ranking with the customer's preferences, pareto.csv, evaluations.csv and
 * the result case, and pareto.csv read back. */
#include "damper_problem.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "case_io.h"
#include "csv.h"
#include "evaluate.h"
#include "rank.h"
#include "refine.h"
#include "units.h"

typedef struct {
    double key;
    int i;
} keyed_t;

/* A total order: ascending key, NaN last, ties by index (qsort is not stable). */
static int cmp_keyed(const void *pa, const void *pb)
{
    const keyed_t *a = pa, *b = pb;
    int na = isnan(a->key), nb = isnan(b->key);
    if (na != nb)
        return na - nb;
    if (!na && a->key != b->key)
        return a->key < b->key ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

int dp_rank_order(const double *score, int n, int *order, err_t *e)
{
    keyed_t *k = malloc(sizeof *k * (size_t)(n ? n : 1));
    if (!k)
        return err_set(e, SO_ERR_RUN, "ranking: out of memory for %d designs", n);
    for (int i = 0; i < n; i++)
        k[i] = (keyed_t){score[i], i};
    qsort(k, (size_t)n, sizeof *k, cmp_keyed);
    for (int a = 0; a < n; a++)
        order[a] = k[a].i;
    free(k);
    return SO_OK;
}

/* The quasi-static verdict depends on the valves only (x1..x4: thickness and
 * discs of each stack); x5 and x6 scale the top mount, which only the rig
 * sees (test_damper_opt checks this).  Rows are grouped by x1..x4 so each
 * distinct valve pair is evaluated once: a front of a million rows from the
 * paper's space needs at most 2500 evaluations. */
enum { VALVE_VARS = 4 };

typedef struct {
    int lv[VALVE_VARS];
    int i;
} valve_key_t;

static int cmp_valves(const void *pa, const void *pb)
{
    const valve_key_t *a = pa, *b = pb;
    for (int j = 0; j < VALVE_VARS; j++)
        if (a->lv[j] != b->lv[j])
            return a->lv[j] < b->lv[j] ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

/* The fatigue life of design x into *life (0 when the design does not
 * evaluate); SO_ERR_RUN when an allocation failed on the way. */
static int life_of(const case_t *c, const double *x, double *life, err_t *e)
{
    design_t d;
    eval_qs_t q;
    errno = 0;
    int failed = dp_design_of(c, x, &d) || evaluate_quasi_static(c, &d, &q, NULL);
    if (dp_eval_status(0) == OPT_EVAL_NOMEM)
        return err_set(e, SO_ERR_RUN, "ranking: out of memory computing a fatigue life");
    *life = failed ? 0 : isinf(q.life) ? 1e12 : q.life; /* endurance: better than any life */
    return SO_OK;
}

/* life[i] of each row (0 where the evaluation fails); SO_ERR_RUN without memory. */
static int row_lives(const dp_results_t *r, double *life, err_t *e)
{
    int n = r->n;
    if (r->weight[2] == 0) { /* the durability term is not asked for */
        for (int i = 0; i < n; i++)
            life[i] = 0;
        return SO_OK;
    }
    valve_key_t *k = malloc(sizeof *k * (size_t)(n ? n : 1));
    if (!k)
        return err_set(e, SO_ERR_RUN, "ranking: out of memory for %d designs", n);
    for (int i = 0; i < n; i++) {
        k[i].i = i;
        for (int j = 0; j < VALVE_VARS; j++)
            k[i].lv[j] = (int)r->x[(size_t)i * CASE_NVARS + j];
    }
    qsort(k, (size_t)n, sizeof *k, cmp_valves);
    double cur = 0;
    int rc = SO_OK;
    for (int a = 0; a < n && !rc; a++) {
        if (a == 0 || memcmp(k[a].lv, k[a - 1].lv, sizeof k[a].lv) != 0)
            rc = life_of(r->c, r->x + (size_t)k[a].i * CASE_NVARS, &cur, e);
        life[k[a].i] = cur;
    }
    free(k);
    return rc;
}

int dp_rank(const dp_results_t *r, double *dist, double *score, int *order, err_t *e)
{
    int n = r->n;
    double *pref = malloc(sizeof(double) * 3 * (size_t)(n ? n : 1));
    if (r->normalize)
        rank_minkowski_normalized(r->f, n, r->m, r->p0, r->minkowski_c, dist);
    else
        rank_minkowski(r->f, n, r->m, r->p0, r->minkowski_c, 0, dist);
    double *life = malloc(sizeof(double) * (size_t)(n ? n : 1));
    int rc = pref && life ? row_lives(r, life, e)
                          : err_set(e, SO_ERR_RUN, "ranking: out of memory for %d designs", n);
    if (rc) {
        free(pref);
        free(life);
        return rc;
    }
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < n; i++) {
        design_t d;
        if (dp_design_of(r->c, r->x + (size_t)i * CASE_NVARS, &d))
            memset(&d, 0, sizeof d);
        double *p = pref + 3 * (size_t)i;
        p[0] = d.discs[0] + d.discs[1];                      /* cost */
        p[1] = d.thickness[0] == d.thickness[1] ? 0.0 : 1.0; /* standardization */
        p[2] = -log10(fmax(life[i], 1.0));                   /* durability (more is better) */
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], p[k]);
            hi[k] = fmax(hi[k], p[k]);
        }
    }
    for (int i = 0; i < n; i++) {
        score[i] = dist[i];
        for (int k = 0; k < 3; k++) {
            double span = hi[k] > lo[k] ? hi[k] - lo[k] : 1.0;
            score[i] += r->weight[k] * (pref[3 * (size_t)i + k] - lo[k]) / span;
        }
    }
    free(pref);
    free(life);
    return dp_rank_order(score, n, order, e);
}

static void put_num(FILE *fp, double v)
{
    fputc(',', fp);
    csv_put_double(fp, v);
}

static void put_design(FILE *fp, const case_t *c, const double *x)
{
    design_t d;
    int bad = dp_design_of(c, x, &d);
    fprintf(fp, "%d,%d,%d,%d,%d,%d", (int)x[0] + 1, (int)x[1] + 1, (int)x[2] + 1, (int)x[3] + 1,
            (int)x[4] + 1, (int)x[5] + 1);
    if (bad) { /* levels that are no design of this case: no physical values */
        fputs(",,,,,,", fp);
        return;
    }
    double v[CASE_NVARS];
    dp_design_file_values(&d, v); /* counts print as digits: csv_format_double's whole numbers */
    for (int k = 0; k < CASE_NVARS; k++)
        put_num(fp, v[k]);
}

/* Every constraint met (DP_G_CARRIED: the SE and the travel only ride along). */
static int dp_feasible(const double *g)
{
    for (int j = 0; j < DP_NCON; j++)
        if (!DP_G_CARRIED(j) && !(g[j] <= 0))
            return 0;
    return 1;
}

/* The travel columns (blank where the rig was not run): travel_excess (the
 * constraint, 0 without a limit) and mount_travel_mm. */
static void put_travel(FILE *fp, const double *g)
{
    if (g[DP_G_MOUNT] < 0) {
        put_num(fp, g[DP_G_TRAVEL]);
        put_num(fp, -g[DP_G_MOUNT] / MM);
    } else {
        fputs(",,", fp);
    }
}

/* The comment lines that say what made the file (dp_results_t.comment). */
static void put_comment(FILE *fp, const char *comment)
{
    if (comment)
        fputs(comment, fp);
}

/* The yield that g's min_yield constraint was computed from. */
static double yield_of(const case_t *c, const double *g)
{
    return c->optimizer.min_yield - g[DP_G_YIELD];
}

/* The levels' physical value columns, written by put_design and checked by
 * dp_read_pareto against the reading case's levels: their names once. */
#define COL_HC "compression_thickness_mm"
#define COL_NC "compression_discs"
#define COL_HR "rebound_thickness_mm"
#define COL_NR "rebound_discs"
#define COL_SF "top_mount_force_factor"
#define COL_SX "top_mount_displacement_factor"
const char *const dp_value_cols[CASE_NVARS] = {COL_HC, COL_NC, COL_HR, COL_NR, COL_SF, COL_SX};

void dp_design_file_values(const design_t *d, double v[CASE_NVARS])
{
    v[0] = d->thickness[DIR_COMPRESSION] / MM;
    v[1] = d->discs[DIR_COMPRESSION];
    v[2] = d->thickness[DIR_REBOUND] / MM;
    v[3] = d->discs[DIR_REBOUND];
    v[4] = d->force_factor;
    v[5] = d->displacement_factor;
}
static const char *design_header =
    "x1,x2,x3,x4,x5,x6," COL_HC "," COL_NC "," COL_HR "," COL_NR "," COL_SF "," COL_SX;

/* The columns are the same with and without eps_PSD (blank cells when the
 * rig was not run), so a script reads every run's files alike; the first
 * objective is 1 - yield when the case asks for the yield objective. */
static const char *obj_header(const case_t *c)
{
    return c->optimizer.yield_objective ? "yield_loss,eps_psd,eps_s" : "eps_df,eps_psd,eps_s";
}

/* Objectives f[m] in obj_header's order; eps_PSD blank when m = 2 or when
 * the rig was skipped (an infeasible design); the travel objective (m = 4)
 * is the mount_travel_mm column (put_travel). */
static void put_objectives(FILE *fp, const double *f, int m)
{
    put_num(fp, f[0]);
    if (m >= 3 && f[1] != DP_PSD_SKIPPED)
        put_num(fp, f[1]);
    else
        fputc(',', fp);
    put_num(fp, f[DP_F_S(m)]);
}

/* pareto.csv's row of front member i (rank a + 1); vs: its eps_PSD minus
 * rank 1's and the paired SE of that (dp_pair_vs_first) */
static void put_pareto_row(FILE *fp, const dp_results_t *r, int a, int i, const double *dist,
                           const double *score, const double *vs, const double *vs_se)
{
    fprintf(fp, "%d", a + 1);
    put_num(fp, score[i]);
    put_num(fp, dist[i]);
    fputc(',', fp);
    put_design(fp, r->c, r->x + (size_t)i * CASE_NVARS);
    put_objectives(fp, r->f + (size_t)i * r->m, r->m);
    const double *g = r->g + (size_t)i * DP_NCON;
    for (int j = 0; j < DP_G_PSD_SE; j++)
        put_num(fp, g[j]);
    if (r->m >= 3 && g[DP_G_PSD_SE] < 0)
        put_num(fp, -g[DP_G_PSD_SE]);
    else
        fputc(',', fp); /* no rig, or a record too short for a standard error */
    if (r->m >= 3)
        put_num(fp, r->psd_record_s > 0 ? r->psd_record_s : r->c->excitation.record);
    else
        fputc(',', fp);
    if (dp_yield_on(r->c))
        put_num(fp, yield_of(r->c, g));
    for (int k = 0; k < 2; k++) { /* blank: no eps_PSD, or no record to pair */
        double v = k ? vs_se[i] : vs[i];
        if (isfinite(v))
            put_num(fp, v);
        else
            fputc(',', fp);
    }
    put_travel(fp, g);
    fputc('\n', fp);
}

int dp_write_pareto(FILE *fp, const void *arg)
{
    const dp_results_t *r = arg;
    int n = r->n;
    double *dist = malloc(sizeof(double) * (size_t)(n ? n : 1));
    double *score = malloc(sizeof(double) * (size_t)(n ? n : 1));
    double *vs = malloc(sizeof(double) * 2 * (size_t)(n ? n : 1));
    int *order = malloc(sizeof(int) * (size_t)(n ? n : 1));
    if (!dist || !score || !vs || !order || dp_rank(r, dist, score, order, NULL) ||
        dp_pair_vs_first(r, order, vs, vs + n, NULL)) {
        free(dist);
        free(score);
        free(vs);
        free(order);
        errno = ENOMEM;
        return -1; /* atomic_file names it with the file */
    }
    int robust = dp_yield_on(r->c); /* off: no yield column */
    put_comment(fp, r->comment);
    fprintf(fp,
            "rank,score,minkowski,%s,%s,band_violation,stress_excess,psd_excess,eps_psd_se,"
            "psd_record_s%s,eps_psd_vs_rank1,eps_psd_vs_rank1_se,travel_excess,mount_travel_mm\n",
            design_header, obj_header(r->c), robust ? ",yield" : "");
    for (int a = 0; a < n; a++)
        put_pareto_row(fp, r, a, order[a], dist, score, vs, vs + n);
    free(dist);
    free(score);
    free(vs);
    free(order);
    return ferror(fp) ? -1 : 0;
}

int dp_write_evaluations(FILE *fp, const void *arg)
{
    const dp_results_t *r = arg;
    const opt_memo_t *m = r->memo;
    int robust = dp_yield_on(r->c); /* off: the columns of before */
    put_comment(fp, r->comment);
    fprintf(fp,
            "order,%s,%s,band_violation,stress_excess,psd_excess,travel_excess,mount_travel_mm,"
            "mount_travel_long_mm,eps_psd_se,eps_psd_long,eps_psd_long_se,feasible,status%s\n",
            design_header, obj_header(r->c), robust ? ",yield" : "");
    for (int i = 0; m && i < opt_memo_count(m); i++) {
        fprintf(fp, "%d,", i + 1);
        put_design(fp, r->c, opt_memo_x(m, i));
        int st = opt_memo_status(m, i);
        const double *f = opt_memo_f(m, i), *g = opt_memo_g(m, i);
        if (st)
            fputs(",,,", fp); /* not simulated */
        else
            put_objectives(fp, f, r->m);
        int rig = r->m >= 3 && !st && f[1] != DP_PSD_SKIPPED;
        if (st == 1) { /* the quasi-static part failed: no constraint known */
            for (int j = 0; j < DP_G_PSD_SE + 2; j++)
                fputc(',', fp);
        } else {
            for (int j = 0; j < DP_G_PSD_SE; j++)
                if (j == DP_G_PSD && !rig)
                    fputc(',', fp); /* no rig run: not judged (it read 0, "within") */
                else
                    put_num(fp, g[j]);
            put_travel(fp, g);
        }
        /* the second fidelity: the long record, where it was run */
        int k = r->m >= 3 ? dp_refined_find(r->refined, opt_memo_x(m, i)) : -1;
        bool long_ok = k >= 0 && !r->refined->status[k];
        if (long_ok)
            put_num(fp, r->refined->travel[k] / MM);
        else
            fputc(',', fp);
        if (rig && g[DP_G_PSD_SE] != 0.0)
            put_num(fp, -g[DP_G_PSD_SE]);
        else
            fputc(',', fp); /* not simulated, or a record too short for an SE */
        if (long_ok) {
            put_num(fp, r->refined->eps[k]);
            put_num(fp, r->refined->se[k]);
        } else {
            fputs(",,", fp);
        }
        /* a design re-run at the long record is judged there, as the front
         * is (found by review: feasible 1 beside a long-record travel over
         * the limit that kept it off the front) */
        int ok = !st && dp_feasible(g);
        if (!st && k >= 0) { /* its long-record run failed: infeasible, as on the front (review) */
            double lf[OPT_MAX_OBJ], lg[DP_NCON], cv;
            dp_refined_values(r->c, m, i, r->refined, k, r->m, lf, &cv, lg);
            ok = cv == 0 && dp_feasible(lg);
        }
        fprintf(fp, ",%s,%s", st ? "" : ok ? "1" : "0", st ? "failed" : "ok");
        if (robust && !st)
            put_num(fp, yield_of(r->c, g));
        else if (robust)
            fputc(',', fp);
        fputc('\n', fp);
    }
    return ferror(fp) ? -1 : 0;
}

int dp_write_result_case(const char *dir, const dp_results_t *r, const char *note, err_t *e)
{
    if (r->n < 1)
        return err_set(e, SO_ERR_RUN, "no feasible design found: no result.cfg written");
    double *dist = malloc(sizeof(double) * (size_t)r->n);
    double *score = malloc(sizeof(double) * (size_t)r->n);
    int *order = malloc(sizeof(int) * (size_t)r->n);
    case_t *res = malloc(sizeof *res);
    int rc = dist && score && order && res ? dp_rank(r, dist, score, order, e)
                                           : err_set(e, SO_ERR_RUN, "out of memory");
    if (rc) {
        err_prefix(e, "%s/result.cfg", dir);
        goto cleanup;
    }
    *res = *r->c;
    int k = case_find_design(res, "optimum");
    if (k < 0)
        k = res->n_designs < CASE_MAX_DESIGNS ? res->n_designs++ : CASE_MAX_DESIGNS - 1;
    named_design_t *nd = &res->design[k];
    snprintf(nd->name, sizeof nd->name, "optimum");
    snprintf(nd->note, sizeof nd->note, "%s", note);
    for (int j = 0; j < CASE_NVARS; j++)
        nd->level[j] = (int)r->x[(size_t)order[0] * CASE_NVARS + j] + 1;
    snprintf(res->reference_design, sizeof res->reference_design, "optimum");
    char path[1024];
    snprintf(path, sizeof path, "%s/result.cfg", dir);
    rc = case_io_save(path, res, e);
cleanup:
    free(res);
    free(dist);
    free(score);
    free(order);
    return rc;
}

/* pareto.csv's columns by header name (dp_write_pareto writes them). */
static const char *const x_cols[CASE_NVARS] = {"x1", "x2", "x3", "x4", "x5", "x6"};
static const char *const f_cols[2][3] = {{"eps_df", "eps_s", NULL}, {"eps_df", "eps_psd", "eps_s"}};
/* the first objective: eps_DF, or 1 - yield with optimizer.yield_objective */
static const char *const f0_cols[] = {"eps_df", "yield_loss", NULL};
static const char *const g_cols[DP_G_PSD_SE] = {"band_violation", "stress_excess", "psd_excess"};
/* optional (files before issue 21 have none): the travel constraint and value */
static const char *const travel_excess_col[] = {"travel_excess", NULL};
static const char *const travel_col[] = {"mount_travel_mm", NULL};

static int find_col(const csv_table_t *t, const char *name, err_t *e)
{
    const char *names[] = {name, NULL};
    return csv_table_find(t, names, e);
}

static int dp_call_writer(FILE *f, const void *arg, err_t *e)
{
    (void)e;
    const struct {
        int (*writer)(FILE *, const void *);
        const void *arg;
    } *a = arg;
    return a->writer(f, a->arg) ? SO_ERR_RUN : SO_OK;
}

/* The objectives a front was made with, from its '# settings: ...,
 * objectives N' line (dp_records_about); 0 when the file has none (older
 * files, or written by hand). */
static int header_objectives(const char *path)
{
    FILE *fp = fopen(path, "r");
    char line[4096];
    int m = 0;
    while (fp && fgets(line, sizeof line, fp) && line[0] == '#') {
        const char *at = strstr(line, "# settings:") == line ? strstr(line, "objectives ") : NULL;
        if (at && sscanf(at, "objectives %d", &m) == 1)
            break;
        m = 0;
    }
    if (fp)
        fclose(fp);
    return m;
}

int dp_pareto_record(const char *path, double *record_s, err_t *e)
{
    *record_s = 0;
    csv_table_t *t;
    if (csv_table_read(path, &t, e))
        return SO_ERR_INPUT;
    const char *col[] = {"psd_record_s", NULL};
    int j = csv_table_find(t, col, NULL), rc = SO_OK;
    for (int i = 0; j >= 0 && i < csv_table_rows(t); i++) {
        double v = csv_table_value(t, i, j);
        if (isnan(v)) /* blank: no eps_PSD in that row */
            continue;
        if (*record_s > 0 && v != *record_s) {
            rc = err_set_at(e, SO_ERR_INPUT, path, csv_table_line(t, i), "psd_record_s",
                            "%g s, but an earlier row's eps_PSD is from a %g s record: one front "
                            "has one record",
                            v, *record_s);
            break;
        }
        *record_s = v;
    }
    csv_table_free(t);
    return rc;
}

int dp_read_pareto(const char *path, const case_t *c, double **x, double **f, double **g, int *m,
                   err_t *e)
{
    *x = *f = *g = NULL;
    csv_table_t *t;
    if (csv_table_read(path, &t, e))
        return -1;
    int rc = SO_OK, n = csv_table_rows(t), jx[CASE_NVARS], jf[4], jg[DP_NCON];
    const char *rank_col[] = {"rank", NULL};
    if (!csv_table_has_header(t) || csv_table_find(t, rank_col, NULL) < 0) {
        err_set(e, SO_ERR_INPUT, "%s:1: not a shockopt pareto.csv (header rank,score,...)", path);
        csv_table_free(t);
        return -1;
    }
    /* eps_PSD: a column with numbers (a run without the rig leaves it blank,
     * older files have none) */
    const char *psd_col[] = {"eps_psd", NULL};
    int jpsd = csv_table_find(t, psd_col, NULL);
    *m = 2;
    for (int i = 0; jpsd >= 0 && i < n; i++)
        if (!isnan(csv_table_value(t, i, jpsd)))
            *m = 3;
    int jt[2] = {csv_table_find(t, travel_excess_col, NULL), csv_table_find(t, travel_col, NULL)};
    if (*m == 3 && c->optimizer.travel_objective) /* the fourth objective: mount_travel_mm */
        *m = 4;
    /* the objectives are the front's, not this case's: a 4-objective front
     * ranked on 3 (found by review: rank -c with another optimizer group
     * re-ranked it without a word) */
    int made = header_objectives(path);
    if (made > 0 && made != *m && n > 0) { /* no row: *m was not read from the file (review) */
        err_set(e, SO_ERR_INPUT,
                "%s: the front was made with %d objectives (its '# settings' line), but this case "
                "gives %d (optimizer.travel_objective %s, eps_PSD %s): read it with its own case "
                "(-c) or --set optimizer.travel_objective=%s",
                path, made, *m, c->optimizer.travel_objective ? "true" : "false",
                *m >= 3 ? "in the file" : "not in the file", made == 4 ? "true" : "false");
        csv_table_free(t);
        return -1;
    }
    for (int j = 0; !rc && j < CASE_NVARS; j++)
        rc = (jx[j] = find_col(t, x_cols[j], e)) < 0;
    for (int j = 0; !rc && j < *m; j++)
        rc = (jf[j] = j == 0   ? csv_table_find(t, f0_cols, e)
                      : j == 3 ? csv_table_find(t, travel_col, e)
                               : find_col(t, f_cols[*m == 2 ? 0 : 1][j], e)) < 0;
    for (int j = 0; !rc && j < DP_G_PSD_SE; j++)
        rc = (jg[j] = find_col(t, g_cols[j], e)) < 0;
    /* the standard error is optional (older files, or a record too short) */
    const char *se_col[] = {"eps_psd_se", NULL};
    int jse = rc ? -1 : csv_table_find(t, se_col, NULL);
    const char *yield_col[] = {"yield", NULL};
    int jy = rc ? -1 : csv_table_find(t, yield_col, NULL);
    /* the levels' physical values, where the file has them (older files:
     * none): a front read with another design space is refused, not
     * relabelled (found by review: rank -c another.cfg printed 2 mm for the
     * 0.2 mm designs the objectives belong to) */
    int jv[CASE_NVARS];
    for (int j = 0; j < CASE_NVARS; j++) {
        const char *col[] = {dp_value_cols[j], NULL};
        jv[j] = rc ? -1 : csv_table_find(t, col, NULL);
    }
    if (!rc && n > 0) {
        *x = malloc(sizeof(double) * CASE_NVARS * (size_t)n);
        *f = malloc(sizeof(double) * 4 * (size_t)n);
        *g = malloc(sizeof(double) * DP_NCON * (size_t)n);
        if (!*x || !*f || !*g)
            rc = err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    }
    for (int i = 0; !rc && i < n; i++) {
        for (int j = 0; !rc && j < CASE_NVARS; j++) {
            double lv;
            if ((rc = csv_table_number(t, i, jx[j], 1, &lv, e)))
                break;
            if (lv < 1 || lv > c->levels[j].n) {
                rc = err_set_at(e, SO_ERR_INPUT, path, csv_table_line(t, i), x_cols[j],
                                "level %g is outside the case's levels 1..%d", lv, c->levels[j].n);
                break;
            }
            (*x)[(size_t)i * CASE_NVARS + j] = lv - 1;
            double got = jv[j] >= 0 ? csv_table_value(t, i, jv[j]) : NAN;
            if (isfinite(got)) /* the one rule, eval --designs' too */
                rc = case_check_level_value(c, j, (int)lv, got, path, csv_table_line(t, i),
                                            dp_value_cols[j], e);
        }
        for (int j = 0; !rc && j < *m; j++)
            rc = csv_table_number(t, i, jf[j], 0, &(*f)[(size_t)i * *m + j], e);
        if (!rc && *m == 4)
            (*f)[(size_t)i * *m + DP_F_TRAVEL] *= MM; /* mm in the file */
        for (int j = 0; !rc && j < DP_G_PSD_SE; j++)
            rc = csv_table_number(t, i, jg[j], 0, &(*g)[(size_t)i * DP_NCON + j], e);
        if (!rc) {
            double se = jse >= 0 ? csv_table_value(t, i, jse) : NAN;
            (*g)[(size_t)i * DP_NCON + DP_G_PSD_SE] = isfinite(se) && se > 0 ? -se : 0.0;
            /* the yield column is there when the yield is on (older files: none) */
            double y = jy >= 0 ? csv_table_value(t, i, jy) : NAN;
            (*g)[(size_t)i * DP_NCON + DP_G_YIELD] =
                isfinite(y) && dp_yield_on(c) ? c->optimizer.min_yield - y : 0.0;
            double tx = jt[0] >= 0 ? csv_table_value(t, i, jt[0]) : NAN;
            double tm = jt[1] >= 0 ? csv_table_value(t, i, jt[1]) : NAN;
            (*g)[(size_t)i * DP_NCON + DP_G_TRAVEL] = isfinite(tx) ? tx : 0.0;
            (*g)[(size_t)i * DP_NCON + DP_G_MOUNT] = isfinite(tm) && tm > 0 ? -tm * MM : 0.0;
        }
    }
    csv_table_free(t);
    if (rc) {
        free(*x);
        free(*f);
        free(*g);
        *x = *f = *g = NULL;
        return -1;
    }
    return n;
}

int dp_write_atomic(const char *dir, const char *name, int (*writer)(FILE *f, const void *arg),
                    const void *arg, err_t *e)
{
    /* the writers report failure by status; the step and errno come from
     * atomic_file */
    struct adapter {
        int (*writer)(FILE *, const void *);
        const void *arg;
    } a = {writer, arg};
    return atomic_file_write_in(dir, name, dp_call_writer, &a, e);
}
