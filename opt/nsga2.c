/* nsga2 — the generation loop: create, the first population, evaluation
 * through the memo and the pool, ranking, the archive, elitist survival.
 * Variation is in nsga2_vary.c, the progress record and stop rules in
 * nsga2_progress.c, the checkpoint in checkpoint.c (nsga2_impl.h). */
#include "nsga2.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hash.h"
#include "nsga2_impl.h"

static int lex_less(const double *a, const double *b, int n)
{
    for (int j = 0; j < n; j++)
        if (a[j] != b[j])
            return a[j] < b[j];
    return 0;
}

double nsga2_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void nsga2_default_options(nsga2_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->population = 100;
    o->generations = 100;
    o->seed = 1;
    o->threads = 1;
    o->pareto_fraction = 1.0;
    o->crossover_fraction = 0.9;
    o->mutation_rate = 0.0;
    o->eta_c = 20.0; /* Deb's reference code */
    o->eta_m = 20.0;
    o->hv_tolerance = 1e-4;
    o->hv_ref_margin = 0.1;
}

const char *nsga2_stop_name(nsga2_stop_t r)
{
    static const char *const names[] = {"running",    "generation limit",  "evaluation limit",
                                        "time limit", "hypervolume stall", "cancelled",
                                        "failed"};
    return names[r];
}

double nsga2_violation(const nsga2_t *s, const double *g, int status)
{
    if (status != 0)
        return INFINITY;
    double v = 0;
    for (int j = 0; j < s->nc; j++)
        v += g[j] > 0 ? g[j] : 0;
    return v;
}

typedef struct {
    const double *x;
    int nv, i;
} xkey_t;

static int cmp_xkey(const void *a, const void *b)
{
    const xkey_t *p = a, *q = b;
    if (lex_less(p->x, q->x, p->nv))
        return -1;
    if (lex_less(q->x, p->x, p->nv))
        return 1;
    return (p->i > q->i) - (p->i < q->i);
}

/* Worker threads filled the warm cache in completion order: import it in
 * design order so the run does not depend on scheduling. */
static int import_warm(nsga2_t *s, const opt_memo_t *w, err_t *e)
{
    int nw = opt_memo_count(w);
    xkey_t *k = malloc(sizeof(xkey_t) * (size_t)nw);
    if (!k)
        return err_set(e, SO_ERR_RUN, "optimizer: out of memory importing %d evaluations", nw);
    for (int i = 0; i < nw; i++)
        k[i] = (xkey_t){opt_memo_x(w, i), s->nv, i};
    qsort(k, (size_t)nw, sizeof *k, cmp_xkey);
    int rc = SO_OK;
    for (int a = 0; a < nw && !rc; a++) {
        int i = k[a].i;
        rc = opt_memo_add(s->memo, opt_memo_x(w, i), opt_memo_f(w, i), opt_memo_g(w, i),
                          opt_memo_status(w, i), e);
        if (!rc && opt_memo_status(w, i) == 0 && nsga2_violation(s, opt_memo_g(w, i), 0) <= 0)
            rc = opt_archive_add(s->archive, opt_memo_x(w, i), opt_memo_f(w, i), opt_memo_g(w, i),
                                 e);
    }
    free(k);
    const double *ax, *af; /* filtered now: nsga2_front never allocates */
    if (!rc && opt_archive_get(s->archive, &ax, &af, NULL, e) < 0)
        rc = e ? e->code : SO_ERR_RUN;
    if (rc) {
        err_prefix(e, "optimizer: importing the seeding's %d evaluations", nw);
        return rc;
    }
    s->unique = s->evaluations = nw; /* made in this run, before gen 0 */
    return SO_OK;
}

