/* End-to-end tests of the shockopt binary, part 3 (a review's defects): the
 * verdict without the rig (a rig limit under --no-psd is not judged, a failed
 * eps_PSD is not feasible) in eval, eval --designs, sweep, report, optimize
 * and enumerate. */
#include "test_util.h"

#include "cli_harness.h"

#include <stdbool.h>
#include <string.h>

static void must(run_t r)
{
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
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

static char *read_in_dir(const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return slurp(path);
}

static int setup(void **state)
{
    (void)state;
    return harness_open("cli3");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

/* The line of a CSV whose text starts with prefix (after a newline). */
static const char *line_of(const char *text, const char *prefix)
{
    char want[256];
    snprintf(want, sizeof want, "\n%s", prefix);
    const char *l = strstr(text, want);
    return l ? l + 1 : NULL;
}

/* A line (up to its newline) ends with suffix. */
static bool line_ends(const char *line, const char *suffix)
{
    const char *nl = strchr(line, '\n'), *end = nl ? nl : line + strlen(line);
    size_t n = strlen(suffix);
    return (size_t)(end - line) >= n && !strncmp(end - n, suffix, n);
}

/* #19 meets every quasi-static constraint and travels 0.99 mm on the rig: a
 * 0.5 mm limit it violates, and without the rig (--no-psd) nobody can say. */
static void rig_limit_without_rig(void **state)
{
    (void)state;
    const char *limits[] = {"constraints.mount_travel_mm=0.5", "constraints.max_psd_error=0.01"};
    for (size_t i = 0; i < 2; i++) {
        run_t r = run("eval --no-psd --set %s", limits[i]);
        assert_int_equal(r.status, 0);
        if (strstr(r.out, "design is FEASIBLE") || !strstr(r.out, "design is NOT JUDGED"))
            fail_msg("%s: %s", limits[i], r.out);
        char key[64];
        snprintf(key, sizeof key, "%.*s", (int)(strchr(limits[i], '=') - limits[i]), limits[i]);
        assert_non_null(strstr(r.out, key)); /* which limit */
        assert_non_null(strstr(r.out, "NOT JUDGED (eps_PSD not computed: --no-psd)"));
        assert_non_null(strstr(r.err, "warning: design 19: feasibility not judged"));
        done(&r);
        /* JSON: null, and the reason beside it */
        r = run("eval --no-psd --json --set %s | python3 -c 'import json, sys; d = "
                "json.load(sys.stdin)[\"designs\"][0]; print(d[\"feasible\"], "
                "d[\"feasible_reason\"])'",
                limits[i]);
        assert_int_equal(r.status, 0);
        if (strncmp(r.out, "None ", 5) || !strstr(r.out, key))
            fail_msg("%s: %s", limits[i], r.out);
        done(&r);
        /* CSV: blank */
        r = run("eval --no-psd --csv --set %s", limits[i]);
        assert_int_equal(r.status, 0);
        assert_non_null(strstr(r.out, "\nconstraint,,,feasible,,-,"));
        done(&r);
    }
    /* with the rig: INFEASIBLE, as measured */
    run_t r = run("eval --set constraints.mount_travel_mm=0.5");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "mount travel: 0.9933 mm <= 0.5 mm -- VIOLATED"));
    assert_non_null(strstr(r.out, "design is INFEASIBLE"));
    done(&r);
    /* without a limit --no-psd judges on the quasi-static constraints */
    r = run(
        "eval --no-psd --json | python3 -c 'import json, sys; d = "
        "json.load(sys.stdin)[\"designs\"][0]; print(d[\"feasible\"], d[\"feasible_reason\"])'");
    assert_string_equal(r.out, "True None\n");
    done(&r);
    /* side by side: the cell says it */
    r = run("eval --no-psd --design 19 --design 3 --set constraints.mount_travel_mm=0.5");
    assert_int_equal(r.status, 0);
    const char *fl = line_of(r.out, "feasible ");
    assert_non_null(fl);
    assert_non_null(strstr(fl, "not judged"));
    done(&r);
}

/* A failed eps_PSD (the solver's step limit) is a failed design: never
 * FEASIBLE, and the rig limit's line says why it is not judged. */
