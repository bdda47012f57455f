/* follow — a run followed by reading its directory (follow.h). */
#include "follow.h"
#include "jobs.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "case_io.h"
#include "damper_problem.h"
#include "run_dir.h"
#include "runs.h"

extern char **environ;

enum { MAX_ARGS = 12 };

struct follow {
    int wake_fd;
    pthread_mutex_t lock;
    pthread_cond_t cond;
    pthread_t thread;
    bool joinable, quit;
    /* the thread's job, set before it starts */
    char dir[RUNS_PATH_MAX];
    int nargs; /* > 0: spawn this command line first */
    char args[MAX_ARGS][RUNS_PATH_MAX + 32];
    case_t *c;
    bool own_case;             /* c is the run's own case (follow_case) */
    bool spawning, stop_asked; /* under lock: x while the run's process starts */
    char front_err[300];       /* why pareto.csv did not read ("" it did) */
    opt_status_t *st;          /* published, under lock */
    opt_status_t *work;        /* the thread's */
    opt_status_t *before;      /* what was published when this job began */
    bool fresh;                /* a new run's directory, made by follow_start */
};

static void wake(follow_t *f)
{
    char b = 1;
    ssize_t r = write(f->wake_fd, &b, 1); /* a full pipe already means "look" */
    (void)r;
}

/* The thread's status made public. */
static void publish(follow_t *f)
{
    pthread_mutex_lock(&f->lock);
    long v = f->st->version;
    memcpy(f->st, f->work, sizeof *f->st);
    f->st->version = v + 1;
    pthread_mutex_unlock(&f->lock);
    wake(f);
}

/* ------------------------------------------------------------ the command */

/* Run the command line in args (this program), its standard output and
 * error into out: its exit status, -1 when it could not start. */
