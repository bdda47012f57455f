/* study/robust: yield under scatter, its standard error, Sobol indices
 * (Ishigami), elasticities against a finite difference, thread independence. */
#include "test_util.h"

#include <string.h>

#include <gsl/gsl_cdf.h>

#include "case_io.h"
#include "robust.h"
#include "robust_impl.h"

static case_t *the_case;

static int load(void **state)
{
    (void)state;
    the_case = malloc(sizeof *the_case);
    err_t e = {0};
    return the_case && case_io_load_default(the_case, &e) == SO_OK ? 0 : -1;
}

static int unload(void **state)
{
    (void)state;
    free(the_case);
    return 0;
}

static design_t named(const case_t *c, const char *name)
{
    int k = case_find_design(c, name);
    assert_true(k >= 0);
    design_t d;
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &d, NULL), SO_OK);
    return d;
}

static void zero_scatter_yield_is_exact(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    memset(&c->tolerances, 0, sizeof c->tolerances);
    robust_options_t o = {200, 7, 2};
    robust_result_t r;
    err_t e = {0};
    design_t d19 = named(c, "19"), d14 = named(c, "14");
    assert_int_equal(robust_run(c, &d19, &o, &r, &e), SO_OK);
    assert_true(r.yield == 1.0);
    assert_true(r.yield_se == 0.0);
    assert_int_equal(r.failed, 0);
    assert_int_equal(robust_run(c, &d14, &o, &r, &e), SO_OK);
    assert_true(r.yield == 0.0);
    free(c);
}

/* The yield's 95 % interval (Wilson): where the SE collapses to 0 at 0 or n
 * of n (found by review: "0.0 % +- 0.0 %" of 30 samples read as certain) it
 * still bounds the yield; the values are the closed forms z^2 / (n + z^2)
 * at the edges and the textbook 50 of 100. */
static void yield_interval_at_the_edges(void **state)
{
    (void)state;
    double lo, hi, z2 = ROBUST_Z95 * ROBUST_Z95;
    robust_wilson(0, 30, ROBUST_Z95, &lo, &hi);
    assert_close(lo, 0.0, 0, 1e-15);
    assert_close(hi, z2 / (30 + z2), 1e-12, 0); /* 0.1135 */
    robust_wilson(30, 30, ROBUST_Z95, &lo, &hi);
    assert_close(lo, 30 / (30 + z2), 1e-12, 0);
    assert_close(hi, 1.0, 0, 1e-15);
    robust_wilson(50, 100, ROBUST_Z95, &lo, &hi);
    assert_close(lo, 0.40383, 0, 5e-6);
    assert_close(hi, 0.59617, 0, 5e-6);
    /* and robust_run reports it: 200 of 200 in without scatter */
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    memset(&c->tolerances, 0, sizeof c->tolerances);
    robust_options_t o = {200, 7, 2};
    robust_result_t r;
    err_t e = {0};
    design_t d19 = named(c, "19");
    assert_int_equal(robust_run(c, &d19, &o, &r, &e), SO_OK);
    assert_close(r.yield_lo, 200 / (200 + z2), 1e-12, 0);
    assert_true(r.yield_hi == 1.0);
    free(c);
}

/* Every sample below the endurance limit (infinite life): P5 is infinite at
 * any sample count, not GSL's 0 * inf = NaN where 0.05 (n - 1) is whole
 * (found by review: "-nan cycles" at 21, 1001, 10001 samples). */
static void infinite_lives_give_an_infinite_quantile(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    c->sn.endurance_stress = 1500e6; /* above every sample's stress */
    design_t d19 = named(c, "19");
    const long counts[] = {21, 1001, 1000};
    for (int k = 0; k < 3; k++) {
        robust_options_t o = {counts[k], 7, 2};
        robust_result_t r;
        err_t e = {0};
        assert_int_equal(robust_run(c, &d19, &o, &r, &e), SO_OK);
        if (!(isinf(r.life_p5) && r.life_p5 > 0))
            fail_msg("%ld samples: life P5 %g", counts[k], r.life_p5);
    }
    free(c);
}

/* The scatter of the design's discs scales the stress the design's discs
 * carry, not a listed stack's fixed entry that is critical (found by
 * review: the fixed 0.3 mm disc's stress was scaled by the design discs'
 * hmax / h_eq). */
static void stress_scale_only_on_the_design_discs(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    shim_stack_t *st = &c->valve[DIR_REBOUND].stack;
    memset(st, 0, sizeof *st);
    st->n = 2;
    st->entry[0].design = true;
    st->entry[1].thickness = 0.3e-3; /* thicker than #19's 0.2 mm: critical */
    st->entry[1].count = 1;
    err_t e = {0};
    if (case_io_validate(c, &e))
        fail_msg("%s", e.msg);
    design_t d = named(c, "19");
    eval_qs_t *q0 = calloc(1, sizeof *q0), *q1 = calloc(1, sizeof *q1);
    assert_int_equal(evaluate_quasi_static(c, &d, q0, NULL), SO_OK);
    int top = q0->n_stress_v - 1;
    assert_int_equal(q0->stress_entry[DIR_REBOUND][top], 1);
    const double scale[DIR_COUNT] = {1.05, 1.05};
    assert_int_equal(robust_evaluate(c, &d, scale, q1, NULL), SO_OK);
    assert_true(q1->stress[DIR_REBOUND][top] == q0->stress[DIR_REBOUND][top]);
    /* the compression valve's plain stack: its design discs, scaled */
    assert_close(q1->stress[DIR_COMPRESSION][top], 1.05 * q0->stress[DIR_COMPRESSION][top], 1e-15,
                 0);
    free(q0);
    free(q1);
    free(c);
}

