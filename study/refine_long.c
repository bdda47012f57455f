#include "refine_long.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_pool.h"

/* Open l's long record once (a serving rank: at its first run, whichever
 * thread comes first).  SO_OK or the error of the first try. */
static int long_ready(dp_long_t *l, err_t *e)
{
    if (!l->lazy)
        return SO_OK;
    pthread_mutex_lock(&l->open_lock);
    if (!l->opened) {
        l->opened = 1;
        l->open_rc = vibration_create(l->c, true, &l->vib, e);
        if (!l->open_rc)
            l->open_rc = dp_records_create(&l->records, e);
    }
    int rc = l->open_rc;
    pthread_mutex_unlock(&l->open_lock);
    return rc;
}

/* One long run as an opt/ problem (the pool evaluates the candidates by
 * index: threads do not change the results): f = eps, se, peak travel. */
static int long_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)worker;
    (void)g;
    dp_long_t *l = ctx;
    design_t d;
    if (long_ready(l, NULL))
        return OPT_EVAL_NOMEM; /* what rank 0 opened, this rank could not: memory */
    if (dp_design_of(l->c, x, &d))
        return 1;
    vib_result_t v;
    errno = 0;
    int rc = vibration_evaluate(l->vib, l->c, &d, &v, NULL);
    if (!rc)
        rc = dp_records_put(l->records, x, &v.rec, NULL);
    f[0] = v.eps;
    f[1] = v.eps_se;
    f[2] = v.mount_peak;
    vib_result_free(&v);
    if (l->progress)
        l->progress(l->arg, atomic_fetch_add(&l->done, 1) + 1, l->total);
    return dp_eval_status(rc ? 2 : 0);
}

/* The side result of a run on a serving rank: its record (none when the
 * run failed). */
static int long_aux_get(void *ctx, const double *x, double *aux, int cap)
{
    const dp_long_t *l = ctx;
    return l->records ? dp_records_pack(l->records, x, aux, cap, true) : 0;
}

/* Rank 0: a run made on a serving rank: its record kept as if it had run
 * here, and its progress told.  Non-zero: out of memory (or a record that
 * does not add up: no verdict on the design either). */
static int long_aux_put(void *ctx, const double *x, const double *aux, int n)
{
    dp_long_t *l = ctx;
    int rc = dp_records_put_packed(l->records, x, aux, n);
    if (l->progress)
        l->progress(l->arg, atomic_fetch_add(&l->done, 1) + 1, l->total);
    return rc;
}

/* A serving rank: the long record made now (rank 0 makes its own). */
static void long_prepare(void *ctx)
{
    long_ready(ctx, NULL);
}

/* The long-record problem on l (rank 0: its records come back through
 * aux_put; a serving rank: they leave through aux_get). */
static opt_problem_t long_problem(dp_long_t *l, int serving)
{
    opt_problem_t p = {.nvar = CASE_NVARS, .nobj = 3, .eval = long_eval, .ctx = l};
    if (serving) {
        p.aux_get = long_aux_get;
        p.prepare = long_prepare;
    } else
        p.aux_put = long_aux_put;
    return p;
}

int dp_long_open(const damper_problem_t *dp, int threads, dp_refine_progress_fn progress, void *arg,
                 dp_long_t *l, err_t *e)
{
    return dp_long_open_at(dp, dp->c->excitation.long_record_s, DP_LONG_MPI_ID, threads, progress,
                           arg, l, e);
}

int dp_long_open_at(const damper_problem_t *dp, double record_s, int id, int threads,
                    dp_refine_progress_fn progress, void *arg, dp_long_t *l, err_t *e)
{
    *l = (dp_long_t){.dp = dp, .id = id, .progress = progress, .arg = arg};
    if (id > 0)
        opt_mpi_prepare(dp->mpi, id); /* the serving ranks make theirs meanwhile */
    if (!(l->c = malloc(sizeof *l->c)))
        return err_set(e, SO_ERR_RUN, "out of memory");
    *l->c = *dp->c;
    l->c->excitation.record = record_s;
    int rc = vibration_create(l->c, true, &l->vib, e);
    if (rc)
        return err_prefix(e, "the %g s record", l->c->excitation.record);
    if ((rc = dp_records_create(&l->records, e)))
        return rc;
    if ((rc = opt_pool_create(threads, &l->pool, e)))
        return rc;
    opt_mpi_use(dp->mpi, l->pool); /* rank 0 of several: the batches go across the ranks */
    return SO_OK;
}

