/* shockopt runs: the runs in the runs folder (study/runs.h) and any run
 * directory: list, show, stop (SIGINT: the run checkpoints and ends as
 * Ctrl-C ends it), resume (in the background), wait. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "runs.h"

typedef struct {
    int json;
    const char *runs_dir;
    long threads;
} runs_args_t;

static const cli_use_t runs_options[] = {
    {&cli_opt_json, CLI_AT(runs_args_t, json),
     .help = "list and show as JSON (one array; unknown numbers are null)"},
    {&cli_opt_runs_dir, CLI_AT(runs_args_t, runs_dir)},
    {&cli_opt_threads, CLI_AT(runs_args_t, threads),
     .help = "resume: worker threads (default: the run's)"},
    {.opt = NULL}};

/* ------------------------------------------------------------ the fields */

static void when(long long t, char *buf, size_t n)
{
    time_t s = (time_t)t;
    struct tm tm;
    if (t <= 0 || !localtime_r(&s, &tm))
        snprintf(buf, n, "-");
    else
        strftime(buf, n, "%Y-%m-%d %H:%M:%S", &tm);
}

static const char *case_name(const runs_status_t *r)
{
    const char *p = r->s.case_path;
    const char *slash = strrchr(p, '/');
    return !r->have_progress ? "-" : !p[0] ? "built-in" : slash ? slash + 1 : p;
}

/* "12/60" (the last complete generation of the total) or "40 %". */
static void progress_of(const runs_status_t *r, char *buf, size_t n)
{
    const run_progress_t *p = &r->s.p;
    if (!r->have_progress)
        snprintf(buf, n, "-");
    else if (p->kind == RUN_ENUMERATE)
        snprintf(buf, n, "%.0f %%",
                 p->designs > 0 ? 100.0 * (double)p->evaluations / p->designs : 0.0);
    else
        snprintf(buf, n, "%d/%d", p->generation < 0 ? 0 : p->generation, p->generations);
}

static void best_of(const runs_status_t *r, char *buf, size_t n)
{
    const run_progress_t *p = &r->s.p;
    size_t k = (size_t)snprintf(buf, n, "%s", p->front_size > 0 ? "" : "-");
    for (int j = 0; p->front_size > 0 && j < p->m && k < n; j++)
        k += (size_t)snprintf(buf + k, n - k, "%s%.4g", j ? " " : "", p->best[j]);
}

static void eta_of(const runs_status_t *r, char *buf, size_t n)
{
    double s = r->s.p.eta;
    if (r->state != RUNS_RUNNING || !isfinite(s) || s < 0)
        snprintf(buf, n, "-");
    else if (s < 100)
        snprintf(buf, n, "%.0f s", s);
    else if (s < 6000)
        snprintf(buf, n, "%.0f min", s / 60);
    else
        snprintf(buf, n, "%.1f h", s / 3600);
}

/* Why a run is stale and what to do. */
static void stale_note(const runs_status_t *r, char *buf, size_t n)
{
    char who[512];
    if (r->lock_state == RUN_LOCK_FREE)
        snprintf(who, sizeof who, "its process ended without its last word");
    else
        run_lock_describe(&r->lock, r->lock_state, who, sizeof who);
    snprintf(buf, n, "%s; %s", who,
             r->have_checkpoint ? "shockopt runs resume continues it"
                                : "no checkpoint: start it again with --force");
}

/* ------------------------------------------------------------ text */

static void list_text(const runs_status_t *l, int n, const char *where)
{
    int w = 4;
    for (int i = 0; i < n; i++)
        w = (int)strlen(l[i].name) > w ? (int)strlen(l[i].name) : w;
    if (where)
        printf("runs in %s: %d\n", where, n);
    if (!n)
        return;
    printf("%-*s  %-8s  %-16s  %-19s  %-12s  %-9s  %-26s  %s\n", w, "NAME", "STATE", "CASE",
           "STARTED", "HOST", "PROGRESS", "BEST", "ETA");
    for (int i = 0; i < n; i++) {
        const runs_status_t *r = &l[i];
        char t[32], g[32], b[128], eta[32];
        when(r->s.started, t, sizeof t);
        progress_of(r, g, sizeof g);
        best_of(r, b, sizeof b);
        eta_of(r, eta, sizeof eta);
        const char *host = r->lock.host[0] ? r->lock.host : r->s.host[0] ? r->s.host : "-";
        printf("%-*s  %-8s  %-16.16s  %-19s  %-12.12s  %-9s  %-26s  %s\n", w, r->name,
               runs_state_name(r->state), case_name(r), t, host, g, b, eta);
    }
    for (int i = 0; i < n; i++)
        if (l[i].state == RUNS_STALE) {
            char note[800];
            stale_note(&l[i], note, sizeof note);
            printf("stale: %s: %s\n", l[i].name, note);
        }
}