static void yield_se_matches_seed_spread(void **state)
{
    (void)state;
    /* a scatter that puts #19 near the edge of the band: yield well inside (0, 1) */
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    c->tolerances.p[TOL_DISC_THICKNESS].spread *= 3;
    design_t d = named(c, "19");
    enum { SEEDS = 20, N = 300 };
    double y[SEEDS], se = 0;
    for (int s = 0; s < SEEDS; s++) {
        robust_options_t o = {N, (uint64_t)(100 + s), 0};
        robust_result_t r;
        err_t e = {0};
        assert_int_equal(robust_run(c, &d, &o, &r, &e), SO_OK);
        y[s] = r.yield;
        se += r.yield_se / SEEDS;
    }
    double m = 0, v = 0;
    for (int s = 0; s < SEEDS; s++)
        m += y[s] / SEEDS;
    for (int s = 0; s < SEEDS; s++)
        v += (y[s] - m) * (y[s] - m) / (SEEDS - 1);
    double sd = sqrt(v);
    print_message("yield %.3f, SE %.4f, seed spread %.4f, ratio %.2f\n", m, se, sd, se / sd);
    assert_true(m > 0.1 && m < 0.9);
    assert_true(se / sd < 1.5 && sd / se < 1.5);
    free(c);
}

static void threads_give_identical_results(void **state)
{
    (void)state;
    design_t d = named(the_case, "3");
    robust_result_t a, b;
    err_t e = {0};
    robust_options_t o1 = {300, 5, 1}, o3 = {300, 5, 3};
    assert_int_equal(robust_run(the_case, &d, &o1, &a, &e), SO_OK);
    assert_int_equal(robust_run(the_case, &d, &o3, &b, &e), SO_OK);
    assert_memory_equal(&a, &b, sizeof a);
}

/* Ishigami: f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x in [-pi, pi]^3. */
static int ishigami(const double *u, double *y, void *arg)
{
    (void)arg;
    double x1 = M_PI * (2 * u[0] - 1), x2 = M_PI * (2 * u[1] - 1), x3 = M_PI * (2 * u[2] - 1);
    y[0] = sin(x1) + 7.0 * sin(x2) * sin(x2) + 0.1 * pow(x3, 4) * sin(x1);
    return 0;
}

static void sobol_reproduces_ishigami(void **state)
{
    (void)state;
    /* analytic (a = 7, b = 0.1): S1 0.3139 0.4424 0, ST3 0.2437 */
    sobol_options_t o = {3, 1, 8192, 100, 11, 2};
    double s1[3], st[3], lo[3], hi[3], tlo[3], thi[3];
    err_t e = {0};
    assert_int_equal(robust_sobol(ishigami, NULL, &o, s1, st, lo, hi, tlo, thi, &e), SO_OK);
    print_message("S1 %.4f %.4f %.4f  ST %.4f %.4f %.4f\n", s1[0], s1[1], s1[2], st[0], st[1],
                  st[2]);
    assert_close(s1[0], 0.3139, 0, 0.02);
    assert_close(s1[1], 0.4424, 0, 0.02);
    assert_close(s1[2], 0.0, 0, 0.02);
    assert_close(st[2], 0.2437, 0, 0.02);
    assert_close(st[0], 0.5576, 0, 0.02); /* 1 - S2 - S3 */
    for (int j = 0; j < 3; j++) {
        assert_true(lo[j] <= s1[j] && s1[j] <= hi[j]);
        assert_true(tlo[j] <= st[j] && st[j] <= thi[j]);
    }
}

