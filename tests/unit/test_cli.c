/* End-to-end tests of the shockopt binary: exit codes, stdout/stderr split,
 * reports, CSV, case subcommands, fit.
 * Over 600 lines: 34 end-to-end cases of one binary over the commands that
 * test_cli2.c and test_cli_plot.c do not take; they share the scratch
 * directory of cli_harness.h and the default case written once.
 */
#include "test_util.h"

#include "cli_harness.h"

#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static int setup(void **state)
{
    (void)state;
    return harness_open("cli");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

static void help_everywhere(void **state)
{
    (void)state;
    const char *cmds[] = {"--help",         "eval --help",     "curves --help",    "fit --help",
                          "case --help",    "psd --help",      "simulate --help",  "dyno --help",
                          "compare --help", "optimize --help", "enumerate --help", "rank --help"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        run_t r = run("%s", cmds[i]);
        assert_int_equal(r.status, 0);
        assert_non_null(strstr(r.out, "usage: shockopt"));
        done(&r);
    }
    run_t r = run("frobnicate");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "unknown command"));
    done(&r);
    r = run("eval --bogus");
    assert_int_equal(r.status, 2);
    done(&r);
}

static void eval_default_report(void **state)
{
    (void)state;
    run_t r = run("eval");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "design 19 = [3 7 3 4 1 8]"));
    assert_non_null(strstr(r.out, "12 of 12 points -- ok"));
    assert_non_null(strstr(r.out, "eps_DF ="));
    assert_non_null(strstr(r.out, "eps_S  ="));
    assert_non_null(strstr(r.out, "Critical stress: 1007.0 MPa, rebound valve"));
    assert_non_null(strstr(r.out, "FEASIBLE"));
    assert_string_equal(r.err, "");
    done(&r);
    r = run("eval --no-psd --design 2,7,4,8,1,8");
    assert_int_equal(r.status, 0); /* an infeasible design is a result, not an error */
    assert_non_null(strstr(r.out, "INFEASIBLE"));
    assert_non_null(strstr(r.out, "0 of 12 points -- VIOLATED"));
    done(&r);
}

static int count_lines_with(const char *s, const char *needle)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, needle)); p++)
        n++;
    return n;
}

static void eval_csv(void **state)
{
    (void)state;
    run_t r = run("eval --no-psd --csv --design 19");
    assert_int_equal(r.status, 0);
    assert_true(
        strncmp(body(r.out), "section,direction,velocity_m_per_s,quantity,value,unit,", 50) == 0);
    assert_int_equal(count_lines_with(r.out, "\nband,"), 12);
    assert_int_equal(count_lines_with(r.out, ",stress,"), 6);
    assert_non_null(strstr(r.out, "\nband,rebound,0.13,force,"));
    assert_non_null(strstr(r.out, "\nconstraint,,,feasible,1,"));
    /* --values with #19's physical values gives the same data */
    run_t v = run("eval --no-psd --csv --values h_c=0.2,n_c=7,h_r=0.2,n_r=4,s_F=0.1,s_x=0.8");
    assert_int_equal(v.status, 0);
    assert_string_equal(body(v.out), body(r.out));
    done(&v);
    done(&r);
}

static void eval_bad_input(void **state)
{
    (void)state;
    run_t r = run("eval --design 3,7,3,4,1,11");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "outside 1..10"));
    assert_string_equal(r.out, "");
    done(&r);
    r = run("eval --design 3,7,3");
    assert_int_equal(r.status, 2);
    done(&r);
    r = run("eval --values n_r=4.5");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "integer"));
    done(&r);
    r = run("eval -c missing.cfg");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "missing.cfg"));
    done(&r);
}

static void malformed_case_exit_2(void **state)
{
    (void)state;
    run_t r = run("case default | sed 's/poisson_ratio = 0.3;/poisson_ratio = 0.9;/' > bad.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    const char *cmds[] = {"case check bad.cfg", "eval -c bad.cfg", "curves -c bad.cfg",
                          "case show bad.cfg"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        r = run("%s", cmds[i]);
        assert_int_equal(r.status, 2);
        assert_non_null(strstr(r.err, "bad.cfg:"));
        assert_non_null(strstr(r.err, "disc.poisson_ratio"));
        assert_non_null(strstr(r.err, "allowed [0.01, 0.5)"));
        assert_string_equal(r.out, "");
        done(&r);
    }
}

static void case_commands(void **state)
{
    (void)state;
    run_t r = run("case default > paper.cfg && %s case check paper.cfg", bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "paper.cfg: ok"));
    done(&r);
    r = run("case default | %s case save - saved.cfg", bin); /* - is stdin, as for -c - */
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.err, "over itself"));
    done(&r);
    /* saved over itself: said, as its own comments go (found by review) */
    r = run("case default > self.cfg && %s case save self.cfg self.cfg --set "
            "damper.gas_pressure_bar=25",
            bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "save self.cfg over itself: its own comments are replaced"));
    done(&r);
    run_t a = run("eval --no-psd --csv"), b = run("eval --no-psd --csv -c saved.cfg");
    assert_int_equal(b.status, 0);
    assert_string_equal(body(a.out), body(b.out));
    done(&a);
    done(&b);
    r = run("case show");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "bulk_modulus_Pa"));
    assert_non_null(strstr(r.out, "bands.compression"));
    assert_non_null(strstr(r.out, "[3 7 3 4 1 8]"));
    done(&r);
    r = run("case check");
    assert_int_equal(r.status, 2);
    done(&r);
}