static void show_text(const runs_status_t *r)
{
    const run_progress_t *p = &r->s.p;
    char t[32], u[32], g[32], b[128], eta[32];
    when(r->s.started, t, sizeof t);
    when(r->s.updated, u, sizeof u);
    progress_of(r, g, sizeof g);
    best_of(r, b, sizeof b);
    eta_of(r, eta, sizeof eta);
    printf("directory: %s\nstate: %s\n", r->dir, runs_state_name(r->state));
    if (r->state == RUNS_STALE) {
        char note[800];
        stale_note(r, note, sizeof note);
        printf("stale: %s\n", note);
    }
    if (r->lock_state != RUN_LOCK_FREE)
        printf("lock: %s pid %ld on host %s\n", r->lock.command, r->lock.pid, r->lock.host);
    if (!r->have_progress) {
        if (r->s.note[0]) /* a progress.cfg that could not be read: why */
            printf("note: %s\n", r->s.note);
        return;
    }
    printf("kind: %s\ncase: %s\nhost: %s\npid: %ld\nstarted: %s\nupdated: %s\n",
           p->kind == RUN_ENUMERATE ? "enumerate" : "optimize",
           r->s.case_path[0] ? r->s.case_path : "built-in", r->s.host, r->s.pid, t, u);
    printf("run state: %s (%s)\nprogress: %s\nevaluations: %ld (%ld unique)\n",
           run_state_name(p->state), nsga2_stop_name(p->stop), g, p->evaluations, p->unique);
    printf("front: %d\nbest: %s\n", p->front_size, b);
    if (run_progress_has_hv(p))
        printf("hypervolume: %.5g\n", p->hv);
    else
        printf("hypervolume: - (none: an enumeration's front is exact)\n");
    printf("rate: %.0f evaluations/s\nelapsed: %.1f s\nETA: %s\n", p->rate, p->elapsed, eta);
    if (r->s.note[0])
        printf("note: %s\n", r->s.note);
    if (p->kind == RUN_OPTIMIZE && r->s.checkpoint_generation >= 0) /* what a kill loses */
        printf("checkpoint: generation %d\n", r->s.checkpoint_generation);
    printf("resumable: %s\n", p->kind == RUN_OPTIMIZE && r->have_checkpoint &&
                                      r->state != RUNS_RUNNING && r->state != RUNS_FINISHED
                                  ? "yes"
                                  : "no");
}

/* ------------------------------------------------------------ JSON */

static void json_str(const char *s)
{
    putchar('"');
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\')
            printf("\\%c", *c);
        else if (*c < 0x20)
            printf("\\u%04x", *c);
        else
            putchar(*c);
    }
    putchar('"');
}

/* The shortest round-trip number, null when not finite (cli_json_num). */
static void json_num(double v)
{
    cli_json_num(stdout, v);
}

static void json_run(const runs_status_t *r)
{
    const run_progress_t *p = &r->s.p;
    fputs("{\"dir\": ", stdout);
    json_str(r->dir);
    fputs(", \"name\": ", stdout);
    json_str(r->name);
    printf(", \"state\": \"%s\"", runs_state_name(r->state));
    if (r->lock_state != RUN_LOCK_FREE) {
        printf(", \"lock\": {\"pid\": %ld, \"host\": ", r->lock.pid);
        json_str(r->lock.host);
        printf(", \"started\": %lld, \"stale\": %s}", r->lock.started,
               r->state == RUNS_STALE ? "true" : "false");
    }
    if (r->have_progress) {
        printf(", \"kind\": \"%s\", \"case\": ",
               p->kind == RUN_ENUMERATE ? "enumerate" : "optimize");
        if (r->s.case_path[0])
            json_str(r->s.case_path);
        else /* the built-in case (text: "built-in"): no file */
            fputs("null", stdout);
        fputs(", \"host\": ", stdout);
        json_str(r->s.host);
        printf(", \"pid\": %ld, \"started\": %lld, \"updated\": %lld", r->s.pid, r->s.started,
               r->s.updated);
        printf(", \"run_state\": \"%s\", \"stop\": \"%s\"", run_state_name(p->state),
               nsga2_stop_name(p->stop));
        printf(", \"generation\": %d, \"generations\": %d, \"evaluations\": %ld, \"unique\": %ld",
               p->generation, p->generations, p->evaluations, p->unique);
        printf(", \"designs\": ");
        json_num(p->kind == RUN_ENUMERATE ? p->designs : NAN);
        printf(", \"front\": %d, \"best\": [", p->front_size);
        for (int j = 0; p->front_size > 0 && j < p->m; j++) {
            fputs(j ? ", " : "", stdout);
            json_num(p->best[j]);
        }
        fputs("], \"hv\": ", stdout);
        json_num(run_progress_has_hv(p) ? p->hv : NAN);
        fputs(", \"rate\": ", stdout);
        json_num(p->rate);
        fputs(", \"elapsed\": ", stdout);
        json_num(p->elapsed);
        fputs(", \"eta\": ", stdout);
        json_num(r->state == RUNS_RUNNING ? p->eta : NAN);
        if (r->s.checkpoint_generation >= 0)
            printf(", \"checkpoint_generation\": %d", r->s.checkpoint_generation);
        else /* an enumeration, or no checkpoint yet */
            printf(", \"checkpoint_generation\": null");
        fputs(", \"note\": ", stdout);
        json_str(r->s.note);
    }
    printf(", \"checkpoint\": %s}", r->have_checkpoint ? "true" : "false");
}

