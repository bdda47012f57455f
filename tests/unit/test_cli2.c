/* End-to-end tests of the shockopt binary, part 2 (issue 13): the header
 * comments of every CSV (read back by the C reader and by Python's csv
 * module), eval --designs batches, the one number format, fixed columns and
 * the feasible column, case '-' and the per-command help. */
#include "test_util.h"

#include "cli_harness.h"

#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "case_io.h"
#include "csv.h"

static char digest[CASE_DIGEST_LEN + 1]; /* of the built-in case */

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
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (!c || case_io_load_default(c, &e) || case_io_digest(c, digest, &e)) {
        fprintf(stderr, "built-in case: %s\n", e.msg);
        free(c);
        return -1;
    }
    free(c);
    return harness_open("cli2");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

/* The file's '#' lines say what made it: version, command, the case with its
 * digest; never a thread count, a time or a host. */
static void check_header(const char *name, const char *text, const char *sub, const char *dig)
{
    char want[256];
    snprintf(want, sizeof want, "# shockopt %s %s\n# case: ", SHOCKOPT_VERSION, sub);
    if (strncmp(text, want, strlen(want)))
        fail_msg("%s: starts with '%.80s', expected '%s'", name, text, want);
    snprintf(want, sizeof want, ", digest %s\n", dig);
    const char *end = text;
    while (*end == '#')
        end = strchr(end, '\n') + 1;
    char *head = strndup(text, (size_t)(end - text));
    if (!strstr(head, want))
        fail_msg("%s: no '%s' in its header:\n%s", name, want, head);
    if (strstr(head, "thread") || strstr(head, "UTC") || strstr(head, "host"))
        fail_msg("%s: a run-dependent detail in its header:\n%s", name, head);
    free(head);
}

/* The C reader: the header's column names after the comments, and rows. */
static void check_c_reader(const char *name, const char *column, int min_rows)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    csv_table_t *t;
    err_t e = {0};
    if (csv_table_read(path, &t, &e))
        fail_msg("%s: %s", name, e.msg);
    const char *names[] = {column, NULL};
    if (csv_table_find(t, names, &e) < 0)
        fail_msg("%s: %s", name, e.msg);
    if (csv_table_rows(t) < min_rows)
        fail_msg("%s: %d rows, expected at least %d", name, csv_table_rows(t), min_rows);
    csv_table_free(t);
}

/* Python's csv module with the '#' lines skipped (what pandas' comment='#'
 * does): a header, then rows of the header's width. */
static void check_python(const char *name, const char *column)
{
    run_t r =
        run("--version >/dev/null && python3 -c 'import csv, sys\n"
            "rows = list(csv.reader(l for l in open(sys.argv[1]) if not l.startswith(\"#\")))\n"
            "head = rows[0]\n"
            "assert sys.argv[2] in head, head\n"
            "bad = [r for r in rows[1:] if len(r) != len(head)]\n"
            "assert not bad, bad[:2]\n"
            "print(len(rows) - 1)' %s %s",
            name, column);
    if (r.status != 0 || atoi(r.out) < 1)
        fail_msg("python csv on %s: exit %d: %s%s", name, r.status, r.out, r.err);
    done(&r);
}

