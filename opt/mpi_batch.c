/* mpi_batch — one batch on rank 0 (the pool's backend, mpi_impl.h): the
 * hand-out of chunks to the ranks, rank 0's own share on a second thread,
 * the ranks dropped on the way; and, when the problem screens, the screen
 * on rank 0 feeding the hand-out as it goes. */
#include <mpi.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

/* How long a chunk of problem id may take before its rank counts as lost
 * (each problem its own: a long-record chunk takes 16 short ones' time). */
static double deadline(const opt_mpi_t *m, int id)
{
    double s = m->slowest[id];
    return 10 * s > m->timeout ? 10 * s : m->timeout;
}

static int same_problem(const opt_problem_t *a, const opt_problem_t *b)
{
    return a->eval == b->eval && a->ctx == b->ctx && a->nvar == b->nvar && a->nobj == b->nobj &&
           a->ncon == b->ncon && a->aux_put == b->aux_put;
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

/* Chunk c of problem id (x: its designs) to rank r (mpi_impl.h's layout). */
static int send_chunk(opt_mpi_t *m, int r, int id, const double *x, chunk_t c)
{
    int nv = m->probs[id].nvar;
    if (opt_mpi_ensure_buf(m, OPT_MPI_WORK_HEAD + (size_t)c.count * nv))
        return -1;
    m->buf[0] = c.start;
    m->buf[1] = c.count;
    m->buf[2] = id;
    memcpy(m->buf + OPT_MPI_WORK_HEAD, x + (size_t)c.start * nv,
           sizeof(double) * (size_t)c.count * nv);
    if (MPI_Send(m->buf, OPT_MPI_WORK_HEAD + c.count * nv, MPI_DOUBLE, r, TAG_WORK,
                 MPI_COMM_WORLD) != MPI_SUCCESS)
        return -1;
    m->run[r] = c;
    return 0;
}

/* Whether the message m->buf[0 .. len) is a result for chunk c of a problem
 * with nf objectives and nc constraints: every field in range, before any is
 * used (a malformed message must leave nothing behind: a record it kept
 * would stay, the first one of a design does). */
static int result_fits(const double *buf, int len, chunk_t c, int nf, int nc)
{
    if (len < OPT_MPI_RESULT_HEAD || buf[0] != c.start || buf[1] != c.count)
        return 0;
    const double *p = buf + OPT_MPI_RESULT_HEAD, *end = buf + len;
    for (int i = 0; i < c.count; i++) {
        if (end - p < 2 + nf + nc)
            return 0;
        double na = p[1 + nf + nc];
        if (!(na >= 0 && na <= end - p - (2 + nf + nc)))
            return 0;
        p += 2 + nf + nc + (long)na;
    }
    return p == end;
}

/* Rank r's result message (mpi_impl.h's layout) for its chunk of problem
 * p (x: the batch's designs) into f, g, st; each evaluated design's side
 * result to p->aux_put (one it could not keep: OPT_EVAL_NOMEM; a cancelled
 * design has none, nor one that rank had no memory for: remote_nomem[i] 1,
 * it is run again here).  -1 for a message that
 * does not fit the chunk. */
static int receive(opt_mpi_t *m, int r, const opt_problem_t *pr, const double *x, double *f,
                   double *g, int *st, unsigned char *remote_nomem)
{
    int nv = pr->nvar, nf = pr->nobj, nc = pr->ncon, len;
    MPI_Status s;
    if (MPI_Probe(r, TAG_RESULT, MPI_COMM_WORLD, &s) != MPI_SUCCESS ||
        MPI_Get_count(&s, MPI_DOUBLE, &len) != MPI_SUCCESS || len < OPT_MPI_RESULT_HEAD ||
        opt_mpi_ensure_buf(m, (size_t)len) ||
        MPI_Recv(m->buf, len, MPI_DOUBLE, r, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
            MPI_SUCCESS ||
        !result_fits(m->buf, len, m->run[r], nf, nc))
        return -1;
    int start = m->run[r].start, count = m->run[r].count;
    const double *p = m->buf + OPT_MPI_RESULT_HEAD;
    for (int i = start; i < start + count; i++) {
        st[i] = (int)*p++;
        memcpy(f + (size_t)i * nf, p, sizeof(double) * nf);
        p += nf;
        if (nc)
            memcpy(g + (size_t)i * nc, p, sizeof(double) * nc);
        p += nc;
        int na = (int)*p++;
        if (remote_nomem) /* that rank's memory, not this one's */
            remote_nomem[i] = st[i] == OPT_EVAL_NOMEM;
        if (st[i] != OPT_CANCELLED && st[i] != OPT_EVAL_NOMEM && pr->aux_put &&
            pr->aux_put(pr->ctx, x + (size_t)i * nv, p, na))
            st[i] = OPT_EVAL_NOMEM; /* its record is lost: no verdict */
        p += na;
    }
    m->busy[r] += m->buf[2];
    m->designs[r] += count;
    m->run[r].count = 0;
    return 0;
}

/* The screen of a screened batch (issue 22 item 4): the batch as it came
 * (x, f, g, st: the screen's results go there), and the designs the screen
 * leaves, packed as it finds them into the batch's own x. */
typedef struct {
    const opt_problem_t *p;
    int n;           /* the batch's designs */
    const double *x; /* n designs */
    double *f, *g;   /* the screen's results, at the design's index */
    int *st;
    int *at;    /* packed design q is the batch's design at[q] */
    double *xs; /* the packed designs (the hand-out's x) */
    unsigned char *decided;
    int done; /* designs screened so far (under the batch's lock) */
} screen_t;

/* One batch on rank 0.  The main thread talks to the ranks (MPI is used
 * from it only: MPI_THREAD_FUNNELED); a second thread evaluates rank 0's own
 * chunks on its pool meanwhile, so a long design there never delays the
 * hand-out to the others.  lock guards the hand-out (next, ready, idle, the
 * queue, the screen's count, and the ranks a drop changes: run, threads,
 * gone). */
typedef struct {
    opt_mpi_t *m;
    opt_pool_t *pool;
    int id;                 /* the problem's, m->probs[id] */
    const opt_problem_t *p; /* the problem */
    int n;                  /* designs to hand out, at most */
    int ready;   /* of them, those that can go: n, or as many as the screen left so far */
    int size;    /* designs per thread of a chunk; 0: from what is left (guided) */
    int threads; /* all ranks' */
    const double *x;
    double *f, *g;
    int *st;
    atomic_int *cancel;
    screen_t *screen; /* NULL: the designs are all there */
    int idle;         /* serving ranks the last hand-out left without a chunk */
    int next;
    /* designs a serving rank returned OPT_EVAL_NOMEM, run on rank 0 (NULL: no
     * room for the list, they stay so); remote_nomem: receive's marks;
     * refused: per rank, it returned one, so it gets no more of this batch
     * (a rank that cannot open a problem's record fails at once, and would
     * take every chunk) */
    int *retry, nretry;
    unsigned char *remote_nomem, *refused;
    pthread_mutex_t lock;
    atomic_int own_done;
} batch_t;

/* The next chunk for a rank of t threads: a re-queued one first; else at
 * most t x size designs, or, sized from what is left, a 1/CHUNKS_PER_RANK
 * share per thread (guided self-scheduling: big chunks first, one design at
 * a time at the end and while the screen is still finding them); own (rank
 * 0's second thread): t designs, since nothing can take its chunk back. */
static int take_locked(batch_t *b, int t, int own, chunk_t *c)
{
    opt_mpi_t *m = b->m;
    int ok = 1;
    pthread_mutex_lock(&b->lock);
    if (m->nqueue > 0)
        *c = m->queue[--m->nqueue];
    else if (b->next >= b->ready)
        ok = 0;
    else {
        int left = b->ready - b->next;
        int size = own           ? 1 /* rank 0's own: t designs, the end of a batch stays short */
                   : b->size > 0 ? b->size
                                 : left / (CHUNKS_PER_RANK * b->threads);
        int count = (size < 1 ? 1 : size) * t;
        c->start = b->next;
        c->count = count < left ? count : left;
        b->next += c->count;
    }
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

/* Rank r returned a design out of memory in this batch: no more for it. */
static int refused(const batch_t *b, int r)
{
    return b->refused && b->refused[r];
}

/* 1 while the screen has designs left (or there is none: 0). */
static int screening(batch_t *b)
{
    if (!b->screen)
        return 0;
    pthread_mutex_lock(&b->lock);
    int left = b->screen->done < b->screen->n;
    pthread_mutex_unlock(&b->lock);
    return left;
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
 * while any rank has a chunk (*sent: 1 when one went out). */
static int dispatch(batch_t *b, double now, int *sent)
{
    opt_mpi_t *m = b->m;
    int busy = 0, idle = 0, failed = known_failed(m, now, m->failed);
    *sent = 0;
    for (int r = 1; r < m->size; r++) {
        chunk_t c;
        if (m->run[r].count > 0 && now - m->sent[r] > deadline(m, b->id))
            drop_locked(b, r); /* dead or hung: its chunk goes to the others */
        else if (failed && m->failed[r] && (m->threads[r] > 0 || m->run[r].count > 0))
            drop_locked(b, r); /* dead, said ULFM: at once, not at the deadline */
        if (m->threads[r] > 0 && m->run[r].count == 0 && !cancelled(b) && !refused(b, r) &&
            take_locked(b, m->threads[r], 0, &c)) {
            m->sent[r] = now;
            *sent = 1;
            if (send_chunk(m, r, b->id, b->x, c)) {
                m->run[r] = c;
                drop_locked(b, r);
            }
        }
        busy |= m->run[r].count > 0;
        idle += m->threads[r] > 0 && m->run[r].count == 0 && !cancelled(b) && !refused(b, r);
    }
    pthread_mutex_lock(&b->lock);
    b->idle = idle;
    pthread_mutex_unlock(&b->lock);
    return busy;
}

static int any_cancelled(const int *st, chunk_t c)
{
    for (int i = c.start; i < c.start + c.count; i++)
        if (st[i] == OPT_CANCELLED)
            return 1;
    return 0;
}

/* What of chunk c a rank signalled alone did not carry out: from its first
 * cancelled design on, when each design after it is cancelled too (a pool
 * starts designs in order, so a cancel leaves a tail); else, a design
 * evaluated after a cancelled one, the whole chunk. */
static chunk_t not_carried_out(const int *st, chunk_t c)
{
    int i = c.start, end = c.start + c.count;
    while (i < end && st[i] != OPT_CANCELLED)
        i++;
    for (int j = i; j < end; j++)
        if (st[j] != OPT_CANCELLED)
            return c;
    return (chunk_t){i, end - i};
}

/* The designs of chunk c that came back OPT_EVAL_NOMEM: that rank could not
 * carry them out (no verdict on the design, and its memory is not rank
 * 0's), so rank 0's own thread runs them; one that fails there too stays
 * so (the run stops with its error, as threaded).  Main thread (rank r's
 * count is its). */
static void retry_nomem(batch_t *b, int r, chunk_t c)
{
    pthread_mutex_lock(&b->lock);
    for (int i = c.start; b->retry && i < c.start + c.count; i++)
        if (b->remote_nomem[i] && b->st[i] == OPT_EVAL_NOMEM && b->nretry < b->n) {
            b->retry[b->nretry++] = i;
            b->m->designs[r]--; /* rank 0's, once it has run it */
            b->refused[r] = 1;
        }
    pthread_mutex_unlock(&b->lock);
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
            if (receive(m, r, b->p, b->x, b->f, b->g, b->st, b->remote_nomem))
                drop_locked(b, r);
            else if (!cancelled(b) && any_cancelled(b->st, c)) {
                /* that rank alone was signalled: it is leaving; what it did
                 * not carry out goes to the others, what it did stays (run
                 * again, its side result and progress came twice) */
                chunk_t rest = not_carried_out(b->st, c);
                retry_nomem(b, r, (chunk_t){c.start, rest.start - c.start});
                m->designs[r] -= rest.count;
                m->run[r] = rest;
                drop_locked(b, r);
            } else {
                if (now - m->sent[r] > m->slowest[b->id])
                    m->slowest[b->id] = now - m->sent[r];
                retry_nomem(b, r, c);
            }
            continue;
        }
        /* from a rank already dropped: its chunk went elsewhere */
        MPI_Get_count(&s, MPI_DOUBLE, &len);
        if (opt_mpi_ensure_buf(m, (size_t)len + 1) ||
            MPI_Recv(m->buf, len, MPI_DOUBLE, r, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE))
            return got;
    }
}

/* The screen of design i0 + i (opt_pool_for's job). */
typedef struct {
    screen_t *s;
    int i0;
} screen_job_t;

static void screen_one(void *arg, int worker, long i)
{
    const screen_job_t *j = arg;
    const screen_t *s = j->s;
    const opt_problem_t *p = s->p;
    long k = j->i0 + i;
    s->decided[k] = (unsigned char)p->screen(
        p->ctx, worker, s->x + (size_t)k * p->nvar, s->f + (size_t)k * p->nobj,
        p->ncon ? s->g + (size_t)k * p->ncon : NULL, &s->st[k]);
}

/* Screen the next few designs (two per thread of rank 0's pool: what the
 * screen leaves reaches the other ranks within a couple of screens, which
 * is what keeps them busy while rank 0 screens the rest); the ones left
 * are packed and made ready for the hand-out. */
static void screen_step(batch_t *b)
{
    screen_t *s = b->screen;
    opt_mpi_t *m = b->m;
    int nv = s->p->nvar, i0 = s->done, t = opt_pool_threads(b->pool);
    int count = s->n - i0 < 2 * t ? s->n - i0 : 2 * t;
    screen_job_t j = {s, i0};
    double t0 = MPI_Wtime();
    opt_pool_for(b->pool, count, screen_one, &j);
    m->busy[0] += MPI_Wtime() - t0; /* the screened designs are rank 0's */
    pthread_mutex_lock(&b->lock);
    for (int i = i0; i < i0 + count; i++) {
        if (s->decided[i]) {
            m->designs[0]++;
            continue;
        }
        s->at[b->ready] = i;
        memcpy(s->xs + (size_t)b->ready * nv, s->x + (size_t)i * nv, sizeof *s->xs * (size_t)nv);
        b->ready++;
    }
    s->done = i0 + count;
    pthread_mutex_unlock(&b->lock);
}

/* 1 when the designs ready are no more than the serving ranks idle: they
 * are theirs (the main thread hands them out within a nap), rank 0 waits. */
static int leave_to_idle(batch_t *b)
{
    pthread_mutex_lock(&b->lock);
    int leave = b->m->nqueue == 0 && b->next < b->ready && b->ready - b->next <= b->idle;
    pthread_mutex_unlock(&b->lock);
    return leave;
}

/* One step of rank 0's own: a few designs screened while the screen has
 * some left, else one chunk (its thread count of designs: the end of a
 * batch stays short) unless the idle serving ranks are owed all there is;
 * 0 when none is left. */
static int own_step(batch_t *b)
{
    opt_mpi_t *m = b->m;
    int t = opt_pool_threads(b->pool), nv = b->p->nvar, nf = b->p->nobj, nc = b->p->ncon;
    chunk_t c;
    pthread_mutex_lock(&b->lock);
    int again = b->nretry > 0 && !cancelled(b) ? b->retry[--b->nretry] : -1;
    pthread_mutex_unlock(&b->lock);
    if (again >= 0) { /* a serving rank's out-of-memory design: here, once */
        double t0 = MPI_Wtime();
        opt_pool_evaluate_local(b->pool, b->p, 1, b->x + (size_t)again * nv,
                                b->f + (size_t)again * nf, nc ? b->g + (size_t)again * nc : NULL,
                                b->st + again, b->cancel);
        m->busy[0] += MPI_Wtime() - t0;
        m->designs[0]++;
        m->retried++;
        return 1;
    }
    if (screening(b)) {
        screen_step(b);
        return 1;
    }
    if (leave_to_idle(b)) {
        opt_mpi_nap(OPT_MPI_NAP_FIRST_NS);
        return 1;
    }
    if (!take_locked(b, t, 1, &c))
        return 0;
    double t0 = MPI_Wtime();
    opt_pool_evaluate_local(b->pool, b->p, c.count, b->x + (size_t)c.start * nv,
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
static void run_batch(batch_t *b)
{
    opt_mpi_t *m = b->m;
    b->threads = 0;
    for (int r = 0; r < m->size; r++)
        b->threads += m->threads[r];
    if (b->threads < 1)
        b->threads = 1;
    b->idle = 0; /* every rank taking part is idle as a batch begins: theirs first */
    for (int r = 1; r < m->size; r++)
        b->idle += m->threads[r] > 0 && m->run[r].count == 0;
    b->retry = malloc(sizeof *b->retry * (size_t)(b->n > 0 ? b->n : 1));
    b->remote_nomem = calloc((size_t)(b->n > 0 ? b->n : 1), 1);
    b->refused = calloc((size_t)m->size, 1);
    if (!b->retry || !b->remote_nomem || !b->refused) { /* no retries: they stay out of memory */
        free(b->retry);
        free(b->remote_nomem);
        free(b->refused);
        b->retry = NULL;
        b->remote_nomem = NULL;
        b->refused = NULL;
    }
    b->nretry = 0;
    pthread_mutex_init(&b->lock, NULL);
    atomic_init(&b->own_done, 0);
    pthread_t own;
    int threaded = start_own(b, &own) == 0;
    long nap = 0;
    double since = MPI_Wtime(); /* the wait began: the last message in or out */
    for (;;) {
        double now = MPI_Wtime();
        /* collect first: a result that waited while this thread evaluated
         * (rank 0's leftovers) must not count against its rank's deadline */
        int got = collect(b, now);
        int sent, busy = dispatch(b, now, &sent);
        /* without the second thread, or after it ended (a dropped rank's chunk
         * came back): the main thread screens and evaluates between messages */
        if ((!threaded || atomic_load(&b->own_done)) && own_step(b))
            continue;
        if (got || sent) {
            nap = 0;
            since = now;
            if (got)
                continue;
        }
        pthread_mutex_lock(&b->lock);
        int left = m->nqueue > 0 || b->next < b->ready || (b->nretry > 0 && !cancelled(b));
        pthread_mutex_unlock(&b->lock);
        left |= screening(b);
        if (!busy && !left && (!threaded || atomic_load(&b->own_done)))
            break;
        nap = opt_mpi_nap_next(nap, now - since); /* waiting for the ranks or the screen */
        opt_mpi_nap(nap);
    }
    if (threaded)
        pthread_join(own, NULL);
    for (int i = b->next; i < b->ready; i++)
        b->st[i] = OPT_CANCELLED; /* never handed out: a cancel stopped the hand-out */
    for (int q = 0; q < b->nretry; q++)
        b->st[b->retry[q]] = OPT_CANCELLED; /* not run again: a cancel came first */
    b->nretry = 0;
    for (int q = 0; q < m->nqueue; q++)
        for (int i = m->queue[q].start; i < m->queue[q].start + m->queue[q].count; i++)
            b->st[i] = OPT_CANCELLED;
    m->nqueue = 0;
    free(b->retry);
    free(b->remote_nomem);
    free(b->refused);
    pthread_mutex_destroy(&b->lock);
}

/* Cost-aware hand-out (issue 22 item 4): the batch is screened on rank 0's
 * pool, and what the screen leaves travels, packed, one design at a time
 * while it is found (a generation of 40 designs of which 5 need the rig
 * went out in chunks of 5, and ranks idled 22-27 %; screened whole first,
 * the other ranks waited out the screen: 2 ranks 0.91 of 2 threads).
 * 0 when it could not pack them (out of memory): the batch then goes out
 * whole, with the same results. */
static int screened_batch(opt_mpi_t *m, opt_pool_t *pool, int id, int n, const double *x, double *f,
                          double *g, int *st, atomic_int *cancel)
{
    const opt_problem_t *p = &m->probs[id];
    int nv = p->nvar, nf = p->nobj, nc = p->ncon;
    screen_t s = {.p = p, .n = n, .x = x, .f = f, .g = g, .st = st};
    s.decided = calloc((size_t)n + 1, 1);
    s.at = malloc(sizeof *s.at * ((size_t)n + 1));
    s.xs = malloc(sizeof *s.xs * ((size_t)n * nv + 1));
    double *fs = malloc(sizeof *fs * ((size_t)n * nf + 1));
    double *gs = malloc(sizeof *gs * ((size_t)n * nc + 1));
    int *ss = malloc(sizeof *ss * ((size_t)n + 1));
    int ok = s.decided && s.at && s.xs && fs && gs && ss;
    if (ok) {
        batch_t b = {.m = m,
                     .pool = pool,
                     .id = id,
                     .p = p,
                     .n = n,
                     .x = s.xs,
                     .f = fs,
                     .g = nc ? gs : NULL,
                     .st = ss,
                     .cancel = cancel,
                     .screen = &s};
        run_batch(&b);
        for (int q = 0; q < b.ready; q++) {
            memcpy(f + (size_t)s.at[q] * nf, fs + (size_t)q * nf, sizeof *fs * (size_t)nf);
            if (nc)
                memcpy(g + (size_t)s.at[q] * nc, gs + (size_t)q * nc, sizeof *gs * (size_t)nc);
            st[s.at[q]] = ss[q];
        }
    }
    free(s.decided);
    free(s.at);
    free(s.xs);
    free(fs);
    free(gs);
    free(ss);
    return ok;
}

int opt_mpi_backend(void *ctx, opt_pool_t *pool, const opt_problem_t *prob, int n, const double *x,
                    double *f, double *g, int *st, atomic_int *cancel)
{
    opt_mpi_t *m = ctx;
    int id = 0;
    while (id < OPT_MPI_MAX_PROBLEMS && !(m->served[id] && same_problem(prob, &m->probs[id])))
        id++;
    if (id == OPT_MPI_MAX_PROBLEMS)
        return 0;
    if (prob->screen && screened_batch(m, pool, id, n, x, f, g, st, cancel))
        return 1;
    int threads = 0;
    for (int r = 0; r < m->size; r++)
        threads += m->threads[r];
    int size = n / (CHUNKS_PER_RANK * (threads > 0 ? threads : 1));
    batch_t b = {.m = m,
                 .pool = pool,
                 .id = id,
                 .p = &m->probs[id],
                 .n = n,
                 .ready = n,
                 .size = size < 1 ? 1 : size,
                 .x = x,
                 .f = f,
                 .g = g,
                 .st = st,
                 .cancel = cancel};
    run_batch(&b);
    return 1;
}
