/* shockopt fit: GSL least squares recovers a known valve geometry. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "damper.h"
#include "evaluate.h"
#include "fit.h"

static void synthetic_targets(const case_t *truth, const design_t *d, direction_t dir,
                              fit_problem_t *p)
{
    damper_t *dm = NULL;
    assert_int_equal(damper_create(truth, d, &dm, NULL), SO_OK);
    p->n = 12;
    for (int i = 0; i < p->n; i++) {
        double v = 0.05 + 0.2 * i;
        damper_point_t pt;
        assert_int_equal(damper_quasi_static(dm, dir == DIR_REBOUND ? v : -v, &pt, NULL), SO_OK);
        p->velocity[i] = v;
        p->force[i] = fabs(pt.force);
    }
    damper_free(dm);
}

static void recovers_known_geometry(void **state)
{
    (void)state;
    case_t *truth = malloc(sizeof *truth), *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(truth, NULL), SO_OK);
    design_t d;
    int l19[6] = {3, 7, 3, 4, 1, 8};
    assert_int_equal(case_design_from_levels(truth, l19, &d, NULL), SO_OK);
    for (int k = 0; k < DIR_COUNT; k++) {
        direction_t dir = (direction_t)k;
        truth->valve[dir].outer_radius = 13.0e-3;
        truth->valve[dir].preload = 0.008e-3;
        truth->valve[dir].port_area = 60e-6;
        fit_problem_t *p = calloc(1, sizeof *p);
        p->dir = dir;
        p->design = d;
        p->use[FIT_OUTER_RADIUS] = p->use[FIT_PRELOAD] = p->use[FIT_PORT_AREA] = true;
        synthetic_targets(truth, &d, dir, p);
        *c = *truth;
        c->valve[dir].outer_radius = 14.0e-3; /* start away from the truth */
        c->valve[dir].preload = 0.003e-3;
        c->valve[dir].port_area = 90e-6;
        fit_default_bounds(&c->valve[dir], p);
        fit_result_t r;
        err_t e = {0};
        if (fit_valve(c, p, &r, &e) != SO_OK)
            fail_msg("%s", e.msg);
        assert_close(c->valve[dir].outer_radius, 13.0e-3, 1e-3, 0);
        assert_close(c->valve[dir].preload, 0.008e-3, 2e-2, 0);
        assert_close(c->valve[dir].port_area, 60e-6, 1e-2, 0);
        assert_true(r.rms_pct < 1e-3);
        /* fixed values stay fixed */
        assert_close(c->valve[dir].bleed_area, truth->valve[dir].bleed_area, 0, 0);
        assert_close(c->valve[dir].clamp_radius, truth->valve[dir].clamp_radius, 0, 0);
        free(p);
    }
    free(truth);
    free(c);
}

/* A fit to the band is a fit at the band's temperature: the fitted model's
 * forces are the ones eval checks against the band (found by review: the fit
 * used the operating temperature, 0 % off there, +5.5 % in eval at 253 K). */
static void fits_at_the_targets_temperature(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    c->constraints.band_temperature = 253.0;
    fit_problem_t *p = calloc(1, sizeof *p);
    int l19[6] = {3, 7, 3, 4, 1, 8};
    assert_int_equal(case_design_from_levels(c, l19, &p->design, NULL), SO_OK);
    p->dir = DIR_REBOUND;
    p->temperature = evaluate_band_temperature(c);
    p->use[FIT_PRELOAD] = p->use[FIT_BLEED_AREA] = true;
    fit_default_bounds(&c->valve[DIR_REBOUND], p);
    p->n = c->band[DIR_REBOUND].n;
    for (int i = 0; i < p->n; i++) {
        p->velocity[i] = c->band[DIR_REBOUND].row[i].velocity;
        p->force[i] = c->band[DIR_REBOUND].row[i].fnom;
    }
    fit_result_t r;
    err_t e = {0};
    if (fit_valve(c, p, &r, &e) != SO_OK)
        fail_msg("%s", e.msg);
    eval_qs_t *q = calloc(1, sizeof *q);
    assert_int_equal(evaluate_quasi_static(c, &p->design, q, NULL), SO_OK);
    assert_true(q->band_temperature == 253.0);
    for (int i = 0; i < p->n; i++)
        assert_close(q->band_force[DIR_REBOUND][i], r.model_force[i], 1e-9, 0);
    /* the same fit at the operating temperature gives other forces there */
    case_t *c2 = malloc(sizeof *c2);
    assert_int_equal(case_io_load_default(c2, NULL), SO_OK);
    c2->constraints.band_temperature = 253.0;
    p->temperature = 0;
    assert_int_equal(fit_valve(c2, p, &r, NULL), SO_OK);
    assert_int_equal(evaluate_quasi_static(c2, &p->design, q, NULL), SO_OK);
    assert_true(fabs(q->band_force[DIR_REBOUND][0] / r.model_force[0] - 1) > 0.01);
    free(q);
    free(p);
    free(c);
    free(c2);
}

static void respects_bounds(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    fit_problem_t *p = calloc(1, sizeof *p);
    int l19[6] = {3, 7, 3, 4, 1, 8};
    assert_int_equal(case_design_from_levels(c, l19, &p->design, NULL), SO_OK);
    p->dir = DIR_REBOUND;
    p->use[FIT_PORT_AREA] = true;
    fit_default_bounds(&c->valve[DIR_REBOUND], p);
    p->lo[FIT_PORT_AREA] = 70e-6;
    p->hi[FIT_PORT_AREA] = 80e-6;
    /* targets ten times the band: would need a tiny port, which the bounds forbid */
    p->n = c->band[DIR_REBOUND].n;
    for (int i = 0; i < p->n; i++) {
        p->velocity[i] = c->band[DIR_REBOUND].row[i].velocity;
        p->force[i] = 10 * c->band[DIR_REBOUND].row[i].fnom;
    }
    fit_result_t r;
    assert_int_equal(fit_valve(c, p, &r, NULL), SO_OK);
    assert_true(c->valve[DIR_REBOUND].port_area >= 70e-6);
    assert_true(c->valve[DIR_REBOUND].port_area <= 80e-6);
    assert_true(r.rms_pct > 50);
    /* no free parameter is an input error */
    memset(p->use, 0, sizeof p->use);
    err_t e = {0};
    assert_int_equal(fit_valve(c, p, &r, &e), SO_ERR_INPUT);
    free(p);
    free(c);
}

static void stress_factor_scaling(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    design_t d;
    int l19[6] = {3, 7, 3, 4, 1, 8};
    assert_int_equal(case_design_from_levels(c, l19, &d, NULL), SO_OK);
    double cs;
    assert_int_equal(fit_stress_factor(c, &d, DIR_REBOUND, 2.5, 900e6, &cs, NULL), SO_OK);
    c->valve[DIR_REBOUND].stress_factor = cs;
    damper_t *dm = NULL;
    assert_int_equal(damper_create(c, &d, &dm, NULL), SO_OK);
    damper_point_t pt;
    assert_int_equal(damper_quasi_static(dm, 2.5, &pt, NULL), SO_OK);
    assert_close(pt.net.stress, 900e6, 1e-9, 0);
    damper_free(dm);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(recovers_known_geometry),
        cmocka_unit_test(fits_at_the_targets_temperature),
        cmocka_unit_test(respects_bounds),
        cmocka_unit_test(stress_factor_scaling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