static void write_text(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* `case check` refuses what eval/psd would refuse after a simulation: no
 * Welch bin near an eq. 13 frequency, a missing or short target file; the
 * message names file:line:key. */
static void expect_check_refuses(const char *edit, const char *key, const char *message)
{
    run_t r = run("case default | sed '%s' > cross.cfg && grep -n '%s' cross.cfg | head -1 | "
                  "cut -d: -f1",
                  edit, strrchr(key, '.') + 1);
    assert_int_equal(r.status, 0);
    int line = atoi(r.out);
    assert_true(line > 0);
    done(&r);
    r = run("case check cross.cfg");
    char want[256];
    snprintf(want, sizeof want, "cross.cfg:%d: %s:", line, key);
    if (r.status != 2 || !strstr(r.err, want) || !strstr(r.err, message))
        fail_msg("%s: exit %d, expected '%s' and '%s' in: %s", edit, r.status, want, message,
                 r.err);
    done(&r);
}

static void case_check_cross_rules(void **state)
{
    (void)state;
    expect_check_refuses("s/sample_rate_Hz = 4096.0;/sample_rate_Hz = 65536.0;/",
                         "spectrum.segment_samples", "no spectrum bin within");
    expect_check_refuses("s/segment_samples = 2048;/segment_samples = 64;/",
                         "spectrum.segment_samples", "no spectrum bin within");
    expect_check_refuses("s/psd_target = \"baseline\";/psd_target = \"file\";/; "
                         "s/psd_target_file = \"\";/psd_target_file = \"nothere.csv\";/",
                         "objectives.psd_target_file", "nothere.csv");
    expect_check_refuses("s/psd_target = \"baseline\";/psd_target = \"file\";/; "
                         "s/psd_target_file = \"\";/psd_target_file = \"\\/dev\\/zero\";/",
                         "objectives.psd_target_file", "not a regular file");
    write_text("short.csv", "Hz,dB\n60,-20\n200,-30\n");
    expect_check_refuses("s/psd_target = \"baseline\";/psd_target = \"file\";/; "
                         "s/psd_target_file = \"\";/psd_target_file = \"short.csv\";/",
                         "objectives.psd_target_file", "does not cover");
    /* a target that covers the grid passes */
    write_text("target.csv", "Hz,dB\n60,-20\n500,-30\n");
    run_t r = run("case default | sed 's/psd_target = \"baseline\";/psd_target = \"file\";/; "
                  "s/psd_target_file = \"\";/psd_target_file = \"target.csv\";/' > ok.cfg && "
                  "%s case check ok.cfg",
                  bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
}

static void curves_csv(void **state)
{
    (void)state;
    run_t r = run("curves --design 19 --points 101 --vmax 2");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(body(r.out), "velocity_m_per_s,force_N,", 25) == 0);
    int rows = 0;
    double prev_f = -INFINITY;
    char *save = NULL;
    for (char *line = strtok_r((char *)body(r.out), "\n", &save); line;
         line = strtok_r(NULL, "\n", &save)) {
        if (rows++ == 0)
            continue;
        double v, f;
        assert_int_equal(sscanf(line, "%lf,%lf", &v, &f), 2);
        assert_true(f > prev_f);
        prev_f = f;
    }
    assert_int_equal(rows, 102);
    done(&r);
    r = run("curves --points 2");
    assert_int_equal(r.status, 2);
    done(&r);
}

static void fit_to_measured_csv(void **state)
{
    (void)state;
    /* a "measurement": the model's own rebound curve, then fit from a detuned case */
    run_t r = run("curves --design 19 --points 21 --vmax 1.6 | awk -F, 'NR>1 && $1>0.05 "
                  "{print $1\",\"$2}' > measured.csv");
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("case default | sed '0,/port_area_mm2 = 76.33012;/s//port_area_mm2 = 95.0;/' > "
            "detuned.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("fit -c detuned.cfg --direction rebound --target measured.csv --params port_area "
            "-o fitted.cfg");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "port_area     free"));
    assert_non_null(strstr(r.out, "wrote fitted.cfg"));
    double rms = -1;
    const char *p = strstr(r.out, "rms ");
    assert_non_null(p);
    sscanf(p, "rms %lf", &rms);
    assert_true(rms >= 0 && rms < 0.01);
    done(&r);
    r = run("case show fitted.cfg | grep port_area_mm2 | head -1");
    assert_int_equal(r.status, 0);
    double area = 0;
    p = strstr(r.out, "port_area_mm2");
    assert_non_null(p);
    sscanf(p, "port_area_mm2 %lf", &area);
    assert_close(area, 76.33012, 1e-4, 0);
    done(&r);
    /* targets no geometry reaches: the iteration limit, values on their
     * bounds said, exit 1 and no -o written (found by review: exit 0, the
     * case written with the bleed area at its upper bound) */
    r = run("--version >/dev/null; printf 'velocity_m_per_s,force_N\n0.1,5\n0.5,6\n1.0,7\n"
            "1.5,10000\n' > wild.csv && %s fit --direction rebound --design 19 --target wild.csv "
            "-o wild.cfg; echo rc=$?; test -e wild.cfg && echo written",
            bin);
    if (!strstr(r.out, "rc=1") || strstr(r.out, "written\n") ||
        !strstr(r.out, "(at its bound: the targets want beyond it)") ||
        !strstr(r.err, "no convergence in 200 iterations") ||
        !strstr(r.err, "nothing written to wild.cfg"))
        fail_msg("%s%s", r.out, r.err);
    done(&r);
    r = run("fit --direction sideways");
    assert_int_equal(r.status, 2);
    done(&r);
    r = run("fit --direction rebound --params diameter");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "unknown parameter 'diameter'"));
    done(&r);
}

/* a short-record case for the rig commands */
static void write_short_case(void)
{
    run_t r = run("case default | sed 's/record_s = 2.0;/record_s = 1.5;/' > short.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
}

static void psd_and_eval_psd(void **state)
{
    (void)state;
    write_short_case();
    run_t r = run("psd -c short.cfg --design 19");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(body(r.out), "frequency_Hz,level_dB,target_dB\n70,", 35) == 0);
    assert_int_equal(count_lines_with(body(r.out), "\n"), 35);
    assert_non_null(strstr(r.err, "eps_PSD = "));
    done(&r);
    r = run("eval -c short.cfg --design 19");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "eps_PSD = "));
    assert_non_null(strstr(r.out, "solver: 2 s simulated"));
    assert_non_null(strstr(r.out, "right-hand sides"));
    done(&r);
    r = run("psd -c short.cfg --full --design 19");
    assert_int_equal(r.status, 0);
    assert_int_equal(count_lines_with(body(r.out), "\n"), 1026);
    done(&r);
}

/* The rig's test as carried out: said for the design's run and the target's
 * by psd, in eval's report and JSON, and a run's log warns when the target
 * itself is no test as asked (a 20 bar supply cannot push the baseline). */
static void rig_tracking_said(void **state)
{
    (void)state;
    write_short_case();
    run_t r = run("psd -c short.cfg --design 19");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "rig, the design's run: amplitude "));
    assert_non_null(strstr(r.err, "rig, the target's (baseline's) run: amplitude "));
    assert_null(strstr(r.err, "warning"));
    done(&r);
    r = run("psd -c short.cfg --design 19 --set rig.supply_pressure_bar=20");
    assert_int_equal(r.status, 0); /* a warning: the spectrum is there, of another test */
    assert_non_null(
        strstr(r.err, "psd: warning: the design's run: the rig did not carry out its command"));
    assert_non_null(strstr(r.err, "psd: warning: the target's (baseline's) run: the rig did not"));
    done(&r);
    r = run("eval -c short.cfg --design 19 --json");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\"rig_test_as_asked\": true"));
    done(&r);
    r = run("eval -c short.cfg --design 19 --json --set rig.supply_pressure_bar=20");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\"rig_test_as_asked\": false"));
    assert_non_null(strstr(r.err, "warning: PSD target (baseline design 14): the rig did not"));
    done(&r);
    /* side by side: the table has no rig lines, so each design's warning
     * goes to stderr (found by review: hidden) */
    r = run("eval -c short.cfg --design 19 --design 3 --set rig.supply_pressure_bar=20");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "warning: design 19: the rig did not carry out its command"));
    assert_non_null(strstr(r.err, "warning: design 3: the rig did not carry out its command"));
    done(&r);
    r = run("eval -c short.cfg --design 19 --set rig.supply_pressure_bar=20");
    assert_non_null(strstr(r.out, "  rig test: amplitude -"));
    assert_non_null(strstr(r.out, "  WARNING: the rig did not carry out its command"));
    done(&r);
    r = run("optimize -c short.cfg --set rig.supply_pressure_bar=20 --pop 4 --gens 1 "
            "--set excitation.long_record_s=0 --set optimizer.seed_weighted_sum=false --out tw "
            ">/dev/null 2>&1; grep '^warning' tw/run.log");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "warning: PSD target (baseline design 14): the rig did not carry "
                                  "out its command: amplitude -"));
    done(&r);
}

/* A listed stack's other entries count among the discs, the preferences'
 * design count said beside (found by review: "11 discs in all" of a stack
 * that lists 3 more). */
