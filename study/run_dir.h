/* run_dir — the layout of a run directory, in one place: the files a run
 * (study/run.h) writes there and their names, how a directory is taken for a
 * run (new, resumed, replaced), and the writers of its result files, each
 * replaced atomically (base/atomic_file):
 *   pareto.csv       the feasible front, ranked (eq. 10 + preferences)
 *   evaluations.csv  every unique design evaluated
 *   result.cfg       the case with the top-ranked design as reference_design
 *   checkpoint.cfg   optimize: the last complete generation and the run record
 *   run.log          settings, seed, version, progress, timings
 *   run.lock         while the run goes: its process (run_lock.h) */
#ifndef SHOCKOPT_RUN_DIR_H
#define SHOCKOPT_RUN_DIR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "damper_problem.h"
#include "err.h"
#include "run_lock.h"

typedef enum {
    RUN_FILE_PARETO = 0,
    RUN_FILE_EVALUATIONS,
    RUN_FILE_RESULT,
    RUN_FILE_CHECKPOINT,
    RUN_FILE_LOG,
    RUN_FILE_PROGRESS,
    RUN_NFILES
} run_file_t;

/* "pareto.csv", ..., "run.log". */
const char *run_file_name(run_file_t f);
/* DIR/NAME of f into buf (len bytes): SO_OK, or SO_ERR_INPUT when it does not fit. */
int run_dir_path(const char *dir, run_file_t f, char *buf, size_t len, err_t *e);

/* How a run takes its directory: a new one (created, or existing and empty),
 * the run it resumes (must exist; never created), or a new run replacing an
 * earlier run's files (removed once the new run's set-up has succeeded). */
typedef enum { RUN_DIR_NEW = 0, RUN_DIR_RESUME = 1, RUN_DIR_FORCE = 2 } run_dir_mode_t;

/* Before any computing: dir as mode says, proved writable, and (new) not an
 * earlier run's (a run into it would leave the old result.cfg when nothing
 * is feasible); forced, an earlier run's files removed at once.  SO_OK, or
 * SO_ERR_INPUT with the reason. */
int run_dir_prepare(const char *dir, run_dir_mode_t mode, err_t *e);
/* The same for a run: dir's lock (run_lock_take, *lock; command: what runs)
 * taken after the directory is made and before its files are looked at, so
 * that neither a start nor --force touches the files of a run that goes on;
 * a file of dir that is the run's case (case_path, may be NULL) does not make
 * it an earlier run's.  A stale lock replaced: *stale, *stale_state.  Nothing
 * is removed: *replaces says that dir holds an earlier run's files, which a
 * forced run removes with run_dir_clear once it can start. */
int run_dir_take(const char *dir, run_dir_mode_t mode, const char *case_path, const char *command,
                 run_lock_t **lock, run_lock_info_t *stale, run_lock_state_t *stale_state,
                 bool *replaces, err_t *e);
/* An earlier run's files of dir removed (those RUN_NFILES names; a
 * result.cfg that is the run's case too: it is read by then, and an old one
 * must never pass for the new run's).  SO_OK, or SO_ERR_INPUT naming the
 * file that could not be removed. */
int run_dir_clear(const char *dir, err_t *e);
/* DIR/run.log, appended on resume, else new (SO_ERR_INPUT when it cannot be);
 * opened for appending and line-buffered: `tail -f` follows it, and what the
 * run's process writes to standard error there (a detached run) lands after
 * it, never over it. */
int run_dir_open_log(const char *dir, run_dir_mode_t mode, FILE **log, err_t *e);

/* pareto.csv and evaluations.csv (when r has its evaluations), then
 * result.cfg (when the front is not empty; note: the optimum's note). */
int run_dir_write_results(const char *dir, const dp_results_t *r, const char *note, err_t *e);

/* A finished front kept without asking: pareto.csv and result.cfg in a new
 * directory PREFIX-YYYYmmdd-HHMMSS (local time; -2 ... -99 appended when it
 * exists) in the current directory, its name into dir (len bytes). */
int run_dir_save_front(const char *prefix, const dp_results_t *r, const char *note, char *dir,
                       size_t len, err_t *e);

#endif
