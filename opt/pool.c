#include "pool.h"

#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    struct opt_pool *p;
    int index;
    pthread_cond_t go; /* signalled when a batch needs this worker, or to quit */
} worker_t;

struct opt_pool {
    int nthreads, started; /* started: worker threads running (none for one thread) */
    int conds;             /* workers whose cond is initialised */
    pthread_t *threads;
    worker_t *w;
    pthread_mutex_t lock;
    pthread_cond_t done;
    long batch;  /* batch sequence number */
    int active;  /* workers of the current batch: min(n, nthreads) */
    int running; /* active workers still busy with it */
    int quit;
    /* the batch */
    long n;
    opt_pool_job_fn fn;
    void *ctx;
    atomic_long next;
    opt_pool_backend_fn backend; /* NULL: the threads evaluate every batch */
    void *backend_ctx;
};

int opt_pool_check_threads(long threads, err_t *e)
{
    if (threads < OPT_MIN_THREADS || threads > OPT_MAX_THREADS)
        return err_set(e, SO_ERR_INPUT,
                       "threads %ld is out of range (allowed %d..%d; 0 = one per online core)",
                       threads, OPT_MIN_THREADS, OPT_MAX_THREADS);
    return SO_OK;
}

static void run_jobs(opt_pool_t *p, int worker)
{
    for (long i; (i = atomic_fetch_add(&p->next, 1)) < p->n;)
        p->fn(p->ctx, worker, i);
}

