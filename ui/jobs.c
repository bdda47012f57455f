#include "jobs.h"

#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "damper_problem.h"
#include "jobs_impl.h"

void jobs_wake(jobs_t *j)
{
    char b = 1;
    ssize_t r = write(j->wake_fd, &b, 1); /* a full pipe already means "look" */
    (void)r;
}

/* Every thread the UI starts starts here (the one pthread_create of ui/): it
 * is created with SIGINT, SIGTERM, SIGWINCH and the rest blocked, so the UI
 * thread alone takes the signals (the mask is inherited; blocking it in the
 * caller leaves no window in which the new thread could take one). */
int jobs_thread_start(pthread_t *t, void *(*fn)(void *), void *arg)
{
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    int rc = pthread_create(t, NULL, fn, arg);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return rc;
}

/* The PSD worker's state: the vibration set-up (command, target) of the
 * last case it saw, rebuilt only when the case changes. */
typedef struct {
    case_t *have;
    vibration_t *vib;
    bool have_valid;
} psd_worker_t;

/* eps_PSD and the levels of d under case c into res. */
static void psd_compute(psd_worker_t *w, const case_t *c, const design_t *d, long seq,
                        psd_result_t *res)
{
    memset(res, 0, sizeof *res);
    res->seq = seq;
    err_t e = {0};
    if (!w->have_valid || memcmp(w->have, c, sizeof *c)) {
        vibration_free(w->vib);
        w->vib = NULL;
        memcpy(w->have, c, sizeof *c);
        w->have_valid = vibration_create(w->have, true, &w->vib, &e) == SO_OK;
    }
    if (w->have_valid) {
        /* vib_result_t is large (levels + record): heap, like res */
        vib_result_t *vr = calloc(1, sizeof *vr);
        if (!vr)
            err_set(&e, SO_ERR_RUN, "out of memory");
        else if (vibration_evaluate(w->vib, w->have, d, vr, &e) == SO_OK) {
            res->ok = true;
            res->eps = vr->eps;
            res->eps_se = vr->eps_se;
            res->mount_peak = vr->mount_peak;
            res->levels = vr->levels;
            res->stats = vr->stats;
            res->target = *vibration_target(w->vib);
        }
        if (vr)
            vib_result_free(vr);
        free(vr);
    }
    if (!res->ok)
        snprintf(res->error, sizeof res->error, "%.511s", e.msg);
}

/* A further spectrum waiting (locked): its slot, or -1. */
static int extra_queued(const jobs_t *j)
{
    for (int i = 0; i < JOBS_PSD_EXTRA; i++)
        if (j->extra[i].state == SLOT_QUEUED)
            return i;
    return -1;
}

/* Serve slot i (called locked, returns locked): the case and design copied,
 * computed unlocked, the answer kept unless the case changed meanwhile. */
static void extra_serve(jobs_t *j, psd_worker_t *w, int i, case_t *req, psd_result_t *res)
{
    psd_slot_t *s = &j->extra[i];
    memcpy(req, j->extra_case, sizeof *req);
    design_t d = s->d;
    long gen = j->extra_gen;
    s->state = SLOT_WORKING;
    pthread_mutex_unlock(&j->lock);
    psd_compute(w, req, &d, 0, res);
    pthread_mutex_lock(&j->lock);
    if (gen == j->extra_gen && s->state == SLOT_WORKING) {
        s->res = *res;
        s->state = SLOT_DONE;
        j->extra_version++;
        jobs_wake(j);
    }
}

/* The PSD worker: the design's request first, then the further ones. */
static void *psd_main(void *arg)
{
    jobs_t *j = arg;
    psd_worker_t w = {malloc(sizeof *w.have), NULL, false};
    case_t *req = malloc(sizeof *req);
    psd_result_t *res = malloc(sizeof *res);
    pthread_mutex_lock(&j->lock);
    for (;;) {
        int x = -1;
        while (!j->quit && !j->psd_pending && (x = extra_queued(j)) < 0)
            pthread_cond_wait(&j->cond, &j->lock);
        if (j->quit)
            break;
        if (!w.have || !req || !res) /* no memory: no answers */
            break;
        if (!j->psd_pending) {
            extra_serve(j, &w, x, req, res);
            continue;
        }
        memcpy(req, j->psd_case, sizeof *req);
        design_t d = j->psd_design;
        long seq = j->psd_seq;
        j->psd_pending = false;
        j->psd_working = true;
        pthread_mutex_unlock(&j->lock);
        psd_compute(&w, req, &d, seq, res);
        pthread_mutex_lock(&j->lock);
        j->psd_done = *res;
        j->psd_have = true;
        j->psd_working = false;
        jobs_wake(j);
    }
    pthread_mutex_unlock(&j->lock);
    vibration_free(w.vib);
    free(w.have);
    free(req);
    free(res);
    return NULL;
}

