/* The one thread limit (opt/opt_limits.h) end to end: every command's
 * --threads, the case's optimizer.threads and a checkpoint's run record are
 * refused above it with the allowed range (exit 2, nothing written); 0 is one
 * per online core everywhere; the pool's users (eval --designs, sweep,
 * robust, sensitivity) give the same bytes for any thread count. */
#include "test_util.h"

#include "cli_harness.h"

#include <string.h>

static int setup(void **state)
{
    (void)state;
    return harness_open("cli_threads");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

static void must(run_t r)
{
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
}

static const char *const range = "is out of range (allowed 0..1024; 0 = one per online core)";

/* Every command that takes --threads: above the limit, below zero, not a
 * number: exit 2 with the range and the help hint, before anything runs. */
static void every_command_refuses(void **state)
{
    (void)state;
    must(run("case default > c.cfg && printf 'x1,x2,x3,x4,x5,x6\\n3,7,3,4,1,8\\n' > one.csv"));
    const char *cmds[] = {"optimize --no-psd --pop 8 --gens 1 --out o",
                          "enumerate --no-psd --out e",
                          "robust --samples 20",
                          "sensitivity --samples 16 --boot 2",
                          "eval --no-psd --designs one.csv",
                          "sweep --no-psd --set damper.gas_pressure_bar=10:40:2"};
    const char *bad[] = {"1025", "3000", "100000", "-1"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char sub[32];
        sscanf(cmds[i], "%31s", sub);
        for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            run_t r = run("%s --threads %s", cmds[i], bad[k]);
            char want[256], hint[64];
            /* the option table's message (src/cli_parse.c), the same for every command */
            snprintf(want, sizeof want,
                     "shockopt %s: --threads '%s' must be an integer in 0..1024\n", sub, bad[k]);
            snprintf(hint, sizeof hint, "Try 'shockopt %s --help'", sub);
            if (r.status != 2 || strncmp(r.err, want, strlen(want)) || !strstr(r.err, hint) ||
                *r.out)
                fail_msg("%s --threads %s: exit %d: %s", cmds[i], bad[k], r.status, r.err);
            done(&r);
        }
        run_t r = run("%s --threads 2x", cmds[i]);
        char want[160];
        snprintf(want, sizeof want, "shockopt %s: --threads '2x' must be an integer in 0..1024\n",
                 sub);
        if (r.status != 2 || strncmp(r.err, want, strlen(want)))
            fail_msg("%s --threads 2x: exit %d: %s", cmds[i], r.status, r.err);
        done(&r);
    }
    /* nothing was written: no run directory */
    must(run("--version >/dev/null; test ! -e o && test ! -e e"));
}

/* optimizer.threads in a case file and by --set: the same rule, named with
 * file, line and key (the TUI's Optimize screen edits it by these rules). */
static void case_file_refuses(void **state)
{
    (void)state;
    must(run("case default | sed 's/^\\( *threads = \\).*/\\11025;/' > big.cfg && grep -q "
             "'threads = 1025;' big.cfg && %s case default | sed "
             "'s/^\\( *threads = \\).*/\\11024;/' > max.cfg",
             bin));
    run_t line = run("case default | grep -n '^ *threads = ' | cut -d: -f1");
    int n = atoi(line.out);
    assert_true(n > 0);
    done(&line);
    char want[160];
    snprintf(want, sizeof want,
             "big.cfg:%d: optimizer.threads: value 1025 is out of range (allowed 0..1024)", n);
    const char *cmds[] = {"case check big.cfg", "optimize -c big.cfg --no-psd --pop 8 --out o2",
                          "enumerate -c big.cfg --no-psd --out e2"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        run_t r = run("%s", cmds[i]);
        if (r.status != 2 || !strstr(r.err, want))
            fail_msg("%s: exit %d: %s (expected '%s')", cmds[i], r.status, r.err, want);
        done(&r);
    }
    run_t r = run("optimize --no-psd --pop 8 --set optimizer.threads=100000 --out o3");
    assert_int_equal(r.status, 2);
    assert_non_null(
        strstr(r.err, "optimizer.threads: value 100000 is out of range (allowed 0..1024)"));
    done(&r);
    must(run("case check max.cfg && test ! -e o2 && test ! -e e2 && test ! -e o3"));
}

/* A checkpoint whose run record says threads=100000: resume refuses it,
 * naming the file; --threads on the command line replaces it. */
static void checkpoint_refuses(void **state)
{
    (void)state;
    must(run("optimize --no-psd --pop 8 --gens 2 --threads 1 --out ck 2>/dev/null && grep -q "
             "'\"threads=1\"' ck/checkpoint.cfg && cp -r ck ck2 && sed -i "
             "'s/\"threads=1\"/\"threads=100000\"/' ck2/checkpoint.cfg"));
    run_t r = run("optimize --resume ck2");
    char want[200];
    snprintf(want, sizeof want,
             "shockopt optimize: ck2/checkpoint.cfg: run record: threads 100000 %s", range);
    if (r.status != 2 || strncmp(r.err, want, strlen(want)))
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    /* --threads given again is taken over the checkpoint's: the resume gets
     * past the record to the run's own state, which is finished (nothing to
     * resume since a finished run is refused; its files as they were) */
    r = run("optimize --resume ck2 --threads 2; cmp ck/pareto.csv ck2/pareto.csv && echo same");
    if (!strstr(r.err, "--resume ck2: the run finished") || strstr(r.err, "threads 100000") ||
        !strstr(r.out, "same"))
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
}

/* The pool's users: 0 (one per core), 1 and more threads than jobs give the
 * same file. */
static void pool_users_any_threads(void **state)
{
    (void)state;
    must(run("--version >/dev/null && printf "
             "'x1,x2,x3,x4,x5,x6\\n3,7,3,4,1,8\\n3,7,3,5,2,8\\n2,7,4,8,1,8\\n' > three.csv"));
    must(run("eval --no-psd --designs three.csv --threads 1 -o b1.csv && %s eval --no-psd "
             "--designs three.csv --threads 0 -o b0.csv && %s eval --no-psd --designs three.csv "
             "--threads 7 -o b7.csv && cmp b1.csv b0.csv && cmp b1.csv b7.csv",
             bin, bin));
    const char *sw = "sweep --no-psd --set damper.gas_pressure_bar=10:40:3";
    must(run("%s --threads 1 -o s1.csv 2>/dev/null && %s %s --threads 0 -o s0.csv 2>/dev/null && "
             "%s %s --threads 9 -o s9.csv 2>/dev/null && cmp s1.csv s0.csv && cmp s1.csv s9.csv",
             sw, bin, sw, bin, sw));
    /* robust beyond its old cap of 64 threads */
    must(run("robust --samples 200 --csv --threads 1 > r1.csv && %s robust --samples 200 --csv "
             "--threads 100 > r100.csv && %s robust --samples 200 --csv --threads 0 > r0.csv && "
             "cmp r1.csv r100.csv && cmp r1.csv r0.csv",
             bin, bin));
    must(run("sensitivity --samples 16 --boot 8 --csv --threads 1 > z1.csv && %s sensitivity "
             "--samples 16 --boot 8 --csv --threads 3 > z3.csv && cmp z1.csv z3.csv",
             bin));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_command_refuses),
        cmocka_unit_test(case_file_refuses),
        cmocka_unit_test(checkpoint_refuses),
        cmocka_unit_test(pool_users_any_threads),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
