/* cli_run — what optimize and enumerate share: the case and output
 * directory set-up, signal handling (Ctrl-C / SIGTERM stop cleanly), the
 * progress line and the result writers. */
#ifndef SHOCKOPT_CLI_RUN_H
#define SHOCKOPT_CLI_RUN_H

#include <stdatomic.h>
#include <stdio.h>

#include "case.h"
#include "cli.h"
#include "damper_problem.h"
#include "checkpoint.h"
#include "nsga2.h"
#include "vibration.h"

typedef struct {
    FILE *log;
    int tty;
} progress_ctx_t;

/* Shared set-up of optimize and enumerate: case, output directory, rig target. */
typedef struct {
    case_t *c;
    vibration_t *vib;
    damper_problem_t dp;
    opt_problem_t prob;
    FILE *log;
} run_setup_t;

/* SIGINT and SIGTERM set *flag (NULL: default handling again). */
void cli_run_catch_signals(atomic_int *flag);
/* rc, or 128 + the signal (130 SIGINT, 143 SIGTERM) when one stopped the run
 * and everything was written (rc EXIT_OK). */
int cli_run_exit_status(int rc);
/* One progress line: overwritten in place on a terminal, one per line in a
 * pipe, and always appended to the run log. */
void cli_run_say(progress_ctx_t *pc, const char *line);
/* nsga2 progress callback (arg: progress_ctx_t). */
void cli_run_progress(const opt_progress_t *p, void *arg);
/* How a run uses its output directory: a new one (created, or existing and
 * empty), the run it resumes (must exist), or a new run replacing an earlier
 * run's files (--force). */
enum { CLI_RUN_NEW = 0, CLI_RUN_RESUME = 1, CLI_RUN_FORCE = 2 };
/* Case, output directory (as mode says; refused before any computing when it
 * cannot be written), run.log (appended on resume) and PSD target. */
int cli_run_setup(const char *sub, const char *case_path, const cli_sets_t *sets, const char *dir,
                  int no_psd, int mode, run_setup_t *s);
void cli_run_free(run_setup_t *s);
/* pareto.csv, evaluations.csv and result.cfg, each atomically. */
int cli_run_write_results(const char *dir, dp_results_t *r, const char *note);
/* dp_write_atomic writer of the solver's checkpoint and its run record
 * (arg: cli_checkpoint_t). */
typedef struct {
    const nsga2_t *s;
    const nsga2_run_t *run;
} cli_checkpoint_t;
int cli_run_write_checkpoint(FILE *fp, const void *arg);
/* The multi-fidelity front (study/refine.h) when the case asks for it
 * (excitation.long_record_s): res then reports the long-record front and
 * *refined (free with dp_refined_free) both fidelities.  Prints progress;
 * on failure the short-record front in res is left as it was. */
int cli_run_refine(run_setup_t *rs, const opt_memo_t *memo, int threads, atomic_int *cancel,
                   progress_ctx_t *pc, dp_results_t *res, struct dp_refined **refined);
/* A non-negative count option; prints the error; returns an exit status. */
int cli_parse_count(const char *opt, const char *arg, long *out);

#endif
