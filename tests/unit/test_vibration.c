/* Vibration engine: MODEL.md §10 items 5-10, dyno vs quasi-static, determinism,
 * physical response, solver failure.
 * Over 600 lines: one suite for the rig model and its reference runs, which
 * are costly to set up and shared by the cases (one fixture).
 */
#include "test_util.h"

#include <gsl/gsl_spline.h>
#include <pthread.h>
#include <string.h>
#include <unistd.h>

#include "case_io.h"
#include "damper.h"
#include "dyno_loop.h"
#include "excitation.h"
#include "fluid.h"
#include "rig.h"
#include "simulate.h"
#include "spectrum.h"
#include "vibration.h"

static case_t base;

static int load(void **state)
{
    (void)state;
    return case_io_load_default(&base, NULL) == SO_OK ? 0 : -1;
}

static design_t named(const char *name)
{
    int k = case_find_design(&base, name);
    assert_true(k >= 0);
    design_t d;
    assert_int_equal(case_design_from_levels(&base, base.design[k].level, &d, NULL), SO_OK);
    return d;
}

/* a quicker case for rig runs in the suite: 2 s record */
static case_t *short_case(void)
{
    case_t *c = malloc(sizeof *c);
    *c = base;
    c->excitation.record = 2.0;
    return c;
}

static sim_result_t dyno(const case_t *c, const design_t *d, double amp, double freq, int cycles,
                         double rate_per_cycle)
{
    sim_options_t o;
    simulate_default_options(c, SIM_DYNO, &o);
    o.dyno_amplitude = amp;
    o.dyno_frequency = freq;
    o.t_end = cycles / freq;
    o.t_record = 0.0;
    o.out_rate = rate_per_cycle * freq;
    o.energy = true; /* energy_balance reads W and D */
    sim_result_t r;
    err_t e = {0};
    if (simulate_run(c, d, &o, &r, &e) != SO_OK)
        fail_msg("dyno: %s", e.msg);
    return r;
}

/* §10 item 5: oil mass conserved over a cycle. */
static void mass_conserved(void **state)
{
    (void)state;
    case_t c = base;
    c.solver.rtol = 1e-9;
    c.solver.atol_pressure = 1e-3;
    design_t d = named("19");
    sim_result_t r = dyno(&c, &d, 0.03, 8.0, 1, 400); /* 1.5 m/s peak */
    double m0 = r.oil_mass[0], worst = 0;
    for (int i = 0; i < r.n; i++)
        worst = fmax(worst, fabs(r.oil_mass[i] - m0) / m0);
    if (worst >= 1e-8)
        fail_msg("relative oil-mass error %.3g >= 1e-8", worst);
    /* the pressures did move: this was not a trivial run */
    double pmax = 0;
    for (int i = 0; i < r.n; i++)
        pmax = fmax(pmax, r.p_rebound[i]);
    assert_true(pmax > 40e5);
    sim_result_free(&r);
}

/* §10 item 6: dissipated energy per cycle positive, equal to flow + friction losses. */
static void energy_balance(void **state)
{
    (void)state;
    case_t c = base;
    c.solver.rtol = 1e-8;
    c.solver.atol_pressure = 1e-2;
    design_t d = named("19");
    sim_result_t r = dyno(&c, &d, 0.025, 4.0, 3, 400);
    int a = 800, b = r.n - 1; /* the third cycle */
    double work = r.work[b] - r.work[a], diss = r.dissipation[b] - r.dissipation[a];
    /* the loop integral of F dx by the trapezoid rule agrees with the work integral */
    double loop = 0;
    for (int i = a; i < b; i++)
        loop += 0.5 * (r.force[i] + r.force[i + 1]) * (r.extension[i + 1] - r.extension[i]);
    assert_true(work > 0);
    assert_close(loop, work, 1e-3, 0);
    assert_close(work, diss, 1e-3, 0);
    sim_result_free(&r);
}

