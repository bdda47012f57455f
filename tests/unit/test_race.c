/* opt/race: the separable search on a synthetic problem with a known front.
 * Outer variables u (5 levels), v (4) give the exact objectives; the inner
 * p, q (6 x 6) enter the third, raced objective only, measured with noise
 * whose standard error is known: rung r averages 4^r unit pieces of a
 * design's own noise (nested: a longer record continues a shorter one) plus
 * a common part that pairing cancels. */
#include "test_util.h"

#include <string.h>

#include "pareto.h"
#include "problem.h"
#include "race.h"
#include "rng.h"

enum { NU = 5, NV = 4, NP = 6, NQ = 6, NG = NU * NV, NM = NP * NQ, N = NG * NM, RUNGS = 3 };
#define NOISE  0.03 /* a design's own noise per unit piece */
#define COMMON 0.30 /* the common part (the excitation's): cancels in pairs */

typedef struct {
    uint64_t seed;
    double se_scale; /* 1: the true paired SE; < 1 an overconfident race */
    double value[RUNGS][N];
} synth_t;

static void design(int id, int *u, int *v, int *p, int *q)
{
    int g = id / NM, k = id % NM;
    *u = g % NU, *v = g / NU, *p = k % NP, *q = k / NP;
}

static void exact(int id, double *f)
{
    int u, v, p, q;
    design(id, &u, &v, &p, &q);
    f[0] = u;                 /* depends on u */
    f[1] = 4.0 - u + 0.5 * v; /* u, v: v worsens it ... */
    f[2] = 0.0;               /* raced */
}

static double truth(int id)
{
    int u, v, p, q;
    design(id, &u, &v, &p, &q);
    int ps = (u + 2 * v) % NP, qs = (3 * u + v) % NQ; /* each group's best mount */
    return 1.0 - 0.3 * v + 0.1 * ((p - ps) * (p - ps) + (q - qs) * (q - qs)); /* ... v helps here */
}

static double gauss(opt_rng_t *r)
{
    double a = opt_rng_uniform(r), b = opt_rng_uniform(r);
    return sqrt(-2.0 * log(1.0 - a)) * cos(2.0 * M_PI * b);
}

/* The mean of a stream's first n unit pieces. */
static double mean_of(uint64_t seed, uint64_t stream, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) {
        opt_rng_t r;
        opt_rng_seed(&r, seed, stream, (uint64_t)i);
        s += gauss(&r);
    }
    return s / n;
}

static int pieces(int rung)
{
    return 1 << (2 * rung);
}

static void measure(synth_t *s)
{
    for (int r = 0; r < RUNGS; r++) {
        double common = COMMON * mean_of(s->seed, N, pieces(r));
        for (int id = 0; id < N; id++)
            s->value[r][id] =
                truth(id) + common + NOISE * mean_of(s->seed, (uint64_t)id, pieces(r));
    }
}

static int evaluate(void *ctx, int rung, int n, const int *id, double *value, int *status, err_t *e)
{
    (void)e;
    synth_t *s = ctx;
    for (int i = 0; i < n; i++) {
        value[i] = s->value[rung][id[i]];
        status[i] = 0;
    }
    return SO_OK;
}

static int paired(void *ctx, int rung, int a, int b, double *diff, double *se, err_t *e)
{
    (void)e;
    synth_t *s = ctx;
    *diff = s->value[rung][b] - s->value[rung][a];
    *se = s->se_scale * NOISE * sqrt(2.0 / pieces(rung));
    return SO_OK;
}

/* The front of every design at the last rung (what a full enumeration at the
 * long record gives): ids ascending. */
static int full_front(const synth_t *s, int *front)
{
    static double f[N * 3];
    for (int id = 0; id < N; id++) {
        exact(id, f + 3 * id);
        f[3 * id + 2] = s->value[RUNGS - 1][id];
    }
    return pareto_filter(f, NULL, N, 3, front, NULL);
}

/* Race with seed, the margin at rung 0 for SEs of df0 degrees of freedom
 * (0: exact, as the synthetic SEs are); 1 when its front is the full one. */
static int race_finds_front(uint64_t seed, double se_scale, double df0, long *last_rung)
{
    static synth_t s;
    s.seed = seed;
    s.se_scale = se_scale;
    measure(&s);
    static double f[N * 3];
    static int group[N];
    for (int id = 0; id < N; id++) {
        exact(id, f + 3 * id);
        group[id] = id / NM;
    }
    opt_race_options_t o = {RUNGS, 0.05, evaluate, paired, &s, {df0}};
    opt_race_result_t r;
    err_t e = {0};
    assert_int_equal(opt_race_run(N, 3, 2, f, group, NG, &o, &r, &e), SO_OK);
    /* the Bonferroni family: per group, the designs of the groups no worse
     * in both exact objectives (its own too), at the 2 rungs that drop */
    double fam = 0, fg[3], fh[3];
    for (int g = 0; g < NG; g++)
        for (int h = 0; h < NG; h++) {
            exact(g * NM, fg);
            exact(h * NM, fh);
            fam += fh[0] <= fg[0] && fh[1] <= fg[1] ? NM : 0;
        }
    for (int k = 0; k + 1 < RUNGS; k++)
        assert_close(r.k[k], opt_race_margin(0.05, fam * (RUNGS - 1), o.df[k]), 1e-12, 0);
    if (df0 > 0 && df0 < 3) /* few df: a far wider margin than the normal's */
        assert_true(r.k[0] > 2 * opt_race_margin(0.05, fam * (RUNGS - 1), 0));
    int front[N], nf = full_front(&s, front);
    assert_true(nf > 0);
    int same = nf == r.nfront && !memcmp(front, r.front, sizeof(int) * (size_t)nf);
    assert_int_equal(r.evaluated[0], N);
    *last_rung = r.evaluated[RUNGS - 1];
    opt_race_result_free(&r);
    return same;
}

