/* cli_run — the run set-up shared by optimize and enumerate (cli_run.h). */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "case_io.h"
#include "cli.h"
#include "cli_run.h"
#include "refine.h"
#include "damper_problem.h"
#include "enumerate.h"
#include "checkpoint.h"
#include "nsga2.h"
#include "pareto.h"
#include "rank.h"

/* A signal handler can only reach static storage: the lock-free atomic it sets
 * is the run's cancel flag, read between designs and generations. */
static atomic_int *cancel_flag;
/* The signal that stopped the run (0: none), for the exit status. */
static volatile sig_atomic_t caught_signal;

static void on_signal(int sig)
{
    caught_signal = sig;
    if (cancel_flag)
        atomic_store(cancel_flag, 1);
}

int cli_run_exit_status(int rc)
{
    return rc == EXIT_OK && caught_signal ? 128 + caught_signal : rc;
}

void cli_run_catch_signals(atomic_int *flag)
{
    cancel_flag = flag;
    struct sigaction sa = {0};
    sa.sa_handler = flag ? on_signal : SIG_DFL;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

void cli_run_say(progress_ctx_t *pc, const char *line)
{
    if (pc->tty)
        fprintf(stderr, "\r\033[K%s", line);
    else
        fprintf(stderr, "%s\n", line);
    if (pc->log)
        fprintf(pc->log, "%s\n", line);
}

void cli_run_progress(const opt_progress_t *p, void *arg)
{
    char line[256];
    snprintf(line, sizeof line,
             "gen %d: %ld evaluations (%ld unique), front %d, HV %.5g, best %.4g %.4g %.4g, "
             "%.1f s, ETA %.0f s",
             p->generation, p->evaluations, p->unique, p->front_size, p->hv, p->best[0], p->best[1],
             p->best[2], p->elapsed, p->eta);
    cli_run_say(arg, line);
}

/* The files a run writes into its directory. */
static const char *const run_files[] = {"pareto.csv", "evaluations.csv", "result.cfg",
                                        "checkpoint.cfg", "run.log"};

/* A directory that already holds files is an earlier run's: a new run into
 * it is refused (an infeasible run would leave the old result.cfg), unless
 * --force, which first removes the files a run writes. */
static int check_reuse(const char *sub, const char *dir, int force)
{
    DIR *d = opendir(dir);
    const struct dirent *de;
    int used = 0;
    while (d && !used && (de = readdir(d)))
        used = strcmp(de->d_name, ".") && strcmp(de->d_name, "..");
    if (d)
        closedir(d);
    if (!used)
        return EXIT_OK;
    if (!force) {
        cli_error(sub,
                  "%s is not empty (an earlier run's results?): choose another --out, continue "
                  "that run with --resume %s, or replace its results with --force",
                  dir, dir);
        return EXIT_USAGE;
    }
    for (size_t i = 0; i < sizeof run_files / sizeof run_files[0]; i++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", dir, run_files[i]);
        if (unlink(path) && errno != ENOENT) {
            cli_error(sub, "--force: cannot remove %s: %s", path, strerror(errno));
            return EXIT_USAGE;
        }
    }
    return EXIT_OK;
}

/* The output directory before any computing: created unless resuming (a
 * resume needs the run it continues), proved writable, and not an earlier
 * run's unless resuming or forced. */
static int prepare_dir(const char *sub, const char *dir, int mode)
{
    struct stat st;
    err_t e = {0};
    if (mode == CLI_RUN_RESUME) {
        if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
            fprintf(stderr, "shockopt: --resume %s: %s (nothing to resume)\n", dir,
                    stat(dir, &st) != 0 ? strerror(errno) : "not a directory");
            return EXIT_USAGE;
        }
    } else if (mkdir(dir, 0755) && errno != EEXIST) {
        fprintf(stderr, "shockopt: %s: cannot create the output directory: %s\n", dir,
                strerror(errno));
        return EXIT_USAGE;
    }
    if (atomic_file_check_dir(dir, &e)) {
        fprintf(stderr, "shockopt: cannot write %s/pareto.csv: %s\n", dir, e.msg);
        return EXIT_USAGE;
    }
    return mode == CLI_RUN_RESUME ? EXIT_OK : check_reuse(sub, dir, mode == CLI_RUN_FORCE);
}