/* §10 item 7: static force along a slow stroke; p V^n constant. */
static void static_force_slow_stroke(void **state)
{
    (void)state;
    design_t d = named("19");
    case_t c = base;
    c.solver.rtol = 1e-7; /* 200 s of slow stroke: keep the drift of the pressures small */
    c.solver.atol_pressure = 1.0;
    sim_result_t r = dyno(&c, &d, 0.06, 0.005, 1, 200); /* 1.9 mm/s peak */
    const damper_params_t *p = &base.damper;
    double a_reb = p->piston_area - p->rod_area;
    for (int i = 0; i < r.n; i++) {
        double x = r.extension[i];
        double fric = damper_friction(p, r.velocity[i]);
        double gas_part = r.force[i] - fric - (r.p_rebound[i] - r.p_compression[i]) * a_reb;
        /* what remains is the gas force of the compression-chamber pressure */
        assert_close(gas_part, -(r.p_compression[i] - p->atmospheric_pressure) * p->rod_area, 1e-9,
                     1e-6);
        /* and that pressure follows the gas law along the stroke: p V_g^n with V_g from
         * the rod volume (rigid-oil estimate; the oil's own compression, V_oil dp/K,
         * accounts for the last few tenths of a per cent) */
        assert_close(r.p_compression[i], fluid_gas_pressure_at_stroke(p, x, NULL), 5e-3, 0);
        assert_close(gas_part, damper_static_gas_force(p, x), 6e-3, 0);
    }
    /* at rest the force is the static gas force, -275.5 N */
    assert_close(r.force[0] - damper_friction(p, r.velocity[0]) -
                     (r.p_rebound[0] - r.p_compression[0]) * a_reb,
                 -275.5, 1e-3, 0);
    sim_result_free(&r);
}

/* §10 item 8: pressures positive, no NaN under a violent rebound pulse. */
static void violent_pulse(void **state)
{
    (void)state;
    design_t d = named("19");
    sim_options_t o;
    simulate_default_options(&base, SIM_DYNO, &o);
    o.dyno_amplitude = 1e-4;
    o.dyno_frequency = 1.0;
    o.pulse_velocity = 8.0; /* 8 m/s for 5 ms */
    o.t_end = 0.05;
    o.t_record = 0.0;
    o.out_rate = 1e5;
    sim_result_t r;
    err_t e = {0};
    if (simulate_run(&base, &d, &o, &r, &e) != SO_OK)
        fail_msg("%s", e.msg);
    double pmax = 0, pmin = INFINITY;
    for (int i = 0; i < r.n; i++) {
        assert_true(isfinite(r.force[i]) && isfinite(r.p_rebound[i]) &&
                    isfinite(r.p_compression[i]));
        assert_true(r.p_rebound[i] > 0 && r.p_compression[i] > 0);
        pmax = fmax(pmax, r.p_rebound[i]);
        pmin = fmin(pmin, r.p_compression[i]);
    }
    assert_true(pmax > 100e5); /* it was violent */
    sim_result_free(&r);
}

/* Dyno force at peak velocity within 5 % of the quasi-static force, 12 points, #19. */
static void dyno_matches_quasi_static(void **state)
{
    (void)state;
    design_t d = named("19");
    damper_t *dm = NULL;
    assert_int_equal(damper_create(&base, &d, &dm, NULL), SO_OK);
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < base.band[k].n; i++) {
            double v = base.band[k].row[i].velocity;
            /* a 40 mm stroke: low frequencies, 0.5 Hz at 0.13 m/s to 6 Hz at 1.57 m/s */
            double amp = 0.04, f = v / (2 * M_PI * amp);
            sim_result_t r = dyno(&base, &d, amp, f, 3, 400);
            /* last cycle: sample 800 is x = 0 going up (rebound), 1000 going down */
            int idx = k == DIR_REBOUND ? 800 : 1000;
            assert_close(r.velocity[idx], k == DIR_REBOUND ? v : -v, 1e-9, 1e-12);
            double fd = r.force[idx] - r.static_force;
            damper_point_t q;
            assert_int_equal(damper_quasi_static(dm, k == DIR_REBOUND ? v : -v, &q, NULL), SO_OK);
            if (fabs(fd - q.force) > 0.05 * fabs(q.force))
                fail_msg("%s %.2f m/s: dyno %.1f N vs quasi-static %.1f N",
                         direction_name((direction_t)k), v, fd, q.force);
            sim_result_free(&r);
        }
    damper_free(dm);
}

/* Gas force compensation takes the static gas force at each sample's stroke
 * (MODEL.md §3: "at that stroke position"): the compensated loop is the raw
 * one less -(p_g(x) - p_atm) A_rod of the operating damper, which moves by
 * 27 N over the +-25 mm stroke, where one subtraction at x = 0 left that
 * change in the loop (found by review). */
