#include "refine.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pareto.h"
#include "pool.h"
#include "refine_long.h"

int dp_refine_enabled(const case_t *c)
{
    return c->excitation.long_record_s > c->excitation.record;
}

void dp_refined_free(dp_refined_t *r)
{
    if (!r)
        return;
    free(r->x);
    free(r->eps);
    free(r->se);
    free(r->travel);
    free(r->status);
    free(r->fx);
    free(r->ff);
    free(r->fg);
    dp_records_free(r->records);
    vibration_free(r->vib);
    free(r);
}

int dp_refined_find(const dp_refined_t *r, const double *x)
{
    for (int i = 0; r && i < r->n; i++)
        if (!memcmp(r->x + (size_t)i * CASE_NVARS, x, sizeof(double) * CASE_NVARS))
            return i;
    return -1;
}

/* A screened design: its memo row and short-record record. */
typedef struct {
    int row;
    vib_result_t v; /* eps, eps_se and rec of the short record */
} screened_t;

/* The short-record record of screened design s (fetched when first needed:
 * most designs are never paired): kept by the run, or simulated again (the
 * same excitation and the same solver: the same bits). */
static int ensure_record(const damper_problem_t *dp, const opt_memo_t *memo, screened_t *s,
                         err_t *e)
{
    if (s->v.rec.band)
        return SO_OK;
    const double *x = opt_memo_x(memo, s->row);
    if (dp->records && dp_records_get(dp->records, x, &s->v.rec, NULL) == SO_OK)
        return SO_OK;
    design_t d;
    if (dp_design_of(dp->c, x, &d))
        return err_set(e, SO_ERR_INPUT, "a design outside the case's levels");
    vib_result_t again;
    int rc = vibration_evaluate(dp->vib, dp->c, &d, &again, e);
    if (!rc)
        s->v.rec = again.rec; /* ownership moves; eps as screened */
    else
        vib_result_free(&again);
    return rc;
}

int dp_refine_candidate(const opt_memo_t *memo, int i)
{
    const double *f = opt_memo_f(memo, i), *g = opt_memo_g(memo, i);
    return !opt_memo_status(memo, i) && g[0] <= 0 && g[1] <= 0 && f[1] != DP_PSD_SKIPPED &&
           g[DP_G_TRAVEL] <= 0;
}

/* The feasible, simulated designs of the run (band and stress met: their
 * eps_PSD was computed); the PSD limit is judged later on long values.  A
 * design over the travel limit at the short record is left out: the long
 * record continues the short one (the same command, the same solver), so
 * its peak is never lower there. */
static int collect(const opt_memo_t *memo, screened_t **out, int *n, err_t *e)
{
    int total = opt_memo_count(memo), k = 0;
    screened_t *s = calloc((size_t)(total ? total : 1), sizeof *s);
    if (!s)
        return err_set(e, SO_ERR_RUN, "out of memory");
    for (int i = 0; i < total; i++) {
        const double *f = opt_memo_f(memo, i), *g = opt_memo_g(memo, i);
        if (!dp_refine_candidate(memo, i))
            continue;
        s[k].v.eps = f[1];
        s[k].v.eps_se = -g[DP_G_PSD_SE];
        s[k++].row = i;
    }
    *out = s;
    *n = k;
    return SO_OK;
}

/* What the pruning compares: the m objectives, eps_PSD (1) by paired SEs;
 * f (n x m) the screened designs' objectives, front[nfront] the pruners, cv
 * scratch for their choice. */
typedef struct {
    const damper_problem_t *dp;
    const opt_memo_t *memo;
    screened_t *s;
    int n, m;
    const double *f;
    double *cv;
    int *front;
    int nfront;
    double margin;
} prune_t;

/* Design b is pruned when some short-front design a that may prune (banned
 * 0: not known to fail the travel limit at the long record) is no worse in
 * every objective but eps_PSD and better in eps_PSD by more than margin
 * paired SEs. */