static void failed_rig_not_feasible(void **state)
{
    (void)state;
    run_t r = run("eval --set solver.max_steps=10 --set constraints.mount_travel_mm=0.5");
    assert_int_equal(r.status, 1);
    if (strstr(r.out, "design is FEASIBLE") || !strstr(r.out, "design is INFEASIBLE"))
        fail_msg("%s", r.out);
    assert_non_null(strstr(r.out, "mount travel <= 0.5 mm -- NOT JUDGED (the rig run failed)"));
    done(&r);
    r = run("eval --set solver.max_steps=10");
    assert_int_equal(r.status, 1);
    assert_null(strstr(r.out, "design is FEASIBLE"));
    done(&r);
    r = run(
        "eval --set solver.max_steps=10 --json | python3 -c 'import json, sys; d = "
        "json.load(sys.stdin)[\"designs\"][0]; print(d[\"feasible\"], d[\"feasible_reason\"])'");
    assert_string_equal(r.out, "False eps_PSD failed: a failed design is not feasible\n");
    done(&r);
    r = run("eval --set solver.max_steps=10 --csv");
    assert_non_null(strstr(r.out, "\nconstraint,,,feasible,0,-,"));
    done(&r);
}

/* eval --designs, sweep and report: the same rule */
static void batch_sweep_report_not_judged(void **state)
{
    (void)state;
    write_text("lv.csv", "x1,x2,x3,x4,x5,x6\n3,7,3,4,1,8\n2,7,4,8,1,8\n");
    run_t r = run("eval --no-psd --designs lv.csv --set constraints.mount_travel_mm=0.5");
    assert_int_equal(r.status, 0);
    const char *a = line_of(r.out, "2,3,7,3,4,1,8,"), *b = line_of(r.out, "3,2,7,4,8,1,8,");
    assert_non_null(a);
    assert_non_null(b);
    /* feasible then error: #19 blank, the other infeasible on its bands */
    assert_true(line_ends(a, ",,"));
    assert_true(line_ends(b, ",0,"));
    assert_non_null(strstr(r.err, "feasibility of 1 design not judged"));
    assert_non_null(strstr(r.err, "constraints.mount_travel_mm = 0.5 mm"));
    done(&r);
    r = run("eval --no-psd --designs lv.csv");
    assert_int_equal(r.status, 0);
    assert_true(line_ends(line_of(r.out, "2,3,7,3,4,1,8,"), ",1,"));
    assert_null(strstr(r.err, "not judged"));
    done(&r);
    r = run("sweep --no-psd -q --set damper.gas_pressure_bar=30,40 --set "
            "constraints.max_psd_error=0.2");
    assert_int_equal(r.status, 0);
    const char *p = line_of(r.out, "40,");
    assert_non_null(p);
    assert_true(line_ends(p, ",0,,")); /* in band, feasible blank, no error */
    assert_non_null(strstr(r.err, "feasibility of 2 points not judged"));
    assert_non_null(strstr(r.err, "constraints.max_psd_error = 0.2"));
    done(&r);
    r = run("report --no-psd --design 19 --set constraints.mount_travel_mm=0.5 -o r.html");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "feasibility not judged"));
    done(&r);
    char *html = read_in_dir("r.html");
    assert_non_null(strstr(html, "not judged"));
    assert_non_null(strstr(html, "travel &lt;= 0.5 mm"));
    free(html);
}

/* optimize and enumerate cannot judge a rig limit under --no-psd: they say
 * so, on stderr and in run.log */