static void dyno_loop_compensates_at_each_stroke(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    *c = base;
    design_t d = named("19");
    dyno_loop_t raw, comp;
    err_t e = {0};
    c->damper.gas_force_compensation = false;
    if (dyno_loop_run(c, &d, 0.025, 0.2, 2, &raw, &e))
        fail_msg("%s", e.msg);
    c->damper.gas_force_compensation = true;
    if (dyno_loop_run(c, &d, 0.025, 0.2, 2, &comp, &e))
        fail_msg("%s", e.msg);
    fluid_params_t fl;
    damper_params_t op;
    assert_int_equal(damper_operating_at(c, c->fluid.temperature, &fl, &op, NULL), SO_OK);
    assert_int_equal(raw.n, comp.n);
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < raw.n; i++) {
        assert_true(raw.x[i] == comp.x[i]);
        double sub = raw.f[i] - comp.f[i], want = damper_static_gas_force(&op, raw.x[i]);
        assert_close(sub, want, 1e-12, 1e-9);
        lo = fmin(lo, sub);
        hi = fmax(hi, sub);
    }
    assert_true(hi - lo > 20.0); /* not one constant */
    dyno_loop_free(&raw);
    dyno_loop_free(&comp);
    free(c);
}

/* ---- §10 item 9: the rig ---- */

static double ring_frequency(const sim_result_t *r)
{
    /* mean period between upward zero crossings of the actuator acceleration */
    const double *a = r->act_acc;
    int first = -1, last = -1, count = 0;
    double t_first = 0, t_last = 0;
    for (int i = 1; i < r->n; i++)
        if (a[i - 1] < 0 && a[i] >= 0) {
            double t = r->t[i - 1] + (r->t[i] - r->t[i - 1]) * (-a[i - 1]) / (a[i] - a[i - 1]);
            if (first < 0) {
                first = i;
                t_first = t;
            } else {
                last = i;
                t_last = t;
                count++;
            }
        }
    assert_true(count >= 3);
    (void)last;
    return count / (t_last - t_first);
}

static sim_result_t rig_free_vibration(sim_damper_t damper)
{
    design_t d = named("19");
    sim_options_t o;
    simulate_default_options(&base, SIM_RIG, &o);
    o.damper = damper;
    o.spool_blocked = true;
    o.initial_actuator_velocity = 1e-3; /* a 1 mm/s knock, then ring down */
    o.t_end = 0.1;
    o.t_record = 0.0;
    o.out_rate = 20000;
    case_t c = base;
    c.solver.rtol = 1e-7;
    sim_result_t r;
    err_t e = {0};
    if (simulate_run(&c, &d, &o, &r, &e) != SO_OK)
        fail_msg("%s", e.msg);
    return r;
}

static void rig_resonance(void **state)
{
    (void)state;
    /* bare actuator on its oil columns: sqrt(K A^2 (2/V0) / m_a) / 2 pi = 106.5 Hz */
    double k = rig_hydraulic_stiffness(&base.rig, 0.0);
    assert_close(k, 4.48e6, 0.01, 0);
    sim_result_t r = rig_free_vibration(SIM_DAMPER_NONE);
    double f = ring_frequency(&r);
    print_message("bare actuator, spool blocked: %.2f Hz\n", f);
    assert_close(f, 106.0, 0, 5.0);
    assert_close(f, sqrt(k / base.rig.piston_mass) / (2 * M_PI), 0.01, 0);
    sim_result_free(&r);
    /* damper locked against the #19 top mount: actuator + m1 on oil + mount */
    r = rig_free_vibration(SIM_DAMPER_LOCKED);
    f = ring_frequency(&r);
    print_message("damper locked on the #19 top mount, spool blocked: %.2f Hz\n", f);
    assert_close(f, 106.0, 0, 5.0);
    sim_result_free(&r);
}

typedef struct {
    double amp, freq;
} sine_t;

static double sine_command(double t, double *rdot, void *arg)
{
    const sine_t *s = arg;
    double w = 2 * M_PI * s->freq;
    *rdot = s->amp * w * cos(w * t);
    return s->amp * sin(w * t);
}

/* gain and phase lag (degrees) of x_a against the command, last 2 cycles */
static void tracking(sim_damper_t damper, double dp_feedback, double *gain, double *lag_deg,
                     double *late_rms_acc)
{
    case_t c = base;
    c.rig.dp_feedback = dp_feedback;
    design_t d = named("19");
    sine_t s = {1e-3, 1.0};
    sim_options_t o;
    simulate_default_options(&c, SIM_RIG, &o);
    o.damper = damper;
    o.command_fn = sine_command;
    o.command_arg = &s;
    o.t_end = 4.0;
    o.t_record = 2.0;
    o.out_rate = 2000;
    sim_result_t r;
    err_t e = {0};
    if (simulate_run(&c, &d, &o, &r, &e) != SO_OK)
        fail_msg("%s", e.msg);
    double a = 0, b = 0, acc2 = 0;
    for (int i = 0; i < r.n - 1; i++) {
        double w = 2 * M_PI * s.freq * r.t[i];
        a += r.actuator[i] * sin(w);
        b += r.actuator[i] * cos(w);
        acc2 += r.act_acc[i] * r.act_acc[i];
    }
    a *= 2.0 / (r.n - 1);
    b *= 2.0 / (r.n - 1);
    *gain = sqrt(a * a + b * b) / s.amp;
    *lag_deg = -atan2(b, a) * 180 / M_PI;
    *late_rms_acc = sqrt(acc2 / (r.n - 1));
    sim_result_free(&r);
}