static void csv_headers_everywhere(void **state)
{
    (void)state;
    must(run("case default | sed 's/record_s = 2.0;/record_s = 1.5;/' > short.cfg"));
    must(run("curves --points 11 -o curves.csv"));
    must(run("eval --no-psd --csv -o eval.csv"));
    must(run("eval --no-psd --csv --design 19 --design 3 -o eval2.csv"));
    must(run("sweep --no-psd --set damper.gas_pressure_bar=20:30:3 -o sweep.csv"));
    must(run("compare --measured curves.csv -o compare.csv"));
    must(run("psd -c short.cfg -o psd.csv"));
    must(run("simulate -c short.cfg -o sim.csv"));
    must(run("dyno --cycles 2 --out dyno.csv --loops loops.csv"));
    must(run("robust --samples 50 --csv > robust.csv"));
    must(run("sensitivity --samples 16 --boot 4 --csv > sens.csv"));
    must(run("optimize --no-psd --pop 12 --gens 2 --out run 2>/dev/null"));
    must(run("rank run/pareto.csv -o rank.csv"));
    must(run("rank run/pareto.csv --weighted-sum 1,1 -o wsum.csv"));
    must(run("eval --no-psd --designs run/pareto.csv -o batch.csv 2>/dev/null"));
    /* numeric: the C reader (numbers only) reads it too */
    const struct {
        const char *file, *sub, *column;
        int numeric;
    } files[] = {
        {"curves.csv", "curves", "force_N", 1},
        {"eval.csv", "eval", "quantity", 0},
        {"eval2.csv", "eval", "design", 0},
        {"sweep.csv", "sweep", "damper.gas_pressure_bar", 1},
        {"compare.csv", "compare", "measured_N", 1},
        {"psd.csv", "psd", "level_dB", 1},
        {"sim.csv", "simulate", "rod_acceleration_m_per_s2", 1},
        {"dyno.csv", "dyno", "rebound_force_N", 1},
        {"loops.csv", "dyno", "displacement_mm", 1},
        {"robust.csv", "robust", "f_p50_N", 0},
        {"sens.csv", "sensitivity", "S1", 0},
        {"run/pareto.csv", "optimize", "eps_df", 1},
        {"run/evaluations.csv", "optimize", "feasible", 0},
        {"rank.csv", "rank", "minkowski", 1},
        {"wsum.csv", "rank", "weighted_sum", 1},
        {"batch.csv", "eval", "eps_psd_se", 1},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char *text = read_in_dir(files[i].file);
        /* psd and simulate ran on short.cfg: its own digest */
        int own = !strcmp(files[i].sub, "psd") || !strcmp(files[i].sub, "simulate");
        if (!own)
            check_header(files[i].file, text, files[i].sub, digest);
        else if (!strstr(text, "# case: short.cfg, digest ") || strstr(text, digest))
            fail_msg("%s: the case line does not name short.cfg and its digest:\n%.300s",
                     files[i].file, text);
        free(text);
        if (files[i].numeric)
            check_c_reader(files[i].file, files[i].column, 1);
        check_python(files[i].file, files[i].column);
    }
    /* the settings line names what shapes the file, not where it went */
    char *t = read_in_dir("sweep.csv");
    assert_non_null(strstr(t, "# design: 19 [3 7 3 4 1 8]\n"));
    assert_non_null(strstr(t, "# settings: --no-psd --set=damper.gas_pressure_bar=20:30:3\n"));
    free(t);
    t = read_in_dir("run/pareto.csv");
    assert_non_null(
        strstr(t, "# seed: 1\n# settings: population 12, generations 2, objectives 2\n"));
    free(t);
    /* a run's --set list is said: its digest is of the case with them (found
     * by review: no run file said how the digest came about) */
    run_t sr = run("optimize --no-psd --pop 4 --gens 1 --set damper.gas_pressure_bar=25 --set "
                   "optimizer.seed_weighted_sum=false --out runset >/dev/null 2>&1 && grep '^#' "
                   "runset/pareto.csv runset/evaluations.csv");
    assert_int_equal(sr.status, 0);
    assert_non_null(strstr(sr.out, "runset/pareto.csv:# set: damper.gas_pressure_bar=25\n"
                                   "runset/pareto.csv:# set: optimizer.seed_weighted_sum=false\n"));
    assert_non_null(strstr(sr.out, "runset/evaluations.csv:# set: damper.gas_pressure_bar=25\n"));
    done(&sr);
    /* a newline in a path cannot break the comment block */
    run_t nl = run("case default > \"$(printf 'x\\ny.cfg')\" && %s curves --points 3 -c "
                   "\"$(printf 'x\\ny.cfg')\" | grep -vc '^#'",
                   bin);
    if (nl.status != 0 || atoi(nl.out) != 4)
        fail_msg("exit %d: %s%s", nl.status, nl.out, nl.err);
    done(&nl);
    /* eval --json names the case's digest as the CSV headers do */
    run_t js = run("eval --no-psd --json | python3 -c 'import json, sys; "
                   "print(json.load(sys.stdin)[\"case_digest\"])'");
    assert_int_equal(js.status, 0);
    assert_true(strncmp(js.out, digest, CASE_DIGEST_LEN) == 0);
    done(&js);
    t = read_in_dir("robust.csv");
    assert_non_null(strstr(t, "\n# seed: 1\n"));
    free(t);
}

/* rank and compare read the files with the header lines; eval --designs
 * reads a pareto.csv; the bytes do not depend on the thread count */
static void readers_and_threads(void **state)
{
    (void)state;
    must(run("optimize --no-psd --pop 12 --gens 2 --threads 1 --out t1 2>/dev/null && %s optimize "
             "--no-psd --pop 12 --gens 2 --threads 2 --out t2 2>/dev/null && cmp t1/pareto.csv "
             "t2/pareto.csv && cmp t1/evaluations.csv t2/evaluations.csv",
             bin));
    run_t r = run("rank t1/pareto.csv -o r1.csv && %s rank r1.csv -o r2.csv && grep -v '^#' "
                  "r1.csv > b1 && grep -v '^#' r2.csv > b2 && cmp b1 b2",
                  bin);
    if (r.status != 0) /* a ranked file ranks again to the same rows */
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    r = run("curves --points 9 --vmax 1 -o fv.csv && %s compare --measured fv.csv", bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.err, "(force-velocity, 9 points): fit 100.0000 %"));
    done(&r);
    must(run("case default | sed 's/record_s = 2.0;/record_s = 1.5;/' > short.cfg"));
    write_text("four.csv", "x1,x2,x3,x4,x5,x6\n3,7,3,4,1,8\n3,7,3,5,2,8\n2,7,4,8,1,8\n"
                           "3,7,3,4,2,1\n");
    r = run("eval -c short.cfg --designs four.csv --threads 1 -o p1.csv && %s eval -c short.cfg "
            "--designs four.csv --threads 3 -o p3.csv && cmp p1.csv p3.csv && cat p1.csv",
            bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_non_null(strstr(r.out, "# design: 4 designs from four.csv\n"));
    done(&r);
}