static int prune(const prune_t *p, const unsigned char *banned, unsigned char *keep, err_t *e)
{
    const damper_problem_t *dp = p->dp;
    const case_t *c = dp->c;
    double limit = c->constraints.max_psd_error;
    for (int b = 0; b < p->n; b++) {
        keep[b] = 1;
        const double *fb = opt_memo_f(p->memo, p->s[b].row);
        for (int q = 0; q < p->nfront && keep[b]; q++) {
            int a = p->front[q];
            if (a == b || banned[a])
                continue;
            const double *fa = opt_memo_f(p->memo, p->s[a].row);
            int no_worse = fa[1] < fb[1];
            for (int j = 0; j < p->m; j++)
                no_worse &= j == 1 || fa[j] <= fb[j];
            if (!no_worse)
                continue;
            if (limit > 0 && !(fa[1] + p->margin * p->s[a].v.eps_se <= limit))
                continue; /* a may fail the PSD limit at the long record */
            double diff, se;
            int rc = ensure_record(dp, p->memo, &p->s[a], e);
            if (!rc)
                rc = ensure_record(dp, p->memo, &p->s[b], e);
            if (!rc)
                rc = vibration_paired_diff(dp->vib, c, &p->s[b].v, &p->s[a].v, &diff, &se, e);
            if (rc)
                return rc;
            if (diff > p->margin * se)
                keep[b] = 0;
        }
    }
    return SO_OK;
}

void dp_refined_values(const case_t *c, const opt_memo_t *memo, int row, const dp_refined_t *r,
                       int i, int m, double *f, double *cv, double *g)
{
    double limit = c->constraints.max_psd_error;
    memcpy(f, opt_memo_f(memo, row), sizeof(double) * (size_t)m);
    memcpy(g, opt_memo_g(memo, row), sizeof(double) * DP_NCON);
    f[1] = r->status[i] ? INFINITY : r->eps[i];
    g[2] = limit > 0 ? r->eps[i] - limit : 0.0;
    g[DP_G_PSD_SE] = -r->se[i];
    dp_travel_put(c, r->travel[i], f, g);
    *cv = r->status[i] ? INFINITY : fmax(0.0, g[2]) + fmax(0.0, g[DP_G_TRAVEL]);
}

/* The front of the re-evaluated designs from their long-record values. */
static int long_front(const damper_problem_t *dp, const opt_memo_t *memo, const int *rows, int m,
                      dp_refined_t *r, err_t *e)
{
    int n = r->n;
    double *f = malloc(sizeof(double) * (size_t)m * (size_t)(n ? n : 1));
    double *cv = malloc(sizeof(double) * (size_t)(n ? n : 1));
    double *g = malloc(sizeof(double) * DP_NCON * (size_t)(n ? n : 1));
    int *idx = malloc(sizeof(int) * (size_t)(n ? n : 1));
    int rc = f && cv && g && idx ? SO_OK : err_set(e, SO_ERR_RUN, "out of memory");
    for (int i = 0; !rc && i < n; i++)
        dp_refined_values(dp->c, memo, rows[i], r, i, m, f + (size_t)m * i, cv + i,
                          g + (size_t)DP_NCON * i);
    int nf = rc ? -1 : pareto_filter(f, cv, n, m, idx, e);
    if (!rc && nf < 0)
        rc = SO_ERR_RUN;
    if (!rc) {
        r->nf = nf;
        r->fx = malloc(sizeof(double) * CASE_NVARS * (size_t)(nf ? nf : 1));
        r->ff = malloc(sizeof(double) * (size_t)m * (size_t)(nf ? nf : 1));
        r->fg = malloc(sizeof(double) * DP_NCON * (size_t)(nf ? nf : 1));
        if (!r->fx || !r->ff || !r->fg)
            rc = err_set(e, SO_ERR_RUN, "out of memory");
    }
    for (int a = 0; !rc && a < nf; a++) {
        int i = idx[a];
        memcpy(r->fx + (size_t)a * CASE_NVARS, r->x + (size_t)i * CASE_NVARS,
               sizeof(double) * CASE_NVARS);
        memcpy(r->ff + (size_t)a * m, f + (size_t)m * i, sizeof(double) * (size_t)m);
        memcpy(r->fg + (size_t)a * DP_NCON, g + (size_t)DP_NCON * i, sizeof(double) * DP_NCON);
    }
    free(f);
    free(cv);
    free(g);
    free(idx);
    return rc;
}

