#include "seeding.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const opt_problem_t *inner;
    opt_memo_t *cache;
    pthread_mutex_t *lock;
    double w[OPT_MAX_OBJ], scale[OPT_MAX_OBJ];
    err_t err; /* the first evaluation that could not be cached (lock held) */
} ws_ctx_t;

/* Eq. 2: the weighted sum of the inner objectives fi into f[0]. */
static void scalarize(const ws_ctx_t *w, const double *fi, double *f)
{
    f[0] = 0;
    for (int j = 0; j < w->inner->nobj; j++)
        f[0] += w->w[j] * fi[j] / w->scale[j]; /* eq. 2 */
}

/* The scalarized problem: eq. 2 on the inner objectives, same constraints. */
static int ws_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    ws_ctx_t *w = ctx;
    const opt_problem_t *p = w->inner;
    double fi[OPT_MAX_OBJ], gi[OPT_MAX_CON];
    int st;
    pthread_mutex_lock(w->lock);
    int k = opt_memo_find(w->cache, x);
    if (k >= 0) {
        memcpy(fi, opt_memo_f(w->cache, k), sizeof(double) * p->nobj);
        if (p->ncon)
            memcpy(gi, opt_memo_g(w->cache, k), sizeof(double) * p->ncon);
        st = opt_memo_status(w->cache, k);
    }
    pthread_mutex_unlock(w->lock);
    if (k < 0) {
        st = p->eval(p->ctx, worker, x, fi, gi);
        if (st == OPT_EVAL_NOMEM)
            return st; /* no verdict: the weighted-sum run fails with it */
        pthread_mutex_lock(w->lock);
        err_t e;
        if (opt_memo_find(w->cache, x) < 0 && opt_memo_add(w->cache, x, fi, gi, st, &e)) {
            if (!w->err.code)
                w->err = e;
            st = OPT_EVAL_NOMEM; /* the main run would miss it: stop */
        }
        pthread_mutex_unlock(w->lock);
    }
    scalarize(w, fi, f);
    if (p->ncon)
        memcpy(g, gi, sizeof(double) * p->ncon);
    return st;
}

/* A batch of the scalarized problem: the designs not in the cache are
 * evaluated as a batch of the inner problem on the same pool (so that they
 * go where its batches go: across the MPI ranks, opt/mpi_pool.h), cached,
 * and every design scalarized as ws_eval does it.  Out of memory for the
 * batch: design by design (ws_eval), with the same numbers. */
static void ws_batch(void *ctx, opt_pool_t *pool, int n, const double *x, double *f, double *g,
                     int *st, atomic_int *cancel)
{
    ws_ctx_t *w = ctx;
    const opt_problem_t *p = w->inner;
    int nv = p->nvar, nf = p->nobj, nc = p->ncon;
    int *at = malloc(sizeof *at * (size_t)n);
    double *xs = calloc((size_t)n * nv, sizeof *xs); /* zeroed: GCC cannot see k's rows filled */
    double *fs = malloc(sizeof *fs * (size_t)n * nf);
    double *gs = malloc(sizeof *gs * ((size_t)n * nc + 1));
    int *ss = malloc(sizeof *ss * (size_t)n);
    if (!at || !xs || !fs || !gs || !ss) {
        for (int i = 0; i < n; i++)
            st[i] = cancel && atomic_load(cancel)
                        ? OPT_CANCELLED
                        : ws_eval(w, 0, x + (size_t)i * nv, f + i, nc ? g + (size_t)i * nc : NULL);
        goto done;
    }
    int k = 0;                   /* the designs the cache lacks, packed */
    pthread_mutex_lock(w->lock); /* the cache is ws_eval's too */
    for (int i = 0; i < n; i++)
        if (opt_memo_find(w->cache, x + (size_t)i * nv) < 0) {
            at[k] = i;
            memcpy(xs + (size_t)k++ * nv, x + (size_t)i * nv, sizeof *xs * (size_t)nv);
        }
    pthread_mutex_unlock(w->lock);
    if (k > 0)
        opt_pool_evaluate(pool, p, k, xs, fs, nc ? gs : NULL, ss, cancel);
    pthread_mutex_lock(w->lock);
    for (int q = 0; q < k; q++) {
        err_t e;
        if (ss[q] == OPT_CANCELLED || ss[q] == OPT_EVAL_NOMEM)
            continue; /* no verdict: not cached (ws_eval's rule) */
        if (opt_memo_find(w->cache, xs + (size_t)q * nv) < 0 &&
            opt_memo_add(w->cache, xs + (size_t)q * nv, fs + (size_t)q * nf,
                         nc ? gs + (size_t)q * nc : NULL, ss[q], &e)) {
            if (!w->err.code)
                w->err = e;
            ss[q] = OPT_EVAL_NOMEM; /* the main run would miss it: stop */
        }
    }
    for (int i = 0, q = 0; i < n; i++) {
        if (q < k && at[q] == i) {
            st[i] = ss[q];
            if (ss[q] != OPT_CANCELLED && ss[q] != OPT_EVAL_NOMEM) { /* else no numbers */
                scalarize(w, fs + (size_t)q * nf, f + i);
                if (nc)
                    memcpy(g + (size_t)i * nc, gs + (size_t)q * nc, sizeof *g * (size_t)nc);
            }
            q++;
            continue;
        }
        int r = opt_memo_find(w->cache, x + (size_t)i * nv);
        st[i] = opt_memo_status(w->cache, r);
        scalarize(w, opt_memo_f(w->cache, r), f + i);
        if (nc)
            memcpy(g + (size_t)i * nc, opt_memo_g(w->cache, r), sizeof *g * (size_t)nc);
    }
    pthread_mutex_unlock(w->lock);
done:
    free(at);
    free(xs);
    free(fs);
    free(gs);
    free(ss);
}