static int alloc_state(nsga2_t *s, err_t *e)
{
    size_t n = (size_t)s->N, n2 = 2 * n;
    s->x = calloc(n2 * s->nv, sizeof(double));
    s->f = calloc(n2 * s->m, sizeof(double));
    s->g = calloc(n2 * s->gw, sizeof(double));
    s->cv = calloc(n2, sizeof(double));
    s->st = calloc(n2, sizeof(int));
    s->rank = calloc(n2, sizeof(int));
    s->crowd = calloc(n2, sizeof(double));
    s->sx = malloc(sizeof(double) * n * s->nv);
    s->sf = malloc(sizeof(double) * n * s->m);
    s->sg = malloc(sizeof(double) * n * s->gw);
    s->scv = malloc(sizeof(double) * n);
    s->sst = malloc(sizeof(int) * n);
    s->sel = malloc(sizeof(int) * n);
    s->order = malloc(sizeof(int) * n2);
    s->taken = malloc(n2);
    s->src = malloc(sizeof(int) * n);
    s->ms = malloc(sizeof(int) * n);
    s->mx = calloc(n * s->nv, sizeof(double));
    s->mf = malloc(sizeof(double) * n * s->m);
    s->mg = malloc(sizeof(double) * n * s->gw);
    s->hv = calloc((size_t)s->o.generations + 2, sizeof(double));
    size_t cap = 16; /* at most n rows at a time: at most half full */
    while (cap < 2 * n)
        cap <<= 1;
    s->rowset = malloc(sizeof(int) * cap);
    s->rowmask = cap - 1;
    if (!s->x || !s->f || !s->g || !s->cv || !s->st || !s->rank || !s->crowd || !s->sx || !s->sf ||
        !s->sg || !s->scv || !s->sst || !s->sel || !s->order || !s->taken || !s->src || !s->ms ||
        !s->mx || !s->mf || !s->mg || !s->hv || !s->rowset)
        return err_set(e, SO_ERR_RUN, "optimizer: out of memory for a population of %d", s->N);
    int rc = pareto_ws_create((int)n2, &s->ws, e);
    if (!rc)
        rc = opt_archive_create(s->nv, s->m, s->nc, &s->archive, e);
    if (!rc && opt_problem_discrete(&s->p))
        rc = opt_memo_create(s->nv, s->m, s->nc, &s->memo, e);
    if (rc) {
        err_prefix(e, "optimizer");
        return rc;
    }
    if (s->o.pool) { /* the caller's (its backend may reach other processes) */
        s->pool = s->o.pool;
        return SO_OK;
    }
    if ((rc = opt_pool_create(s->o.threads, &s->pool, e)))
        err_prefix(e, "optimizer");
    return rc;
}

int nsga2_create(const opt_problem_t *p, const nsga2_options_t *o, nsga2_t **out, err_t *e)
{
    *out = NULL;
    if (p->nvar < 1 || p->nvar > OPT_MAX_VARS || p->nobj < 1 || p->nobj > OPT_MAX_OBJ ||
        p->ncon < 0 || p->ncon > OPT_MAX_CON)
        return err_set(e, SO_ERR_INPUT,
                       "optimizer: %d variables (1..%d), %d objectives (1..%d), %d constraints "
                       "(0..%d)",
                       p->nvar, OPT_MAX_VARS, p->nobj, OPT_MAX_OBJ, p->ncon, OPT_MAX_CON);
    if (o->population < 4 || o->population > NSGA2_MAX_POPULATION)
        return err_set(e, SO_ERR_INPUT, "optimizer: population %d outside 4..%d", o->population,
                       NSGA2_MAX_POPULATION);
    if (o->generations < 0 || o->generations > 1000000000)
        return err_set(e, SO_ERR_INPUT, "optimizer: %d generations", o->generations);
    if (o->n_initial < 0 || (o->n_initial > 0 && !o->initial))
        return err_set(e, SO_ERR_INPUT, "optimizer: %d initial designs", o->n_initial);
    for (int j = 0; j < p->nvar; j++) /* a continuous variable's bounds; equal: it is fixed */
        if (p->levels[j] <= 0 && !(p->lower[j] <= p->upper[j]))
            return err_set(e, SO_ERR_INPUT,
                           "optimizer: variable %d's bounds [%g, %g]: the lower above the upper",
                           j + 1, p->lower[j], p->upper[j]);
    nsga2_t *s = calloc(1, sizeof *s);
    if (!s)
        return err_set(e, SO_ERR_RUN, "optimizer: out of memory");
    s->p = *p;
    s->o = *o;
    s->N = o->population + (o->population % 2); /* even: offspring come in pairs */
    s->nv = p->nvar;
    s->m = p->nobj;
    s->nc = p->ncon;
    s->gw = p->ncon ? p->ncon : 1;
    s->gen = -1;
    s->hv_gen = -2;
    int rc = alloc_state(s, e);
    if (!rc && s->memo && o->warm && opt_memo_count(o->warm) > 0)
        rc = import_warm(s, o->warm, e);
    if (rc) {
        nsga2_free(s);
        return rc;
    }
    s->t0 = nsga2_now();
    *out = s;
    return SO_OK;
}

