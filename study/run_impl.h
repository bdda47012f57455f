/* run_impl — the run object's state, shared by run.c (its life: set-up,
 * steps, refine, end) and run_record.c (what determines it: the run record
 * in its checkpoint, and a resume's check of it).  Not a public header. */
#ifndef SHOCKOPT_RUN_IMPL_H
#define SHOCKOPT_RUN_IMPL_H

#include <limits.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>

#include "run.h"

struct run {
    run_options_t o; /* o.cancel: the flag in use (the caller's or own_cancel) */
    atomic_int own_cancel;
    case_t *c; /* the run's copy */
    vibration_t *vib;
    damper_problem_t dp;
    opt_problem_t prob;
    opt_problem_t long_prob;          /* a serving rank: refine's long-record runs */
    struct dp_long_serve *long_serve; /* a serving rank's long record (NULL: none) */
    /* a serving rank: a race's rungs between, by problem id (dp_race_rung_mpi_id) */
    opt_problem_t rung_prob[OPT_MPI_MAX_PROBLEMS];
    struct dp_long_serve *rung_serve[OPT_MPI_MAX_PROBLEMS];
    nsga2_options_t so; /* the solver's (threads: the run's, enumerate too) */
    bool serving;       /* a rank other than 0: problem and pool only */
    opt_pool_t *pool;   /* MPI rank 0, enumerate, a serving rank; else the solver's own */
    nsga2_t *s;
    opt_memo_t *warm; /* optimize: what seeding evaluated */
    opt_memo_t *memo; /* enumerate: every design */
    double initial[DP_MAX_INITIAL * CASE_NVARS];
    nsga2_run_t *record; /* optimize with a directory: what determines the run */
    FILE *log;           /* DIR/run.log, or NULL; during the set-up a memory stream */
    char *held;          /* that stream's buffer (run.log's lines until the set-up ends) */
    size_t held_len;
    bool replaces; /* --force over an earlier run's files: removed once the set-up succeeds */
    run_lock_t *dir_lock; /* DIR/run.lock, held from the set-up to run_free */
    /* progress: refine reports from the pool's threads under lock */
    pthread_mutex_t lock;
    run_progress_t p;
    double t0, tbase;               /* start of run_start; the rate's base time (monotonic s) */
    double elapsed_at;              /* monotonic s p.elapsed was last set (a refine adds on) */
    double files_spent, files_cost; /* s spent on per-generation files, the last write's */
    long files_writes;              /* generations whose files were written */
    int files_generation;           /* the generation of the files on disk, -1 none */
    long base;                      /* evaluations before the rate's base (a resumed run's) */
    bool rate_started;
    double next_pct; /* enumerate: the next percentage run.log gets */
    /* the front and its files: res.c NULL until the ranking is set up */
    dp_results_t res;
    char comment[4096], note[128];
    double *fx, *ff, *fg; /* enumerate's front */
    dp_refined_t *refined;
    bool refine_failed;
    /* --resume of a run whose progress.cfg says finished (take_dir), refused
     * by make_record; its stop and generation for the message */
    bool resumes_finished;
    nsga2_stop_t finished_stop;
    int finished_generation;
    bool step_failed; /* a step's error (its files, a worker): the run failed */
    int log_errno;    /* the first write error of run.log (0: none) */
    long done;        /* enumerate: designs evaluated */
    /* DIR/progress.cfg (runs.h) */
    long long started;    /* wall clock of the run's first start (a resume keeps it) */
    double progress_at;   /* monotonic s of the last write (< 0: none yet) */
    bool progress_failed; /* its write error said once */
    char said[320];       /* the last line said to keep */
    /* progress.cfg's case: o.case_path made absolute at the start (realpath),
     * so that a TUI or runs command in another directory finds it (a run
     * started from elsewhere with -c cases/x.cfg had been loaded relative to
     * the TUI's directory); "-" and "" as given */
    char case_abs[PATH_MAX];
    /* the refine's pass (run_on_refine): monotonic s its clock started, its
     * total and its done then */
    double refine_t0;
    int refine_pass_total, refine_pass_done0;
};

/* dir's checkpoint's run record into rec: SO_OK, or SO_ERR_INPUT (no
 * directory, no checkpoint, a bad record) naming it. */
int run_record_read(const char *dir, nsga2_run_t *rec, err_t *e);
/* The run record of r (its options, the case's digest) into r->record. */
int run_record_make(run_t *r, err_t *e);
/* The case file given (NULL: built-in, "-": standard input) as an absolute
 * path into out: "" for the built-in case, "-" and a path realpath cannot
 * resolve (or one longer than n) as given. */
void run_case_absolute(const char *given, char *out, size_t n);
/* rec (the checkpoint's) against r's: every item that determines the run
 * agrees, or SO_ERR_INPUT naming the one that differs. */
int run_record_check(const run_t *r, const nsga2_run_t *rec, err_t *e);

/* run.c: the results' ranking and files set up (a run with a directory). */
int run_results_init(run_t *r, err_t *e);
/* run_enum.c: enumerate's step, every design and their front; the
 * separable race's; the long-record front (the refine's or the race's) as
 * the run's results. */
int run_step_enumerate(run_t *r, err_t *e);
int run_step_race(run_t *r, err_t *e);
int run_use_refined(run_t *r, err_t *e);

/* run_report.c: what the run tells run.log and the front end's events. */
double run_now(void); /* monotonic s */
void run_log(run_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A line of the run's story: run.log and events.say. */
void run_say(run_t *r, bool keep, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void run_warn(run_t *r, const char *msg);
/* The progress callbacks of nsga2, opt_enumerate and dp_refine_progress
 * (arg: the run). */
void run_on_generation(const opt_progress_t *p, void *arg);
void run_on_batch(long done, double total, void *arg);
void run_on_refine(void *arg, int done, int total);
/* The rig's cost into run.log: the separable enumeration's rungs (st), a
 * screen of memo's designs and its refine d. */
struct dp_race_stats;
void run_log_race(run_t *r, const struct dp_race_stats *st);
void run_log_cost(run_t *r, const opt_memo_t *memo, const dp_refined_t *d,
                  const struct dp_race_stats *race);
/* The ranks' load balance into run.log at the end (nothing without MPI). */
void run_log_ranks(run_t *r);
/* DIR/progress.cfg from the progress now: when force, else at most
 * RUNS_PROGRESS_HZ times a second.  A write error is said once (run.log and
 * events.warn) and the run goes on: the file is for its readers.  Returns
 * SO_OK (written or not due) or the write's error in e (may be NULL): the
 * last write, of the run's end state, is the caller's to report. */
int run_write_progress(run_t *r, bool force, err_t *e);

#endif
