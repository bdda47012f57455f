/* Valve dynamics (issue 21 item 5, model.md §4.1): the stacks and check
 * valves as second-order elements.  Oracles that are not the model itself:
 * the quasi-static network as the zero-frequency limit of the dyno, the
 * exact fundamental frequency of a clamped-free annular Kirchhoff plate
 * (Bessel functions, Vogel & Skinner 1965 / Leissa 1969) for the stack's
 * Rayleigh estimate, the check valve's frequency by hand; the seat holds;
 * with the key off the rig's bits are those of the static valves. */
#include "test_util.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_bessel.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "damper.h"
#include "fluid.h"
#include "simulate.h"
#include "valve_dyn.h"
#include "vibration.h"

static case_t base; /* the paper case with the valves' dynamics on */

static int load(void **state)
{
    (void)state;
    if (case_io_load_default(&base, NULL) != SO_OK)
        return -1;
    base.valve_dynamics.enabled = true;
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

/* ---------------------------------------------- zero-frequency limit */

/* One 0.1 Hz cycle x = A sin(wt) at peak speed v: the forces at the x = 0
 * crossings (compression at T/2, rebound at T), gas-compensated. */
static void slow_dyno(const case_t *c, const design_t *d, double v, double f[DIR_COUNT])
{
    sim_options_t o;
    simulate_default_options(c, SIM_DYNO, &o);
    o.dyno_frequency = 0.1;
    o.dyno_amplitude = v / (2 * M_PI * o.dyno_frequency);
    o.out_rate = 400.0 * o.dyno_frequency;
    o.t_record = 0.0;
    o.t_end = 1.0 / o.dyno_frequency;
    sim_result_t r;
    err_t e = {0};
    if (simulate_run(c, d, &o, &r, &e))
        fail_msg("dyno at %g m/s: %s", v, e.msg);
    assert_int_equal(r.n, 401);
    f[DIR_COMPRESSION] = r.force[200] - r.static_force;
    f[DIR_REBOUND] = r.force[400] - r.static_force;
    sim_result_free(&r);
}

/* The dyno at 0.1 Hz is the quasi-static curve within 0.2 % in both
 * directions, at speeds from the check valve's ramp to the stacks' opening
 * and beyond (0.1 Hz allows 0.08 m/s in the damper's travel). */
static void slow_dyno_is_quasi_static(void **state)
{
    (void)state;
    const double speeds[] = {0.01, 0.03, 0.075};
    const char *designs[] = {"19", "14"};
    for (int j = 0; j < 2; j++) {
        design_t d = named(&base, designs[j]);
        damper_t *dm;
        assert_int_equal(damper_create(&base, &d, &dm, NULL), SO_OK);
        for (int i = 0; i < 3; i++) {
            double f[DIR_COUNT];
            slow_dyno(&base, &d, speeds[i], f);
            for (int k = 0; k < DIR_COUNT; k++) {
                damper_point_t p;
                double v = k == DIR_REBOUND ? speeds[i] : -speeds[i];
                assert_int_equal(damper_quasi_static(dm, v, &p, NULL), SO_OK);
                print_message("#%s %+.3f m/s: dyno %.4f N, quasi-static %.4f N (%+.3f %%)\n",
                              designs[j], v, f[k], p.force, 100 * (f[k] / p.force - 1));
                assert_close(f[k], p.force, 2e-3, 0);
            }
        }
        damper_free(dm);
    }
}

/* ------------------------------------------------- natural frequencies */

/* The frequency determinant of an annular Kirchhoff plate clamped at b,
 * free at a, axisymmetric (n = 0): w = A J0(kr) + B Y0(kr) + C I0(kr) +
 * D K0(kr) with w(b) = w'(b) = 0, M_r(a) = w'' + nu w'/r = 0 and
 * V(a) = d/dr (laplacian w) = 0 (Vogel & Skinner, J. Appl. Mech. 32, 1965;
 * Leissa, Vibration of Plates, NASA SP-160, 1969, §2.3), at k = lambda. */
typedef struct {
    double a, b, nu;
} annulus_t;

static double plate_determinant(double k, void *arg)
{
    const annulus_t *p = arg;
    double kb = k * p->b, ka = k * p->a, g = (1 - p->nu) / ka;
    double m[16] = {
        gsl_sf_bessel_J0(kb), gsl_sf_bessel_Y0(kb), gsl_sf_bessel_I0(kb), gsl_sf_bessel_K0(kb),
        -gsl_sf_bessel_J1(kb), -gsl_sf_bessel_Y1(kb), gsl_sf_bessel_I1(kb), -gsl_sf_bessel_K1(kb),
        /* M_r / k^2: -J0 + (1 - nu) J1/(ka), likewise; I0 - (1 - nu) I1/(ka); K0 + ... */
        -gsl_sf_bessel_J0(ka) + g * gsl_sf_bessel_J1(ka),
        -gsl_sf_bessel_Y0(ka) + g * gsl_sf_bessel_Y1(ka),
        gsl_sf_bessel_I0(ka) - g * gsl_sf_bessel_I1(ka),
        gsl_sf_bessel_K0(ka) + g * gsl_sf_bessel_K1(ka),
        /* V / k^3 */
        gsl_sf_bessel_J1(ka), gsl_sf_bessel_Y1(ka), gsl_sf_bessel_I1(ka), -gsl_sf_bessel_K1(ka)};
    gsl_matrix_view mv = gsl_matrix_view_array(m, 4, 4);
    gsl_permutation *perm = gsl_permutation_alloc(4);
    int sign;
    gsl_linalg_LU_decomp(&mv.matrix, perm, &sign);
    double det = gsl_linalg_LU_det(&mv.matrix, sign);
    gsl_permutation_free(perm);
    return det;
}

/* The lowest root k of the determinant, by a scan and Brent. */
static double plate_fundamental_k(const annulus_t *p)
{
    gsl_function f = {plate_determinant, (void *)p};
    double step = 0.01 / p->a, lo = step, flo = plate_determinant(lo, (void *)p);
    for (double hi = 2 * step; hi < 20 / p->a; hi += step) {
        double fhi = plate_determinant(hi, (void *)p);
        if (flo * fhi < 0) {
            gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
            gsl_root_fsolver_set(s, &f, lo, hi);
            double r = lo;
            for (int it = 0; it < 100; it++) {
                gsl_root_fsolver_iterate(s);
                r = gsl_root_fsolver_root(s);
                if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                           0, 1e-12) == GSL_SUCCESS)
                    break;
            }
            gsl_root_fsolver_free(s);
            return r;
        }
        lo = hi;
        flo = fhi;
    }
    fail_msg("no root of the plate's frequency determinant");
    return NAN;
}

