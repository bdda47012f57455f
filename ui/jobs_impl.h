/* jobs_impl — the state of jobs.h's workers, shared by jobs.c (the PSD
 * worker and its further spectra, set-up and tear-down) and jobs_oneshot.c
 * (robust yield, sensitivity and the long record: one thread per request);
 * private to ui/. */
#ifndef SHOCKOPT_JOBS_IMPL_H
#define SHOCKOPT_JOBS_IMPL_H

#include <pthread.h>
#include <stdbool.h>

#include "jobs.h"

/* A worker that runs one thread per request (jobs_oneshot.c).  Its kind:
 * the result's size and where its ok and error[] are (every *_job_t of
 * jobs.h begins with the long seq of the request it answers), and the
 * computation on the request's copies. */
typedef struct {
    size_t size, ok_at, error_at, error_len;
    int (*compute)(case_t *c, const design_t *d, void *res, err_t *e);
} jobs_oneshot_kind_t;

typedef struct {
    const jobs_oneshot_kind_t *kind;
    struct jobs *j;
    pthread_t thread;
    bool joinable, running, have; /* running, have: under j->lock */
    case_t *c;                    /* the request (written before its thread starts) */
    design_t d;
    long seq;
    void *done; /* the last finished result, kind->size bytes (under j->lock) */
} jobs_oneshot_t;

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
    /* robust yield, sensitivity, eps_PSD at the long record: one thread per
     * request each (jobs_oneshot.c) */
    jobs_oneshot_t robust, sens, longrec;
};

/* Tell the UI thread to look (a byte down its wake pipe). */
void jobs_wake(jobs_t *j);
/* jobs_oneshot.c: j's one-shot workers made (SO_OK, or -1: out of memory;
 * free them either way), and freed (each one's thread joined first: none
 * can be cancelled). */
int jobs_oneshots_init(jobs_t *j);
void jobs_oneshots_free(jobs_t *j);

#endif
