/* End-to-end tests of stopping and resuming optimize (issues 13 and 15): a run
 * stopped by SIGINT or SIGTERM at several generations and resumed each time
 * writes pareto.csv, evaluations.csv and result.cfg byte for byte as a run
 * never stopped; the checkpoint carries the run's options and refuses another
 * case, seed or population by name; the exit status says a signal stopped the
 * run; a results directory is not reused without --force. */
#include "test_util.h"

#include <errno.h>
#include <signal.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "checkpoint.h"
#include "testprob.h"

static char dir[256];
static const char *bin;

typedef struct {
    int status;
    char *out, *err;
} run_t;

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    size_t got = fread(s, 1, (size_t)n, f);
    s[got] = '\0';
    fclose(f);
    return s;
}

static char *slurp_in(const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *s = slurp(path);
    return s ? s : strdup("");
}

static void done(run_t *r)
{
    free(r->out);
    free(r->err);
}

/* "shockopt ARGS" started in the test directory, stdout and stderr to files.
 * With exec the shell becomes shockopt (its pid is the one to signal);
 * without, ARGS may go on with shell commands of its own. */
static pid_t start_cmd(const char *args, int exec)
{
    char cmd[4096], path[600];
    /* the last run's output gone: what appears is this run's */
    snprintf(path, sizeof path, "%s/stdout", dir);
    unlink(path);
    snprintf(path, sizeof path, "%s/stderr", dir);
    unlink(path);
    snprintf(cmd, sizeof cmd, "cd %s && %s%s %s%s >stdout 2>stderr </dev/null", dir,
             exec ? "exec " : "{ ", bin, args, exec ? "" : " ; }");
    pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    assert_true(pid > 0);
    return pid;
}

static pid_t start(const char *args)
{
    return start_cmd(args, 1);
}

static run_t finish(pid_t pid)
{
    int st;
    while (waitpid(pid, &st, 0) < 0)
        assert_int_equal(errno, EINTR);
    run_t r = {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp_in("stdout"), slurp_in("stderr")};
    return r;
}