/* The row of design LEVELS ("3,7,3,4,1,8,") in a batch CSV; NULL if none. */
static const char *batch_row(const char *csv, const char *levels)
{
    for (const char *l = strchr(csv, '\n'); l; l = strchr(l + 1, '\n')) {
        const char *comma = strchr(l + 1, ',');
        if (comma && !strncmp(comma + 1, levels, strlen(levels)))
            return l + 1;
    }
    return NULL;
}

/* The CSV field k (0-based) of a row, as a number (NaN when blank). */
static double field(const char *row, int k)
{
    for (; k > 0 && row; k--)
        row = strchr(row, ',') + 1;
    return *row == ',' || *row == '\n' ? NAN : strtod(row, NULL);
}

enum { COL_LINE = 0, COL_EPS_DF = 13, COL_EPS_PSD = 14, COL_EPS_S = 15, COL_FEASIBLE = 23 };

static void eval_designs_batch(void **state)
{
    (void)state;
    write_text("lv.csv", "# two designs by level\nx1,x2,x3,x4,x5,x6\n3,7,3,4,1,8\n\n"
                         "2,7,4,8,1,8\n");
    run_t r = run("eval --no-psd --designs lv.csv");
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    const char *head = strstr(r.out, "\nline,x1,x2,x3,x4,x5,x6,compression_thickness_mm,");
    assert_non_null(head);
    /* + mount_travel_mm (issue 21 item 4: with every eps_PSD) */
    assert_non_null(strstr(head, ",eps_df,eps_psd,eps_s,eps_psd_se,mount_travel_mm,"
                                 "critical_stress_MPa,fatigue_life_cycles,points_out_of_band,"
                                 "band_violation,stress_excess,feasible,error\n"));
    const char *a = batch_row(r.out, "3,7,3,4,1,8,"), *b = batch_row(r.out, "2,7,4,8,1,8,");
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal((int)field(a, COL_LINE), 3); /* the input file's line */
    assert_int_equal((int)field(b, COL_LINE), 5);
    assert_true(isnan(field(a, COL_EPS_PSD))); /* --no-psd: the column stays, blank */
    assert_int_equal((int)field(a, COL_FEASIBLE), 1);
    assert_int_equal((int)field(b, COL_FEASIBLE), 0);
    /* the same numbers as eval of the one design */
    run_t j = run("eval --no-psd --json --design 2,7,4,8,1,8 | python3 -c 'import json, sys; "
                  "d = json.load(sys.stdin)[\"designs\"][0]; print(repr(d[\"eps_df\"]), "
                  "repr(d[\"eps_s\"]))'");
    assert_int_equal(j.status, 0);
    double df, es;
    assert_int_equal(sscanf(j.out, "%lf %lf", &df, &es), 2);
    assert_true(field(b, COL_EPS_DF) == df);
    assert_true(field(b, COL_EPS_S) == es);
    done(&j);
    done(&r);
    /* physical values (pareto.csv's names or the --values keys), the rest from
     * the reference design: #19's own values give #19's objectives */
    write_text("val.csv", "h_c,n_c,rebound_thickness_mm,rebound_discs\n0.2,7,0.2,4\n");
    run_t v = run("eval --no-psd --designs val.csv"), l = run("eval --no-psd --designs lv.csv");
    assert_int_equal(v.status, 0);
    const char *vr = strstr(v.out, "\n2,,,,,,,0.2,7,0.2,4,0.1,0.8,");
    assert_non_null(vr);
    assert_true(field(vr + 1, COL_EPS_DF) == field(batch_row(l.out, "3,7,3,4,1,8,"), COL_EPS_DF));
    done(&v);
    done(&l);
}