static void pid_tracks_1hz(void **state)
{
    (void)state;
    double g, lag, acc;
    /* no top mount load (no damper): gain within 5 %, lag < 10 degrees */
    tracking(SIM_DAMPER_NONE, base.rig.dp_feedback, &g, &lag, &acc);
    print_message("1 Hz, 1 mm, bare actuator: gain %.4f, lag %.2f deg\n", g, lag);
    assert_true(lag < 10.0 && lag > -1.0);
    assert_close(g, 1.0, 0.05, 0);
    /* damper locked against the #19 top mount: lag < 10 degrees (gain ~0.76: the
     * delta-p feedback trades static stiffness for stability, MODEL.md §10.9) */
    tracking(SIM_DAMPER_LOCKED, base.rig.dp_feedback, &g, &lag, &acc);
    print_message("1 Hz, 1 mm, damper locked on #19 mount: gain %.4f, lag %.2f deg\n", g, lag);
    assert_true(lag < 10.0 && lag > -1.0);
    assert_true(g > 0.6 && g < 1.05);
    double acc_stable = acc;
    /* without K_dp the loop is unstable: it rings (a limit cycle near 100 Hz) */
    tracking(SIM_DAMPER_LOCKED, 0.0, &g, &lag, &acc);
    print_message("rms actuator acceleration with K_dp %.3g, without %.3g m/s^2\n", acc_stable,
                  acc);
    assert_true(acc > 20 * acc_stable);
}

/* A loop unstable at rest is refused before its run (found by review:
 * K_dp = 0 gave a limit cycle whose spectrum eps_PSD read as #19's, and
 * "feasible"): MODEL.md §7's 0 and above ~1.7e-8 are, 1e-8 is not; the
 * message names the mode and the key. */
static void unstable_rig_loop_refused(void **state)
{
    (void)state;
    /* with valve dynamics (19 states, no analytic Jacobian: central
     * differences) as without (found by review: skipped there) */
    const double kdp[] = {0.0, 3e-8, 1e-8, 0.0, 3e-8, 1e-8};
    const char *hz[] = {"a mode at 94.", "a mode at 181.", NULL,
                        "a mode at 94.", "a mode at 182.", NULL};
    for (int i = 0; i < 6; i++) {
        case_t c = base;
        c.rig.dp_feedback = kdp[i];
        c.valve_dynamics.enabled = i >= 3;
        vibration_t *v = NULL;
        err_t e = {0};
        int rc = vibration_create(&c, true, &v, &e);
        if (!hz[i]) {
            if (rc)
                fail_msg("K_dp %g: %s", kdp[i], e.msg);
        } else if (rc == SO_OK || !strstr(e.msg, "the rig loop is unstable at rest") ||
                   !strstr(e.msg, hz[i]) || !strstr(e.msg, "rig.dp_feedback_per_Pa")) {
            fail_msg("K_dp %g: %s", kdp[i], rc ? e.msg : "accepted");
        }
        vibration_free(v);
    }
}

/* The rig's test as carried out (sim_tracking_t): the paper case's rig
 * follows #19's command within 0.1 dB, never at full opening or starved, and
 * no warning; a 20 bar supply cannot push #19's force: the amplitude falls
 * below the 1 dB limit, the load pressure passes 2/3 of the supply, and both
 * the design's run and the baseline's (the target) say so. */