static void listed_stack_discs_counted(void **state)
{
    (void)state;
    run_t r = run("case default | sed '0,/{ design = true; }              #/s//{ design = "
                  "true; }, { diameter_mm = 20.0; thickness_mm = 0.1; count = 2; }, { "
                  "diameter_mm = 18.0; thickness_mm = 0.2; count = 1; } #/' > tap.cfg && %s eval "
                  "-c tap.cfg --no-psd --design 19",
                  bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "  14 discs in all (the design's 11, the stacks' other entries "
                                  "3), 2 distinct thicknesses (the preferences count the "
                                  "design's: 11 and 1)\n"));
    done(&r);
    r = run("eval --no-psd --design 19");
    assert_non_null(strstr(r.out, "\n  11 discs in all, 1 distinct thickness\n"));
    done(&r);
    /* side by side the same count (it was the design's 11) */
    r = run("eval -c tap.cfg --no-psd --design 19 --design 3 | grep '^discs in all ' | tr -s ' '");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "discs in all - 14 15 1\n");
    done(&r);
}

static void solver_failure_exit_1(void **state)
{
    (void)state;
    run_t r = run("case default | sed -e 's/record_s = 2.0;/record_s = 1.5;/' -e "
                  "'s/max_steps = 200000;/max_steps = 2;/' > fail.cfg");
    done(&r);
    r = run("eval -c fail.cfg");
    assert_int_equal(r.status, 1);
    assert_non_null(strstr(r.err, "CV_TOO_MUCH_WORK"));
    /* the quasi-static part of the report is still there */
    assert_non_null(strstr(r.out, "eps_DF ="));
    assert_non_null(strstr(r.out, "eps_PSD: FAILED"));
    done(&r);
    r = run("simulate -c fail.cfg --out never.csv");
    assert_int_equal(r.status, 1);
    done(&r);
}

static void simulate_and_dyno(void **state)
{
    (void)state;
    write_short_case();
    run_t r =
        run("simulate -c short.cfg --design 14 --out run.csv && grep -v '^#' run.csv | head -1 "
            "&& grep -vc '^#' run.csv");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "time_s,command_m,actuator_m,extension_m,rod_acceleration"));
    assert_non_null(strstr(r.out, "\n8194\n")); /* 0..2 s at 4096 Hz, + header */
    assert_non_null(strstr(r.err, "steps"));
    done(&r);
    r = run("dyno --design 19 --loops loops.csv");
    assert_int_equal(r.status, 0);
    assert_int_equal(count_lines_with(body(r.out), "\n"), 7);
    /* rebound force at 0.13 m/s near the quasi-static one */
    double v, fr, qr, fc, qc;
    const char *p = strchr(body(r.out), '\n') + 1;
    assert_int_equal(sscanf(p, "%lf,%lf,%lf,%lf,%lf", &v, &fr, &qr, &fc, &qc), 5);
    assert_close(fr, qr, 0.05, 0);
    assert_close(fc, qc, 0.05, 0);
    done(&r);
    r = run("dyno --stroke-mm 190 --design 19");
    assert_int_equal(r.status, 1);
    assert_non_null(strstr(r.err, "exceeds the damper's travel"));
    done(&r);
    /* the gas holds the cavitation floor: without any the dyno's solve
     * failed at 5 bar (found by review), so the least zeta is a trace that
     * still stands for degassed oil */
    r = run("dyno --cycles 2 --set damper.gas_pressure_bar=5 --set fluid.gas_oil_mass_ratio=0");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "fluid.gas_oil_mass_ratio: value 0 is out of range (allowed "
                                  "[1e-15, 0.01])"));
    done(&r);
    r = run("dyno --cycles 2 --set damper.gas_pressure_bar=5 --set fluid.gas_oil_mass_ratio=1e-15");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "cavitation: compression from"));
    assert_null(strstr(r.err, "CVODE"));
    done(&r);
}

static void compare_fit_and_correlation(void **state)
{
    (void)state;
    write_short_case();
    /* a "measured" spectrum that is the model's own output: 100 % fit, correlation 1 */
    run_t r = run("psd -c short.cfg --design 19 2>/dev/null | cut -d, -f1,2 > own.csv && %s "
                  "compare -c short.cfg --design 19 --measured own.csv",
                  bin);
    assert_int_equal(r.status, 0);
    /* the summary goes to stderr: stdout stays one CSV */
    assert_non_null(strstr(r.err, "fit 100.0000 %, correlation 1.000000, rms error 0 dB"));
    assert_null(strstr(body(r.out), "#"));
    done(&r);
    /* shifted by +1 dB: every error is -1 dB, correlation still 1 */
    r = run(
        "--version >/dev/null && awk -F, '/^#/ || !h++ {print; next} {printf \"%%s,%%.17g\\n\", "
        "$1, $2 + 1}' own.csv > shifted.csv && %s compare -c short.cfg --design 19 --measured "
        "shifted.csv",
        bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "correlation 1.000000, rms error 1 dB"));
    assert_non_null(strstr(r.out, "\n70,"));
    assert_non_null(strstr(r.out, ",-1,"));
    done(&r);
    /* force-velocity: the model's own curve, then 10 % above it */
    r = run(
        "curves --design 19 --points 11 --vmax 1.5 | awk -F, -v OFS=, '!/^#/ && h++ && $1 != "
        "0 {print $1, $2}' > fv.csv && awk -F, '{printf \"%%s,%%.17g\\n\", $1, 1.1 * $2}' fv.csv "
        "> fv10.csv && %s compare --kind force --design 19 --measured fv.csv && %s compare "
        "--kind force --design 19 --measured fv10.csv",
        bin, bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "fit 100.0000 %, correlation 1.000000"));
    assert_non_null(strstr(r.out, ",-9.0909090")); /* model 1/1.1 of measured: -9.09 % */
    done(&r);
    r = run("compare --measured nothing.csv");
    assert_int_equal(r.status, 2);
    done(&r);
    /* one row, or constant values: no fit and no correlation, refused */
    write_text("one.csv", "velocity_m_per_s,force_N\n0.5,800\n");
    write_text("flat.csv", "velocity_m_per_s,force_N\n0.2,800\n0.5,800\n1.0,800\n");
    write_text("same_v.csv", "velocity_m_per_s,force_N\n0.5,700\n0.5,800\n");
    const char *bad[][2] = {{"one.csv", "one row"},
                            {"flat.csv", "every measured value is equal"},
                            {"same_v.csv", "no correlation"}};
    for (int i = 0; i < 3; i++) {
        r = run("compare --kind force --design 19 --measured %s", bad[i][0]);
        if (r.status != 2 || !strstr(r.err, bad[i][0]) || !strstr(r.err, bad[i][1]) ||
            strstr(r.out, "nan") || strstr(r.out, "inf"))
            fail_msg("%s: exit %d: %s%s", bad[i][0], r.status, r.out, r.err);
        done(&r);
    }
}