static void eval_designs_bad_rows(void **state)
{
    (void)state;
    const struct {
        const char *text, *want;
    } bad[] = {
        {"x1,x2,x3,x4,x5,x6\n3,7,3,4,1,8\n3,7,3,44,1,8\n", "bad.csv:3: x4: level 44 is outside"},
        {"x1,x2,x3,x4,x5,x6\n3,7,3,4.5,1,8\n", "bad.csv:2: x4:"},
        {"x1,x2,x3,x4,x5,x6\n3,7,3,,1,8\n", "bad.csv:2: x4:"},
        {"x1,x2,x3\n3,7,3\n", "levels need all six columns x1..x6 (3 of them found)"},
        {"h_c,n_c\n0.2,7\n0.2,7.5\n", "bad.csv:3: n_c: n_c = 7.5 must be an integer"},
        {"compression_thickness_mm\n9\n", "bad.csv:2: compression_thickness_mm: h_c = 9 mm"},
        {"speed,load\n1,2\n", "bad.csv: no design columns: name them x1..x6"},
        {"x1,x2,x3,x4,x5,x6\n", "bad.csv: no data rows"},
        {"x1,x2,x3,x4,x5,x6\n3,7,3,four,1,8\n", "bad.csv:2: x4: 'four' is not a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        write_text("bad.csv", bad[i].text);
        run_t r = run("eval --no-psd --designs bad.csv");
        if (r.status != 2 || !strstr(r.err, bad[i].want) || *r.out)
            fail_msg("%zu: exit %d, expected '%s' in: %s (stdout: %.60s)", i, r.status, bad[i].want,
                     r.err, r.out);
        done(&r);
    }
    const char *refused[] = {"--designs lv.csv --design 19", "--designs lv.csv --json",
                             "--threads 2", "--designs lv.csv --threads 1025"};
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        run_t r = run("eval --no-psd %s", refused[i]);
        if (r.status != 2 || !strstr(r.err, "Try 'shockopt eval --help'"))
            fail_msg("%s: exit %d: %s", refused[i], r.status, r.err);
        done(&r);
    }
}

/* Every numeric cell of a CSV is csv_format_double of its value: the
 * shortest text that reads back, never -0. */
static void check_shortest(const char *name)
{
    char *text = read_in_dir(name), *save = NULL;
    int cells = 0;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (*line == '#')
            continue;
        for (char *c = line, *end; c; c = end ? end + 1 : NULL) {
            end = strchr(c, ',');
            if (end)
                *end = '\0';
            char *stop;
            double v = strtod(c, &stop);
            if (stop == c || *stop) /* text or blank */
                continue;
            char buf[CSV_NUM_LEN];
            if (strcmp(csv_format_double(buf, v), c))
                fail_msg("%s: '%s' is written as '%s'", name, c, buf);
            cells++;
        }
    }
    if (cells < 10)
        fail_msg("%s: only %d numbers", name, cells);
    free(text);
}

static void numbers_one_format(void **state)
{
    (void)state;
    char b[CSV_NUM_LEN];
    assert_string_equal(csv_format_double(b, -0.0), "0");
    assert_string_equal(csv_format_double(b, 30.000000000000004), "30.000000000000004");
    assert_string_equal(csv_format_double(b, 30.0), "30");
    assert_string_equal(csv_format_double(b, 0.05), "0.05");
    assert_string_equal(csv_format_double(b, -1.7e-13), "-1.7e-13");
    assert_string_equal(csv_format_double(b, 123456.0), "123456");
    assert_string_equal(csv_format_double(b, 1e300), "1e+300");
    assert_string_equal(csv_format_double(b, INFINITY), "inf");
    assert_string_equal(csv_format_double(b, NAN), "nan");
    uint64_t s = 88172645463325252ULL; /* xorshift: bit patterns of every magnitude */
    for (int i = 0; i < 20000; i++) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        double v;
        memcpy(&v, &s, sizeof v);
        if (!isfinite(v))
            continue;
        csv_format_double(b, v);
        if (strtod(b, NULL) != v)
            fail_msg("%.17g printed as %s", v, b);
        /* the fewest significant digits that read back; whole numbers below
         * 1e15 in plain digits (30, not 3e+01) */
        char ref[CSV_NUM_LEN];
        for (int p = 1; p <= 17; p++) {
            snprintf(ref, sizeof ref, "%.*g", p, v);
            if (strtod(ref, NULL) == v)
                break;
        }
        if (fabs(v) >= 1 && fabs(v) < 1e15) {
            if (strchr(b, 'e') || strlen(b) > strlen(ref) + 15)
                fail_msg("%.17g printed as %s (shortest %s)", v, b, ref);
        } else if (strcmp(b, ref)) {
            fail_msg("%.17g printed as %s, shortest %s", v, b, ref);
        }
    }
    must(run("optimize --no-psd --pop 12 --gens 2 --out n 2>/dev/null"));
    must(run("curves --points 41 -o c.csv && %s eval --no-psd --designs n/pareto.csv -o b.csv "
             "2>/dev/null && %s dyno --cycles 2 -o d.csv",
             bin, bin));
    const char *files[] = {"n/pareto.csv", "n/evaluations.csv", "c.csv", "b.csv", "d.csv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        check_shortest(files[i]);
}

