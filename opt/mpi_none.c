/* mpi_none — the MPI backend of a build without MPI (meson -Dmpi=disabled):
 * one rank; a launch with more ranks is refused, since every rank would run
 * the whole job and write the same files. */
#include "mpi_pool.h"

int opt_mpi_built(void)
{
    return 0;
}

int opt_mpi_create(opt_mpi_t **out, err_t *e)
{
    *out = NULL;
    int n = opt_mpi_env_size();
    if (n > 1)
        return err_set(e, SO_ERR_INPUT,
                       "started as %d MPI ranks, but this shockopt was built without MPI "
                       "(rebuild with meson -Dmpi=enabled and libopenmpi-dev)",
                       n);
    return SO_OK;
}

void opt_mpi_free(opt_mpi_t *m)
{
    (void)m;
}

int opt_mpi_end_mode(opt_mpi_t *m)
{
    (void)m;
    return OPT_MPI_END_FINALIZE;
}

int opt_mpi_end(opt_mpi_t *m, int status)
{
    (void)m;
    return status;
}

int opt_mpi_dropped(const opt_mpi_t *m)
{
    (void)m;
    return 0;
}

long opt_mpi_retried(const opt_mpi_t *m)
{
    (void)m;
    return 0;
}

const char *opt_mpi_fault_mode(void)
{
    return NULL;
}

int opt_mpi_rank(const opt_mpi_t *m)
{
    (void)m;
    return 0;
}

int opt_mpi_size(const opt_mpi_t *m)
{
    (void)m;
    return 1;
}

int opt_mpi_attach(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, err_t *e)
{
    (void)m;
    (void)pool;
    (void)prob;
    (void)e;
    return SO_OK;
}

int opt_mpi_attach_also(opt_mpi_t *m, int id, const opt_problem_t *prob, err_t *e)
{
    (void)m;
    (void)id;
    (void)prob;
    (void)e;
    return SO_OK;
}

void opt_mpi_prepare(opt_mpi_t *m, int id)
{
    (void)m;
    (void)id;
}

void opt_mpi_use(opt_mpi_t *m, opt_pool_t *pool)
{
    (void)m;
    (void)pool;
}

int opt_mpi_serve_all(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *probs, int n,
                      atomic_int *cancel, err_t *e)
{
    (void)m;
    (void)pool;
    (void)probs;
    (void)n;
    (void)cancel;
    (void)e;
    return SO_OK;
}

void opt_mpi_set_signature(opt_mpi_t *m, uint64_t sig)
{
    (void)m;
    (void)sig;
}

int opt_mpi_differs(const opt_mpi_t *m, int r)
{
    (void)m;
    (void)r;
    return 0;
}

void opt_mpi_set_timeout(opt_mpi_t *m, double seconds)
{
    (void)m;
    (void)seconds;
}

int opt_mpi_serve(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, atomic_int *cancel,
                  err_t *e)
{
    (void)m;
    (void)pool;
    (void)prob;
    (void)cancel;
    (void)e;
    return SO_OK;
}

int opt_mpi_alive(const opt_mpi_t *m)
{
    (void)m;
    return 1;
}

long opt_mpi_designs(const opt_mpi_t *m, int r)
{
    (void)m;
    (void)r;
    return 0;
}

double opt_mpi_busy(const opt_mpi_t *m, int r)
{
    (void)m;
    (void)r;
    return 0;
}

int opt_mpi_rank_alive(const opt_mpi_t *m, int r)
{
    (void)m;
    return r == 0;
}

int opt_mpi_lost(opt_mpi_t *m)
{
    (void)m;
    return -1;
}
