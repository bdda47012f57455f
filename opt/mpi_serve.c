/* mpi_serve — the MPI backend on the ranks other than 0 (mpi_pool.h): greet
 * rank 0, evaluate the chunks it sends on this rank's threads, send each
 * chunk's results back, until rank 0 says stop. */
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

/* Design x's side result (problem.h's aux) appended at m->buf[*at]: its
 * count, then its doubles; one that cannot be had (out of memory) goes as
 * none, the design's status at m->buf[st_at] OPT_EVAL_NOMEM (no verdict, as
 * a threaded run gives it).  -1: the message itself is out of memory. */
static int append_aux(opt_mpi_t *m, const opt_problem_t *prob, const double *x, size_t st_at,
                      size_t *at)
{
    int na = prob->aux_get ? prob->aux_get(prob->ctx, x, NULL, 0) : 0;
    if (na < 0 || opt_mpi_ensure_buf(m, *at + 1 + (size_t)(na > 0 ? na : 0)))
        na = -1;
    else if (na > 0 && prob->aux_get(prob->ctx, x, m->buf + *at + 1, na) != na)
        na = -1;
    if (na < 0) {
        if (opt_mpi_ensure_buf(m, *at + 1))
            return -1;
        m->buf[st_at] = OPT_EVAL_NOMEM;
        na = 0;
    }
    m->buf[*at] = na;
    *at += 1 + (size_t)na;
    return 0;
}

/* One chunk on this rank's threads, and its result message (mpi_impl.h's
 * layouts). */
static int serve_chunk(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *probs, int nprob,
                       int len, atomic_int *cancel, err_t *e)
{
    /* the header's doubles in range before they become ints */
    const double *h = m->buf;
    if (len < OPT_MPI_WORK_HEAD || !(h[2] >= 0 && h[2] < nprob) || probs[(int)h[2]].nvar < 1 ||
        !(h[1] >= 0 && h[1] * probs[(int)h[2]].nvar == len - OPT_MPI_WORK_HEAD))
        return err_set(e, SO_ERR_RUN, "MPI rank %d: a malformed chunk", m->rank);
    int id = (int)h[2], count = (int)h[1];
    const opt_problem_t *prob = &probs[id];
    int nv = prob->nvar, nf = prob->nobj, nc = prob->ncon;
    double *x = malloc(sizeof(double) * ((size_t)count * nv + 1));
    double *f = malloc(sizeof(double) * ((size_t)count * nf + 1));
    double *g = malloc(sizeof(double) * ((size_t)count * nc + 1));
    int *st = malloc(sizeof(int) * ((size_t)count + 1));
    double start = m->buf[0];
    int rc = SO_OK;
    if (!x || !f || !g || !st)
        rc = err_set(e, SO_ERR_RUN, "MPI rank %d: out of memory for %d designs", m->rank, count);
    if (!rc) {
        memcpy(x, m->buf + OPT_MPI_WORK_HEAD, sizeof(double) * (size_t)count * nv);
        double t0 = MPI_Wtime();
        opt_pool_evaluate_local(pool, prob, count, x, f, nc ? g : NULL, st, cancel);
        double busy = MPI_Wtime() - t0;
        size_t at = OPT_MPI_RESULT_HEAD;
        if (opt_mpi_ensure_buf(m, at + (size_t)count * (2 + nf + nc)))
            rc = err_set(e, SO_ERR_RUN, "MPI rank %d: out of memory", m->rank);
        else {
            m->buf[0] = start;
            m->buf[1] = count;
            m->buf[2] = busy;
        }
        for (int i = 0; !rc && i < count; i++) {
            if (opt_mpi_ensure_buf(m, at + 1 + nf + nc)) {
                rc = err_set(e, SO_ERR_RUN, "MPI rank %d: out of memory", m->rank);
                break;
            }
            size_t st_at = at;
            m->buf[at++] = st[i];
            memcpy(m->buf + at, f + (size_t)i * nf, sizeof(double) * nf);
            at += nf;
            memcpy(m->buf + at, g + (size_t)i * nc, sizeof(double) * nc);
            at += nc;
            if (append_aux(m, prob, x + (size_t)i * nv, st_at, &at))
                rc =
                    err_set(e, SO_ERR_RUN, "MPI rank %d: out of memory for a side result", m->rank);
        }
        if (!rc && MPI_Send(m->buf, (int)at, MPI_DOUBLE, 0, TAG_RESULT, MPI_COMM_WORLD))
            rc = err_set(e, SO_ERR_RUN, "MPI rank %d: sending results failed", m->rank);
    }
    free(x);
    free(f);
    free(g);
    free(st);
    return rc;
}

int opt_mpi_serve(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, atomic_int *cancel,
                  err_t *e)
{
    return opt_mpi_serve_all(m, pool, prob, prob ? 1 : 0, cancel, e);
}

int opt_mpi_serve_all(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *probs, int n,
                      atomic_int *cancel, err_t *e)
{
    if (!m || m->rank == 0)
        return SO_OK;
    if (n > OPT_MPI_MAX_PROBLEMS)
        n = OPT_MPI_MAX_PROBLEMS;
    double hello[OPT_MPI_HELLO_LEN] = {pool && probs && n > 0 ? opt_pool_threads(pool) : 0,
                                       opt_mpi_sig_half(m->signature, 1),
                                       opt_mpi_sig_half(m->signature, 0)};
    LSAN_OFF(); /* the first message to rank 0: Open MPI sets up its links */
    int rc = MPI_Send(hello, OPT_MPI_HELLO_LEN, MPI_DOUBLE, 0, TAG_HELLO, MPI_COMM_WORLD);
    LSAN_ON();
    if (rc != MPI_SUCCESS)
        return err_set(e, SO_ERR_RUN, "MPI rank %d: rank 0 unreachable", m->rank);
    long nap = 0;
    double since = MPI_Wtime(); /* the wait began */
    for (;;) {
        int flag = 0, len = 0;
        MPI_Status s;
        if (MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &s) != MPI_SUCCESS)
            return err_set(e, SO_ERR_RUN, "MPI rank %d: rank 0 unreachable", m->rank);
        if (!flag) {
            nap = opt_mpi_nap_next(nap, MPI_Wtime() - since);
            opt_mpi_nap(nap);
            continue;
        }
        MPI_Get_count(&s, MPI_DOUBLE, &len);
        if (opt_mpi_ensure_buf(m, (size_t)len + 1) ||
            MPI_Recv(m->buf, len, MPI_DOUBLE, 0, s.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE))
            return err_set(e, SO_ERR_RUN, "MPI rank %d: receiving from rank 0 failed", m->rank);
        if (s.MPI_TAG == TAG_STOP)
            return SO_OK;
        if (s.MPI_TAG == TAG_PREPARE && len == 1 && m->buf[0] >= 0 && m->buf[0] < n &&
            probs[(int)m->buf[0]].prepare) {
            const opt_problem_t *p = &probs[(int)m->buf[0]];
            p->prepare(p->ctx); /* rank 0 is doing its own meanwhile */
            continue;
        }
        if (s.MPI_TAG != TAG_WORK || !pool || !probs || n < 1)
            continue;
        int rc = serve_chunk(m, pool, probs, n, len, cancel, e);
        if (rc)
            return rc;
        nap = 0;
        since = MPI_Wtime();
    }
}
