/* dp_race — the separable enumeration (dp_race.h): the outer loop over the
 * stack combinations, the race of each feasible pair's mounts (opt/race),
 * the memo and the long-record front of a refined enumeration. */
#include "dp_race.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_pool.h"
#include "refine_long.h"

typedef struct {
    const damper_problem_t *dp;
    const opt_problem_t *p;
    opt_pool_t *pool; /* the run's (rung 0, the ranks) */
    int threads;
    atomic_int *cancel;
    dp_refine_progress_fn progress;
    void *arg;
    opt_memo_t *memo;         /* the enumeration's, filled at rung 0 (NULL: a refinement) */
    const opt_memo_t *screen; /* the rows the last rung reads: memo, or the refined run's */
    dp_race_stats_t *st;
    int ov[CASE_NVARS], nov, iv[CASE_NVARS], niv; /* outer (stack) and inner variables */
    int nouter, ninner;                           /* their combinations */
    /* the outer loop: each stack combination, inner variables at level 0 */
    double *xo, *fo, *go;
    int *sto, *group; /* group: the pair's group, or -1 (infeasible) */
    int *outer_of;    /* a group's combination */
    int ngroups;
    /* the raced designs, id = group * ninner + inner combination: rung 0 */
    int n;
    double *x, *f, *g;
    int *status, *rows; /* rows: each one's memo row */
    int *grp_of;        /* a refinement's: each design's group (else id / ninner) */
    /* a longer rung: the case at its record, its excitation, each result */
    case_t *cr;
    vibration_t *vr;
    vib_result_t *res;
    dp_refined_t *refined;
} race_ctx_t;

double dp_rig_seconds(const case_t *c, double record_s)
{
    return c->excitation.transient + record_s;
}

const char *dp_race_refusal(const damper_problem_t *dp, const opt_problem_t *p)
{
    uint64_t outer;
    const case_t *c = dp->c;
    if (!dp->vib || !dp_refine_enabled(c))
        return "it races on the rig up to a long record: not with --no-psd or without "
               "excitation.long_record_s > record_s";
    if (c->constraints.max_psd_error > 0 || c->constraints.mount_travel > 0 ||
        c->optimizer.travel_objective)
        return "constraints.max_psd_error, constraints.mount_travel_mm and "
               "optimizer.travel_objective judge each mount";
    if (!opt_problem_separable(p, 1, &outer))
        return "the problem declares no variables that eps_PSD alone depends on";
    return NULL;
}

/* Levels of odometer index k over vars[n] (the first fastest) into x. */
static void decode(const opt_problem_t *p, const int *vars, int n, long k, double *x)
{
    for (int j = 0; j < n; j++) {
        x[vars[j]] = (double)(k % p->levels[vars[j]]);
        k /= p->levels[vars[j]];
    }
}

static long encode(const opt_problem_t *p, const int *vars, int n, const double *x)
{
    long k = 0;
    for (int j = n - 1; j >= 0; j--)
        k = k * p->levels[vars[j]] + (long)x[vars[j]];
    return k;
}

/* The quasi-static outer loop: every stack combination; the feasible ones
 * (band, stress, yield met) become the groups. */
static int outer_loop(race_ctx_t *s, err_t *e)
{
    damper_problem_t dq;
    opt_problem_t pq;
    int rc = damper_problem_setup(&dq, s->dp->c, NULL, &pq, e);
    if (rc)
        return rc;
    size_t k = (size_t)s->nouter;
    s->xo = calloc(k * CASE_NVARS, sizeof(double));
    s->fo = malloc(sizeof(double) * 2 * k);
    s->go = malloc(sizeof(double) * DP_NCON * k);
    s->sto = malloc(sizeof(int) * k);
    s->group = malloc(sizeof(int) * k);
    s->outer_of = malloc(sizeof(int) * k);
    if (!s->xo || !s->fo || !s->go || !s->sto || !s->group || !s->outer_of)
        rc = err_set(e, SO_ERR_RUN, "out of memory for %d stack combinations", s->nouter);
    for (long o = 0; !rc && o < s->nouter; o++)
        decode(s->p, s->ov, s->nov, o, s->xo + (size_t)o * CASE_NVARS);
    if (!rc)
        opt_pool_evaluate_local(s->pool, &pq, s->nouter, s->xo, s->fo, s->go, s->sto, s->cancel);
    for (int o = 0; !rc && o < s->nouter; o++) {
        const double *g = s->go + (size_t)o * DP_NCON;
        if (s->sto[o] == OPT_CANCELLED)
            rc = err_set(e, SO_ERR_RUN, "cancelled");
        else if (s->sto[o] == OPT_EVAL_NOMEM)
            rc = err_set(e, SO_ERR_RUN, "out of memory evaluating stack combination %d", o + 1);
        s->group[o] = !s->sto[o] && g[0] <= 0 && g[1] <= 0 && g[DP_G_YIELD] <= 0 ? s->ngroups : -1;
        if (s->group[o] >= 0)
            s->outer_of[s->ngroups++] = o;
    }
    damper_problem_free(&dq);
    return rc;
}

