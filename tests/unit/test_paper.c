/* Paper checks: the shipped case equals the paper's tables (where MODEL.md
 * deviates, the test says so), and the paper's designs fall where the paper
 * says: #19 inside every band point of Tables 4 and 5, #14 outside. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "evaluate.h"
#include "fit.h"

static case_t the_case;

static int load(void **state)
{
    (void)state;
    err_t e = {0};
    if (case_io_load_default(&the_case, &e) != SO_OK) {
        fprintf(stderr, "%s\n", e.msg);
        return -1;
    }
    return 0;
}

static FILE *table(const char *name)
{
    const char *src = getenv("SHOCKOPT_SRCDIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/data/paper_tables/%s", src ? src : ".", name);
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("cannot open %s", path);
    return f;
}

/* value of "parameter" in a parameter,value,unit table */
static double param(const char *file, const char *key)
{
    FILE *f = table(file);
    char line[512];
    double v = NAN;
    while (fgets(line, sizeof line, f)) {
        size_t n = strlen(key);
        if (!strncmp(line, key, n) && line[n] == ',') {
            v = strtod(line + n + 1, NULL);
            break;
        }
    }
    fclose(f);
    if (isnan(v))
        fail_msg("%s: no %s", file, key);
    return v;
}

static void table1_damper(void **state)
{
    (void)state;
    const case_t *c = &the_case;
    const char *t = "table1_damper.csv";
    assert_close(c->fluid.bulk_modulus, param(t, "oil_bulk_modulus"), 1e-12, 0);
    assert_close(c->fluid.gas_mass_ratio, param(t, "gas_oil_mass_ratio"), 1e-12, 0);
    assert_close(c->fluid.temperature, param(t, "oil_temperature"), 1e-12, 0);
    assert_close(c->damper.moving_mass, param(t, "moving_mass"), 1e-12, 0);
    assert_close(c->damper.rod_area, param(t, "rod_area"), 1e-12, 0);
    assert_close(c->damper.piston_area, param(t, "piston_area"), 1e-12, 0);
    assert_close(c->damper.rebound_volume, param(t, "rebound_chamber_initial_volume"), 1e-12, 0);
    assert_close(c->damper.compression_volume, param(t, "compression_chamber_initial_volume"),
                 1e-12, 0);
    assert_close(c->damper.rebound_volume + c->damper.compression_volume,
                 param(t, "total_oil_volume"), 1e-4, 0);
    /* D1: R_s of N2 in J/(kg K) = 8.314 / 0.028, not the printed 8.31 J/(mol K) */
    assert_close(c->fluid.gas_constant, param(t, "gas_constant_as_printed") / 0.028, 0.001, 0);
    /* D2: 30 bar absolute by default, not the printed 5 bar */
    assert_close(param(t, "initial_gas_pressure_as_printed"), 5e5, 0, 0);
    assert_close(c->damper.gas_pressure, 30e5, 0, 0);
}

static void table2_rig(void **state)
{
    (void)state;
    const rig_params_t *r = &the_case.rig;
    const char *t = "table2_test_rig.csv";
    /* D9: gains read as spool fraction per mm of error, stored per m */
    assert_close(r->p_gain, param(t, "proportional_gain") * 1e3, 1e-12, 0);
    assert_close(r->i_gain, param(t, "integral_gain") * 1e3, 1e-12, 0);
    assert_close(r->d_gain, param(t, "derivative_gain"), 0, 0);
    assert_close(r->ff_gain, param(t, "feed_forward_gain"), 0, 0);
    assert_close(r->bulk_modulus, param(t, "fluid_bulk_modulus"), 1e-12, 0);
    assert_close(r->rod_diameter, param(t, "piston_rod_diameter") * 1e-3, 1e-12, 0);
    assert_close(r->chamber_volume, param(t, "chamber_volume_A_and_B"), 1e-12, 0);
    assert_close(r->piston_area, param(t, "piston_area_A_and_B") * 1e-6, 1e-12, 0);
    assert_close(r->piston_mass, param(t, "piston_mass"), 1e-12, 0);
    assert_close(r->piston_friction, param(t, "piston_friction"), 1e-12, 0);
}

static void check_band_table(const char *file, const band_t *b)
{
    FILE *f = table(file);
    char line[512];
    int i = 0;
    while (fgets(line, sizeof line, f)) {
        int idx;
        double v, mn, nom, mx, tol;
        if (sscanf(line, "%d,%lf,%lf,%lf,%lf,%lf", &idx, &v, &mn, &nom, &mx, &tol) != 6)
            continue;
        assert_true(i < b->n);
        assert_close(b->row[i].velocity, v, 1e-12, 0);
        /* D7: magnitudes (Table 5 prints compression negative) */
        assert_close(b->row[i].fmin, fabs(mn), 1e-12, 0);
        assert_close(b->row[i].fnom, fabs(nom), 1e-12, 0);
        assert_close(b->row[i].fmax, fabs(mx), 1e-12, 0);
        assert_close(b->row[i].tol_pct, tol, 1e-12, 0);
        /* D8: the printed min/max are +-10 % of nominal though labelled 15 % */
        assert_close(b->row[i].fmax, 1.1 * b->row[i].fnom, 1e-3, 0);
        i++;
    }
    fclose(f);
    assert_int_equal(i, b->n);
    assert_int_equal(i, 6);
}

