/* mpi_pool — the MPI batch backend (mpi_pool.h): set-up and tear-down, and
 * rank 0's side (the hand-out of chunks, its own evaluations on a second
 * thread, dropped ranks); the serving ranks' loop is in mpi_serve.c. */
#include "mpi_pool.h"

#include <mpi.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mpi_impl.h"

int opt_mpi_built(void)
{
    return 1;
}

int opt_mpi_ensure_buf(opt_mpi_t *m, size_t n)
{
    if (n <= m->bufsize)
        return 0;
    double *b = realloc(m->buf, n * sizeof(double));
    if (!b)
        return -1;
    m->buf = b;
    m->bufsize = n;
    return 0;
}

int opt_mpi_create(opt_mpi_t **out, err_t *e)
{
    *out = NULL;
    if (!opt_mpi_launched())
        return SO_OK;
    int provided, inited = 0;
    MPI_Initialized(&inited);
    LSAN_OFF();
    int rc = inited ? MPI_SUCCESS : MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
    LSAN_ON();
    if (rc != MPI_SUCCESS)
        return err_set(e, SO_ERR_RUN, "MPI_Init failed");
    /* a failed message is an error code here, not an abort of the job */
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    opt_mpi_t *m = calloc(1, sizeof *m);
    if (!m) {
        LSAN_OFF();
        MPI_Finalize();
        LSAN_ON();
        return err_set(e, SO_ERR_RUN, "MPI: out of memory");
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &m->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m->size);
    m->lost = -1;
    m->threads = calloc((size_t)m->size, sizeof(int));
    m->designs = calloc((size_t)m->size, sizeof(long));
    m->busy = calloc((size_t)m->size, sizeof(double));
    m->run = calloc((size_t)m->size, sizeof(chunk_t));
    m->queue = calloc((size_t)m->size, sizeof(chunk_t));
    m->sent = calloc((size_t)m->size, sizeof(double));
    m->failed = calloc((size_t)m->size, 1);
    m->gone = calloc((size_t)m->size, 1);
    m->timeout = OPT_MPI_TIMEOUT_S;
    if (!m->threads || !m->designs || !m->busy || !m->run || !m->queue || !m->sent || !m->failed ||
        !m->gone) {
        int size = m->size;
        opt_mpi_free(m);
        return err_set(e, SO_ERR_RUN, "MPI: out of memory for %d ranks", size);
    }
    *out = m;
    return SO_OK;
}

/* Rank 0: each rank's greeting (its thread count, 0 when its set-up failed)
 * into m->threads.  A rank silent for max(timeout, 30 s) — dead before it
 * could greet, under mpirun --enable-recovery — is left out, not waited for. */
static int gather_hellos(opt_mpi_t *m, err_t *e)
{
    int n = m->size;
    MPI_Request *req = calloc((size_t)n, sizeof *req);
    double *hello = calloc((size_t)n, sizeof *hello);
    if (!req || !hello) {
        free(req);
        free(hello);
        return err_set(e, SO_ERR_RUN, "MPI: out of memory greeting %d ranks", n);
    }
    LSAN_OFF(); /* the first message from each rank: Open MPI sets up its links */
    for (int r = 1; r < n; r++)
        if (MPI_Irecv(&hello[r], 1, MPI_DOUBLE, r, TAG_HELLO, MPI_COMM_WORLD, &req[r]))
            req[r] = MPI_REQUEST_NULL;
    double t0 = MPI_Wtime(), wait = m->timeout > 30 ? m->timeout : 30;
    for (int left = n - 1; left > 0 && MPI_Wtime() - t0 < wait;) {
        left = 0;
        for (int r = 1; r < n; r++) {
            int done = 0;
            if (req[r] != MPI_REQUEST_NULL &&
                MPI_Test(&req[r], &done, MPI_STATUS_IGNORE) == MPI_SUCCESS && !done)
                left++;
        }
        if (left)
            opt_mpi_nap(1000000);
    }
    for (int r = 1; r < n; r++) {
        if (req[r] != MPI_REQUEST_NULL) { /* never greeted */
            MPI_Cancel(&req[r]);
            MPI_Request_free(&req[r]);
            hello[r] = 0;
            m->lost = r;
            m->dropped++;
            m->gone[r] = 1;
        }
        m->threads[r] = hello[r] > 0 ? (int)hello[r] : 0;
    }
    LSAN_ON();
    free(req);
    free(hello);
    return SO_OK;
}