static void runs_warn_unjudged_limit(void **state)
{
    (void)state;
    must(run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
             "compression_thickness_mm = [0.20];/' -e 's/compression_discs = \\[.*\\];/"
             "compression_discs = [7];/' -e 's/top_mount_force_factor = \\[.*\\];/"
             "top_mount_force_factor = [0.1];/' -e 's/top_mount_displacement_factor = "
             "\\[.*\\];/top_mount_displacement_factor = [0.8];/' -e "
             "'s/levels = \\[[0-9, ]*\\];/levels = [1, 1, 3, 4, 1, 1];/' > small.cfg"));
    const char *cmd[] = {"enumerate -c small.cfg --no-psd --out en",
                         "optimize -c small.cfg --no-psd --pop 8 --gens 1 --out op"};
    const char *log[] = {"en/run.log", "op/run.log"};
    for (int i = 0; i < 2; i++) {
        run_t r = run("%s --set constraints.mount_travel_mm=0.5", cmd[i]);
        assert_int_equal(r.status, 0);
        const char *want = "--no-psd: constraints.mount_travel_mm = 0.5 mm cannot be judged";
        if (!strstr(r.err, want))
            fail_msg("%s: %s", cmd[i], r.err);
        done(&r);
        char *text = read_in_dir(log[i]);
        assert_non_null(strstr(text, "warning: "));
        assert_non_null(strstr(text, want));
        free(text);
    }
    run_t r = run("enumerate -c small.cfg --no-psd --out en2");
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.err, "cannot be judged"));
    done(&r);
}

/* eval --designs reads a file's levels only where its value columns agree
 * (rank's rule): levels of another design space are refused, naming file,
 * line, column and both values, never evaluated as this case's */
static void designs_of_another_space(void **state)
{
    (void)state;
    must(run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
             "compression_thickness_mm = [0.15, 0.20];/' -e 's/compression_discs = \\[.*\\];/"
             "compression_discs = [4, 7];/' -e 's/rebound_thickness_mm = \\[.*\\];/"
             "rebound_thickness_mm = [0.15, 0.20, 0.25];/' -e 's/rebound_discs = \\[.*\\];/"
             "rebound_discs = [4, 8, 9, 10];/' -e 's/top_mount_force_factor = \\[.*\\];/"
             "top_mount_force_factor = [0.1];/' -e 's/top_mount_displacement_factor = "
             "\\[.*\\];/top_mount_displacement_factor = [0.8, 1.0];/' -e "
             "'s/levels = \\[3, 7, 3, 4, 1, 8\\]/levels = [2, 2, 2, 1, 1, 1]/' -e "
             "'s/levels = \\[3, 7, 3, 5, 2, 8\\]/levels = [2, 2, 2, 2, 1, 1]/' -e "
             "'s/levels = \\[2, 7, 4, 8, 1, 8\\]/levels = [1, 2, 3, 2, 1, 1]/' > p.cfg && "
             "%s enumerate -c p.cfg --no-psd --out en1 2>/dev/null",
             bin));
    run_t r = run("eval --designs en1/pareto.csv --no-psd");
    if (r.status != 2 || *r.out ||
        !strstr(r.err, "en1/pareto.csv:5: compression_thickness_mm: 0.2 in the file, but level 2 "
                       "of x1 in this case is 0.15: the file was made with another design space"))
        fail_msg("exit %d: %s%s", r.status, r.err, r.out);
    done(&r);
    /* rank refuses the same file */
    r = run("rank en1/pareto.csv");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "another design space"));
    done(&r);
    /* with its own case it is read */
    r = run("eval --designs en1/pareto.csv --no-psd -c p.cfg");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\n5,2,2,2,1,1,1,0.2,7,0.2,4,0.1,0.8,"));
    done(&r);
    /* any value column, the --values keys too; a blank cell is not checked */
    write_text("mix.csv", "x1,x2,x3,x4,x5,x6,n_c,s_x\n3,7,3,4,1,8,7,\n3,7,3,4,1,8,7,0.9\n");
    r = run("eval --designs mix.csv --no-psd");
    if (r.status != 2 || !strstr(r.err, "mix.csv:3: s_x: 0.9 in the file, but level 8 of x6 in "
                                        "this case is 0.8"))
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
}

/* runs show / list of a finished enumeration: its front's size and best
 * values (they were 0 and "0 0 0"), JSON numbers that read back to
 * pareto.csv's, the built-in case null in JSON ("built-in" in text) */
