/* run_lock — one writer per run directory: DIR/run.lock names the process
 * that writes there (pid, host, boot, start time, the command), and that
 * process holds an exclusive flock(2) on it for as long as it runs, so the
 * kernel frees it whatever way the process ends.  A second start or resume
 * into the directory is refused while the holder runs; a lock file whose
 * holder is gone (killed: no one holds the flock, its pid is gone or was
 * reused, or the host booted since) is stale: reported, and replaced by the
 * next run that takes the directory.  A clean end removes the file.
 *
 * Readers (shockopt runs, the TUI) tell a live holder from a stale file
 * without touching the flock: same host, same boot, and /proc/PID/stat's
 * start time the lock recorded (a reused pid has another). */
#ifndef SHOCKOPT_RUN_LOCK_H
#define SHOCKOPT_RUN_LOCK_H

#include <stddef.h>

#include "err.h"

#define RUN_LOCK_FILE "run.lock"

typedef struct {
    long pid;
    char host[256];
    char boot[64];     /* /proc/sys/kernel/random/boot_id ("" unknown) */
    long long started; /* wall clock, s since the epoch */
    unsigned long long
        proc_start;   /* /proc/PID/stat starttime, clock ticks since boot (0 unknown) */
    char command[32]; /* "optimize", "enumerate" */
} run_lock_info_t;

typedef enum {
    RUN_LOCK_FREE = 0,   /* no lock file */
    RUN_LOCK_HELD,       /* its process runs (this host, this boot) */
    RUN_LOCK_STALE_GONE, /* this host and boot: the process is gone */
    RUN_LOCK_STALE_BOOT, /* taken before this host's last boot */
    RUN_LOCK_ELSEWHERE,  /* taken on another host: whether it runs cannot be told here */
} run_lock_state_t;

typedef struct run_lock run_lock_t;

/* The lock of dir for this process (command: what it runs).  A live holder,
 * or a lock of another host: SO_ERR_INPUT naming the holder and what to do.
 * A stale lock is replaced: *stale (may be NULL) gets its holder and
 * *stale_state its state (RUN_LOCK_FREE when there was none). */
int run_lock_take(const char *dir, const char *command, run_lock_t **out, run_lock_info_t *stale,
                  run_lock_state_t *stale_state, err_t *e);
/* The file removed and the flock dropped (NULL: nothing). */
void run_lock_release(run_lock_t *l);

/* The lock of dir as a reader sees it (the flock untouched): *state, and
 * *info when there is a file.  SO_OK, or SO_ERR_INPUT when it cannot be read. */
int run_lock_probe(const char *dir, run_lock_info_t *info, run_lock_state_t *state, err_t *e);

/* Signal sig to the run that holds dir's lock (runs stop, the TUI's stop):
 * only when its process holds the flock now, not on the file's word alone
 * (a stale or hand-made run.lock may name another process); *info its
 * holder.  SO_OK; SO_ERR_INPUT (not running: no lock, stale, another host)
 * or SO_ERR_RUN (kill failed) with the reason. */
int run_lock_signal(const char *dir, int sig, run_lock_info_t *info, err_t *e);

/* "pid 123 on host h, started 2026-12-18 19:38:55" and why it is stale
 * ("the process is gone", "before this host's last boot"). */
void run_lock_describe(const run_lock_info_t *i, run_lock_state_t s, char *buf, size_t n);

#endif
