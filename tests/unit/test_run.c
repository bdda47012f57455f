/* study/run: the run object as its front ends use it.  A run without a
 * directory finds the front a run with one writes; the progress value says
 * state, generation of total and evaluations, and its line is run.log's; a
 * run cancelled and resumed through run_resume_options writes the files of
 * one never stopped, and another seed or case is refused by name; the
 * directory modes; the progress line's fields and cut; the TUI's autosave
 * directories; calls out of order are refused; one writer per directory
 * (run.lock: held, stale, another host's); a failed checkpoint write leaves
 * progress.cfg failed. */
#include "test_util.h"

#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "case_io.h"
#include "run.h"
#include "runs.h"

static char dir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/shockopt_run_XXXXXX");
    return mkdtemp(dir) && chdir(dir) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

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

static void assert_same_file(const char *a, const char *b)
{
    char *x = slurp(a), *y = slurp(b);
    if (!x || !y || strcmp(x, y))
        fail_msg("%s and %s differ (or one is missing)", a, b);
    free(x);
    free(y);
}

static case_t *default_case(void)
{
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_non_null(c);
    assert_int_equal(case_io_load_default(c, &e), SO_OK);
    return c;
}

/* What the front end was told. */
typedef struct {
    int reports, lines, says, cancel_at;
    char last[1400];
    run_state_t states[64];
    run_t *run; /* cancel it once generation cancel_at is reported (0: never) */
} seen_t;

static void on_progress(const run_progress_t *p, const char *line, void *arg)
{
    seen_t *s = arg;
    if (s->reports < 64)
        s->states[s->reports] = p->state;
    s->reports++;
    if (line) {
        s->lines++;
        snprintf(s->last, sizeof s->last, "%s", line);
    }
    if (s->cancel_at && p->generation == s->cancel_at)
        run_cancel(s->run);
}

static void on_say(const char *line, bool keep, void *arg)
{
    (void)line;
    (void)keep;
    ((seen_t *)arg)->says++;
}

/* A quasi-static NSGA-II run of the default case. */
static void options(run_options_t *o, const char *out, long gens, seen_t *seen)
{
    run_options_init(o, RUN_OPTIMIZE);
    o->population = 8;
    o->generations = gens;
    o->threads = 2;
    o->no_psd = true;
    o->dir = out;
    o->events = (run_events_t){on_progress, on_say, NULL, seen};
}

/* Create, start, step to the end, finish: the run is left for inspection. */
static run_t *run_through(const case_t *c, const run_options_t *o)
{
    run_t *r = NULL;
    err_t e = {0};
    bool more = true;
    if (run_create(c, o, &r, &e) || run_start(r, &e))
        fail_msg("%s", e.msg);
    seen_t *s = o->events.arg;
    if (s)
        s->run = r;
    while (more)
        if (run_step(r, &more, &e))
            fail_msg("%s", e.msg);
    if (run_refine(r, &e) || run_finish(r, &e))
        fail_msg("%s", e.msg);
    return r;
}

static void in_memory_equals_directory(void **state)
{
    (void)state;
    case_t *c = default_case();
    seen_t mem = {0}, disk = {0};
    run_options_t o;
    options(&o, NULL, 3, &mem);
    run_t *a = run_through(c, &o);
    options(&o, "disk", 3, &disk);
    run_t *b = run_through(c, &o);
    const double *xa, *fa, *ga, *xb, *fb, *gb;
    int na = run_front(a, &xa, &fa, &ga), nb = run_front(b, &xb, &fb, &gb);
    assert_true(na > 0);
    assert_int_equal(na, nb);
    assert_memory_equal(xa, xb, sizeof(double) * (size_t)na * CASE_NVARS);
    assert_memory_equal(fa, fb, sizeof(double) * (size_t)na * 2);
    assert_memory_equal(ga, gb, sizeof(double) * (size_t)na * DP_NCON);
    run_progress_t p;
    run_get_progress(b, &p);
    assert_int_equal(p.state, RUN_FINISHED);
    assert_int_equal(p.stop, NSGA2_GENERATIONS);
    assert_int_equal(p.generation, 3);
    assert_int_equal(p.generations, 3);
    assert_int_equal(p.m, 2);
    assert_true(p.unique > 0 && p.unique <= p.evaluations);
    /* one report and one run.log line a generation (0..3), while running */
    assert_int_equal(disk.lines, 4);
    assert_int_equal(mem.lines, 4);
    for (int i = 0; i < disk.reports && i < 64; i++)
        assert_int_equal(disk.states[i], RUN_RUNNING);
    assert_non_null(strstr(disk.last, "gen 3, front "));
    char *log = slurp("disk/run.log");
    assert_non_null(log);
    assert_non_null(strstr(log, disk.last));
    assert_non_null(strstr(log, "stopped: generation limit at generation 3"));
    free(log);
    for (int f = 0; f < RUN_NFILES; f++) {
        char path[300];
        assert_int_equal(run_dir_path("disk", (run_file_t)f, path, sizeof path, NULL), SO_OK);
        assert_int_equal(access(path, F_OK), 0);
    }
    run_free(a);
    run_free(b);
    free(c);
}