static void rig_tracking_of_the_test(void **state)
{
    (void)state;
    design_t d = named("19");
    const double supply[] = {210e5, 20e5};
    for (int i = 0; i < 2; i++) {
        case_t c = base;
        c.excitation.record = 2.0;
        c.rig.supply_pressure = supply[i];
        vibration_t *v = NULL;
        err_t e = {0};
        assert_int_equal(vibration_create(&c, true, &v, &e), SO_OK);
        vib_result_t r = {0};
        assert_int_equal(vibration_evaluate(v, &c, &d, &r, &e), SO_OK);
        const sim_tracking_t *t = &r.tracking, *tt = vibration_target_tracking(v);
        double db = 20 * log10(t->actuator_rms / t->command_rms);
        char w[768], wt[768];
        int warned = sim_tracking_warning(t, w, sizeof w);
        int warned_t = sim_tracking_warning(tt, wt, sizeof wt);
        sim_options_t o;
        simulate_default_options(&c, SIM_RIG, &o);
        int n = simulate_output_count(&o); /* the record analysed, every 8th sample */
        assert_int_equal(t->samples, (n + SIM_TRACKING_EVERY - 1) / SIM_TRACKING_EVERY);
        if (i == 0) {
            if (!(fabs(db) < 0.1 && t->saturated == 0 && t->starved == 0 && !warned && !warned_t &&
                  !w[0]))
                fail_msg("210 bar: %.3f dB, saturated %g, starved %g: %s", db, t->saturated,
                         t->starved, w);
            /* the phase lag of a 37 Hz loop on noise to 30 Hz: not a failure */
            assert_true(t->error_rms / t->command_rms > 0.4);
        } else if (!(db < -3 && t->starved > 0.1 && warned && warned_t &&
                     strstr(w, "the rig did not carry out its command") &&
                     strstr(w, "rig.supply_pressure_bar") && strstr(wt, "load pressure"))) {
            fail_msg("20 bar: %.3f dB, starved %g: %s", db, t->starved, w);
        }
        vib_result_free(&r);
        vibration_free(v);
    }
    /* each limit alone, just inside and just beyond */
    sim_tracking_t t = {.error_rms = 0.5, .command_rms = 1, .actuator_rms = 1, .samples = 100};
    char w[768];
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 0);
    t.saturated = 0.0101;
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 1);
    assert_non_null(strstr(w, "servo valve at full opening 1.0 %"));
    t.saturated = 0.01;
    t.starved = 0.0101;
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 1);
    t.starved = 0;
    t.actuator_rms = pow(10, -0.99 / 20);
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 0);
    t.actuator_rms = pow(10, 1.01 / 20);
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 1);
    assert_non_null(strstr(w, "amplitude +1.01 dB"));
    t.actuator_rms = NAN; /* a run gone wrong is no test as asked */
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 1);
    t.samples = 0; /* no rig run (a target file): nothing to say */
    assert_int_equal(sim_tracking_warning(&t, w, sizeof w), 0);
    assert_string_equal(w, "");
}

/* ---- §10 item 10: spectrum ---- */

static void parseval_and_sine(void **state)
{
    (void)state;
    const int n = 65536;
    const double fs = 4096;
    double *x = malloc(sizeof(double) * n);
    excitation_gaussian(7, x, n);
    double var = 0;
    for (int i = 0; i < n; i++)
        var += x[i] * x[i];
    var /= n;
    spectrum_t s;
    assert_int_equal(spectrum_welch(x, n, fs, 2048, 0.5, &s, NULL), SO_OK);
    double area = 0;
    for (int k = 0; k < s.nbins; k++)
        area += s.psd[k] * s.df;
    assert_close(area, var, 0.02, 0);
    spectrum_free(&s);
    /* a sine of amplitude A integrates to A^2/2 (on a bin: 100 Hz, 2 Hz bins) */
    const double amp = 3.0;
    for (int i = 0; i < n; i++)
        x[i] = amp * sin(2 * M_PI * 100.0 * i / fs);
    assert_int_equal(spectrum_welch(x, n, fs, 2048, 0.5, &s, NULL), SO_OK);
    area = 0;
    for (int k = 0; k < s.nbins; k++)
        area += s.psd[k] * s.df;
    assert_close(area, amp * amp / 2, 0.02, 0);
    assert_close(spectrum_peak(&s, 10, 1000), 100.0, 0, 1e-9);
    /* A_f: the band level around 100 Hz carries the sine */
    double fq[4], db[4];
    assert_int_equal(spectrum_band_levels(&s, 90, 110, 10, 4, fq, db, 4), 3);
    assert_true(db[1] > db[0] + 40 && db[1] > db[2] + 40);
    spectrum_free(&s);
    free(x);
}

/* excitation_eval's tabulated spline gives GSL's natural cubic spline bit for
 * bit: at every knot, between knots, at the ends and clamped outside. */