static void *worker_main(void *arg)
{
    worker_t *w = arg;
    opt_pool_t *p = w->p;
    long seen = 0;
    pthread_mutex_lock(&p->lock);
    for (;;) {
        /* a batch that does not need this worker leaves it asleep */
        while (!p->quit && (p->batch == seen || w->index >= p->active))
            pthread_cond_wait(&w->go, &p->lock);
        if (p->quit)
            break;
        seen = p->batch;
        pthread_mutex_unlock(&p->lock);
        run_jobs(p, w->index);
        pthread_mutex_lock(&p->lock);
        if (--p->running == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

/* Start the workers with the terminal's signals blocked (the UI / CLI thread
 * takes them).  A worker that cannot start is an error: the caller frees. */
static int start_workers(opt_pool_t *p, err_t *e)
{
    for (int i = 0; i < p->nthreads; i++) {
        p->w[i] = (worker_t){.p = p, .index = i};
        if (pthread_cond_init(&p->w[i].go, NULL))
            return err_set(e, SO_ERR_RUN, "thread pool: out of resources for worker %d of %d",
                           i + 1, p->nthreads);
        p->conds = i + 1;
    }
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGWINCH);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    int rc = 0, i = 0;
    for (; i < p->nthreads && !(rc = pthread_create(&p->threads[i], NULL, worker_main, &p->w[i]));
         i++)
        p->started = i + 1;
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (rc)
        return err_set(e, SO_ERR_RUN, "thread pool: worker %d of %d could not start: %s", i + 1,
                       p->nthreads, strerror(rc));
    return SO_OK;
}

int opt_pool_create(int threads, opt_pool_t **out, err_t *e)
{
    *out = NULL;
    if (opt_pool_check_threads(threads, e))
        return SO_ERR_INPUT;
    if (threads == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        threads = n < 1 ? 1 : n > OPT_MAX_THREADS ? OPT_MAX_THREADS : (int)n;
    }
    opt_pool_t *p = calloc(1, sizeof *p);
    if (!p)
        return err_set(e, SO_ERR_RUN, "thread pool: out of memory");
    if (pthread_mutex_init(&p->lock, NULL)) {
        free(p);
        return err_set(e, SO_ERR_RUN, "thread pool: out of resources for its lock");
    }
    if (pthread_cond_init(&p->done, NULL)) {
        pthread_mutex_destroy(&p->lock);
        free(p);
        return err_set(e, SO_ERR_RUN, "thread pool: out of resources for its lock");
    }
    p->nthreads = threads;
    if (threads == 1) { /* the caller runs every job */
        *out = p;
        return SO_OK;
    }
    p->threads = calloc((size_t)threads, sizeof *p->threads);
    p->w = calloc((size_t)threads, sizeof *p->w);
    int rc = !p->threads || !p->w
                 ? err_set(e, SO_ERR_RUN, "thread pool: out of memory for %d threads", threads)
                 : start_workers(p, e);
    if (rc) {
        opt_pool_free(p);
        return rc;
    }
    *out = p;
    return SO_OK;
}

void opt_pool_free(opt_pool_t *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->lock);
    p->quit = 1;
    for (int i = 0; i < p->started; i++)
        pthread_cond_signal(&p->w[i].go);
    pthread_mutex_unlock(&p->lock);
    for (int i = 0; i < p->started; i++)
        pthread_join(p->threads[i], NULL);
    for (int i = 0; i < p->conds; i++)
        pthread_cond_destroy(&p->w[i].go);
    pthread_mutex_destroy(&p->lock);
    pthread_cond_destroy(&p->done);
    free(p->threads);
    free(p->w);
    free(p);
}

int opt_pool_threads(const opt_pool_t *p)
{
    return p->nthreads;
}

void opt_pool_for(opt_pool_t *p, long n, opt_pool_job_fn fn, void *ctx)
{
    if (n <= 0)
        return;
    if (p->nthreads == 1) {
        /* one thread: the caller runs the jobs, no hand-off (two context
         * switches a batch, ~0.3 ms a generation on a loaded machine: bench_opt) */
        for (long i = 0; i < n; i++)
            fn(ctx, 0, i);
        return;
    }
    pthread_mutex_lock(&p->lock);
    p->n = n;
    p->fn = fn;
    p->ctx = ctx;
    atomic_store(&p->next, 0);
    p->active = n < p->nthreads ? (int)n : p->nthreads;
    p->running = p->active;
    p->batch++;
    for (int i = 0; i < p->active; i++)
        pthread_cond_signal(&p->w[i].go);
    while (p->running > 0)
        pthread_cond_wait(&p->done, &p->lock);
    pthread_mutex_unlock(&p->lock);
}

void opt_pool_set_backend(opt_pool_t *p, opt_pool_backend_fn fn, void *ctx)
{
    p->backend = fn;
    p->backend_ctx = ctx;
}

void opt_pool_evaluate(opt_pool_t *p, const opt_problem_t *prob, int n, const double *x, double *f,
                       double *g, int *status, atomic_int *cancel)
{
    if (n <= 0)
        return;
    if (prob->batch) {
        prob->batch(prob->ctx, p, n, x, f, g, status, cancel);
        return;
    }
    if (p->backend && p->backend(p->backend_ctx, p, prob, n, x, f, g, status, cancel))
        return;
    opt_pool_evaluate_local(p, prob, n, x, f, g, status, cancel);
}

typedef struct {
    const opt_problem_t *prob;
    const double *x;
    double *f, *g;
    int *status;
    atomic_int *cancel;
} eval_batch_t;

static void eval_job(void *ctx, int worker, long i)
{
    const eval_batch_t *b = ctx;
    const opt_problem_t *pr = b->prob;
    if (b->cancel && atomic_load(b->cancel)) {
        b->status[i] = OPT_CANCELLED;
        return;
    }
    b->status[i] =
        pr->eval(pr->ctx, worker, b->x + (size_t)i * pr->nvar, b->f + (size_t)i * pr->nobj,
                 pr->ncon ? b->g + (size_t)i * pr->ncon : NULL);
}

void opt_pool_evaluate_local(opt_pool_t *p, const opt_problem_t *prob, int n, const double *x,
                             double *f, double *g, int *status, atomic_int *cancel)
{
    eval_batch_t b = {prob, x, f, g, status, cancel};
    opt_pool_for(p, n, eval_job, &b);
}