/* After a refine the front the run reports (its progress, progress.cfg:
 * runs show, the TUI's refine note) is the refined one, not the last
 * generation's short-record front (found by review: "front 3" beside "4 on
 * the front"). */
static void a_refined_run_reports_its_front(void **state)
{
    (void)state;
    case_t *c = default_case();
    c->excitation.long_record_s = 4.0;
    run_options_t o;
    options(&o, "refined", 3, NULL);
    o.events = (run_events_t){0};
    o.no_psd = false;
    o.population = 12;
    o.seed = 6; /* its last generation's front holds 1 design, the refined 2 */
    run_t *r = run_through(c, &o);
    const double *x, *f, *g;
    int n = run_front(r, &x, &f, &g);
    assert_int_equal(n, 2);
    run_progress_t p;
    run_get_progress(r, &p);
    assert_int_equal(p.front_size, n);
    runs_progress_t disk;
    assert_int_equal(runs_progress_read("refined", &disk, NULL), SO_OK);
    assert_int_equal(disk.p.front_size, n);
    assert_true(disk.refine_n >= n);
    run_free(r);
    free(c);
}

static void cancel_before_the_first_generation(void **state)
{
    (void)state;
    case_t *c = default_case();
    run_options_t o;
    options(&o, "early", 3, NULL);
    o.events = (run_events_t){0};
    run_t *r = NULL;
    err_t e = {0};
    bool more = true;
    assert_int_equal(run_create(c, &o, &r, &e), SO_OK);
    run_cancel(r);
    assert_true(run_cancelled(r));
    assert_int_equal(run_start(r, &e), SO_OK);
    assert_int_equal(run_step(r, &more, &e), SO_OK);
    assert_false(more);
    assert_false(run_refine_due(r));
    assert_int_equal(run_finish(r, &e), SO_OK);
    run_progress_t p;
    run_get_progress(r, &p);
    assert_int_equal(p.stop, NSGA2_CANCELLED);
    assert_int_equal(p.generation, -1);
    assert_int_equal(p.state, RUN_STOPPED);
    /* no complete generation: no checkpoint, the front so far */
    assert_int_not_equal(access("early/checkpoint.cfg", F_OK), 0);
    assert_int_equal(access("early/pareto.csv", F_OK), 0);
    run_free(r);
    free(c);
}

/* A step whose checkpoint cannot be written (issue 24): the step's error
 * names the file, progress.cfg says failed at once with the reason (a front
 * end may not call run_finish), and run_finish keeps it failed, never
 * "finished"; the files of the last good generation stay. */