/* The raced designs: each group's stacks with every inner combination. */
static int designs(race_ctx_t *s, err_t *e)
{
    s->n = s->ngroups * s->ninner;
    size_t k = (size_t)(s->n ? s->n : 1);
    s->x = malloc(sizeof(double) * CASE_NVARS * k);
    s->f = malloc(sizeof(double) * 3 * k);
    s->g = malloc(sizeof(double) * DP_NCON * k);
    s->status = malloc(sizeof(int) * k);
    s->rows = malloc(sizeof(int) * k);
    s->res = calloc(k, sizeof *s->res);
    if (!s->x || !s->f || !s->g || !s->status || !s->rows || !s->res)
        return err_set(e, SO_ERR_RUN, "out of memory for %d designs", s->n);
    for (int id = 0; id < s->n; id++) {
        s->status[id] = OPT_CANCELLED; /* until rung 0 evaluates it */
        double *x = s->x + (size_t)id * CASE_NVARS;
        memcpy(x, s->xo + (size_t)s->outer_of[id / s->ninner] * CASE_NVARS,
               sizeof(double) * CASE_NVARS);
        decode(s->p, s->iv, s->niv, id % s->ninner, x);
    }
    return SO_OK;
}

/* The memo in the full enumeration's order (opt_enumerate's odometer):
 * an infeasible pair's designs as the rig-less evaluation leaves them (the
 * rig skipped), the raced ones with their rung-0 values; after a cancel
 * the raced ones not evaluated are left out (as a cancelled enumerate's
 * memo holds what it evaluated). */
static int fill_memo(race_ctx_t *s, err_t *e)
{
    double total = opt_problem_space_size(s->p), x[CASE_NVARS], f[3];
    for (long k = 0; k < (long)total; k++) {
        int all[CASE_NVARS], rc;
        for (int j = 0; j < CASE_NVARS; j++)
            all[j] = j;
        decode(s->p, all, CASE_NVARS, k, x);
        long o = encode(s->p, s->ov, s->nov, x), in = encode(s->p, s->iv, s->niv, x);
        int grp = s->group[o];
        if (grp < 0) {
            f[0] = s->fo[2 * o];
            f[1] = DP_PSD_SKIPPED;
            f[2] = s->fo[2 * o + 1];
            rc = opt_memo_add(s->memo, x, f, s->go + (size_t)o * DP_NCON, s->sto[o], e);
        } else {
            int id = grp * s->ninner + (int)in;
            s->rows[id] = -1;
            if (s->status[id] == OPT_CANCELLED)
                continue;
            s->rows[id] = opt_memo_count(s->memo);
            rc = opt_memo_add(s->memo, x, s->f + (size_t)3 * id, s->g + (size_t)DP_NCON * id,
                              s->status[id], e);
        }
        if (rc)
            return err_prefix(e, "enumerate: after %ld designs", k);
    }
    return SO_OK;
}

/* Rung 0: the raced designs on the run's pool at the short record, in
 * batches (a barrier for the ranks: as many designs a rank as enumerate's),
 * the progress after each. */
static int rung_short(race_ctx_t *s, int n, const int *id, double *value, int *status, err_t *e)
{
    int batch = 64 * opt_pool_threads(s->pool);
    for (int from = 0; from < s->n && !(s->cancel && atomic_load(s->cancel)); from += batch) {
        int k = s->n - from < batch ? s->n - from : batch;
        opt_pool_evaluate(s->pool, s->p, k, s->x + (size_t)from * CASE_NVARS,
                          s->f + (size_t)3 * from, s->g + (size_t)DP_NCON * from, s->status + from,
                          s->cancel);
        if (s->progress)
            s->progress(s->arg, from + k, s->n);
    }
    /* a cancel keeps what was evaluated: the memo's short-record front is the
     * cancelled run's result (found by review: it wrote an empty front) */
    bool stopped = s->cancel && atomic_load(s->cancel);
    for (int i = 0; !stopped && i < n; i++)
        stopped = s->status[id[i]] == OPT_CANCELLED;
    if (stopped) {
        int rc = fill_memo(s, e);
        return rc ? rc : err_set(e, SO_ERR_RUN, "cancelled");
    }
    for (int i = 0; i < n; i++) {
        int st = s->status[id[i]];
        if (st == OPT_EVAL_NOMEM)
            return err_set(e, SO_ERR_RUN, "out of memory evaluating design %d", id[i] + 1);
        value[i] = s->f[(size_t)3 * id[i] + 1];
        status[i] = st;
    }
    return fill_memo(s, e);
}

