/* Hand-computed unit tests and MODEL.md §10 property tests of model/. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "damper.h"
#include "fatigue.h"
#include "fluid.h"
#include "orifice.h"
#include "valve_net.h"
#include "valve_stack.h"

static case_t *paper(void)
{
    static case_t c; /* test-local cache; the library has no globals */
    static int loaded;
    if (!loaded) {
        err_t e = {0};
        if (case_io_load_default(&c, &e) != SO_OK)
            fail_msg("default case: %s", e.msg);
        loaded = 1;
    }
    return &c;
}

static design_t design_of(const char *name)
{
    const case_t *c = paper();
    int k = case_find_design(c, name);
    assert_true(k >= 0);
    design_t d;
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &d, NULL), SO_OK);
    return d;
}

/* ---- orifice, MODEL.md §4 ---- */

static void orifice_hand_values(void **state)
{
    (void)state;
    /* Cd 0.7, A 1 mm^2, rho 870, nu 12 cSt, Re_cr 12:
     * D_H = sqrt(4A/pi) = 1.12838 mm, p_cr = rho/2 (Re nu/(Cd D_H))^2 = 14.457994 Pa */
    double dh = orifice_hole_diameter(1e-6);
    assert_close(dh, 1.1283791670955126e-3, 1e-12, 0);
    /* turbulent, dp = 10 bar >> p_cr: Q = Cd A sqrt(2 dp / rho) = 3.35624e-5 m^3/s */
    assert_close(orifice_flow(0.7, 12, 870, 12e-6, 1e-6, dh, 1e6), 3.3562431102222966e-05, 1e-12,
                 0);
    assert_close(orifice_flow(0.7, 12, 870, 12e-6, 1e-6, dh, 1e6), 0.7e-6 * sqrt(2e6 / 870), 1e-9,
                 0);
    /* laminar, dp = 1 Pa << p_cr: Q = Cd A sqrt(2/rho) dp / (dp^2 + p_cr^2)^(1/4) */
    assert_close(orifice_flow(0.7, 12, 870, 12e-6, 1e-6, dh, 1.0), 8.816195684523858e-09, 1e-12, 0);
    assert_true(orifice_flow(0.7, 12, 870, 12e-6, 0.0, dh, 1e5) == 0.0);
}

static void orifice_odd_and_slopes(void **state)
{
    (void)state;
    double dh = orifice_hole_diameter(2e-6);
    for (double dp = 1e-3; dp < 1e8; dp *= 7.3)
        assert_close(orifice_flow(0.7, 12, 870, 12e-6, 2e-6, dh, -dp),
                     -orifice_flow(0.7, 12, 870, 12e-6, 2e-6, dh, dp), 1e-15, 0);
    /* log-log slope: 1 near zero, 0.5 at large dp (§10 item 1) */
    double q1 = orifice_flow(0.7, 12, 870, 12e-6, 2e-6, dh, 1e-4);
    double q2 = orifice_flow(0.7, 12, 870, 12e-6, 2e-6, dh, 2e-4);
    assert_close(log(q2 / q1) / log(2.0), 1.0, 1e-6, 0);
    q1 = orifice_flow(0.7, 12, 870, 12e-6, 2e-6, dh, 1e7);
    q2 = orifice_flow(0.7, 12, 870, 12e-6, 2e-6, dh, 2e7);
    assert_close(log(q2 / q1) / log(2.0), 0.5, 1e-6, 0);
}

static void check_valve_ramp(void **state)
{
    (void)state;
    assert_true(orifice_check_opening(2e4, 4e4, -1e5) == 0.0);
    assert_true(orifice_check_opening(2e4, 4e4, 1.9e4) == 0.0);
    assert_close(orifice_check_opening(2e4, 4e4, 3e4), 0.5, 1e-12, 0);
    assert_true(orifice_check_opening(2e4, 4e4, 4e4) == 1.0);
    double prev = 0;
    for (double p = 2e4; p <= 4e4; p += 100) {
        double s = orifice_check_opening(2e4, 4e4, p);
        assert_true(s >= prev);
        prev = s;
    }
}

static void seal_leakage_hand(void **state)
{
    (void)state;
    /* pi D c^3 dp / (12 mu L), D 35.68 mm, c 15 um, L 6 mm, mu 0.01044 Pa s, dp 1 bar */
    double q = orifice_seal_leakage(35.68e-3, 15e-6, 6e-3, 870 * 12e-6, 1e5);
    assert_close(q, M_PI * 35.68e-3 * 3.375e-15 * 1e5 / (12 * 0.01044 * 6e-3), 1e-12, 0);
    assert_close(q, 5.0329e-8, 1e-4, 0);
}

