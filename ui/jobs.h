/* jobs — the TUI's background work: eps_PSD of the design being edited, the
 * robust yield and the sensitivity, in their own threads, never touching
 * ncurses (an optimization is a process of its own: follow.h).  Each job
 * gets a private copy of the case and design; results come back under a
 * mutex, and a byte written to wake_fd tells the UI's poll() to look. */
#ifndef SHOCKOPT_JOBS_H
#define SHOCKOPT_JOBS_H

#include <pthread.h>
#include <stdbool.h>

#include "case.h"
#include "err.h"
#include "damper_problem.h"
#include "nsga2.h"
#include "robust.h"
#include "vibration.h"

typedef struct jobs jobs_t;

/* Start a UI thread with every signal blocked in it (the UI thread takes
 * them); returns pthread_create's code.  The only thread start in ui/. */
int jobs_thread_start(pthread_t *t, void *(*fn)(void *), void *arg);

/* The jobs and their eps_PSD worker thread: SO_OK, or SO_ERR_RUN with the
 * reason (out of memory; the thread's start refused, with pthread's). */
int jobs_create(int wake_fd, jobs_t **out, err_t *e);
void jobs_free(jobs_t *j);

/* ---- eps_PSD of one design: a newer request supersedes an older one ---- */
void jobs_psd_request(jobs_t *j, const case_t *c, const design_t *d, long seq);

typedef struct {
    long seq; /* the request this answers (0: a further spectrum's) */
    bool ok;
    double eps, eps_se; /* eq. 13 and its standard error from the record (NAN: none) */
    double mount_peak;  /* the top mount's peak travel on the rig, m (the travel limit's) */
    psd_levels_t levels, target;
    sim_stats_t stats;
    char error[512];
} psd_result_t;

/* Latest finished result; returns 1 when it is newer than *seen (updated). */
int jobs_psd_result(jobs_t *j, long *seen, psd_result_t *out);
bool jobs_psd_busy(jobs_t *j);

/* ---- further spectra: the plots' reference and pinned designs ----
 * Kept per design (its levels) and case, computed by the same worker after
 * the design's own request; a changed case drops them all. */
#define JOBS_PSD_EXTRA 5 /* the reference and PLOTS_MAX_OVERLAY pins */

/* The spectrum of d (levels level) under c: 1 with *out filled (out->ok or
 * its error) when it is computed; 0 when it is queued (now, unless it was)
 * or being computed.  When every slot is busy the oldest is reused. */
int jobs_psd_extra(jobs_t *j, const case_t *c, const design_t *d, const int level[CASE_NVARS],
                   psd_result_t *out);
/* Bumps whenever a further spectrum is done (the UI replots). */
long jobs_psd_extra_version(jobs_t *j);

/* ---- robust yield of one design (study/robust.h), one run at a time ---- */
#define JOBS_ROBUST_SAMPLES 1000

typedef struct {
    long seq; /* the request this answers */
    bool ok;
    robust_result_t r;
    char error[512];
} robust_job_t;

/* Start robust_run (JOBS_ROBUST_SAMPLES samples, seed 1) on a copy of (c, d)
 * in a thread; returns 0, -1 (nothing started) while one is still running,
 * or pthread_create's error number when its thread could not start. */
int jobs_robust_request(jobs_t *j, const case_t *c, const design_t *d, long seq);
/* The finished result; returns 1 when it is newer than *seen (updated). */
int jobs_robust_result(jobs_t *j, long *seen, robust_job_t *out);
bool jobs_robust_busy(jobs_t *j);

/* ---- sensitivity of one design (study/robust.h), one run at a time ---- */
#define JOBS_SENS_SAMPLES 512 /* Sobol base samples: cost 512 (k + 2) quasi-static runs */
#define JOBS_SENS_BOOTS   100
#define JOBS_SENS_MAX_K   32
#define JOBS_SENS_MAX_Y   (2 + DIR_COUNT * CASE_MAX_BAND_ROWS)

typedef struct {
    long seq; /* the request this answers */
    bool ok;
    int k, ny; /* parameters, outputs (eps_DF, critical stress, band forces) */
    /* [j * ny + o]: first-order and total Sobol indices with their 95 %
     * bootstrap intervals, and the elasticity d ln y / d ln p at nominal */
    double s1[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y], s1_lo[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y],
        s1_hi[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y], st[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y],
        st_lo[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y], st_hi[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y],
        el[JOBS_SENS_MAX_K * JOBS_SENS_MAX_Y];
    char error[512];
} sens_job_t;

/* Start robust_sobol (JOBS_SENS_SAMPLES, JOBS_SENS_BOOTS, seed 1) and
 * robust_elasticities on a copy of (c, d) in a thread; 0, -1 while one runs,
 * or pthread_create's error number. */
int jobs_sens_request(jobs_t *j, const case_t *c, const design_t *d, long seq);
/* The finished result; returns 1 when it is newer than *seen (updated). */
int jobs_sens_result(jobs_t *j, long *seen, sens_job_t *out);
bool jobs_sens_busy(jobs_t *j);

/* ---- eps_PSD of one design at the case's long record (r on Design):
 * excitation.long_record_s, the record a refined front's eps_PSD is from
 * (study/refine.h), one run at a time ---- */
typedef struct {
    long seq; /* the request this answers */
    bool ok;
    double record_s;    /* the long record */
    double eps, eps_se; /* eq. 13 at that record and its standard error (NAN: none) */
    char error[512];
} long_job_t;

/* Start vibration_evaluate at excitation.long_record_s on a copy of (c, d)
 * in a thread; 0, -1 while one runs, or pthread_create's error number.  It
 * cannot be cancelled: jobs_free waits for it (seconds at the paper's 32 s). */
int jobs_long_request(jobs_t *j, const case_t *c, const design_t *d, long seq);
/* The finished result; returns 1 when it is newer than *seen (updated). */
int jobs_long_result(jobs_t *j, long *seen, long_job_t *out);
bool jobs_long_busy(jobs_t *j);

/* ---- an optimization's status, as the screens read it (follow.h) ---- */
typedef struct {
    int population, generations;
    long long seed; /* -1: none (an enumeration) */
} opt_settings_t;

#define JOBS_MAX_FRONT 2048

typedef struct {
    bool running;
    bool saw_running;        /* it ran while followed (its end is news: the front is saved) */
    bool failed;             /* it ended failed, stale or unreadable: nothing to save */
    opt_settings_t settings; /* the run's: its files' '#' lines */
    opt_progress_t progress;
    int m, n;                              /* objectives, front size */
    double x[JOBS_MAX_FRONT * CASE_NVARS]; /* 0-based levels */
    double f[JOBS_MAX_FRONT * 3];
    double g[JOBS_MAX_FRONT * DP_NCON];
    /* the multi-fidelity front (study/refine.h) after the last generation,
     * when the case has excitation.long_record_s: the candidates re-run at
     * the long record; then the front above is the long-record one */
    bool refining;
    bool has_hv; /* its hv is a measure (run_progress_has_hv: not an enumeration's) */
    int refine_done, refine_total;
    long refine_screened;
    double psd_record_s;   /* the record of the front's eps_PSD: 0 = not run */
    bool refined;          /* the front is the long-record one */
    char refine_note[160]; /* how the refine went ("" when it did not run) */
    char status[1024];     /* how it ended, or an error (a run's message whole) */
    bool start_failed;     /* its process refused to start: status says why, the rest is
                            * the run shown before it (follow.c) */
    long version;          /* bumps with every update */
} opt_status_t;

#endif