int cli_run_setup(const char *sub, const char *case_path, const cli_sets_t *sets, const char *dir,
                  int no_psd, int mode, run_setup_t *s)
{
    memset(s, 0, sizeof *s);
    err_t e = {0};
    s->c = malloc(sizeof *s->c);
    if (!s->c)
        return EXIT_RUN;
    int rc = cli_load_case_set(sub, case_path, sets, s->c);
    if (rc || (rc = prepare_dir(sub, dir, mode)))
        return rc;
    char path[1024];
    snprintf(path, sizeof path, "%s/run.log", dir);
    s->log = fopen(path, mode == CLI_RUN_RESUME ? "a" : "w");
    if (!s->log) {
        fprintf(stderr, "shockopt: %s: %s\n", path, strerror(errno));
        return EXIT_USAGE;
    }
    if (!no_psd && !s->c->optimizer.no_psd && vibration_create(s->c, true, &s->vib, &e)) {
        fprintf(stderr, "shockopt: PSD target: %s\n", e.msg);
        return EXIT_RUN;
    }
    damper_problem_setup(&s->dp, s->c, s->vib, &s->prob);
    return EXIT_OK;
}

void cli_run_free(run_setup_t *s)
{
    if (s->log)
        fclose(s->log);
    damper_problem_free(&s->dp);
    vibration_free(s->vib);
    free(s->c);
}

int cli_run_write_results(const char *dir, dp_results_t *r, const char *note)
{
    err_t e = {0};
    if (dp_write_atomic(dir, "pareto.csv", dp_write_pareto, r, &e) ||
        (r->memo && dp_write_atomic(dir, "evaluations.csv", dp_write_evaluations, r, &e))) {
        fprintf(stderr, "shockopt: %s\n", e.msg);
        return EXIT_RUN;
    }
    if (r->n > 0 && dp_write_result_case(dir, r, note, &e)) {
        fprintf(stderr, "shockopt: %s\n", e.msg);
        return EXIT_RUN;
    }
    return EXIT_OK;
}

int cli_run_write_checkpoint(FILE *fp, const void *arg)
{
    const cli_checkpoint_t *c = arg;
    return nsga2_save_run(c->s, c->run, fp, NULL);
}

int cli_parse_count(const char *opt, const char *arg, long *out)
{
    char *end;
    *out = strtol(arg, &end, 10);
    if (*end || *out < 0 || *out > 1000000000) {
        fprintf(stderr, "shockopt: --%s '%s' must be a non-negative integer\n", opt, arg);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_run_refine(run_setup_t *rs, const opt_memo_t *memo, int threads, atomic_int *cancel,
                   progress_ctx_t *pc, dp_results_t *res, dp_refined_t **refined)
{
    *refined = NULL;
    if (!rs->vib || !memo || !dp_refine_enabled(rs->c))
        return EXIT_OK;
    char line[256];
    snprintf(line, sizeof line, "refine: re-evaluating the front's contenders at a %g s record",
             rs->c->excitation.long_record_s);
    cli_run_say(pc, line);
    err_t e = {0};
    if (dp_refine(&rs->dp, memo, threads, cancel, refined, &e)) {
        if (pc->tty)
            fputc('\n', stderr);
        if (cancel && atomic_load(cancel)) { /* Ctrl-C: the exit status says so */
            fprintf(stderr, "shockopt: refine cancelled; the short-record front is kept\n");
            if (rs->log)
                fprintf(rs->log, "refine cancelled\n");
            return EXIT_OK;
        }
        fprintf(stderr, "shockopt: refine: %s; the short-record front is kept\n", e.msg);
        if (rs->log)
            fprintf(rs->log, "refine failed: %s\n", e.msg);
        return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    const dp_refined_t *r = *refined;
    snprintf(line, sizeof line,
             "refine: %ld feasible designs screened at %g s, %d re-evaluated at %g s, %d on the "
             "front",
             r->screened, rs->c->excitation.record, r->n, r->record_s, r->nf);
    cli_run_say(pc, line);
    if (pc->tty)
        fputc('\n', stderr);
    res->n = r->nf;
    res->x = r->fx;
    res->f = r->ff;
    res->g = r->fg;
    res->refined = r;
    res->psd_record_s = r->record_s;
    return EXIT_OK;
}
