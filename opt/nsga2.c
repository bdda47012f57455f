/* nsga2 — the algorithm; the checkpoint is in checkpoint.c.
 * (Over 600 lines: one algorithm whose parts share the state; split further
 * it would only move static helpers into headers.) */
#include "nsga2.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "nsga2_impl.h"
#include "rng.h"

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
        if (opt_memo_add(s->memo, opt_memo_x(w, i), opt_memo_f(w, i), opt_memo_g(w, i),
                         opt_memo_status(w, i)) < 0)
            rc = err_set(e, SO_ERR_RUN, "optimizer: out of memory importing evaluations");
        else if (opt_memo_status(w, i) == 0 && nsga2_violation(s, opt_memo_g(w, i), 0) <= 0)
            rc = opt_archive_add(s->archive, opt_memo_x(w, i), opt_memo_f(w, i), opt_memo_g(w, i),
                                 e);
    }
    free(k);
    s->unique = s->evaluations = nw; /* made in this run, before gen 0 */
    return rc;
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
    if (!s->x || !s->f || !s->g || !s->cv || !s->st || !s->rank || !s->crowd || !s->sx || !s->sf ||
        !s->sg || !s->scv || !s->sst || !s->sel || !s->order || !s->taken || !s->src || !s->ms ||
        !s->mx || !s->mf || !s->mg || !s->hv || pareto_ws_create((int)n2, &s->ws))
        return err_set(e, SO_ERR_RUN, "optimizer: out of memory for a population of %d", s->N);
    if (opt_archive_create(s->nv, s->m, s->nc, &s->archive, e))
        return e ? e->code : SO_ERR_RUN;
    if (opt_problem_discrete(&s->p) && opt_memo_create(s->nv, s->m, s->nc, &s->memo, e))
        return e ? e->code : SO_ERR_RUN;
    if (s->o.pool) { /* the caller's (its backend may reach other processes) */
        s->pool = s->o.pool;
        return SO_OK;
    }
    return opt_pool_create(s->o.threads, &s->pool, e);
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
                    s->taken, s->mx, s->mf,  s->mg,  s->hv,  s->hvbuf};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; i++)
        free(bufs[i]);
    free(s);
}

/* Evaluate n designs through the memo and the pool.  Returns 1 if cancelled:
 * then nothing of this batch is kept (memo, counters), so the state stays
 * that of the last complete generation and a resume replays it exactly. */
