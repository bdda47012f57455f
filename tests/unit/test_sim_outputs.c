/* What a rig run stores (issue 9, cost): rod_acc_only keeps rod_acc alone,
 * with the bits of a full run, and eps_PSD (which uses it) is unchanged. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "simulate.h"
#include "vibration.h"

static case_t base;

static int load(void **state)
{
    (void)state;
    return case_io_load_default(&base, NULL) == SO_OK ? 0 : -1;
}

static void rod_acc_only_same_bits(void **state)
{
    (void)state;
    case_t c = base;
    c.excitation.record = 1.0;
    vibration_t *v = NULL;
    assert_int_equal(vibration_create(&c, false, &v, NULL), SO_OK);
    int k = case_find_design(&c, "19");
    assert_true(k >= 0);
    design_t d;
    assert_int_equal(case_design_from_levels(&c, c.design[k].level, &d, NULL), SO_OK);
    sim_options_t o;
    simulate_default_options(&c, SIM_RIG, &o);
    o.excitation = vibration_excitation(v);
    sim_result_t a, b;
    err_t e = {0};
    if (simulate_run(&c, &d, &o, &b, &e) != SO_OK) /* everything stored */
        fail_msg("%s", e.msg);
    o.rod_acc_only = true;
    if (simulate_run(&c, &d, &o, &a, &e) != SO_OK)
        fail_msg("%s", e.msg);
    assert_int_equal(a.n, b.n);
    assert_true(a.n > 4000);
    assert_memory_equal(a.rod_acc, b.rod_acc, sizeof(double) * (size_t)a.n);
    assert_null(a.t);
    assert_null(a.act_acc);
    assert_null(a.force);
    assert_null(a.command);
    assert_null(a.p_rebound);
    assert_int_equal(a.stats.steps, b.stats.steps);
    sim_result_free(&a);
    sim_result_free(&b);
    vibration_free(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rod_acc_only_same_bits),
    };
    return cmocka_run_group_tests(tests, load, NULL);
}