/* The same columns with and without eps_PSD; feasible = every constraint met */
static void fixed_columns_and_feasible(void **state)
{
    (void)state;
    must(run("case default | sed 's/record_s = 2.0;/record_s = 1.5;/' > short.cfg"));
    run_t r = run("optimize -c short.cfg --no-psd --pop 8 --gens 1 --out q 2>/dev/null && %s "
                  "optimize -c short.cfg --pop 8 --gens 1 --out p 2>/dev/null && for f in "
                  "pareto evaluations; do grep -v '^#' q/$f.csv | head -1 > q.$f; grep -v '^#' "
                  "p/$f.csv | head -1 > p.$f; cmp q.$f p.$f || exit 1; done && cat q.evaluations",
                  bin);
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    /* + the mount's travel after psd_excess (issue 21 item 4) */
    assert_non_null(strstr(r.out, ",eps_df,eps_psd,eps_s,band_violation,stress_excess,"
                                  "psd_excess,travel_excess,mount_travel_mm,mount_travel_long_mm,"
                                  "eps_psd_se,eps_psd_long,eps_psd_long_se,feasible,status\n"));
    done(&r);
    /* feasible is 1 exactly when no constraint is violated (both runs) */
    r = run("--version >/dev/null && python3 -c 'import csv, sys\n"
            "n = [0, 0]\n"
            "for path in sys.argv[1:]:\n"
            "    for row in csv.DictReader(l for l in open(path) if l[0] != \"#\"):\n"
            "        if row[\"status\"] != \"ok\": continue\n"
            /* psd_excess blank exactly where the rig did not run (eps_psd
             * blank: --no-psd, or skipped): not judged; it read 0 */
            "        assert (row[\"psd_excess\"] == \"\") == (row[\"eps_psd\"] == \"\"), row\n"
            "        ok = all(float(row[k] or 0) <= 0 for k in (\"band_violation\", "
            "\"stress_excess\", \"psd_excess\"))\n"
            "        assert row[\"feasible\"] == (\"1\" if ok else \"0\"), row\n"
            "        n[ok] += 1\n"
            "print(n[0], n[1])' q/evaluations.csv p/evaluations.csv");
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    int infeasible = 0, feasible = 0;
    assert_int_equal(sscanf(r.out, "%d %d", &infeasible, &feasible), 2);
    assert_true(infeasible > 0 && feasible > 0); /* both kinds seen */
    done(&r);
    /* a --no-psd front ranks (eps_PSD blank: two objectives) */
    r = run("rank q/pareto.csv --weighted-sum 1,1");
    assert_int_equal(r.status, 0);
    done(&r);
}

/* '-' is standard input for every case argument; OUT '-' is stdout; --set
 * on case; help SUB = SUB --help; decimal commas detected */
static void case_dash_help_decimal(void **state)
{
    (void)state;
    must(run("case default | %s case save - a.cfg --set damper.gas_pressure_bar=25 && grep -q "
             "'gas_pressure_bar = 25.0;' a.cfg && %s case save a.cfg - > b.cfg && cmp a.cfg b.cfg "
             "&& %s case check - < a.cfg",
             bin, bin, bin));
    run_t r = run("case save - x.cfg");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "shockopt case: standard input is empty"));
    done(&r);
    r = run("case show --set damper.gas_pressure_bar=2500");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "value 2500 is out of range (allowed [1.5, 500] bar)"));
    done(&r);
    const char *subs[] = {"case", "eval", "curves", "sweep", "rank", "compare", "dyno", "fit"};
    for (size_t i = 0; i < sizeof subs / sizeof subs[0]; i++) {
        run_t a = run("help %s", subs[i]), b = run("%s --help", subs[i]);
        assert_int_equal(a.status, 0);
        assert_string_equal(a.out, b.out);
        char want[64];
        snprintf(want, sizeof want, "usage: shockopt %s", subs[i]);
        assert_non_null(strstr(a.out, want));
        done(&a);
        done(&b);
    }
    r = run("help nonesuch");
    assert_int_equal(r.status, 2);
    done(&r);
    /* -o and --out everywhere a file is written */
    must(run("curves -o o1.csv && %s curves --out o2.csv && cmp o1.csv o2.csv && %s eval --no-psd "
             "-o e1.txt && %s rank --help | grep -q -- '-o, --out\\|-o/--out'",
             bin, bin, bin));
    /* a spreadsheet export with ';' and decimal commas reads as the '.' file */
    write_text("dot.csv", "v,F\n0.13,205\n0.52,440\n1.05,800\n");
    write_text("comma.csv", "v;F\n0,13;205\n0,52;440\n1,05;800\n");
    run_t d = run("compare --measured dot.csv"), c = run("compare --measured comma.csv");
    assert_int_equal(d.status, 0);
    assert_int_equal(c.status, 0);
    assert_non_null(strstr(c.err, "(force-velocity, 3 points): fit "));
    assert_string_equal(body(d.out), body(c.out));
    done(&d);
    done(&c);
}