/* Each stack of #19 and #14 in vacuo: the model's sqrt(k/m) (Rayleigh with
 * the static shape: an upper bound) within 2 % above the plate's exact
 * fundamental omega = k^2 sqrt(D / (rho h)), D = E sum h^3 / (12 (1 - nu^2)),
 * rho h = rho_s sum h (discs of one diameter bend together, model.md §5.1);
 * in oil the mass grows by Lamb's 1 + 2 * 0.6689 (rho_f / rho_s)(a / sum h). */
static void stack_frequency_is_the_plates(void **state)
{
    (void)state;
    case_t c = base;
    fluid_params_t fl;
    fluid_at_temperature(&c.fluid, c.fluid.temperature, &fl);
    const char *designs[] = {"19", "14"};
    for (int j = 0; j < 2; j++) {
        design_t d = named(&c, designs[j]);
        valve_net_t *n;
        valve_dyn_t *v;
        assert_int_equal(valve_net_create(&c, &d, &n, NULL), SO_OK);
        assert_int_equal(valve_dyn_create(&c, n, &v, NULL), SO_OK);
        for (int k = 0; k < DIR_COUNT; k++) {
            const valve_geometry_t *g = &c.valve[k];
            double h = d.thickness[k], nd = d.discs[k], nu = c.disc.poisson_ratio;
            double rho = c.valve_dynamics.disc_density;
            double D = c.disc.youngs_modulus * nd * h * h * h / (12 * (1 - nu * nu));
            annulus_t p = {g->outer_radius, g->clamp_radius, nu};
            double kk = plate_fundamental_k(&p);
            double exact = kk * kk * sqrt(D / (rho * nd * h));
            const valve_element_t *el = valve_dyn_element(v, (direction_t)k, VALVE_DYN_STACK);
            double dry = sqrt(el->stiffness / el->dry_mass);
            print_message("#%s %s: %d x %.2f mm, lambda^2 a^2 %.4f, exact %.1f Hz, model %.1f Hz "
                          "(%+.2f %%), in oil %.1f Hz\n",
                          designs[j], direction_name((direction_t)k), (int)nd, h * 1e3,
                          kk * kk * p.a * p.a, exact / (2 * M_PI), dry / (2 * M_PI),
                          100 * (dry / exact - 1), sqrt(el->stiffness / el->mass) / (2 * M_PI));
            print_message("  modal mass %.3f g of %.3f g (%.3f), in oil %.3f g; area %.1f mm^2; "
                          "k %.4g N/m\n",
                          el->dry_mass * 1e3, el->disc_mass * 1e3, el->dry_mass / el->disc_mass,
                          el->mass * 1e3, el->area * 1e6, el->stiffness);
            assert_true(dry >= exact * (1 - 1e-9) && dry <= 1.02 * exact);
            double beta = 2 * 0.6689 * (fl.density / rho) * (g->outer_radius / (nd * h));
            assert_close(el->mass, el->dry_mass * (1 + beta), 1e-12, 0);
            /* the whole moving annulus b..a of the discs */
            double whole = rho * nd * h * M_PI * (p.a * p.a - p.b * p.b);
            assert_close(el->disc_mass, whole, 1e-12, 0);
            assert_true(el->dry_mass > 0.1 * whole && el->dry_mass < 0.5 * whole);
        }
        valve_dyn_free(v);
        valve_net_free(n);
    }
}