/* Rank 0 before MPI_Finalize: the greetings of a run that never attached
 * (its set-up failed), then the stop to every rank. */
static void stop_workers(opt_mpi_t *m)
{
    if (!m->attached)
        gather_hellos(m, NULL);       /* out of memory: the stops go out all the same */
    for (int r = 1; r < m->size; r++) /* a dropped rank too: it may be only slow */
        MPI_Send(NULL, 0, MPI_DOUBLE, r, TAG_STOP, MPI_COMM_WORLD);
}

void opt_mpi_release(opt_mpi_t *m)
{
    free(m->threads);
    free(m->designs);
    free(m->busy);
    free(m->run);
    free(m->queue);
    free(m->sent);
    free(m->failed);
    free(m->gone);
    free(m->buf);
    free(m);
}

void opt_mpi_free(opt_mpi_t *m)
{
    if (!m)
        return;
    if (m->rank == 0 && m->threads)
        stop_workers(m);
    opt_mpi_release(m);
    LSAN_OFF();
    MPI_Finalize();
    LSAN_ON();
}

int opt_mpi_rank(const opt_mpi_t *m)
{
    return m ? m->rank : 0;
}

int opt_mpi_size(const opt_mpi_t *m)
{
    return m ? m->size : 1;
}

void opt_mpi_set_timeout(opt_mpi_t *m, double seconds)
{
    if (m && seconds > 0)
        m->timeout = seconds;
}

/* How long a chunk may take before its rank counts as lost. */
static double deadline(const opt_mpi_t *m)
{
    return 10 * m->slowest > m->timeout ? 10 * m->slowest : m->timeout;
}

static int same_problem(const opt_problem_t *a, const opt_problem_t *b)
{
    return a->eval == b->eval && a->ctx == b->ctx && a->nvar == b->nvar && a->nobj == b->nobj &&
           a->ncon == b->ncon;
}

/* Drop rank r (its messages failed): its chunk goes back to the queue. */
static void drop(opt_mpi_t *m, int r)
{
    if (m->run[r].count > 0)
        m->queue[m->nqueue++] = m->run[r];
    m->run[r].count = 0;
    m->threads[r] = 0;
    m->lost = r;
    m->dropped++;
    m->gone[r] = 1;
}

/* The next chunk of at most size designs: a re-queued one first. */
static int take(opt_mpi_t *m, int *next, int n, int size, chunk_t *c)
{
    if (m->nqueue > 0) {
        *c = m->queue[--m->nqueue];
        return 1;
    }
    if (*next >= n)
        return 0;
    c->start = *next;
    c->count = n - *next < size ? n - *next : size;
    *next += c->count;
    return 1;
}

static int send_chunk(opt_mpi_t *m, int r, const double *x, chunk_t c)
{
    int nv = m->prob.nvar;
    if (opt_mpi_ensure_buf(m, 2 + (size_t)c.count * nv))
        return -1;
    m->buf[0] = c.start;
    m->buf[1] = c.count;
    memcpy(m->buf + 2, x + (size_t)c.start * nv, sizeof(double) * (size_t)c.count * nv);
    if (MPI_Send(m->buf, 2 + c.count * nv, MPI_DOUBLE, r, TAG_WORK, MPI_COMM_WORLD) != MPI_SUCCESS)
        return -1;
    m->run[r] = c;
    return 0;
}