static void tables4_5_bands(void **state)
{
    (void)state;
    check_band_table("table4_rebound_bands.csv", &the_case.band[DIR_REBOUND]);
    check_band_table("table5_compression_bands.csv", &the_case.band[DIR_COMPRESSION]);
}

static void table7_designs(void **state)
{
    (void)state;
    const case_t *c = &the_case;
    FILE *f = table("table7_designs.csv");
    char line[512];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        char name[16];
        int l[6], nc, nr;
        double hc, hr, sf, sx;
        if (sscanf(line, "%15[0-9],%d,%d,%d,%d,%d,%d,%lf,%d,%lf,%d,%lf,%lf", name, &l[0], &l[1],
                   &l[2], &l[3], &l[4], &l[5], &hc, &nc, &hr, &nr, &sf, &sx) != 13)
            continue;
        int k = case_find_design(c, name);
        assert_true(k >= 0);
        assert_memory_equal(c->design[k].level, l, sizeof l);
        design_t d;
        assert_int_equal(case_design_from_levels(c, l, &d, NULL), SO_OK);
        assert_close(d.thickness[DIR_COMPRESSION], hc * 1e-3, 1e-12, 0);
        assert_int_equal(d.discs[DIR_COMPRESSION], nc);
        assert_close(d.thickness[DIR_REBOUND], hr * 1e-3, 1e-12, 0);
        assert_int_equal(d.discs[DIR_REBOUND], nr);
        assert_close(d.force_factor, sf, 1e-12, 0);
        assert_close(d.displacement_factor, sx, 1e-12, 0);
        n++;
    }
    fclose(f);
    assert_int_equal(n, 3);
}

static eval_qs_t eval_named(const char *name)
{
    const case_t *c = &the_case;
    int k = case_find_design(c, name);
    assert_true(k >= 0);
    design_t d;
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &d, NULL), SO_OK);
    eval_qs_t r;
    err_t e = {0};
    if (evaluate_quasi_static(c, &d, &r, &e) != SO_OK)
        fail_msg("%s: %s", name, e.msg);
    return r;
}

static void design19_inside_every_band_point(void **state)
{
    (void)state;
    eval_qs_t r = eval_named("19");
    for (int k = 0; k < DIR_COUNT; k++) {
        assert_int_equal(r.n_band[k], 6);
        for (int i = 0; i < 6; i++) {
            if (!r.in_band[k][i])
                fail_msg("#19 %s point %d: %.1f N outside [%g, %g]", direction_name((direction_t)k),
                         i + 1, r.band_force[k][i], the_case.band[k].row[i].fmin,
                         the_case.band[k].row[i].fmax);
            /* MODEL.md §4: within 1 % (rebound) and 4 % (compression) of nominal */
            assert_true(fabs(r.deviation_pct[k][i]) < (k == DIR_REBOUND ? 1.0 : 4.0));
        }
    }
    assert_int_equal(r.n_out_of_band, 0);
    assert_true(r.feasible);
    /* Table 9: rebound critical, 1007 MPa at 2.5 m/s -> > 1e6 cycles; Table 6: eps_S 8.6 */
    assert_int_equal(r.critical_valve, DIR_REBOUND);
    assert_close(r.critical_stress, 1007e6, 0.002, 0);
    assert_true(r.life > 1e6 && r.life < 1e7);
    assert_close(r.eps_s, 8.6, 0.01, 0);
}

static void design14_outside(void **state)
{
    (void)state;
    eval_qs_t r = eval_named("14");
    assert_true(r.n_out_of_band >= 1);
    assert_int_equal(r.n_out_of_band, 12); /* MODEL.md §4: outside at all 12 points */
    assert_false(r.feasible);
}

static void design3_ranked_as_paper(void **state)
{
    (void)state;
    /* Table 9: #3 rebound stack (5 discs) sees less stress than #19 (4 discs);
     * D8: #3 is slightly above the rebound band */
    eval_qs_t r3 = eval_named("3"), r19 = eval_named("19");
    assert_true(r3.stress[DIR_REBOUND][2] < r19.stress[DIR_REBOUND][2]);
    assert_true(r3.life > r19.life);
    int above = 0;
    for (int i = 0; i < 6; i++)
        above += r3.band_force[DIR_REBOUND][i] > the_case.band[DIR_REBOUND].row[i].fmax;
    assert_true(above >= 1);
    assert_true(r3.eps_df > r19.eps_df);
}