/* The check valve by hand: k = A_p (p_full - p_open) / lift, m = rho_s
 * pi (R^2 - r^2) t + (8/3) rho_f R^3 (Lamb's disc). */
static void check_valve_frequency_by_hand(void **state)
{
    (void)state;
    case_t c = base;
    const valve_dynamics_params_t *p = &c.valve_dynamics;
    fluid_params_t fl;
    fluid_at_temperature(&c.fluid, c.fluid.temperature, &fl);
    design_t d = named(&c, "19");
    valve_net_t *n;
    valve_dyn_t *v;
    assert_int_equal(valve_net_create(&c, &d, &n, NULL), SO_OK);
    assert_int_equal(valve_dyn_create(&c, n, &v, NULL), SO_OK);
    for (int k = 0; k < DIR_COUNT; k++) {
        double ro = p->check_outer_diameter / 2, ri = p->check_inner_diameter / 2;
        double kk = c.valve[k].port_area *
                    (c.restriction.check_full_pressure - c.restriction.check_open_pressure) /
                    p->check_lift;
        double m = p->disc_density * M_PI * (ro * ro - ri * ri) * p->check_thickness +
                   8.0 / 3.0 * fl.density * ro * ro * ro;
        const valve_element_t *el = valve_dyn_element(v, (direction_t)k, VALVE_DYN_CHECK);
        print_message("%s check valve: %.1f Hz, k %.4g N/m, m %.3f g, c %.4g N s/m\n",
                      direction_name((direction_t)k), sqrt(kk / m) / (2 * M_PI), kk, m * 1e3,
                      el->damping);
        assert_close(sqrt(el->stiffness / el->mass), sqrt(kk / m), 1e-12, 0);
        assert_close(el->damping, 2 * p->check_damping_ratio * sqrt(kk * m), 1e-12, 0);
    }
    valve_dyn_free(v);
    valve_net_free(n);
}

/* ------------------------------------------------------------ the seat */

/* Through velocity reversals at 1.05 m/s every element lifts and returns to
 * its seat, and the seat gives no more than its penalty's promise: at most
 * VALVE_DYN_SEAT_GIVE per VALVE_DYN_SEAT_PRESSURE of the largest chamber drop
 * and the element's own holding pressure (twice that for the impact); the
 * check valves stay at their stop. */
static void lifts_stay_at_the_seat(void **state)
{
    (void)state;
    const char *designs[] = {"19", "14"};
    for (int j = 0; j < 2; j++) {
        design_t d = named(&base, designs[j]);
        sim_options_t o;
        simulate_default_options(&base, SIM_DYNO, &o);
        o.dyno_frequency = 1.05 / (2 * M_PI * o.dyno_amplitude);
        o.out_rate = 4000.0 * o.dyno_frequency;
        o.t_record = 0.0;
        o.t_end = 2.0 / o.dyno_frequency;
        o.valve_lifts = true;
        sim_result_t r;
        err_t e = {0};
        if (simulate_run(&base, &d, &o, &r, &e))
            fail_msg("dyno: %s", e.msg);
        double dpmax = 0;
        for (int i = 0; i < r.n; i++)
            dpmax = fmax(dpmax, fabs(r.p_rebound[i] - r.p_compression[i]));
        for (int k = 0; k < SIM_VALVE_ELEMENTS; k++) {
            double lo = INFINITY, hi = -INFINITY;
            for (int i = 0; i < r.n; i++) {
                lo = fmin(lo, r.valve_lift[k][i]);
                hi = fmax(hi, r.valve_lift[k][i]);
            }
            double give = 2 * VALVE_DYN_SEAT_GIVE * (dpmax + 20 * BAR) / VALVE_DYN_SEAT_PRESSURE;
            print_message("#%s element %d: lift %.4g .. %.4g mm (seat may give %.3g um)\n",
                          designs[j], k, lo / MM, hi / MM, give / UM);
            assert_true(lo <= 0.0 && hi > 0.0); /* it opened and it closed */
            assert_true(lo >= -give);
            if (k % 2 == VALVE_DYN_CHECK)
                assert_true(hi <= base.valve_dynamics.check_lift + give);
        }
        sim_result_free(&r);
    }
}

/* ------------------------------------------------------- the key off */