/* A result message: [start, count, busy s, then per design status, f, g]. */
static int receive(opt_mpi_t *m, int r, double *f, double *g, int *st)
{
    int nf = m->prob.nobj, nc = m->prob.ncon, len;
    MPI_Status s;
    if (MPI_Probe(r, TAG_RESULT, MPI_COMM_WORLD, &s) != MPI_SUCCESS ||
        MPI_Get_count(&s, MPI_DOUBLE, &len) != MPI_SUCCESS || len < 3 ||
        opt_mpi_ensure_buf(m, (size_t)len) ||
        MPI_Recv(m->buf, len, MPI_DOUBLE, r, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
            MPI_SUCCESS)
        return -1;
    int start = (int)m->buf[0], count = (int)m->buf[1];
    if (start != m->run[r].start || count != m->run[r].count || len != 3 + count * (1 + nf + nc))
        return -1;
    const double *p = m->buf + 3;
    for (int i = start; i < start + count; i++) {
        st[i] = (int)*p++;
        memcpy(f + (size_t)i * nf, p, sizeof(double) * nf);
        p += nf;
        if (nc)
            memcpy(g + (size_t)i * nc, p, sizeof(double) * nc);
        p += nc;
    }
    m->busy[r] += m->buf[2];
    m->designs[r] += count;
    m->run[r].count = 0;
    return 0;
}

void opt_mpi_nap(long ns)
{
    struct timespec t = {0, ns};
    nanosleep(&t, NULL);
}

/* One batch on rank 0.  The main thread talks to the ranks (MPI is used
 * from it only: MPI_THREAD_FUNNELED); a second thread evaluates rank 0's own
 * chunks on its pool meanwhile, so a long design there never delays the
 * hand-out to the others.  lock guards the hand-out (next, the queue). */
typedef struct {
    opt_mpi_t *m;
    opt_pool_t *pool;
    int n, size; /* designs; chunk designs per thread */
    const double *x;
    double *f, *g;
    int *st;
    atomic_int *cancel;
    int next;
    pthread_mutex_t lock;
    atomic_int own_done;
} batch_t;

static int take_locked(batch_t *b, int size, chunk_t *c)
{
    pthread_mutex_lock(&b->lock);
    int ok = take(b->m, &b->next, b->n, size, c);
    pthread_mutex_unlock(&b->lock);
    return ok;
}

static void drop_locked(batch_t *b, int r)
{
    pthread_mutex_lock(&b->lock);
    drop(b->m, r);
    pthread_mutex_unlock(&b->lock);
}

static int cancelled(const batch_t *b)
{
    return b->cancel && atomic_load(b->cancel);
}

/* Under ULFM (mpi_fault.c) the ranks Open MPI knows failed, at most every
 * OPT_MPI_FAILED_EVERY_S: into failed[], 1 when there is one. */
#define OPT_MPI_FAILED_EVERY_S 0.2
static int known_failed(opt_mpi_t *m, double now, unsigned char *failed)
{
    if (now - m->failed_checked < OPT_MPI_FAILED_EVERY_S)
        return 0;
    m->failed_checked = now;
    return opt_mpi_failed_ranks(m, failed) > 0;
}

/* Hand chunks to idle ranks, drop a rank past its deadline or failed; 1
 * while any rank has a chunk. */
static int dispatch(batch_t *b, double now)
{
    opt_mpi_t *m = b->m;
    int busy = 0, failed = known_failed(m, now, m->failed);
    for (int r = 1; r < m->size; r++) {
        chunk_t c;
        if (m->run[r].count > 0 && now - m->sent[r] > deadline(m))
            drop_locked(b, r); /* dead or hung: its chunk goes to the others */
        else if (failed && m->failed[r] && (m->threads[r] > 0 || m->run[r].count > 0))
            drop_locked(b, r); /* dead, said ULFM: at once, not at the deadline */
        if (m->threads[r] > 0 && m->run[r].count == 0 && !cancelled(b) &&
            take_locked(b, b->size * m->threads[r], &c)) {
            m->sent[r] = now;
            if (send_chunk(m, r, b->x, c)) {
                m->run[r] = c;
                drop_locked(b, r);
            }
        }
        busy |= m->run[r].count > 0;
    }
    return busy;
}

static int any_cancelled(const int *st, chunk_t c)
{
    for (int i = c.start; i < c.start + c.count; i++)
        if (st[i] == OPT_CANCELLED)
            return 1;
    return 0;
}

/* Collect what has arrived; 1 when something did. */
static int collect(batch_t *b, double now)
{
    opt_mpi_t *m = b->m;
    int got = 0;
    for (;;) {
        int flag = 0;
        MPI_Status s;
        if (MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &s) != MPI_SUCCESS ||
            !flag)
            return got;
        int r = s.MPI_SOURCE, len = 0;
        got = 1;
        if (r > 0 && r < m->size && m->run[r].count > 0) {
            chunk_t c = m->run[r];
            if (receive(m, r, b->f, b->g, b->st))
                drop_locked(b, r);
            else if (!cancelled(b) && any_cancelled(b->st, c)) {
                /* that rank alone was signalled: it is leaving; its chunk is not */
                m->run[r] = c;
                drop_locked(b, r);
            } else if (now - m->sent[r] > m->slowest)
                m->slowest = now - m->sent[r];
            continue;
        }
        /* from a rank already dropped: its chunk went elsewhere */
        MPI_Get_count(&s, MPI_DOUBLE, &len);
        if (opt_mpi_ensure_buf(m, (size_t)len + 1) ||
            MPI_Recv(m->buf, len, MPI_DOUBLE, r, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE))
            return got;
    }
}