static void optimize_outputs_and_threads(void **state)
{
    (void)state;
    run_t r = run("optimize --no-psd --pop 24 --gens 8 --threads 1 --out o1");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "generation limit after generation 8"));
    done(&r);
    r = run("optimize --no-psd --pop 24 --gens 8 --threads 2 --out o2 && cmp o1/pareto.csv "
            "o2/pareto.csv && cmp o1/evaluations.csv o2/evaluations.csv && %s optimize --no-psd "
            "--pop 24 --gens 8 --threads 4 --out o4 2>/dev/null && cmp o1/pareto.csv o4/pareto.csv "
            "&& cmp o1/evaluations.csv o4/evaluations.csv && grep -v '^#' o1/pareto.csv | head -1",
            bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "rank,score,minkowski,x1,x2,x3,x4,x5,x6,"));
    done(&r);
    /* result.cfg is a case: eval reads it and starts from the optimum */
    r = run("eval --no-psd -c o1/result.cfg");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "design optimum"));
    done(&r);
}

static void enumerate_and_rank(void **state)
{
    (void)state;
    /* a small space: the rebound stack alone varies */
    run_t r = run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
                  "compression_thickness_mm = [0.20];/' -e 's/compression_discs = \\[.*\\];/"
                  "compression_discs = [7];/' -e 's/top_mount_force_factor = \\[.*\\];/"
                  "top_mount_force_factor = [0.1];/' -e 's/top_mount_displacement_factor = "
                  "\\[.*\\];/top_mount_displacement_factor = [0.8];/' -e "
                  "'s/levels = \\[[0-9, ]*\\];/levels = [1, 1, 3, 4, 1, 1];/' > small.cfg && "
                  "%s case check small.cfg",
                  bin);
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("enumerate -c small.cfg --no-psd --out en && grep -vc '^#' en/evaluations.csv && cat "
            "en/pareto.csv");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "51\n")); /* 5 x 10 designs + header */
    /* #19's rebound stack (4 x 0.2 mm) is on the exact front */
    assert_non_null(strstr(r.out, "\n1,"));
    assert_non_null(strstr(r.out, ",1,1,3,4,1,1,0.2,7,0.2,4,0.1,0.8,"));
    assert_non_null(strstr(r.err, "50 designs evaluated"));
    done(&r);
    r = run("rank en/pareto.csv -c small.cfg --c inf --ref utopia --no-normalize --weights 0,0,0");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(body(r.out), "rank,score,minkowski,", 21) == 0);
    /* Chebyshev distance from the origin, no preferences: the score is max(eps), which
     * the 9 x 0.15 mm stack minimizes with its lower eps_S */
    double score, dist;
    const char *p = strchr(body(r.out), '\n') + 1;
    assert_int_equal(sscanf(p, "1,%lf,%lf,", &score, &dist), 2);
    assert_close(score, dist, 1e-12, 0);
    /* (its eps_S is the compression stack's, at 875 MPa with c_sigma fitted per valve) */
    assert_close(dist, 7.5034381457349184, 1e-9, 0);
    done(&r);
    /* the weighted sum (eq. 2): all weight on eps_DF puts #19's stack first */
    r = run("rank en/pareto.csv -c small.cfg --weighted-sum 1,0 --no-normalize");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(body(r.out), "rank,weighted_sum,x1,", 21) == 0);
    /* (the junction and port solved in sequence: eps_DF moved by 2.6e-10, towards
     * a bisection of the forward network to machine precision) */
    assert_non_null(strstr(r.out, "\n1,0.00138123778864"));
    assert_non_null(strstr(r.out, ",1,1,3,4,1,1,0.0013812377886420"));
    done(&r);
    r = run("rank en/pareto.csv --ref 1,2,3,4");
    assert_int_equal(r.status, 2);
    done(&r);
    r = run("rank nothing.csv");
    assert_int_equal(r.status, 2);
    done(&r);
    /* a NaN (or inf) objective is refused with file:line, never ranked first */
    const char *bad[] = {"nan", "inf", "-nan"};
    for (int i = 0; i < 3; i++) {
        r = run("--version >/dev/null && grep -v '^#' en/pareto.csv | awk -F, -v OFS=, 'NR == 3 "
                "{ $16 = \"%s\" } { print }' > bad.csv && "
                "%s rank bad.csv -c small.cfg",
                bad[i], bin);
        if (r.status != 2 || !strstr(r.err, "bad.csv:3") || !strstr(r.err, "eps_df"))
            fail_msg("%s: exit %d: %s", bad[i], r.status, r.err);
        done(&r);
    }
}

/* An output directory that cannot be written is refused before anything is
 * computed, naming the file and the reason; --resume never creates one. */
static void output_dir_checked_first(void **state)
{
    (void)state;
    /* /proc/self exists and no one (root included) can create files in it */
    const char *runs[] = {"optimize --no-psd --pop 8 --gens 2 --out /proc/self",
                          "enumerate --no-psd --out /proc/self"};
    for (int i = 0; i < 2; i++) {
        run_t r = run("%s", runs[i]);
        if (r.status != 2 || !strstr(r.err, "cannot write /proc/self/pareto.csv") ||
            strstr(r.err, "gen ") || strstr(r.err, "seeding") || strstr(r.err, "evaluated"))
            fail_msg("%s: exit %d: %s", runs[i], r.status, r.err);
        done(&r);
    }
    if (geteuid() != 0) { /* permissions bind only non-root users */
        run_t r = run("mkdir -p ro && chmod 555 ro && %s enumerate --no-psd --out ro", bin);
        assert_int_equal(r.status, 2);
        assert_non_null(strstr(r.err, "ro/pareto.csv"));
        assert_non_null(strstr(r.err, "Permission denied"));
        done(&r);
    }
    run_t r = run("optimize --no-psd --resume never-made");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "never-made"));
    assert_non_null(strstr(r.err, "nothing to resume"));
    done(&r);
    char path[512];
    snprintf(path, sizeof path, "%s/never-made", dir);
    assert_int_not_equal(access(path, F_OK), 0);
}