static void a_failed_checkpoint_write_says_failed(void **state)
{
    (void)state;
    case_t *c = default_case();
    run_options_t o;
    options(&o, "cpfail", 3, NULL);
    o.events = (run_events_t){0};
    run_t *r = NULL;
    err_t e = {0};
    bool more = true;
    assert_int_equal(run_create(c, &o, &r, &e), SO_OK);
    assert_int_equal(run_start(r, &e), SO_OK);
    assert_int_equal(run_step(r, &more, &e), SO_OK);
    assert_true(more);
    char *before = slurp("cpfail/checkpoint.cfg");
    assert_non_null(before);
    /* the checkpoint's place taken by a directory: its replacement fails */
    assert_int_equal(rename("cpfail/checkpoint.cfg", "cpfail/kept.cfg"), 0);
    assert_int_equal(mkdir("cpfail/checkpoint.cfg", 0755), 0);
    assert_int_not_equal(run_step(r, &more, &e), SO_OK);
    assert_false(more);
    assert_non_null(strstr(e.msg, "checkpoint.cfg"));
    runs_progress_t s;
    err_t pe = {0};
    assert_int_equal(runs_progress_read("cpfail", &s, &pe), SO_OK);
    assert_int_equal(s.p.state, RUN_FAILED);
    assert_non_null(strstr(s.note, "failed: "));
    assert_non_null(strstr(s.note, "checkpoint.cfg"));
    assert_int_equal(run_finish(r, &e), SO_OK);
    run_progress_t p;
    run_get_progress(r, &p);
    assert_int_equal(p.state, RUN_FAILED);
    assert_int_equal(runs_progress_read("cpfail", &s, &pe), SO_OK);
    assert_int_equal(s.p.state, RUN_FAILED);
    char *kept = slurp("cpfail/kept.cfg");
    assert_string_equal(kept, before);
    free(kept);
    free(before);
    run_free(r);
    free(c);
}

static void resume_continues_bit_identically(void **state)
{
    (void)state;
    case_t *c = default_case();
    run_options_t o;
    seen_t whole = {0}, part = {.cancel_at = 2};
    options(&o, "whole", 6, &whole);
    run_free(run_through(c, &o));
    options(&o, "part", 6, &part);
    run_t *r = run_through(c, &o);
    run_progress_t p;
    run_get_progress(r, &p);
    assert_int_equal(p.state, RUN_STOPPED);
    assert_int_equal(p.generation, 2);
    run_free(r);
    /* the options from the checkpoint: none given again */
    nsga2_run_t *rec = calloc(1, sizeof *rec);
    err_t e = {0};
    assert_non_null(rec);
    run_options_init(&o, RUN_OPTIMIZE);
    assert_int_equal(run_resume_options("part", &o, rec, &e), SO_OK);
    assert_int_equal(o.population, 8);
    assert_int_equal(o.generations, 6);
    assert_int_equal(o.threads, 2);
    assert_true(o.no_psd);
    assert_int_equal(o.mode, RUN_DIR_RESUME);
    run_free(run_through(c, &o));
    const char *files[] = {"pareto.csv", "evaluations.csv", "result.cfg"};
    for (int i = 0; i < 3; i++) {
        char a[64], b[64];
        snprintf(a, sizeof a, "whole/%s", files[i]);
        snprintf(b, sizeof b, "part/%s", files[i]);
        assert_same_file(a, b);
    }
    /* another seed, another case: refused by name, nothing touched */
    char *before = slurp("part/checkpoint.cfg");
    run_options_init(&o, RUN_OPTIMIZE);
    o.seed = 7;
    assert_int_equal(run_resume_options("part", &o, rec, &e), SO_OK);
    run_t *bad = NULL;
    assert_int_equal(run_create(c, &o, &bad, &e), SO_ERR_INPUT);
    assert_null(bad);
    assert_non_null(strstr(e.msg, "--seed: seed 7, but the checkpoint's run has seed 1"));
    run_options_init(&o, RUN_OPTIMIZE);
    assert_int_equal(run_resume_options("part", &o, rec, &e), SO_OK);
    c->optimizer.mutation_rate = 0.3;
    assert_int_equal(run_create(c, &o, &bad, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "the case differs from the run's"));
    char *after = slurp("part/checkpoint.cfg");
    assert_string_equal(before, after);
    free(before);
    free(after);
    free(rec);
    free(c);
}