static void excitation_eval_is_gsl_spline(void **state)
{
    (void)state;
    excitation_params_t p = base.excitation;
    excitation_t *x = NULL;
    assert_int_equal(excitation_create(&p, 3.0, &x, NULL), SO_OK);
    int n;
    const double *r = excitation_samples(x, &n);
    double *t = malloc(sizeof(double) * (size_t)n);
    assert_non_null(t);
    for (int i = 0; i < n; i++)
        t[i] = i / p.sample_rate;
    gsl_spline *sp = gsl_spline_alloc(gsl_interp_cspline, (size_t)n);
    assert_non_null(sp);
    assert_int_equal(gsl_spline_init(sp, t, r, (size_t)n), 0);
    uint64_t seed = 7;
    for (int k = 0; k < 4 * n + 4; k++) {
        double tk;
        if (k < n)
            tk = t[k]; /* knots */
        else if (k < 2 * n - 1)
            tk = 0.5 * (t[k - n] + t[k - n + 1]); /* mid-points */
        else if (k < 4 * n)
            tk = t[n - 1] * (double)(excitation_splitmix64(&seed) >> 11) / 9007199254740992.0;
        else
            tk = (double[]){-1.0, 0.0, t[n - 1], t[n - 1] + 1.0}[k - 4 * n];
        double tc = tk < 0 ? 0 : tk > t[n - 1] ? t[n - 1] : tk;
        double v, dv, gv, gdv;
        excitation_eval(x, tk, &v, &dv);
        assert_int_equal(gsl_spline_eval_e(sp, tc, NULL, &gv), 0);
        assert_int_equal(gsl_spline_eval_deriv_e(sp, tc, NULL, &gdv), 0);
        assert_memory_equal(&v, &gv, sizeof v);
        assert_memory_equal(&dv, &gdv, sizeof dv);
    }
    gsl_spline_free(sp);
    free(t);
    excitation_free(x);
}

static void excitation_statistics(void **state)
{
    (void)state;
    excitation_params_t p = base.excitation;
    excitation_t *x = NULL;
    assert_int_equal(excitation_create(&p, 60.0, &x, NULL), SO_OK);
    int n;
    const double *r = excitation_samples(x, &n);
    double m2 = 0;
    int from = (int)(p.fade_in * p.sample_rate);
    for (int i = from; i < n; i++)
        m2 += r[i] * r[i];
    assert_close(sqrt(m2 / (n - from)), p.sigma, 0.08, 0); /* sigma by theory, not per record */
    /* spline reproduces the samples; the same seed gives the same signal */
    double v, dv;
    excitation_eval(x, 1000 / p.sample_rate, &v, &dv);
    assert_close(v, r[1000], 1e-12, 1e-15);
    excitation_t *y = NULL;
    assert_int_equal(excitation_create(&p, 60.0, &y, NULL), SO_OK);
    int m;
    assert_memory_equal(excitation_samples(y, &m), r, sizeof(double) * (size_t)n);
    excitation_free(y);
    excitation_free(x);
    /* Butterworth: -3 dB at the corner, DC gain 1 */
    double sos[2][5];
    assert_int_equal(excitation_butterworth(4, 30, 4096, sos, NULL), SO_OK);
    double g0 = 1, gc2 = 1;
    for (int j = 0; j < 2; j++) {
        const double *s = sos[j];
        g0 *= (s[0] + s[1] + s[2]) / (1 + s[3] + s[4]);
        double w = 2 * M_PI * 30 / 4096;
        double nr = s[0] + s[1] * cos(w) + s[2] * cos(2 * w),
               ni = -s[1] * sin(w) - s[2] * sin(2 * w);
        double dr = 1 + s[3] * cos(w) + s[4] * cos(2 * w), di = -s[3] * sin(w) - s[4] * sin(2 * w);
        gc2 *= (nr * nr + ni * ni) / (dr * dr + di * di);
    }
    assert_close(g0, 1.0, 1e-12, 0);
    assert_close(10 * log10(gc2), -3.0103, 0, 1e-3);
}

/* The noise gain is the whole impulse response's: sum h^2 = 2 ENBW / fs,
 * a Butterworth's ENBW = fc (pi / 2N) / sin(pi / 2N), for low cutoffs too
 * (found by review: a fixed 8192 samples gave 8.8 times sigma at 0.1 Hz);
 * and the case check asks for a pre-roll that lets the filter settle. */