/* One of rank 0's own chunks (its thread count of designs: the end of a
 * batch stays short); 0 when none is left. */
static int own_step(batch_t *b)
{
    opt_mpi_t *m = b->m;
    int t = opt_pool_threads(b->pool), nv = m->prob.nvar, nf = m->prob.nobj, nc = m->prob.ncon;
    chunk_t c;
    if (!take_locked(b, t, &c))
        return 0;
    double t0 = MPI_Wtime();
    opt_pool_evaluate_local(b->pool, &m->prob, c.count, b->x + (size_t)c.start * nv,
                            b->f + (size_t)c.start * nf, nc ? b->g + (size_t)c.start * nc : NULL,
                            b->st + c.start, b->cancel);
    m->busy[0] += MPI_Wtime() - t0;
    m->designs[0] += c.count;
    return 1;
}

static void *evaluate_own(void *arg)
{
    batch_t *b = arg;
    while (own_step(b))
        ;
    atomic_store(&b->own_done, 1);
    return NULL;
}

static int start_own(batch_t *b, pthread_t *th)
{
    sigset_t block, old;
    sigfillset(&block); /* signals stay with the main thread */
    pthread_sigmask(SIG_BLOCK, &block, &old);
    int rc = pthread_create(th, NULL, evaluate_own, b);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return rc;
}

/* The batch over the ranks: chunks to whoever is idle, rank 0's own on its
 * second thread, the lost ones handed out again. */
static void run_batch(opt_mpi_t *m, opt_pool_t *pool, int n, const double *x, double *f, double *g,
                      int *st, atomic_int *cancel)
{
    int threads = 0;
    for (int r = 0; r < m->size; r++)
        threads += m->threads[r];
    int size = n / (CHUNKS_PER_RANK * (threads > 0 ? threads : 1));
    batch_t b = {.m = m,
                 .pool = pool,
                 .n = n,
                 .size = size < 1 ? 1 : size,
                 .x = x,
                 .f = f,
                 .g = g,
                 .st = st,
                 .cancel = cancel};
    pthread_mutex_init(&b.lock, NULL);
    pthread_t own;
    int threaded = start_own(&b, &own) == 0;
    long wait = 20000;
    for (;;) {
        double now = MPI_Wtime();
        int busy = dispatch(&b, now);
        int got = collect(&b, now);
        /* without the second thread, or after it ended (a dropped rank's chunk
         * came back): the main thread evaluates between messages */
        if ((!threaded || atomic_load(&b.own_done)) && own_step(&b))
            continue;
        if (got) {
            wait = 20000;
            continue;
        }
        pthread_mutex_lock(&b.lock);
        int left = m->nqueue > 0 || b.next < n;
        pthread_mutex_unlock(&b.lock);
        if (!busy && !left && (!threaded || atomic_load(&b.own_done)))
            break;
        opt_mpi_nap(wait); /* waiting for other ranks: back off up to 0.5 ms */
        wait = wait < 500000 ? 2 * wait : 500000;
    }
    if (threaded)
        pthread_join(own, NULL);
    for (int i = b.next; i < n; i++)
        st[i] = OPT_CANCELLED; /* never handed out: a cancel stopped the hand-out */
    for (int q = 0; q < m->nqueue; q++)
        for (int i = m->queue[q].start; i < m->queue[q].start + m->queue[q].count; i++)
            st[i] = OPT_CANCELLED;
    m->nqueue = 0;
    pthread_mutex_destroy(&b.lock);
}

/* The screen of design i (opt_pool_for's job). */
typedef struct {
    const opt_problem_t *prob;
    const double *x;
    double *f, *g;
    int *st;
    unsigned char *decided;
} screen_job_t;

static void screen_one(void *arg, int worker, long i)
{
    const screen_job_t *j = arg;
    const opt_problem_t *p = j->prob;
    j->decided[i] = (unsigned char)p->screen(
        p->ctx, worker, j->x + (size_t)i * p->nvar, j->f + (size_t)i * p->nobj,
        p->ncon ? j->g + (size_t)i * p->ncon : NULL, &j->st[i]);
}