/* ---- emulsion, MODEL.md §2 and §10 item 8 ---- */

static void bulk_modulus_check_values(void **state)
{
    (void)state;
    const fluid_params_t *f = &paper()->fluid;
    assert_close(fluid_bulk_modulus(f, 5e5), 1.59e9, 0.01, 0);
    assert_close(fluid_bulk_modulus(f, 1e5), 1.42e9, 0.01, 0);
    assert_close(fluid_bulk_modulus(f, 1e4), 1.16e8, 0.01, 0);
    assert_close(fluid_bulk_modulus(f, 1e3), 1.25e6, 0.01, 0);
}

static void bulk_modulus_increasing_to_k(void **state)
{
    (void)state;
    const fluid_params_t *f = &paper()->fluid;
    double prev = 0;
    for (double p = 10; p < 1e8; p *= 1.1) {
        double k = fluid_bulk_modulus(f, p);
        assert_true(isfinite(k) && k > prev);
        assert_true(k <= f->bulk_modulus * (1 + 1e-12));
        prev = k;
    }
    assert_close(fluid_bulk_modulus(f, 1e8), f->bulk_modulus, 1e-4, 0);
    /* K_eff is rho dp/drho of the density law itself */
    for (double p = 1e3; p < 1e7; p *= 3.7) {
        double h = p * 1e-4; /* central difference: O(h^2) error, little cancellation */
        double drho = fluid_density(f, p + h) - fluid_density(f, p - h);
        assert_close(fluid_density(f, p) * 2 * h / drho, fluid_bulk_modulus(f, p), 1e-5, 0);
    }
}

/* fluid_state (one exp) gives the bits of the three separate laws. */
static void fluid_state_matches_laws(void **state)
{
    (void)state;
    const fluid_params_t *f = &paper()->fluid;
    for (double p = 10; p < 1e8; p *= 1.37) {
        fluid_state_t st;
        fluid_state(f, p, &st);
        double ro = fluid_oil_density(f, p), rho = fluid_density(f, p),
               k = fluid_bulk_modulus(f, p);
        assert_memory_equal(&st.oil_density, &ro, sizeof ro);
        assert_memory_equal(&st.density, &rho, sizeof rho);
        assert_memory_equal(&st.bulk_modulus, &k, sizeof k);
    }
}

/* ---- Roark plate, MODEL.md §5 and §10 item 2 ---- */

static void roark_coefficients(void **state)
{
    (void)state;
    double ky, km;
    assert_int_equal(valve_stack_roark(13e-3, 6e-3, 8e-3, 0.3, &ky, &km, NULL), SO_OK);
    assert_close(fabs(ky), 0.011267, 0, 1e-6);
    assert_close(fabs(km), 0.19434, 0, 1e-5);
    err_t e = {0};
    assert_int_equal(valve_stack_roark(6e-3, 13e-3, 8e-3, 0.3, &ky, &km, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "clamp radius"));
}

static valve_stack_t stack(int n, double h)
{
    const case_t *c = paper();
    valve_stack_t s;
    assert_int_equal(valve_stack_init_uniform(&s, &c->valve[DIR_REBOUND], &c->disc, n, h, NULL),
                     SO_OK);
    return s;
}

static void plate_scaling(void **state)
{
    (void)state;
    double q = 20e5;
    valve_stack_t s4 = stack(4, 0.2e-3), s8 = stack(8, 0.2e-3), t = stack(4, 0.4e-3);
    /* doubling n halves deflection and stress */
    assert_close(valve_stack_deflection(&s8, q), 0.5 * valve_stack_deflection(&s4, q), 1e-12, 0);
    assert_close(valve_stack_max_stress(&s8, q), 0.5 * valve_stack_max_stress(&s4, q), 1e-12, 0);
    /* deflection ~ h^-3, stress ~ h^-2 at fixed n */
    assert_close(valve_stack_deflection(&t, q), valve_stack_deflection(&s4, q) / 8, 1e-12, 0);
    assert_close(valve_stack_max_stress(&t, q), valve_stack_max_stress(&s4, q) / 4, 1e-12, 0);
    /* linear in q; lift = deflection - preload */
    assert_close(valve_stack_deflection(&s4, 2 * q), 2 * valve_stack_deflection(&s4, q), 1e-12, 0);
    assert_close(valve_stack_lift(&s4, q), valve_stack_deflection(&s4, q) - s4.preload, 1e-12, 0);
    assert_true(valve_stack_lift(&s4, 0.5 * valve_stack_opening_pressure(&s4)) == 0.0);
}