static void runs_show_enumerate(void **state)
{
    (void)state;
    /* p.cfg and en1 (--no-psd) of designs_of_another_space; enr with the rig */
    must(run("--version >/dev/null && test -d en1 && %s enumerate -c p.cfg --out enr 2>/dev/null",
             bin));
    const char *check =
        "import csv, json, subprocess, sys\n"
        "d = sys.argv[1]\n"
        "rows = list(csv.DictReader(l for l in open(d + '/pareto.csv') if l[0] != '#'))\n"
        "cols = ['eps_df', 'eps_psd', 'eps_s'] if rows[0]['eps_psd'] else ['eps_df', 'eps_s']\n"
        "best = [min(float(r[c]) for r in rows) for c in cols]\n"
        "j = json.loads(subprocess.check_output([sys.argv[2], 'runs', 'show', d, "
        "'--json']))[0]\n"
        "assert j['front'] == len(rows), (j['front'], len(rows))\n"
        "assert j['best'] == best, (j['best'], best)\n"
        "t = subprocess.check_output([sys.argv[2], 'runs', 'show', d]).decode()\n"
        "assert 'front: %d\\n' % len(rows) in t, t\n"
        "assert 'best: ' + ' '.join('%.4g' % b for b in best) + '\\n' in t, t\n"
        /* no hypervolume is measured for an enumeration: none, not 0 */
        "assert j['hv'] is None, j['hv']\n"
        "assert 'hypervolume: - (none' in t, t\n"
        "print(len(rows), len(best))\n";
    write_text("check.py", check);
    run_t r =
        run("--version >/dev/null && python3 check.py en1 %s && python3 check.py enr %s", bin, bin);
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    assert_string_equal(r.out, "2 2\n3 3\n");
    done(&r);
    r = run("runs list en1 enr");
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.out, "100 %      -"));
    done(&r);
    /* the built-in case */
    must(run("optimize --no-psd --pop 8 --gens 1 --out bi 2>/dev/null"));
    r = run("runs show bi --json | python3 -c 'import json, sys; "
            "print(json.load(sys.stdin)[0][\"case\"])' "
            "&& %s runs show bi | grep '^case:'",
            bin);
    assert_string_equal(r.out, "None\ncase: built-in\n");
    done(&r);
    /* an optimization's is a number, in [0, 1] */
    r = run("runs show bi --json | python3 -c 'import json, sys; "
            "h = json.load(sys.stdin)[0][\"hv\"]; print(0 <= h <= 1)' "
            "&& %s runs show bi | grep -c '^hypervolume: [0-9]'",
            bin);
    assert_string_equal(r.out, "True\n1\n");
    done(&r);
}

/* eval side by side: a design's name is one CSV field whatever it holds
 * (RFC 4180), and the text table never cuts names to look alike */
static void side_by_side_names(void **state)
{
    (void)state;
    write_text("names.sed", "s/{ name = \"3\";  levels/{ name = \"a,b\\\\\"c\";  levels/\n"
                            "s/{ name = \"19\"; levels/{ name = \"candidate_A_v10\"; levels/\n"
                            "s/reference_design = \"19\"/reference_design = \"candidate_A_v10\"/\n"
                            "s/\\(name = \"14\".*PSD baseline\"; }\\)/\\1,\\n  "
                            "{ name = \"candidate_A_v11\"; levels = [3, 7, 3, 4, 1, 9]; }/\n");
    must(run("case default | sed -f names.sed > n.cfg && %s case check n.cfg", bin));
    run_t r = run("eval -c n.cfg --no-psd --csv --design candidate_A_v10 --design 'a,b\"c' | "
                  "python3 -c 'import csv, sys; r = list(csv.reader(l for l in sys.stdin if l[0] "
                  "!= \"#\")); print(sorted(set(len(x) for x in r)), sorted(set(x[0] for x in "
                  "r[1:])))'");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "[12] ['a,b\"c', 'candidate_A_v10']\n");
    done(&r);
    r = run("eval -c n.cfg --no-psd --design candidate_A_v10 --design candidate_A_v11 --design "
            "'a,b\"c'");
    assert_int_equal(r.status, 0);
    const char *head = strstr(r.out, "\nquantity ");
    assert_non_null(head);
    assert_non_null(strstr(head, " candidate_A_v10 candidate_A_v11 "));
    /* every row as wide as the head: the columns line up */
    const char *nl = strchr(head + 1, '\n'), *row = strstr(head, "\neps_df ");
    assert_non_null(row);
    assert_int_equal((int)(strchr(row + 1, '\n') - row), (int)(nl - head));
    done(&r);
}

