/* cli_run — the front end optimize and enumerate share around the run object
 * (study/run.h): signals (Ctrl-C / SIGTERM stop cleanly, the exit status
 * says which), the progress line and the run's story on stderr, MPI's start
 * and the serving ranks. */
#ifndef SHOCKOPT_CLI_RUN_H
#define SHOCKOPT_CLI_RUN_H

#include <stdatomic.h>
#include <stdbool.h>

#include "cli.h"
#include "mpi_pool.h"
#include "run.h"
#include "runs.h"

/* SIGINT and SIGTERM set *flag (NULL: default handling again). */
void cli_run_catch_signals(atomic_int *flag);
/* rc, or 128 + the signal (130 SIGINT, 143 SIGTERM) when one stopped the run
 * and everything was written (rc EXIT_OK). */
int cli_run_exit_status(int rc);

/* How a run is shown on stderr: on a terminal one line rewritten in place,
 * cut to the terminal's width by whole fields; in a pipe every field, one
 * line per line of run.log. */
typedef struct {
    const char *sub; /* the subcommand, for messages */
    bool tty;
    bool detached; /* a detached run: progress and story are run.log's alone */
} cli_front_t;
/* The front end of command sub: f, and the run's events shown through it. */
void cli_run_front(const char *sub, cli_front_t *f, run_events_t *ev);
/* A newline on a terminal: the progress line stays, what follows goes below. */
void cli_run_end_line(const cli_front_t *f);

/* MPI (opt/mpi_pool.h): *mpi NULL unless started by mpirun / srun; on rank 0
 * of several SHOCKOPT_MPI_TIMEOUT_S sets how long a silent rank is waited
 * for.  Prints the error and returns an exit status. */
int cli_run_mpi_start(const char *sub, opt_mpi_t **mpi);
/* The end of MPI for every rank, returning status (opt_mpi_end): on rank 0
 * after a rank was dropped it says so and MPI_Abort ends the job with status
 * (it does not return then). */
int cli_run_mpi_end(const char *sub, opt_mpi_t *mpi, int status);
/* The case of o (o->case_path with o->sets) loaded into a new *c (free it),
 * then the run: prints the error and returns an exit status. */
int cli_run_create(const char *sub, const run_options_t *o, case_t **c, run_t **r);
/* After run_start: a rig limit (constraints.mount_travel_mm,
 * constraints.max_psd_error) under --no-psd or optimizer.no_psd cannot be
 * judged, every design passes it: a warning naming it on stderr and in
 * run.log (run_note_warning); nothing without one. */
void cli_run_warn_unjudged(const run_options_t *o, const case_t *c, run_t *r);
/* A rank other than 0: the same case and run set-up, then evaluate what rank
 * 0 hands out until it says stop (a rank that could not set up says why and
 * is left out).  Writes no file.  Returns the exit status. */
int cli_run_serve(const char *sub, const run_options_t *o, opt_mpi_t *mpi);
/* Steps until the run says stop (the progress line then ended); prints the
 * error and returns an exit status. */
int cli_run_steps(const cli_front_t *f, run_t *r);
/* The long-record front (run_refine) where it is due; prints the error and
 * returns an exit status.  A cancelled refine keeps the short-record front
 * (EXIT_OK: the signal's status follows). */
int cli_run_refine(const cli_front_t *f, run_t *r);

/* Where the run's results are, for the last line: "results in DIR/", or
 * after a failed write (failed != 0) which of its result files (pareto.csv,
 * evaluations.csv, result.cfg, checkpoint.cfg) DIR/ holds as last written,
 * or "no results written in DIR/ ...". */
void cli_run_where(const char *dir, int failed, char *buf, size_t len);
/* --detach (optimize, enumerate): the run goes on in a process of its own,
 * in a session of its own (setsid: no terminal, so no SIGHUP when it hangs
 * up; SIGHUP ignored besides), with standard input from /dev/null and
 * standard output and error appended to DIR/run.log, as nohup and batch
 * schedulers do; it writes the files a run in the foreground writes.  The
 * command returns once that process said whether its run started (its
 * set-up's errors reach the terminal as in the foreground). */
typedef struct {
    bool on;                    /* --detach */
    char folder[RUNS_PATH_MAX]; /* the runs folder (study/runs.h) */
    char dir[RUNS_PATH_MAX];    /* a new run directory made there (no --out) */
    bool made;
    bool child; /* this is the run's process */
    int fd;     /* its end of the start-up pipe (-1: the parent was told) */
} cli_detach_t;
/* Before the run: the runs folder (runs_dir: --runs-dir, may be NULL) and,
 * when fresh (no --out, no --resume), a new directory there named after
 * case_path: *out then points to it.  MPI refuses --detach (the scheduler
 * runs it in the background).  Prints the error; returns an exit status. */
int cli_detach_prepare(const char *sub, const char *runs_dir, const char *case_path, bool fresh,
                       const opt_mpi_t *mpi, cli_detach_t *d, const char **out);
/* Fork.  The parent returns when the run's process told it: the exit
 * status (EXIT_OK: DIR's absolute path printed on stdout, the pid and what
 * to do next on stderr; a DIR outside the runs folder is listed there by a
 * link).  The run's process returns EXIT_OK with d->child. */
int cli_run_detach(const char *sub, const char *dir, cli_detach_t *d);
/* The run's process after its set-up (rc: its exit status): on EXIT_OK the
 * streams go to DIR/run.log; then the parent is told rc.  Returns rc. */
int cli_run_detached(cli_detach_t *d, const char *sub, const char *dir, int rc);

/* A non-negative count option; prints the error; returns an exit status. */
int cli_parse_count(const char *sub, const char *opt, const char *arg, long *out);

#endif