static int spawn(follow_t *f, char *out, size_t n)
{
    char *argv[MAX_ARGS + 1];
    for (int i = 0; i < f->nargs; i++)
        argv[i] = f->args[i];
    argv[f->nargs] = NULL;
    int p[2];
    out[0] = '\0';
    if (pipe(p) != 0) {
        snprintf(out, n, "pipe: %s", strerror(errno));
        return -1;
    }
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t at;
    sigset_t none, dflt;
    sigemptyset(&none);
    sigemptyset(&dflt);
    sigaddset(&dflt, SIGINT);
    sigaddset(&dflt, SIGTERM);
    sigaddset(&dflt, SIGHUP);
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, p[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, p[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, p[0]);
    posix_spawn_file_actions_addclose(&fa, p[1]);
    posix_spawnattr_init(&at);
    /* this thread blocks the signals the UI handles: the run must not */
    posix_spawnattr_setsigmask(&at, &none);
    posix_spawnattr_setsigdefault(&at, &dflt);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    pid_t pid;
    int rc = posix_spawn(&pid, "/proc/self/exe", &fa, &at, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&at);
    close(p[1]);
    size_t len = 0;
    ssize_t k;
    while (rc == 0 && (k = read(p[0], out + len, n - 1 - len)) != 0) {
        if (k < 0 && errno == EINTR)
            continue;
        if (k < 0)
            break;
        len += (size_t)k;
        if (len == n - 1) { /* the rest is read and dropped */
            char sink[256];
            while (read(p[0], sink, sizeof sink) > 0)
                ;
            break;
        }
    }
    out[len] = '\0';
    close(p[0]);
    if (rc != 0) {
        snprintf(out, n, "cannot start shockopt: %s", strerror(rc));
        return -1;
    }
    int ws;
    while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
        ;
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
}

/* The last line of text that starts with "shockopt " (an error), else its
 * last line. */
static void last_message(const char *text, char *buf, size_t n)
{
    const char *best = NULL, *last = NULL;
    for (const char *s = text; *s;) {
        size_t k = strcspn(s, "\n");
        if (k) {
            last = s;
            if (!strncmp(s, "shockopt ", 9))
                best = s;
        }
        s += k + (s[k] == '\n');
    }
    const char *m = best ? best : last ? last : "failed without a message";
    snprintf(buf, n, "%.*s", (int)strcspn(m, "\n"), m);
}

/* ------------------------------------------------------------ reading */

/* The front so far from DIR/pareto.csv, when the file changed (*seen: its
 * size and time). */
static void read_front(follow_t *f, struct stat *seen, bool force)
{
    char path[RUNS_PATH_MAX + 32];
    struct stat sb;
    opt_status_t *o = f->work;
    snprintf(path, sizeof path, "%s/%s", f->dir, run_file_name(RUN_FILE_PARETO));
    if (stat(path, &sb) != 0)
        return;
    if (!force && sb.st_ino == seen->st_ino && sb.st_size == seen->st_size &&
        sb.st_mtim.tv_sec == seen->st_mtim.tv_sec && sb.st_mtim.tv_nsec == seen->st_mtim.tv_nsec)
        return;
    double *x, *fx, *g;
    int m = 2;
    err_t e = {0};
    int n = dp_read_pareto(path, f->c, &x, &fx, &g, &m, &e);
    if (n < 0) { /* never half a file (atomic): another case's levels, say */
        snprintf(f->front_err, sizeof f->front_err, "%.299s", e.msg);
        return;
    }
    f->front_err[0] = '\0';
    *seen = sb;
    n = n < JOBS_MAX_FRONT ? n : JOBS_MAX_FRONT;
    if (n > 0 || o->m == 0)
        o->m = m;
    o->n = n;
    if (n > 0) {
        memcpy(o->x, x, sizeof(double) * (size_t)n * CASE_NVARS);
        memcpy(o->f, fx, sizeof(double) * (size_t)n * o->m);
        memcpy(o->g, g, sizeof(double) * (size_t)n * DP_NCON);
    }
    free(x);
    free(fx);
    free(g);
}

/* The progress of s into the status. */
static void take_progress(opt_status_t *o, const runs_status_t *s)
{
    const run_progress_t *p = &s->s.p;
    o->running = s->state == RUNS_RUNNING;
    o->saw_running |= o->running;
    o->settings = (opt_settings_t){s->s.population, p->generations, s->s.seed};
    o->progress =
        (opt_progress_t){.generation = p->generation < 0 ? 0 : p->generation, /* seeding */
                         .evaluations = p->evaluations,
                         .unique = p->unique,
                         .front_size = p->front_size,
                         .hv = p->hv,
                         .elapsed = p->elapsed,
                         .eta = p->eta};
    memcpy(o->progress.best, p->best, sizeof o->progress.best);
    if (p->m)
        o->m = p->m;
    o->refining = p->state == RUN_REFINING;
    o->has_hv = run_progress_has_hv(p);
    o->refine_done = p->refine_done;
    o->refine_total = p->refine_total;
    o->refine_screened = s->s.refine_screened;
    o->refined = s->s.refined;
    o->psd_record_s = s->s.psd_record_s;
    if (s->s.refined)
        snprintf(o->refine_note, sizeof o->refine_note,
                 "refined: %d of %ld feasible re-run at %g s, %d on the front", s->s.refine_n,
                 s->s.refine_screened, s->s.psd_record_s, p->front_size);
    else
        o->refine_note[0] = '\0';
    snprintf(o->status, sizeof o->status, "%s", o->running ? "running" : "");
}

/* How the run ended, as the Optimize screen says it. */
static void end_status(follow_t *f, const runs_status_t *s)
{
    opt_status_t *o = f->work;
    const run_progress_t *p = &s->s.p;
    char note[520] = "";
    o->failed = s->state == RUNS_FAILED || s->state == RUNS_STALE || s->state == RUNS_UNKNOWN;
    if (p->refine_total > 0 && !o->refined && s->state != RUNS_FINISHED)
        snprintf(o->refine_note, sizeof o->refine_note, "refine %s: the %g s front is kept",
                 s->state == RUNS_STOPPED ? "cancelled" : "failed", o->psd_record_s);
    if (f->front_err[0])
        snprintf(note, sizeof note, "; the front: %s", f->front_err);
    else if (o->refine_note[0])
        snprintf(note, sizeof note, "; %s", o->refine_note);
    if (s->state == RUNS_STALE)
        snprintf(o->status, sizeof o->status,
                 "its process is gone (stale, at generation %d): r on the Runs screen resumes it",
                 p->generation);
    else if (s->state == RUNS_UNKNOWN)
        snprintf(o->status, sizeof o->status, "a run directory without %s",
                 run_file_name(RUN_FILE_PROGRESS));
    else if (s->state == RUNS_FAILED) {
        char path[RUNS_PATH_MAX + 32], msg[220];
        snprintf(path, sizeof path, "%s/%s", f->dir, run_file_name(RUN_FILE_LOG));
        FILE *log = fopen(path, "r");
        char *text = calloc(1, 65536);
        /* its last 64 KB: the error is at the end */
        if (log && fseek(log, -65535, SEEK_END) != 0)
            rewind(log);
        if (log && text && fread(text, 1, 65535, log) == 0)
            text[0] = '\0';
        last_message(text ? text : "", msg, sizeof msg);
        snprintf(o->status, sizeof o->status, "failed: %s", msg);
        free(text);
        if (log)
            fclose(log);
    } else if (p->kind == RUN_ENUMERATE)
        snprintf(o->status, sizeof o->status, "enumerate %s: %ld designs%.150s",
                 s->state == RUNS_STOPPED ? "cancelled" : "done", p->evaluations, note);
    else
        snprintf(o->status, sizeof o->status,
                 "%s after generation %d, %ld unique evaluations%.150s", nsga2_stop_name(p->stop),
                 p->generation, p->unique, note);
}

/* Wait 1 / FOLLOW_HZ s; false when told to quit. */
static bool nap(follow_t *f)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    t.tv_nsec += (long)(1e9 / FOLLOW_HZ);
    t.tv_sec += t.tv_nsec / 1000000000L;
    t.tv_nsec %= 1000000000L;
    pthread_mutex_lock(&f->lock);
    while (!f->quit && pthread_cond_timedwait(&f->cond, &f->lock, &t) == 0)
        ;
    bool go = !f->quit;
    pthread_mutex_unlock(&f->lock);
    return go;
}