static int evaluate(nsga2_t *s, int n, const double *x, double *f, double *g, int *st, double *cv)
{
    double t0 = nsga2_now();
    int *src = s->src; /* where design i's result comes from */
    int nm = 0;
    for (int i = 0; i < n; i++) {
        const double *xi = x + (size_t)i * s->nv;
        src[i] = -1;
        if (s->memo) {
            int k = opt_memo_find(s->memo, xi);
            if (k >= 0) {
                src[i] = -2 - k; /* from the memo */
                continue;
            }
            for (int j = 0; j < nm; j++) /* the same design twice in this batch */
                if (!memcmp(s->mx + (size_t)j * s->nv, xi, sizeof(double) * s->nv)) {
                    src[i] = j;
                    break;
                }
            if (src[i] >= 0)
                continue;
        }
        memcpy(s->mx + (size_t)nm * s->nv, xi, sizeof(double) * s->nv);
        src[i] = nm++;
    }
    opt_pool_evaluate(s->pool, &s->p, nm, s->mx, s->mf, s->mg, s->ms, s->o.cancel);
    for (int j = 0; j < nm; j++)
        if (s->ms[j] == OPT_CANCELLED) {
            s->timing.eval += nsga2_now() - t0;
            return 1;
        }
    for (int j = 0; j < nm; j++) {
        s->unique++;
        if (s->memo && opt_memo_add(s->memo, s->mx + (size_t)j * s->nv, s->mf + (size_t)j * s->m,
                                    s->mg + (size_t)j * s->nc, s->ms[j]) < 0)
            return -1;
    }
    for (int i = 0; i < n; i++) {
        const double *fi, *gi;
        int sti;
        if (src[i] <= -2) {
            int k = -2 - src[i];
            fi = opt_memo_f(s->memo, k);
            gi = opt_memo_g(s->memo, k);
            sti = opt_memo_status(s->memo, k);
        } else {
            fi = s->mf + (size_t)src[i] * s->m;
            gi = s->mg + (size_t)src[i] * s->nc;
            sti = s->ms[src[i]];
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
    s->evaluations += n;
    s->timing.eval += nsga2_now() - t0;
    return 0;
}

static void random_design(const nsga2_t *s, opt_rng_t *r, double *x)
{
    for (int j = 0; j < s->nv; j++)
        x[j] = s->p.levels[j] > 0
                   ? (double)opt_rng_int(r, s->p.levels[j])
                   : s->p.lower[j] + (s->p.upper[j] - s->p.lower[j]) * opt_rng_uniform(r);
}

static void clamp(const nsga2_t *s, double *x)
{
    for (int j = 0; j < s->nv; j++) {
        if (s->p.levels[j] > 0) {
            x[j] = floor(x[j] + 0.5);
            if (x[j] < 0)
                x[j] = 0;
            if (x[j] > s->p.levels[j] - 1)
                x[j] = s->p.levels[j] - 1;
        } else {
            if (x[j] < s->p.lower[j])
                x[j] = s->p.lower[j];
            if (x[j] > s->p.upper[j])
                x[j] = s->p.upper[j];
        }
    }
}

/* Rank and crowding of the first n members of the arrays. */
static int rank_and_crowd(nsga2_t *s, int n)
{
    double t0 = nsga2_now();
    int nf = pareto_rank_crowd(s->ws, s->f, s->cv, n, s->m, s->rank, s->crowd);
    s->timing.sort += nsga2_now() - t0;
    return nf;
}

/* Members [from, to) that are feasible and on the first front go to the
 * archive, in index order (= evaluation order).  Every other feasible design
 * evaluated is dominated by one of them or by one archived before, so the
 * archive gets the same set as if every evaluation were offered. */
static int archive_front(nsga2_t *s, int from, int to)
{
    double t0 = nsga2_now();
    int rc = SO_OK;
    for (int i = from; i < to && !rc; i++)
        if (s->rank[i] == 0 && s->st[i] == 0 && s->cv[i] <= 0)
            rc = opt_archive_add(s->archive, s->x + (size_t)i * s->nv, s->f + (size_t)i * s->m,
                                 s->g + (size_t)i * s->nc, NULL);
    s->timing.archive += nsga2_now() - t0;
    return rc;
}

static int better(const nsga2_t *s, int a, int b)
{
    if (s->rank[a] != s->rank[b])
        return s->rank[a] < s->rank[b];
    return s->crowd[a] > s->crowd[b];
}

static int tournament(const nsga2_t *s, opt_rng_t *r)
{
    int a = opt_rng_int(r, s->N), b = opt_rng_int(r, s->N);
    return better(s, b, a) ? b : a;
}

/* SBX (Deb & Agrawal 1995) on one continuous variable pair. */
static void sbx(const nsga2_t *s, opt_rng_t *r, int j, double *c1, double *c2)
{
    double y1 = fmin(*c1, *c2), y2 = fmax(*c1, *c2), lo = s->p.lower[j], hi = s->p.upper[j];
    if (y2 - y1 < 1e-14)
        return;
    double u = opt_rng_uniform(r), eta = s->o.eta_c;
    double beta = 1 + 2 * (y1 - lo) / (y2 - y1), alpha = 2 - pow(beta, -(eta + 1));
    double bq =
        u <= 1 / alpha ? pow(u * alpha, 1 / (eta + 1)) : pow(1 / (2 - u * alpha), 1 / (eta + 1));
    double a1 = 0.5 * ((y1 + y2) - bq * (y2 - y1));
    beta = 1 + 2 * (hi - y2) / (y2 - y1);
    alpha = 2 - pow(beta, -(eta + 1));
    bq = u <= 1 / alpha ? pow(u * alpha, 1 / (eta + 1)) : pow(1 / (2 - u * alpha), 1 / (eta + 1));
    double a2 = 0.5 * ((y1 + y2) + bq * (y2 - y1));
    if (opt_rng_uniform(r) < 0.5) {
        *c1 = a2;
        *c2 = a1;
    } else {
        *c1 = a1;
        *c2 = a2;
    }
}

/* Polynomial mutation (Deb & Goyal 1996). */
static double poly_mutate(const nsga2_t *s, opt_rng_t *r, int j, double y)
{
    double lo = s->p.lower[j], hi = s->p.upper[j], eta = s->o.eta_m;
    double d1 = (y - lo) / (hi - lo), d2 = (hi - y) / (hi - lo), u = opt_rng_uniform(r), dq;
    if (u < 0.5)
        dq = pow(2 * u + (1 - 2 * u) * pow(1 - d1, eta + 1), 1 / (eta + 1)) - 1;
    else
        dq = 1 - pow(2 * (1 - u) + 2 * (u - 0.5) * pow(1 - d2, eta + 1), 1 / (eta + 1));
    return y + dq * (hi - lo);
}

static void make_offspring(nsga2_t *s, double *child)
{
    double pm = s->o.mutation_rate > 0 ? s->o.mutation_rate : 1.0 / s->nv;
    for (int i = 0; i < s->N; i += 2) {
        opt_rng_t r;
        opt_rng_seed(&r, s->o.seed, (uint64_t)s->gen + 1, (uint64_t)i + 1); /* own stream */
        int a = tournament(s, &r), b = tournament(s, &r);
        double *c1 = child + (size_t)i * s->nv, *c2 = child + (size_t)(i + 1) * s->nv;
        memcpy(c1, s->x + (size_t)a * s->nv, sizeof(double) * s->nv);
        memcpy(c2, s->x + (size_t)b * s->nv, sizeof(double) * s->nv);
        if (opt_rng_uniform(&r) < s->o.crossover_fraction)
            for (int j = 0; j < s->nv; j++) {
                if (s->p.levels[j] > 0) {
                    if (opt_rng_uniform(&r) < 0.5) { /* scattered crossover */
                        double t = c1[j];
                        c1[j] = c2[j];
                        c2[j] = t;
                    }
                } else if (opt_rng_uniform(&r) < 0.5) {
                    sbx(s, &r, j, &c1[j], &c2[j]);
                }
            }
        for (int k = 0; k < 2; k++) {
            double *c = k ? c2 : c1;
            for (int j = 0; j < s->nv; j++) {
                if (opt_rng_uniform(&r) >= pm)
                    continue;
                if (s->p.levels[j] > 0) {
                    if (opt_rng_uniform(&r) < 0.5)
                        c[j] = opt_rng_int(&r, s->p.levels[j]); /* any level */
                    else
                        c[j] += opt_rng_uniform(&r) < 0.5 ? -1 : 1; /* one step */
                } else {
                    c[j] = poly_mutate(s, &r, j, c[j]);
                }
            }
            clamp(s, c);
            /* A discrete space is small enough for children to repeat designs
             * already evaluated; re-drawing one variable of such a child (a few
             * times at most) keeps the search finding new designs instead of
             * spending generations on memo hits. */
            for (int tries = 0; s->memo && tries < 8; tries++) {
                int dup = opt_memo_find(s->memo, c) >= 0;
                for (int q = 0; !dup && q < i + k; q++)
                    dup = !memcmp(child + (size_t)q * s->nv, c, sizeof(double) * s->nv);
                if (!dup)
                    break;
                int j = opt_rng_int(&r, s->nv);
                c[j] = opt_rng_int(&r, s->p.levels[j]);
            }
        }
    }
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

/* Elitist survival of N out of the 2N members (ranked), with the Pareto
 * fraction cap on the first front (controlled elitism, as gamultiobj). */
static int survive(nsga2_t *s)
{
    int n2 = 2 * s->N, *order = s->order, *sel = s->sel;
    skey_t *k2 = malloc(sizeof(skey_t) * (size_t)n2);
    if (!k2)
        return -1;
    double t0 = nsga2_now();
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
    /* compact the selection into the first N slots */
    for (int a = 0; a < s->N; a++) {
        int i = sel[a];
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
    return 0;
}

/* The progress HV's box, from the first generation with a feasible design
 * (see nsga2_options_t). */
static void set_box(nsga2_t *s)
{
    const nsga2_options_t *o = &s->o;
    int nd = o->hv_ref_designs < o->n_initial ? o->hv_ref_designs : o->n_initial;
    if (nd > s->N)
        nd = s->N;
    int any = 0;
    for (int i = 0; i < s->N; i++)
        any |= s->st[i] == 0 && s->cv[i] <= 0;
    if (!any)
        return;
    for (int j = 0; j < s->m; j++) {
        double lo = INFINITY, hi = -INFINITY, named = -INFINITY;
        for (int i = 0; i < s->N; i++) {
            if (s->st[i] != 0 || s->cv[i] > 0)
                continue;
            double v = s->f[(size_t)i * s->m + j];
            lo = fmin(lo, v);
            hi = fmax(hi, v);
            if (i < nd)
                named = fmax(named, v);
        }
        double mg = o->hv_ref_margin > 0 ? o->hv_ref_margin : 0.1, r;
        if (o->have_hv_ref)
            r = o->hv_ref[j];
        else if (isfinite(named) && named != 0)
            r = named + mg * fabs(named);
        else {
            double w = fmax(hi - lo, fabs(hi));
            r = hi + mg * (w > 0 ? w : 1.0);
        }
        s->ref[j] = r;
        if (o->have_hv_ideal)
            s->ideal[j] = o->hv_ideal[j];
        else
            s->ideal[j] = lo < r ? lo - (r - lo) : r - 1.0;
        if (!(s->ideal[j] < s->ref[j]))
            s->ideal[j] = s->ref[j] - 1.0; /* a degenerate box: unit width */
    }
    s->have_ref = 1;
}

/* The archive's hypervolume in the box, normalized: in [0, 1]; 0 for more
 * than 3 objectives (no exact algorithm here). */
static double progress_hv(nsga2_t *s)
{
    double t0 = nsga2_now(), hv = 0;
    const double *x, *f;
    int n = s->m <= 3 && s->have_ref ? opt_archive_get(s->archive, &x, &f, NULL, NULL) : 0;
    if (n > 0 && n > s->hvcap) {
        double *b = realloc(s->hvbuf, sizeof(double) * (size_t)n * s->m);
        if (b) {
            s->hvbuf = b;
            s->hvcap = n;
        }
    }
    if (n > 0 && n <= s->hvcap) {
        double vol = 1;
        for (int j = 0; j < s->m; j++)
            vol *= s->ref[j] - s->ideal[j];
        for (size_t i = 0; i < (size_t)n * s->m; i++)
            s->hvbuf[i] = fmax(f[i], s->ideal[i % s->m]); /* clipped to the box */
        hv = pareto_hypervolume(s->hvbuf, n, s->m, s->ref) / vol;
        hv = fmin(fmax(hv, 0.0), 1.0);
    }
    s->timing.hv += nsga2_now() - t0;
    return hv;
}

/* What the progress record says of the archive: size, best values, HV
 * (the archive of three or more objectives is filtered on reading). */
static void front_stats(nsga2_t *s)
{
    opt_progress_t *p = &s->prog;
    double t0 = nsga2_now();
    const double *x, *f;
    int na = opt_archive_get(s->archive, &x, &f, NULL, NULL);
    if (na < 0)
        na = 0;
    p->front_size = na;
    for (int j = 0; j < s->m; j++) {
        p->best[j] = INFINITY;
        for (int i = 0; i < na; i++)
            p->best[j] = fmin(p->best[j], f[(size_t)i * s->m + j]);
    }
    s->timing.archive += nsga2_now() - t0;
    p->hv = progress_hv(s);
    s->hv_gen = s->gen;
    if (s->gen >= 0 && s->gen <= s->o.generations)
        s->hv[s->gen] = p->hv;
}

static void update_progress(nsga2_t *s)
{
    opt_progress_t *p = &s->prog;
    if (!s->have_ref && s->gen >= 0)
        set_box(s);
    p->generation = s->gen;
    p->evaluations = s->evaluations;
    p->unique = s->unique;
    /* the front's figures only when something reads them */
    s->hv_gen = -2;
    if (s->o.progress || s->o.stall_generations > 0)
        front_stats(s);
    p->elapsed = s->elapsed_before + nsga2_now() - s->t0;
    p->eta = s->gen > 0 ? p->elapsed / (s->gen + 1) * (s->o.generations - s->gen) : 0;
    if (s->o.progress)
        s->o.progress(p, s->o.progress_arg);
}

static nsga2_stop_t check_stop(nsga2_t *s)
{
    if (s->o.cancel && atomic_load(s->o.cancel))
        return NSGA2_CANCELLED;
    if (s->gen >= s->o.generations)
        return NSGA2_GENERATIONS;
    if (s->o.max_evaluations > 0 && s->unique >= s->o.max_evaluations)
        return NSGA2_EVALUATIONS;
    if (s->o.max_time > 0 && s->prog.elapsed >= s->o.max_time)
        return NSGA2_TIME;
    int w = s->o.stall_generations;
    if (w > 0 && s->gen >= w && s->have_ref && s->m <= 3) {
        double now_hv = s->hv[s->gen], then = s->hv[s->gen - w];
        if (now_hv - then <= s->o.hv_tolerance * fmax(fabs(now_hv), 1e-300))
            return NSGA2_STALL;
    }
    return NSGA2_RUNNING;
}

nsga2_stop_t nsga2_resumed(nsga2_t *s, double elapsed_before)
{
    s->elapsed_before = elapsed_before;
    s->t0 = nsga2_now();
    s->stop = NSGA2_RUNNING;
    update_progress(s);
    return s->stop = check_stop(s);
}

static nsga2_stop_t first_generation(nsga2_t *s)
{
    for (int i = 0; i < s->N; i++) {
        double *x = s->x + (size_t)i * s->nv;
        if (i < s->o.n_initial) {
            memcpy(x, s->o.initial + (size_t)i * s->nv, sizeof(double) * s->nv);
            clamp(s, x);
        } else {
            opt_rng_t r;
            opt_rng_seed(&r, s->o.seed, 0, (uint64_t)i + 1);
            random_design(s, &r, x);
        }
    }
    int c = evaluate(s, s->N, s->x, s->f, s->g, s->st, s->cv);
    if (c)
        return s->stop = c > 0 ? NSGA2_CANCELLED : NSGA2_FAILED;
    if (rank_and_crowd(s, s->N) < 0 || archive_front(s, 0, s->N))
        return s->stop = NSGA2_FAILED;
    s->gen = 0;
    update_progress(s);
    return s->stop = check_stop(s);
}

nsga2_stop_t nsga2_step(nsga2_t *s)
{
    if (s->stop != NSGA2_RUNNING)
        return s->stop;
    if (s->gen < 0)
        return first_generation(s);
    if (rank_and_crowd(s, s->N) < 0)
        return s->stop = NSGA2_FAILED;
    double *child = s->x + (size_t)s->N * s->nv;
    make_offspring(s, child);
    int c = evaluate(s, s->N, child, s->f + (size_t)s->N * s->m, s->g + (size_t)s->N * s->nc,
                     s->st + s->N, s->cv + s->N);
    if (c < 0)
        return s->stop = NSGA2_FAILED;
    if (c > 0) {
        update_progress(s);
        return s->stop = NSGA2_CANCELLED; /* the population stays the last complete one */
    }
    if (rank_and_crowd(s, 2 * s->N) < 0 || archive_front(s, s->N, 2 * s->N) || survive(s))
        return s->stop = NSGA2_FAILED;
    s->gen++;
    update_progress(s);
    return s->stop = check_stop(s);
}

nsga2_stop_t nsga2_run(nsga2_t *s)
{
    nsga2_stop_t r;
    while ((r = nsga2_step(s)) == NSGA2_RUNNING)
        ;
    return r;
}

int nsga2_generation(const nsga2_t *s)
{
    return s->gen;
}

const opt_progress_t *nsga2_progress(nsga2_t *s)
{
    if (s->hv_gen != s->gen)
        front_stats(s);
    return &s->prog;
}

const nsga2_timing_t *nsga2_timing(const nsga2_t *s)
{
    return &s->timing;
}

int nsga2_hv_box(const nsga2_t *s, double *ref, double *ideal)
{
    for (int j = 0; j < s->m; j++) {
        ref[j] = s->have_ref ? s->ref[j] : 0;
        ideal[j] = s->have_ref ? s->ideal[j] : 0;
    }
    return s->have_ref;
}

int nsga2_front(nsga2_t *s, const double **x, const double **f, const double **g)
{
    int n = opt_archive_get(s->archive, x, f, g, NULL);
    return n > 0 ? n : 0;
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