/* A rung between the first and the last: the case at its record on the
 * ranks (dp_long_open_at: problem dp_race_rung_mpi_id(rung) where they serve
 * it, else this process's threads), each design's result and record kept
 * for the rung's paired comparisons. */
static int rung_between(race_ctx_t *s, int rung, int n, const int *id, double *value, int *status,
                        err_t *e)
{
    double record = s->st->record_s[rung];
    vibration_free(s->vr);
    s->vr = NULL;
    if (!s->cr && !(s->cr = malloc(sizeof *s->cr)))
        return err_set(e, SO_ERR_RUN, "out of memory");
    *s->cr = *s->dp->c;
    s->cr->excitation.record = record;
    size_t k = (size_t)(n ? n : 1);
    double *x = malloc(sizeof(double) * CASE_NVARS * k), *f = malloc(sizeof(double) * 3 * k);
    dp_long_t l = {0};
    int rc = x && f ? SO_OK : err_set(e, SO_ERR_RUN, "out of memory");
    for (size_t i = 0; f && i < 3 * k; i++)
        f[i] = NAN; /* a failed design's: never set */
    if (!rc && dp_long_open_at(s->dp, record, dp_race_rung_mpi_id(s->dp->c, rung), s->threads,
                               s->progress, s->arg, &l, e))
        rc = err_prefix(e, "race");
    if (!rc) {
        for (int i = 0; i < n; i++)
            memcpy(x + (size_t)i * CASE_NVARS, s->x + (size_t)id[i] * CASE_NVARS,
                   sizeof(double) * CASE_NVARS);
        l.total = n;
        if (s->progress) /* a front end shows the rung's runs: n of them */
            s->progress(s->arg, 0, n);
        rc = dp_long_run(&l, n, x, f, status, s->cancel, e);
    }
    if (!rc && s->cancel && atomic_load(s->cancel))
        rc = err_set(e, SO_ERR_RUN, "cancelled");
    for (int i = 0; !rc && i < n; i++) {
        vib_result_t *v = &s->res[id[i]];
        vib_result_free(v);
        if (status[i] == OPT_EVAL_NOMEM)
            rc = err_set(e, SO_ERR_RUN, "out of memory running design %d at a %g s record",
                         id[i] + 1, record);
        else if (status[i] == 0 && dp_records_take(l.records, x + (size_t)i * CASE_NVARS, &v->rec))
            rc = err_set(e, SO_ERR_RUN, "design %d ran at a %g s record and left no record",
                         id[i] + 1, record);
        v->eps = value[i] = f[3 * i];
        v->eps_se = f[3 * i + 1];
        v->mount_peak = f[3 * i + 2];
    }
    if (!rc) { /* the rung's vibration_t pairs its records */
        s->vr = l.vib;
        l.vib = NULL;
    }
    dp_long_discard(&l);
    free(x);
    free(f);
    return rc;
}

/* The last rung: the long-record front of the designs left (refine.c). */
static int rung_long(race_ctx_t *s, int n, const int *id, double *value, int *status, err_t *e)
{
    int *rows = malloc(sizeof(int) * (size_t)(n ? n : 1));
    if (!rows)
        return err_set(e, SO_ERR_RUN, "out of memory");
    for (int i = 0; i < n; i++)
        rows[i] = s->rows[id[i]];
    int rc = dp_refine_rows(s->dp, s->screen, rows, n, s->threads, s->cancel, s->progress, s->arg,
                            &s->refined, e);
    free(rows);
    for (int i = 0; !rc && i < n; i++) {
        value[i] = s->refined->eps[i];
        status[i] = s->refined->status[i];
    }
    return rc;
}

