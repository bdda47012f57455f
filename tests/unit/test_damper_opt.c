/* The shock-absorber case through opt/: on a reduced design space that can be
 * enumerated in the test time, NSGA-II reaches >= 99 % of the exact front's
 * hypervolume with fewer unique evaluations than the space has designs. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "damper_problem.h"
#include "enumerate.h"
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
    damper_problem_setup(&dp, c, vib, &p);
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
    int nf = pareto_filter(f, cv, space, 3, idx);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ga_reaches_exact_front),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