static void optimize_sigint_keeps_results(void **state)
{
    (void)state;
    /* no stall stop: the run must still go at 2 s (it stalls at ~100 in ~1 s) */
    run_t r = run("--version >/dev/null; timeout --preserve-status -s INT 2 %s optimize --no-psd "
                  "--pop 100 --gens 100000 --threads 2 --set optimizer.stall_generations=100000 "
                  "--out big; echo status=$?; tail -c 400 big/run.log",
                  bin);
    /* a clean stop (results written, "stopped" logged), exit 128 + SIGINT */
    assert_non_null(strstr(r.out, "status=130"));
    assert_non_null(strstr(r.out, "stopped: cancelled"));
    done(&r);
    r = run("case check big/result.cfg && test -s big/pareto.csv && test -s big/evaluations.csv "
            "&& test -s big/checkpoint.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    /* the checkpoint resumes: SIGINT once the resumed run reports a
     * generation (a background job of sh starts with SIGINT ignored, and the
     * set-up that reads the checkpoint, before the handler, took more than a
     * fixed second under ASan) */
    r = run("optimize --no-psd --pop 100 --gens 100000 --threads 2 --resume big & pid=$!; "
            "n0=$(grep -c '^gen ' big/run.log); i=0; "
            "while [ $(grep -c '^gen ' big/run.log) -le $n0 ] && [ $i -lt 1200 ]; do sleep 0.1; "
            "i=$((i+1)); done; kill -INT $pid; wait $pid; echo status=$?");
    assert_non_null(strstr(r.out, "status=130"));
    assert_non_null(strstr(r.err, "cancelled after generation"));
    done(&r);
}

static void enumerate_refines_the_front(void **state)
{
    (void)state;
    /* the rebound stack alone varies (as in enumerate_and_rank), with eps_PSD:
     * screened at 2 s, contenders re-run at 4 s */
    run_t r =
        run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
            "compression_thickness_mm = [0.20];/' -e 's/compression_discs = \\[.*\\];/"
            "compression_discs = [7];/' -e 's/top_mount_force_factor = \\[.*\\];/"
            "top_mount_force_factor = [0.1];/' -e 's/top_mount_displacement_factor = "
            "\\[.*\\];/top_mount_displacement_factor = [0.8];/' -e "
            "'s/levels = \\[[0-9, ]*\\];/levels = [1, 1, 3, 4, 1, 1];/' -e "
            "'s/long_record_s = [0-9.]*;/long_record_s = 4.0;/' > mf.cfg && "
            "%s enumerate -c mf.cfg --threads 2 --out mf && grep -v '^#' mf/evaluations.csv | "
            "head -1 && "
            "cat mf/pareto.csv",
            bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_non_null(strstr(r.err, "refine: "));
    assert_non_null(strstr(r.err, "re-evaluated at 4 s"));
    assert_non_null(strstr(r.out, ",eps_psd_se,eps_psd_long,eps_psd_long_se,feasible,status\n"));
    /* + the paired comparison with rank 1 (item 7) and the travel (item 4) of issue 21 */
    assert_non_null(strstr(r.out, "psd_excess,eps_psd_se,psd_record_s,eps_psd_vs_rank1,"
                                  "eps_psd_vs_rank1_se,travel_excess,mount_travel_mm\n"));
    /* the front's eps_PSD is the 4 s record's: rank 1's psd_record_s, then its 0 and 0 */
    assert_non_null(strstr(r.out, ",4,0,0,"));
    done(&r);
    /* a long record that does not exceed the short one is refused by case check */
    r = run("--version >/dev/null; sed 's/long_record_s = 4.0;/long_record_s = 1.0;/' mf.cfg > "
            "mf1.cfg && "
            "%s case check mf1.cfg",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "excitation.long_record_s: must exceed record_s"));
    done(&r);
}

static void set_on_runs(void **state)
{
    (void)state;
    /* optimize, enumerate and robust take --set, checked as a case file is */
    run_t r = run("optimize --no-psd --set optimizer.population=2 --out setrun");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "optimizer.population"));
    assert_non_null(strstr(r.err, "4..50000"));
    done(&r);
    r = run("enumerate --no-psd --set design_space.nope=1 --out setrun");
    assert_int_equal(r.status, 2);
    done(&r);
    r = run("robust --design 19 --samples 100 --set tolerances.disc_thickness_um=0 "
            "--set tolerances.preload_um=0 --set tolerances.port_area_pct=0 "
            "--set tolerances.bleed_area_pct=0 --set tolerances.outer_radius_um=0 "
            "--set tolerances.clamp_radius_um=0 --set tolerances.gas_pressure_bar=0");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "yield 100.0 % +- 0.0 %")); /* no scatter: #19 always in */
    done(&r);
}

static void robust_and_sensitivity(void **state)
{
    (void)state;
    run_t a = run("robust --design 19 --samples 400 --threads 1 --csv");
    assert_int_equal(a.status, 0);
    assert_non_null(strstr(a.out, "direction,velocity_m_per_s,min_N,max_N,f_p5_N"));
    assert_non_null(strstr(a.out, "# yield "));
    /* the summary in the data too (a '#' line is dropped by CSV readers),
     * the same on every row and as the '#' line says it */
    assert_non_null(strstr(a.out, ",p_out,yield,yield_se,yield_lo95,yield_hi95,stress_p95_MPa,"
                                  "life_p5_cycles,samples,failed\n"));
    {
        const char *hy = strstr(a.out, "# yield ");
        double yh = -1, yr = -2;
        assert_int_equal(sscanf(hy, "# yield %lf,", &yh), 1);
        const char *row = strstr(a.out, "\nrebound,");
        assert_non_null(row);
        const char *p = row + 1;
        for (int k = 0; k < 8; k++)
            p = strchr(p, ',') + 1;
        assert_int_equal(sscanf(p, "%lf,", &yr), 1);
        assert_true(yr == yh && yr > 0 && yr <= 1);
        assert_non_null(strstr(a.out, ",400,0\n")); /* samples, failed */
    }
    run_t b = run("robust --design 19 --samples 400 --threads 2 --csv");
    assert_int_equal(b.status, 0);
    assert_string_equal(a.out, b.out); /* threads give identical results */
    done(&b);
    done(&a);
    run_t t = run("robust --design 19 --samples 400");
    assert_int_equal(t.status, 0);
    assert_non_null(strstr(t.out, "yield"));
    assert_non_null(strstr(t.out, "<- worst"));
    done(&t);
    run_t bad = run("robust --samples 3");
    assert_int_equal(bad.status, 2);
    assert_non_null(strstr(bad.err, "--samples '3' must be an integer in 16..100000000"));
    done(&bad);
    run_t s = run("sensitivity --design 19 --samples 64 --boot 20 --csv");
    assert_int_equal(s.status, 0);
    assert_non_null(strstr(s.out, "output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,elasticity"));
    assert_non_null(strstr(s.out, "eps_df,rebound.disc_thickness,"));
    assert_non_null(strstr(s.out, "F_compression@1.57,gas_pressure,"));
    done(&s);
}

/* issue 13: no terminal, an option before the command: a message, exit 2 */
static void tui_needs_terminal(void **state)
{
    (void)state;
    const char *runs[] = {"tui", "--ascii", "-c x.cfg eval", "tui -c x.cfg"};
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        run_t r = run("%s", runs[i]); /* stdin is /dev/null: the old code spun forever */
        if (r.status != 2 || !strstr(r.err, "shockopt") || r.out[0])
            fail_msg("%s: exit %d: %s", runs[i], r.status, r.err);
        done(&r);
    }
    run_t r = run("-c x.cfg eval");
    assert_non_null(strstr(r.err, "options go after the command: shockopt eval"));
    done(&r);
    r = run("tui");
    assert_non_null(strstr(r.err, "must be a terminal"));
    done(&r);
}

/* a failed write fails the command and names the file */
static void write_errors_exit_1(void **state)
{
    (void)state;
    const char *runs[][2] = {{"curves >/dev/full", "standard output"},
                             {"eval --no-psd >/dev/full", "standard output"},
                             {"eval --no-psd -o /dev/full", "/dev/full"},
                             {"case default >/dev/full", "standard output"},
                             {"curves -o /dev/full", "/dev/full"},
                             {"dyno --cycles 2 --out /dev/full", "/dev/full"},
                             {"--help >/dev/full", "standard output"}};
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        run_t r = run("%s", runs[i][0]);
        if (r.status != 1 || !strstr(r.err, runs[i][1]) || !strstr(r.err, "write error"))
            fail_msg("%s: exit %d: %s", runs[i][0], r.status, r.err);
        done(&r);
    }
    /* rank: a front to rank first */
    run_t r = run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
                  "compression_thickness_mm = [0.20];/' -e 's/compression_discs = \\[.*\\];/"
                  "compression_discs = [7];/' -e 's/top_mount_force_factor = \\[.*\\];/"
                  "top_mount_force_factor = [0.1];/' -e 's/top_mount_displacement_factor = "
                  "\\[.*\\];/top_mount_displacement_factor = [0.8];/' -e "
                  "'s/levels = \\[[0-9, ]*\\];/levels = [1, 1, 3, 4, 1, 1];/' > wsmall.cfg && "
                  "%s enumerate -c wsmall.cfg --no-psd --out wen 2>/dev/null && %s rank "
                  "wen/pareto.csv -c wsmall.cfg > /dev/full",
                  bin, bin);
    assert_int_equal(r.status, 1);
    assert_non_null(strstr(r.err, "shockopt rank: standard output: write error"));
    done(&r);
}