/* A new run's directory whose process refused to start holds only the case
 * follow_start saved and the run.log of the refusal: removed, as a refused
 * `optimize --detach` leaves none (found by review: an "unknown" run on the
 * Runs screen); anything else in it stays. */
static void drop_fresh_dir(const follow_t *f)
{
    char path[RUNS_PATH_MAX + 64];
    if (f->nargs >= 4 && !strcmp(f->args[2], "-c"))
        unlink(f->args[3]);
    if (run_dir_path(f->dir, RUN_FILE_LOG, path, sizeof path, NULL) == SO_OK)
        unlink(path);
    rmdir(f->dir);
}

static void *follow_main(void *arg)
{
    follow_t *f = arg;
    opt_status_t *o = f->work;
    char out[2048];
    if (f->nargs && spawn(f, out, sizeof out) != 0) {
        /* refused (a case the rig refuses, a directory in use): the run
         * shown before stays shown, with the reason (found by review: its
         * front was wiped and the reason cut at 256 bytes) */
        char why[sizeof o->status];
        last_message(out, why, sizeof why);
        memcpy(o, f->before, sizeof *o);
        o->running = o->saw_running = o->refining = false;
        o->start_failed = true;
        snprintf(o->status, sizeof o->status, "%s", why);
        if (f->fresh)
            drop_fresh_dir(f);
        pthread_mutex_lock(&f->lock);
        f->spawning = f->stop_asked = false;
        pthread_mutex_unlock(&f->lock);
        publish(f);
        return NULL;
    }
    o->saw_running = f->nargs > 0; /* it started: its end is this TUI's */
    pthread_mutex_lock(&f->lock);
    bool stop = f->stop_asked;
    f->spawning = f->stop_asked = false;
    pthread_mutex_unlock(&f->lock);
    if (stop) /* x came while it started: it stops after its set-up */
        follow_stop_dir(f->dir, NULL);
    struct stat seen = {0};
    runs_status_t *all = calloc(2, sizeof *all), *rs = all, *prev = all ? all + 1 : NULL;
    bool first = true;
    while (rs) {
        err_t e = {0};
        if (runs_read(f->dir, rs, &e)) {
            snprintf(o->status, sizeof o->status, "%.250s", e.msg);
            o->running = false;
            publish(f);
            break;
        }
        bool over = rs->state != RUNS_RUNNING;
        if (first || over || memcmp(&rs->s, &prev->s, sizeof rs->s)) {
            take_progress(o, rs);
            read_front(f, &seen, over);
            if (over)
                end_status(f, rs);
            publish(f);
        }
        first = false;
        *prev = *rs;
        if (over || !nap(f))
            break;
    }
    if (!rs) {
        snprintf(o->status, sizeof o->status, "out of memory");
        publish(f);
    }
    free(all);
    return NULL;
}