void nsga2_free(nsga2_t *s)
{
    if (!s)
        return;
    if (s->pool != s->o.pool)
        opt_pool_free(s->pool);
    opt_memo_free(s->memo);
    opt_archive_free(s->archive);
    pareto_ws_free(s->ws);
    void *bufs[] = {s->x,     s->f,  s->g,   s->cv,  s->st,  s->rank,  s->crowd, s->sx,
                    s->sf,    s->sg, s->scv, s->sst, s->sel, s->order, s->src,   s->ms,
                    s->taken, s->mx, s->mf,  s->mg,  s->hv,  s->hvbuf, s->rowset};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++)
        free(bufs[i]);
    free(s);
}

/* The step failed; s->err says why. */
static nsga2_stop_t failed(nsga2_t *s)
{
    if (!s->err.code)
        err_set(&s->err, SO_ERR_RUN, "optimizer: failed at generation %d", s->gen + 1);
    return s->stop = NSGA2_FAILED;
}

static uint64_t row_hash(const nsga2_t *s, const double *x)
{
    return hash_fnv1a(HASH_FNV1A_INIT, x, sizeof(double) * (size_t)s->nv);
}

void nsga2_rows_clear(nsga2_t *s)
{
    memset(s->rowset, 0xff, sizeof(int) * (s->rowmask + 1));
}

int nsga2_rows_find(const nsga2_t *s, const double *rows, const double *x)
{
    for (size_t h = row_hash(s, x) & s->rowmask;; h = (h + 1) & s->rowmask) {
        int k = s->rowset[h];
        if (k < 0 || !memcmp(rows + (size_t)k * s->nv, x, sizeof(double) * s->nv))
            return k;
    }
}

void nsga2_rows_add(nsga2_t *s, const double *rows, int k)
{
    size_t h = row_hash(s, rows + (size_t)k * s->nv) & s->rowmask;
    while (s->rowset[h] >= 0)
        h = (h + 1) & s->rowmask;
    s->rowset[h] = k;
}

/* The designs of a batch to evaluate: src[i] is where design i's result
 * comes from (-2 - k: memo row k; j >= 0: the j-th distinct new design,
 * copied to s->mx).  Returns the number of new designs. */
static int distinct_new(nsga2_t *s, int n, const double *x)
{
    int *src = s->src, nm = 0;
    if (s->memo)
        nsga2_rows_clear(s);
    for (int i = 0; i < n; i++) {
        const double *xi = x + (size_t)i * s->nv;
        src[i] = -1;
        if (s->memo) {
            int k = opt_memo_find(s->memo, xi);
            if (k >= 0) {
                src[i] = -2 - k; /* from the memo */
                continue;
            }
            src[i] = nsga2_rows_find(s, s->mx, xi); /* the same design twice in this batch */
            if (src[i] >= 0)
                continue;
        }
        memcpy(s->mx + (size_t)nm * s->nv, xi, sizeof(double) * s->nv);
        if (s->memo)
            nsga2_rows_add(s, s->mx, nm);
        src[i] = nm++;
    }
    return nm;
}

/* Design i of the batch gets its result from where distinct_new said. */
static void gather(nsga2_t *s, int n, double *f, double *g, int *st, double *cv)
{
    for (int i = 0; i < n; i++) {
        const double *fi, *gi;
        int sti, src = s->src[i];
        if (src <= -2) {
            fi = opt_memo_f(s->memo, -2 - src);
            gi = opt_memo_g(s->memo, -2 - src);
            sti = opt_memo_status(s->memo, -2 - src);
        } else {
            fi = s->mf + (size_t)src * s->m;
            gi = s->mg + (size_t)src * s->nc;
            sti = s->ms[src];
        }
        memcpy(f + (size_t)i * s->m, fi, sizeof(double) * s->m);
        if (s->nc)
            memcpy(g + (size_t)i * s->nc, gi, sizeof(double) * s->nc);
        st[i] = sti;
        if (sti != 0)
            for (int j = 0; j < s->m; j++)
                f[(size_t)i * s->m + j] = INFINITY; /* a failed design is never chosen */
        cv[i] = nsga2_violation(s, g + (size_t)i * s->nc, sti);
    }
}

/* Evaluate n designs through the memo and the pool: 0; 1 if cancelled (then
 * nothing of this batch is kept, memo and counters, so the state stays that
 * of the last complete generation and a resume replays it exactly); -1 with
 * s->err set when an evaluation or the memo ran out of memory. */