/* The rig's test as carried out where it was not as asked (a 20 bar
 * supply: -3.9 dB, 7 % starved for the target, 23 % for #19): in eval's CSV
 * and JSON for the design and the target, on stderr for eval --designs and
 * sweep, on report's page */
static void rig_test_warnings(void **state)
{
    (void)state;
    const char *low = "--set rig.supply_pressure_bar=20";
    run_t r = run("eval --csv %s", low);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\nrig,,,test_as_asked,0,-,"));
    assert_non_null(strstr(r.out, "\ntarget_rig,,,test_as_asked,0,-,"));
    assert_non_null(strstr(r.out, "\ntarget_rig,,,load_pressure_starved,7.2"));
    assert_non_null(strstr(r.err, "warning: PSD target (baseline design 14): the rig did not"));
    assert_non_null(strstr(r.err, "warning: design 19: the rig did not carry out"));
    done(&r);
    r = run("eval --csv");
    assert_non_null(strstr(r.out, "\nrig,,,test_as_asked,1,-,"));
    assert_non_null(strstr(r.out, "\ntarget_rig,,,test_as_asked,1,-,"));
    done(&r);
    r = run("eval --csv --no-psd");
    assert_non_null(strstr(r.out, "\nrig,,,test_as_asked,,-,"));
    assert_non_null(strstr(r.out, "\ntarget_rig,,,test_as_asked,,-,"));
    done(&r);
    /* JSON: the target's figures beside the designs; null for a target file */
    write_text("tgt.py", "print('frequency_Hz,level_dB')\n"
                         "for f in range(60, 411): print(f'{f},-20')\n");
    const char *show = "python3 -c 'import json, sys; d = json.load(sys.stdin); "
                       "print(d[\"target_rig_test_as_asked\"], d[\"target_rig_amplitude_dB\"] "
                       "is None, d[\"designs\"][0][\"rig_test_as_asked\"])'";
    r = run("eval --json %s 2>/dev/null | %s && %s eval --json | %s && python3 tgt.py > tgt.csv "
            "&& %s eval --json --set objectives.psd_target=file --set "
            "objectives.psd_target_file=tgt.csv | %s && %s eval --json --no-psd | %s",
            low, show, bin, show, bin, show, bin, show);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_string_equal(r.out, "False False False\nTrue False True\nNone True True\n"
                               "None True None\n");
    done(&r);
    /* a batch and a sweep: the target once, the designs counted */
    write_text("lv.csv", "x1,x2,x3,x4,x5,x6\n3,7,3,4,1,8\n2,7,4,8,1,8\n");
    r = run("eval --designs lv.csv %s", low);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "warning: PSD target (baseline design 14): the rig did not"));
    assert_non_null(strstr(r.err, "the rig test of 2 of 2 designs was not carried out as asked "
                                  "(the first: line 2: the rig did not carry out"));
    done(&r);
    r = run("eval --designs lv.csv");
    assert_null(strstr(r.err, "warning"));
    done(&r);
    r = run("sweep -q --set rig.supply_pressure_bar=20,100");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "the PSD target's (baseline's) rig test was not carried out as "
                                  "asked at 1 of 2 points (the first: point 1: the rig did not"));
    assert_non_null(strstr(r.err, "the design's rig test was not carried out as asked at 1 of 2 "
                                  "points"));
    done(&r);
    /* the report's page says it (and stderr) */
    r = run("report --design 19 %s -o low.html && %s report --design 19 -o ok.html", low, bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "shockopt report: warning: PSD target (baseline design 14)"));
    done(&r);
    char *html = read_in_dir("low.html"), *ok = read_in_dir("ok.html");
    assert_non_null(strstr(html, "<p class=\"warning\"><strong>WARNING: PSD target (baseline "
                                 "design 14): the rig did not carry out its command"));
    assert_non_null(strstr(html, "; design 19: the rig did not carry out its command"));
    assert_null(strstr(ok, "class=\"warning\""));
    free(html);
    free(ok);
}