int dp_refine(const damper_problem_t *dp, const opt_memo_t *memo, int threads, atomic_int *cancel,
              dp_refined_t **out, err_t *e)
{
    return dp_refine_progress(dp, memo, threads, cancel, NULL, NULL, out, e);
}

/* r's arrays for up to cap candidates. */
static int refined_alloc(dp_refined_t *r, int cap, err_t *e)
{
    size_t k = (size_t)(cap ? cap : 1);
    r->x = malloc(sizeof(double) * CASE_NVARS * k);
    r->eps = malloc(sizeof(double) * k);
    r->se = malloc(sizeof(double) * k);
    r->travel = malloc(sizeof(double) * k);
    r->status = calloc(k, sizeof(int));
    return r->x && r->eps && r->se && r->travel && r->status
               ? SO_OK
               : err_set(e, SO_ERR_RUN, "out of memory");
}

/* Screened design b among r's candidates (once): rows[] its memo row, slot[b]
 * its index. */
static void enqueue(const prune_t *p, dp_refined_t *r, int *rows, int *slot, int b)
{
    if (slot[b] >= 0)
        return;
    slot[b] = r->n;
    rows[r->n] = p->s[b].row;
    memcpy(r->x + (size_t)r->n * CASE_NVARS, opt_memo_x(p->memo, p->s[b].row),
           sizeof(double) * CASE_NVARS);
    r->n++;
}

/* r's candidates from `from` on at the long record. */
static int run_new(dp_long_t *l, dp_refined_t *r, int from, atomic_int *cancel, err_t *e)
{
    return r->n > from ? dp_long_batch(l, r, from, cancel, e) : SO_OK;
}

/* The pruners are the short-record front of the designs not known to fail
 * the travel limit at the long record, each run there first: one that
 * exceeds it there is banned and the front is taken again without it
 * (designs only it dominated join the front), until every pruner meets the
 * limit; without a limit the first front.  Then every design the pruners do
 * not prune is run too.  rows[] gets each candidate's memo row. */
static int choose_and_run(prune_t *p, dp_long_t *l, dp_refined_t *r, int *rows, int *slot,
                          unsigned char *keep, unsigned char *banned, atomic_int *cancel, err_t *e)
{
    double travel_limit = p->dp->c->constraints.mount_travel;
    for (int b = 0; b < p->n; b++) /* slot: candidate index of screened design b, or -1 */
        slot[b] = -1;
    int rc = SO_OK;
    for (bool again = true; again && !rc;) {
        for (int b = 0; b < p->n; b++)
            p->cv[b] = banned[b] ? INFINITY : 0.0;
        if ((p->nfront = pareto_filter(p->f, p->cv, p->n, p->m, p->front, e)) < 0)
            return SO_ERR_RUN;
        int from = r->n;
        for (int q = 0; q < p->nfront; q++)
            enqueue(p, r, rows, slot, p->front[q]);
        rc = run_new(l, r, from, cancel, e);
        again = false;
        for (int q = 0; !rc && travel_limit > 0 && q < p->nfront; q++) {
            int a = p->front[q], k = slot[a];
            if (!r->status[k] && r->travel[k] > travel_limit)
                banned[a] = 1, again = true;
        }
    }
    if (!rc)
        rc = prune(p, banned, keep, e);
    int from = r->n;
    for (int b = 0; !rc && b < p->n; b++)
        if (keep[b])
            enqueue(p, r, rows, slot, b);
    return rc ? rc : run_new(l, r, from, cancel, e);
}

