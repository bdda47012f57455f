/* study/refine: the multi-fidelity front.  On a reduced space, "screen at the
 * short record, re-evaluate the contenders at the long record" must give the
 * same front as simulating every feasible design at the long record. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "pareto.h"
#include "pool.h"
#include "dp_race.h"
#include "refine.h"

/* 0-based levels: the valve pairs that meet the band on the paper case
 * (enumerate --no-psd), with the top-mount factors at both ends */
static const int comp[][2] = {{2, 6}, {3, 3}, {4, 1}};
static const int reb[][2] = {{3, 1}, {2, 3}, {1, 8}, {4, 0}};
static const int mount[][2] = {{0, 9}, {9, 9}, {4, 4}};
enum { NC = 3, NR = 4, NM = 3, N = NC * NR * NM };

static case_t *reduced_case(void)
{
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load_default(c, &e), SO_OK);
    c->excitation.record = 2.0;
    c->excitation.long_record_s = 8.0;
    c->optimizer.refine_margin_se = 2.0;
    return c;
}

static void designs(double *x)
{
    int k = 0;
    for (int a = 0; a < NC; a++)
        for (int b = 0; b < NR; b++)
            for (int m = 0; m < NM; m++, k++) {
                double *v = x + k * CASE_NVARS;
                v[0] = comp[a][0];
                v[1] = comp[a][1];
                v[2] = reb[b][0];
                v[3] = reb[b][1];
                v[4] = mount[m][0];
                v[5] = mount[m][1];
            }
}

/* Evaluate x[n] with problem p into memo (by index: thread-independent). */
static void evaluate_into(const opt_problem_t *p, const double *x, int n, opt_memo_t *memo)
{
    opt_pool_t *pool = NULL;
    err_t e = {0};
    assert_int_equal(opt_pool_create(2, &pool, &e), SO_OK);
    double f[N * 3], g[N * DP_NCON];
    int st[N];
    opt_pool_evaluate(pool, p, n, x, f, g, st, NULL);
    for (int i = 0; i < n; i++)
        assert_true(opt_memo_add(memo, x + i * CASE_NVARS, f + 3 * i, g + DP_NCON * i, st[i],
                                 NULL) == SO_OK);
    opt_pool_free(pool);
}

static int cmp_x(const void *a, const void *b)
{
    return memcmp(a, b, sizeof(double) * CASE_NVARS);
}