static void plate_mixed_stack(void **state)
{
    (void)state;
    const case_t *c = paper();
    double h[] = {0.15e-3, 0.25e-3, 0.1e-3, 0.2e-3};
    valve_stack_t s;
    assert_int_equal(valve_stack_init(&s, &c->valve[DIR_REBOUND], &c->disc, 4, h, NULL), SO_OK);
    assert_int_equal(valve_stack_critical_disc(&s), 1);
    double q = 15e5, smax = valve_stack_max_stress(&s, q);
    for (int i = 0; i < 4; i++)
        if (i != 1)
            assert_true(valve_stack_disc_stress(&s, i, q) < smax);
    /* moment shares h^3/sum h^3 add up to the whole root moment */
    double msum = 0;
    for (int i = 0; i < 4; i++)
        msum += valve_stack_disc_stress(&s, i, q) * h[i] * h[i] / 6.0;
    assert_close(msum, c->disc.stress_factor * fabs(s.k_m) * q * s.a * s.a, 1e-12, 0);
}

/* §10 item 3: no bleed, no port restriction, no preload: sigma ~ n^(-1/3), not h. */
static void stress_at_fixed_flow(void **state)
{
    (void)state;
    case_t c = *paper();
    for (int k = 0; k < DIR_COUNT; k++) {
        c.valve[k].bleed_area = 0;
        c.valve[k].preload = 0;
        c.valve[k].port_area = 1e-2; /* huge: no port drop */
    }
    c.restriction.check_open_pressure = 0;
    c.restriction.check_full_pressure = 1; /* 1 Pa ramp: no check-valve drop */
    c.restriction.seal_clearance = 0;
    c.restriction.critical_reynolds = 1; /* turbulent everywhere that matters */
    double q = 2e-4;                     /* m^3/s */
    double sig[3][2];
    const int ns[3] = {2, 4, 8};
    const double hs[2] = {0.15e-3, 0.3e-3};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 2; j++) {
            design_t d = {{hs[j], hs[j]}, {ns[i], ns[i]}, 0.1, 0.8};
            valve_net_t *n = NULL;
            assert_int_equal(valve_net_create(&c, &d, &n, NULL), SO_OK);
            valve_net_state_t st;
            assert_int_equal(valve_net_dp_for_flow(n, q, &st, NULL), SO_OK);
            sig[i][j] = st.stress;
            valve_net_free(n);
        }
    for (int j = 0; j < 2; j++) {
        assert_close(sig[1][j] / sig[0][j], pow(2.0, -1.0 / 3.0), 0.01, 0);
        assert_close(sig[2][j] / sig[1][j], pow(2.0, -1.0 / 3.0), 0.01, 0);
    }
    for (int i = 0; i < 3; i++)
        assert_close(sig[i][1], sig[i][0], 0.01, 0);
}

/* ---- valve network and look-up table ---- */

static void junction_balance(void **state)
{
    (void)state;
    const case_t *c = paper();
    design_t d = design_of("19");
    valve_net_t *n = NULL;
    assert_int_equal(valve_net_create(c, &d, &n, NULL), SO_OK);
    for (double dp = 1e3; dp < 2e7; dp *= 1.7) {
        valve_net_state_t st;
        double q = valve_net_flow(n, dp, &st);
        /* flow through the port equals bleed + stack; drops add up */
        assert_close(st.valve_flow, st.bleed_flow + st.disc_flow, 1e-8, 1e-15);
        assert_close(st.dp_port + st.dp_junction, dp, 1e-12, 1e-9);
        assert_close(q, st.valve_flow + st.leak_flow, 1e-14, 0);
        /* inverse gives dp back */
        valve_net_state_t inv;
        assert_int_equal(valve_net_dp_for_flow(n, q, &inv, NULL), SO_OK);
        assert_close(inv.dp, dp, 1e-7, 1e-6);
        double qc = valve_net_flow(n, -dp, NULL);
        assert_true(qc < 0);
    }
    valve_net_free(n);
}