/* The stress at 2.5 m/s of direction k (Table 9's velocity). */
static double stress_at_2_5(const eval_qs_t *r, int k)
{
    for (int i = 0; i < r->n_stress_v; i++)
        if (fabs(the_case.objectives.stress_velocity[i] - 2.5) < 1e-9)
            return r->stress[k][i];
    fail_msg("no stress velocity of 2.5 m/s in the case");
    return NAN;
}

/* Table 9 with c_sigma fitted per valve (issue 9): #19's compression stack to
 * 875 MPa, its rebound stack to 1007 MPa (the fits, to the 7 digits shipped);
 * #3 and #14 are predictions of the model, reported and held within 2 % of
 * the paper (one shared c_sigma put every compression stack near 913, +4 %). */
static void table9_stresses(void **state)
{
    (void)state;
    FILE *f = table("table9_valve_stress.csv");
    char line[256];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        char name[16];
        double sc, sr, scrit;
        if (sscanf(line, "%15[0-9],%lf,%lf,%lf", name, &sc, &sr, &scrit) != 4)
            continue;
        eval_qs_t r = eval_named(name);
        double mc = stress_at_2_5(&r, DIR_COMPRESSION) / 1e6;
        double mr = stress_at_2_5(&r, DIR_REBOUND) / 1e6;
        print_message("#%-2s at 2.5 m/s: compression %6.1f MPa (Table 9 %g, %+.1f %%), rebound "
                      "%6.1f MPa (%g, %+.1f %%), critical %6.1f MPa (%g)\n",
                      name, mc, sc, 100 * (mc / sc - 1), mr, sr, 100 * (mr / sr - 1),
                      r.critical_stress / 1e6, scrit);
        bool fitted = !strcmp(name, "19");
        assert_close(mc, sc, fitted ? 2e-4 : 0.02, 0);
        assert_close(mr, sr, fitted ? 2e-4 : 0.02, 0);
        assert_close(r.critical_stress / 1e6, scrit, fitted ? 2e-4 : 0.02, 0);
        /* the critical valve is Table 9's: the larger of its two columns */
        assert_int_equal(r.critical_valve, sc > sr ? DIR_COMPRESSION : DIR_REBOUND);
        n++;
    }
    fclose(f);
    assert_int_equal(n, 3);
    /* the shipped values are the fit's (shockopt fit --stress-target), to 7 digits */
    int k = case_find_design(&the_case, "19");
    design_t d;
    assert_int_equal(case_design_from_levels(&the_case, the_case.design[k].level, &d, NULL), SO_OK);
    const double target[DIR_COUNT] = {[DIR_REBOUND] = 1007e6, [DIR_COMPRESSION] = 875e6};
    for (int dir = 0; dir < DIR_COUNT; dir++) {
        double cs;
        assert_int_equal(
            fit_stress_factor(&the_case, &d, (direction_t)dir, 2.5, target[dir], &cs, NULL), SO_OK);
        assert_close(cs, the_case.valve[dir].stress_factor, 1e-6, 0);
    }
}

/* A valve without its own c_sigma (0) takes the disc material's: the stress
 * scales with c_sigma, so #19's compression goes back to the shared value's. */
static void stress_factor_falls_back_to_disc(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_non_null(c);
    *c = the_case;
    const double own = c->valve[DIR_COMPRESSION].stress_factor;
    assert_true(own > 0 && own != c->disc.stress_factor);
    int k = case_find_design(c, "19");
    design_t d;
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &d, NULL), SO_OK);
    eval_qs_t a, b;
    assert_int_equal(evaluate_quasi_static(c, &d, &a, NULL), SO_OK);
    c->valve[DIR_COMPRESSION].stress_factor = 0;
    assert_int_equal(evaluate_quasi_static(c, &d, &b, NULL), SO_OK);
    for (int i = 0; i < a.n_stress_v; i++) {
        assert_close(b.stress[DIR_COMPRESSION][i],
                     a.stress[DIR_COMPRESSION][i] * c->disc.stress_factor / own, 1e-12, 0);
        assert_true(b.stress[DIR_REBOUND][i] == a.stress[DIR_REBOUND][i]);
    }
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table1_damper),
        cmocka_unit_test(table2_rig),
        cmocka_unit_test(tables4_5_bands),
        cmocka_unit_test(table7_designs),
        cmocka_unit_test(design19_inside_every_band_point),
        cmocka_unit_test(design14_outside),
        cmocka_unit_test(design3_ranked_as_paper),
        cmocka_unit_test(table9_stresses),
        cmocka_unit_test(stress_factor_falls_back_to_disc),
    };
    return cmocka_run_group_tests(tests, load, NULL);
}
