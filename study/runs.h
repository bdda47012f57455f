/* runs — runs seen from outside the process that runs them: where they live
 * (the runs folder), the progress file a run keeps in its directory, and
 * what a reader (shockopt runs, the TUI's Runs screen and its following of
 * a run) makes of a directory: its state, case, start, host, generation of
 * total, best values and ETA.
 *
 * The runs folder: --runs-dir, else $SHOCKOPT_RUNS_DIR, else
 * $XDG_STATE_HOME/shockopt/runs, else ~/.local/state/shockopt/runs (the XDG
 * base directory specification's place for state that outlives a session).
 * One directory a run, named CASE-YYYYmmdd-HHMMSS after its case file
 * (without .cfg; "built-in" for the built-in case) and its local start time;
 * a run detached into a directory elsewhere (--out DIR) is listed there by a
 * symbolic link.
 *
 * DIR/progress.cfg (run_dir.h's RUN_FILE_PROGRESS; libconfig text) is replaced atomically
 * (base/atomic_file) by the run as it goes: at its start, after generations (at most
 * RUNS_PROGRESS_HZ times a second), at every change of state and at its
 * end.  It holds no result: the front so far is DIR/pareto.csv. */
#ifndef SHOCKOPT_RUNS_H
#define SHOCKOPT_RUNS_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "err.h"
#include "run_lock.h"
#include "run_progress.h"

#define RUNS_PROGRESS_HZ 4.0
#define RUNS_PATH_MAX    1024

/* What a run's process says of itself (progress.cfg). */
typedef struct {
    run_progress_t p;
    char case_path[PATH_MAX]; /* absolute (run_case_absolute; older runs: as given); "" built-in */
    char host[256];
    long pid;
    long long started, updated; /* wall clock, s since the epoch (started: the first start) */
    bool refined;               /* the front is the long-record one */
    double psd_record_s;        /* the record of the front's eps_PSD (0: no eps_PSD) */
    long refine_screened;       /* feasible designs the refine screened */
    int refine_n;               /* ... of which it re-evaluated at the long record */
    int population;             /* optimize: the run's settings (enumerate: 0, -1) */
    long long seed;
    int checkpoint_generation; /* optimize: the generation of the files on disk, -1 none yet */
    char note[320];            /* the run's last lasting line ("refine: ...", "weighted-sum ...") */
} runs_progress_t;

/* progress.cfg's content for s. */
int runs_progress_write(FILE *f, const runs_progress_t *s);
/* DIR/progress.cfg into *s: SO_OK, or SO_ERR_INPUT (missing: e says "no
 * progress.cfg") naming the file and key. */
int runs_progress_read(const char *dir, runs_progress_t *s, err_t *e);

/* A run as a reader sees it. */
typedef enum {
    RUNS_RUNNING = 0, /* its process holds the lock (on this host or, unknown to it, another) */
    RUNS_FINISHED,    /* ended by its own rules, its files written */
    RUNS_STOPPED,     /* cancelled (SIGINT, SIGTERM, x): resumable when it has a checkpoint */
    RUNS_FAILED,
    RUNS_STALE,  /* its process is gone without ending it (kill -9, a crash, a reboot) */
    RUNS_UNKNOWN /* a directory without progress.cfg (a run of an older shockopt) */
} runs_state_t;

/* "running", "finished", "stopped", "failed", "stale", "unknown". */
const char *runs_state_name(runs_state_t s);

typedef struct {
    char dir[RUNS_PATH_MAX]; /* as found (folder/NAME) or as given */
    char name[256];          /* its last path component */
    runs_state_t state;
    bool have_progress;   /* else only the lock and the files say anything */
    runs_progress_t s;    /* progress.cfg */
    run_lock_info_t lock; /* run.lock, when there is one */
    run_lock_state_t lock_state;
    bool have_checkpoint; /* a stopped or stale optimization can be resumed */
} runs_status_t;

/* The status of the run in dir.  SO_ERR_INPUT when dir is no directory. */
int runs_read(const char *dir, runs_status_t *st, err_t *e);

/* The runs folder into buf (override, or the environment's; see above),
 * created with its parents (0700) when create.  SO_ERR_INPUT naming it. */
int runs_folder(const char *override, bool create, char *buf, size_t n, err_t *e);
/* A new, empty run directory in folder for case_path (NULL: built-in, "-":
 * standard input), named CASE-YYYYmmdd-HHMMSS (-2 ... when taken). */
int runs_new_dir(const char *folder, const char *case_path, char *buf, size_t n, err_t *e);
/* dir listed in folder: a symbolic link NAME -> dir's absolute path, unless
 * dir is in folder or a link there names it already. */
int runs_register(const char *folder, const char *dir, err_t *e);
/* name as a run: a directory as given, else folder/name. */
int runs_resolve(const char *folder, const char *name, char *buf, size_t n, err_t *e);

/* Every run in folder (directories and links to them holding a
 * progress.cfg, run.lock or run.log), newest start first: *out (free it),
 * *n.  A folder that does not exist has none. */
int runs_list(const char *folder, runs_status_t **out, int *n, err_t *e);
/* How many of folder's runs are running (0 on any error). */
int runs_count_running(const char *folder);

/* A finished, stopped, failed or stale run's files removed, then its
 * directory (when nothing else is left in it) and the folder's link to it;
 * a running one is refused.  *kept: files not the run's that stayed. */
int runs_delete(const char *folder, const char *dir, int *kept, err_t *e);

#endif