static void noise_gain_of_the_whole_response(void **state)
{
    (void)state;
    const double cut[] = {0.1, 0.5, 5, 30};
    const int order[] = {2, 4, 8};
    for (size_t i = 0; i < sizeof cut / sizeof *cut; i++)
        for (size_t j = 0; j < sizeof order / sizeof *order; j++) {
            excitation_params_t p = base.excitation;
            p.cutoff = cut[i];
            p.filter_order = order[j];
            double g, a = M_PI / (2.0 * order[j]);
            assert_int_equal(excitation_noise_gain(&p, &g, NULL), SO_OK);
            double want = sqrt(2.0 * cut[i] * a / sin(a) / p.sample_rate);
            if (fabs(g / want - 1) > 2e-3)
                fail_msg("%g Hz, order %d: gain %.6g, theory %.6g", cut[i], order[j], g, want);
        }
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    c->excitation.cutoff = 1.0;
    assert_int_equal(case_io_validate(c, &e), SO_ERR_INPUT);
    if (!strstr(e.msg, "excitation.preroll_s") || !strstr(e.msg, "allowed at least 2.87 s"))
        fail_msg("%s", e.msg);
    c->excitation.preroll = 3.0;
    assert_int_equal(case_io_validate(c, &e), SO_OK);
    free(c);
}

/* ---- determinism ---- */

typedef struct {
    const vibration_t *v;
    const case_t *c;
    design_t d;
    double eps;
    int rc;
} job_t;

static void *run_job(void *arg)
{
    job_t *j = arg;
    j->rc = vibration_eps_psd(j->v, j->c, &j->d, &j->eps, NULL, NULL, NULL);
    return NULL;
}

static void determinism(void **state)
{
    (void)state;
    case_t *c = short_case();
    vibration_t *v = NULL;
    err_t e = {0};
    if (vibration_create(c, true, &v, &e) != SO_OK)
        fail_msg("%s", e.msg);
    job_t a = {v, c, named("19"), 0, 0}, b = {v, c, named("3"), 0, 0};
    run_job(&a);
    double eps19 = a.eps;
    run_job(&a);
    assert_memory_equal(&a.eps, &eps19, sizeof(double)); /* bit-identical */
    run_job(&b);
    double eps3 = b.eps;
    /* two threads at once, different designs: the same bits */
    job_t ta = {v, c, named("19"), 0, 0}, tb = {v, c, named("3"), 0, 0};
    pthread_t t1, t2;
    assert_int_equal(pthread_create(&t1, NULL, run_job, &ta), 0);
    assert_int_equal(pthread_create(&t2, NULL, run_job, &tb), 0);
    pthread_join(t1, NULL);
    pthread_join(t2, NULL);
    assert_int_equal(ta.rc, 0);
    assert_int_equal(tb.rc, 0);
    assert_memory_equal(&ta.eps, &eps19, sizeof(double));
    assert_memory_equal(&tb.eps, &eps3, sizeof(double));
    vibration_free(v);
    free(c);
}

/* ---- physical response ---- */

static double resonance_peak(const vibration_t *v, const case_t *c, double sf, double sx)
{
    design_t d = named("19");
    d.force_factor = sf;
    d.displacement_factor = sx;
    psd_levels_t lv;
    spectrum_t s;
    err_t e = {0};
    if (vibration_levels(v, c, &d, &lv, &s, NULL, &e) != SO_OK)
        fail_msg("%s", e.msg);
    /* smooth over 5 bins (10 Hz) against Welch scatter, search above the command band */
    double best = -1, fb = 0;
    for (int k = 2; k < s.nbins - 2; k++) {
        if (s.freq[k] < 90 || s.freq[k] > 600)
            continue;
        double m = (s.psd[k - 2] + s.psd[k - 1] + s.psd[k] + s.psd[k + 1] + s.psd[k + 2]) / 5;
        if (m > best) {
            best = m;
            fb = s.freq[k];
        }
    }
    spectrum_free(&s);
    return fb;
}

static void stiffer_mount_moves_resonance_up(void **state)
{
    (void)state;
    case_t *c = short_case();
    vibration_t *v = NULL;
    assert_int_equal(vibration_create(c, false, &v, NULL), SO_OK);
    double soft = resonance_peak(v, c, 0.2, 0.8);    /* 1000 N/mm */
    double stiff_f = resonance_peak(v, c, 0.5, 0.8); /* larger x5: 2500 N/mm */
    double stiff_x = resonance_peak(v, c, 0.2, 0.4); /* smaller x6: 2000 N/mm */
    print_message("resonance: 0.2/0.8 %.0f Hz, 0.5/0.8 %.0f Hz, 0.2/0.4 %.0f Hz\n", soft, stiff_f,
                  stiff_x);
    if (!(stiff_f > soft + 20 && stiff_x > soft + 20))
        fail_msg("peaks: soft %.0f Hz, s_F up %.0f Hz, s_x down %.0f Hz", soft, stiff_f, stiff_x);
    vibration_free(v);
    free(c);
}

