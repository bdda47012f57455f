#include "pool.h"

#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

struct opt_pool {
    int nthreads, started; /* started: worker threads (none for one thread) */
    pthread_t *threads;
    pthread_mutex_t lock;
    pthread_cond_t work, done;
    long batch;  /* batch sequence number */
    int running; /* workers still busy with the batch */
    int quit;
    /* the batch */
    const opt_problem_t *prob;
    int n;
    const double *x;
    double *f, *g;
    int *status;
    atomic_int *cancel;
    atomic_int next;
    opt_pool_backend_fn backend; /* NULL: the threads evaluate every batch */
    void *backend_ctx;
};

typedef struct {
    opt_pool_t *p;
    int index;
} worker_arg_t;

static void run_batch(opt_pool_t *p, int worker)
{
    const opt_problem_t *pr = p->prob;
    for (;;) {
        int i = atomic_fetch_add(&p->next, 1);
        if (i >= p->n)
            break;
        if (p->cancel && atomic_load(p->cancel)) {
            p->status[i] = OPT_CANCELLED;
            continue;
        }
        p->status[i] =
            pr->eval(pr->ctx, worker, p->x + (size_t)i * pr->nvar, p->f + (size_t)i * pr->nobj,
                     pr->ncon ? p->g + (size_t)i * pr->ncon : NULL);
    }
}

static void *worker_main(void *arg)
{
    worker_arg_t *w = arg;
    opt_pool_t *p = w->p;
    long seen = 0;
    pthread_mutex_lock(&p->lock);
    for (;;) {
        while (!p->quit && p->batch == seen)
            pthread_cond_wait(&p->work, &p->lock);
        if (p->quit)
            break;
        seen = p->batch;
        pthread_mutex_unlock(&p->lock);
        run_batch(p, w->index);
        pthread_mutex_lock(&p->lock);
        if (--p->running == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->lock);
    free(w);
    return NULL;
}

int opt_pool_create(int threads, opt_pool_t **out, err_t *e)
{
    *out = NULL;
    if (threads <= 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        threads = n > 0 ? (int)n : 1;
    }
    opt_pool_t *p = calloc(1, sizeof *p);
    if (!p)
        return err_set(e, SO_ERR_RUN, "thread pool: out of memory");
    p->nthreads = threads;
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->work, NULL);
    pthread_cond_init(&p->done, NULL);
    p->threads = calloc((size_t)threads, sizeof(pthread_t));
    if (!p->threads) {
        pthread_mutex_destroy(&p->lock);
        pthread_cond_destroy(&p->work);
        pthread_cond_destroy(&p->done);
        free(p);
        return err_set(e, SO_ERR_RUN, "thread pool: out of memory for %d threads", threads);
    }
    /* workers never take the terminal's signals: the UI / CLI thread does */
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGWINCH);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    for (int i = 0; threads > 1 && i < threads; i++) {
        worker_arg_t *w = malloc(sizeof *w);
        if (!w) {
            p->nthreads = i;
            break;
        }
        w->p = p;
        w->index = i;
        if (pthread_create(&p->threads[i], NULL, worker_main, w) != 0) {
            free(w);
            p->nthreads = i;
            break;
        }
        p->started = i + 1;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (p->nthreads == 0) {
        opt_pool_free(p);
        return err_set(e, SO_ERR_RUN, "thread pool: no worker thread could start");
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
    pthread_cond_broadcast(&p->work);
    pthread_mutex_unlock(&p->lock);
    for (int i = 0; i < p->started; i++)
        pthread_join(p->threads[i], NULL);
    pthread_mutex_destroy(&p->lock);
    pthread_cond_destroy(&p->work);
    pthread_cond_destroy(&p->done);
    free(p->threads);
    free(p);
}

int opt_pool_threads(const opt_pool_t *p)
{
    return p->nthreads;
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
    if (p->backend && p->backend(p->backend_ctx, p, prob, n, x, f, g, status, cancel))
        return;
    opt_pool_evaluate_local(p, prob, n, x, f, g, status, cancel);
}

void opt_pool_evaluate_local(opt_pool_t *p, const opt_problem_t *prob, int n, const double *x,
                             double *f, double *g, int *status, atomic_int *cancel)
{
    if (n <= 0)
        return;
    if (p->nthreads == 1) {
        /* one thread: the caller evaluates, no hand-off (two context switches
         * a batch, ~0.3 ms a generation on a loaded machine: bench_opt) */
        p->prob = prob;
        p->n = n;
        p->x = x;
        p->f = f;
        p->g = g;
        p->status = status;
        p->cancel = cancel;
        atomic_store(&p->next, 0);
        run_batch(p, 0);
        return;
    }
    pthread_mutex_lock(&p->lock);
    p->prob = prob;
    p->n = n;
    p->x = x;
    p->f = f;
    p->g = g;
    p->status = status;
    p->cancel = cancel;
    atomic_store(&p->next, 0);
    p->running = p->nthreads;
    p->batch++;
    pthread_cond_broadcast(&p->work);
    while (p->running > 0)
        pthread_cond_wait(&p->done, &p->lock);
    pthread_mutex_unlock(&p->lock);
}