static int count(const char *s, const char *needle)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, needle)); p++)
        n++;
    return n;
}

/* a failed write is reported once; rank's bad values are usage errors; the
 * model's force at v = 0 prints as 0 in compare as in curves */
static void messages_once_and_rest_force(void **state)
{
    (void)state;
    const char *cmds[] = {"curves", "eval --no-psd", "eval --no-psd --csv", "case default",
                          "sweep --no-psd --set damper.gas_pressure_bar=20,30"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        run_t r = run("%s > /dev/full", cmds[i]);
        if (r.status != 1 || count(r.err, "write error") != 1)
            fail_msg("%s >/dev/full: exit %d: %s", cmds[i], r.status, r.err);
        done(&r);
    }
    must(run("optimize --no-psd --pop 12 --gens 1 --out rk 2>/dev/null"));
    /* and what the case refuses in its preferences (found by review: NaN,
     * negative weights, trailing text and c 0.0001 ranked) */
    const char *bad[] = {"--c -1",
                         "--c x",
                         "--weights 1,1",
                         "--weighted-sum 1",
                         "--ref 1,2,3,4",
                         "--weights 1,1,nan",
                         "--weights -5,1,1",
                         "--weights 1,1,1junk",
                         "--weights 1,1,1,1",
                         "--weighted-sum 1,1junk",
                         "--weighted-sum nan,1",
                         "--c 0.0001",
                         "--ref nan,nan",
                         "--weights 1,,1,1",
                         "--weights 1,1,1,"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        run_t r = run("rank rk/pareto.csv %s", bad[i]);
        if (r.status != 2 || strncmp(r.err, "shockopt rank: ", 15) ||
            !strstr(r.err, "Try 'shockopt rank --help'"))
            fail_msg("rank %s: exit %d: %s", bad[i], r.status, r.err);
        done(&r);
    }
    /* --set words a number out of range as the loader does, and only then:
     * 1e3 for an integer is in range, not a number of that field (found by
     * review: "value 1000 is out of range (allowed 4..50000)") */
    run_t rs = run("eval --no-psd --set optimizer.population=1e3");
    assert_int_equal(rs.status, 2);
    assert_non_null(strstr(rs.err, "'1e3' refused: allowed integers 4..50000"));
    assert_null(strstr(rs.err, "out of range"));
    done(&rs);
    rs = run("eval --no-psd --set optimizer.population=2");
    assert_non_null(
        strstr(rs.err, "optimizer.population: value 2 is out of range (allowed 4..50000)"));
    done(&rs);
    /* the stall rule sees a front that grows beyond the progress box (found
     * by review: seed 11's first generation had one feasible design, its
     * small box left the eps_S 7.5 member found at generation 38 outside,
     * the HV stood still and the run stopped at 100 while the front had
     * grown): the box widens there, the stall window starts again, and the
     * run stops with the front a run without the stall rule has at 150 */
    run_t st = run("optimize --no-psd --pop 5 --gens 150 --seed 11 --threads 1 --out st11");
    assert_int_equal(st.status, 0);
    if (!strstr(st.err, "hypervolume stall after generation 139") ||
        !strstr(st.err, "2 on the front"))
        fail_msg("%s", st.err);
    done(&st);
    st = run("optimize --no-psd --pop 5 --gens 150 --seed 11 --threads 1 --set "
             "optimizer.stall_generations=1000000 --out nost11");
    if (st.status != 0 || !strstr(st.err, "generation limit after generation 150"))
        fail_msg("%s", st.err);
    done(&st);
    st = run("--version >/dev/null; grep -c 'reference .* (from generation 38)$' st11/run.log && "
             "grep -v '^#' st11/pareto.csv > f1.csv && grep -v '^#' nost11/pareto.csv > f2.csv && "
             "cmp f1.csv f2.csv");
    if (st.status != 0)
        fail_msg("the box's widening or the front: %s%s", st.out, st.err);
    done(&st);
    /* a long run does not rewrite its whole memo each generation once that
     * costs (found by review: 3 000 generations fell from 677 to 72
     * evaluations/s); the last generation's files are there all the same */
    st = run("optimize --no-psd --pop 4 --gens 3000 --seed 2 --threads 1 "
             "--set optimizer.seed_weighted_sum=false --set optimizer.stall_generations=100000 "
             "--out long3k");
    assert_int_equal(st.status, 0);
    done(&st);
    st = run(
        "--version > /dev/null; sed -n 's/^files written after \\([0-9]*\\) generations.*/\\1/p' "
        "long3k/run.log; grep -c '^gen' long3k/run.log");
    long written = -1, gens = -1;
    assert_int_equal(sscanf(st.out, "%ld %ld", &written, &gens), 2);
    assert_int_equal(gens, 3001);
    if (!(written >= 1 && written < 3000))
        fail_msg("files written after %ld of 3001 generations", written);
    done(&st);
    st = run("runs show long3k");
    assert_non_null(strstr(st.out, "\ncheckpoint: generation 3000\n"));
    done(&st);
    /* the checkpoint is the last generation's (above): the run finished, a
     * resume has nothing to do and says so (it had re-run it, found by review) */
    st = run("optimize --no-psd --pop 4 --gens 3000 --seed 2 --resume long3k");
    assert_int_equal(st.status, 2);
    assert_non_null(strstr(st.err, "--resume long3k: the run finished (generation limit at "
                                   "generation 3000): nothing to resume"));
    done(&st);
    run_t rc = run("rank rk/pareto.csv --c 0.0001");
    assert_non_null(
        strstr(rc.err, "preferences.minkowski_c: '0.0001' refused: allowed [0.1, 20] or inf"));
    done(&rc);
    must(run("rank rk/pareto.csv --c inf --weights 2,0,1 > /dev/null"));
    /* a front read with another design space is refused, not relabelled
     * (found by review: its thickness columns came out as the other case's) */
    must(run("case default | sed 's/  compression_thickness_mm = \\[0.10, 0.15, 0.20,/"
             "  compression_thickness_mm = [0.12, 0.17, 0.22,/' > other.cfg"));
    rc = run("rank -c other.cfg rk/pareto.csv");
    assert_int_equal(rc.status, 2);
    if (!strstr(rc.err, "rk/pareto.csv:") || !strstr(rc.err, "compression_thickness_mm: ") ||
        !strstr(rc.err, "in this case is 0.") || !strstr(rc.err, "another design space"))
        fail_msg("%s", rc.err);
    done(&rc);
    /* one prefix, the option named once */
    const struct {
        const char *cmd, *want;
    } msg[] = {
        {"robust --design foo", "shockopt robust: --design 'foo': no design of that name"},
        {"sensitivity --design 1,2", "shockopt sensitivity: --design '1,2': expected 6"},
        {"eval --no-psd --design '3 7 3'", "shockopt eval: --design '3 7 3': expected 6"},
    };
    for (size_t i = 0; i < sizeof msg / sizeof msg[0]; i++) {
        run_t r = run("%s", msg[i].cmd);
        if (r.status != 2 || strncmp(r.err, msg[i].want, strlen(msg[i].want)) ||
            count(r.err, "--design") != 1)
            fail_msg("%s: exit %d: %s", msg[i].cmd, r.status, r.err);
        done(&r);
    }
    /* optimize and enumerate: the run set-up's messages carry the command too */
    const struct {
        const char *cmd, *want;
    } runmsg[] = {
        {"optimize --pop x", "shockopt optimize: --pop 'x' must be a non-negative integer\n"
                             "Try 'shockopt optimize --help'"},
        {"enumerate --threads 1x", "shockopt enumerate: --threads '1x' must be"},
        {"enumerate --no-psd --out /proc/nonexistent/x",
         "shockopt enumerate: /proc/nonexistent/x: cannot create the output directory"},
        {"optimize --resume no-such-dir", "shockopt optimize: --resume no-such-dir: "},
    };
    for (size_t i = 0; i < sizeof runmsg / sizeof runmsg[0]; i++) {
        run_t r = run("%s", runmsg[i].cmd);
        if (r.status != 2 || strncmp(r.err, runmsg[i].want, strlen(runmsg[i].want)))
            fail_msg("%s: exit %d: %s", runmsg[i].cmd, r.status, r.err);
        done(&r);
    }
    write_text("rest.csv", "v,F\n-0.13,-362\n0,0\n0.13,200\n");
    run_t r = run("compare --measured rest.csv");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\n0,0,0,0,\n"));
    done(&r);
}