static void designs_differ(void **state)
{
    (void)state;
    case_t *c = short_case();
    vibration_t *v = NULL;
    assert_int_equal(vibration_create(c, true, &v, NULL), SO_OK);
    double e19, e3, e14;
    assert_int_equal(vibration_eps_psd(v, c, &(design_t){0}, &e19, NULL, NULL, NULL) != SO_OK, 1);
    design_t d19 = named("19"), d3 = named("3"), d14 = named("14");
    assert_int_equal(vibration_eps_psd(v, c, &d19, &e19, NULL, NULL, NULL), SO_OK);
    assert_int_equal(vibration_eps_psd(v, c, &d3, &e3, NULL, NULL, NULL), SO_OK);
    assert_int_equal(vibration_eps_psd(v, c, &d14, &e14, NULL, NULL, NULL), SO_OK);
    print_message("eps_PSD (2 s record): #19 %.4f, #3 %.4f, #14 %.4f\n", e19, e3, e14);
    assert_true(fabs(e19 - e3) > 1e-3 && fabs(e19 - e14) > 1e-3 && fabs(e3 - e14) > 1e-3);
    /* #14 is the baseline: its spectrum sits exactly 3 dB above the target */
    const objective_params_t *o = &c->objectives;
    assert_close(e14, 3.0 / o->psd_tol * 34 / (o->psd_f_hi - o->psd_f_lo), 1e-9, 0);
    vibration_free(v);
    free(c);
}

/* A solver that cannot finish is a failed evaluation with CVODE's message. */
static void solver_failure_is_reported(void **state)
{
    (void)state;
    case_t *c = short_case();
    c->solver.max_steps = 3;
    vibration_t *v = NULL;
    err_t e = {0};
    assert_int_equal(vibration_create(c, false, &v, &e), SO_OK);
    design_t d = named("19");
    psd_levels_t lv;
    assert_int_equal(vibration_levels(v, c, &d, &lv, NULL, NULL, &e), SO_ERR_RUN);
    assert_non_null(strstr(e.msg, "CV_TOO_MUCH_WORK"));
    assert_non_null(strstr(e.msg, "mxstep"));
    vibration_free(v);
    free(c);
}

static void target_from_file(void **state)
{
    (void)state;
    char path[] = "/tmp/shockopt_target_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "frequency_Hz,level_dB\n0,10\n500,-40\n");
    fclose(f);
    psd_levels_t t;
    assert_int_equal(vibration_read_target(&base, path, &t, NULL), SO_OK);
    assert_int_equal(t.n, 34);
    assert_close(t.freq[0], 70, 0, 1e-12);
    assert_close(t.db[0], 10 - 50 * 70.0 / 500, 1e-12, 0);
    assert_close(t.db[33], 10 - 50 * 400.0 / 500, 1e-12, 0);
    f = fopen(path, "w");
    fprintf(f, "100,1\n200,2\n");
    fclose(f);
    err_t e = {0};
    assert_int_equal(vibration_read_target(&base, path, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "does not cover 70 Hz"));
    /* columns by header name (base/csv), in any order */
    f = fopen(path, "w");
    fprintf(f, "# target\nlevel_dB,frequency_Hz\n10,0\n-40,500\n");
    fclose(f);
    assert_int_equal(vibration_read_target(&base, path, &t, &e), SO_OK);
    assert_close(t.db[0], 10 - 50 * 70.0 / 500, 1e-12, 0);
    /* a device or a directory is refused, not read forever */
    assert_int_equal(vibration_read_target(&base, "/dev/zero", &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not a regular file"));
    assert_int_equal(vibration_read_target(&base, "/tmp", &t, &e), SO_ERR_INPUT);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mass_conserved),
        cmocka_unit_test(energy_balance),
        cmocka_unit_test(static_force_slow_stroke),
        cmocka_unit_test(violent_pulse),
        cmocka_unit_test(dyno_matches_quasi_static),
        cmocka_unit_test(dyno_loop_compensates_at_each_stroke),
        cmocka_unit_test(rig_resonance),
        cmocka_unit_test(pid_tracks_1hz),
        cmocka_unit_test(unstable_rig_loop_refused),
        cmocka_unit_test(rig_tracking_of_the_test),
        cmocka_unit_test(parseval_and_sine),
        cmocka_unit_test(excitation_statistics),
        cmocka_unit_test(noise_gain_of_the_whole_response),
        cmocka_unit_test(excitation_eval_is_gsl_spline),
        cmocka_unit_test(determinism),
        cmocka_unit_test(stiffer_mount_moves_resonance_up),
        cmocka_unit_test(designs_differ),
        cmocka_unit_test(solver_failure_is_reported),
        cmocka_unit_test(target_from_file),
    };
    return cmocka_run_group_tests(tests, load, NULL);
}
