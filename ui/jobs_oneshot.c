/* jobs_oneshot — the workers of jobs.h that run one thread per request:
 * the robust yield, the sensitivity and eps_PSD at the long record, each a
 * kind (its result and its computation) of the one worker here (the PSD
 * worker, set-up and tear-down are in jobs.c). */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jobs_impl.h"

static void *oneshot_main(void *arg)
{
    jobs_oneshot_t *o = arg;
    const jobs_oneshot_kind_t *k = o->kind;
    unsigned char *res = calloc(1, k->size); /* the results are large: heap */
    err_t e = {0};
    if (res) {
        memcpy(res, &o->seq, sizeof o->seq); /* o's request: written before the thread started */
        bool ok = k->compute(o->c, &o->d, res, &e) == SO_OK;
        memcpy(res + k->ok_at, &ok, sizeof ok);
        if (!ok)
            snprintf((char *)res + k->error_at, k->error_len, "%s", e.msg);
    }
    pthread_mutex_lock(&o->j->lock);
    if (res)
        memcpy(o->done, res, k->size);
    else {
        memset(o->done, 0, k->size);
        memcpy(o->done, &o->seq, sizeof o->seq);
        snprintf((char *)o->done + k->error_at, k->error_len, "out of memory");
    }
    o->have = true;
    o->running = false;
    pthread_mutex_unlock(&o->j->lock);
    jobs_wake(o->j);
    free(res);
    return NULL;
}

static bool oneshot_busy(jobs_oneshot_t *o)
{
    pthread_mutex_lock(&o->j->lock);
    bool b = o->running;
    pthread_mutex_unlock(&o->j->lock);
    return b;
}

/* 0, -1 (nothing started) while one is still running, or pthread_create's
 * error number when the thread could not start. */
static int oneshot_request(jobs_oneshot_t *o, const case_t *c, const design_t *d, long seq)
{
    if (oneshot_busy(o))
        return -1;
    if (o->joinable) {
        pthread_join(o->thread, NULL);
        o->joinable = false;
    }
    memcpy(o->c, c, sizeof *c);
    o->d = *d;
    o->seq = seq;
    pthread_mutex_lock(&o->j->lock);
    o->running = true;
    pthread_mutex_unlock(&o->j->lock);
    int rc = jobs_thread_start(&o->thread, oneshot_main, o);
    if (rc) {
        pthread_mutex_lock(&o->j->lock);
        o->running = false;
        pthread_mutex_unlock(&o->j->lock);
        return rc;
    }
    o->joinable = true;
    return 0;
}

/* The finished result into out (kind->size bytes); 1 when it answers a
 * newer request than *seen (updated). */
static int oneshot_result(jobs_oneshot_t *o, long *seen, void *out)
{
    int fresh = 0;
    pthread_mutex_lock(&o->j->lock);
    long seq;
    memcpy(&seq, o->done, sizeof seq);
    if (o->have && seq != *seen) {
        memcpy(out, o->done, o->kind->size);
        *seen = seq;
        fresh = 1;
    }
    pthread_mutex_unlock(&o->j->lock);
    return fresh;
}

/* ---- robust yield ---- */

static int robust_compute(case_t *c, const design_t *d, void *res, err_t *e)
{
    robust_options_t o = {JOBS_ROBUST_SAMPLES, 1, 0};
    return robust_run(c, d, &o, &((robust_job_t *)res)->r, e);
}

/* ---- sensitivity ---- */

static int sens_compute(case_t *c, const design_t *d, void *res, err_t *e)
{
    sens_job_t *r = res;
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

/* ---- eps_PSD at the long record ---- */

/* eq. 13 of d at c's long record: c's excitation.record set to it, the
 * target made at that record as the refine makes it (study/refine.c). */
static int long_compute(case_t *c, const design_t *d, void *res, err_t *e)
{
    long_job_t *r = res;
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

#define KIND(type, fn)                                                                             \
    {                                                                                              \
        sizeof(type), offsetof(type, ok), offsetof(type, error), sizeof(((type *)0)->error), fn    \
    }
static const jobs_oneshot_kind_t robust_kind = KIND(robust_job_t, robust_compute);
static const jobs_oneshot_kind_t sens_kind = KIND(sens_job_t, sens_compute);
static const jobs_oneshot_kind_t long_kind = KIND(long_job_t, long_compute);
/* every result begins with the seq of its request (oneshot_main writes it there) */
_Static_assert(offsetof(robust_job_t, seq) == 0 && offsetof(sens_job_t, seq) == 0 &&
                   offsetof(long_job_t, seq) == 0,
               "a one-shot result begins with its seq");

static int oneshot_init(jobs_oneshot_t *o, jobs_t *j, const jobs_oneshot_kind_t *kind)
{
    *o = (jobs_oneshot_t){.kind = kind, .j = j};
    o->c = malloc(sizeof *o->c);
    o->done = calloc(1, kind->size);
    return o->c && o->done ? 0 : -1;
}

static void oneshot_free(jobs_oneshot_t *o)
{
    if (o->joinable)
        pthread_join(o->thread, NULL);
    free(o->c);
    free(o->done);
}

int jobs_oneshots_init(jobs_t *j)
{
    int a = oneshot_init(&j->robust, j, &robust_kind);
    int b = oneshot_init(&j->sens, j, &sens_kind);
    int c = oneshot_init(&j->longrec, j, &long_kind);
    return a || b || c ? -1 : 0;
}

void jobs_oneshots_free(jobs_t *j)
{
    oneshot_free(&j->robust);
    oneshot_free(&j->sens);
    oneshot_free(&j->longrec);
}

int jobs_robust_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    return oneshot_request(&j->robust, c, d, seq);
}

int jobs_robust_result(jobs_t *j, long *seen, robust_job_t *out)
{
    return oneshot_result(&j->robust, seen, out);
}

bool jobs_robust_busy(jobs_t *j)
{
    return oneshot_busy(&j->robust);
}

int jobs_sens_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    return oneshot_request(&j->sens, c, d, seq);
}

int jobs_sens_result(jobs_t *j, long *seen, sens_job_t *out)
{
    return oneshot_result(&j->sens, seen, out);
}

bool jobs_sens_busy(jobs_t *j)
{
    return oneshot_busy(&j->sens);
}

int jobs_long_request(jobs_t *j, const case_t *c, const design_t *d, long seq)
{
    return oneshot_request(&j->longrec, c, d, seq);
}

int jobs_long_result(jobs_t *j, long *seen, long_job_t *out)
{
    return oneshot_result(&j->longrec, seen, out);
}

bool jobs_long_busy(jobs_t *j)
{
    return oneshot_busy(&j->longrec);
}