static int evaluate(nsga2_t *s, int n, const double *x, double *f, double *g, int *st, double *cv)
{
    double t0 = nsga2_now();
    int nm = distinct_new(s, n, x), rc = 0;
    opt_pool_evaluate(s->pool, &s->p, nm, s->mx, s->mf, s->mg, s->ms, s->o.cancel);
    for (int j = 0; j < nm && !rc; j++)
        if (s->ms[j] == OPT_CANCELLED)
            rc = 1;
    for (int j = 0; j < nm && !rc; j++)
        if (s->ms[j] == OPT_EVAL_NOMEM) {
            err_set(&s->err, SO_ERR_RUN,
                    "optimizer: out of memory evaluating the designs of generation %d", s->gen + 1);
            rc = -1;
        }
    for (int j = 0; j < nm && !rc; j++) {
        if (s->memo && opt_memo_add(s->memo, s->mx + (size_t)j * s->nv, s->mf + (size_t)j * s->m,
                                    s->mg + (size_t)j * s->nc, s->ms[j], &s->err)) {
            err_prefix(&s->err, "optimizer");
            rc = -1;
        }
        s->unique++;
    }
    if (!rc) {
        gather(s, n, f, g, st, cv);
        s->evaluations += n;
    }
    s->timing.eval += nsga2_now() - t0;
    return rc;
}

/* Rank and crowding of the first n members of the arrays. */
static int rank_and_crowd(nsga2_t *s, int n)
{
    double t0 = nsga2_now();
    int nf = pareto_rank_crowd(s->ws, s->f, s->cv, n, s->m, s->rank, s->crowd);
    s->timing.sort += nsga2_now() - t0;
    if (nf < 0)
        return err_set(&s->err, SO_ERR_RUN, "optimizer: %d designs to sort, room for %d", n,
                       2 * s->N);
    return SO_OK;
}

/* Members [from, to) that are feasible and on the first front go to the
 * archive, in index order (= evaluation order).  Every other feasible design
 * evaluated is dominated by one of them or by one archived before, so the
 * archive gets the same set as if every evaluation were offered.  It is left
 * filtered, so that nsga2_front never allocates. */
static int archive_front(nsga2_t *s, int from, int to)
{
    double t0 = nsga2_now();
    int rc = SO_OK;
    for (int i = from; i < to && !rc; i++)
        if (s->rank[i] == 0 && s->st[i] == 0 && s->cv[i] <= 0)
            rc = opt_archive_add(s->archive, s->x + (size_t)i * s->nv, s->f + (size_t)i * s->m,
                                 s->g + (size_t)i * s->nc, &s->err);
    const double *x, *f;
    if (!rc && opt_archive_get(s->archive, &x, &f, NULL, &s->err) < 0)
        rc = s->err.code;
    s->timing.archive += nsga2_now() - t0;
    return rc ? err_prefix(&s->err, "optimizer") : SO_OK;
}

typedef struct {
    int rank, i;
    double crowd;
} skey_t;

/* by rank, then crowding (descending), then index: deterministic */
static int cmp_skey(const void *a, const void *b)
{
    const skey_t *p = a, *q = b;
    if (p->rank != q->rank)
        return p->rank < q->rank ? -1 : 1;
    if (p->crowd != q->crowd)
        return p->crowd > q->crowd ? -1 : 1;
    return (p->i > q->i) - (p->i < q->i);
}

/* The N survivors' indices into s->sel: the 2N members (ranked) in order,
 * with the Pareto fraction cap on the first front (controlled elitism, as
 * gamultiobj). */
static int select_survivors(nsga2_t *s)
{
    int n2 = 2 * s->N, *order = s->order, *sel = s->sel;
    skey_t *k2 = malloc(sizeof(skey_t) * (size_t)n2);
    if (!k2)
        return err_set(&s->err, SO_ERR_RUN, "optimizer: out of memory sorting %d designs", n2);
    for (int i = 0; i < n2; i++)
        k2[i] = (skey_t){s->rank[i], i, s->crowd[i]};
    qsort(k2, (size_t)n2, sizeof *k2, cmp_skey);
    for (int i = 0; i < n2; i++)
        order[i] = k2[i].i;
    free(k2);
    memset(s->taken, 0, 2 * (size_t)s->N);
    int cap0 = (int)ceil(s->o.pareto_fraction * s->N), k = 0, in0 = 0;
    if (cap0 < 1)
        cap0 = 1;
    for (int a = 0; a < n2 && k < s->N; a++) {
        int i = order[a];
        if (s->rank[i] == 0 && in0 >= cap0)
            continue;
        in0 += s->rank[i] == 0;
        sel[k++] = i;
        s->taken[i] = 1;
    }
    for (int a = 0; a < n2 && k < s->N; a++)
        if (!s->taken[order[a]])
            sel[k++] = order[a];
    return SO_OK;
}