/* Cost-aware hand-out (issue 22 item 4): the batch screened on rank 0's pool
 * first; only the designs the screen leaves travel, packed, in chunks sized
 * for their number (one at a time when few: a generation of 40 designs of
 * which 5 need the rig went out in chunks of 5, and ranks idled 22-27 %).
 * 0 when it could not pack them (out of memory): the batch then goes out
 * whole, with the same results. */
static int screened_batch(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *p, int n,
                          const double *x, double *f, double *g, int *st, atomic_int *cancel)
{
    int nv = p->nvar, nf = p->nobj, nc = p->ncon;
    unsigned char *decided = calloc((size_t)n, 1);
    if (!decided)
        return 0;
    screen_job_t j = {p, x, f, g, st, decided};
    double t0 = MPI_Wtime();
    opt_pool_for(pool, n, screen_one, &j);
    int k = 0;
    for (int i = 0; i < n; i++)
        k += !decided[i];
    m->busy[0] += MPI_Wtime() - t0; /* the screened designs are rank 0's */
    m->designs[0] += n - k;
    int *at = malloc(sizeof *at * (size_t)(k + 1));
    double *xs = malloc(sizeof *xs * (size_t)(k * nv + 1));
    double *fs = malloc(sizeof *fs * (size_t)(k * nf + 1));
    double *gs = malloc(sizeof *gs * (size_t)(k * nc + 1));
    int *ss = malloc(sizeof *ss * (size_t)(k + 1));
    int ok = at && xs && fs && gs && ss;
    if (ok && k > 0) {
        for (int i = 0, q = 0; i < n; i++)
            if (!decided[i])
                at[q++] = i;
        for (int q = 0; q < k; q++)
            memcpy(xs + (size_t)q * nv, x + (size_t)at[q] * nv, sizeof *xs * (size_t)nv);
        run_batch(m, pool, k, xs, fs, nc ? gs : NULL, ss, cancel);
        for (int q = 0; q < k; q++) {
            memcpy(f + (size_t)at[q] * nf, fs + (size_t)q * nf, sizeof *fs * (size_t)nf);
            if (nc)
                memcpy(g + (size_t)at[q] * nc, gs + (size_t)q * nc, sizeof *gs * (size_t)nc);
            st[at[q]] = ss[q];
        }
    }
    free(decided);
    free(at);
    free(xs);
    free(fs);
    free(gs);
    free(ss);
    return ok;
}

static int backend(void *ctx, opt_pool_t *pool, const opt_problem_t *prob, int n, const double *x,
                   double *f, double *g, int *st, atomic_int *cancel)
{
    opt_mpi_t *m = ctx;
    if (!same_problem(prob, &m->prob))
        return 0;
    if (!prob->screen || !screened_batch(m, pool, prob, n, x, f, g, st, cancel))
        run_batch(m, pool, n, x, f, g, st, cancel);
    return 1;
}

int opt_mpi_attach(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, err_t *e)
{
    if (!m || m->rank != 0)
        return SO_OK;
    m->prob = *prob;
    m->threads[0] = opt_pool_threads(pool);
    int rc = gather_hellos(m, e);
    if (rc)
        return rc;
    m->attached = 1;
    m->t0 = MPI_Wtime();
    opt_pool_set_backend(pool, backend, m);
    return SO_OK;
}

int opt_mpi_alive(const opt_mpi_t *m)
{
    int n = 0;
    for (int r = 0; m && r < m->size; r++)
        n += m->threads[r] > 0;
    return m ? n : 1;
}

long opt_mpi_designs(const opt_mpi_t *m, int r)
{
    return m && r >= 0 && r < m->size ? m->designs[r] : 0;
}

double opt_mpi_busy(const opt_mpi_t *m, int r)
{
    if (!m || r < 0 || r >= m->size || !m->attached)
        return 0;
    double wall = MPI_Wtime() - m->t0;
    return wall > 0 ? m->busy[r] / wall : 0;
}

int opt_mpi_rank_alive(const opt_mpi_t *m, int r)
{
    return m && r >= 0 && r < m->size ? m->threads[r] > 0 : r == 0;
}

int opt_mpi_lost(opt_mpi_t *m)
{
    if (!m)
        return -1;
    int r = m->lost;
    m->lost = -1;
    return r;
}