static void lut_matches_direct(void **state)
{
    (void)state;
    const case_t *c = paper();
    const char *names[] = {"19", "3", "14"};
    for (int k = 0; k < 3; k++) {
        design_t d = design_of(names[k]);
        valve_net_t *n = NULL;
        valve_lut_t *l = NULL;
        assert_int_equal(valve_net_create(c, &d, &n, NULL), SO_OK);
        assert_int_equal(valve_lut_create(n, c->solver.lut_points, 200e5, &l, NULL), SO_OK);
        double prev = -INFINITY;
        for (double dp = -150e5; dp <= 150e5; dp += 0.37e5) {
            double dq, q = valve_lut_flow(l, dp, &dq);
            double qd = valve_net_flow(n, dp, NULL);
            /* 0.5 % of the flow, or 0.1 % of the flow at 10 bar */
            double scale = fabs(valve_net_flow(n, dp >= 0 ? 10e5 : -10e5, NULL));
            assert_close(q, qd, 5e-3, 1e-3 * scale);
            assert_true(q >= prev); /* monotone */
            assert_true(dq >= 0);
            prev = q;
        }
        /* beyond the table, the sqrt extension continues smoothly */
        double q1 = valve_lut_flow(l, 200e5, NULL),
               q2 = valve_lut_flow(l, 200e5 * (1 + 1e-9), NULL);
        assert_close(q2, q1, 1e-8, 0);
        valve_lut_free(l);
        valve_net_free(n);
    }
}

/* ---- quasi-static characteristic, §10 item 4 ---- */

static void quasi_static_strictly_increasing(void **state)
{
    (void)state;
    const case_t *c = paper();
    const char *names[] = {"19", "3", "14"};
    for (int k = 0; k < 3; k++) {
        design_t d = design_of(names[k]);
        damper_t *dm = NULL;
        assert_int_equal(damper_create(c, &d, &dm, NULL), SO_OK);
        double prev = -INFINITY;
        for (double v = -3.0; v <= 3.0 + 1e-9; v += 0.01) {
            damper_point_t p;
            assert_int_equal(damper_quasi_static(dm, v, &p, NULL), SO_OK);
            assert_true(p.force > prev);
            prev = p.force;
        }
        damper_point_t z;
        assert_int_equal(damper_quasi_static(dm, 0.0, &z, NULL), SO_OK);
        assert_close(z.force, 0.0, 0, 1e-6); /* compensated: no force at rest */
        damper_free(dm);
    }
}

/* MODEL.md D2: at 30 bar the rebound chamber of #19 stays at about +2.6 bar
 * absolute at 2.5 m/s compression (at 5 bar it would cavitate). */
static void gas_pressure_prevents_cavitation(void **state)
{
    (void)state;
    case_t c = *paper();
    design_t d = design_of("19");
    damper_t *dm = NULL;
    assert_int_equal(damper_create(&c, &d, &dm, NULL), SO_OK);
    damper_point_t p;
    assert_int_equal(damper_quasi_static(dm, -2.5, &p, NULL), SO_OK);
    assert_close(p.p_rebound, 2.6e5, 0.05, 0);
    damper_free(dm);
    c.damper.gas_pressure = 5e5;
    assert_int_equal(damper_create(&c, &d, &dm, NULL), SO_OK);
    assert_int_equal(damper_quasi_static(dm, -2.5, &p, NULL), SO_OK);
    /* issue 21: the rebound chamber stops at the floor p_cav, the cavity takes the rest */
    assert_true(p.cavitating);
    assert_true(p.p_rebound == c.fluid.cavitation_pressure);
    assert_true(p.dp_demand < -p.p_compression); /* without the floor p_r would be < 0 */
    damper_free(dm);
}

/* ---- static gas force, §10 item 7 (quasi-static part) ---- */

