/* mpi_pool — the MPI batch backend (mpi_pool.h): set-up and tear-down, the
 * greetings and what rank 0 reports; a batch's hand-out on rank 0 is in
 * mpi_batch.c, the serving ranks' loop in mpi_serve.c. */
#include "mpi_pool.h"

#include <inttypes.h>
#include <mpi.h>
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
    m->differs = calloc((size_t)m->size, 1);
    m->timeout = OPT_MPI_TIMEOUT_S;
    if (!m->threads || !m->designs || !m->busy || !m->run || !m->queue || !m->sent || !m->failed ||
        !m->gone || !m->differs) {
        int size = m->size;
        opt_mpi_free(m);
        return err_set(e, SO_ERR_RUN, "MPI: out of memory for %d ranks", size);
    }
    *out = m;
    return SO_OK;
}

/* Rank 0: each rank's greeting (mpi_impl.h's layout: its thread count, 0
 * when its set-up failed, and its signature) into m->threads and
 * m->differs.  A rank silent for max(timeout, 30 s) — dead before it could
 * greet, under mpirun --enable-recovery — is left out, not waited for. */
static int gather_hellos(opt_mpi_t *m, err_t *e)
{
    int n = m->size;
    if (!m->threads || !m->gone || !m->differs) /* opt_mpi_create ran out of memory */
        return err_set(e, SO_ERR_RUN, "MPI: out of memory for %d ranks", n);
    MPI_Request *req = calloc((size_t)n, sizeof *req);
    double *hello = calloc((size_t)n * OPT_MPI_HELLO_LEN, sizeof *hello);
    if (!req || !hello) {
        free(req);
        free(hello);
        return err_set(e, SO_ERR_RUN, "MPI: out of memory greeting %d ranks", n);
    }
    LSAN_OFF(); /* the first message from each rank: Open MPI sets up its links */
    for (int r = 1; r < n; r++)
        if (MPI_Irecv(&hello[r * OPT_MPI_HELLO_LEN], OPT_MPI_HELLO_LEN, MPI_DOUBLE, r, TAG_HELLO,
                      MPI_COMM_WORLD, &req[r]))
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
        double *h = &hello[r * OPT_MPI_HELLO_LEN];
        if (req[r] != MPI_REQUEST_NULL) { /* never greeted */
            MPI_Cancel(&req[r]);
            MPI_Request_free(&req[r]);
            h[0] = 0;
            m->lost = r;
            m->dropped++;
            m->gone[r] = 1;
        }
        m->threads[r] = h[0] > 0 ? (int)h[0] : 0;
        /* a greeting of one double (a build before the signature) leaves
         * the halves 0: it differs from any signature but 0 */
        m->differs[r] = m->threads[r] > 0 && (h[1] != opt_mpi_sig_half(m->signature, 1) ||
                                              h[2] != opt_mpi_sig_half(m->signature, 0));
    }
    LSAN_ON();
    m->greeted = 1;
    free(req);
    free(hello);
    return SO_OK;
}

/* Rank 0 before MPI_Finalize: the greetings of a run that never attached
 * (its set-up failed), then the stop to every rank. */
static void stop_workers(opt_mpi_t *m)
{
    if (!m->greeted)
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
    free(m->differs);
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

void opt_mpi_set_signature(opt_mpi_t *m, uint64_t sig)
{
    if (m)
        m->signature = sig;
}

int opt_mpi_differs(const opt_mpi_t *m, int r)
{
    return m && m->rank == 0 && m->greeted && r > 0 && r < m->size ? m->differs[r] : 0;
}

void opt_mpi_set_timeout(opt_mpi_t *m, double seconds)
{
    if (m && seconds > 0)
        m->timeout = seconds;
}

void opt_mpi_nap(long ns)
{
    struct timespec t = {0, ns};
    nanosleep(&t, NULL);
}

long opt_mpi_nap_next(long ns, double waited_s)
{
    long cap = waited_s < OPT_MPI_NAP_SHORT_S ? OPT_MPI_NAP_SHORT_NS : OPT_MPI_NAP_LONG_NS;
    long next = ns <= 0 ? OPT_MPI_NAP_FIRST_NS : 2 * ns;
    return next < cap ? next : cap;
}

int opt_mpi_attach(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, err_t *e)
{
    if (!m || m->rank != 0)
        return SO_OK;
    m->probs[0] = *prob;
    m->served[0] = 1;
    m->threads[0] = opt_pool_threads(pool);
    int rc = gather_hellos(m, e);
    if (rc)
        return rc;
    int differ = 0, first = 0;
    for (int r = 1; r < m->size; r++)
        if (m->differs[r] && !differ++)
            first = r;
    if (differ) /* their evaluations would be another problem's */
        return err_set(e, SO_ERR_INPUT,
                       "MPI: %d rank%s (rank %d first) greeted with a problem signature other "
                       "than rank 0's (%016" PRIx64 "): not attached, nothing evaluated",
                       differ, differ == 1 ? "" : "s", first, m->signature);
    m->attached = 1;
    m->t0 = MPI_Wtime();
    opt_pool_set_backend(pool, opt_mpi_backend, m);
    return SO_OK;
}

int opt_mpi_attach_also(opt_mpi_t *m, int id, const opt_problem_t *prob, err_t *e)
{
    if (!m || m->rank != 0)
        return SO_OK;
    if (id < 1 || id >= OPT_MPI_MAX_PROBLEMS)
        return err_set(e, SO_ERR_INPUT, "MPI: problem id %d is out of range (allowed 1..%d)", id,
                       OPT_MPI_MAX_PROBLEMS - 1);
    m->served[id] = prob != NULL;
    if (prob)
        m->probs[id] = *prob;
    return SO_OK;
}

void opt_mpi_prepare(opt_mpi_t *m, int id)
{
    double msg = id;
    for (int r = 1; m && m->rank == 0 && m->attached && r < m->size; r++)
        if (m->threads[r] > 0) /* a message lost here only leaves the set-up to the first run */
            MPI_Send(&msg, 1, MPI_DOUBLE, r, TAG_PREPARE, MPI_COMM_WORLD);
}

void opt_mpi_use(opt_mpi_t *m, opt_pool_t *pool)
{
    if (m && m->rank == 0 && m->attached)
        opt_pool_set_backend(pool, opt_mpi_backend, m);
}

int opt_mpi_alive(const opt_mpi_t *m)
{
    int n = 0;
    for (int r = 0; m && r < m->size; r++)
        n += m->threads[r] > 0;
    return m ? n : 1;
}

long opt_mpi_retried(const opt_mpi_t *m)
{
    return m && m->rank == 0 ? m->retried : 0;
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