/* A design or point whose rig run fails keeps its quasi-static values (as a
 * single eval does; they were blank): eps_PSD and feasible blank, the error
 * said.  The mount at 0.001 needs more than 5 000 steps an output interval
 * where the baseline needs fewer. */
static void failed_rig_keeps_quasi_static(void **state)
{
    (void)state;
    write_text("vals.csv", "compression_thickness_mm,compression_discs,rebound_thickness_mm,"
                           "rebound_discs,top_mount_force_factor,top_mount_displacement_factor\n"
                           "0.2,7,0.2,4,0.1,0.8\n0.2,7,0.2,4,0.001,0.001\n");
    run_t r = run("eval --designs vals.csv --set solver.max_steps=5000 > v.out; echo $?; "
                  "python3 -c 'import csv\n"
                  "a, b = csv.DictReader(l for l in open(\"v.out\") if l[0] != \"#\")\n"
                  "qs = (\"eps_df\", \"eps_s\", \"critical_stress_MPa\", \"fatigue_life_cycles\", "
                  "\"points_out_of_band\", \"band_violation\", \"stress_excess\")\n"
                  "assert all(a[k] != \"\" and a[k] == b[k] for k in qs), (a, b)\n"
                  "assert a[\"eps_psd\"] != \"\" and a[\"feasible\"] == \"1\", a\n"
                  "assert b[\"eps_psd\"] == b[\"mount_travel_mm\"] == b[\"feasible\"] == \"\", b\n"
                  "assert b[\"error\"].startswith(\"CVODE failed\"), b\n"
                  "print(\"ok\")'");
    assert_string_equal(r.out, "1\nok\n"); /* exit 1: a failed design */
    done(&r);
    /* sweep: a point whose rig fails keeps its quasi-static columns */
    r = run("sweep -q --set damper.gas_pressure_bar=30,40 --set solver.max_steps=10");
    const char *p = line_of(r.out, "40,");
    assert_non_null(p);
    double df, es;
    int at = 0;
    assert_int_equal(sscanf(p, "40,%lf,%lf%n", &df, &es, &at), 2);
    assert_true(!strncmp(p + at, ",,,,", 4)); /* eps_PSD, its SE, the travel: blank */
    assert_true(df > 0 && es > 0);
    assert_non_null(strstr(p, ",0,,\"baseline design 14: CVODE failed"));
    done(&r);
}

/* progress.cfg names the case by its absolute path: the TUI's Runs screen
 * and `runs show` in another directory load the run's case from it (a run
 * started with -c p.cfg in sub/ had been read as p.cfg of the reader's
 * directory); the checkpoint keeps the path as given beside it. */
static void run_case_path_absolute(void **state)
{
    (void)state;
    run_t r = run("--version >/dev/null && mkdir -p sub && %s case default > sub/p.cfg && cd sub "
                  "&& %s optimize --no-psd -c p.cfg --pop 8 --gens 1 --out ../ra 2>/dev/null && "
                  "cd .. && pwd -P && sed -n 's/^case = \"\\(.*\\)\";$/\\1/p' ra/progress.cfg && "
                  "grep -c '\"case_given=p.cfg\"' ra/checkpoint.cfg && R=$PWD/ra && cd / && "
                  "%s runs show $R | grep '^case:'",
                  bin, bin, bin);
    assert_int_equal(r.status, 0);
    char want[2200];
    int n = (int)strcspn(r.out, "\n"); /* the work directory, pwd's */
    assert_true(r.out[0] == '/' && n < 1000);
    snprintf(want, sizeof want, "%.*s\n%.*s/sub/p.cfg\n1\ncase: %.*s/sub/p.cfg\n", n, r.out, n,
             r.out, n, r.out);
    assert_string_equal(r.out, want);
    done(&r);
    /* an absolute path past 512 characters kept whole (progress.cfg and the
     * checkpoint's record; found by review: it fell back to the path given) */
    r = run("--version >/dev/null && L=$(printf 'x%%.0s' $(seq 120)) && D=$L/$L/$L/$L/$L && "
            "mkdir -p $D && %s case default > $D/p.cfg && cd $D && %s optimize --no-psd -c p.cfg "
            "--pop 8 --gens 1 --out r 2>/dev/null && A=$(pwd -P)/p.cfg && echo ${#A} && grep -c "
            "\"^case = \\\"$A\\\";\" r/progress.cfg && grep -c \"\\\"case=$A\\\"\" "
            "r/checkpoint.cfg",
            bin, bin);
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    long len = strtol(r.out, NULL, 10);
    assert_true(len > 600);
    assert_non_null(strstr(r.out, "\n1\n1\n"));
    done(&r);
}