static void static_gas_force(void **state)
{
    (void)state;
    const damper_params_t *p = &paper()->damper;
    /* at x = 0: -(30 bar - 1.01325 bar) A_rod = -275.5 N */
    assert_close(damper_static_gas_force(p, 0.0), -(30e5 - 101325.0) * 9.5033e-5, 1e-12, 0);
    assert_close(damper_static_gas_force(p, 0.0), -275.5, 1e-3, 0);
    double pv0 = 0;
    for (double x = -0.08; x <= 0.08; x += 0.01) {
        double vg, pg = fluid_gas_pressure_at_stroke(p, x, &vg);
        double pv = pg * pow(vg, p->polytropic_index);
        if (pv0 == 0)
            pv0 = pv;
        assert_close(pv, pv0, 1e-12, 0);
        assert_close(damper_static_gas_force(p, x), -(pg - p->atmospheric_pressure) * p->rod_area,
                     1e-12, 0);
    }
    /* compression (x < 0) raises the gas pressure and the push-out force */
    assert_true(damper_static_gas_force(p, -0.05) < damper_static_gas_force(p, 0.05));
    /* a quasi-static point without compensation carries the gas force */
    case_t c = *paper();
    c.damper.gas_force_compensation = false;
    design_t d = design_of("19");
    damper_t *dm = NULL;
    assert_int_equal(damper_create(&c, &d, &dm, NULL), SO_OK);
    damper_point_t z;
    assert_int_equal(damper_quasi_static(dm, 0.0, &z, NULL), SO_OK);
    assert_close(z.force, damper_static_gas_force(p, 0.0), 1e-9, 1e-9);
    damper_free(dm);
}

/* ---- s-N curve, §6 and §10 item 10 ---- */

static void sn_curve(void **state)
{
    (void)state;
    const sn_curve_t *sn = &paper()->sn;
    assert_true(isinf(fatigue_life(sn, 950e6)));
    assert_true(isinf(fatigue_life(sn, 938e6)));
    assert_true(isinf(fatigue_life(sn, 878e6)));
    /* 1007 MPa: 1e7 (950/1007)^15 = 4.17e6 cycles (MODEL.md §6: 4.2e6) */
    assert_close(fatigue_life(sn, 1007e6), 1e7 * pow(950.0 / 1007.0, 15), 1e-12, 0);
    assert_close(fatigue_life(sn, 1007e6), 4.17e6, 0.01, 0);
    double prev = INFINITY;
    for (double s = 900e6; s < 2000e6; s += 7e6) {
        double n = fatigue_life(sn, s);
        assert_true(n <= prev);
        prev = n;
    }
    /* measured table: log-log interpolation */
    sn_curve_t t = *sn;
    t.n_points = 3;
    t.point_stress[0] = 900e6;
    t.point_cycles[0] = 1e8;
    t.point_stress[1] = 1000e6;
    t.point_cycles[1] = 1e6;
    t.point_stress[2] = 1200e6;
    t.point_cycles[2] = 1e4;
    assert_true(isinf(fatigue_life(&t, 900e6)));
    assert_close(fatigue_life(&t, 1000e6), 1e6, 1e-12, 0);
    assert_close(fatigue_life(&t, sqrt(900e6 * 1000e6)), 1e7, 1e-9, 0);
    assert_true(fatigue_life(&t, 1300e6) < 1e4);
    /* a table whose first point lies before N_D: its first segment goes on
     * below it, down to sigma_D (950 MPa), not infinite at once */
    t.n_points = 2;
    t.point_stress[0] = 1010e6;
    t.point_cycles[0] = 1e6;
    t.point_stress[1] = 1200e6;
    t.point_cycles[1] = 1e5;
    double k = log(1e5 / 1e6) / log(1200.0 / 1010.0); /* the segment's log-log slope */
    assert_close(fatigue_life(&t, 1007e6), 1e6 * pow(1007.0 / 1010.0, k), 1e-9, 0);
    assert_true(fatigue_life(&t, 1007e6) > 1e6 &&
                fatigue_life(&t, 951e6) > fatigue_life(&t, 1007e6));
    assert_true(isinf(fatigue_life(&t, 950e6)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(orifice_hand_values),
        cmocka_unit_test(orifice_odd_and_slopes),
        cmocka_unit_test(check_valve_ramp),
        cmocka_unit_test(seal_leakage_hand),
        cmocka_unit_test(bulk_modulus_check_values),
        cmocka_unit_test(bulk_modulus_increasing_to_k),
        cmocka_unit_test(fluid_state_matches_laws),
        cmocka_unit_test(roark_coefficients),
        cmocka_unit_test(plate_scaling),
        cmocka_unit_test(plate_mixed_stack),
        cmocka_unit_test(stress_at_fixed_flow),
        cmocka_unit_test(junction_balance),
        cmocka_unit_test(lut_matches_direct),
        cmocka_unit_test(quasi_static_strictly_increasing),
        cmocka_unit_test(gas_pressure_prevents_cavitation),
        cmocka_unit_test(static_gas_force),
        cmocka_unit_test(sn_curve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
