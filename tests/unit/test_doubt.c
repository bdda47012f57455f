/* shockopt doubt (issue 21 item 6) end to end on a small space: the rebound
 * stack alone varies (50 designs; #19 is [1 1 3 4 1 1] there).  A parameter
 * that must move the front does (seal friction at 60 N puts every design
 * out of the 0.13 m/s bands: no feasible design), one that cannot does not
 * (the oil's bulk modulus without the rig: the quasi-static model takes the
 * oil as incompressible); on the rig (2 s record) the top mount's damping
 * moves eps_PSD and leaves eps_DF and eps_S bit for bit; the front file and
 * its evaluations.csv give the designs the case's own enumeration gives; bad
 * model_uncertainty keys are refused with file:line. */
#include "test_util.h"

#include "cli_harness.h"

#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "csv.h"

#define SMALL_SED                                                                                  \
    "sed -e 's/compression_thickness_mm = \\[.*\\];/compression_thickness_mm = [0.20];/' "         \
    "-e 's/compression_discs = \\[.*\\];/compression_discs = [7];/' "                              \
    "-e 's/top_mount_force_factor = \\[.*\\];/top_mount_force_factor = [0.1];/' "                  \
    "-e 's/top_mount_displacement_factor = \\[.*\\];/top_mount_displacement_factor = [0.8];/' "    \
    "-e 's/levels = \\[[0-9, ]*\\];/levels = [1, 1, 3, 4, 1, 1];/'"