static void race_returns_the_true_front(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 8; seed++) {
        long last;
        assert_true(race_finds_front(seed, 1.0, 0, &last));
        /* rung 0's SEs as if from 3 blocks (2 df): a wider margin there, the
         * same front, still no full evaluation */
        long last2;
        assert_true(race_finds_front(seed, 1.0, 2, &last2));
        assert_true(last2 >= last && last2 * 10 < N);
        /* the race is no full evaluation in disguise: < 1/10 reach the last rung */
        if (last * 10 >= N)
            fail_msg("seed %llu: %ld of %d designs reached the last rung", (unsigned long long)seed,
                     last, N);
    }
}

static void an_overconfident_race_loses_front_designs(void **state)
{
    (void)state;
    /* the same race told a standard error 20 times too small drops front
     * designs: the margin is what keeps them */
    int lost = 0;
    for (uint64_t seed = 1; seed <= 8; seed++) {
        long last;
        lost += !race_finds_front(seed, 0.05, 0, &last);
    }
    assert_true(lost > 0);
}

/* What one comparison risks when its SE is estimated (a jackknife over M
 * blocks: M - 1 degrees of freedom): a difference whose truth is 0, normal
 * about it, against k of its estimated SEs (the true SE times sqrt(chi^2_df
 * / df)).  The normal margin, which takes the SE as exact, is passed far
 * more often than its chance p; Student's t for the df holds p. */
static void estimated_ses_need_the_t_margin(void **state)
{
    (void)state;
    const int draws = 400000;
    const double p = 0.01; /* alpha / comparisons of a margin */
    for (int df = 2; df <= 6; df += 4) {
        double kz = opt_race_margin(p, 1, 0), kt = opt_race_margin(p, 1, df);
        long over_z = 0, over_t = 0;
        for (int i = 0; i < draws; i++) {
            opt_rng_t r;
            opt_rng_seed(&r, 7, (uint64_t)df, (uint64_t)i);
            double diff = gauss(&r), chi2 = 0;
            for (int j = 0; j < df; j++) {
                double z = gauss(&r);
                chi2 += z * z;
            }
            double se = sqrt(chi2 / df);
            over_z += diff > kz * se;
            over_t += diff > kt * se;
        }
        double fz = (double)over_z / draws, ft = (double)over_t / draws;
        print_message("SE of %d df, chance %g: the normal margin %.3g passed %.4f, the t margin "
                      "%.3g %.4f\n",
                      df, p, kz, fz, kt, ft);
        assert_true(fz > 2.5 * p);                 /* 2 df: 0.074, 6 df: 0.027 */
        assert_true(ft > 0.9 * p && ft < 1.1 * p); /* 400 000 draws: sd 1.6 % of p */
    }
}

static void margin_is_bonferroni(void **state)
{
    (void)state;
    assert_close(opt_race_margin(0.05, 1, 0), 1.6448536269514722, 1e-9, 0);
    assert_close(opt_race_margin(0.05, 1e4, 0), 4.4171734134667, 1e-6, 0); /* Q^-1(5e-6) */
    assert_true(opt_race_margin(0.05, 1e6, 0) > opt_race_margin(0.05, 1e4, 0));
    /* SEs of few degrees of freedom: Student's t (tables: t_6 0.95 = 1.943180,
     * t_2 0.95 = 2.919986), wider the fewer, the normal's in the limit */
    assert_close(opt_race_margin(0.05, 1, 6), 1.9431802805153, 1e-9, 0);
    assert_close(opt_race_margin(0.05, 1, 2), 2.9199855803537, 1e-9, 0);
    assert_true(opt_race_margin(0.05, 1e4, 6) > 2 * opt_race_margin(0.05, 1e4, 0));
    assert_close(opt_race_margin(0.05, 1e4, 1e7), opt_race_margin(0.05, 1e4, 0), 1e-5, 0);
}

static void separability_is_declared(void **state)
{
    (void)state;
    opt_problem_t p = {.nvar = 4, .nobj = 3, .ncon = 1, .levels = {NU, NV, NP, NQ}};
    uint64_t outer;
    assert_false(opt_problem_separable(&p, 2, &outer)); /* undeclared: all variables */
    assert_int_equal(outer, 0xF);
    assert_int_equal(opt_problem_con_vars(&p, 0), 0xF);
    p.obj_vars[0] = 0x1; /* u */
    p.obj_vars[1] = 0x3; /* u, v */
    assert_true(opt_problem_separable(&p, 2, &outer));
    assert_int_equal(outer, 0x3);
    assert_int_equal(opt_problem_obj_vars(&p, 2), 0xF); /* the raced one: all */
    assert_false(opt_problem_separable(&p, 1, &outer)); /* objective 2 needs all */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(race_returns_the_true_front),
        cmocka_unit_test(an_overconfident_race_loses_front_designs),
        cmocka_unit_test(estimated_ses_need_the_t_margin),
        cmocka_unit_test(margin_is_bonferroni),
        cmocka_unit_test(separability_is_declared),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