static run_t run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static run_t run(const char *fmt, ...)
{
    char args[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    return finish(start_cmd(args, 0));
}

/* The generation of OUT/checkpoint.cfg (written atomically), -1 without one. */
static int checkpoint_generation(const char *out)
{
    char name[300];
    snprintf(name, sizeof name, "%s/checkpoint.cfg", out);
    char *s = slurp_in(name);
    const char *p = strstr(s, "\n  generation = ");
    int g = p ? atoi(p + 16) : -1;
    free(s);
    return g;
}

/* The last generation OUT/run.log reports ("gen N, ..." after each one,
 * line-buffered), -1 before the first.  A run's files are not written after
 * every generation once they cost (study/run.c), so the checkpoint does not
 * say where the run is. */
static int log_generation(const char *out)
{
    char name[300];
    snprintf(name, sizeof name, "%s/run.log", out);
    char *s = slurp_in(name);
    int g = -1;
    for (const char *p = s; (p = strstr(p, "\ngen ")); p += 5)
        g = atoi(p + 5);
    free(s);
    return g;
}

/* Start the run, wait until its run.log reports generation >= at, then send
 * sig: the run stops in the generation it is computing (many are left, so it
 * is always mid-run), writes its checkpoint there and exits 128 + sig with
 * its results written. */
static int interrupt_at(const char *args, const char *out, int at, int sig, int gens)
{
    pid_t pid = start(args);
    struct timespec nap = {0, 1000000};
    int g, st;
    for (long i = 0; (g = log_generation(out)) < at; i++) {
        if (waitpid(pid, &st, WNOHANG) == pid || i > 120000)
            fail_msg("%s: ended or hung before generation %d (at %d)", args, at, g);
        nanosleep(&nap, NULL);
    }
    assert_int_equal(kill(pid, sig), 0);
    run_t r = finish(pid);
    /* the checkpoint is the stop's generation: none lost (found by review:
     * any older one would resume to the same files) */
    int stopped = checkpoint_generation(out);
    const char *c = strstr(r.err, "cancelled after generation ");
    int said = c ? atoi(c + 27) : -1;
    if (r.status != 128 + sig || said != stopped || stopped >= gens || stopped < at)
        fail_msg("%s: signal %d at generation %d: exit %d, checkpoint at %d, cancelled after %d: "
                 "%s",
                 args, sig, g, r.status, stopped, said, r.err);
    done(&r);
    return stopped;
}

/* pareto.csv, evaluations.csv and result.cfg of a and b are the same bytes. */
static void same_results(const char *a, const char *b)
{
    const char *files[] = {"pareto.csv", "evaluations.csv", "result.cfg"};
    for (int i = 0; i < 3; i++) {
        char pa[600], pb[600];
        snprintf(pa, sizeof pa, "%s/%s/%s", dir, a, files[i]);
        snprintf(pb, sizeof pb, "%s/%s/%s", dir, b, files[i]);
        char *x = slurp(pa), *y = slurp(pb);
        if (!x || !y || strcmp(x, y))
            fail_msg("%s differs between %s and %s", files[i], a, b);
        free(x);
        free(y);
    }
}

static int setup(void **state)
{
    (void)state;
    bin = getenv("SHOCKOPT_BIN");
    if (!bin) {
        fprintf(stderr, "SHOCKOPT_BIN not set\n");
        return -1;
    }
    snprintf(dir, sizeof dir, "/tmp/shockopt_resume_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* The quasi-static run (weighted-sum seeding on, as the case ships). */
#define QS_OPTS "--no-psd --pop 60 --gens 30 --threads 2"
#define QS_GENS 30

/* Stopped after generation 1, 3 and 5 (each resume stopped again), then run
 * to the end: the same files as the run never stopped; and with SIGTERM. */
static void stop_resume_identical(void **state)
{
    (void)state;
    run_t r = run("optimize " QS_OPTS " --out ref");
    assert_int_equal(r.status, 0);
    done(&r);
    const int sigs[] = {SIGINT, SIGTERM};
    const char *outs[] = {"int", "term"};
    const int at[2][3] = {{1, 3, 5}, {2, 4, 7}};
    for (int k = 0; k < 2; k++) {
        char args[512];
        snprintf(args, sizeof args, "optimize " QS_OPTS " --out %s", outs[k]);
        int g = interrupt_at(args, outs[k], at[k][0], sigs[k], QS_GENS);
        /* the options come from the checkpoint (--threads only may differ) */
        snprintf(args, sizeof args, "optimize --resume %s --threads 1", outs[k]);
        for (int i = 1; i < 3; i++)
            g = interrupt_at(args, outs[k], at[k][i] > g ? at[k][i] : g + 1, sigs[k], QS_GENS);
        r = run("optimize --resume %s", outs[k]);
        if (r.status != 0 || !strstr(r.err, "generation limit after generation 30"))
            fail_msg("resume %s: exit %d: %s", outs[k], r.status, r.err);
        done(&r);
        same_results("ref", outs[k]);
    }
}

/* A long run whose files are no longer written after every generation
 * (study/run.c: their budget is spent): a SIGINT still leaves the checkpoint
 * of the generation it stopped at (interrupt_at), not the last one written
 * before (found by review: a change that skipped the stop's write passed
 * every test, the resume giving the same files from an older checkpoint). */
static void stop_writes_its_generation_when_writes_are_skipped(void **state)
{
    (void)state;
    int g = interrupt_at("optimize --no-psd --pop 4 --gens 30000 --seed 2 --threads 1 "
                         "--set optimizer.seed_weighted_sum=false "
                         "--set optimizer.stall_generations=1000000 --out skip",
                         "skip", 1500, SIGINT, 30000);
    char *log = slurp_in("skip/run.log");
    const char *w = strstr(log, "\nfiles written after ");
    long written = w ? atol(w + 21) : -1;
    free(log);
    if (!(written > 0 && written < g))
        fail_msg("files written after %ld generations of %d: not the skipping regime", written,
                 g + 1);
}

/* With eps_PSD (a 1 s record) and the multi-fidelity front (16 s): stopped by
 * SIGINT, then SIGTERM, then SIGINT in the refine after the last generation,
 * each resumed with no option repeated (two --set from the record). */
#define PSD_OPTS                                                                                   \
    "--pop 16 --gens 10 --threads 2 --set excitation.record_s=1 "                                  \
    "--set excitation.long_record_s=16"

static void stop_resume_identical_psd(void **state)
{
    (void)state;
    run_t r = run("optimize " PSD_OPTS " --out pref");
    if (r.status != 0 || !strstr(r.err, "re-evaluated at 16 s"))
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    int g = interrupt_at("optimize " PSD_OPTS " --out psd", "psd", 1, SIGINT, 10);
    g = interrupt_at("optimize --resume psd", "psd", g + 2, SIGTERM, 10);
    /* the refine's long records: stopped there, the short-record front stays */
    pid_t pid = start("optimize --resume psd");
    struct timespec nap = {0, 1000000};
    for (long i = 0;; i++) {
        char *err = slurp_in("stderr");
        int refining = strstr(err, "refine: re-evaluating") != NULL;
        free(err);
        if (refining)
            break;
        if (i > 120000)
            fail_msg("no refine");
        nanosleep(&nap, NULL);
    }
    assert_int_equal(kill(pid, SIGINT), 0);
    r = finish(pid);
    if (r.status != 130 || !strstr(r.err, "refine cancelled"))
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    r = run("optimize --resume psd");
    if (r.status != 0 || !strstr(r.err, "re-evaluated at 16 s"))
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    same_results("pref", "psd");
    /* a resume that would drop eps_PSD is refused by name */
    r = run("optimize --resume psd --no-psd");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--no-psd"));
    done(&r);
}

/* Another case value, seed, population, generation count or case file than
 * the checkpoint's run: exit 2 naming it, and the checkpoint left as it was
 * (the run then resumes to the same files). */
static void resume_refuses_another_run(void **state)
{
    (void)state;
    run_t r = run("case default > mine.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    int g = interrupt_at("optimize -c mine.cfg " QS_OPTS " --out mis", "mis", 2, SIGINT, QS_GENS);
    assert_true(g >= 2);
    char *before = slurp_in("mis/checkpoint.cfg");
    const struct {
        const char *args, *named;
    } bad[] = {
        {"--seed 7", "--seed: seed 7, but the checkpoint's run has seed 1"},
        {"--pop 40", "--pop: population 40, but the checkpoint's run has population 60"},
        {"--gens 31", "--gens: generations 31, but the checkpoint's run has generations 30"},
        {"--set optimizer.mutation_rate=0.3", "--set optimizer.mutation_rate=0.3 is not the run's"},
        {"--set excitation.record_s=1", "--set excitation.record_s=1 is not the run's"},
        {"-c other.cfg", "-c "},
        {"--out elsewhere", "--out elsewhere conflicts with --resume mis"},
        {"--force", "--force conflicts with --resume"},
    };
    r = run("case default | sed 's/mutation_rate = .*;/mutation_rate = 0.25;/' > other.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        r = run("optimize --resume mis %s", bad[i].args);
        if (r.status != 2 || !strstr(r.err, bad[i].named))
            fail_msg("--resume mis %s: exit %d: %s", bad[i].args, r.status, r.err);
        done(&r);
    }
    r = run("optimize --resume mis -c other.cfg");
    assert_non_null(strstr(r.err, "other.cfg is not the run's case"));
    assert_non_null(strstr(r.err, "content digest"));
    done(&r);
    /* the case file edited since the run */
    r = run("case default | sed 's/seed = 1;/seed = 2;/' > mine.cfg");
    done(&r);
    r = run("optimize --resume mis");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "mine.cfg changed since the run"));
    done(&r);
    char *after = slurp_in("mis/checkpoint.cfg");
    assert_string_equal(before, after);
    free(before);
    free(after);
    /* the case back as it was (another file of the same content will do), the
     * options repeated as they were: the run resumes to the uninterrupted files */
    r = run("case default > again.cfg");
    done(&r);
    r = run("optimize --resume mis -c again.cfg " QS_OPTS " --seed 1 --out mis");
    if (r.status != 0)
        fail_msg("exit %d: %s", r.status, r.err);
    done(&r);
    r = run("optimize " QS_OPTS " -c again.cfg --out mref");
    assert_int_equal(r.status, 0);
    done(&r);
    same_results("mref", "mis");
}

/* The run record is validated: a checkpoint without one (an older version) or
 * with a malformed item is refused with the file named. */
static void resume_checks_the_record(void **state)
{
    (void)state;
    run_t r = run("optimize --no-psd --pop 8 --gens 2 --out rec");
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("optimize --no-psd --pop 8 --gens 2 --out rec2 && cd rec2 && "
            "sed -i '/^run = {/,$d' checkpoint.cfg && cd .. && %s optimize --resume rec2",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "rec2/checkpoint.cfg: no run record"));
    done(&r);
    r = run("optimize --no-psd --pop 8 --gens 2 --out rec3 && "
            "sed -i 's/\"seed=1\"/\"seed\"/' rec3/checkpoint.cfg && %s optimize --resume rec3",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "'seed' is not key=value"));
    done(&r);
    r = run("optimize --no-psd --pop 8 --gens 2 --out rec4 && "
            "sed -i 's/\"population=8\"/\"population=x\"/' rec4/checkpoint.cfg && "
            "%s optimize --resume rec4",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "population missing or not a count"));
    done(&r);
    /* a directory where the checkpoint should be: a message, not libconfig's exit */
    r = run("--version >/dev/null && mkdir -p rec5/checkpoint.cfg && %s optimize --resume rec5",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "rec5/checkpoint.cfg: not a regular file"));
    done(&r);
    /* a run without a checkpoint (stopped in its first generation: its
     * progress.cfg and no checkpoint.cfg) */
    r = run("--version >/dev/null && mkdir -p rec6 && echo 'state = \"stopped\";' > "
            "rec6/progress.cfg && %s optimize --resume rec6",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "rec6: no checkpoint.cfg (nothing to resume"));
    done(&r);
    /* a directory of no run's files: said so (it suggested --force) */
    r = run("--version >/dev/null && mkdir -p rec7 && %s optimize --resume rec7", bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "rec7: not a run directory (none of a run's files"));
    done(&r);
    /* an enumeration's directory: said so (its progress.cfg's kind) */
    r = run("--version >/dev/null && mkdir -p rec8 && printf 'kind = \"enumerate\";\\nstate = "
            "\"finished\";\\n' > "
            "rec8/progress.cfg && %s optimize --resume rec8",
            bin);
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "rec8: an enumeration's directory (an enumerate keeps no "
                                  "checkpoint: nothing to resume"));
    done(&r);
    /* --resume never creates its directory */
    r = run("optimize --resume never/made --no-psd --pop 8");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "nothing to resume"));
    done(&r);
    char path[512];
    snprintf(path, sizeof path, "%s/never", dir);
    assert_int_not_equal(access(path, F_OK), 0);
}