static void screen_and_refine_equals_all_long(void **state)
{
    (void)state;
    case_t *c = reduced_case();
    err_t e = {0};
    vibration_t *vs = NULL;
    assert_int_equal(vibration_create(c, true, &vs, &e), SO_OK);
    damper_problem_t dp;
    opt_problem_t p;
    assert_int_equal(damper_problem_setup(&dp, c, vs, &p, NULL), SO_OK);
    assert_non_null(dp.records); /* a long record asks the run to keep the records */
    double x[N * CASE_NVARS];
    designs(x);
    opt_memo_t *memo = NULL;
    assert_int_equal(opt_memo_create(CASE_NVARS, 3, DP_NCON, &memo, &e), SO_OK);
    evaluate_into(&p, x, N, memo);
    dp_refined_t *r = NULL;
    if (dp_refine(&dp, memo, 2, NULL, &r, &e))
        fail_msg("refine: %s", e.msg);

    /* the reference: every feasible design at the long record */
    case_t *cl = malloc(sizeof *cl);
    *cl = *c;
    cl->excitation.record = c->excitation.long_record_s;
    cl->excitation.long_record_s = 0;
    vibration_t *vl = NULL;
    assert_int_equal(vibration_create(cl, true, &vl, &e), SO_OK);
    damper_problem_t dl;
    opt_problem_t pl;
    assert_int_equal(damper_problem_setup(&dl, cl, vl, &pl, NULL), SO_OK);
    opt_memo_t *all = NULL;
    assert_int_equal(opt_memo_create(CASE_NVARS, 3, DP_NCON, &all, &e), SO_OK);
    evaluate_into(&pl, x, N, all);
    double f[N * 3], cv[N];
    int idx[N], feasible = 0;
    for (int i = 0; i < N; i++) {
        memcpy(f + 3 * i, opt_memo_f(all, i), sizeof(double) * 3);
        const double *g = opt_memo_g(all, i);
        cv[i] = opt_memo_status(all, i) ? INFINITY : fmax(0, g[0]) + fmax(0, g[1]) + fmax(0, g[2]);
        feasible += cv[i] == 0;
    }
    int nf = pareto_filter(f, cv, N, 3, idx, NULL);
    print_message("%d designs, %d feasible; screened %ld, re-evaluated %d at %g s; front %d "
                  "(all-long %d)\n",
                  N, feasible, r->screened, r->n, r->record_s, r->nf, nf);
    assert_int_equal(r->screened, feasible);
    assert_true(r->n < feasible); /* the screen saved long runs */
    assert_int_equal(r->nf, nf);
    double a[N * CASE_NVARS], b[N * CASE_NVARS];
    memcpy(a, r->fx, sizeof(double) * CASE_NVARS * (size_t)nf);
    for (int i = 0; i < nf; i++)
        memcpy(b + i * CASE_NVARS, opt_memo_x(all, idx[i]), sizeof(double) * CASE_NVARS);
    qsort(a, (size_t)nf, sizeof(double) * CASE_NVARS, cmp_x);
    qsort(b, (size_t)nf, sizeof(double) * CASE_NVARS, cmp_x);
    assert_memory_equal(a, b, sizeof(double) * CASE_NVARS * (size_t)nf);
    /* and the values are the long record's, bit for bit */
    for (int i = 0; i < nf; i++) {
        int k = dp_refined_find(r, opt_memo_x(all, idx[i]));
        assert_true(k >= 0);
        assert_true(r->eps[k] == opt_memo_f(all, idx[i])[1]);
        assert_true(r->se[k] > 0);
    }
    dp_refined_free(r);
    damper_problem_free(&dl);
    damper_problem_free(&dp);
    opt_memo_free(all);
    opt_memo_free(memo);
    vibration_free(vl);
    vibration_free(vs);
    free(cl);
    free(c);
}

static void records_survive_a_missing_table(void **state)
{
    (void)state;
    /* without kept records (a resumed run) the short record is simulated
     * again: the same refinement */
    case_t *c = reduced_case();
    err_t e = {0};
    vibration_t *vs = NULL;
    assert_int_equal(vibration_create(c, true, &vs, &e), SO_OK);
    damper_problem_t dp;
    opt_problem_t p;
    assert_int_equal(damper_problem_setup(&dp, c, vs, &p, NULL), SO_OK);
    enum { M = 6 };
    double x[N * CASE_NVARS];
    designs(x);
    opt_memo_t *memo = NULL;
    assert_int_equal(opt_memo_create(CASE_NVARS, 3, DP_NCON, &memo, &e), SO_OK);
    evaluate_into(&p, x, M, memo);
    c->excitation.long_record_s = 4.0;
    dp_refined_t *with = NULL, *without = NULL;
    assert_int_equal(dp_refine(&dp, memo, 1, NULL, &with, &e), SO_OK);
    dp_records_free(dp.records);
    dp.records = NULL;
    assert_int_equal(dp_refine(&dp, memo, 2, NULL, &without, &e), SO_OK);
    assert_int_equal(with->n, without->n);
    assert_memory_equal(with->x, without->x, sizeof(double) * CASE_NVARS * (size_t)with->n);
    assert_memory_equal(with->eps, without->eps, sizeof(double) * (size_t)with->n);
    dp_refined_free(with);
    dp_refined_free(without);
    damper_problem_free(&dp);
    opt_memo_free(memo);
    vibration_free(vs);
    free(c);
}

/* The progress a race tells: each (done, total) call in order. */
typedef struct {
    int n, done[64], total[64];
} told_t;

static void tell(void *arg, int done, int total)
{
    told_t *t = arg;
    if (t->n < 64) {
        t->done[t->n] = done;
        t->total[t->n] = total;
    }
    t->n++;
}

