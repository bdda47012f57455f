/* nsga2_vary — NSGA-II's variation: binary tournament on (rank, crowding),
 * scattered crossover and level mutation for discrete variables, SBX and
 * polynomial mutation for continuous ones, each offspring pair from its own
 * random stream (seed, generation, index).  Part of nsga2 (nsga2_impl.h). */
#include <math.h>
#include <string.h>

#include "nsga2_impl.h"

void nsga2_random_design(const nsga2_t *s, opt_rng_t *r, double *x)
{
    for (int j = 0; j < s->nv; j++)
        x[j] = s->p.levels[j] > 0
                   ? (double)opt_rng_int(r, s->p.levels[j])
                   : s->p.lower[j] + (s->p.upper[j] - s->p.lower[j]) * opt_rng_uniform(r);
}

void nsga2_clamp(const nsga2_t *s, double *x)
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
    if (!(hi > lo)) /* a fixed variable: its one value (the divisions below would be 0/0) */
        return lo;
    double d1 = (y - lo) / (hi - lo), d2 = (hi - y) / (hi - lo), u = opt_rng_uniform(r), dq;
    if (u < 0.5)
        dq = pow(2 * u + (1 - 2 * u) * pow(1 - d1, eta + 1), 1 / (eta + 1)) - 1;
    else
        dq = 1 - pow(2 * (1 - u) + 2 * (u - 0.5) * pow(1 - d2, eta + 1), 1 / (eta + 1));
    return y + dq * (hi - lo);
}

void nsga2_make_offspring(nsga2_t *s, double *child)
{
    double pm = s->o.mutation_rate > 0 ? s->o.mutation_rate : 1.0 / s->nv;
    if (s->memo)
        nsga2_rows_clear(s); /* the children so far (below) */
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
            nsga2_clamp(s, c);
            /* A discrete space is small enough for children to repeat designs
             * already evaluated; re-drawing one variable of such a child (a few
             * times at most) keeps the search finding new designs instead of
             * spending generations on memo hits. */
            for (int tries = 0; s->memo && tries < 8; tries++) {
                int dup = opt_memo_find(s->memo, c) >= 0 || nsga2_rows_find(s, child, c) >= 0;
                if (!dup)
                    break;
                int j = opt_rng_int(&r, s->nv);
                c[j] = opt_rng_int(&r, s->p.levels[j]);
            }
            if (s->memo)
                nsga2_rows_add(s, child, i + k);
        }
    }
}
