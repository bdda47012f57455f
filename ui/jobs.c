#include "jobs.h"

#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "damper_problem.h"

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

static void wake(jobs_t *j)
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
        wake(j);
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
        wake(j);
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
    j->robust_case = malloc(sizeof *j->robust_case);
    j->robust_done = calloc(1, sizeof *j->robust_done);
    j->sens_case = malloc(sizeof *j->sens_case);
    j->sens_done = calloc(1, sizeof *j->sens_done);
    j->long_case = malloc(sizeof *j->long_case);
    pthread_mutex_init(&j->lock, NULL);
    pthread_cond_init(&j->cond, NULL);
    if (!j->psd_case || !j->extra_case || !j->robust_case || !j->robust_done || !j->sens_case ||
        !j->sens_done || !j->long_case) {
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
    if (j->robust_joinable) /* robust_run cannot be cancelled: about 0.3 s at most */
        pthread_join(j->robust_thread, NULL);
    if (j->sens_joinable) /* nor robust_sobol: about a second */
        pthread_join(j->sens_thread, NULL);
    if (j->long_joinable) /* nor the long record: seconds */
        pthread_join(j->long_thread, NULL);
    pthread_mutex_destroy(&j->lock);
    pthread_cond_destroy(&j->cond);
    free(j->psd_case);
    free(j->extra_case);
    free(j->robust_case);
    free(j->robust_done);
    free(j->sens_case);
    free(j->sens_done);
    free(j->long_case);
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

/* ---- robust yield ---- */

static void *robust_main(void *arg)
{
    jobs_t *j = arg;
    robust_job_t *res = calloc(1, sizeof *res);
    err_t e = {0};
    if (res) {
        res->seq = j->robust_seq; /* written before the thread started */
        robust_options_t o = {JOBS_ROBUST_SAMPLES, 1, 0};
        res->ok = robust_run(j->robust_case, &j->robust_design, &o, &res->r, &e) == SO_OK;
        if (!res->ok)
            snprintf(res->error, sizeof res->error, "%.511s", e.msg);
    }
    pthread_mutex_lock(&j->lock);
    if (res)
        *j->robust_done = *res;
    else {
        memset(j->robust_done, 0, sizeof *j->robust_done);
        j->robust_done->seq = j->robust_seq;
        snprintf(j->robust_done->error, sizeof j->robust_done->error, "out of memory");
    }
    j->robust_have = true;
    j->robust_running = false;
    pthread_mutex_unlock(&j->lock);
    wake(j);
    free(res);
    return NULL;
}

int jobs_robust_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    if (jobs_robust_busy(j))
        return -1;
    if (j->robust_joinable) {
        pthread_join(j->robust_thread, NULL);
        j->robust_joinable = false;
    }
    memcpy(j->robust_case, c, sizeof *c);
    j->robust_design = *d;
    j->robust_seq = seq;
    pthread_mutex_lock(&j->lock);
    j->robust_running = true;
    pthread_mutex_unlock(&j->lock);
    int rc = jobs_thread_start(&j->robust_thread, robust_main, j);
    if (rc) {
        pthread_mutex_lock(&j->lock);
        j->robust_running = false;
        pthread_mutex_unlock(&j->lock);
        return rc;
    }
    j->robust_joinable = true;
    return 0;
}

int jobs_robust_result(jobs_t *j, long *seen, robust_job_t *out)
{
    int fresh = 0;
    pthread_mutex_lock(&j->lock);
    if (j->robust_have && j->robust_done->seq != *seen) {
        *out = *j->robust_done;
        *seen = j->robust_done->seq;
        fresh = 1;
    }
    pthread_mutex_unlock(&j->lock);
    return fresh;
}

bool jobs_robust_busy(jobs_t *j)
{
    pthread_mutex_lock(&j->lock);
    bool b = j->robust_running;
    pthread_mutex_unlock(&j->lock);
    return b;
}

/* ---- sensitivity ---- */

static int sens_compute(const case_t *c, const design_t *d, sens_job_t *r, err_t *e)
{
    r->k = robust_param_count();
    r->ny = robust_damper_outputs(c);
    if (r->k > JOBS_SENS_MAX_K || r->ny > JOBS_SENS_MAX_Y)
        return err_set(e, SO_ERR_RUN, "sensitivity: %d parameters x %d outputs is too many", r->k,
                       r->ny);
    robust_damper_t m = {c, d};
    sobol_options_t so = {r->k, r->ny, JOBS_SENS_SAMPLES, JOBS_SENS_BOOTS, 1, 1};
    int rc = robust_sobol(robust_damper_model, &m, &so, r->s1, r->st, r->s1_lo, r->s1_hi, r->st_lo,
                          r->st_hi, e);
    return rc ? rc : robust_elasticities(c, d, 1e-3, r->el, e);
}

