/* run — one optimization (NSGA-II) or enumeration of a case, as one object:
 * its problem (the case copied), solver, pool and MPI ranks, the
 * multi-fidelity refine at its end, its directory of files and its progress.
 * `shockopt optimize` / `enumerate` (every MPI rank) and the TUI's jobs use
 * it and keep only their front ends (the terminal line and signals; the
 * thread and its wake-up).
 *
 * A run with a directory (run_dir.h: the names and the layout) writes run.log
 * from the start and, after every generation, checkpoint.cfg (the last
 * complete generation and the run record: what determines the run, so that a
 * resume takes its options from there and refuses another run's), then
 * pareto.csv, evaluations.csv and result.cfg, each atomically: a kill loses
 * at most one generation.  Without a directory it writes nothing (the TUI
 * keeps the front in memory and saves it, run_dir_save_front).
 *
 * The order of the calls:
 *   run_create  the directory, run.log, the problem; checks a resume
 *   run_start   the first population (seeding) or the checkpoint's state
 *   run_step    until *more is false: a generation (enumerate: every design)
 *   run_refine  the long-record front, after a run that ended by its rules
 *   run_finish  the last files and run.log's end
 *   run_free
 * Same case, options and seed give the same files, for any threads and ranks,
 * and a stopped run resumed gives the files of one never stopped. */
#ifndef SHOCKOPT_RUN_H
#define SHOCKOPT_RUN_H

#include <stdatomic.h>
#include <stdbool.h>

#include "case.h"
#include "checkpoint.h"
#include "damper_problem.h"
#include "mpi_pool.h"
#include "refine.h"
#include "run_dir.h"
#include "run_progress.h"

typedef struct run run_t;

/* What a front end is told (each may be NULL; arg is theirs). */
typedef struct {
    /* A progress report: after each generation (and when a checkpoint is
     * loaded or a generation cancelled), each enumeration batch and each
     * long-record design of the refine (then from the pool's threads: the
     * callback guards what it shares).  line: the progress line written to
     * run.log now (optimize: every generation; enumerate: every percent), or
     * NULL when this report makes none. */
    void (*progress)(const run_progress_t *p, const char *line, void *arg);
    /* A line of the run's story, also written to run.log (seeding, refine, a
     * rank lost).  keep: it stays (a terminal moves past it); else the next
     * line takes its place. */
    void (*say)(const char *line, bool keep, void *arg);
    /* A warning that is not a failure (a rank left out). */
    void (*warn)(const char *msg, void *arg);
    void *arg;
} run_events_t;

#define RUN_MAX_SETS 64

/* The run's options: run_options_init, then what the caller sets.  Strings
 * are the caller's and must outlive the run. */
typedef struct {
    run_kind_t kind;
    /* where the case came from, as given (NULL: built-in, "-": standard
     * input): for run.log, the files' '#' lines and the run record */
    const char *case_path;
    int nsets;
    const char *sets[RUN_MAX_SETS]; /* the KEY=VALUE overrides applied to the case */
    /* < 0: the case's optimizer group (threads 0: every core) */
    long population, generations, seed, threads;
    bool no_psd; /* eps_DF and eps_S only (so does the case's optimizer.no_psd) */
    /* enumerate: the separable enumeration (dp_race.h: stacks quasi-static,
     * each pair's mounts raced to the long record) instead of every design
     * at the short record and the refine */
    bool race;
    const char *dir; /* the run directory, or NULL: no file */
    run_dir_mode_t mode;
    /* RUN_DIR_RESUME: the checkpoint's run record (run_resume_options), or
     * NULL: read from dir */
    const nsga2_run_t *record;
    /* started by mpirun / srun (not owned): rank 0 runs, the others serve
     * (run_serve); NULL: one process */
    opt_mpi_t *mpi;
    /* set (a signal handler, another thread) to stop; NULL: run_cancel's own */
    atomic_int *cancel;
    run_events_t events;
} run_options_t;

void run_options_init(run_options_t *o, run_kind_t kind);

/* RUN_DIR_RESUME of the run in dir: o->mode, o->dir, o->record (= rec, read
 * from dir's checkpoint), and the options o leaves open from the record
 * (case path, the --set list, population, generations, seed, threads, and
 * no_psd; o's strings then point into rec).  An option given that conflicts
 * with the record, a directory without a checkpoint or a record missing an
 * item: SO_ERR_INPUT naming it.  The directory is never created. */
int run_resume_options(const char *dir, run_options_t *o, nsga2_run_t *rec, err_t *e);

/* A run of c (copied) with o (copied).  Under MPI on a rank other than 0 only
 * the problem and a pool (for run_serve).  Else the directory as o->mode
 * says, run.log, the problem (the PSD target unless no_psd), and for a
 * resume the check that the case and options are the checkpoint's run's.
 * SO_OK, or SO_ERR_INPUT (directory, resume) / SO_ERR_RUN with e set; the
 * checkpoint is never touched before run_start. */
int run_create(const case_t *c, const run_options_t *o, run_t **out, err_t *e);
void run_free(run_t *r);

/* The first population (the case's named designs and, with
 * optimizer.seed_weighted_sum, short weighted-sum runs), or on resume the
 * checkpoint's state; the settings into run.log. */
int run_start(run_t *r, err_t *e);
/* One generation (the first call: the first population), or for enumerate
 * every design of the space; then the checkpoint and the result files.
 * *more: another step is due.  SO_OK, or SO_ERR_RUN (a file) /
 * an enumeration's error with e set.  A failed or cancelled generation is
 * not an error: the progress' stop says it. */
int run_step(run_t *r, bool *more, err_t *e);
/* The multi-fidelity front (study/refine.h) when the case asks for it
 * (excitation.long_record_s) and the run ended by its own rules: the front
 * then is the long-record one, and the result files are written again.  On
 * failure or cancel the short-record front stays (run.log says so): a cancel
 * returns SO_ERR_RUN with run_cancelled true. */
int run_refine(run_t *r, err_t *e);
/* 1 when run_refine has work: the run ended by its own rules, with eps_PSD,
 * and the case has excitation.long_record_s. */
bool run_refine_due(const run_t *r);
/* The end: run.log's last lines (the stop, the hypervolume box, the ranks'
 * load); the state becomes finished, stopped or failed. */
int run_finish(run_t *r, err_t *e);

/* A warning of the front end's about the run (a constraint it cannot judge):
 * to the events' warn and as "warning: MSG" into run.log. */
void run_note_warning(run_t *r, const char *msg);

/* Stop at the next design (async-signal-safe: one atomic store). */
void run_cancel(run_t *r);
bool run_cancelled(const run_t *r);

/* A rank other than 0 (o->mpi): evaluate what rank 0 hands out until it says
 * stop.  r NULL: this rank could not set up (rank 0 leaves it out); cancel:
 * designs not started when it is set come back cancelled.  No file. */
int run_serve(run_t *r, opt_mpi_t *mpi, atomic_int *cancel, err_t *e);

/* The progress as it is now. */
void run_get_progress(const run_t *r, run_progress_t *out);
/* The front so far (x n x 6 0-based levels, f n x m, g n x DP_NCON; valid
 * until the next call on r): the archive, the enumeration's front, or after
 * a refine the long-record front. */
int run_front(const run_t *r, const double **x, const double **f, const double **g);
/* The long-record re-evaluation, or NULL when it did not run. */
const dp_refined_t *run_refined(const run_t *r);
/* Every evaluation of the run (the memo: the designs and their screening
 * values), valid until run_free. */
const opt_memo_t *run_memo(const run_t *r);
/* The run's (copied) case. */
const case_t *run_case(const run_t *r);

#endif
