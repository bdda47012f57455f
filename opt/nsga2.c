#include "nsga2.h"

#include <libconfig.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pareto.h"
#include "rng.h"

struct nsga2 {
    opt_problem_t p;
    nsga2_options_t o;
    opt_pool_t *pool;
    opt_memo_t *memo; /* discrete problems */
    int N, nv, m, nc;
    /* population */
    double *x, *f, *g, *cv;
    int *st, *rank;
    double *crowd;
    /* archive: feasible non-dominated designs found */
    int na, acap;
    double *ax, *af, *ag;
    /* run state */
    int gen; /* completed generations; -1 before the initial population */
    long evaluations, unique;
    double *hv; /* per generation */
    int have_ref;
    double ref[OPT_MAX_OBJ];
    double t0, elapsed_before;
    opt_progress_t prog;
    nsga2_stop_t stop;
};

static double violation(const nsga2_t *s, const double *g, int status);
static void archive_add(nsga2_t *s, const double *x, const double *f, const double *g);

static int lex_greater(const double *a, const double *b, int n)
{
    for (int j = 0; j < n; j++)
        if (a[j] != b[j])
            return a[j] > b[j];
    return 0;
}

static double now(void)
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
    o->eta_c = 15.0;
    o->eta_m = 20.0;
    o->hv_tolerance = 1e-4;
}

const char *nsga2_stop_name(nsga2_stop_t r)
{
    static const char *const names[] = {"running",    "generation limit",  "evaluation limit",
                                        "time limit", "hypervolume stall", "cancelled",
                                        "failed"};
    return names[r];
}

int nsga2_create(const opt_problem_t *p, const nsga2_options_t *o, nsga2_t **out)
{
    if (p->nvar < 1 || p->nvar > OPT_MAX_VARS || p->nobj < 1 || p->nobj > OPT_MAX_OBJ ||
        p->ncon < 0 || p->ncon > OPT_MAX_CON || o->population < 4 ||
        o->population > NSGA2_MAX_POPULATION || o->generations < 0)
        return -1;
    nsga2_t *s = calloc(1, sizeof *s);
    if (!s)
        return -1;
    s->p = *p;
    s->o = *o;
    s->N = o->population + (o->population % 2); /* even: offspring come in pairs */
    s->nv = p->nvar;
    s->m = p->nobj;
    s->nc = p->ncon;
    s->gen = -1;
    size_t n2 = 2 * (size_t)s->N;
    s->x = calloc(n2 * s->nv, sizeof(double));
    s->f = calloc(n2 * s->m, sizeof(double));
    s->g = calloc(n2 * (s->nc ? s->nc : 1), sizeof(double));
    s->cv = calloc(n2, sizeof(double));
    s->st = calloc(n2, sizeof(int));
    s->rank = calloc(n2, sizeof(int));
    s->crowd = calloc(n2, sizeof(double));
    s->hv = calloc((size_t)o->generations + 2, sizeof(double));
    if (opt_problem_discrete(p))
        s->memo = opt_memo_create(s->nv, s->m, s->nc);
    if (!s->x || !s->f || !s->g || !s->cv || !s->st || !s->rank || !s->crowd || !s->hv ||
        (opt_problem_discrete(p) && !s->memo) || opt_pool_create(o->threads, &s->pool)) {
        nsga2_free(s);
        return -1;
    }
    if (s->memo && o->warm && opt_memo_count(o->warm) > 0) {
        const opt_memo_t *w = o->warm;
        int nw = opt_memo_count(w);
        /* worker threads filled the warm cache in completion order: import it in
         * design order so the run does not depend on scheduling */
        int *ord = malloc(sizeof(int) * (size_t)nw);
        for (int i = 0; i < nw; i++)
            ord[i] = i;
        for (int a = 1; a < nw; a++) {
            int v = ord[a], b = a - 1;
            while (b >= 0 && lex_greater(opt_memo_x(w, ord[b]), opt_memo_x(w, v), s->nv)) {
                ord[b + 1] = ord[b];
                b--;
            }
            ord[b + 1] = v;
        }
        for (int a = 0; a < nw; a++) {
            int i = ord[a];
            opt_memo_add(s->memo, opt_memo_x(w, i), opt_memo_f(w, i), opt_memo_g(w, i),
                         opt_memo_status(w, i));
            if (opt_memo_status(w, i) == 0 && violation(s, opt_memo_g(w, i), 0) <= 0)
                archive_add(s, opt_memo_x(w, i), opt_memo_f(w, i), opt_memo_g(w, i));
        }
        free(ord);
        s->unique = s->evaluations = opt_memo_count(w); /* made in this run, before gen 0 */
    }
    if (o->have_hv_ref) {
        s->have_ref = 1;
        memcpy(s->ref, o->hv_ref, sizeof s->ref);
    }
    s->t0 = now();
    *out = s;
    return 0;
}

