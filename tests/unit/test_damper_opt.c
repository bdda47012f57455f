/* The shock-absorber case through opt/: on a reduced design space that can be
 * enumerated in the test time, NSGA-II reaches >= 99 % of the exact front's
 * hypervolume with fewer unique evaluations than the space has designs. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "damper_problem.h"
#include "enumerate.h"
#include "evaluate.h"
#include "nsga2.h"
#include "pareto.h"

static void set_levels(levels_t *l, int n, const double *v, double scale)
{
    l->n = n;
    for (int i = 0; i < n; i++)
        l->value[i] = v[i] * scale;
}

static case_t *reduced_case(void)
{
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    const double h[] = {0.15, 0.2, 0.25}, nc[] = {6, 7, 8}, nr[] = {4, 5, 9};
    const double sf[] = {0.1, 0.2, 0.3}, sx[] = {0.4, 0.8};
    set_levels(&c->levels[VAR_HC], 3, h, 1e-3);
    set_levels(&c->levels[VAR_NC], 3, nc, 1);
    set_levels(&c->levels[VAR_HR], 3, h, 1e-3);
    set_levels(&c->levels[VAR_NR], 3, nr, 1);
    set_levels(&c->levels[VAR_SF], 3, sf, 1);
    set_levels(&c->levels[VAR_SX], 2, sx, 1);
    /* reduced-fidelity spectrum: one 0.5 s Welch segment */
    c->excitation.record = 0.5;
    /* the named designs must sit in the reduced space: #14 (the PSD baseline) does */
    c->n_designs = 1;
    snprintf(c->design[0].name, sizeof c->design[0].name, "14");
    const int l14[6] = {1, 2, 3, 3, 1, 2}; /* 0.15 x 7, 0.25 x 9 -> near #14 */
    memcpy(c->design[0].level, l14, sizeof l14);
    snprintf(c->objectives.baseline, sizeof c->objectives.baseline, "14");
    snprintf(c->reference_design, sizeof c->reference_design, "14");
    return c;
}

/* dp_rank groups rows by x1..x4 for the durability term: the quasi-static
 * verdict must not depend on the top-mount factors x5, x6. */
static void quasi_static_ignores_top_mount(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    int level[CASE_NVARS] = {3, 7, 3, 4, 1, 8};
    design_t d;
    eval_qs_t *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    assert_int_equal(case_design_from_levels(c, level, &d, NULL), SO_OK);
    assert_int_equal(evaluate_quasi_static(c, &d, a, NULL), SO_OK);
    for (int sf = 1; sf <= c->levels[VAR_SF].n; sf += 3)
        for (int sx = 1; sx <= c->levels[VAR_SX].n; sx += 4) {
            level[VAR_SF] = sf;
            level[VAR_SX] = sx;
            assert_int_equal(case_design_from_levels(c, level, &d, NULL), SO_OK);
            assert_int_equal(evaluate_quasi_static(c, &d, b, NULL), SO_OK);
            assert_true(a->life == b->life);
            assert_true(a->critical_stress == b->critical_stress);
            assert_true(a->eps_df == b->eps_df && a->eps_s == b->eps_s);
        }
    free(a);
    free(b);
    free(c);
}

/* A design whose quasi-static part fails has defined numbers (0) in f and
 * g, not what the caller's buffer held: the memo, the checkpoint and
 * evaluations.csv keep them, and the same run must write the same files
 * (found by review: g was left as it was).  evaluations.csv leaves such a
 * row's constraint columns empty. */
static void a_failed_design_has_defined_numbers(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    damper_problem_t dp;
    opt_problem_t p;
    assert_int_equal(damper_problem_setup(&dp, c, NULL, &p, NULL), SO_OK);
    const double x[CASE_NVARS] = {99, 3, 1, 4, 2, 2}; /* x1 past its levels: no design */
    double f[3], g[DP_NCON];
    for (int j = 0; j < 3; j++)
        f[j] = 123.0;
    for (int j = 0; j < DP_NCON; j++)
        g[j] = 123.0;
    assert_int_equal(p.eval(p.ctx, 0, x, f, g), 1);
    for (int j = 0; j < p.nobj; j++)
        assert_true(f[j] == 0.0);
    for (int j = 0; j < DP_NCON; j++)
        assert_true(g[j] == 0.0);
    opt_memo_t *m = NULL;
    assert_int_equal(opt_memo_create(CASE_NVARS, p.nobj, DP_NCON, &m, NULL), SO_OK);
    assert_int_equal(opt_memo_add(m, x, f, g, 1, NULL), SO_OK);
    dp_results_t r = {.c = c, .m = p.nobj, .memo = m};
    char *text = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&text, &len);
    assert_non_null(fp);
    assert_int_equal(dp_write_evaluations(fp, &r), 0);
    fclose(fp);
    const char *row = strstr(text, "\n1,");
    assert_non_null(row);
    assert_non_null(strstr(row, ",,,,,,,,,,,,failed"));
    free(text);
    opt_memo_free(m);
    damper_problem_free(&dp);
    free(c);
}