int dp_long_run(dp_long_t *l, int n, const double *x, double *f, int *status, atomic_int *cancel,
                err_t *e)
{
    opt_problem_t p = long_problem(l, 0);
    int rc = l->id > 0 ? opt_mpi_attach_also(l->dp->mpi, l->id, &p, e) : SO_OK;
    if (rc)
        return rc;
    opt_pool_evaluate(l->pool, &p, n, x, f, NULL, status, cancel); /* unattached: here */
    if (l->id > 0)
        opt_mpi_attach_also(l->dp->mpi, l->id, NULL, NULL);
    return SO_OK;
}

int dp_long_batch(dp_long_t *l, dp_refined_t *r, int from, atomic_int *cancel, err_t *e)
{
    int n = r->n - from;
    double *f = malloc(sizeof(double) * 3 * (size_t)(n ? n : 1));
    if (!f)
        return err_set(e, SO_ERR_RUN, "out of memory");
    l->total = r->n;
    if (l->progress)
        l->progress(l->arg, from, r->n);
    int rc = dp_long_run(l, n, r->x + (size_t)from * CASE_NVARS, f, r->status + from, cancel, e);
    if (rc) {
        free(f);
        return rc;
    }
    for (int i = from; i < r->n; i++) {
        if (r->status[i] == OPT_CANCELLED)
            rc = err_set(e, SO_ERR_RUN, "cancelled during the long-record re-evaluation");
        else if (r->status[i] == OPT_EVAL_NOMEM && !rc)
            rc =
                err_set(e, SO_ERR_RUN,
                        "out of memory re-running design %d of %d at the long record", i + 1, r->n);
        r->eps[i] = f[3 * (i - from)];
        r->se[i] = f[3 * (i - from) + 1];
        r->travel[i] = f[3 * (i - from) + 2];
    }
    free(f);
    return rc;
}

void dp_long_close(dp_long_t *l, dp_refined_t *r)
{
    r->vib = l->vib;
    r->records = l->records;
    opt_pool_free(l->pool);
    free(l->c);
}

void dp_long_discard(dp_long_t *l)
{
    vibration_free(l->vib);
    dp_records_free(l->records);
    opt_pool_free(l->pool);
    free(l->c);
}

struct dp_long_serve {
    dp_long_t l;
};

int dp_long_serve_create(const damper_problem_t *dp, dp_long_serve_t **out, opt_problem_t *prob,
                         err_t *e)
{
    return dp_long_serve_create_at(dp, dp->c->excitation.long_record_s, out, prob, e);
}

int dp_long_serve_create_at(const damper_problem_t *dp, double record_s, dp_long_serve_t **out,
                            opt_problem_t *prob, err_t *e)
{
    *out = NULL;
    dp_long_serve_t *s = calloc(1, sizeof *s);
    if (!s || !(s->l.c = malloc(sizeof *s->l.c)) || pthread_mutex_init(&s->l.open_lock, NULL)) {
        if (s)
            free(s->l.c);
        free(s);
        return err_set(e, SO_ERR_RUN, "out of memory");
    }
    s->l.dp = dp;
    s->l.lazy = 1;
    *s->l.c = *dp->c;
    s->l.c->excitation.record = record_s;
    *prob = long_problem(&s->l, 1);
    *out = s;
    return SO_OK;
}

void dp_long_serve_free(dp_long_serve_t *s)
{
    if (!s)
        return;
    pthread_mutex_destroy(&s->l.open_lock);
    dp_long_discard(&s->l);
    free(s);
}