static int setup(void **state)
{
    (void)state;
    if (harness_open("doubt"))
        return -1;
    run_t r = run("case default | " SMALL_SED " > small.cfg && %s case check small.cfg", bin);
    int ok = r.status == 0;
    if (!ok)
        fprintf(stderr, "small.cfg: %s\n", r.err);
    done(&r);
    return ok ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

/* The doubt CSV's row of a variant and design: its column col's text or
 * number (text NULL: a number into *v). */
typedef struct {
    csv_table_t *t;
    int jp, js, jx[6];
} dcsv_t;

static void dcsv_open(dcsv_t *d, const char *name)
{
    char path[512];
    err_t e = {0};
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (csv_table_read_text(path, &d->t, &e))
        fail_msg("%s", e.msg);
    d->jp = csv_table_find(d->t, (const char *[]){"parameter", NULL}, NULL);
    d->js = csv_table_find(d->t, (const char *[]){"side", NULL}, NULL);
    static const char *const xs[] = {"x1", "x2", "x3", "x4", "x5", "x6"};
    for (int j = 0; j < 6; j++)
        d->jx[j] = csv_table_find(d->t, (const char *[]){xs[j], NULL}, NULL);
    assert_true(d->jp >= 0 && d->js >= 0 && d->jx[5] >= 0);
}

static int dcsv_row(const dcsv_t *d, const char *param, const char *side, const int lv[6])
{
    for (int i = 0; i < csv_table_rows(d->t); i++) {
        const char *p = csv_table_text(d->t, i, d->jp), *s = csv_table_text(d->t, i, d->js);
        bool same = p && s && !strcmp(p, param) && !strcmp(s, side);
        for (int j = 0; same && j < 6; j++)
            same = csv_table_value(d->t, i, d->jx[j]) == lv[j];
        if (same)
            return i;
    }
    fail_msg("no row %s %s [%d %d %d %d %d %d]", param, side, lv[0], lv[1], lv[2], lv[3], lv[4],
             lv[5]);
    return -1;
}

static double dcsv_num(const dcsv_t *d, int i, const char *col)
{
    int j = csv_table_find(d->t, (const char *[]){col, NULL}, NULL);
    assert_true(j >= 0);
    return csv_table_value(d->t, i, j);
}

static const char *dcsv_text(const dcsv_t *d, int i, const char *col)
{
    int j = csv_table_find(d->t, (const char *[]){col, NULL}, NULL);
    assert_true(j >= 0);
    const char *s = csv_table_text(d->t, i, j);
    return s ? s : "";
}

static const int d19[6] = {1, 1, 3, 4, 1, 1};
/* on the small space's front, and not the PSD baseline (#14 is #19's levels
 * here: its eps_PSD is exactly 1.5, with no sampling error) */
static const int d29[6] = {1, 1, 2, 9, 1, 1};

/* Without the rig: seal friction 60 N leaves no feasible design, the bulk
 * modulus (not in the quasi-static model) changes no rank. */
static void moves_and_holds_quasi_static(void **state)
{
    (void)state;
    run_t r = run("doubt -c small.cfg --no-psd -j 2 -q --csv -o qs.csv");
    if (r.status)
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    dcsv_t d;
    dcsv_open(&d, "qs.csv");
    int nom = dcsv_row(&d, "nominal", "nominal", d19);
    assert_int_equal(dcsv_num(&d, nom, "front_rank"), 1); /* #19 leads the nominal front */
    assert_string_equal(dcsv_text(&d, nom, "role"), "front");
    int hi = dcsv_row(&d, "seal_friction", "high", d19);
    assert_string_equal(dcsv_text(&d, hi, "status"), "infeasible");
    assert_int_equal(dcsv_num(&d, hi, "feasible"), 0);
    assert_true(dcsv_num(&d, hi, "eps_df") > dcsv_num(&d, nom, "eps_df"));
    for (int i = 0; i < csv_table_rows(d.t); i++) { /* every design out of band */
        const char *p = csv_table_text(d.t, i, d.jp), *s = csv_table_text(d.t, i, d.js);
        if (!strcmp(p, "seal_friction") && !strcmp(s, "high"))
            assert_int_equal(dcsv_num(&d, i, "front_rank"), 0);
    }
    int rows = csv_table_rows(d.t), nominal = 0;
    for (int i = 0; i < rows; i++) {
        const char *p = csv_table_text(d.t, i, d.jp);
        if (strcmp(p, "bulk_modulus") != 0)
            continue;
        int lv[6];
        for (int j = 0; j < 6; j++)
            lv[j] = (int)csv_table_value(d.t, i, d.jx[j]);
        int k = dcsv_row(&d, "nominal", "nominal", lv);
        assert_int_equal(dcsv_num(&d, i, "front_rank"), dcsv_num(&d, k, "front_rank"));
        assert_true(dcsv_num(&d, i, "eps_df") == dcsv_num(&d, k, "eps_df"));
        nominal++;
    }
    assert_true(nominal >= 4); /* both sides of the front and its near misses */
    assert_true(strstr(dcsv_text(&d, nom, "verdict"), "seal_friction") != NULL);
    csv_table_free(d.t);
    /* the text names what holds and what does not */
    r = run("doubt -c small.cfg --no-psd -j 1 -q");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "conclusions that hold"));
    assert_non_null(strstr(r.out, "seal_friction high, check_ramp high leave no feasible design"));
    assert_non_null(strstr(r.out, "bulk_modulus changes neither the front nor its ranking"));
    assert_non_null(strstr(r.out, "19 [1 1 3 4 1 1]'s place depends on the model"));
    done(&r);
    r = run("doubt -c small.cfg --no-psd -j 1 -q --json");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\"verdict\": \"leaves with seal_friction"));
    done(&r);
}

/* The front file with its evaluations.csv gives the designs the case's own
 * enumeration gives, whatever the thread count. */
static void front_file_as_enumeration(void **state)
{
    (void)state;
    run_t r = run("enumerate -c small.cfg --no-psd --out sm 2>/dev/null && "
                  "%s doubt -c small.cfg --no-psd --front sm/pareto.csv -j 1 -q --csv | "
                  "grep -v '^#' > a.csv && %s doubt -c small.cfg --no-psd -j 2 -q --csv | "
                  "grep -v '^#' > b.csv && cmp a.csv b.csv && grep -c ',near,' a.csv",
                  bin, bin);
    if (r.status)
        fail_msg("exit %d: %s %s", r.status, r.out, r.err);
    assert_true(atoi(r.out) > 0); /* near misses from evaluations.csv */
    done(&r);
}

/* Without the rig the top mount changes nothing (found by review): two
 * mount copies of a front design tie in every variant, so they get the same
 * rank and verdict, and the near misses are distinct stack pairs, not mount
 * copies of the same two. */