/* The rank order is total: ascending, NaN last, ties in index order. */
static void rank_order_total(void **state)
{
    (void)state;
    const double s[] = {3, NAN, 1, 3, -INFINITY, 1, NAN, 0};
    const int want[] = {4, 7, 2, 5, 0, 3, 1, 6};
    int order[8];
    assert_int_equal(dp_rank_order(s, 8, order, NULL), SO_OK);
    for (int i = 0; i < 8; i++)
        assert_int_equal(order[i], want[i]);
    /* a large random input against the definition */
    enum { N = 20000 };
    double *v = malloc(sizeof(double) * N);
    int *o = malloc(sizeof(int) * N);
    unsigned long long r = 7;
    for (int i = 0; i < N; i++) {
        r = r * 6364136223846793005ULL + 1442695040888963407ULL;
        v[i] = (double)(r >> 54); /* many ties */
    }
    assert_int_equal(dp_rank_order(v, N, o, NULL), SO_OK);
    for (int a = 1; a < N; a++)
        assert_true(v[o[a - 1]] < v[o[a]] || (v[o[a - 1]] == v[o[a]] && o[a - 1] < o[a]));
    free(v);
    free(o);
}

/* Grouping rows by valves gives the scores of one evaluation per row. */
static void rank_scores_match_per_row(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    enum { N = 40 };
    double x[N * CASE_NVARS], f[N * 2], g[N * DP_NCON] = {0};
    unsigned long long r = 99;
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < CASE_NVARS; j++) {
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            /* few valve pairs, so groups have several rows */
            int nl = j < 4 ? 2 : c->levels[j].n;
            x[i * CASE_NVARS + j] = (double)((r >> 33) % (unsigned)nl);
        }
        f[2 * i] = (double)(i % 7);
        f[2 * i + 1] = (double)(i % 5);
    }
    dp_results_t res;
    assert_int_equal(dp_results_init(&res, c, NULL, 2, NULL), SO_OK);
    res.n = N;
    res.x = x;
    res.f = f;
    res.g = g;
    double dist[N], score[N];
    int order[N];
    dp_rank(&res, dist, score, order, NULL);
    /* the definition, row by row (paper §6 preference terms) */
    double pref[N][3], lo[3] = {INFINITY, INFINITY, INFINITY},
                       hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < N; i++) {
        int level[CASE_NVARS];
        for (int j = 0; j < CASE_NVARS; j++)
            level[j] = (int)x[i * CASE_NVARS + j] + 1;
        design_t d;
        eval_qs_t q;
        assert_int_equal(case_design_from_levels(c, level, &d, NULL), SO_OK);
        double life = evaluate_quasi_static(c, &d, &q, NULL) ? 0 : q.life;
        life = isinf(life) ? 1e12 : life;
        pref[i][0] = d.discs[0] + d.discs[1];
        pref[i][1] = d.thickness[0] == d.thickness[1] ? 0.0 : 1.0;
        pref[i][2] = -log10(fmax(life, 1.0));
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], pref[i][k]);
            hi[k] = fmax(hi[k], pref[i][k]);
        }
    }
    for (int i = 0; i < N; i++) {
        double want = dist[i];
        for (int k = 0; k < 3; k++)
            want += res.weight[k] * (pref[i][k] - lo[k]) / (hi[k] > lo[k] ? hi[k] - lo[k] : 1.0);
        assert_true(score[i] == want);
    }
    for (int a = 1; a < N; a++)
        assert_true(score[order[a - 1]] <= score[order[a]]);
    free(c);
}