/* Elitist survival of N out of the 2N members, compacted into the first N. */
static int survive(nsga2_t *s)
{
    double t0 = nsga2_now();
    int rc = select_survivors(s);
    if (rc)
        return rc;
    for (int a = 0; a < s->N; a++) {
        int i = s->sel[a];
        memcpy(s->sx + (size_t)a * s->nv, s->x + (size_t)i * s->nv, sizeof(double) * s->nv);
        memcpy(s->sf + (size_t)a * s->m, s->f + (size_t)i * s->m, sizeof(double) * s->m);
        if (s->nc)
            memcpy(s->sg + (size_t)a * s->nc, s->g + (size_t)i * s->nc, sizeof(double) * s->nc);
        s->scv[a] = s->cv[i];
        s->sst[a] = s->st[i];
    }
    memcpy(s->x, s->sx, sizeof(double) * (size_t)s->N * s->nv);
    memcpy(s->f, s->sf, sizeof(double) * (size_t)s->N * s->m);
    if (s->nc)
        memcpy(s->g, s->sg, sizeof(double) * (size_t)s->N * s->nc);
    memcpy(s->cv, s->scv, sizeof(double) * (size_t)s->N);
    memcpy(s->st, s->sst, sizeof(int) * (size_t)s->N);
    s->timing.sort += nsga2_now() - t0;
    return SO_OK;
}

static nsga2_stop_t first_generation(nsga2_t *s)
{
    for (int i = 0; i < s->N; i++) {
        double *x = s->x + (size_t)i * s->nv;
        if (i < s->o.n_initial) {
            memcpy(x, s->o.initial + (size_t)i * s->nv, sizeof(double) * s->nv);
            nsga2_clamp(s, x);
        } else {
            opt_rng_t r;
            opt_rng_seed(&r, s->o.seed, 0, (uint64_t)i + 1);
            nsga2_random_design(s, &r, x);
        }
    }
    int c = evaluate(s, s->N, s->x, s->f, s->g, s->st, s->cv);
    if (c)
        return c > 0 ? (s->stop = NSGA2_CANCELLED) : failed(s);
    if (rank_and_crowd(s, s->N) || archive_front(s, 0, s->N))
        return failed(s);
    s->gen = 0;
    if (nsga2_update_progress(s))
        return failed(s);
    return s->stop = nsga2_check_stop(s);
}

nsga2_stop_t nsga2_step(nsga2_t *s)
{
    if (s->stop != NSGA2_RUNNING)
        return s->stop;
    if (s->gen < 0)
        return first_generation(s);
    if (rank_and_crowd(s, s->N))
        return failed(s);
    double *child = s->x + (size_t)s->N * s->nv;
    nsga2_make_offspring(s, child);
    int c = evaluate(s, s->N, child, s->f + (size_t)s->N * s->m, s->g + (size_t)s->N * s->nc,
                     s->st + s->N, s->cv + s->N);
    if (c < 0)
        return failed(s);
    if (c > 0) { /* the population stays the last complete one */
        if (nsga2_update_progress(s))
            return failed(s);
        return s->stop = NSGA2_CANCELLED;
    }
    if (rank_and_crowd(s, 2 * s->N) || archive_front(s, s->N, 2 * s->N) || survive(s))
        return failed(s);
    s->gen++;
    if (nsga2_update_progress(s))
        return failed(s);
    return s->stop = nsga2_check_stop(s);
}

nsga2_stop_t nsga2_run(nsga2_t *s)
{
    nsga2_stop_t r;
    while ((r = nsga2_step(s)) == NSGA2_RUNNING)
        ;
    return r;
}

int nsga2_error(const nsga2_t *s, err_t *e)
{
    if (s->stop != NSGA2_FAILED)
        return SO_OK;
    if (e)
        *e = s->err;
    return s->err.code ? s->err.code : SO_ERR_RUN;
}

int nsga2_generation(const nsga2_t *s)
{
    return s->gen;
}

const nsga2_timing_t *nsga2_timing(const nsga2_t *s)
{
    return &s->timing;
}

int nsga2_front(nsga2_t *s, const double **x, const double **f, const double **g)
{
    int n = opt_archive_get(s->archive, x, f, g, NULL);
    return n > 0 ? n : 0; /* filtered by every step, create and load: no allocation */
}

int nsga2_population(const nsga2_t *s, const double **x, const double **f, const double **g,
                     const int **status)
{
    *x = s->x;
    *f = s->f;
    if (g)
        *g = s->g;
    if (status)
        *status = s->st;
    return s->gen >= 0 ? s->N : 0;
}

const opt_memo_t *nsga2_memo(const nsga2_t *s)
{
    return s->memo;
}