/* options a command does not use are refused, not ignored */
static void options_have_effect_or_refused(void **state)
{
    (void)state;
    const char *runs[][2] = {{"simulate --stroke-mm 10", "--stroke-mm is not an option"},
                             {"psd --loops l.csv", "--loops is not an option"},
                             {"psd --measured m.csv", "unrecognized option '--measured'"},
                             {"eval --bogus", "unrecognized option '--bogus'"},
                             {"curves --points 2", "--points '2' must be in"}};
    for (size_t i = 0; i < sizeof runs / sizeof runs[0]; i++) {
        run_t r = run("%s", runs[i][0]);
        char sub[64];
        snprintf(sub, sizeof sub, "shockopt %.*s: ", (int)strcspn(runs[i][0], " "), runs[i][0]);
        if (r.status != 2 || !strstr(r.err, runs[i][1]) || !strstr(r.err, sub) ||
            !strstr(r.err, "Try 'shockopt ") || strstr(r.err, "usage:"))
            fail_msg("%s: exit %d: %s", runs[i][0], r.status, r.err);
        done(&r);
    }
    /* compare --out writes the CSV there */
    run_t r =
        run("curves --points 11 --vmax 1.5 > cmp.csv && %s compare --measured cmp.csv "
            "--out cmpout.csv && grep -v '^#' cmpout.csv | head -1 && grep -vc '^#' cmpout.csv",
            bin);
    assert_int_equal(r.status, 0);
    assert_non_null(
        strstr(r.out, "velocity_m_per_s,measured_N,model_N,error_N,deviation_pct\n12\n"));
    assert_non_null(strstr(r.err, "fit 100.0000 %"));
    done(&r);
    /* the deviation is of the magnitudes, as eval's (D7): a compression
     * force 1 % weaker measured is the model +1 %, not -1 % (found by review) */
    r = run("--version >/dev/null; printf 'velocity_m_per_s,force_N\n-1.0,-%%s\n1.0,%%s\n' "
            "$(%s curves --points 3 --vmax 1.0 | awk -F, '$1==\"-1\" {printf \"%%.6f\", "
            "-$2 / 1.01} $1==\"1\" {printf \" %%.6f\", $2 / 1.01}') > m3.csv && %s compare "
            "--measured m3.csv | grep -v '^#'",
            bin, bin);
    assert_int_equal(r.status, 0);
    double v[2], meas[2], mod[2], err[2], dev[2];
    const char *line = strchr(r.out, '\n') + 1;
    for (int k = 0; k < 2; k++) {
        assert_int_equal(
            sscanf(line, "%lf,%lf,%lf,%lf,%lf", &v[k], &meas[k], &mod[k], &err[k], &dev[k]), 5);
        line = strchr(line, '\n') + 1;
    }
    assert_true(v[0] == -1.0 && meas[0] < 0 && mod[0] < 0 && err[0] < 0); /* signed N */
    assert_close(dev[0], 1.0, 1e-4, 0);
    assert_close(dev[1], 1.0, 1e-4, 0);
    done(&r);
}

/* help SUB, -V/--version everywhere, -o/--out, -c - */
static void help_version_out_stdin(void **state)
{
    (void)state;
    run_t a = run("help eval"), b = run("eval --help");
    assert_int_equal(a.status, 0);
    assert_string_equal(a.out, b.out);
    assert_non_null(strstr(a.out, "usage: shockopt eval"));
    done(&a);
    done(&b);
    const char *v[] = {"-V", "--version", "eval --version", "curves -V", "optimize --version"};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        run_t r = run("%s", v[i]);
        if (r.status != 0 || strncmp(r.out, "shockopt ", 9))
            fail_msg("%s: exit %d: %s", v[i], r.status, r.out);
        done(&r);
    }
    run_t r =
        run("case default | sed 's/record_s = 2.0;/record_s = 1.5;/' | %s eval --no-psd "
            "--csv -c - -o stdin.csv && %s eval --no-psd --csv --out file.csv && grep -v '^#' "
            "stdin.csv > stdin.body && grep -v '^#' file.csv > file.body && cmp stdin.body "
            "file.body && %s fit --direction rebound --out fitted2.cfg && test -s "
            "fitted2.cfg",
            bin, bin, bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    r = run("case default | sed 's/poisson_ratio = 0.3;/poisson_ratio = 0.9;/' | %s eval -c -",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "<stdin>:"));
    assert_non_null(strstr(r.err, "disc.poisson_ratio"));
    done(&r);
    /* and the file's rules: a NUL byte, more than the file cap (found by
     * review: both were taken from standard input, refused from a file) */
    r = run("case default > nul.cfg && printf 'x\\000y' >> nul.cfg && %s eval --no-psd -c - "
            "< nul.cfg",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "standard input: not a text file (contains a NUL byte)"));
    done(&r);
    r = run("case default > big.cfg && head -c 1500000 /dev/zero | tr '\\000' '#' >> big.cfg "
            "&& %s eval --no-psd -c - < big.cfg",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "standard input: larger than 1048576 bytes"));
    done(&r);
}

/* names the case's designs; the printed form "3 7 3 4 1 8" is accepted */
static void design_names_and_blanks(void **state)
{
    (void)state;
    run_t r = run("eval --no-psd --design nineteen");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "shockopt eval: --design 'nineteen'"));
    assert_non_null(strstr(r.err, "its designs: 19, 3, 14"));
    done(&r);
    run_t a = run("eval --no-psd --csv --design '3 7 3 4 1 8'"),
          b = run("eval --no-psd --csv --design '[3 7 3 4 1 8]'"),
          c = run("eval --no-psd --csv --design 19");
    assert_int_equal(a.status, 0);
    assert_string_equal(body(a.out), body(c.out));
    assert_string_equal(body(b.out), body(c.out));
    done(&a);
    done(&b);
    done(&c);
}

/* shortest round-trip numbers: no 30.000000000000004, -0.04999999999999982, -0 */
static void numbers_shortest(void **state)
{
    (void)state;
    run_t r = run("curves --points 201");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\n-0.05,"));
    assert_non_null(strstr(r.out, "\n0,0,0,0,0,0,0,30,30\n"));
    assert_null(strstr(r.out, "e-13"));
    assert_null(strstr(r.out, ",-0,"));
    /* the grid velocities (step 0.025) print as typed: at most "-0.175" */
    int rows = 0;
    for (const char *line = strchr(body(r.out), '\n'); line && line[1];
         line = strchr(line + 1, '\n')) {
        size_t len = strcspn(line + 1, ",");
        if (len > 6)
            fail_msg("velocity '%.*s'", (int)len, line + 1);
        rows++;
    }
    assert_int_equal(rows, 201);
    done(&r);
}

