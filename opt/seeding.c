#include "seeding.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

typedef struct {
    const opt_problem_t *inner;
    opt_memo_t *cache;
    pthread_mutex_t *lock;
    double w[OPT_MAX_OBJ], scale[OPT_MAX_OBJ];
} ws_ctx_t;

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
        pthread_mutex_lock(w->lock);
        if (opt_memo_find(w->cache, x) < 0)
            opt_memo_add(w->cache, x, fi, gi, st); /* out of memory: just not cached */
        pthread_mutex_unlock(w->lock);
    }
    f[0] = 0;
    for (int j = 0; j < p->nobj; j++)
        f[0] += w->w[j] * fi[j] / w->scale[j]; /* eq. 2 */
    if (p->ncon)
        memcpy(g, gi, sizeof(double) * p->ncon);
    return st;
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

int opt_weighted_sum_seeds(const opt_problem_t *p, const nsga2_options_t *o, int pop, int gens,
                           double *seeds, opt_memo_t *cache)
{
    pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
    ws_ctx_t w = {p, cache, &lock, {0}, {0}};
    opt_problem_t sp = *p;
    sp.nobj = 1;
    sp.eval = ws_eval;
    sp.ctx = &w;
    int ns = 0;
    double ideal[OPT_MAX_OBJ];
    for (int j = 0; j < OPT_MAX_OBJ; j++)
        ideal[j] = 1.0; /* scale when a single-objective run found nothing feasible */
    for (int run = 0; run <= p->nobj; run++) {
        for (int j = 0; j < p->nobj; j++) {
            w.w[j] = run < p->nobj ? (j == run) : 1.0 / p->nobj;
            w.scale[j] = run < p->nobj ? 1.0 : fmax(fabs(ideal[j]), 1e-12);
        }
        nsga2_options_t so = *o;
        so.population = pop;
        so.generations = gens;
        so.seed = o->seed * 1000003ULL + (uint64_t)run + 1;
        so.n_initial = 0;
        so.progress = NULL;
        so.stall_generations = 0;
        so.max_evaluations = 0;
        nsga2_t *s = NULL;
        if (nsga2_create(&sp, &so, &s, NULL))
            break;
        nsga2_run(s);
        nsga2_free(s);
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
