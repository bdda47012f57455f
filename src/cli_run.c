/* cli_run — the command-line front end of a run (cli_run.h). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "cli_run.h"
#include "damper_problem.h"
#include "run_dir.h"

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

/* Columns of the terminal on stderr (ioctl, else $COLUMNS, else 80). */
static int term_width(void)
{
    struct winsize w;
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0)
        return w.ws_col;
    const char *c = getenv("COLUMNS");
    int n = c ? atoi(c) : 0;
    return n > 0 ? n : 80;
}

/* The terminal always gets the line (its leading fields that fit, no wrap);
 * a pipe only run.log's lines, whole.  The refine's reports are not shown. */
static void on_progress(const run_progress_t *p, const char *line, void *arg)
{
    const cli_front_t *f = arg;
    if (p->state == RUN_REFINING || f->detached)
        return;
    if (f->tty) {
        run_line_t l;
        char cut[1400];
        run_progress_line(p, &l);
        run_line_join(&l, (size_t)term_width() - 1, cut, sizeof cut);
        fprintf(stderr, "\r\033[K%s", cut);
    } else if (line) {
        fprintf(stderr, "%s\n", line);
    }
}

/* A line of the run's story: overwritten in place on a terminal unless kept,
 * one per line in a pipe. */
static void on_say(const char *line, bool keep, void *arg)
{
    const cli_front_t *f = arg;
    if (f->detached)
        return;
    if (f->tty)
        fprintf(stderr, "\r\033[K%.*s", term_width() - 1, line);
    else
        fprintf(stderr, "%s\n", line);
    if (f->tty && keep)
        fputc('\n', stderr);
}

static void on_warn(const char *msg, void *arg)
{
    const cli_front_t *f = arg;
    cli_error(f->sub, "%s", msg);
}

void cli_run_front(const char *sub, cli_front_t *f, run_events_t *ev)
{
    *f = (cli_front_t){.sub = sub, .tty = isatty(STDERR_FILENO)};
    *ev = (run_events_t){on_progress, on_say, on_warn, f};
}

void cli_run_end_line(const cli_front_t *f)
{
    if (f->tty && !f->detached)
        fputc('\n', stderr);
}