int jobs_create(int wake_fd, jobs_t **out, err_t *e)
{
    *out = NULL;
    jobs_t *j = calloc(1, sizeof *j);
    if (!j)
        return err_set(e, SO_ERR_RUN, "the background jobs: out of memory");
    j->wake_fd = wake_fd;
    j->psd_case = malloc(sizeof *j->psd_case);
    j->extra_case = malloc(sizeof *j->extra_case);
    int oneshots = jobs_oneshots_init(j);
    pthread_mutex_init(&j->lock, NULL);
    pthread_cond_init(&j->cond, NULL);
    if (!j->psd_case || !j->extra_case || oneshots) {
        jobs_free(j);
        return err_set(e, SO_ERR_RUN, "the background jobs: out of memory");
    }
    int rc = jobs_thread_start(&j->psd_thread, psd_main, j);
    if (rc) {
        jobs_free(j);
        return err_set(e, SO_ERR_RUN, "the eps_PSD worker thread cannot start: %s", strerror(rc));
    }
    j->psd_started = true;
    *out = j;
    return SO_OK;
}

void jobs_free(jobs_t *j)
{
    if (!j)
        return;
    pthread_mutex_lock(&j->lock);
    j->quit = true;
    pthread_cond_broadcast(&j->cond);
    pthread_mutex_unlock(&j->lock);
    if (j->psd_started)
        pthread_join(j->psd_thread, NULL);
    jobs_oneshots_free(j); /* their threads joined: robust_run takes about 0.3 s at
                              most, robust_sobol a second, the long record seconds */
    pthread_mutex_destroy(&j->lock);
    pthread_cond_destroy(&j->cond);
    free(j->psd_case);
    free(j->extra_case);
    free(j);
}

void jobs_psd_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    pthread_mutex_lock(&j->lock);
    memcpy(j->psd_case, c, sizeof *c);
    j->psd_design = *d;
    j->psd_seq = seq;
    j->psd_pending = true; /* replaces any request not yet started */
    pthread_cond_broadcast(&j->cond);
    pthread_mutex_unlock(&j->lock);
}

int jobs_psd_result(jobs_t *j, long *seen, psd_result_t *out)
{
    int fresh = 0;
    pthread_mutex_lock(&j->lock);
    if (j->psd_have && j->psd_done.seq != *seen) {
        *out = j->psd_done;
        *seen = j->psd_done.seq;
        fresh = 1;
    }
    pthread_mutex_unlock(&j->lock);
    return fresh;
}

bool jobs_psd_busy(jobs_t *j)
{
    pthread_mutex_lock(&j->lock);
    bool b = j->psd_pending || j->psd_working;
    pthread_mutex_unlock(&j->lock);
    return b;
}

/* The slot of level (locked), a new one when there is none: a free one,
 * else the one asked for longest ago that is not being computed; -1 when
 * every one is. */
static int extra_slot(jobs_t *j, const int level[CASE_NVARS], bool *found)
{
    int pick = -1;
    *found = false;
    for (int i = 0; i < JOBS_PSD_EXTRA; i++) {
        const psd_slot_t *s = &j->extra[i];
        if (s->state != SLOT_FREE && !memcmp(s->level, level, sizeof s->level)) {
            *found = true;
            return i;
        }
        bool pick_free = pick >= 0 && j->extra[pick].state == SLOT_FREE;
        if (s->state == SLOT_WORKING || pick_free)
            continue;
        if (pick < 0 || s->state == SLOT_FREE || s->used < j->extra[pick].used)
            pick = i;
    }
    return pick;
}

int jobs_psd_extra(jobs_t *j, const case_t *c, const design_t *d, const int level[CASE_NVARS],
                   psd_result_t *out)
{
    int got = 0;
    pthread_mutex_lock(&j->lock);
    if (!j->extra_valid || memcmp(j->extra_case, c, sizeof *c)) { /* a new case: none holds */
        memcpy(j->extra_case, c, sizeof *c);
        j->extra_valid = true;
        j->extra_gen++;
        for (int i = 0; i < JOBS_PSD_EXTRA; i++)
            j->extra[i].state = SLOT_FREE;
    }
    bool found;
    int i = extra_slot(j, level, &found);
    if (i >= 0) {
        psd_slot_t *s = &j->extra[i];
        s->used = ++j->extra_clock;
        if (!found) {
            memcpy(s->level, level, sizeof s->level);
            s->d = *d;
            s->state = SLOT_QUEUED;
            pthread_cond_broadcast(&j->cond);
        } else if (s->state == SLOT_DONE) {
            *out = s->res;
            got = 1;
        }
    }
    pthread_mutex_unlock(&j->lock);
    return got;
}

long jobs_psd_extra_version(jobs_t *j)
{
    pthread_mutex_lock(&j->lock);
    long v = j->extra_version;
    pthread_mutex_unlock(&j->lock);
    return v;
}