/* ------------------------------------------------------------ the API */

follow_t *follow_create(int wake_fd)
{
    follow_t *f = calloc(1, sizeof *f);
    if (!f)
        return NULL;
    f->wake_fd = wake_fd;
    f->c = malloc(sizeof *f->c);
    f->st = calloc(1, sizeof *f->st);
    f->work = calloc(1, sizeof *f->work);
    f->before = calloc(1, sizeof *f->before);
    pthread_mutex_init(&f->lock, NULL);
    pthread_cond_init(&f->cond, NULL);
    if (!f->c || !f->st || !f->work || !f->before) {
        follow_free(f);
        return NULL;
    }
    return f;
}

/* The thread ended (told to when it still reads). */
static void finish(follow_t *f)
{
    if (!f->joinable)
        return;
    pthread_mutex_lock(&f->lock);
    f->quit = true;
    pthread_cond_broadcast(&f->cond);
    pthread_mutex_unlock(&f->lock);
    pthread_join(f->thread, NULL);
    f->joinable = false;
    f->quit = false;
}

void follow_free(follow_t *f)
{
    if (!f)
        return;
    finish(f);
    pthread_mutex_destroy(&f->lock);
    pthread_cond_destroy(&f->cond);
    free(f->c);
    free(f->st);
    free(f->work);
    free(f->before);
    free(f);
}

/* The thread for dir (args already set), the status reset to running;
 * own: c is the run's own case. */
static int begin(follow_t *f, const char *dir, const case_t *c, bool own, err_t *e)
{
    finish(f);
    if (snprintf(f->dir, sizeof f->dir, "%s", dir) >= (int)sizeof f->dir)
        return err_set(e, SO_ERR_INPUT, "%.200s...: the path is too long", dir);
    *f->c = *c;
    f->own_case = own;
    f->front_err[0] = '\0';
    pthread_mutex_lock(&f->lock);
    memcpy(f->before, f->st, sizeof *f->before); /* shown again if the start is refused */
    pthread_mutex_unlock(&f->lock);
    memset(f->work, 0, sizeof *f->work);
    f->work->running = true; /* until the directory says more */
    snprintf(f->work->status, sizeof f->work->status, "%s", f->nargs ? "starting" : "running");
    pthread_mutex_lock(&f->lock);
    f->spawning = f->nargs > 0;
    f->stop_asked = false;
    pthread_mutex_unlock(&f->lock);
    publish(f);
    int rc = jobs_thread_start(&f->thread, follow_main, f);
    if (rc) { /* nothing was spawned: the run never started */
        f->work->running = false;
        f->work->failed = true;
        snprintf(f->work->status, sizeof f->work->status, "cannot start the follower thread: %s",
                 strerror(rc));
        publish(f);
        return err_set(e, SO_ERR_RUN, "cannot start the follower thread: %s", strerror(rc));
    }
    f->joinable = true;
    return SO_OK;
}