/* robust and sensitivity take -o/--out like every command; a typo is one
 * line and a hint, not the whole help */
static void robust_out(void **state)
{
    (void)state;
    must(run("robust --samples 40 --csv > r1.csv && %s robust --samples 40 --csv -o r2.csv && "
             "cmp r1.csv r2.csv && %s sensitivity --samples 16 --boot 4 > s1.txt && %s "
             "sensitivity --samples 16 --boot 4 --out s2.txt && cmp s1.txt s2.txt && test -s "
             "s2.txt",
             bin, bin, bin));
    run_t r = run("robust --samples 40 -o /dev/full");
    assert_int_equal(r.status, 1);
    assert_non_null(strstr(r.err, "shockopt robust: /dev/full: write error"));
    done(&r);
    r = run("sensitivity --frob");
    assert_int_equal(r.status, 2);
    assert_string_equal(r.err, "shockopt sensitivity: unrecognized option '--frob'\n"
                               "Try 'shockopt sensitivity --help'\n");
    done(&r);
}

/* A refined front is judged on its long record throughout (found by review):
 * the named reference design's P0 is its long-record objectives (#19 on the
 * front is no distance from itself), rank scores it there and says the
 * front's record, evaluations.csv's `feasible` of a design re-run there is
 * the long record's verdict (a travel over the limit there: 0), and rank
 * refuses a front whose objectives the case would change. */
