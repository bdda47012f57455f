/* jobs_impl — the state of jobs.h's workers, shared by jobs.c (the PSD
 * worker and its further spectra, set-up and tear-down) and jobs_oneshot.c
 * (robust yield, sensitivity and the long record: one thread per request);
 * private to ui/. */
#ifndef SHOCKOPT_JOBS_IMPL_H
#define SHOCKOPT_JOBS_IMPL_H

#include <pthread.h>
#include <stdbool.h>

#include "jobs.h"

/* One further spectrum: asked for, being computed, or cached. */
typedef enum { SLOT_FREE, SLOT_QUEUED, SLOT_WORKING, SLOT_DONE } slot_state_t;
typedef struct {
    slot_state_t state;
    int level[CASE_NVARS]; /* the key, with the case */
    design_t d;
    long used; /* extra_clock when last asked for: the oldest is reused */
    psd_result_t res;
} psd_slot_t;

struct jobs {
    int wake_fd;
    pthread_mutex_t lock;
    pthread_cond_t cond;
    bool quit;
    /* PSD worker */
    pthread_t psd_thread;
    bool psd_started;
    bool psd_pending; /* a request waits */
    bool psd_working;
    case_t *psd_case; /* the request */
    design_t psd_design;
    long psd_seq;
    psd_result_t psd_done;
    bool psd_have;
    /* the plots' further spectra (jobs_psd_extra), served after the design's */
    case_t *extra_case; /* the case the slots are for */
    bool extra_valid;
    long extra_gen; /* bumps when the case changes: answers for an older one are dropped */
    long extra_clock, extra_version;
    psd_slot_t extra[JOBS_PSD_EXTRA];
    /* robust yield: one thread per request */
    pthread_t robust_thread;
    bool robust_joinable, robust_running;
    case_t *robust_case;
    design_t robust_design;
    long robust_seq;
    robust_job_t *robust_done;
    bool robust_have;
    /* sensitivity: one thread per request */
    pthread_t sens_thread;
    bool sens_joinable, sens_running;
    case_t *sens_case;
    design_t sens_design;
    long sens_seq;
    sens_job_t *sens_done;
    bool sens_have;
    /* eps_PSD at the long record: one thread per request */
    pthread_t long_thread;
    bool long_joinable, long_running;
    case_t *long_case;
    design_t long_design;
    long long_seq;
    long_job_t long_done;
    bool long_have;
};

/* Tell the UI thread to look (a byte down its wake pipe). */
void jobs_wake(jobs_t *j);

#endif