int cli_run_mpi_start(const char *sub, opt_mpi_t **mpi)
{
    err_t e = {0};
    if (opt_mpi_create(mpi, &e)) {
        cli_error(sub, "%s", e.msg);
        return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    /* how long a silent rank is waited for (README: MPI); for tests and
     * clusters whose designs take longer than the default */
    const char *t = getenv("SHOCKOPT_MPI_TIMEOUT_S");
    if (opt_mpi_rank(*mpi) == 0 && opt_mpi_size(*mpi) > 1 && t && atof(t) > 0)
        opt_mpi_set_timeout(*mpi, atof(t));
    return EXIT_OK;
}

int cli_run_mpi_end(const char *sub, opt_mpi_t *mpi, int status)
{
    int k = opt_mpi_dropped(mpi), mode = opt_mpi_end_mode(mpi);
    if (mode != OPT_MPI_END_FINALIZE)
        fprintf(stderr,
                "shockopt %s: %d MPI rank%s dropped during the run (stopped, too slow or dead): "
                "the results are written; MPI_Abort ends the job (exit status %d) so that no "
                "rank waits for %s in MPI_Finalize\n",
                sub, k, k > 1 ? "s" : "", status, k > 1 ? "them" : "it");
    if (mode == OPT_MPI_END_ABORT_HELD)
        fprintf(stderr,
                "shockopt %s: under mpirun --with-ft ulfm MPI_Abort ends rank 0 only (Open MPI "
                "keeps a fault-tolerant job going): mpirun waits for a dropped rank that is "
                "stopped, not dead, until it continues or is killed\n",
                sub);
    return opt_mpi_end(mpi, status);
}

int cli_run_create(const char *sub, const run_options_t *o, case_t **c, run_t **r)
{
    cli_sets_t sets = {.n = 0};
    for (int i = 0; i < o->nsets && sets.n < CLI_MAX_SETS; i++)
        sets.item[sets.n++] = o->sets[i];
    *r = NULL;
    if (!(*c = malloc(sizeof **c))) {
        cli_error(sub, "out of memory");
        return EXIT_RUN;
    }
    int rc = cli_load_case_set(sub, o->case_path, &sets, *c);
    err_t e = {0};
    if (!rc && o->no_psd && (*c)->optimizer.travel_objective)
        rc = cli_usage_error(sub, "--no-psd: optimizer.travel_objective needs the rig (the "
                                  "mount's travel is the rig run's)");
    if (!rc && run_create(*c, o, r, &e)) {
        cli_error(sub, "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    return rc;
}

void cli_run_warn_unjudged(const run_options_t *o, const case_t *c, run_t *r)
{
    char limits[200], msg[400];
    int n = o->no_psd || c->optimizer.no_psd ? dp_rig_limits(c, limits, sizeof limits) : 0;
    if (!n)
        return;
    snprintf(msg, sizeof msg,
             "--no-psd: %s cannot be judged (%s the rig run's): the front is found without %s",
             limits, n > 1 ? "they are" : "it is", n > 1 ? "them" : "it");
    run_note_warning(r, msg);
}

int cli_run_serve(const char *sub, const run_options_t *o, opt_mpi_t *mpi)
{
    case_t *c = NULL;
    run_t *r = NULL;
    atomic_int cancel = 0;
    err_t e = {0};
    cli_run_create(sub, o, &c, &r); /* a failure is said; rank 0 leaves the rank out */
    /* mpirun passes Ctrl-C on as SIGTERM to every rank: finish the chunk in
     * hand quickly (the rest comes back cancelled) and wait for rank 0's stop */
    cli_run_catch_signals(&cancel);
    int rc = EXIT_OK;
    if (run_serve(r, mpi, &cancel, &e)) {
        cli_error(sub, "%s", e.msg);
        rc = EXIT_RUN;
    }
    cli_run_catch_signals(NULL);
    run_free(r);
    free(c);
    return rc;
}

int cli_run_steps(const cli_front_t *f, run_t *r)
{
    err_t e = {0};
    bool more = true;
    int rc = EXIT_OK;
    while (more && !rc)
        rc = run_step(r, &more, &e);
    cli_run_end_line(f);
    if (rc)
        cli_error(f->sub, "%s", e.msg);
    return rc == SO_ERR_INPUT ? EXIT_USAGE : rc ? EXIT_RUN : EXIT_OK;
}

int cli_run_refine(const cli_front_t *f, run_t *r)
{
    err_t e = {0};
    if (!run_refine(r, &e))
        return EXIT_OK;
    cli_run_end_line(f);
    if (run_cancelled(r)) { /* Ctrl-C: the exit status says so */
        cli_error(f->sub, "refine cancelled; the short-record front is kept");
        return EXIT_OK;
    }
    cli_error(f->sub, "refine: %s; the short-record front is kept", e.msg);
    return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
}

int cli_parse_count(const char *sub, const char *opt, const char *arg, long *out)
{
    char *end;
    *out = strtol(arg, &end, 10);
    if (end == arg || *end || *out < 0 || *out > 1000000000)
        return cli_usage_error(sub, "--%s '%s' must be a non-negative integer", opt, arg);
    return EXIT_OK;
}

void cli_run_where(const char *dir, int failed, char *buf, size_t len)
{
    if (!failed) {
        snprintf(buf, len, "results in %s/", dir);
        return;
    }
    /* the results: run.log and progress.cfg say how the run went */
    static const run_file_t results[] = {RUN_FILE_PARETO, RUN_FILE_EVALUATIONS, RUN_FILE_RESULT,
                                         RUN_FILE_CHECKPOINT};
    char have[160] = "", path[4096];
    struct stat st;
    for (size_t k = 0; k < sizeof results / sizeof results[0]; k++)
        if (run_dir_path(dir, results[k], path, sizeof path, NULL) == 0 && stat(path, &st) == 0) {
            size_t l = strlen(have);
            snprintf(have + l, sizeof have - l, "%s%s", l ? ", " : "", run_file_name(results[k]));
        }
    if (have[0])
        snprintf(buf, len, "%s/ holds %s as last written before the error", dir, have);
    else
        snprintf(buf, len, "no results written in %s/ (run.log says how far the run got)", dir);
}

/* ---------------------------------------------------------------- --detach */

int cli_detach_prepare(const char *sub, const char *runs_dir, const char *case_path, bool fresh,
                       const opt_mpi_t *mpi, cli_detach_t *d, const char **out)
{
    err_t e = {0};
    d->on = true;
    d->fd = -1;
    if (opt_mpi_size(mpi) > 1)
        return cli_usage_error(sub, "--detach under mpirun / srun: let the scheduler run it in "
                                    "the background (sbatch, nohup mpirun ...)");
    if (runs_folder(runs_dir, true, d->folder, sizeof d->folder, &e) ||
        (fresh && runs_new_dir(d->folder, case_path, d->dir, sizeof d->dir, &e))) {
        cli_error(sub, "%s", e.msg);
        return EXIT_USAGE;
    }
    d->made = fresh;
    if (fresh)
        *out = d->dir;
    return EXIT_OK;
}

/* The start failed: a directory made for it goes again. */
static void unmake(cli_detach_t *d)
{
    int kept;
    if (d->made)
        runs_delete(NULL, d->dir, &kept, NULL);
}

int cli_run_detach(const char *sub, const char *dir, cli_detach_t *d)
{
    int p[2];
    if (pipe(p) != 0) {
        cli_error(sub, "--detach: pipe: %s", strerror(errno));
        return EXIT_RUN;
    }
    fflush(stdout);
    fflush(stderr);
    /* from before the fork: a hang-up between it and setsid spares the run */
    signal(SIGHUP, SIG_IGN);
    pid_t pid = fork();
    if (pid < 0) {
        cli_error(sub, "--detach: fork: %s", strerror(errno));
        close(p[0]);
        close(p[1]);
        return EXIT_RUN;
    }
    if (pid == 0) { /* the run's process: a session of its own, deaf to hang-ups */
        close(p[0]);
        setsid();
        d->child = true;
        d->fd = p[1];
        return EXIT_OK;
    }
    close(p[1]);
    unsigned char st = EXIT_RUN;
    ssize_t n;
    while ((n = read(p[0], &st, 1)) < 0 && errno == EINTR)
        ;
    close(p[0]);
    if (n != 1) { /* it died before it said: reap it, say how */
        int ws = 0;
        waitpid(pid, &ws, 0);
        if (WIFSIGNALED(ws))
            cli_error(sub, "--detach: the run's process was killed by signal %d as it started",
                      WTERMSIG(ws));
        else
            cli_error(sub, "--detach: the run's process ended as it started (exit %d)",
                      WIFEXITED(ws) ? WEXITSTATUS(ws) : -1);
        unmake(d);
        return EXIT_RUN;
    }
    if (st != EXIT_OK) {
        waitpid(pid, NULL, 0); /* it ends after telling */
        unmake(d);
        return st;
    }
    err_t e = {0};
    if (!d->made && runs_register(d->folder, dir, &e))
        cli_error(sub, "--detach: not listed in the runs folder: %s", e.msg);
    char real[PATH_MAX];
    printf("%s\n", realpath(dir, real) ? real : dir);
    fprintf(stderr,
            "shockopt %s: running in the background as pid %ld (shockopt runs show|stop|wait "
            "%s; its output in %s/%s)\n",
            sub, (long)pid, dir, dir, run_file_name(RUN_FILE_LOG));
    return EXIT_OK;
}

int cli_run_detached(cli_detach_t *d, const char *sub, const char *dir, int rc)
{
    if (!d->child || d->fd < 0)
        return rc;
    char path[PATH_MAX];
    err_t e = {0};
    int in = -1, out = -1;
    if (!rc && run_dir_path(dir, RUN_FILE_LOG, path, sizeof path, &e) == SO_OK &&
        ((in = open("/dev/null", O_RDONLY)) < 0 ||
         (out = open(path, O_WRONLY | O_APPEND | O_CREAT, 0644)) < 0)) {
        cli_error(sub, "--detach: %s: %s", in < 0 ? "/dev/null" : path, strerror(errno));
        rc = EXIT_RUN;
    } else if (!rc && e.msg[0]) {
        cli_error(sub, "%s", e.msg);
        rc = EXIT_USAGE;
    }
    fflush(stdout);
    fflush(stderr);
    if (!rc && (dup2(in, STDIN_FILENO) < 0 || dup2(out, STDOUT_FILENO) < 0 ||
                dup2(out, STDERR_FILENO) < 0)) {
        cli_error(sub, "--detach: dup2: %s", strerror(errno));
        rc = EXIT_RUN;
    }
    if (in > STDERR_FILENO)
        close(in);
    if (out > STDERR_FILENO)
        close(out);
    unsigned char st = (unsigned char)rc;
    ssize_t n;
    while ((n = write(d->fd, &st, 1)) < 0 && errno == EINTR)
        ;
    close(d->fd);
    d->fd = -1;
    return rc;
}