static void mount_copies_are_one_design_without_the_rig(void **state)
{
    (void)state;
    run_t r = run("--version >/dev/null; sed -e 's/top_mount_displacement_factor = \\[0.8\\];/"
                  "top_mount_displacement_factor = [0.1, 0.8];/' -e 's/levels = \\[1, 1, 3, 4, "
                  "1, 1\\];/levels = [1, 1, 3, 4, 1, 2];/' small.cfg > mounts.cfg && grep -q "
                  "'displacement_factor = \\[0.1, 0.8\\]' mounts.cfg && %s enumerate -c "
                  "mounts.cfg --no-psd --out mt 2>/dev/null && mkdir -p mt2 && cp "
                  "mt/evaluations.csv mt2/ && python3 -c \"import csv; rows = "
                  "list(csv.reader(open('mt/pareto.csv'))); h = [i for i, r in enumerate(rows) if "
                  "r and r[0] == 'rank'][0]; c = rows[h]; one = rows[h + 1][:]; "
                  "one[c.index('x6')] = '1' if one[c.index('x6')] == '2' else '2'; "
                  "one[c.index('top_mount_displacement_factor')] = '0.1' if "
                  "one[c.index('x6')] == '1' else '0.8'; rows.insert(h + 2, one); "
                  "csv.writer(open('mt2/pareto.csv', 'w'), lineterminator='\\n')"
                  ".writerows(rows)\" && %s doubt -c mounts.cfg --no-psd --front mt2/pareto.csv "
                  "-j 2 -q --csv -o mc.csv",
                  bin, bin);
    if (r.status)
        fail_msg("exit %d: %s %s", r.status, r.out, r.err);
    done(&r);
    dcsv_t d;
    dcsv_open(&d, "mc.csv");
    int rows = csv_table_rows(d.t),
        jrole = csv_table_find(d.t, (const char *[]){"role", NULL}, NULL);
    int copies = 0, near = 0;
    for (int i = 0; i < rows; i++)
        for (int k = i + 1; k < rows; k++) {
            bool same_variant =
                !strcmp(csv_table_text(d.t, i, d.jp), csv_table_text(d.t, k, d.jp)) &&
                !strcmp(csv_table_text(d.t, i, d.js), csv_table_text(d.t, k, d.js));
            bool same_stacks = true;
            for (int j = 0; j < 4; j++)
                same_stacks &= csv_table_value(d.t, i, d.jx[j]) == csv_table_value(d.t, k, d.jx[j]);
            if (!same_variant || !same_stacks)
                continue;
            /* only the front's two copies share stacks: both roles front */
            assert_string_equal(csv_table_text(d.t, i, jrole), "front");
            assert_string_equal(csv_table_text(d.t, k, jrole), "front");
            assert_true(dcsv_num(&d, i, "front_rank") == dcsv_num(&d, k, "front_rank"));
            assert_string_equal(dcsv_text(&d, i, "verdict"), dcsv_text(&d, k, "verdict"));
            copies++;
        }
    for (int i = 0; i < rows; i++)
        near += !strcmp(csv_table_text(d.t, i, jrole), "near");
    csv_table_free(d.t);
    if (!(copies > 0 && near > 0))
        fail_msg("%d pairs of copies, %d near rows", copies, near);
}

/* On the rig (2 s): the mount's damping reaches eps_PSD, not eps_DF or
 * eps_S; the other parameters not varied here. */
static void rig_parameter_reaches_eps_psd(void **state)
{
    (void)state;
    run_t r = run("doubt -c small.cfg --near 0 -j 2 -q --csv -o rig.csv --fixed-target "
                  "--set excitation.long_record_s=0 "
                  "--set model_uncertainty.friction_smoothing_velocity_low_m_per_s=0 "
                  "--set model_uncertainty.friction_smoothing_velocity_high_m_per_s=0 "
                  "--set model_uncertainty.coulomb_friction_low_N=0 "
                  "--set model_uncertainty.coulomb_friction_high_N=0 "
                  "--set model_uncertainty.check_open_pressure_low_bar=0 "
                  "--set model_uncertainty.check_full_pressure_low_bar=0 "
                  "--set model_uncertainty.check_open_pressure_high_bar=0 "
                  "--set model_uncertainty.check_full_pressure_high_bar=0 "
                  "--set model_uncertainty.bulk_modulus_low_Pa=0 "
                  "--set model_uncertainty.bulk_modulus_high_Pa=0 "
                  "--set model_uncertainty.gas_oil_mass_ratio_low=0 "
                  "--set model_uncertainty.gas_oil_mass_ratio_high=0");
    if (r.status)
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    dcsv_t d;
    dcsv_open(&d, "rig.csv");
    assert_int_equal(csv_table_rows(d.t) % 3, 0); /* nominal, low, high only */
    int nom = dcsv_row(&d, "nominal", "nominal", d29);
    int hi = dcsv_row(&d, "top_mount_damping", "high", d29);
    double e0 = dcsv_num(&d, nom, "eps_psd"), e1 = dcsv_num(&d, hi, "eps_psd");
    assert_true(isfinite(e0) && isfinite(e1));
    assert_true(fabs(e1 - e0) > 2 * dcsv_num(&d, nom, "eps_psd_se")); /* beyond the noise */
    assert_true(dcsv_num(&d, hi, "eps_df") == dcsv_num(&d, nom, "eps_df"));
    assert_true(dcsv_num(&d, hi, "eps_s") == dcsv_num(&d, nom, "eps_s"));
    assert_int_equal(dcsv_num(&d, hi, "value"), 600);
    csv_table_free(d.t);
}