/* optimizer.refine_race (issue 22 item 1: optimize uses the separable
 * structure in its refinement): the screened designs race by stack pair up
 * the ladder; the front must be the front of every raceable design at the
 * long record (dp_refine_rows over all of them: the same long-record runs,
 * so the same bits), with fewer long runs than designs.  The designs are
 * three mounts of each pair, not a grid: what an optimization leaves. */
static void race_refine_at(double record, double long_record, int rungs, int m)
{
    case_t *c = reduced_case();
    c->excitation.record = record;
    c->excitation.long_record_s = long_record;
    err_t e = {0};
    vibration_t *vs = NULL;
    assert_int_equal(vibration_create(c, true, &vs, &e), SO_OK);
    damper_problem_t dp;
    opt_problem_t p;
    assert_int_equal(damper_problem_setup(&dp, c, vs, &p, NULL), SO_OK);
    double x[N * CASE_NVARS];
    designs(x);
    opt_memo_t *memo = NULL;
    assert_int_equal(opt_memo_create(CASE_NVARS, 3, DP_NCON, &memo, &e), SO_OK);
    evaluate_into(&p, x, m, memo); /* the first m: m / NM pairs */
    dp_race_stats_t st;
    dp_refined_t *r = NULL, *all = NULL;
    told_t told = {0};
    if (dp_race_refine(&dp, &p, memo, 2, NULL, tell, &told, &r, &st, &e))
        fail_msg("race refine: %s", e.msg);
    int rows[N], n = 0;
    for (int i = 0; i < m; i++)
        if (dp_refine_candidate(memo, i))
            rows[n++] = i;
    assert_int_equal(dp_refine_rows(&dp, memo, rows, n, 2, NULL, NULL, NULL, &all, &e), SO_OK);
    print_message("records %g..%g s: %d raceable designs of %ld pairs; rig runs", record,
                  long_record, n, st.feasible);
    for (int i = 0; i < st.rungs; i++)
        print_message(" %ld at %g s", st.rig_runs[i], st.record_s[i]);
    print_message("; front %d (all-long %d), k %.3g\n", r->nf, all->nf, st.k[0]);
    assert_int_equal(st.rungs, rungs);
    assert_int_equal(st.stacks, n);
    assert_int_equal(st.rig_runs[0], n);
    assert_int_equal(st.feasible, m / NM);   /* the pairs: each meets band and stress */
    assert_true(st.rig_runs[rungs - 1] < n); /* the race dropped designs */
    assert_int_equal(r->n, st.rig_runs[rungs - 1]);
    assert_int_equal(r->screened, n); /* progress.cfg's refine_screened, as dp_refine's */
    assert_true(st.k[0] > 2 && st.comparisons > 0);
    /* each rung's margin from its record's jackknife degrees of freedom */
    case_t *at = malloc(sizeof *at);
    assert_non_null(at);
    for (int k = 0; k + 1 < st.rungs; k++) {
        *at = *c;
        at->excitation.record = st.record_s[k];
        assert_int_equal(st.df[k], vibration_record_segments(at) - 1);
        assert_true(st.k[k] > opt_race_margin(DP_RACE_ALPHA, 1, 0));
        if (k > 0) /* a longer record: more segments, a narrower margin */
            assert_true(st.df[k] > st.df[k - 1] && st.k[k] < st.k[k - 1]);
    }
    free(at);
    /* progress: each rung after the screen says (0, runs) then every run,
     * (one thread's order for a rung: the counts only) */
    long expect = 0;
    for (int i = 1; i < rungs; i++)
        expect += 1 + st.rig_runs[i];
    assert_int_equal(told.n, expect);
    for (int i = 1, k = 0; i < rungs && told.n <= 64; k += 1 + (int)st.rig_runs[i], i++) {
        assert_int_equal(told.done[k], 0);
        assert_int_equal(told.total[k], st.rig_runs[i]);
        assert_int_equal(told.total[k + (int)st.rig_runs[i]], st.rig_runs[i]);
    }
    assert_int_equal(r->nf, all->nf);
    double a[N * CASE_NVARS], b[N * CASE_NVARS];
    memcpy(a, r->fx, sizeof(double) * CASE_NVARS * (size_t)r->nf);
    memcpy(b, all->fx, sizeof(double) * CASE_NVARS * (size_t)r->nf);
    qsort(a, (size_t)r->nf, sizeof(double) * CASE_NVARS, cmp_x);
    qsort(b, (size_t)r->nf, sizeof(double) * CASE_NVARS, cmp_x);
    assert_memory_equal(a, b, sizeof(double) * CASE_NVARS * (size_t)r->nf);
    for (int i = 0; i < r->nf; i++) { /* the long record's values, bit for bit */
        int k = dp_refined_find(all, r->fx + (size_t)i * CASE_NVARS);
        int j = dp_refined_find(r, r->fx + (size_t)i * CASE_NVARS);
        assert_true(k >= 0 && j >= 0);
        assert_true(r->eps[j] == all->eps[k]);
    }
    dp_refined_free(r);
    dp_refined_free(all);
    damper_problem_free(&dp);
    opt_memo_free(memo);
    vibration_free(vs);
    free(c);
}

