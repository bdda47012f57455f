/* enumerate --race (issue 22 item 1): the separable enumeration gives the
 * full enumeration's front on a reduced paper space at a 2 s screen and an
 * 8 s long record, byte for byte, with fewer long-record runs than designs;
 * what depends on the mount per design is refused.  The whole paper space,
 * seeds 1-5: bench/bench_race.sh (on demand, minutes). */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "cli_harness.h"

static int setup(void **state)
{
    (void)state;
    return harness_open("race");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

/* The paper case on 2 x 2 compression, 3 x 3 rebound stacks (2 and 3 of them
 * in the band) and 2 x 2 top mounts: 24 designs on the rig. */
/* The test directory's file rel holds text (else the test fails showing it). */
static void file_has(const char *rel, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, rel);
    char *got = slurp(path);
    if (!strstr(got, text))
        fail_msg("%s has no \"%s\": %s", rel, text, got);
    free(got);
}

static void write_case(void)
{
    run_t r = run("case default | sed -e 's/compression_thickness_mm = \\[.*\\];/"
                  "compression_thickness_mm = [0.20, 0.25];/' -e 's/compression_discs = \\[.*\\];/"
                  "compression_discs = [4, 7];/' -e 's/rebound_thickness_mm = \\[.*\\];/"
                  "rebound_thickness_mm = [0.15, 0.20, 0.25];/' -e 's/rebound_discs = \\[.*\\];/"
                  "rebound_discs = [2, 4, 9];/' -e 's/top_mount_force_factor = \\[.*\\];/"
                  "top_mount_force_factor = [0.1, 1.0];/' -e "
                  "'s/top_mount_displacement_factor = \\[.*\\];/"
                  "top_mount_displacement_factor = [0.5, 1.0];/' -e "
                  "'s/levels = \\[[0-9, ]*\\];/levels = [1, 1, 1, 1, 1, 1];/' -e "
                  "'s/long_record_s = [0-9.]*;/long_record_s = 8.0;/' > r.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
}

static void race_gives_the_full_front(void **state)
{
    (void)state;
    write_case();
    run_t r = run("enumerate -c r.cfg --threads 2 --race --out race");
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_non_null(strstr(r.err, "separable enumerate: 144 designs, 6 pairs feasible"));
    done(&r);
    r = run("enumerate -c r.cfg --threads 2 --out full && cmp race/pareto.csv full/pareto.csv && "
            "cmp race/result.cfg full/result.cfg && "
            "cut -d, -f1-21,23,26- race/evaluations.csv > race.cut && "
            "cut -d, -f1-21,23,26- full/evaluations.csv > full.cut && cmp race.cut full.cut && "
            "grep -vc '^#' race.cut");
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    assert_non_null(strstr(r.out, "145\n")); /* the header and every design */
    done(&r);
    char path[512];
    snprintf(path, sizeof path, "%s/race/run.log", dir);
    char *log = slurp(path);
    const char *at = strstr(log, "6 feasible; rig runs 24 at 2 s, ");
    if (!at)
        fail_msg("race/run.log: %s", log);
    int long_runs = -1;
    assert_int_equal(sscanf(at, "6 feasible; rig runs 24 at 2 s, %d at 8 s", &long_runs), 1);
    assert_true(long_runs > 0 && long_runs < 24); /* the race dropped designs at 2 s */
    assert_non_null(strstr(log, "simulated s; margin "));
    free(log);
    /* progress.cfg: the refined front of the 24 feasible designs screened, as
     * the full enumeration's refine says it */
    file_has("race/progress.cfg", "refine_screened = 24L;");
    file_has("full/progress.cfg", "refine_screened = 24L;");
    file_has("full/run.log", "rig runs 24 at 2 s, "); /* the full one's cost too */
}

/* A cancelled race keeps what it evaluated, as a cancelled enumerate does:
 * the memo's short-record front is the result (found by review: a SIGTERM
 * during rung 0 wrote empty files).  SIGINT once progress.cfg shows rung 0
 * under way (its 1 800 rig runs take ~10 s on 2 threads, more under ASan). */
static void a_cancelled_race_keeps_what_it_evaluated(void **state)
{
    (void)state;
    run_t r = run("enumerate --threads 2 --race --out rc & pid=$!; for i in $(seq 1200); do "
                  "cp rc/progress.cfg mid.cfg 2>/dev/null && grep -q 'refine_done = [1-9]' "
                  "mid.cfg && grep -q '^eta = [0-9]' mid.cfg && break; sleep 0.05; done; "
                  "kill -INT $pid; wait $pid");
    assert_int_equal(r.status, 130);
    /* while it refines, the ETA is the pass's own pace (it said the last
     * generation's 0, then, in a race's rung 0, the machine's uptime over the
     * designs done: found by review): positive, and no more than the run's
     * whole elapsed time per design done, twice over, for those left */
    run_t eta = run("--version >/dev/null; for k in eta elapsed refine_done refine_total; do sed "
                    "-n \"s/^$k = \\(.*\\);$/\\1/p\" mid.cfg | tr -d L; done | tr '\\n' ' '");
    double eta_s = 0, elapsed = 0, rdone = 0, rtotal = 0;
    if (sscanf(eta.out, "%lf %lf %lf %lf", &eta_s, &elapsed, &rdone, &rtotal) != 4 ||
        !(eta_s > 0 && rdone > 0 && rtotal > rdone &&
          eta_s <= 2 * elapsed / rdone * (rtotal - rdone)))
        fail_msg("eta, elapsed, done, total in progress.cfg while refining: '%s'", eta.out);
    print_message("while refining: eta %.3g s, elapsed %.3g s, %g of %g\n", eta_s, elapsed, rdone,
                  rtotal);
    done(&eta);
    if (!strstr(r.err, "(cancelled),") || !strstr(r.err, "on the partial front") ||
        strstr(r.err, " 0 on the partial front"))
        fail_msg("%s", r.err);
    done(&r);
    r = run("--version >/dev/null; grep -v '^#' rc/evaluations.csv | awk -F, 'NR > 1 && $15 != "
            "\"\"' | wc -l");
    long raced = strtol(r.out, NULL, 10);
    assert_true(raced > 0 && raced < 1800); /* some of rung 0's designs, with their eps_PSD */
    done(&r);
}

/* optimizer.refine_race in the full enumeration: the screen's feasible
 * designs are the separable enumeration's (every mount of every feasible
 * pair) with the same short-record values, so the refinement's race is
 * --race's, and so are the files (the case's digest aside: it differs by the
 * setting) and the rungs' runs. */
static void refine_race_of_the_full_enumeration_is_the_race(void **state)
{
    (void)state;
    run_t r =
        run("enumerate -c r.cfg --threads 2 --race --out race2 && "
            "\"$SHOCKOPT_BIN\" enumerate -c r.cfg --threads 2 --set optimizer.refine_race=true "
            "--out rr && "
            "for f in pareto evaluations; do grep -v '^#' race2/$f.csv > a.csv; "
            "grep -v '^#' rr/$f.csv > b.csv; cmp a.csv b.csv || exit 1; done");
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    assert_non_null(strstr(r.err, "refine: 24 feasible designs of 6 stack pairs raced from 2 s"));
    done(&r);
    char path[512];
    snprintf(path, sizeof path, "%s/race2/run.log", dir);
    char *log = slurp(path);
    int n8 = -1, n8r = -1, cmp = -1, cmpr = -1;
    double k = 0, kr = 1;
    const char *at = strstr(log, "rig runs 24 at 2 s, ");
    assert_non_null(at);
    assert_int_equal(sscanf(at, "rig runs 24 at 2 s, %d at 8 s", &n8), 1);
    at = strstr(log, "; margin ");
    assert_non_null(at);
    /* the 2 s rung's margin from Student's t with its 7 segments' 6 df */
    assert_int_equal(sscanf(at,
                            "; margin %lg (2 s) paired SE (alpha 0.05, Bonferroni; Student's t, "
                            "6 df), %d",
                            &k, &cmp),
                     2);
    free(log);
    snprintf(path, sizeof path, "%s/rr/run.log", dir);
    log = slurp(path);
    at = strstr(log, "rig runs 24 at 2 s, ");
    if (!at)
        fail_msg("rr/run.log: %s", log);
    assert_int_equal(sscanf(at, "rig runs 24 at 2 s, %d at 8 s", &n8r), 1);
    at = strstr(log, "refine raced 24 feasible designs of 6 stack pairs: margin ");
    assert_non_null(at);
    assert_int_equal(sscanf(at,
                            "refine raced 24 feasible designs of 6 stack pairs: margin %lg "
                            "(2 s) paired SE (alpha 0.05, Bonferroni; Student's t, 6 df), %d",
                            &kr, &cmpr),
                     2);
    free(log);
    assert_int_equal(n8r, n8);
    assert_int_equal(cmpr, cmp);
    assert_true(kr == k);
}

/* optimize --race: the setting in the checkpoint's --set list (a resume
 * refines the same way), the race in run.log, the front from the long
 * record; refused with --resume, and where the mount is judged per design
 * before any evaluation (exit 2). */
static void optimize_race_refines_by_racing(void **state)
{
    (void)state;
    run_t r = run("optimize -c r.cfg --race --pop 8 --gens 3 --seed 1 --threads 2 --out or");
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    assert_non_null(strstr(r.err, "refine: racing the screened designs by stack pair"));
    done(&r);
    char path[512];
    file_has("or/checkpoint.cfg", "optimizer.refine_race=true");
    file_has("or/run.log", "refine raced ");
    /* every front row's eps_PSD from the 8 s record */
    snprintf(path, sizeof path, "%s/or/pareto.csv", dir);
    char *text = slurp(path);
    int col = -1, rows = 0;
    for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
        if (line[0] == '#')
            continue;
        char *field = line;
        for (int i = 0; field; i++) {
            char *next = strchr(field, ',');
            size_t len = next ? (size_t)(next - field) : strlen(field);
            if (col < 0 && len == 12 && !strncmp(field, "psd_record_s", 12))
                col = i;
            else if (col >= 0 && i == col) {
                assert_true(len == 1 && field[0] == '8');
                rows++;
            }
            field = next ? next + 1 : NULL;
        }
    }
    free(text);
    assert_true(col >= 0 && rows > 0);
    /* the same designs as the refine finds on this seed (README's figures say
     * so on the paper case), but from the race: the log above */
    r = run("optimize -c r.cfg --pop 8 --gens 3 --seed 1 --threads 2 --out op && "
            "grep -v '^#' or/pareto.csv > a.csv && grep -v '^#' op/pareto.csv > b.csv && "
            "cmp a.csv b.csv");
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
    r = run("optimize --resume or --race");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--race conflicts with --resume"));
    done(&r);
    r = run("optimize -c r.cfg --race --set constraints.mount_travel_mm=1.0 --pop 8 --gens 1 "
            "--out otl");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "optimizer.refine_race: "));
    assert_non_null(strstr(r.err, "judge each mount: set it false"));
    done(&r);
    snprintf(path, sizeof path, "%s/otl/evaluations.csv", dir);
    assert_int_equal(access(path, F_OK), -1); /* refused before any evaluation */
    /* no refinement, nothing to refuse: --no-psd and no long record run */
    r = run("optimize -c r.cfg --race --no-psd --pop 8 --gens 1 --out onp && "
            "\"$SHOCKOPT_BIN\" optimize -c r.cfg --race --set excitation.long_record_s=0 --pop 8 "
            "--gens 1 --out onl");
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    assert_non_null(
        strstr(r.err, "this run has no refinement (no rig: --no-psd): nothing to race"));
    assert_non_null(strstr(r.err, "this run has no refinement (no long record: "));
    assert_null(strstr(r.err, "refine raced"));
    done(&r);
}

static void race_refuses_the_mount_judged_per_design(void **state)
{
    (void)state;
    run_t r = run("enumerate --race --no-psd --out np");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--race: it races on the rig up to a long record"));
    done(&r);
    r = run("enumerate --race --set constraints.mount_travel_mm=1.0 --out tl");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "use the full enumerate"));
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(race_gives_the_full_front),
        cmocka_unit_test(a_cancelled_race_keeps_what_it_evaluated),
        cmocka_unit_test(refine_race_of_the_full_enumeration_is_the_race),
        cmocka_unit_test(optimize_race_refines_by_racing),
        cmocka_unit_test(race_refuses_the_mount_judged_per_design),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