/* Ctrl-C during the variants: said, exit 128 + SIGINT, no report (it was
 * a silent death by the default action). */
static void sigint_during_the_variants(void **state)
{
    (void)state;
    run_t r =
        run("--version >/dev/null; (%s doubt -c small.cfg -j 1 --set excitation.long_record_s=0 "
            "-o int.txt 2>int.err & pid=$!; for i in $(seq 600); do grep -q ' of 13 variants' "
            "int.err && break; sleep 0.1; done; kill -INT $pid; wait $pid; echo status=$?); "
            "cat int.err; ls int.txt 2>&1",
            bin);
    if (!strstr(r.out, "status=130") ||
        !strstr(r.out, "cancelled during the 13 variants of 5 designs: no report written") ||
        !strstr(r.out, "No such file"))
        fail_msg("%s", r.out);
    done(&r);
}

static void refusals(void **state)
{
    (void)state;
    run_t r = run("doubt -c small.cfg --no-psd --set model_uncertainty.coulomb_friction_low_N=70");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "coulomb_friction_low_N: 70 must not exceed "
                                  "coulomb_friction_high_N (60)"));
    done(&r);
    r = run("case check small.cfg --set model_uncertainty.top_mount_damping_high_Ns_per_m=2e6");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "allowed [0, 1e+06] N s/m"));
    done(&r);
    /* in the file: its line, and the range of the key it varies */
    r = run(
        "case check small.cfg && sed 's/bulk_modulus_low_Pa = 1.2e9;/bulk_modulus_low_Pa = 5.0;/' "
        "small.cfg > b1.cfg "
        "&& %s case check b1.cfg",
        bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "b1.cfg:"));
    assert_non_null(strstr(r.err, "model_uncertainty.bulk_modulus_low_Pa: value 5 is outside the "
                                  "range of fluid.bulk_modulus_Pa"));
    done(&r);
    r = run("case check small.cfg && sed "
            "'s/check_full_pressure_high_bar = 1.0;/check_full_pressure_high_bar = 0.3;/' "
            "small.cfg > b2.cfg && %s case check b2.cfg",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "b2.cfg:"));
    assert_non_null(strstr(r.err, "must exceed check_open_pressure_high_bar (0.5 bar)"));
    done(&r);
    r = run(
        "case check small.cfg && sed 's/coulomb_friction_low_N/coulomb_friction_lo_N/' small.cfg "
        "> b3.cfg && "
        "%s case check b3.cfg",
        bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "unknown key (did you mean 'coulomb_friction_low_N'?)"));
    done(&r);
    /* a case without the group varies nothing: refused, and it loads as before */
    r = run("case check small.cfg && sed '/^model_uncertainty/,/^};/d' small.cfg > none.cfg && "
            "%s case check none.cfg && "
            "%s doubt -c none.cfg --no-psd",
            bin, bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "varies no model parameter"));
    done(&r);
    r = run("doubt -c small.cfg --front nope/pareto.csv");
    assert_int_equal(r.status, 2);
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(moves_and_holds_quasi_static),
        cmocka_unit_test(front_file_as_enumeration),
        cmocka_unit_test(mount_copies_are_one_design_without_the_rig),
        cmocka_unit_test(rig_parameter_reaches_eps_psd),
        cmocka_unit_test(sigint_during_the_variants),
        cmocka_unit_test(refusals),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