static int race_evaluate(void *ctx, int rung, int n, const int *id, double *value, int *status,
                         err_t *e)
{
    race_ctx_t *s = ctx;
    s->st->rig_runs[rung] = n;
    if (rung == 0 && s->grp_of) { /* a refinement: the screen ran them (not counted here) */
        for (int i = 0; i < n; i++) {
            value[i] = s->f[(size_t)3 * id[i] + 1];
            status[i] = 0;
        }
        return SO_OK;
    }
    s->st->simulated_s += n * dp_rig_seconds(s->dp->c, s->st->record_s[rung]);
    if (rung == 0)
        return rung_short(s, n, id, value, status, e);
    if (rung + 1 < s->st->rungs)
        return rung_between(s, rung, n, id, value, status, e);
    return rung_long(s, n, id, value, status, e);
}

/* Design id's short-record record: the run's (kept by this process's
 * threads), or, evaluated on another MPI rank, simulated here again (the
 * same excitation and solver: the same bits) and kept. */
static int short_record(race_ctx_t *s, int id, vib_record_t *out, err_t *e)
{
    const double *x = s->x + (size_t)id * CASE_NVARS;
    if (dp_records_get(s->dp->records, x, out, NULL) == SO_OK)
        return SO_OK;
    design_t d;
    vib_result_t v;
    if (dp_design_of(s->dp->c, x, &d))
        return err_set(e, SO_ERR_INPUT, "a design outside the case's levels");
    int rc = vibration_evaluate(s->dp->vib, s->dp->c, &d, &v, e);
    if (!rc)
        rc = dp_records_put(s->dp->records, x, &v.rec, e);
    if (!rc) {
        *out = v.rec; /* ownership moves */
        v.rec = (vib_record_t){0};
    }
    vib_result_free(&v);
    return rc;
}

static int race_paired(void *ctx, int rung, int a, int b, double *diff, double *se, err_t *e)
{
    race_ctx_t *s = ctx;
    if (rung > 0)
        return vibration_paired_diff(s->vr, s->cr, &s->res[b], &s->res[a], diff, se, e);
    vib_result_t va = {.eps = s->f[(size_t)3 * a + 1]}, vb = {.eps = s->f[(size_t)3 * b + 1]};
    int rc = short_record(s, a, &va.rec, e);
    if (!rc)
        rc = short_record(s, b, &vb.rec, e);
    if (!rc)
        rc = vibration_paired_diff(s->dp->vib, s->dp->c, &vb, &va, diff, se, e);
    vib_record_free(&va.rec);
    vib_record_free(&vb.rec);
    return rc;
}

/* The rungs' records: the short one, 4 times longer each, the long one last. */
int dp_race_ladder(const case_t *c, double *record_s)
{
    double r = c->excitation.record, last = c->excitation.long_record_s;
    int n = 0;
    record_s[n++] = r;
    while (r < last && n < OPT_RACE_MAX_RUNGS) {
        r = 4 * r < last && n + 1 < OPT_RACE_MAX_RUNGS ? 4 * r : last;
        record_s[n++] = r;
    }
    return n;
}

int dp_race_rung_mpi_id(const case_t *c, int rung)
{
    double r[OPT_RACE_MAX_RUNGS];
    int n = dp_race_ladder(c, r);
    int id = DP_LONG_MPI_ID + rung;
    return rung > 0 && rung < n - 1 && id < OPT_MPI_MAX_PROBLEMS ? id : -1;
}

/* The rungs' records and their standard errors' degrees of freedom: the
 * jackknife over a record's Welch segments has segments - 1 (vibration.c). */
static void ladder(const case_t *c, dp_race_stats_t *st)
{
    st->rungs = dp_race_ladder(c, st->record_s);
    for (int r = 0; r < st->rungs; r++) {
        int m = vibration_record_segments_at(c, st->record_s[r]);
        st->df[r] = m > 1 ? m - 1 : 1; /* one segment has no SE: the race keeps its designs */
    }
}

static void ctx_free(race_ctx_t *s)
{
    free(s->xo);
    free(s->fo);
    free(s->go);
    free(s->sto);
    free(s->group);
    free(s->outer_of);
    free(s->x);
    free(s->f);
    free(s->g);
    free(s->status);
    free(s->rows);
    free(s->grp_of);
    for (int i = 0; s->res && i < s->n; i++)
        vib_result_free(&s->res[i]);
    free(s->res);
    vibration_free(s->vr);
    free(s->cr);
}

/* The outer (stack) variables, that every objective but eps_PSD depends on
 * (the problem's declaration: dp_race_refusal checked it), and the inner. */