/* eval --json names each design's physical values, as the CSV columns do
 * (a --values design had only its label; levels null) */
static void eval_json_values(void **state)
{
    (void)state;
    const char *show = "| python3 -c 'import json, sys\n"
                       "a = json.load(sys.stdin)[\"designs\"][0]\n"
                       "print(a[\"levels\"], sorted(a[\"values\"].items()))'";
    run_t r = run("eval --no-psd --values h_c=0.25,n_c=7,h_r=0.2,n_r=4,s_f=0.1,s_x=0.8 --json %s "
                  "&& %s eval --no-psd --design 19 --json %s",
                  show, bin, show);
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    assert_string_equal(
        r.out, "None [('compression_discs', 7), ('compression_thickness_mm', 0.25), "
               "('rebound_discs', 4), ('rebound_thickness_mm', 0.2), "
               "('top_mount_displacement_factor', 0.8), ('top_mount_force_factor', 0.1)]\n"
               "[3, 7, 3, 4, 1, 8] [('compression_discs', 7), ('compression_thickness_mm', 0.2), "
               "('rebound_discs', 4), ('rebound_thickness_mm', 0.2), "
               "('top_mount_displacement_factor', 0.8), ('top_mount_force_factor', 0.1)]\n");
    done(&r);
}

/* From a probe of bad inputs: --columns / --units entries of no role
 * refused (ignored before); fit of a point given three times refused as
 * underdetermined (it "fitted" three parameters, rms 0 %), -p naming a
 * parameter twice refused, its messages naming the file once ("fit: fit:");
 * --decimal-comma messages name the user's file and its own text (a
 * temporary copy's name and '2.5.5' had been said). */