/* enabled = false is the static valves: the rig's bits do not depend on the
 * group's other values (nor on its presence: every key 0). */
static void off_is_the_static_model(void **state)
{
    (void)state;
    case_t *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    *a = base;
    a->valve_dynamics.enabled = false;
    a->excitation.record = 0.5;
    *b = *a;
    memset(&b->valve_dynamics, 0, sizeof b->valve_dynamics);
    vibration_t *v = NULL;
    assert_int_equal(vibration_create(a, false, &v, NULL), SO_OK);
    design_t d = named(a, "19");
    sim_result_t ra, rb;
    sim_options_t o;
    simulate_default_options(a, SIM_RIG, &o);
    o.excitation = vibration_excitation(v);
    o.valve_lifts = true; /* nothing to store without the dynamics */
    assert_int_equal(simulate_run(a, &d, &o, &ra, NULL), SO_OK);
    assert_int_equal(simulate_run(b, &d, &o, &rb, NULL), SO_OK);
    assert_null(ra.valve_lift[0]);
    assert_int_equal(ra.n, rb.n);
    assert_memory_equal(ra.rod_acc, rb.rod_acc, sizeof(double) * (size_t)ra.n);
    assert_int_equal(ra.stats.steps, rb.stats.steps);
    sim_result_free(&ra);
    sim_result_free(&rb);
    vibration_free(v);
    free(a);
    free(b);
}

/* ----------------------------------------------------------- refusals */

static const char *const KEYS[] = {"enabled",
                                   "disc_density_kg_per_m3",
                                   "added_mass_scale",
                                   "stack_damping_ratio",
                                   "check_damping_ratio",
                                   "seat_restitution",
                                   "check_outer_diameter_mm",
                                   "check_inner_diameter_mm",
                                   "check_thickness_mm",
                                   "check_lift_mm"};

/* Every key out of its range (enabled: not a bool) is refused at its line,
 * naming it; enabled with a value the dynamics need at 0 is refused by the
 * model, naming the key. */
static void keys_refused_with_their_line(void **state)
{
    (void)state;
    const char *text = case_io_default_text();
    const char *group = strstr(text, "\nvalve_dynamics = {");
    assert_non_null(group);
    for (size_t i = 0; i < sizeof KEYS / sizeof KEYS[0]; i++) {
        char find[96], repl[96];
        const char *at = strstr(group, KEYS[i]);
        assert_non_null(at);
        const char *semi = strchr(at, ';');
        snprintf(find, sizeof find, "%.*s", (int)(semi - at + 1), at);
        snprintf(repl, sizeof repl, "%s = %s;", KEYS[i], i ? "1e6" : "1"); /* enabled: a bool */
        size_t pre = (size_t)(at - text);
        char *bad = malloc(strlen(text) + 64);
        memcpy(bad, text, pre);
        strcpy(bad + pre, repl);
        strcat(bad, at + strlen(find));
        int line = 1;
        for (size_t k = 0; k < pre; k++)
            line += text[k] == '\n';
        case_t *c = malloc(sizeof *c);
        err_t e = {0};
        assert_int_equal(case_io_load_string(bad, "t.cfg", c, &e), SO_ERR_INPUT);
        char where[64];
        snprintf(where, sizeof where, "t.cfg:%d:", line);
        if (strncmp(e.msg, where, strlen(where)) || !strstr(e.msg, KEYS[i]))
            fail_msg("expected '%s' and %s in: %s", where, KEYS[i], e.msg);
        free(c);
        free(bad);
    }
    case_t c = base;
    c.valve_dynamics.check_lift = 0;
    design_t d = named(&c, "19");
    sim_options_t o;
    simulate_default_options(&c, SIM_DYNO, &o);
    sim_result_t r;
    err_t e = {0};
    assert_int_equal(simulate_run(&c, &d, &o, &r, &e), SO_ERR_INPUT);
    sim_result_free(&r);
    assert_non_null(strstr(e.msg, "check_lift_mm"));
    /* no analytic Jacobian of the lifts: its check refuses instead of
     * overrunning its SIM_MAX_STATES buffers */
    int n = 0;
    double u[SIM_MAX_STATES], jac[SIM_MAX_STATES * SIM_MAX_STATES],
        fd[SIM_MAX_STATES * SIM_MAX_STATES];
    assert_int_equal(simulate_jacobian_check(&base, &d, &o, 0.0, &n, u, jac, fd, &e), SO_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(slow_dyno_is_quasi_static),
        cmocka_unit_test(stack_frequency_is_the_plates),
        cmocka_unit_test(check_valve_frequency_by_hand),
        cmocka_unit_test(lifts_stay_at_the_seat),
        cmocka_unit_test(off_is_the_static_model),
        cmocka_unit_test(keys_refused_with_their_line),
    };
    return cmocka_run_group_tests(tests, load, NULL);
}