static void list_json(const runs_status_t *l, int n)
{
    fputs("[", stdout);
    for (int i = 0; i < n; i++) {
        fputs(i ? ",\n " : "", stdout);
        json_run(&l[i]);
    }
    fputs("]\n", stdout);
}

/* ------------------------------------------------------------ actions */

/* The runs named (each a directory, or a name in the folder) into *l. */
static int read_named(const char *folder, int n, char **names, runs_status_t **l)
{
    *l = calloc((size_t)(n ? n : 1), sizeof **l);
    if (!*l) {
        cli_error("runs", "out of memory");
        return EXIT_RUN;
    }
    for (int i = 0; i < n; i++) {
        char dir[RUNS_PATH_MAX];
        err_t e = {0};
        if (runs_resolve(folder, names[i], dir, sizeof dir, &e) || runs_read(dir, &(*l)[i], &e)) {
            cli_error("runs", "%s", e.msg);
            free(*l);
            *l = NULL;
            return EXIT_USAGE;
        }
    }
    return EXIT_OK;
}

static int act_list(const runs_args_t *a, const char *folder, int n, char **names)
{
    runs_status_t *l = NULL;
    int count = n, rc;
    err_t e = {0};
    if (n)
        rc = read_named(folder, n, names, &l);
    else if ((rc = runs_list(folder, &l, &count, &e)))
        cli_error("runs", "%s", e.msg);
    if (rc)
        return rc == SO_ERR_RUN ? EXIT_RUN : rc;
    if (a->json)
        list_json(l, count);
    else
        list_text(l, count, n ? NULL : folder);
    free(l);
    return EXIT_OK;
}

static int act_show(const runs_args_t *a, const runs_status_t *l, int n)
{
    if (a->json) {
        list_json(l, n);
        return EXIT_OK;
    }
    for (int i = 0; i < n; i++) {
        printf("%s", i ? "\n" : "");
        show_text(&l[i]);
    }
    return EXIT_OK;
}

/* SIGINT to a running run of this host: it checkpoints, writes its files
 * and exits 130, as Ctrl-C in its terminal would. */
static int act_stop(const runs_status_t *l, int n)
{
    int rc = EXIT_OK;
    for (int i = 0; i < n; i++) {
        const runs_status_t *r = &l[i];
        if (r->state != RUNS_RUNNING) {
            cli_error("runs", "%s is not running (%s)", r->dir, runs_state_name(r->state));
            rc = EXIT_RUN;
            continue;
        }
        run_lock_info_t who;
        err_t e = {0};
        if (run_lock_signal(r->dir, SIGINT, &who, &e)) {
            cli_error("runs", "%s", e.msg);
            rc = EXIT_RUN;
        } else {
            fprintf(stderr,
                    "shockopt runs: %s: SIGINT sent to pid %ld: it writes its files and ends "
                    "(shockopt runs wait %s)\n",
                    r->dir, who.pid, r->dir);
        }
    }
    return rc;
}

/* Until none runs; the exit status of the last one not finished (stopped
 * 130, failed or stale 1), else 0. */
