/* Runs that survive the terminal (issue 20), end to end with the binary:
 * one writer per run directory (a second resume is refused while the run
 * goes; `kill -9` leaves a stale lock that `runs list` reports and that a
 * resume replaces, the files then those of a run never stopped); --detach
 * (its own session, deaf to SIGHUP, the directory printed; the same files
 * as in the foreground, '#' lines aside); the runs folder (--runs-dir,
 * SHOCKOPT_RUNS_DIR, XDG_STATE_HOME, HOME; CASE-DATE-TIME names); runs
 * list/show/stop/resume/wait, text and --json; a damaged progress.cfg. */
#include <errno.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <cmocka.h>

#include "cli_harness.h"

/* "shockopt ARGS" started in the test directory (exec: its pid is
 * shockopt's), stdout and stderr to bg.out and bg.err. */
static pid_t start(const char *args)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "cd %s && exec %s %s >bg.out 2>bg.err </dev/null", dir, bin, args);
    pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    assert_true(pid > 0);
    return pid;
}

static char *slurp_in(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return slurp(path);
}

/* The last generation OUT/run.log reports ("gen N, ..." after each one,
 * line-buffered), -1 before the first.  Not the checkpoint's: a run's files
 * are not written after every generation once they cost (study/run.c); the
 * first generation's always are. */
static int log_generation(const char *out)
{
    char name[300];
    snprintf(name, sizeof name, "%s/run.log", out);
    char *s = slurp_in(name);
    int g = -1;
    for (const char *p = s ? s : ""; (p = strstr(p, "\ngen ")); p += 5)
        g = atoi(p + 5);
    free(s);
    return g;
}

/* The generation of OUT/checkpoint.cfg, -1 without one. */
static int checkpoint_generation(const char *out)
{
    char name[300];
    snprintf(name, sizeof name, "%s/checkpoint.cfg", out);
    char *s = slurp_in(name);
    const char *p = s ? strstr(s, "\n  generation = ") : NULL;
    int g = p ? atoi(p + 16) : -1;
    free(s);
    return g;
}

/* The generation `runs show OUT` gives as its checkpoint's, -1 without one. */
static int shown_checkpoint(const char *out)
{
    run_t r = run("runs show %s", out);
    const char *p = strstr(r.out, "\ncheckpoint: generation ");
    int g = p ? atoi(p + 24) : -1;
    done(&r);
    return g;
}

/* Poll (1 ms) until OUT's run.log reports generation >= at; pid must not end. */
static void wait_generation(pid_t pid, const char *out, int at)
{
    struct timespec nap = {0, 1000000};
    int st;
    for (long i = 0; log_generation(out) < at; i++) {
        if (waitpid(pid, &st, WNOHANG) == pid || i > 120000)
            fail_msg("%s: the run ended or hung before generation %d", out, at);
        nanosleep(&nap, NULL);
    }
}

/* pareto.csv, evaluations.csv and result.cfg of a and b: the same bytes
 * below the '#' lines. */
static void same_results(const char *a, const char *b)
{
    const char *files[] = {"pareto.csv", "evaluations.csv", "result.cfg"};
    for (int i = 0; i < 3; i++) {
        char pa[600], pb[600];
        snprintf(pa, sizeof pa, "%s/%s", a, files[i]);
        snprintf(pb, sizeof pb, "%s/%s", b, files[i]);
        char *x = slurp_in(pa), *y = slurp_in(pb);
        if (!x[0] || strcmp(body(x), body(y)))
            fail_msg("%s differs between %s and %s (or is missing)", files[i], a, b);
        free(x);
        free(y);
    }
}

static char folder[300]; /* SHOCKOPT_RUNS_DIR of every command here */

static int setup(void **state)
{
    (void)state;
    if (harness_open("runs"))
        return -1;
    snprintf(folder, sizeof folder, "%s/folder", dir);
    return setenv("SHOCKOPT_RUNS_DIR", folder, 1);
}

/* The stdout of a command, its last newline cut (a detached run's directory). */
static char *line_of(run_t *r)
{
    char *s = strdup(r->out);
    s[strcspn(s, "\n")] = '\0';
    return s;
}