static bool running(follow_t *f)
{
    pthread_mutex_lock(&f->lock);
    bool r = f->st->running;
    pthread_mutex_unlock(&f->lock);
    return r;
}

static void set_args(follow_t *f, const char *const *argv)
{
    f->nargs = 0;
    for (int i = 0; argv[i] && i < MAX_ARGS; i++)
        snprintf(f->args[f->nargs++], sizeof f->args[0], "%s", argv[i]);
}

int follow_start(follow_t *f, const char *folder, const case_t *c, const char *case_path, char *dir,
                 size_t n, err_t *e)
{
    if (running(f))
        return err_set(e, SO_ERR_INPUT, "an optimization is running (x stops it)");
    if (!c->optimizer.no_psd && c->optimizer.travel_objective) /* opt_status_t: m <= 3 */
        return err_set(e, SO_ERR_INPUT,
                       "optimizer.travel_objective (4 objectives): the TUI follows 3; run "
                       "shockopt optimize or enumerate");
    int rc = runs_new_dir(folder, case_path, dir, n, e);
    if (rc)
        return rc;
    /* the case under its file's name (the Runs screen and runs list show it) */
    char file[RUNS_PATH_MAX + 200], base[128];
    const char *name = case_path && strcmp(case_path, "-") ? case_path : "built-in";
    const char *slash = strrchr(name, '/');
    snprintf(base, sizeof base, "%s", slash ? slash + 1 : name);
    size_t len = strlen(base);
    snprintf(file, sizeof file, "%s/%.*s.cfg", dir,
             (int)(len > 4 && !strcmp(base + len - 4, ".cfg") ? len - 4 : len), base);
    if ((rc = case_io_save(file, c, e)))
        return rc;
    const char *argv[] = {"shockopt", "optimize", "-c",         file,   "--out",
                          dir,        "--detach", "--runs-dir", folder, NULL};
    set_args(f, argv);
    f->fresh = true;
    return begin(f, dir, c, true, e);
}

int follow_attach(follow_t *f, const char *dir, const case_t *c, bool own, err_t *e)
{
    f->nargs = 0;
    f->fresh = false;
    return begin(f, dir, c, own, e);
}

int follow_resume(follow_t *f, const char *folder, const char *dir, const case_t *c, bool own,
                  err_t *e)
{
    const char *argv[] = {"shockopt", "optimize",   "--resume", dir,
                          "--detach", "--runs-dir", folder,     NULL};
    set_args(f, argv);
    f->fresh = false;
    return begin(f, dir, c, own, e);
}

const case_t *follow_case(const follow_t *f)
{
    return f->dir[0] && f->own_case ? f->c : NULL;
}

int follow_stop_dir(const char *dir, err_t *e)
{
    run_lock_info_t i;
    return run_lock_signal(dir, SIGINT, &i, e);
}

int follow_stop(follow_t *f, err_t *e)
{
    if (!f->dir[0])
        return err_set(e, SO_ERR_INPUT, "no run is followed");
    pthread_mutex_lock(&f->lock);
    bool later = f->spawning;
    f->stop_asked |= later;
    pthread_mutex_unlock(&f->lock);
    return later ? SO_OK : follow_stop_dir(f->dir, e);
}

int follow_status(follow_t *f, long *seen, opt_status_t *out)
{
    int fresh = 0;
    pthread_mutex_lock(&f->lock);
    if (f->st->version != *seen) {
        memcpy(out, f->st, sizeof *out);
        *seen = f->st->version;
        fresh = 1;
    }
    pthread_mutex_unlock(&f->lock);
    return fresh;
}

void follow_dir(follow_t *f, char *buf, size_t n)
{
    snprintf(buf, n, "%s", f->dir);
}