static int act_wait(const runs_status_t *l, int n)
{
    int rc = EXIT_OK;
    struct timespec nap = {0, 100000000};
    for (int i = 0; i < n; i++) {
        runs_status_t r = l[i];
        err_t e = {0};
        while (r.state == RUNS_RUNNING) {
            nanosleep(&nap, NULL);
            if (runs_read(l[i].dir, &r, &e)) {
                cli_error("runs", "%s", e.msg);
                return EXIT_RUN;
            }
        }
        printf("%s: %s\n", r.dir, runs_state_name(r.state));
        if (r.state != RUNS_FINISHED)
            rc = r.state == RUNS_STOPPED ? 128 + SIGINT : EXIT_RUN;
    }
    return rc;
}

/* In the background, as optimize --resume DIR --detach does. */
static int act_resume(const runs_args_t *a, const char *folder, const runs_status_t *l, int n)
{
    int rc = EXIT_OK;
    for (int i = 0; i < n && !rc; i++) {
        const runs_status_t *r = &l[i];
        if (r->have_progress && r->s.p.kind == RUN_ENUMERATE) {
            cli_error("runs",
                      "%s is an enumeration: it has no checkpoint to resume; start it "
                      "again (shockopt enumerate --force --out %s)",
                      r->dir, r->dir);
            return EXIT_USAGE;
        }
        char threads[32], name[] = "shockopt optimize", resume[] = "--resume",
                          detach[] = "--detach", runs_dir[] = "--runs-dir", j[] = "-j",
                          dir[RUNS_PATH_MAX], fold[RUNS_PATH_MAX];
        snprintf(threads, sizeof threads, "%ld", a->threads);
        snprintf(dir, sizeof dir, "%s", r->dir);
        snprintf(fold, sizeof fold, "%s", folder);
        char *argv[] = {name, resume, dir, detach, runs_dir, fold, j, threads, NULL};
        rc = cli_optimize(a->threads >= 0 ? 8 : 6, argv);
    }
    return rc;
}

int cli_runs(int argc, char **argv)
{
    runs_args_t a = {.threads = -1};
    int first, rc = cli_parse(&cli_cmd_runs, argc, argv, &a, &first);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    static const char *const acts[] = {"list", "show", "stop", "resume", "wait", NULL};
    const char *act = first < argc ? argv[first] : "list";
    int k = 0;
    while (acts[k] && strcmp(acts[k], act))
        k++;
    if (!acts[k])
        return cli_usage_error("runs", "'%s': expected list, show, stop, resume or wait", act);
    first += first < argc;
    int n = argc - first;
    if (k > 0 && n == 0)
        return cli_usage_error("runs", "%s needs a run: DIR, or a NAME of shockopt runs list", act);
    char folder[RUNS_PATH_MAX];
    err_t e = {0};
    if (runs_folder(a.runs_dir, false, folder, sizeof folder, &e)) {
        cli_error("runs", "%s", e.msg);
        return EXIT_USAGE;
    }
    if (k == 0)
        return act_list(&a, folder, n, argv + first);
    runs_status_t *l = NULL;
    if ((rc = read_named(folder, n, argv + first, &l)))
        return rc;
    rc = k == 1   ? act_show(&a, l, n)
         : k == 2 ? act_stop(l, n)
         : k == 3 ? act_resume(&a, folder, l, n)
                  : act_wait(l, n);
    free(l);
    return rc;
}

static const char *const runs_forms[] = {"show|stop|resume|wait DIR...", NULL};

const cli_command_t cli_cmd_runs = {
    .name = "runs",
    .summary = "the runs in the background: list, show, stop, resume, wait",
    .run = cli_runs,
    .operands = "[list] [DIR...]",
    .forms = runs_forms,
    .about = "The runs of the runs folder (optimize --detach, the TUI's; --runs-dir, else\n"
             "$SHOCKOPT_RUNS_DIR, $XDG_STATE_HOME/shockopt/runs, ~/.local/state/shockopt/runs)\n"
             "and any run directory (optimize --out DIR): DIR, or a NAME as list shows it.\n"
             "  list    every run: state (running, finished, stopped, failed, stale: its\n"
             "          process gone without ending it), case, start, host, generation of\n"
             "          total, best values, ETA\n"
             "  show    one run in full\n"
             "  stop    SIGINT to the run's process: it checkpoints, writes its files and\n"
             "          exits 130, as Ctrl-C does\n"
             "  resume  a stopped or stale optimization, in the background\n"
             "  wait    until the runs end; exit 0 finished, 130 stopped, 1 failed or stale\n",
    .options = runs_options};