static void directory_modes(void **state)
{
    (void)state;
    err_t e = {0};
    assert_int_equal(run_dir_prepare("fresh", RUN_DIR_NEW, &e), SO_OK);
    FILE *f = fopen("fresh/pareto.csv", "w");
    assert_non_null(f);
    fclose(f);
    f = fopen("fresh/notes.txt", "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(run_dir_prepare("fresh", RUN_DIR_NEW, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "fresh is not empty"));
    /* forced: the run's files go, the others stay */
    assert_int_equal(run_dir_prepare("fresh", RUN_DIR_FORCE, &e), SO_OK);
    assert_int_not_equal(access("fresh/pareto.csv", F_OK), 0);
    assert_int_equal(access("fresh/notes.txt", F_OK), 0);
    assert_int_equal(run_dir_prepare("never", RUN_DIR_RESUME, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "nothing to resume"));
    assert_int_not_equal(access("never", F_OK), 0);
    nsga2_run_t *rec = calloc(1, sizeof *rec);
    run_options_t o;
    run_options_init(&o, RUN_OPTIMIZE);
    /* fresh holds notes.txt alone (--force took the run's files): no run's */
    assert_int_equal(run_resume_options("fresh", &o, rec, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "fresh: not a run directory (none of a run's files"));
    /* a run's file there (its log), no checkpoint: nothing to resume */
    f = fopen("fresh/run.log", "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(run_resume_options("fresh", &o, rec, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "no checkpoint.cfg (nothing to resume"));
    free(rec);
    assert_string_equal(run_file_name(RUN_FILE_LOG), "run.log");
    char path[16];
    assert_int_equal(run_dir_path("a-long-directory", RUN_FILE_PARETO, path, sizeof path, &e),
                     SO_ERR_INPUT);
}

static void progress_line_and_cut(void **state)
{
    (void)state;
    run_progress_t p = {.kind = RUN_OPTIMIZE,
                        .generation = 3,
                        .evaluations = 100,
                        .unique = 90,
                        .m = 2,
                        .front_size = 12,
                        .hv = 0.5,
                        .best = {0.125, 8.5},
                        .rate = 850,
                        .elapsed = 130,
                        .eta = 42,
                        .ranks = 1};
    run_line_t l;
    char out[400];
    run_progress_line(&p, &l);
    run_line_join(&l, sizeof out, out, sizeof out);
    assert_string_equal(out, "gen 3, front 12, HV 0.5, 850 ev/s, ETA 42 s, best 0.125 8.5, 100 "
                             "evaluations (90 unique), 2 min elapsed");
    /* a 30-column terminal: whole leading fields only */
    run_line_join(&l, 29, out, sizeof out);
    assert_string_equal(out, "gen 3, front 12, HV 0.5");
    p = (run_progress_t){.kind = RUN_ENUMERATE,
                         .evaluations = 250,
                         .designs = 1000,
                         .rate = 50,
                         .elapsed = 5,
                         .eta = NAN,
                         .ranks = 3,
                         .ranks_up = 2,
                         .busy = {97, 95, 0}};
    run_progress_line(&p, &l);
    run_line_join(&l, sizeof out, out, sizeof out);
    assert_string_equal(out, "enumerate 25 %, 50 ev/s, ETA ?, 250 of 1000 designs, 5 s elapsed, "
                             "3 ranks (2 up), busy 97 95 0 %");
    p.ranks = 12;
    p.busy_min = 40;
    p.busy_mean = 80;
    run_progress_line(&p, &l);
    assert_string_equal(l.text[l.n - 1], "12 ranks (2 up), busy min 40 % mean 80 %");
    assert_string_equal(run_state_name(RUN_REFINING), "refining");
    assert_string_equal(run_state_name(RUN_STOPPED), "stopped");
}

static void autosave_gets_a_new_directory(void **state)
{
    (void)state;
    case_t *c = default_case();
    dp_results_t r;
    err_t e = {0};
    assert_int_equal(dp_results_init(&r, c, NULL, 2, &e), SO_OK);
    char a[300], b[300];
    assert_int_equal(run_dir_save_front("keep", &r, "note", a, sizeof a, &e), SO_OK);
    assert_int_equal(run_dir_save_front("keep", &r, "note", b, sizeof b, &e), SO_OK);
    assert_string_not_equal(a, b);
    assert_int_equal(strncmp(a, "keep-", 5), 0);
    /* within the same second the second directory gets -2 */
    if (!strncmp(a, b, strlen(a)))
        assert_string_equal(b + strlen(a), "-2");
    char path[320];
    snprintf(path, sizeof path, "%s/pareto.csv", b);
    assert_int_equal(access(path, F_OK), 0);
    /* an empty front: no result.cfg */
    snprintf(path, sizeof path, "%s/result.cfg", b);
    assert_int_not_equal(access(path, F_OK), 0);
    free(c);
}

/* A front that became empty (a long-record refine that keeps no design)
 * leaves no result.cfg of the front before it beside its empty pareto.csv
 * (found by review: the short-record front's case passed for the run's). */
static void an_empty_front_removes_the_earlier_result(void **state)
{
    (void)state;
    case_t *c = default_case();
    dp_results_t r;
    err_t e = {0};
    assert_int_equal(dp_results_init(&r, c, NULL, 2, &e), SO_OK);
    assert_int_equal(mkdir("emptied", 0755), 0);
    double x[6] = {3, 7, 3, 4, 1, 8}, f[2] = {0.1, 8}, g[DP_NCON] = {0};
    r.n = 1;
    r.x = x;
    r.f = f;
    r.g = g;
    if (run_dir_write_results("emptied", &r, "note", &e))
        fail_msg("%s", e.msg);
    assert_int_equal(access("emptied/result.cfg", F_OK), 0);
    r.n = 0;
    if (run_dir_write_results("emptied", &r, "note", &e))
        fail_msg("%s", e.msg);
    assert_int_not_equal(access("emptied/result.cfg", F_OK), 0);
    char *p = slurp("emptied/pareto.csv");
    assert_non_null(p);
    assert_null(strstr(p, "\n1,")); /* no rank-1 row */
    free(p);
    free(c);
}

static void calls_out_of_order_are_refused(void **state)
{
    (void)state;
    case_t *c = default_case();
    run_options_t o;
    options(&o, NULL, 1, NULL);
    o.events = (run_events_t){0};
    run_t *r = NULL;
    err_t e = {0};
    bool more = true;
    assert_int_equal(run_create(c, &o, &r, &e), SO_OK);
    assert_int_equal(run_step(r, &more, &e), SO_ERR_INPUT);
    assert_false(more);
    assert_int_equal(run_finish(r, &e), SO_ERR_INPUT);
    assert_int_equal(run_start(r, &e), SO_OK);
    assert_int_equal(run_start(r, &e), SO_ERR_INPUT);
    assert_int_equal(run_serve(r, NULL, NULL, &e), SO_ERR_INPUT);
    run_free(r);
    /* a resume needs a directory */
    o.mode = RUN_DIR_RESUME;
    assert_int_equal(run_create(c, &o, &r, &e), SO_ERR_INPUT);
    assert_null(r);
    free(c);
}

/* DIR/run.lock as another process would have left it. */
static void write_lock(const char *dir, long pid, const char *host, const char *boot,
                       unsigned long long proc_start)
{
    char path[300];
    snprintf(path, sizeof path, "%s/run.lock", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "pid %ld\nhost %s\nboot %s\nstarted 1700000000\nproc_start %llu\ncommand optimize\n",
            pid, host, boot, proc_start);
    assert_int_equal(fclose(f), 0);
}

static void this_boot(char *buf, size_t n)
{
    FILE *f = fopen("/proc/sys/kernel/random/boot_id", "r");
    buf[0] = '\0';
    if (f && fgets(buf, (int)n, f))
        buf[strcspn(buf, "\n")] = '\0';
    if (f)
        fclose(f);
}

/* The lock alone: a second take is refused naming the holder, a release
 * removes it; a stale lock (its pid gone, its pid reused, another boot) is
 * replaced and said, another host's is refused. */
static void one_writer_per_directory(void **state)
{
    (void)state;
    err_t e = {0};
    run_lock_t *l = NULL, *l2 = NULL;
    run_lock_info_t info;
    run_lock_state_t st;
    char host[256], boot[64], text[600];
    gethostname(host, sizeof host);
    this_boot(boot, sizeof boot);
    assert_int_equal(mkdir("locked", 0755), 0);
    assert_int_equal(run_lock_take("locked", "optimize", &l, &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_FREE);
    assert_int_equal(run_lock_probe("locked", &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_HELD);
    assert_int_equal(info.pid, (long)getpid());
    assert_string_equal(info.host, host);
    assert_string_equal(info.command, "optimize");
    assert_int_equal(run_lock_take("locked", "enumerate", &l2, NULL, NULL, &e), SO_ERR_INPUT);
    assert_null(l2);
    if (!strstr(e.msg, "locked is in use by optimize pid") || !strstr(e.msg, "runs wait locked"))
        fail_msg("%s", e.msg);
    run_lock_release(l);
    assert_int_not_equal(access("locked/run.lock", F_OK), 0);
    assert_int_equal(run_lock_probe("locked", &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_FREE);
    /* a process that is gone (a child that exited) */
    pid_t child = fork();
    if (child == 0)
        _exit(0);
    assert_int_equal(waitpid(child, NULL, 0), child);
    write_lock("locked", child, host, boot[0] ? boot : "-", 0);
    assert_int_equal(run_lock_probe("locked", &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_STALE_GONE);
    run_lock_describe(&info, st, text, sizeof text);
    assert_non_null(strstr(text, "the process is gone"));
    assert_int_equal(run_lock_take("locked", "optimize", &l, &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_STALE_GONE);
    assert_int_equal(info.pid, (long)child);
    run_lock_release(l);
    /* this pid, but another process's start time: the pid was reused */
    write_lock("locked", (long)getpid(), host, boot[0] ? boot : "-", 1);
    assert_int_equal(run_lock_probe("locked", &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_STALE_GONE);
    /* another boot of this host */
    if (boot[0]) {
        write_lock("locked", (long)getpid(), host, "00000000-0000-0000-0000-000000000000", 0);
        assert_int_equal(run_lock_probe("locked", &info, &st, &e), SO_OK);
        assert_int_equal(st, RUN_LOCK_STALE_BOOT);
        assert_int_equal(run_lock_take("locked", "optimize", &l, &info, &st, &e), SO_OK);
        assert_int_equal(st, RUN_LOCK_STALE_BOOT);
        run_lock_release(l);
    }
    /* another host: whether it runs cannot be told here */
    write_lock("locked", 1, "elsewhere.example", "-", 0);
    assert_int_equal(run_lock_probe("locked", &info, &st, &e), SO_OK);
    assert_int_equal(st, RUN_LOCK_ELSEWHERE);
    assert_int_equal(run_lock_take("locked", "optimize", &l, NULL, NULL, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "this host cannot tell whether it still runs"));
    assert_int_equal(access("locked/run.lock", F_OK), 0);
}

/* runs stop and the TUI's stop signal only the process that holds the
 * lock's flock: a run.lock that names a live process nobody locked with (a
 * copied or hand-made file, a stale one whose pid came back) is refused and
 * that process is left alone (found by review: it got the SIGINT). */
static void a_stop_signals_only_the_lock_holder(void **state)
{
    (void)state;
    err_t e = {0};
    run_lock_info_t info;
    char host[256], boot[64];
    gethostname(host, sizeof host);
    this_boot(boot, sizeof boot);
    pid_t child = fork();
    if (child == 0) {
        for (;;)
            pause();
    }
    assert_true(child > 0);
    assert_int_equal(mkdir("forged", 0755), 0);
    write_lock("forged", child, host, boot[0] ? boot : "-", 0);
    assert_int_equal(run_lock_signal("forged", SIGINT, &info, &e), SO_ERR_INPUT);
    if (!strstr(e.msg, "no process holds its lock") || !strstr(e.msg, "nothing signalled"))
        fail_msg("%s", e.msg);
    assert_int_equal(waitpid(child, NULL, WNOHANG), 0); /* alive: not signalled */
    kill(child, SIGKILL);
    assert_int_equal(waitpid(child, NULL, 0), child);
    /* no lock, and a held one (signal 0: the holder is there, nothing sent) */
    assert_int_equal(mkdir("holder", 0755), 0);
    assert_int_equal(run_lock_signal("holder", 0, &info, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "holder is not running (no run.lock)"));
    run_lock_t *l = NULL;
    assert_int_equal(run_lock_take("holder", "optimize", &l, NULL, NULL, &e), SO_OK);
    assert_int_equal(run_lock_signal("holder", 0, &info, &e), SO_OK);
    assert_int_equal(info.pid, (long)getpid());
    run_lock_release(l);
}

/* The run directory's readers take regular files only (found by review: a
 * FIFO progress.cfg or run.lock made runs show hang; a directory read as
 * "state: unknown" without a word). */
static void readers_refuse_what_is_no_file(void **state)
{
    (void)state;
    err_t e = {0};
    assert_int_equal(mkdir("nofile", 0755), 0);
    assert_int_equal(mkfifo("nofile/progress.cfg", 0644), 0);
    runs_progress_t p;
    assert_int_equal(runs_progress_read("nofile", &p, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "nofile/progress.cfg: not a regular file"));
    runs_status_t st;
    assert_int_equal(runs_read("nofile", &st, &e), SO_OK);
    assert_int_equal(st.state, RUNS_UNKNOWN);
    assert_non_null(strstr(st.s.note, "not a regular file"));
    assert_int_equal(mkfifo("nofile/run.lock", 0644), 0);
    run_lock_info_t info;
    run_lock_state_t ls;
    assert_int_equal(run_lock_probe("nofile", &info, &ls, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "nofile/run.lock: not a regular file"));
}

/* A run holds its directory from run_create to run_free: another run into
 * it (--force, a resume) is refused and touches none of its files. */
static void a_run_holds_its_directory(void **state)
{
    (void)state;
    case_t *c = default_case();
    run_options_t o;
    options(&o, "held", 2, NULL);
    o.events = (run_events_t){0};
    run_t *a = run_through(c, &o), *b = NULL;
    err_t e = {0};
    char *before = slurp("held/pareto.csv");
    assert_non_null(before);
    assert_int_equal(access("held/run.lock", F_OK), 0);
    o.mode = RUN_DIR_FORCE;
    assert_int_equal(run_create(c, &o, &b, &e), SO_ERR_INPUT);
    assert_null(b);
    assert_non_null(strstr(e.msg, "held is in use by optimize pid"));
    assert_int_equal(access("held/pareto.csv", F_OK), 0);
    nsga2_run_t *rec = calloc(1, sizeof *rec);
    run_options_init(&o, RUN_OPTIMIZE);
    assert_int_equal(run_resume_options("held", &o, rec, &e), SO_OK);
    assert_int_equal(run_create(c, &o, &b, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "in use"));
    char *after = slurp("held/pareto.csv");
    assert_string_equal(before, after);
    run_free(a);
    assert_int_not_equal(access("held/run.lock", F_OK), 0);
    /* free again: the resume takes it and finds the run finished, which it
     * refuses (nothing to resume: it had re-run a finished run, found by
     * review), letting it go; a forced run takes it and holds it */
    assert_int_equal(run_create(c, &o, &b, &e), SO_ERR_INPUT);
    assert_null(b);
    assert_non_null(strstr(e.msg, "--resume held: the run finished (generation limit at "
                                  "generation 2): nothing to resume"));
    assert_null(strstr(e.msg, "in use"));
    assert_int_not_equal(access("held/run.lock", F_OK), 0);
    char *kept = slurp("held/pareto.csv");
    assert_string_equal(before, kept);
    free(kept);
    options(&o, "held", 2, NULL);
    o.events = (run_events_t){0};
    o.mode = RUN_DIR_FORCE;
    assert_int_equal(run_create(c, &o, &b, &e), SO_OK);
    assert_int_equal(access("held/run.lock", F_OK), 0);
    run_free(b);
    assert_int_not_equal(access("held/run.lock", F_OK), 0);
    free(before);
    free(after);
    free(rec);
    free(c);
}

/* --force replaces an earlier run's files only once the new run can start:
 * a set-up that fails (here the PSD target's baseline, one solver step an
 * interval) leaves every earlier file as it was, run.log included, and says
 * so; a new directory's run.log tells why it stayed empty. */
static void a_forced_run_that_cannot_start_keeps_the_earlier_run(void **state)
{
    (void)state;
    static const char *const files[] = {"pareto.csv", "evaluations.csv", "checkpoint.cfg",
                                        "result.cfg", "run.log",         "progress.cfg"};
    case_t *c = default_case();
    run_options_t o;
    options(&o, "kept", 2, NULL);
    o.events = (run_events_t){0};
    run_free(run_through(c, &o));
    char *before[6], path[64];
    for (int k = 0; k < 6; k++) {
        snprintf(path, sizeof path, "kept/%s", files[k]);
        assert_non_null(before[k] = slurp(path));
    }
    case_t *bad = default_case();
    bad->solver.max_steps = 1;
    o.no_psd = false;
    o.mode = RUN_DIR_FORCE;
    run_t *r = NULL;
    err_t e = {0};
    assert_int_not_equal(run_create(bad, &o, &r, &e), SO_OK);
    assert_null(r);
    assert_non_null(strstr(e.msg, "PSD target"));
    assert_non_null(strstr(e.msg, "the earlier run's files in kept are as they were"));
    for (int k = 0; k < 6; k++) {
        snprintf(path, sizeof path, "kept/%s", files[k]);
        char *after = slurp(path);
        assert_non_null(after);
        assert_string_equal(before[k], after);
        free(after);
        free(before[k]);
    }
    assert_int_not_equal(access("kept/run.lock", F_OK), 0);
    /* a new directory: the reason in run.log, nothing else written */
    o.dir = "cannot";
    o.mode = RUN_DIR_NEW;
    assert_int_not_equal(run_create(bad, &o, &r, &e), SO_OK);
    char *log = slurp("cannot/run.log");
    assert_non_null(log);
    assert_non_null(strstr(log, "set-up failed: PSD target"));
    assert_null(strstr(e.msg, "as they were"));
    assert_int_not_equal(access("cannot/pareto.csv", F_OK), 0);
    free(log);
    /* and the forced run that can start replaces them */
    o.dir = "kept";
    o.mode = RUN_DIR_FORCE;
    o.no_psd = true;
    o.generations = 1;
    run_free(run_through(c, &o));
    char *now = slurp("kept/run.log");
    assert_non_null(now);
    assert_non_null(strstr(now, "generations 1"));
    assert_null(strstr(now, "generations 2"));
    free(now);
    /* forced over a run whose result.cfg is the case it reads, with nothing
     * feasible: that old result.cfg must not pass for this run's (found by
     * review of the change above: it was kept) */
    assert_int_equal(access("kept/result.cfg", F_OK), 0);
    c->constraints.max_stress = 1.0; /* 1 Pa: no design meets it */
    c->disc.allowable_stress = 1.0;
    o.case_path = "kept/result.cfg";
    run_free(run_through(c, &o));
    assert_int_not_equal(access("kept/result.cfg", F_OK), 0);
    free(bad);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(in_memory_equals_directory),
        cmocka_unit_test(an_empty_front_removes_the_earlier_result),
        cmocka_unit_test(a_refined_run_reports_its_front),
        cmocka_unit_test(cancel_before_the_first_generation),
        cmocka_unit_test(a_failed_checkpoint_write_says_failed),
        cmocka_unit_test(resume_continues_bit_identically),
        cmocka_unit_test(directory_modes),
        cmocka_unit_test(progress_line_and_cut),
        cmocka_unit_test(autosave_gets_a_new_directory),
        cmocka_unit_test(calls_out_of_order_are_refused),
        cmocka_unit_test(one_writer_per_directory),
        cmocka_unit_test(a_run_holds_its_directory),
        cmocka_unit_test(a_stop_signals_only_the_lock_holder),
        cmocka_unit_test(readers_refuse_what_is_no_file),
        cmocka_unit_test(a_forced_run_that_cannot_start_keeps_the_earlier_run),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
