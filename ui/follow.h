/* follow — the TUI's window on a run: an optimization starts as a detached
 * `shockopt optimize` process of its own (src/cli_run.c --detach) in a new
 * directory of the runs folder (study/runs.h), so that closing the TUI, a
 * dropped connection or q leaves it going; the TUI follows a run by reading
 * its directory from a thread — progress.cfg, run.lock and, when it changed,
 * pareto.csv (the front so far) — at most FOLLOW_HZ times a second, never
 * sharing memory with it.  Any run directory can be followed (attach): one
 * the TUI started, a CLI run, a finished one.  The status comes out as
 * opt_status_t (jobs.h) for the Optimize and Pareto screens; a byte written
 * to wake_fd tells the UI's poll() to look. */
#ifndef SHOCKOPT_FOLLOW_H
#define SHOCKOPT_FOLLOW_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h"
#include "err.h"
#include "jobs.h"

#define FOLLOW_HZ 10.0 /* reads of the directory a second, at most */

typedef struct follow follow_t;

follow_t *follow_create(int wake_fd);
/* The following ends; the run goes on. */
void follow_free(follow_t *f);

/* A new optimization of c: a new directory in folder named after case_path
 * (NULL: built-in), c saved there under the case file's name, then
 * `shockopt optimize -c DIR/NAME --out DIR --detach --runs-dir folder` of
 * this program, followed.  The directory into dir (n bytes).  Refused while
 * the followed run is running. */
int follow_start(follow_t *f, const char *folder, const case_t *c, const char *case_path, char *dir,
                 size_t n, err_t *e);
/* Follow the run in dir (the followed one before is left to itself); c: the
 * case whose design space reads its pareto.csv (copied), own: c is the run's
 * own case (read from its directory), which follow_case gives. */
int follow_attach(follow_t *f, const char *dir, const case_t *c, bool own, err_t *e);
/* A stopped or stale optimization in dir continued in the background
 * (`shockopt optimize --resume DIR --detach --runs-dir folder`), followed. */
int follow_resume(follow_t *f, const char *folder, const char *dir, const case_t *c, bool own,
                  err_t *e);
/* The followed run's own case (the one follow_start saved in its directory,
 * or the one given own to follow_attach or follow_resume): its settings and
 * records are the run's, which the TUI's case may not share (another case's
 * run, or edits since).  NULL when not known or no run is followed; valid
 * until the next start, attach or resume. */
const case_t *follow_case(const follow_t *f);
/* SIGINT to the followed run's process (it checkpoints, writes its files,
 * ends; while it starts, once it has: then it stops after its set-up): SO_OK,
 * or SO_ERR_INPUT when it does not run here.  The status says "starting"
 * until the run's process has set up, then "running". */
int follow_stop(follow_t *f, err_t *e);
/* SIGINT to the run in dir. */
int follow_stop_dir(const char *dir, err_t *e);

/* The status copied out when its version differs from *seen: 1 if copied. */
int follow_status(follow_t *f, long *seen, opt_status_t *out);
/* The followed directory ("" none), into buf. */
void follow_dir(follow_t *f, char *buf, size_t n);

#endif