void nsga2_free(nsga2_t *s)
{
    if (!s)
        return;
    opt_pool_free(s->pool);
    opt_memo_free(s->memo);
    free(s->x);
    free(s->f);
    free(s->g);
    free(s->cv);
    free(s->st);
    free(s->rank);
    free(s->crowd);
    free(s->hv);
    free(s->ax);
    free(s->af);
    free(s->ag);
    free(s);
}

static double violation(const nsga2_t *s, const double *g, int status)
{
    if (status != 0)
        return INFINITY;
    double v = 0;
    for (int j = 0; j < s->nc; j++)
        v += g[j] > 0 ? g[j] : 0;
    return v;
}

/* Insert a feasible design into the archive unless dominated; drop what it dominates. */
static void archive_add(nsga2_t *s, const double *x, const double *f, const double *g)
{
    for (int i = 0; i < s->na; i++) {
        const double *fa = s->af + (size_t)i * s->m;
        if (pareto_compare(fa, 0, f, 0, s->m) > 0 ||
            !memcmp(s->ax + (size_t)i * s->nv, x, sizeof(double) * s->nv) ||
            !memcmp(fa, f, sizeof(double) * s->m))
            return;
    }
    int k = 0;
    for (int i = 0; i < s->na; i++) {
        if (pareto_compare(f, 0, s->af + (size_t)i * s->m, 0, s->m) > 0)
            continue;
        if (k != i) {
            memcpy(s->ax + (size_t)k * s->nv, s->ax + (size_t)i * s->nv, sizeof(double) * s->nv);
            memcpy(s->af + (size_t)k * s->m, s->af + (size_t)i * s->m, sizeof(double) * s->m);
            if (s->nc)
                memcpy(s->ag + (size_t)k * s->nc, s->ag + (size_t)i * s->nc,
                       sizeof(double) * s->nc);
        }
        k++;
    }
    s->na = k;
    if (s->na == s->acap) {
        int cap = s->acap ? 2 * s->acap : 256;
        double *nx = realloc(s->ax, sizeof(double) * (size_t)cap * s->nv);
        if (nx)
            s->ax = nx;
        double *nf = realloc(s->af, sizeof(double) * (size_t)cap * s->m);
        if (nf)
            s->af = nf;
        double *ng = realloc(s->ag, sizeof(double) * (size_t)cap * (s->nc ? s->nc : 1));
        if (ng)
            s->ag = ng;
        if (!nx || !nf || !ng)
            return; /* out of memory: the archive stops growing, the run goes on */
        s->acap = cap;
    }
    memcpy(s->ax + (size_t)s->na * s->nv, x, sizeof(double) * s->nv);
    memcpy(s->af + (size_t)s->na * s->m, f, sizeof(double) * s->m);
    if (s->nc)
        memcpy(s->ag + (size_t)s->na * s->nc, g, sizeof(double) * s->nc);
    s->na++;
}