/* A results directory that holds files is refused (an infeasible run into it
 * would leave the old result.cfg), unless --force, which removes the old
 * results; an empty one is used. */
static void results_dir_not_reused(void **state)
{
    (void)state;
    run_t r = run("optimize --no-psd --pop 8 --gens 2 --out old && test -s old/result.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    /* a stress limit no design meets: nothing feasible */
    const char *runs[] = {"optimize --no-psd --pop 8 --gens 2", "enumerate --no-psd"};
    for (int i = 0; i < 2; i++) {
        r = run("%s --set constraints.max_stress_MPa=1 --out old", runs[i]);
        if (r.status != 2 || !strstr(r.err, "old is not empty") || !strstr(r.err, "--force"))
            fail_msg("%s: exit %d: %s", runs[i], r.status, r.err);
        done(&r);
    }
    char *kept = slurp_in("old/result.cfg");
    assert_true(strlen(kept) > 100);
    free(kept);
    r = run("optimize --no-psd --pop 8 --gens 2 --set constraints.max_stress_MPa=1 --out old "
            "--force; echo status=$?; test -e old/result.cfg || echo gone; cat old/pareto.csv");
    if (!strstr(r.out, "status=0") || !strstr(r.out, "gone"))
        fail_msg("--force: %s / %s", r.out, r.err);
    done(&r);
    r = run("--version >/dev/null && mkdir empty && %s optimize --no-psd --pop 8 --gens 2 "
            "--out empty",
            bin);
    assert_int_equal(r.status, 0);
    done(&r);
}

/* A cancelled enumerate writes what it evaluated as a partial front, says so
 * in its message, run.log and result.cfg, never "exact front", and exits
 * 128 + the signal. */
static void enumerate_cancel_is_partial(void **state)
{
    (void)state;
    const int sigs[] = {SIGINT, SIGTERM};
    for (int k = 0; k < 2; k++) {
        char out[32], args[128], name[64];
        snprintf(out, sizeof out, "en%d", k);
        snprintf(args, sizeof args, "enumerate --no-psd --threads 2 --out %s", out);
        pid_t pid = start(args);
        struct timespec nap = {0, 2000000};
        /* the first progress line (stderr): it has evaluated some designs */
        for (long i = 0;; i++) {
            char *err = slurp_in("stderr");
            int going = *err != '\0';
            free(err);
            if (going)
                break;
            if (i > 30000)
                fail_msg("enumerate never started");
            nanosleep(&nap, NULL);
        }
        assert_int_equal(kill(pid, sigs[k]), 0);
        run_t r = finish(pid);
        snprintf(name, sizeof name, "%s/run.log", out);
        char *log = slurp_in(name);
        snprintf(name, sizeof name, "%s/result.cfg", out);
        char *res = slurp_in(name);
        if (r.status != 128 + sigs[k] || !strstr(r.err, "partial front") ||
            strstr(r.err, "exact front") || !strstr(log, "partial front") ||
            strstr(log, "exact front") || (*res && !strstr(res, "partial front")))
            fail_msg("signal %d: exit %d: %s\nlog: %s", sigs[k], r.status, r.err, log);
        free(log);
        free(res);
        done(&r);
        snprintf(name, sizeof name, "%s/evaluations.csv", out);
        char *ev = slurp_in(name);
        assert_true(strlen(ev) > 0);
        free(ev);
    }
}

/* opt's run record: saved beside the solver's state and read back string for
 * string (quotes, backslashes, control bytes, UTF-8, '=' in a value); items
 * beyond the limits are refused, never cut. */
static void run_record_round_trip(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("zdt1", 4, 0, &p, NULL), 0);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 8;
    o.generations = 2;
    o.threads = 1;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_step(s);
    nsga2_run_t *w = calloc(1, sizeof *w), *r = calloc(1, sizeof *r);
    err_t e = {0};
    strcpy(w->digest, "0123456789abcdef");
    const char *odd = "/a dir/\"q\" \\ \t\n\x01\x7f \xc3\xa9=x";
    assert_int_equal(nsga2_run_add(w, "case", &e, "%s", odd), SO_OK);
    assert_int_equal(nsga2_run_add(w, "set", &e, "%s", "a.b=1"), SO_OK);
    assert_int_equal(nsga2_run_add(w, "set", &e, "%s", "c.d=2"), SO_OK);
    assert_int_equal(nsga2_run_add(w, "seed", &e, "%d", 7), SO_OK);
    assert_int_equal(nsga2_run_add(w, "k=v", &e, "x"), SO_ERR_INPUT);
    assert_int_equal(nsga2_run_add(w, "", &e, "x"), SO_ERR_INPUT);
    char long_text[NSGA2_RUN_TEXT];
    memset(long_text, 'x', sizeof long_text - 1);
    long_text[sizeof long_text - 1] = '\0';
    assert_int_equal(nsga2_run_add(w, "long", &e, "%s", long_text), SO_ERR_INPUT);
    assert_int_equal(w->n, 4);
    char path[600];
    snprintf(path, sizeof path, "%s/record.cfg", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(nsga2_save_run(s, w, f, NULL), SO_OK);
    fclose(f);
    if (nsga2_read_run(path, r, &e))
        fail_msg("%s", e.msg);
    assert_string_equal(r->digest, w->digest);
    assert_int_equal(r->n, w->n);
    for (int i = 0; i < w->n; i++)
        assert_string_equal(r->item[i], w->item[i]);
    assert_string_equal(nsga2_run_get(r, "case", 0), odd);
    assert_string_equal(nsga2_run_get(r, "set", 1), "c.d=2");
    assert_null(nsga2_run_get(r, "set", 2));
    assert_null(nsga2_run_get(r, "se", 0));
    /* the solver's state still loads from the same file */
    nsga2_t *t = NULL;
    assert_int_equal(nsga2_create(&p, &o, &t, NULL), 0);
    if (nsga2_load(t, path, &e))
        fail_msg("%s", e.msg);
    assert_int_equal(nsga2_generation(t), 0);
    nsga2_free(t);
    for (int i = w->n; i < NSGA2_RUN_MAX_ITEMS; i++)
        assert_int_equal(nsga2_run_add(w, "k", &e, "%d", i), SO_OK);
    assert_int_equal(nsga2_run_add(w, "k", &e, "over"), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "more than"));
    nsga2_free(s);
    free(w);
    free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(run_record_round_trip),
        cmocka_unit_test(stop_resume_identical),
        cmocka_unit_test(stop_writes_its_generation_when_writes_are_skipped),
        cmocka_unit_test(stop_resume_identical_psd),
        cmocka_unit_test(resume_refuses_another_run),
        cmocka_unit_test(resume_checks_the_record),
        cmocka_unit_test(results_dir_not_reused),
        cmocka_unit_test(enumerate_cancel_is_partial),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