static void measured_input_refusals(void **state)
{
    (void)state;
    write_text("fv.csv", "velocity_m_per_s,force_N\n0.13,200\n0.52,450\n1.05,790\n");
    run_t r = run("compare -m fv.csv --columns bogus");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--columns 'bogus': give ROLE=NAME"));
    done(&r);
    r = run("compare -m fv.csv --columns x=velocity_m_per_s,q=force_N");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--columns 'q=force_N': 'q' is not one of v,F,f,dB,t,x"));
    done(&r);
    r = run("fit -r rebound -t fv.csv --units v=mm/s,dB=dB");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--units 'dB=dB': 'dB' is not one of v,F"));
    done(&r);
    r = run("compare -m fv.csv --columns v=velocity_m_per_s");
    assert_int_equal(r.status, 0);
    done(&r);
    write_text("same.csv", "velocity_m_per_s,force_N\n0.13,200\n0.13,200\n0.13,200\n");
    r = run("fit -r rebound -t same.csv");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "shockopt fit: same.csv: 3 points at 1 distinct velocity "
                                  "cannot determine 3 parameters"));
    assert_null(strstr(r.err, "fit: fit:"));
    done(&r);
    r = run("fit -r rebound -t fv.csv -p preload,preload");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "-p names preload twice"));
    done(&r);
    /* a case file with a UTF-8 byte-order mark reads (it said "syntax error
     * at" an invisible character), its digest the file's without it */
    r = run(
        "--version >/dev/null; printf '\\357\\273\\277' > bom.cfg && %s case default >> bom.cfg "
        "&& %s case default > nobom.cfg && %s case check bom.cfg && %s eval --no-psd --csv -c "
        "bom.cfg "
        "| grep '^# case' | sed 's/.*digest //' && %s eval --no-psd --csv -c nobom.cfg | grep '^# "
        "case' "
        "| sed 's/.*digest //'",
        bin, bin, bin, bin, bin);
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    assert_non_null(strstr(r.out, "bom.cfg: ok"));
    {
        const char *d1 = strstr(r.out, "\n") + 1, *d2 = strstr(d1, "\n") + 1;
        assert_true(strlen(d1) > 16 && !strncmp(d1, d2, 16));
    }
    done(&r);
    /* an unwritable -o refused before the work, exit 2 as eval's (they said 1
     * after it) */
    r = run("case save - nodir/x.cfg < /dev/null");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "save OUT nodir/x.cfg: nodir: No such file or directory"));
    done(&r);
    r = run("fit -r rebound -o nodir/f.cfg");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "-o nodir/f.cfg: nodir: No such file or directory"));
    done(&r);
    r = run("fit -r rebound -o - && ls -- -");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "-o -: the fitted case goes to a file"));
    done(&r);
    r = run("optimize --no-psd --pop 8 --gens 1 --out ''");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--out '': an empty directory name"));
    done(&r);
    r = run("case bogus");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "'bogus' is not a case command: check, show, default or save"));
    done(&r);
    r = run("fit -r rebound --stress-target -5@2.5");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "the stress must be above 0 MPa and the rod speed in (0, 20]"));
    done(&r);
    r = run("fit -r rebound --stress-target 1007");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "must be MPA@V, e.g. 1007@2.5"));
    done(&r);
    r = run("eval --no-psd --set fluid=3");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "fluid is a group of the case: give GROUP.KEY, e.g. fluid."));
    done(&r);
    write_text("dc.csv", "v;F\n0,13;200\n0,52;2,5,5\n");
    r = run("compare -m dc.csv --decimal-comma");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "dc.csv:3: F: '2,5,5' is not a number"));
    assert_null(strstr(r.err, "shockopt-csv-"));
    done(&r);
}

/* From the probe of bad inputs, the case's messages: a design-space level
 * repeated refused (taken before: the same designs twice), an array of
 * mixed types says what to write, the eq. 13 band's limits both said, a
 * step-limit failure names solver.max_steps (CVODE says "mxstep"). */
static void case_input_messages(void **state)
{
    (void)state;
    run_t r = run("case default | sed 's/top_mount_displacement_factor = \\[0.1, 0.2, /"
                  "top_mount_displacement_factor = [0.1, 0.1, /' > dup.cfg && %s case check "
                  "dup.cfg",
                  bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "design_space.top_mount_displacement_factor"));
    assert_non_null(strstr(r.err, "level 2 repeats level 1's value 0.1"));
    done(&r);
    r = run("case default | sed 's/levels = \\[3, 7, 3, 4, 1, 8\\]/levels = [3, 7, 3, 4, 1, 2.5]/' "
            "> mix.cfg && %s case check mix.cfg",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "mismatched element type in array (an array [ ] holds one type"));
    done(&r);
    r = run("eval --no-psd --set objectives.psd_low_Hz=500");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "psd_high_Hz: 400 Hz must exceed psd_low_Hz (500 Hz)"));
    done(&r);
    r = run("eval --set solver.max_steps=10");
    assert_int_equal(r.status, 1);
    assert_non_null(strstr(r.err, "(solver.max_steps = 10 steps for the output span 0..0.5 s)"));
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rig_limit_without_rig),
        cmocka_unit_test(failed_rig_not_feasible),
        cmocka_unit_test(failed_rig_keeps_quasi_static),
        cmocka_unit_test(batch_sweep_report_not_judged),
        cmocka_unit_test(runs_warn_unjudged_limit),
        cmocka_unit_test(designs_of_another_space),
        cmocka_unit_test(runs_show_enumerate),
        cmocka_unit_test(run_case_path_absolute),
        cmocka_unit_test(eval_json_values),
        cmocka_unit_test(measured_input_refusals),
        cmocka_unit_test(case_input_messages),
        cmocka_unit_test(side_by_side_names),
        cmocka_unit_test(rig_test_warnings),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