/* Evaluate n designs through the memo and the pool.  Returns 1 if cancelled. */
static int evaluate(nsga2_t *s, int n, const double *x, double *f, double *g, int *st, double *cv)
{
    int *src = malloc(sizeof(int) * (size_t)n); /* where design i's result comes from */
    double *mx = calloc((size_t)n * s->nv, sizeof(double));
    double *mf = malloc(sizeof(double) * (size_t)n * s->m);
    double *mg = malloc(sizeof(double) * (size_t)n * (s->nc ? s->nc : 1));
    int *ms = malloc(sizeof(int) * (size_t)n);
    int nm = 0, cancelled = 0;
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
                if (!memcmp(mx + (size_t)j * s->nv, xi, sizeof(double) * s->nv)) {
                    src[i] = j;
                    break;
                }
            if (src[i] >= 0)
                continue;
        }
        memcpy(mx + (size_t)nm * s->nv, xi, sizeof(double) * s->nv);
        src[i] = nm++;
    }
    opt_pool_evaluate(s->pool, &s->p, nm, mx, mf, mg, ms, s->o.cancel);
    for (int j = 0; j < nm; j++) {
        if (ms[j] == OPT_CANCELLED) {
            cancelled = 1;
            continue;
        }
        s->unique++;
        if (s->memo)
            opt_memo_add(s->memo, mx + (size_t)j * s->nv, mf + (size_t)j * s->m,
                         mg + (size_t)j * s->nc, ms[j]);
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
            fi = mf + (size_t)src[i] * s->m;
            gi = mg + (size_t)src[i] * s->nc;
            sti = ms[src[i]];
        }
        memcpy(f + (size_t)i * s->m, fi, sizeof(double) * s->m);
        if (s->nc)
            memcpy(g + (size_t)i * s->nc, gi, sizeof(double) * s->nc);
        st[i] = sti;
        if (sti != 0 && sti != OPT_CANCELLED)
            for (int j = 0; j < s->m; j++)
                f[(size_t)i * s->m + j] = INFINITY; /* a failed design is never chosen */
        cv[i] = sti == OPT_CANCELLED ? INFINITY : violation(s, g + (size_t)i * s->nc, sti);
    }
    s->evaluations += n;
    /* the archive, in batch order (deterministic) */
    for (int j = 0; j < nm; j++) {
        if (ms[j] != 0)
            continue;
        if (violation(s, mg + (size_t)j * s->nc, 0) > 0)
            continue;
        archive_add(s, mx + (size_t)j * s->nv, mf + (size_t)j * s->m, mg + (size_t)j * s->nc);
    }
    free(src);
    free(mx);
    free(mf);
    free(mg);
    free(ms);
    return cancelled;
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
static void rank_and_crowd(nsga2_t *s, int n)
{
    int nf = pareto_sort(s->f, s->cv, n, s->m, s->rank);
    int *idx = malloc(sizeof(int) * (size_t)n);
    double *d = malloc(sizeof(double) * (size_t)n);
    for (int k = 0; k < nf; k++) {
        int c = 0;
        for (int i = 0; i < n; i++)
            if (s->rank[i] == k)
                idx[c++] = i;
        pareto_crowding(s->f, s->m, idx, c, d);
        for (int a = 0; a < c; a++)
            s->crowd[idx[a]] = d[a];
    }
    free(idx);
    free(d);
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

/* Elitist survival of N out of the 2N members, with the Pareto fraction cap on
 * the first front (controlled elitism, as gamultiobj). */
static void survive(nsga2_t *s)
{
    int n2 = 2 * s->N;
    rank_and_crowd(s, n2);
    int *order = malloc(sizeof(int) * (size_t)n2);
    char *taken = calloc((size_t)n2, 1);
    int *sel = malloc(sizeof(int) * (size_t)s->N);
    for (int i = 0; i < n2; i++)
        order[i] = i;
    /* by rank, then crowding (descending), then index: deterministic */
    for (int a = 1; a < n2; a++) {
        int v = order[a], b = a - 1;
        while (b >= 0 && (s->rank[order[b]] > s->rank[v] ||
                          (s->rank[order[b]] == s->rank[v] && s->crowd[order[b]] < s->crowd[v]))) {
            order[b + 1] = order[b];
            b--;
        }
        order[b + 1] = v;
    }
    int cap0 = (int)ceil(s->o.pareto_fraction * s->N), k = 0, in0 = 0;
    if (cap0 < 1)
        cap0 = 1;
    for (int a = 0; a < n2 && k < s->N; a++) {
        int i = order[a];
        if (s->rank[i] == 0 && in0 >= cap0)
            continue;
        in0 += s->rank[i] == 0;
        sel[k++] = i;
        taken[i] = 1;
    }
    for (int a = 0; a < n2 && k < s->N; a++)
        if (!taken[order[a]])
            sel[k++] = order[a];
    /* compact the selection into the first N slots */
    double *x = malloc(sizeof(double) * (size_t)s->N * s->nv);
    double *f = malloc(sizeof(double) * (size_t)s->N * s->m);
    double *g = malloc(sizeof(double) * (size_t)s->N * (s->nc ? s->nc : 1));
    double *cv = malloc(sizeof(double) * (size_t)s->N);
    int *st = malloc(sizeof(int) * (size_t)s->N);
    for (int a = 0; a < s->N; a++) {
        int i = sel[a];
        memcpy(x + (size_t)a * s->nv, s->x + (size_t)i * s->nv, sizeof(double) * s->nv);
        memcpy(f + (size_t)a * s->m, s->f + (size_t)i * s->m, sizeof(double) * s->m);
        if (s->nc)
            memcpy(g + (size_t)a * s->nc, s->g + (size_t)i * s->nc, sizeof(double) * s->nc);
        cv[a] = s->cv[i];
        st[a] = s->st[i];
    }
    memcpy(s->x, x, sizeof(double) * (size_t)s->N * s->nv);
    memcpy(s->f, f, sizeof(double) * (size_t)s->N * s->m);
    if (s->nc)
        memcpy(s->g, g, sizeof(double) * (size_t)s->N * s->nc);
    memcpy(s->cv, cv, sizeof(double) * (size_t)s->N);
    memcpy(s->st, st, sizeof(int) * (size_t)s->N);
    free(x);
    free(f);
    free(g);
    free(cv);
    free(st);
    free(order);
    free(taken);
    free(sel);
}

static void update_progress(nsga2_t *s)
{
    opt_progress_t *p = &s->prog;
    if (!s->have_ref && s->na > 0) {
        /* reference: 10 % beyond the first front's nadir, fixed for the run */
        for (int j = 0; j < s->m; j++) {
            double lo = INFINITY, hi = -INFINITY;
            for (int i = 0; i < s->na; i++) {
                lo = fmin(lo, s->af[(size_t)i * s->m + j]);
                hi = fmax(hi, s->af[(size_t)i * s->m + j]);
            }
            s->ref[j] = hi + 0.1 * (hi - lo) + 1e-9 * (1 + fabs(hi));
        }
        s->have_ref = 1;
    }
    p->generation = s->gen;
    p->evaluations = s->evaluations;
    p->unique = s->unique;
    p->front_size = s->na;
    p->hv = s->have_ref && s->m <= 3 ? pareto_hypervolume(s->af, s->na, s->m, s->ref) : 0.0;
    for (int j = 0; j < s->m; j++) {
        p->best[j] = INFINITY;
        for (int i = 0; i < s->na; i++)
            p->best[j] = fmin(p->best[j], s->af[(size_t)i * s->m + j]);
    }
    p->elapsed = s->elapsed_before + now() - s->t0;
    p->eta = s->gen > 0 ? p->elapsed / (s->gen + 1) * (s->o.generations - s->gen) : 0;
    if (s->gen >= 0 && s->gen <= s->o.generations)
        s->hv[s->gen] = p->hv;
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
    if (w > 0 && s->gen >= w && s->have_ref) {
        double now_hv = s->hv[s->gen], then = s->hv[s->gen - w];
        if (now_hv - then <= s->o.hv_tolerance * fmax(fabs(now_hv), 1e-300))
            return NSGA2_STALL;
    }
    return NSGA2_RUNNING;
}

nsga2_stop_t nsga2_step(nsga2_t *s)
{
    if (s->stop != NSGA2_RUNNING)
        return s->stop;
    if (s->gen < 0) {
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
        if (evaluate(s, s->N, s->x, s->f, s->g, s->st, s->cv))
            return s->stop = NSGA2_CANCELLED;
        s->gen = 0;
        rank_and_crowd(s, s->N);
        update_progress(s);
        return s->stop = check_stop(s);
    }
    rank_and_crowd(s, s->N);
    double *child = s->x + (size_t)s->N * s->nv;
    make_offspring(s, child);
    if (evaluate(s, s->N, child, s->f + (size_t)s->N * s->m, s->g + (size_t)s->N * s->nc,
                 s->st + s->N, s->cv + s->N)) {
        update_progress(s);
        return s->stop = NSGA2_CANCELLED; /* the population stays the last complete one */
    }
    survive(s);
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

const opt_progress_t *nsga2_progress(const nsga2_t *s)
{
    return &s->prog;
}

int nsga2_front(const nsga2_t *s, const double **x, const double **f, const double **g)
{
    *x = s->ax;
    *f = s->af;
    if (g)
        *g = s->ag;
    return s->na;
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

/* ---------------------------------------------------------- checkpoint */

static void put_num(FILE *f, double v)
{
    char b[40];
    if (!isfinite(v)) {
        fputs("0.0", f); /* only failed designs carry non-finite values: rebuilt on load */
        return;
    }
    snprintf(b, sizeof b, "%.17g", v);
    if (!strpbrk(b, ".eE"))
        strcat(b, ".0");
    fputs(b, f);
}

static void put_rows(FILE *f, const char *name, const double *a, int n, int w)
{
    fprintf(f, "  %s = (", name);
    for (int i = 0; i < n; i++) {
        fputs(i ? ",\n    [" : "\n    [", f);
        for (int j = 0; j < w; j++) {
            if (j)
                fputs(", ", f);
            put_num(f, a[(size_t)i * w + j]);
        }
        fputc(']', f);
    }
    fputs(" );\n", f);
}

static void put_ints(FILE *f, const char *name, const int *a, int n)
{
    fprintf(f, "  %s = [", name);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s%d", i ? ", " : "", a[i]);
    fputs("];\n", f);
}

int nsga2_save(const nsga2_t *s, FILE *f)
{
    fprintf(f,
            "# shockopt NSGA-II checkpoint (libconfig syntax): resume with --resume\n"
            "nsga2 = {\n  version = 1;\n  generation = %d;\n  evaluations = %ldL;\n"
            "  unique = %ldL;\n  elapsed_s = ",
            s->gen, s->evaluations, s->unique);
    put_num(f, s->prog.elapsed);
    fprintf(f, ";\n  have_ref = %s;\n  ref = [", s->have_ref ? "true" : "false");
    for (int j = 0; j < s->m; j++) {
        if (j)
            fputs(", ", f);
        put_num(f, s->ref[j]);
    }
    fputs("];\n  hv = [", f);
    for (int k = 0; k <= s->gen && k <= s->o.generations; k++) {
        if (k)
            fputs(", ", f);
        put_num(f, s->hv[k]);
    }
    fputs("];\n", f);
    int np = s->gen >= 0 ? s->N : 0;
    put_rows(f, "pop_x", s->x, np, s->nv);
    put_rows(f, "pop_f", s->f, np, s->m);
    if (s->nc)
        put_rows(f, "pop_g", s->g, np, s->nc);
    put_ints(f, "pop_status", s->st, np);
    put_rows(f, "archive_x", s->ax, s->na, s->nv);
    put_rows(f, "archive_f", s->af, s->na, s->m);
    if (s->nc)
        put_rows(f, "archive_g", s->ag, s->na, s->nc);
    if (s->memo) {
        int n = opt_memo_count(s->memo);
        fprintf(f, "  memo = (");
        for (int i = 0; i < n; i++) {
            fputs(i ? ",\n    [" : "\n    [", f);
            int w = s->nv + s->m + s->nc;
            double row[OPT_MAX_VARS + OPT_MAX_OBJ + OPT_MAX_CON];
            memcpy(row, opt_memo_x(s->memo, i), sizeof(double) * s->nv);
            memcpy(row + s->nv, opt_memo_f(s->memo, i), sizeof(double) * s->m);
            if (s->nc)
                memcpy(row + s->nv + s->m, opt_memo_g(s->memo, i), sizeof(double) * s->nc);
            for (int j = 0; j < w; j++) {
                if (j)
                    fputs(", ", f);
                put_num(f, row[j]);
            }
            fputc(']', f);
        }
        fputs(" );\n", f);
        int *ms = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
        for (int i = 0; i < n; i++)
            ms[i] = opt_memo_status(s->memo, i);
        put_ints(f, "memo_status", ms, n);
        free(ms);
    }
    fputs("};\n", f);
    return ferror(f) ? -1 : 0;
}

static int get_rows(const config_setting_t *grp, const char *name, double *a, int n, int w)
{
    const config_setting_t *l = config_setting_get_member(grp, name);
    if (!l || config_setting_length(l) != n)
        return -1;
    for (int i = 0; i < n; i++) {
        const config_setting_t *row = config_setting_get_elem(l, (unsigned)i);
        if (!row || config_setting_length(row) != w)
            return -1;
        for (int j = 0; j < w; j++)
            a[(size_t)i * w + j] = config_setting_get_float_elem(row, j);
    }
    return 0;
}

static int get_ints(const config_setting_t *grp, const char *name, int *a, int n)
{
    const config_setting_t *l = config_setting_get_member(grp, name);
    if (!l || config_setting_length(l) != n)
        return -1;
    for (int i = 0; i < n; i++)
        a[i] = config_setting_get_int_elem(l, i);
    return 0;
}

int nsga2_load(nsga2_t *s, const char *path, char *err, size_t errlen)
{
    config_t cfg;
    config_init(&cfg);
    int rc = -1;
    if (config_read_file(&cfg, path) != CONFIG_TRUE) {
        snprintf(err, errlen, "%s:%d: %s", path, config_error_line(&cfg), config_error_text(&cfg));
        goto cleanup;
    }
    config_setting_t *g = config_lookup(&cfg, "nsga2");
    int ver = 0, gen = 0, have_ref = 0;
    long long ev = 0, un = 0;
    double el = 0;
    if (!g || !config_setting_lookup_int(g, "version", &ver) || ver != 1 ||
        !config_setting_lookup_int(g, "generation", &gen) ||
        !config_setting_lookup_int64(g, "evaluations", &ev) ||
        !config_setting_lookup_int64(g, "unique", &un) ||
        !config_setting_lookup_float(g, "elapsed_s", &el) ||
        !config_setting_lookup_bool(g, "have_ref", &have_ref)) {
        snprintf(err, errlen, "%s: not a version-1 NSGA-II checkpoint", path);
        goto cleanup;
    }
    if (gen > s->o.generations) {
        snprintf(err, errlen, "%s: generation %d is past the generation limit %d", path, gen,
                 s->o.generations);
        goto cleanup;
    }
    const config_setting_t *ref = config_setting_get_member(g, "ref");
    const config_setting_t *hv = config_setting_get_member(g, "hv");
    const config_setting_t *ax = config_setting_get_member(g, "archive_x");
    if (!ref || config_setting_length(ref) != s->m || !hv || !ax) {
        snprintf(err, errlen, "%s: checkpoint does not match this problem", path);
        goto cleanup;
    }
    for (int j = 0; j < s->m; j++)
        s->ref[j] = config_setting_get_float_elem(ref, j);
    for (int k = 0; k < config_setting_length(hv) && k <= s->o.generations; k++)
        s->hv[k] = config_setting_get_float_elem(hv, k);
    int na = config_setting_length(ax);
    s->na = 0;
    double *tx = malloc(sizeof(double) * (size_t)(na ? na : 1) * s->nv);
    double *tf = malloc(sizeof(double) * (size_t)(na ? na : 1) * s->m);
    double *tg = malloc(sizeof(double) * (size_t)(na ? na : 1) * (s->nc ? s->nc : 1));
    int ok = get_rows(g, "pop_x", s->x, s->N, s->nv) == 0 &&
             get_rows(g, "pop_f", s->f, s->N, s->m) == 0 &&
             (!s->nc || get_rows(g, "pop_g", s->g, s->N, s->nc) == 0) &&
             get_ints(g, "pop_status", s->st, s->N) == 0 &&
             get_rows(g, "archive_x", tx, na, s->nv) == 0 &&
             get_rows(g, "archive_f", tf, na, s->m) == 0 &&
             (!s->nc || get_rows(g, "archive_g", tg, na, s->nc) == 0);
    if (ok) {
        /* rebuild the archive in its saved order (no dominance among its members) */
        for (int i = 0; i < na; i++)
            archive_add(s, tx + (size_t)i * s->nv, tf + (size_t)i * s->m, tg + (size_t)i * s->nc);
    }
    free(tx);
    free(tf);
    free(tg);
    if (ok && s->memo) {
        const config_setting_t *mm = config_setting_get_member(g, "memo");
        int n = mm ? config_setting_length(mm) : -1, w = s->nv + s->m + s->nc;
        int *ms = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
        double *row = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1) * w);
        ok =
            n >= 0 && get_rows(g, "memo", row, n, w) == 0 && get_ints(g, "memo_status", ms, n) == 0;
        for (int i = 0; ok && i < n; i++) {
            double *r = row + (size_t)i * w;
            if (ms[i] != 0)
                for (int j = 0; j < s->m; j++)
                    r[s->nv + j] = 0.0; /* as saved */
            opt_memo_add(s->memo, r, r + s->nv, r + s->nv + s->m, ms[i]);
        }
        free(ms);
        free(row);
    }
    if (!ok) {
        snprintf(err, errlen, "%s: checkpoint does not match this problem and population", path);
        goto cleanup;
    }
    for (int i = 0; i < s->N; i++) {
        if (s->st[i] != 0)
            for (int j = 0; j < s->m; j++)
                s->f[(size_t)i * s->m + j] = INFINITY;
        s->cv[i] = violation(s, s->g + (size_t)i * s->nc, s->st[i]);
    }
    s->gen = gen;
    s->evaluations = ev;
    s->unique = un;
    s->have_ref = have_ref;
    s->elapsed_before = el;
    s->t0 = now();
    s->stop = NSGA2_RUNNING;
    update_progress(s);
    s->stop = check_stop(s);
    rc = 0;
cleanup:
    config_destroy(&cfg);
    return rc;
}