int dp_refine_progress(const damper_problem_t *dp, const opt_memo_t *memo, int threads,
                       atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                       dp_refined_t **out, err_t *e)
{
    *out = NULL;
    const case_t *c = dp->c;
    if (!dp->vib || !dp_refine_enabled(c))
        return err_set(e, SO_ERR_INPUT, "no long record to refine with (excitation.long_record_s)");
    int m = dp_objectives(c, true);
    screened_t *s = NULL;
    int n = 0;
    int rc = collect(memo, &s, &n, e);
    if (rc)
        return rc;
    dp_long_t l = {0};
    dp_refined_t *r = calloc(1, sizeof *r);
    double *f = malloc(sizeof(double) * (size_t)m * (size_t)(n ? n : 1));
    double *cv = calloc((size_t)(n ? n : 1), sizeof(double));
    int *front = malloc(sizeof(int) * (size_t)(n ? n : 1));
    int *rows = malloc(sizeof(int) * 2 * (size_t)(n ? n : 1)); /* rows, then slots */
    unsigned char *flags = calloc(2 * (size_t)(n ? n : 1), 1); /* keep, banned */
    if (!r || !f || !cv || !front || !rows || !flags || refined_alloc(r, n, e)) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    r->record_s = c->excitation.long_record_s;
    r->screened = n;
    /* the short-record fronts, the PSD limit left out: the long record judges it */
    for (int i = 0; i < n; i++)
        memcpy(f + (size_t)m * i, opt_memo_f(memo, s[i].row), sizeof(double) * (size_t)m);
    prune_t p = {dp, memo,
                 s,  n,
                 m,  f,
                 cv, front,
                 0,  c->optimizer.refine_margin_se > 0 ? c->optimizer.refine_margin_se : 2.0};
    if ((rc = dp_long_open(dp, threads, progress, arg, &l, e)) ||
        (rc = choose_and_run(&p, &l, r, rows, rows + n, flags, flags + n, cancel, e)) ||
        (rc = long_front(dp, memo, rows, m, r, e)))
        goto cleanup;
cleanup:
    if (r)
        dp_long_close(&l, r);
    else
        dp_long_discard(&l);
    for (int i = 0; s && i < n; i++)
        vib_result_free(&s[i].v);
    free(s);
    free(f);
    free(cv);
    free(front);
    free(rows);
    free(flags);
    if (rc) {
        dp_refined_free(r);
        return rc;
    }
    *out = r;
    return SO_OK;
}

int dp_refine_rows(const damper_problem_t *dp, const opt_memo_t *memo, const int *rows, int n,
                   int threads, atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                   dp_refined_t **out, err_t *e)
{
    *out = NULL;
    if (!dp->vib || !dp_refine_enabled(dp->c))
        return err_set(e, SO_ERR_INPUT, "no long record to refine with (excitation.long_record_s)");
    dp_long_t l = {0};
    dp_refined_t *r = calloc(1, sizeof *r);
    int rc = r ? refined_alloc(r, n, e) : err_set(e, SO_ERR_RUN, "out of memory");
    if (!rc) {
        r->record_s = dp->c->excitation.long_record_s;
        r->screened = n;
        for (int i = 0; i < n; i++)
            memcpy(r->x + (size_t)i * CASE_NVARS, opt_memo_x(memo, rows[i]),
                   sizeof(double) * CASE_NVARS);
        r->n = n;
        if (!(rc = dp_long_open(dp, threads, progress, arg, &l, e)) &&
            !(rc = run_new(&l, r, 0, cancel, e)))
            rc = long_front(dp, memo, rows, dp_objectives(dp->c, true), r, e);
    }
    if (r)
        dp_long_close(&l, r);
    if (rc) {
        dp_refined_free(r);
        return rc;
    }
    *out = r;
    return SO_OK;
}