/* measured files by header name, --columns, decimal comma, signed fit */
static void measured_by_header(void **state)
{
    (void)state;
    /* force first, velocity second: read by name, a perfect fit */
    run_t r =
        run("curves --points 11 --vmax 1.5 | grep -v '^#' | awk -F, -v OFS=, '{print $2, $1}' > "
            "swapped.csv && %s compare --measured swapped.csv",
            bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "force-velocity, 11 points): fit 100.0000 %"));
    done(&r);
    /* other names, mapped */
    write_text("named.csv", "speed,load\n0.13,199.5\n0.52,449.8\n1.05,788.3\n");
    r = run("compare --measured named.csv");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "named.csv"));
    assert_non_null(strstr(r.err, "--columns"));
    done(&r);
    write_text("named2.csv", "spd,load\n0.13,199.5\n0.52,449.8\n1.05,788.3\n");
    r = run("compare --kind force --measured named2.csv --columns v=spd,F=load");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "3 points): fit 99.9"));
    done(&r);
    /* a dyno loops file: velocity and force by name, not frequency as force */
    r = run("dyno --cycles 2 --loops loops2.csv >/dev/null && %s compare --measured loops2.csv",
            bin);
    assert_int_equal(r.status, 0);
    double fit = -1e9;
    const char *p = strstr(r.err, "fit ");
    assert_non_null(p);
    sscanf(p, "fit %lf", &fit);
    assert_true(fit > 90);
    done(&r);
    /* decimal comma with semicolons */
    write_text("comma.csv", "velocity_m_per_s;force_N\n0,13;199,49463505752266\n"
                            "0,52;449,8\n1,05;788,3\n");
    r = run("compare --measured comma.csv --decimal-comma");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\n0.13,199.49463505752266,"));
    done(&r);
    /* and the reader's checks first (found by review: a FIFO hung, a
     * directory said nothing, a file past the cap was read cut) */
    char fifo[512];
    snprintf(fifo, sizeof fifo, "%s/comma.fifo", dir);
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0644), 0); /* a hang would end in meson's timeout */
    r = run("compare --measured comma.fifo --decimal-comma");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "comma.fifo: not a regular file"));
    done(&r);
    r = run("compare --measured . --decimal-comma");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "not a regular file"));
    done(&r);
    /* fit --direction rebound on a signed file: only the rebound rows */
    r = run("curves --design 19 --points 21 --vmax 1.6 > signed.csv && %s fit --direction "
            "rebound --target signed.csv",
            bin);
    assert_int_equal(r.status, 0);
    p = strstr(r.out, "rms ");
    assert_non_null(p);
    double rms = -1;
    sscanf(p, "rms %lf", &rms);
    assert_true(rms >= 0 && rms < 0.01);
    assert_int_equal(count_lines_with(r.out, "\n     "), 10 + 4 /* params */ - 4);
    done(&r);
}

/* --set: what-ifs without an edited copy, checked like the file */
static void set_overrides(void **state)
{
    (void)state;
    /* a stress far past the s-N data: said as a static failure, not as a
     * fraction of a cycle (found by review: "6.62e-07 cycles") */
    run_t sf = run("eval --no-psd --set valves.rebound.preload_mm=5 "
                   "--set valves.rebound.bleed_area_mm2=0");
    assert_non_null(strstr(sf.out, "fatigue life under one cycle ("));
    assert_non_null(strstr(sf.out, "a static failure)"));
    done(&sf);
    sf = run("eval --no-psd");
    assert_non_null(strstr(sf.out, "fatigue life 4.17e+06 cycles"));
    done(&sf);
    run_t r = run("case default | sed 's/gas_pressure_bar = 30.0;/gas_pressure_bar = 25.0;/' > "
                  "gas25.cfg && %s eval --no-psd --csv -c gas25.cfg",
                  bin);
    assert_int_equal(r.status, 0);
    run_t s = run("eval --no-psd --csv --set damper.gas_pressure_bar=25");
    assert_int_equal(s.status, 0);
    assert_string_equal(body(r.out), body(s.out));
    run_t d = run("eval --no-psd --csv");
    assert_string_not_equal(d.out, s.out);
    done(&r);
    done(&s);
    done(&d);
    r = run("eval --no-psd --set damper.gas_presure_bar=25");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "unknown key (did you mean 'damper.gas_pressure_bar'?)"));
    done(&r);
    /* -o '' is an empty name, not "is a directory" (found by review) */
    r = run("eval --no-psd -o ''");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "shockopt eval: -o '': an empty file name"));
    done(&r);
    /* a list of the case is no unknown key (found by review: "did you mean
     * 'excitation.kind'?" for a band row) */
    const char *lists[][2] = {{"objectives.stress_velocities_m_per_s=1.5", "velocities of eq. 14"},
                              {"'bands.rebound[0].min_N=5'", "the tolerance bands' rows"},
                              {"design_space.rebound_discs=4", "the levels of a design variable"},
                              {"valves.rebound.stack=1", "the rebound stack's entries"}};
    for (int k = 0; k < 4; k++) {
        r = run("eval --no-psd --set %s", lists[k][0]);
        assert_int_equal(r.status, 2);
        assert_non_null(strstr(r.err, lists[k][1]));
        assert_non_null(strstr(r.err, "a list in the case file: --set changes single values"));
        assert_null(strstr(r.err, "unknown key"));
        done(&r);
    }
    /* the range message of the file */
    r = run("case default | sed 's/gas_pressure_bar = 30.0;/gas_pressure_bar = 0.5;/' > "
            "gas05.cfg; %s eval -c gas05.cfg; %s curves --set damper.gas_pressure_bar=0.5",
            bin, bin);
    assert_int_equal(r.status, 2);
    assert_int_equal(count_lines_with(r.err, "damper.gas_pressure_bar: value 0.5 is out of range "
                                             "(allowed [1.5, 500] bar)"),
                     2);
    done(&r);
    r = run("curves --set nonsense");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "GROUP.KEY=VALUE"));
    done(&r);
}

/* eval --design A --design B: side by side; CSV with a design column */
static void eval_side_by_side(void **state)
{
    (void)state;
    run_t r = run("eval --no-psd --design 19 --design 3");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "2 designs side by side"));
    assert_non_null(strstr(r.out, "delta"));
    /* same eps_S as the single reports, delta = 3 - 19 */
    run_t a = run("eval --no-psd --csv --design 19"), b = run("eval --no-psd --csv --design 3");
    double s19 = 0, s3 = 0, t19 = 0, t3 = 0, dt = 0;
    const char *p = strstr(a.out, "\nobjective,,,eps_s,");
    assert_non_null(p);
    sscanf(p, "\nobjective,,,eps_s,%lf", &s19);
    p = strstr(b.out, "\nobjective,,,eps_s,");
    assert_non_null(p);
    sscanf(p, "\nobjective,,,eps_s,%lf", &s3);
    p = strstr(r.out, "\neps_s ");
    assert_non_null(p);
    assert_int_equal(sscanf(p, "\neps_s - %lf %lf %lf", &t19, &t3, &dt), 3);
    assert_close(t19, s19, 1e-5, 0);
    assert_close(t3, s3, 1e-5, 0);
    assert_close(dt, s3 - s19, 1e-5, 0);
    done(&r);
    r = run("eval --no-psd --csv --design 19 --design 3");
    assert_int_equal(r.status, 0);
    assert_true(strncmp(body(r.out), "design,section,direction,", 25) == 0);
    /* every row of each single CSV, with the design in front, and the second
     * design's eps_psd_delta and eps_psd_delta_se against the first (issue
     * 21 item 7; blank under --no-psd) */
    int rows = count_lines_with(body(a.out), "\n");
    assert_int_equal(count_lines_with(body(r.out), "\n"), 2 * rows - 1 + 2);
    assert_non_null(strstr(r.out, "\n3,objective,,,eps_psd_delta,,-,"));
    assert_non_null(strstr(r.out, "\n19,objective,,,eps_s,"));
    assert_non_null(strstr(r.out, "\n3,objective,,,eps_s,"));
    done(&a);
    done(&b);
    done(&r);
}