static void elasticity_matches_finite_difference(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    design_t d = named(c, "19");
    d.discs[DIR_REBOUND] = 1; /* a single-disc stack */
    int ny = robust_damper_outputs(c), np = robust_param_count();
    double *el = malloc(sizeof(double) * (size_t)(ny * np));
    err_t e = {0};
    assert_int_equal(robust_elasticities(c, &d, 1e-3, el, &e), SO_OK);
    /* the highest rebound band point: output 2 + n_reb - 1, parameter 0 */
    int nreb = c->band[DIR_REBOUND].n, out = 2 + nreb - 1;
    eval_qs_t qp, qm;
    design_t dp = d, dm = d;
    double h = 1e-2; /* a different, one-sided-free step than the module's */
    dp.thickness[DIR_REBOUND] *= 1 + h;
    dm.thickness[DIR_REBOUND] *= 1 - h;
    assert_int_equal(evaluate_quasi_static(c, &dp, &qp, &e), SO_OK);
    assert_int_equal(evaluate_quasi_static(c, &dm, &qm, &e), SO_OK);
    double fd =
        (log(qp.band_force[DIR_REBOUND][nreb - 1]) - log(qm.band_force[DIR_REBOUND][nreb - 1])) /
        (log1p(h) - log1p(-h));
    print_message("d ln F / d ln h: %.4f (module), %.4f (finite difference)\n", el[0 * ny + out],
                  fd);
    assert_true(el[0 * ny + out] > 0); /* a stiffer disc gives more force */
    assert_close(el[0 * ny + out], fd, 0.02, 1e-3);
    /* eps_DF (output 0) of #19 itself, which sits on its nominal: a V in
     * the rebound thickness (parameter 0), no single elasticity (found by
     * review: -16.5 printed for one-sided slopes of +1 260 and -1 290) */
    design_t d19 = named(c, "19");
    assert_int_equal(robust_elasticities(c, &d19, 1e-3, el, &e), SO_OK);
    if (!isnan(el[0 * ny + 0]))
        fail_msg("eps_DF's elasticity to the rebound thickness at #19: %g, not n/a", el[0]);
    assert_true(isfinite(el[0 * ny + out]) && el[0 * ny + out] > 0); /* a force: smooth */
    free(el);
    free(c);
}

/* The preload's scatter (issue 21 item 7): lognormal keeps the nominal as
 * its mean and the spread as its sd and never goes below 0; the truncated
 * normal is the normal conditioned on >= 0; normal and uniform draws below
 * 0 are counted (robust_result_t.preload_clipped), never hidden. */
static void preload_scatter_cannot_go_negative(void **state)
{
    (void)state;
    const double z0 = 4.05e-6, sd = 10e-6;
    scatter_t ln = {SCATTER_LOGNORMAL, sd}, tn = {SCATTER_TRUNCATED_NORMAL, sd};
    /* moments by the midpoint rule over u (the inverse CDF of each quantile) */
    const int n = 200000;
    double m = 0, m2 = 0, lo = INFINITY;
    for (int i = 0; i < n; i++) {
        double x = robust_value(&ln, z0, (i + 0.5) / n);
        m += x / n;
        m2 += x * x / n;
        lo = fmin(lo, x);
    }
    assert_true(lo > 0);
    assert_close(m, z0, 2e-3, 0);
    assert_close(sqrt(m2 - m * m), sd, 0.03, 0); /* the far tail converges slowly */
    /* the truncated normal's CDF at its draw is u */
    double cut = gsl_cdf_ugaussian_P(-z0 / sd);
    for (double u = 0.01; u < 1; u += 0.07) {
        double x = robust_value(&tn, z0, u);
        assert_true(x >= 0);
        assert_close((gsl_cdf_ugaussian_P((x - z0) / sd) - cut) / (1 - cut), u, 1e-9, 1e-12);
    }
    assert_close(robust_below_zero(&tn, z0), 0.3427388, 1e-6, 0); /* Phi(-0.405) */
    assert_true(robust_below_zero(&ln, z0) == 0);
    /* a Monte Carlo run states and counts the clipped normal draws */
    case_t *c = malloc(sizeof *c);
    *c = *the_case;
    design_t d19 = named(c, "19");
    robust_options_t o = {2000, 3, 2};
    robust_result_t r;
    err_t e = {0};
    int dists[] = {SCATTER_NORMAL, SCATTER_TRUNCATED_NORMAL, SCATTER_LOGNORMAL};
    for (int k = 0; k < 3; k++) {
        c->tolerances.p[TOL_PRELOAD] = (scatter_t){dists[k], sd};
        assert_int_equal(robust_run(c, &d19, &o, &r, &e), SO_OK);
        for (int v = 0; v < DIR_COUNT; v++) {
            double p = gsl_cdf_ugaussian_P(-c->valve[v].preload / sd);
            if (dists[k] == SCATTER_LOGNORMAL)
                p = 0;
            assert_close(r.preload_below_zero[v], p, 1e-12, 0);
            long want = dists[k] == SCATTER_NORMAL ? (long)(p * o.samples) : 0;
            double tol = 4 * sqrt(o.samples * p * (1 - p)) + 1; /* binomial */
            if (fabs((double)(r.preload_clipped[v] - want)) > tol)
                fail_msg("valve %d, dist %d: %ld clipped, expected %ld +- %.0f", v, dists[k],
                         r.preload_clipped[v], want, tol);
        }
    }
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zero_scatter_yield_is_exact),
        cmocka_unit_test(infinite_lives_give_an_infinite_quantile),
        cmocka_unit_test(yield_interval_at_the_edges),
        cmocka_unit_test(stress_scale_only_on_the_design_discs),
        cmocka_unit_test(yield_se_matches_seed_spread),
        cmocka_unit_test(threads_give_identical_results),
        cmocka_unit_test(sobol_reproduces_ishigami),
        cmocka_unit_test(elasticity_matches_finite_difference),
        cmocka_unit_test(preload_scatter_cannot_go_negative),
    };
    return cmocka_run_group_tests(tests, load, unload);
}