static void refined_front_judged_on_its_record(void **state)
{
    (void)state;
    run_t r = run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
                  "compression_thickness_mm = [0.15, 0.20];/' -e 's/compression_discs = \\[.*\\];/"
                  "compression_discs = [4, 7];/' -e 's/rebound_thickness_mm = \\[.*\\];/"
                  "rebound_thickness_mm = [0.15, 0.20, 0.25];/' -e 's/rebound_discs = \\[.*\\];/"
                  "rebound_discs = [4, 8, 9, 10];/' -e 's/top_mount_force_factor = \\[.*\\];/"
                  "top_mount_force_factor = [0.1];/' -e 's/top_mount_displacement_factor = "
                  "\\[.*\\];/top_mount_displacement_factor = [0.8, 1.0];/' -e "
                  "'s/levels = \\[3, 7, 3, 4, 1, 8\\]/levels = [2, 2, 2, 1, 1, 1]/' -e "
                  "'s/levels = \\[3, 7, 3, 5, 2, 8\\]/levels = [2, 2, 2, 2, 1, 1]/' -e "
                  "'s/levels = \\[2, 7, 4, 8, 1, 8\\]/levels = [1, 2, 3, 2, 1, 1]/' > lr.cfg && "
                  "%s enumerate -c lr.cfg --set constraints.mount_travel_mm=1.25 --set "
                  "preferences.reference=19 --set preferences.normalize=false --out lr "
                  ">/dev/null 2>&1 && grep -v '^#' lr/pareto.csv",
                  bin);
    assert_int_equal(r.status, 0);
    /* #19 ([2 2 2 1 1 1] here) ranks first at distance 0 from itself, at 32 s */
    assert_non_null(strstr(r.out, "\n1,1,0,2,2,2,1,1,1,"));
    done(&r);
    r = run("rank lr/pareto.csv -c lr.cfg --ref 19 --no-normalize --set "
            "constraints.mount_travel_mm=1.25");
    assert_int_equal(r.status, 0);
    const char *row = strstr(r.out, "\n1,");
    assert_non_null(row);
    assert_int_equal(strncmp(row, "\n1,1,0,2,2,2,1,1,1,", 19), 0);
    /* psd_record_s, the 23rd column, is the front's 32 s (it said 2) */
    const char *q = row + 1;
    for (int k = 0; k < 22; k++)
        q = strchr(q, ',') + 1;
    assert_int_equal(strncmp(q, "32,", 3), 0);
    done(&r);
    /* every design re-run at 32 s over the 1.25 mm travel limit there is infeasible */
    r = run("--version >/dev/null; python3 -c \"import csv; rows = [r for r in "
            "csv.DictReader(l for l in open('lr/evaluations.csv') if l[0] != '#') if "
            "r['mount_travel_long_mm']]; print(len(rows), sum(1 for r in rows if "
            "float(r['mount_travel_long_mm']) > 1.25), sum(1 for r in rows if "
            "float(r['mount_travel_long_mm']) > 1.25 and r['feasible'] == '1'))\"");
    assert_int_equal(r.status, 0);
    int re = 0, over = 0, over_ok = -1;
    assert_int_equal(sscanf(r.out, "%d %d %d", &re, &over, &over_ok), 3);
    if (!(re >= 5 && over >= 2 && over_ok == 0))
        fail_msg("re-run %d, over the limit %d, of them feasible %d", re, over, over_ok);
    done(&r);
    /* an empty front made with the rig reads (no row says the objectives:
     * its header's 3 were refused as not 2, found by review) */
    r = run("optimize --pop 8 --gens 1 --threads 1 --set constraints.max_stress_MPa=100 --set "
            "excitation.long_record_s=0 --set optimizer.seed_weighted_sum=false --out ef "
            ">/dev/null 2>&1; %s rank ef/pareto.csv --set constraints.max_stress_MPa=100",
            bin);
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.err, "objectives"));
    done(&r);
    r = run("rank lr/pareto.csv -c lr.cfg --set optimizer.travel_objective=true");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "lr/pareto.csv: the front was made with 3 objectives (its "
                                  "'# settings' line), but this case gives 4"));
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_headers_everywhere),
        cmocka_unit_test(readers_and_threads),
        cmocka_unit_test(eval_designs_batch),
        cmocka_unit_test(eval_designs_bad_rows),
        cmocka_unit_test(numbers_one_format),
        cmocka_unit_test(fixed_columns_and_feasible),
        cmocka_unit_test(case_dash_help_decimal),
        cmocka_unit_test(messages_once_and_rest_force),
        cmocka_unit_test(robust_out),
        cmocka_unit_test(refined_front_judged_on_its_record),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