static void ga_reaches_exact_front(void **state)
{
    (void)state;
    case_t *c = reduced_case();
    vibration_t *vib = NULL;
    err_t e = {0};
    if (vibration_create(c, true, &vib, &e))
        fail_msg("%s", e.msg);
    damper_problem_t dp;
    opt_problem_t p;
    assert_int_equal(damper_problem_setup(&dp, c, vib, &p, NULL), SO_OK);
    int space = (int)opt_problem_space_size(&p);
    assert_int_equal(space, 486);

    /* exact front by enumeration */
    opt_pool_t *pool = NULL;
    assert_int_equal(opt_pool_create(2, &pool, NULL), 0);
    opt_memo_t *memo = NULL;
    assert_int_equal(opt_memo_create(6, 3, DP_NCON, &memo, NULL), 0);
    long done = 0;
    assert_int_equal(opt_enumerate(&p, pool, 64, memo, NULL, NULL, NULL, &done, NULL), 0);
    assert_int_equal(done, space);
    double *f = malloc(sizeof(double) * 3 * (size_t)space), *cv = malloc(sizeof(double) * space);
    int *idx = malloc(sizeof(int) * (size_t)space);
    for (int i = 0; i < space; i++) {
        memcpy(f + 3 * i, opt_memo_f(memo, i), 3 * sizeof(double));
        cv[i] = opt_memo_status(memo, i) ? INFINITY : 0;
        for (int j = 0; j < DP_NCON; j++)
            cv[i] += fmax(0, opt_memo_g(memo, i)[j]);
    }
    int nf = pareto_filter(f, cv, space, 3, idx, NULL);
    assert_true(nf >= 1);
    double *front = malloc(sizeof(double) * 3 * (size_t)nf),
           ref[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int a = 0; a < nf; a++)
        for (int j = 0; j < 3; j++) {
            front[3 * a + j] = f[3 * idx[a] + j];
            ref[j] = fmax(ref[j], front[3 * a + j]);
        }
    for (int j = 0; j < 3; j++)
        ref[j] = ref[j] * 1.1 + 1e-3;
    double hv_exact = pareto_hypervolume(front, nf, 3, ref);
    assert_true(hv_exact > 0);

    /* NSGA-II */
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 16;
    o.generations = 20;
    o.seed = 5;
    o.threads = 2;
    o.pareto_fraction = 0.35;
    o.have_hv_ref = 1;
    memcpy(o.hv_ref, ref, sizeof ref);
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_run(s);
    const double *ax, *af;
    int na = nsga2_front(s, &ax, &af, NULL);
    double hv = pareto_hypervolume(af, na, 3, ref);
    long unique = nsga2_progress(s)->unique;
    print_message("exact front: %d designs, HV %.6g; GA: %d designs, HV %.6g (%.2f %%), %ld "
                  "unique evaluations of %d\n",
                  nf, hv_exact, na, hv, 100 * hv / hv_exact, unique, space);
    assert_true(hv >= 0.99 * hv_exact);
    assert_true(unique < space);
    nsga2_free(s);
    free(f);
    free(cv);
    free(idx);
    free(front);
    opt_memo_free(memo);
    opt_pool_free(pool);
    damper_problem_free(&dp);
    vibration_free(vib);
    free(c);
}

/* dp_design_point (the TUI's Pareto ranked from the Design screen's design):
 * the named reference design's levels give dp_reference_point's P0 at the
 * same record, a longer record another eps_PSD and the same quasi-static
 * objectives; a level outside the case refused, naming it. */
static void design_point_is_reference_point(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    snprintf(c->preferences.reference, sizeof c->preferences.reference, "19");
    const int *l19 = c->design[case_find_design(c, "19")].level;
    double ref[4], des[4], longer[4];
    err_t e = {0};
    assert_int_equal(dp_reference_point(c, 3, 0, ref, &e), SO_OK);
    assert_int_equal(dp_design_point(c, l19, 3, 0, des, &e), SO_OK);
    for (int k = 0; k < 4; k++)
        assert_true(ref[k] == des[k]);
    assert_true(des[1] > 0 && des[1] < 1); /* a rig run's value, not a failure's */
    assert_int_equal(dp_design_point(c, l19, 3, 4.0, longer, &e), SO_OK);
    assert_true(longer[0] == des[0] && longer[2] == des[2]);
    assert_true(longer[1] != des[1] && longer[1] > 0 && longer[1] < 1);
    assert_int_equal(dp_reference_point(c, 3, 4.0, ref, &e), SO_OK);
    assert_true(ref[1] == longer[1]);
    /* two objectives: no rig, the record does not matter */
    assert_int_equal(dp_design_point(c, l19, 2, 4.0, des, &e), SO_OK);
    assert_true(des[0] == longer[0] && des[1] == longer[2]);
    int bad[CASE_NVARS];
    memcpy(bad, l19, sizeof bad);
    bad[VAR_NR] = c->levels[VAR_NR].n + 1;
    assert_int_equal(dp_design_point(c, bad, 3, 0, des, &e), SO_ERR_INPUT);
    char want[32];
    snprintf(want, sizeof want, "outside 1..%d", c->levels[VAR_NR].n);
    assert_non_null(strstr(e.msg, want));
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ga_reaches_exact_front),
        cmocka_unit_test(quasi_static_ignores_top_mount),
        cmocka_unit_test(a_failed_design_has_defined_numbers),
        cmocka_unit_test(rank_order_total),
        cmocka_unit_test(rank_scores_match_per_row),
        cmocka_unit_test(design_point_is_reference_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