static void race_refine_equals_all_long(void **state)
{
    (void)state;
    race_refine_at(2.0, 8.0, 2, N); /* the screen's values, then the long record */
    /* and a rung between, on the race's own threads (the reference, every
     * design at 16 s, is the test's cost: 4 pairs) */
    race_refine_at(1.0, 16.0, 3, NR * NM);
}

static void race_refine_refuses_what_is_judged_per_design(void **state)
{
    (void)state;
    case_t *c = reduced_case();
    c->constraints.mount_travel = 1e-3;
    err_t e = {0};
    vibration_t *vs = NULL;
    assert_int_equal(vibration_create(c, true, &vs, &e), SO_OK);
    damper_problem_t dp;
    opt_problem_t p;
    assert_int_equal(damper_problem_setup(&dp, c, vs, &p, NULL), SO_OK);
    opt_memo_t *memo = NULL;
    assert_int_equal(opt_memo_create(CASE_NVARS, p.nobj, DP_NCON, &memo, &e), SO_OK);
    dp_race_stats_t st;
    dp_refined_t *r = NULL;
    assert_int_equal(dp_race_refine(&dp, &p, memo, 1, NULL, NULL, NULL, &r, &st, &e), SO_ERR_INPUT);
    assert_null(r);
    assert_non_null(strstr(e.msg, "the refinement cannot race"));
    opt_memo_free(memo);
    /* two designs of one stack pair whose eps_DF differ: the race's bound
     * (one front design a pair) would not hold, so it stops, naming them */
    damper_problem_free(&dp);
    c->constraints.mount_travel = 0;
    assert_int_equal(damper_problem_setup(&dp, c, vs, &p, NULL), SO_OK);
    assert_int_equal(opt_memo_create(CASE_NVARS, 3, DP_NCON, &memo, &e), SO_OK);
    double x[N * CASE_NVARS], f[2][3] = {{0.1, 0.2, 7.0}, {0.1000001, 0.19, 7.0}}, g[DP_NCON] = {0};
    designs(x); /* the first two: one stack pair, two mounts */
    for (int i = 0; i < 2; i++)
        assert_int_equal(opt_memo_add(memo, x + i * CASE_NVARS, f[i], g, 0, &e), SO_OK);
    assert_int_equal(dp_race_refine(&dp, &p, memo, 1, NULL, NULL, NULL, &r, &st, &e), SO_ERR_INPUT);
    assert_null(r);
    assert_non_null(strstr(e.msg, "memo rows 1 and 2"));
    opt_memo_free(memo);
    damper_problem_free(&dp);
    vibration_free(vs);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(screen_and_refine_equals_all_long),
        cmocka_unit_test(records_survive_a_missing_table),
        cmocka_unit_test(race_refine_equals_all_long),
        cmocka_unit_test(race_refine_refuses_what_is_judged_per_design),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