static void split_vars(race_ctx_t *s)
{
    uint64_t outer = 0;
    opt_problem_separable(s->p, 1, &outer);
    for (int j = 0; j < s->p->nvar; j++) {
        if (outer >> j & 1)
            s->ov[s->nov++] = j, s->nouter *= s->p->levels[j];
        else
            s->iv[s->niv++] = j, s->ninner *= s->p->levels[j];
    }
}

/* Both entry points' context: the variables split, the ladder in st; the
 * last rung reads screen's rows.  The enumeration adds its pool and memo. */
static void ctx_init(race_ctx_t *s, const damper_problem_t *dp, const opt_problem_t *p, int threads,
                     atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                     const opt_memo_t *screen, dp_race_stats_t *st)
{
    *s = (race_ctx_t){.dp = dp,
                      .p = p,
                      .threads = threads,
                      .cancel = cancel,
                      .progress = progress,
                      .arg = arg,
                      .screen = screen,
                      .st = st,
                      .nouter = 1,
                      .ninner = 1};
    split_vars(s);
    ladder(dp->c, st);
}

/* The race of the groups' designs; the exact objectives of each. */
static int race(race_ctx_t *s, err_t *e)
{
    double *fx = malloc(sizeof(double) * 3 * (size_t)(s->n ? s->n : 1));
    int *grp = malloc(sizeof(int) * (size_t)(s->n ? s->n : 1));
    if (!fx || !grp) {
        free(fx);
        free(grp);
        return err_set(e, SO_ERR_RUN, "out of memory for %d designs", s->n);
    }
    for (int id = 0; id < s->n; id++) {
        if (s->grp_of) { /* a refinement: the screen's values, equal within a group */
            fx[3 * id] = s->f[(size_t)3 * id];
            fx[3 * id + 2] = s->f[(size_t)3 * id + 2];
            grp[id] = s->grp_of[id];
        } else {
            int o = s->outer_of[id / s->ninner];
            fx[3 * id] = s->fo[2 * o];
            fx[3 * id + 2] = s->fo[2 * o + 1];
            grp[id] = id / s->ninner;
        }
        fx[3 * id + 1] = 0.0; /* raced */
    }
    opt_race_options_t o = {s->st->rungs, DP_RACE_ALPHA, race_evaluate, race_paired, s, {0}};
    memcpy(o.df, s->st->df, sizeof o.df);
    opt_race_result_t r;
    int rc = opt_race_run(s->n, 3, 1, fx, grp, s->ngroups > 0 ? s->ngroups : 1, &o, &r, e);
    if (!rc) {
        memcpy(s->st->k, r.k, sizeof r.k);
        s->st->comparisons = r.comparisons;
        opt_race_result_free(&r);
    }
    free(fx);
    free(grp);
    return rc;
}

/* Both entry points' end: on success the long-record front to *refined,
 * its screened count the feasible designs raced (as dp_refine's); the rest
 * freed. */
static int finish(race_ctx_t *s, int rc, dp_refined_t **refined)
{
    if (!rc && s->refined) {
        s->refined->screened = s->n;
        *refined = s->refined;
        s->refined = NULL;
    }
    dp_refined_free(s->refined);
    ctx_free(s);
    return rc;
}

int dp_race_enumerate(const damper_problem_t *dp, const opt_problem_t *p, opt_pool_t *pool,
                      int threads, atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                      opt_memo_t *memo, dp_refined_t **refined, dp_race_stats_t *st, err_t *e)
{
    *refined = NULL;
    memset(st, 0, sizeof *st);
    const char *why = dp_race_refusal(dp, p);
    if (why)
        return err_set(e, SO_ERR_INPUT, "the separable enumerate cannot run: %s", why);
    race_ctx_t s;
    ctx_init(&s, dp, p, threads, cancel, progress, arg, memo, st);
    s.pool = pool;
    s.memo = memo; /* filled at rung 0 */
    int rc = outer_loop(&s, e);
    st->stacks = s.nouter;
    st->feasible = s.ngroups;
    if (!rc)
        rc = designs(&s, e);
    if (!rc && s.ngroups == 0)
        rc = fill_memo(&s, e); /* nothing to race: the memo alone */
    else if (!rc)
        rc = race(&s, e);
    return finish(&s, rc, refined);
}

/* A screened design's place in the grouping: its stacks' odometer index. */
typedef struct {
    long key;
    int id;
} keyed_t;

