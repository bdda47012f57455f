/* jobs_oneshot — the workers of jobs.h that run one thread per request:
 * the robust yield, the sensitivity and eps_PSD at the long record (the PSD
 * worker, set-up and tear-down are in jobs.c). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "jobs_impl.h"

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
    jobs_wake(j);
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
    jobs_wake(j);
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
    jobs_wake(j);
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