/* A shell command (not the binary's arguments) in the test directory. */
static run_t sh(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static run_t sh(const char *fmt, ...)
{
    char args[4096], cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "cd %s && { %s ; } >%s/stdout 2>%s/stderr </dev/null", dir, args, dir,
             dir);
    int st = system(cmd);
    char o[600], e[600];
    snprintf(o, sizeof o, "%s/stdout", dir);
    snprintf(e, sizeof e, "%s/stderr", dir);
    run_t r = {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
    return r;
}

/* /proc/PID/stat's session (field 6). */
static long session_of(long pid)
{
    char path[64], s[1024] = "";
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *f = fopen(path, "r"); /* a size of 0: read, not slurped */
    if (!f || !fgets(s, sizeof s, f))
        s[0] = '\0';
    if (f)
        fclose(f);
    const char *p = strrchr(s, ')');
    long sid = -1;
    if (!p || sscanf(p + 1, " %*c %*d %*d %ld", &sid) != 1)
        sid = -1;
    return sid;
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

#define QS_OPTS "--no-psd --pop 40 --gens 20 --threads 2"

/* ref/: the run of QS_OPTS never stopped, in the foreground (made once). */
static void reference(void)
{
    static int made;
    if (made++)
        return;
    run_t r = run("optimize " QS_OPTS " --out ref");
    assert_int_equal(r.status, 0);
    done(&r);
}

/* A second resume while the run goes is refused (exit 2, the holder named,
 * nothing touched); after kill -9 the lock is stale: a resume says so,
 * replaces it and ends with the files of the run never stopped. */
static void kill9_leaves_a_stale_lock_resume_recovers(void **state)
{
    (void)state;
    reference();
    pid_t pid = start("optimize " QS_OPTS " --out k9");
    run_t r;
    wait_generation(pid, "k9", 2);
    r = run("optimize --resume k9");
    char holder[64];
    snprintf(holder, sizeof holder, "in use by optimize pid %ld on host", (long)pid);
    if (r.status != 2 || !strstr(r.err, holder))
        fail_msg("a second writer: exit %d: %s", r.status, r.err);
    done(&r);
    assert_int_equal(kill(pid, SIGKILL), 0);
    assert_int_equal(waitpid(pid, NULL, 0), pid);
    char *lock = slurp_in("k9/run.lock");
    assert_non_null(strstr(lock, "command optimize"));
    free(lock);
    r = run("optimize --resume k9");
    snprintf(holder, sizeof holder, "was stale (optimize pid %ld on host", (long)pid);
    if (r.status != 0 || !strstr(r.err, holder) || !strstr(r.err, "the process is gone): replaced"))
        fail_msg("resume after kill -9: exit %d: %s", r.status, r.err);
    done(&r);
    char *log = slurp_in("k9/run.log");
    assert_non_null(strstr(log, holder));
    free(log);
    char *gone = slurp_in("k9/run.lock");
    assert_string_equal(gone, "");
    free(gone);
    same_results("ref", "k9");
}

/* kill -9 of a detached run: `runs list` says stale (the process gone, how
 * to go on), `runs resume NAME` continues it in the background, `runs wait`
 * says finished: the files of the run never stopped. */
static void runs_list_reports_stale_resume_recovers(void **state)
{
    (void)state;
    reference();
    run_t r = run("optimize " QS_OPTS " --detach --out det9");
    assert_int_equal(r.status, 0);
    char *where = line_of(&r);
    done(&r);
    char *lock = NULL;
    for (int i = 0; i < 2000 && !(lock && strstr(lock, "pid ")); i++) {
        free(lock);
        lock = slurp_in("det9/run.lock");
    }
    long pid = atol(strstr(lock, "pid ") + 4);
    free(lock);
    struct timespec nap = {0, 1000000};
    for (long i = 0; log_generation("det9") < 2 && i < 120000; i++)
        nanosleep(&nap, NULL);
    assert_int_equal(kill((pid_t)pid, SIGKILL), 0);
    r = run("runs list");
    for (int i = 0; i < 200 && !strstr(r.out, "stale: det9: "); i++) {
        done(&r);
        r = run("runs list");
    }
    if (!strstr(r.out, " stale ") || !strstr(r.out, "stale: det9: optimize pid") ||
        !strstr(r.out, "the process is gone; shockopt runs resume continues it"))
        fail_msg("runs list after kill -9:\n%s%s", r.out, r.err);
    done(&r);
    r = run("runs list --json");
    assert_non_null(strstr(r.out, "\"name\": \"det9\", \"state\": \"stale\""));
    done(&r);
    /* what the kill lost: progress.cfg is written just after each
     * checkpoint, so it names the checkpoint's generation, or the one
     * written before when the kill fell between the two: here the previous
     * generation, as the kill comes within the run's first second of writing
     * (study/run.c: every generation's files written) */
    int kept = checkpoint_generation("det9"), shown = shown_checkpoint("det9");
    if (kept < 0 || shown > kept || shown < kept - 1)
        fail_msg("runs show det9: checkpoint at generation %d, the file's %d", shown, kept);
    r = run("runs resume det9");
    if (r.status != 0 || strncmp(r.out, where, strlen(where)) || !strstr(r.err, "was stale"))
        fail_msg("runs resume: exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
    r = run("runs wait det9");
    if (r.status != 0 || !strstr(r.out, "det9: finished"))
        fail_msg("runs wait: exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
    same_results("ref", "det9");
    free(where);
}

/* --detach: the directory printed (absolute), the run in a session of its
 * own that a SIGHUP does not end, listed through a link in the runs folder;
 * the same pareto.csv, evaluations.csv and result.cfg as in the foreground.
 * Stopped by `runs stop` (exit 130 through `runs wait`) and resumed by
 * `runs resume`: the files of the run never stopped. */
static void detach_gives_the_foreground_files(void **state)
{
    (void)state;
    reference();
    run_t r = run("optimize " QS_OPTS " --detach --out bg");
    char want[600];
    snprintf(want, sizeof want, "%s/bg\n", dir);
    if (r.status != 0 || strcmp(r.out, want) || !strstr(r.err, "running in the background as pid"))
        fail_msg("exit %d: [%s] %s", r.status, r.out, r.err);
    long pid = atol(strstr(r.err, "as pid ") + 7);
    done(&r);
    assert_int_equal(session_of(pid), pid);
    assert_int_equal(kill((pid_t)pid, SIGHUP), 0);
    char link[700];
    snprintf(link, sizeof link, "%s/bg", folder);
    r = run("runs wait bg");
    if (r.status != 0 || !strstr(r.out, "bg: finished"))
        fail_msg("runs wait: exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    same_results("ref", "bg");
    char *log = slurp_in("bg/run.log");
    assert_non_null(strstr(log, "shockopt optimize: generation limit after generation 20"));
    free(log);
    /* stopped and resumed through runs */
    r = run("optimize " QS_OPTS " --detach --out sr");
    assert_int_equal(r.status, 0);
    done(&r);
    pid = -1;
    struct timespec nap = {0, 1000000};
    for (long i = 0; log_generation("sr") < 2 && i < 120000; i++)
        nanosleep(&nap, NULL);
    r = run("runs stop sr");
    if (r.status != 0 || !strstr(r.err, "SIGINT sent to pid"))
        fail_msg("runs stop: exit %d: %s", r.status, r.err);
    done(&r);
    r = run("runs wait sr");
    if (r.status != 130 || !strstr(r.out, "sr: stopped"))
        fail_msg("runs wait: exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
    r = run("runs show sr");
    if (!strstr(r.out, "state: stopped\n") || !strstr(r.out, "resumable: yes"))
        fail_msg("runs show:\n%s", r.out);
    done(&r);
    /* a stop writes the checkpoint of its generation, and says so */
    assert_int_equal(shown_checkpoint("sr"), checkpoint_generation("sr"));
    assert_true(checkpoint_generation("sr") >= 2);
    r = run("runs stop sr");
    assert_int_equal(r.status, 1);
    assert_non_null(strstr(r.err, "is not running (stopped)"));
    done(&r);
    r = run("runs resume sr -j 1");
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("runs wait sr");
    assert_int_equal(r.status, 0);
    done(&r);
    same_results("ref", "sr");
}

/* The runs folder: --runs-dir, else SHOCKOPT_RUNS_DIR, else
 * $XDG_STATE_HOME/shockopt/runs (an absolute one), else
 * $HOME/.local/state/shockopt/runs; a run without --out gets
 * CASE-YYYYmmdd-HHMMSS there; an enumeration detaches too (its files as in
 * the foreground) and is not resumable; runs show --json. */
static void the_runs_folder(void **state)
{
    (void)state;
    /* 3 x 7 x 4 x 8 x 2 x 8 = 10 752 designs (the case's named ones kept) */
    run_t r = run("case default | sed 's/^  top_mount_force_factor = .*/  top_mount_force_factor = "
                  "[0.1, 0.2];/; s/^  compression_thickness_mm = .*/  compression_thickness_mm = "
                  "[0.10, 0.15, 0.20];/; s/^  compression_discs = .*/  compression_discs = [1, 2, "
                  "3, 4, 5, 6, 7];/; s/^  rebound_thickness_mm = .*/  rebound_thickness_mm = "
                  "[0.10, 0.15, 0.20, 0.25];/; s/^  rebound_discs = .*/  rebound_discs = [1, 2, 3, "
                  "4, 5, 6, 7, 8];/; s/^  top_mount_displacement_factor = .*/  "
                  "top_mount_displacement_factor = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];/' > "
                  "small.cfg && grep -c '= .0.1, 0.2.;' small.cfg");
    assert_string_equal(r.out, "1\n");
    done(&r);
    const char *envs[] = {"", "SHOCKOPT_RUNS_DIR= XDG_STATE_HOME=%s/xdg",
                          "SHOCKOPT_RUNS_DIR= XDG_STATE_HOME=rel HOME=%s/home"};
    const char *where[] = {"folder", "xdg/shockopt/runs", "home/.local/state/shockopt/runs"};
    for (int k = 0; k < 3; k++) {
        char env[600], want[600];
        snprintf(env, sizeof env, envs[k], dir);
        snprintf(want, sizeof want, "%s/%s/small-2", dir, where[k]);
        r = sh("env %s %s enumerate --no-psd -c small.cfg --detach", env, bin);
        if (r.status != 0 || strncmp(r.out, want, strlen(want)))
            fail_msg("%s: exit %d: [%s] want %s...: %s", env, r.status, r.out, want, r.err);
        char *d = line_of(&r);
        done(&r);
        r = sh("env %s %s runs wait %s", env, bin, strrchr(d, '/') + 1);
        if (r.status != 0)
            fail_msg("%s: runs wait: exit %d: %s%s", env, r.status, r.out, r.err);
        done(&r);
        free(d);
    }
    r = run("enumerate --no-psd -c small.cfg --out en");
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("runs list --json");
    const char *p = strstr(r.out, "\"name\": \"small-2");
    char want_case[700]; /* the case by its absolute path (run_case_absolute) */
    snprintf(want_case, sizeof want_case,
             "\"state\": \"finished\", \"kind\": \"enumerate\", \"case\": \"%s/small.cfg\"", dir);
    if (!p || !strstr(p, want_case))
        fail_msg("runs list --json:\n%s\nwant %s", r.out, want_case);
    /* an enumeration has no checkpoint: null, not -1 (found by review) */
    const char *q = strstr(p, "\"checkpoint_generation\": ");
    if (!q || strncmp(q + 25, "null", 4))
        fail_msg("runs list --json: %.80s", q ? q : p);
    char name[64];
    sscanf(p + 9, "%63[^\"]", name);
    done(&r);
    char bgdir[700];
    snprintf(bgdir, sizeof bgdir, "folder/%s", name);
    same_results("en", bgdir);
    r = run("runs resume %s", name);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "is an enumeration: it has no checkpoint to resume"));
    done(&r);
    r = run("optimize --no-psd --pop 8 --gens 1 --detach --runs-dir %s/other", dir);
    char want[600];
    snprintf(want, sizeof want, "%s/other/built-in-2", dir);
    if (r.status != 0 || strncmp(r.out, want, strlen(want)))
        fail_msg("--runs-dir: exit %d: [%s]: %s", r.status, r.out, r.err);
    done(&r);
    r = run("runs show nothing-such");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "nothing-such: no such run directory"));
    done(&r);
    r = run("runs frobnicate");
    assert_int_equal(r.status, 2);
    done(&r);
}

/* A damaged progress.cfg (fuzz_runs found it): numbers beyond an integer's
 * range (1e300, an exponent that overflows to inf) were converted as they
 * were (undefined behaviour: UBSan stops the ASan build's runs show);
 * they read as the range's ends now. */
static void runs_show_a_damaged_progress(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/damaged", dir);
    assert_int_equal(mkdir(path, 0755), 0);
    snprintf(path, sizeof path, "%s/damaged/progress.cfg", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("kind = \"optimize\";\nstate = \"finished\";\nstop = \"generation limit\";\n"
          "pid = -1e300;\nstarted = 1e300;\nupdated = 179e7812351;\ngeneration = 1e30;\n"
          "generations = -1e30;\nevaluations = 1e300;\nunique = 1e300;\nobjectives = 3;\n"
          "refine_done = 1e300;\npopulation = 1e300;\n",
          f);
    assert_int_equal(fclose(f), 0);
    run_t r = run("runs show damaged");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "state: finished"));
    done(&r);
    r = run("runs show damaged --json");
    assert_int_equal(r.status, 0);
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(kill9_leaves_a_stale_lock_resume_recovers),
        cmocka_unit_test(runs_list_reports_stale_resume_recovers),
        cmocka_unit_test(detach_gives_the_foreground_files),
        cmocka_unit_test(the_runs_folder),
        cmocka_unit_test(runs_show_a_damaged_progress),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