static int by_key(const void *a, const void *b)
{
    const keyed_t *x = a, *y = b;
    return x->key != y->key ? (x->key > y->key) - (x->key < y->key)
                            : (x->id > y->id) - (x->id < y->id);
}

/* The refinement's designs: refine's candidates (dp_refine_candidate:
 * simulated, band and stress met, so the yield too, or the rig would have
 * been skipped), in memo order, each with its group (its stacks; groups
 * numbered in the stacks' order).  Their g and status stay the memo's: only
 * the enumeration fills s->g and s->status (rung 0 is its own there). */
static int from_memo(race_ctx_t *s, const opt_memo_t *memo, err_t *e)
{
    int total = opt_memo_count(memo);
    s->n = 0;
    for (int i = 0; i < total; i++)
        s->n += dp_refine_candidate(memo, i);
    size_t k = (size_t)(s->n ? s->n : 1);
    s->x = malloc(sizeof(double) * CASE_NVARS * k);
    s->f = malloc(sizeof(double) * 3 * k);
    s->rows = malloc(sizeof(int) * k);
    s->grp_of = malloc(sizeof(int) * k);
    s->res = calloc(k, sizeof *s->res);
    keyed_t *kd = malloc(sizeof *kd * k);
    if (!s->x || !s->f || !s->rows || !s->grp_of || !s->res || !kd) {
        free(kd);
        return err_set(e, SO_ERR_RUN, "out of memory for %d designs", s->n);
    }
    for (int i = 0, id = 0; i < total; i++) {
        if (!dp_refine_candidate(memo, i))
            continue;
        memcpy(s->x + (size_t)id * CASE_NVARS, opt_memo_x(memo, i), sizeof(double) * CASE_NVARS);
        memcpy(s->f + (size_t)3 * id, opt_memo_f(memo, i), sizeof(double) * 3);
        s->rows[id] = i;
        kd[id] = (keyed_t){encode(s->p, s->ov, s->nov, s->x + (size_t)id * CASE_NVARS), id};
        id++;
    }
    qsort(kd, (size_t)s->n, sizeof *kd, by_key);
    s->ngroups = 0;
    for (int j = 0; j < s->n; j++) {
        if (j > 0 && kd[j].key != kd[j - 1].key)
            s->ngroups++;
        s->grp_of[kd[j].id] = s->ngroups;
    }
    s->ngroups += s->n > 0;
    /* the race's bound counts one front design a group: eps_DF and eps_S
     * must be the same for every design of a pair (the problem's obj_vars) */
    int rc = SO_OK;
    for (int j = 1; !rc && j < s->n; j++) {
        const double *a = s->f + (size_t)3 * kd[j - 1].id, *b = s->f + (size_t)3 * kd[j].id;
        if (kd[j].key == kd[j - 1].key && (a[0] != b[0] || a[2] != b[2]))
            rc = err_set(e, SO_ERR_INPUT,
                         "the refinement cannot race: two designs of one stack pair differ in "
                         "eps_DF or eps_S (memo rows %d and %d), which the problem declares "
                         "the stacks' alone (obj_vars)",
                         s->rows[kd[j - 1].id] + 1, s->rows[kd[j].id] + 1);
    }
    free(kd);
    return rc;
}

int dp_race_refine(const damper_problem_t *dp, const opt_problem_t *p, const opt_memo_t *memo,
                   int threads, atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                   dp_refined_t **refined, dp_race_stats_t *st, err_t *e)
{
    *refined = NULL;
    memset(st, 0, sizeof *st);
    const char *why = dp_race_refusal(dp, p);
    if (why)
        return err_set(e, SO_ERR_INPUT, "the refinement cannot race: %s", why);
    if (p->nobj != 3) /* the refusal leaves the three; s->f holds three a design */
        return err_set(e, SO_ERR_INPUT,
                       "the refinement cannot race: it races eps_DF, eps_PSD "
                       "and eps_S only (not optimizer.travel_objective)");
    race_ctx_t s;
    ctx_init(&s, dp, p, threads, cancel, progress, arg, memo, st);
    int rc = from_memo(&s, memo, e);
    st->feasible = s.ngroups;
    st->stacks = s.n;
    if (!rc && s.n == 0) /* nothing screened: the empty long-record front */
        rc = dp_refine_rows(dp, memo, s.rows, 0, threads, cancel, progress, arg, &s.refined, e);
    else if (!rc)
        rc = race(&s, e);
    return finish(&s, rc, refined);
}