static void *sens_main(void *arg)
{
    jobs_t *j = arg;
    sens_job_t *res = calloc(1, sizeof *res);
    err_t e = {0};
    if (res) {
        res->seq = j->sens_seq; /* written before the thread started */
        res->ok = sens_compute(j->sens_case, &j->sens_design, res, &e) == SO_OK;
        if (!res->ok)
            snprintf(res->error, sizeof res->error, "%.511s", e.msg);
    }
    pthread_mutex_lock(&j->lock);
    if (res) {
        *j->sens_done = *res;
    } else {
        memset(j->sens_done, 0, sizeof *j->sens_done);
        j->sens_done->seq = j->sens_seq;
        snprintf(j->sens_done->error, sizeof j->sens_done->error, "out of memory");
    }
    j->sens_have = true;
    j->sens_running = false;
    pthread_mutex_unlock(&j->lock);
    wake(j);
    free(res);
    return NULL;
}

int jobs_sens_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    if (jobs_sens_busy(j))
        return -1;
    if (j->sens_joinable) {
        pthread_join(j->sens_thread, NULL);
        j->sens_joinable = false;
    }
    memcpy(j->sens_case, c, sizeof *c);
    j->sens_design = *d;
    j->sens_seq = seq;
    pthread_mutex_lock(&j->lock);
    j->sens_running = true;
    pthread_mutex_unlock(&j->lock);
    int rc = jobs_thread_start(&j->sens_thread, sens_main, j);
    if (rc) {
        pthread_mutex_lock(&j->lock);
        j->sens_running = false;
        pthread_mutex_unlock(&j->lock);
        return rc;
    }
    j->sens_joinable = true;
    return 0;
}

int jobs_sens_result(jobs_t *j, long *seen, sens_job_t *out)
{
    int fresh = 0;
    pthread_mutex_lock(&j->lock);
    if (j->sens_have && j->sens_done->seq != *seen) {
        *out = *j->sens_done;
        *seen = j->sens_done->seq;
        fresh = 1;
    }
    pthread_mutex_unlock(&j->lock);
    return fresh;
}

bool jobs_sens_busy(jobs_t *j)
{
    pthread_mutex_lock(&j->lock);
    bool b = j->sens_running;
    pthread_mutex_unlock(&j->lock);
    return b;
}

/* ---- eps_PSD at the long record ---- */

/* eq. 13 of d at c's long record: c's excitation.record set to it, the
 * target made at that record as the refine makes it (study/refine.c). */
static int long_compute(case_t *c, const design_t *d, long_job_t *r, err_t *e)
{
    r->record_s = c->excitation.long_record_s;
    c->excitation.record = c->excitation.long_record_s;
    vibration_t *vib = NULL;
    vib_result_t *vr = calloc(1, sizeof *vr); /* large (levels + record): heap */
    int rc = vr ? vibration_create(c, true, &vib, e) : err_set(e, SO_ERR_RUN, "out of memory");
    if (!rc)
        rc = vibration_evaluate(vib, c, d, vr, e);
    if (!rc) {
        r->eps = vr->eps;
        r->eps_se = vr->eps_se;
    }
    if (vr)
        vib_result_free(vr);
    free(vr);
    vibration_free(vib);
    return rc;
}

static void *long_main(void *arg)
{
    jobs_t *j = arg;
    long_job_t res = {.seq = j->long_seq}; /* written before the thread started */
    err_t e = {0};
    res.ok = long_compute(j->long_case, &j->long_design, &res, &e) == SO_OK;
    if (!res.ok)
        snprintf(res.error, sizeof res.error, "%.511s", e.msg);
    pthread_mutex_lock(&j->lock);
    j->long_done = res;
    j->long_have = true;
    j->long_running = false;
    pthread_mutex_unlock(&j->lock);
    wake(j);
    return NULL;
}

int jobs_long_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    if (jobs_long_busy(j))
        return -1;
    if (j->long_joinable) {
        pthread_join(j->long_thread, NULL);
        j->long_joinable = false;
    }
    memcpy(j->long_case, c, sizeof *c);
    j->long_design = *d;
    j->long_seq = seq;
    pthread_mutex_lock(&j->lock);
    j->long_running = true;
    pthread_mutex_unlock(&j->lock);
    int rc = jobs_thread_start(&j->long_thread, long_main, j);
    if (rc) {
        pthread_mutex_lock(&j->lock);
        j->long_running = false;
        pthread_mutex_unlock(&j->lock);
        return rc;
    }
    j->long_joinable = true;
    return 0;
}

int jobs_long_result(jobs_t *j, long *seen, long_job_t *out)
{
    int fresh = 0;
    pthread_mutex_lock(&j->lock);
    if (j->long_have && j->long_done.seq != *seen) {
        *out = j->long_done;
        *seen = j->long_done.seq;
        fresh = 1;
    }
    pthread_mutex_unlock(&j->lock);
    return fresh;
}

bool jobs_long_busy(jobs_t *j)
{
    pthread_mutex_lock(&j->lock);
    bool b = j->long_running;
    pthread_mutex_unlock(&j->lock);
    return b;
}