static int lex_less(const double *a, const double *b, int n)
{
    for (int j = 0; j < n; j++)
        if (a[j] != b[j])
            return a[j] < b[j];
    return 0;
}

int opt_weighted_sum_best(const opt_memo_t *m, int nvar, int nobj, int ncon, const double *w,
                          const double *scale)
{
    int best = -1;
    double bv = INFINITY;
    for (int i = 0; i < opt_memo_count(m); i++) {
        if (opt_memo_status(m, i))
            continue;
        int feas = 1;
        for (int j = 0; j < ncon; j++)
            feas &= opt_memo_g(m, i)[j] <= 0;
        if (!feas)
            continue;
        double v = 0;
        for (int j = 0; j < nobj; j++)
            v += w[j] * opt_memo_f(m, i)[j] / scale[j];
        /* ties go to the smallest x: the cache is in completion order, which
         * depends on the threads, and a variable that changes no objective
         * makes ties common */
        if (v < bv ||
            (v == bv && best >= 0 && lex_less(opt_memo_x(m, i), opt_memo_x(m, best), nvar))) {
            bv = v;
            best = i;
        }
    }
    return best;
}

/* One short single-objective run of weighting w (its index run): SO_OK, or
 * the failure with e set. */
static int weighted_run(const opt_problem_t *sp, const nsga2_options_t *o, int pop, int gens,
                        int run, ws_ctx_t *w, err_t *e)
{
    nsga2_options_t so = *o;
    so.population = pop;
    so.generations = gens;
    so.seed = o->seed * 1000003ULL + (uint64_t)run + 1;
    so.n_initial = 0;
    so.progress = NULL;
    so.stall_generations = 0;
    so.max_evaluations = 0;
    nsga2_t *s = NULL;
    int rc = nsga2_create(sp, &so, &s, e);
    if (!rc && nsga2_run(s) == NSGA2_FAILED) {
        rc = nsga2_error(s, e);
        if (w->err.code) /* the cache's reason, not only "out of memory evaluating" */
            *e = w->err;
    }
    nsga2_free(s);
    if (rc)
        err_prefix(e, "weighted-sum seeding, run %d of %d", run + 1, w->inner->nobj + 1);
    return rc;
}

int opt_weighted_sum_seeds(const opt_problem_t *p, const nsga2_options_t *o, int pop, int gens,
                           double *seeds, opt_memo_t *cache, err_t *e)
{
    pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
    ws_ctx_t w = {p, cache, &lock, {0}, {0}, {0}};
    opt_problem_t sp = *p;
    sp.nobj = 1;
    sp.eval = ws_eval;
    sp.ctx = &w;
    sp.screen = NULL; /* p's own hooks take p's ctx, not w */
    sp.aux_get = NULL;
    sp.aux_put = NULL;
    sp.prepare = NULL;
    sp.batch = ws_batch;
    int ns = 0;
    double ideal[OPT_MAX_OBJ];
    for (int j = 0; j < OPT_MAX_OBJ; j++)
        ideal[j] = 1.0; /* scale when a single-objective run found nothing feasible */
    for (int run = 0; run <= p->nobj; run++) {
        for (int j = 0; j < p->nobj; j++) {
            w.w[j] = run < p->nobj ? (j == run) : 1.0 / p->nobj;
            w.scale[j] = run < p->nobj ? 1.0 : fmax(fabs(ideal[j]), 1e-12);
        }
        err_t re = {0};
        if (weighted_run(&sp, o, pop, gens, run, &w, &re)) {
            pthread_mutex_destroy(&lock);
            if (e)
                *e = re;
            return -1;
        }
        if (o->cancel && atomic_load(o->cancel))
            break;
        /* the best of this weighting among everything evaluated so far */
        int k = opt_weighted_sum_best(cache, p->nvar, p->nobj, p->ncon, w.w, w.scale);
        if (k < 0)
            continue;
        if (run < p->nobj)
            ideal[run] = opt_memo_f(cache, k)[run];
        int dup = 0;
        for (int a = 0; a < ns; a++)
            dup |= !memcmp(seeds + (size_t)a * p->nvar, opt_memo_x(cache, k),
                           sizeof(double) * p->nvar);
        if (!dup)
            memcpy(seeds + (size_t)ns++ * p->nvar, opt_memo_x(cache, k), sizeof(double) * p->nvar);
    }
    pthread_mutex_destroy(&lock);
    return ns;
}