/* eval --json parses back, with eps_psd and its standard error */
static void eval_json_round_trip(void **state)
{
    (void)state;
    write_short_case();
    run_t r = run("eval -c short.cfg --json --design 19 --design 14 > e.json && python3 -c '"
                  "import json; d = json.load(open(\"e.json\")); a, b = d[\"designs\"]; "
                  "print(a[\"design\"], b[\"design\"], a[\"eps_df\"], a[\"eps_psd\"] > 0, "
                  "a[\"eps_psd_se\"] > 0, len(a[\"bands\"]), a[\"feasible\"])' && %s eval -c "
                  "short.cfg --csv --design 19",
                  bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_non_null(strstr(r.out, "19 14 0.0013812377886420757 True True 12 True\n"));
    assert_non_null(strstr(r.out, "\nobjective,,,eps_psd_se,0."));
    done(&r);
    r = run("eval -c short.cfg --design 19");
    assert_non_null(strstr(r.out, "eps_psd_se = 0."));
    done(&r);
    r = run("psd -c short.cfg --design 19 >/dev/null");
    assert_non_null(strstr(r.err, "eps_psd_se = 0."));
    done(&r);
    /* --no-psd: the same columns, blank values; JSON null */
    r = run("eval --no-psd --json | python3 -c 'import json, sys; d = json.load(sys.stdin); "
            "print(d[\"designs\"][0][\"eps_psd\"], d[\"designs\"][0][\"eps_psd_se\"])'");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "None None\n");
    done(&r);
    /* an infinite fatigue life (below the endurance limit): null, and said */
    r = run("eval --no-psd --design 19 --design 14 --set fatigue.endurance_stress_MPa=1100 --json "
            "| python3 -c 'import json, sys; d = json.load(sys.stdin)[\"designs\"]; "
            "print([(x[\"fatigue_life_cycles\"], x[\"fatigue_life_infinite\"]) for x in d])'");
    assert_int_equal(r.status, 0);
    if (!strstr(r.out, "[(None, True), (") || strstr(r.out, "(None, False)"))
        fail_msg("%s%s", r.out, r.err);
    done(&r);
    r = run("eval --no-psd --csv");
    assert_non_null(strstr(r.out, "\nobjective,,,eps_psd,,-,"));
    done(&r);
}

/* sweep: one row per grid point, inputs and outputs as columns; any thread
 * count gives the same file */
static void sweep_grid_threads(void **state)
{
    (void)state;
    run_t r = run("sweep --no-psd --set damper.gas_pressure_bar=10:40:4 --set "
                  "disc.poisson_ratio=0.28,0.3 --threads 1 -o sw1.csv && %s sweep --no-psd --set "
                  "damper.gas_pressure_bar=10:40:4 --set disc.poisson_ratio=0.28,0.3 --threads 3 "
                  "-o sw3.csv && cmp sw1.csv sw3.csv && cat sw1.csv",
                  bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    /* + mount_travel_mm (issue 21 item 4: with every eps_PSD) */
    const char *want = "damper.gas_pressure_bar,disc.poisson_ratio,eps_df,eps_s,eps_psd,"
                       "eps_psd_se,mount_travel_mm,critical_stress_MPa,fatigue_life_cycles,"
                       "points_out_of_band,feasible,error\n10,0.28,";
    assert_true(strncmp(body(r.out), want, strlen(want)) == 0);
    assert_int_equal(count_lines_with(body(r.out), "\n"), 9);
    assert_non_null(strstr(r.out, "\n40,0.3,"));
    assert_non_null(strstr(r.err, "sweep: 8 of 8 points"));
    done(&r);
    /* a point equals eval with the same --set */
    r = run("eval --no-psd --csv --set damper.gas_pressure_bar=20 --set disc.poisson_ratio=0.28 "
            "| grep '^objective,,,eps_df,' | cut -d, -f5 && grep '^20,0.28,' sw1.csv | cut -d, "
            "-f3");
    assert_int_equal(r.status, 0);
    char *nl = strchr(r.out, '\n');
    assert_non_null(nl);
    assert_true(strncmp(r.out, nl + 1, (size_t)(nl - r.out)) == 0);
    done(&r);
    /* with eps_PSD, on two threads */
    write_short_case();
    r = run("sweep -c short.cfg --set damper.gas_pressure_bar=20,30 --threads 2 -o swp2.csv && "
            "%s sweep -c short.cfg --set damper.gas_pressure_bar=20,30 -o swp1.csv 2>/dev/null "
            "&& cmp swp1.csv swp2.csv && tail -1 swp1.csv",
            bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_true(strncmp(r.out, "30,0.00138123778864", 19) == 0);
    done(&r);
    /* a point outside the file's range: refused before computing, exit 2 */
    r = run("sweep --no-psd --set damper.gas_pressure_bar=1:40:4");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "value 1 is out of range (allowed [1.5, 500] bar)"));
    assert_null(strstr(r.err, "of 4 points"));
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(help_everywhere),
        cmocka_unit_test(eval_default_report),
        cmocka_unit_test(eval_csv),
        cmocka_unit_test(eval_bad_input),
        cmocka_unit_test(malformed_case_exit_2),
        cmocka_unit_test(case_commands),
        cmocka_unit_test(case_check_cross_rules),
        cmocka_unit_test(curves_csv),
        cmocka_unit_test(fit_to_measured_csv),
        cmocka_unit_test(psd_and_eval_psd),
        cmocka_unit_test(solver_failure_exit_1),
        cmocka_unit_test(simulate_and_dyno),
        cmocka_unit_test(compare_fit_and_correlation),
        cmocka_unit_test(optimize_outputs_and_threads),
        cmocka_unit_test(optimize_sigint_keeps_results),
        cmocka_unit_test(output_dir_checked_first),
        cmocka_unit_test(enumerate_and_rank),
        cmocka_unit_test(enumerate_refines_the_front),
        cmocka_unit_test(set_on_runs),
        cmocka_unit_test(robust_and_sensitivity),
        cmocka_unit_test(tui_needs_terminal),
        cmocka_unit_test(write_errors_exit_1),
        cmocka_unit_test(options_have_effect_or_refused),
        cmocka_unit_test(help_version_out_stdin),
        cmocka_unit_test(design_names_and_blanks),
        cmocka_unit_test(numbers_shortest),
        cmocka_unit_test(measured_by_header),
        cmocka_unit_test(set_overrides),
        cmocka_unit_test(eval_side_by_side),
        cmocka_unit_test(eval_json_round_trip),
        cmocka_unit_test(rig_tracking_said),
        cmocka_unit_test(listed_stack_discs_counted),
        cmocka_unit_test(sweep_grid_threads),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
