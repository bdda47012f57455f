/* mpi_fault — a rank that fails, seen from rank 0 (mpi_impl.h, README: MPI).
 *
 * Open MPI 4 under mpirun --enable-recovery keeps the job going past a dead
 * rank and tells the others nothing: rank 0 drops the rank when a message to
 * it fails or its chunk is late (mpi_pool.c's deadline).  Open MPI 5's
 * mpirun (PRRTE) still takes --enable-recovery the same way; its MPI-level
 * fault tolerance is ULFM (User-Level Failure Mitigation, built in by
 * default, on at run time with mpirun --with-ft ulfm): Open MPI then knows
 * which ranks failed (MPIX_Comm_get_failed; measured on 5.0.9: a send to the
 * dead rank fails with MPIX_ERR_PROC_FAILED, a wildcard MPI_Iprobe does not),
 * so rank 0 drops a dead rank holding a chunk at once instead of after the
 * deadline (120 s by default).  Without either option Open MPI 5 ends the
 * job when a rank dies (as plain mpirun 4 does): the checkpoint stays.
 *
 * The end after a drop: a dropped rank may be stopped, not dead, and
 * MPI_Finalize would wait for it (ULFM too: a stopped process is no
 * failure), so rank 0 ends the job with MPI_Abort once its results are
 * written. */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "mpi_impl.h"

#if defined(__has_include)
#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>
#endif
#endif
#if defined(OMPI_HAVE_MPI_EXT_FTMPI) && OMPI_HAVE_MPI_EXT_FTMPI &&                                 \
    defined(OMPI_HAVE_MPIX_COMM_GET_FAILED)
#define HAVE_ULFM 1
#else
#define HAVE_ULFM 0
#endif

int opt_mpi_failed_ranks(opt_mpi_t *m, unsigned char *failed)
{
    memset(failed, 0, (size_t)m->size);
#if HAVE_ULFM
    int k = 0, n = 0;
    MPI_Group fg, wg;
    if (MPIX_Comm_get_failed(MPI_COMM_WORLD, &fg) != MPI_SUCCESS)
        return 0;
    if (MPI_Group_size(fg, &k) == MPI_SUCCESS && k > 0 &&
        MPI_Comm_group(MPI_COMM_WORLD, &wg) == MPI_SUCCESS) {
        for (int i = 0; i < k; i++) {
            int r = MPI_UNDEFINED;
            MPI_Group_translate_ranks(fg, 1, &i, wg, &r);
            if (r > 0 && r < m->size && !failed[r]) {
                failed[r] = 1;
                n++;
            }
        }
        MPI_Group_free(&wg);
    }
    MPI_Group_free(&fg);
    return n;
#else
    return 0;
#endif
}

/* Fault tolerance at run time: Open MPI 5's MCA parameter mpi_ft_enable
 * (mpirun --with-ft ulfm sets it; a bool), read through the MPI tool
 * interface; -1 when this library has no such parameter (Open MPI 4). */
static int ft_enabled(void)
{
    int provided, idx, count, verb, bind, scope, on = -1;
    MPI_Datatype type;
    MPI_T_cvar_handle h;
    union {
        bool b;
        int i;
        char s[256];
    } v = {0};
    LSAN_OFF(); /* as MPI_Init: Open MPI loads and unloads components here */
    if (MPI_T_init_thread(MPI_THREAD_SINGLE, &provided) != MPI_SUCCESS) {
        LSAN_ON();
        return -1;
    }
    if (MPI_T_cvar_get_index("mpi_ft_enable", &idx) == MPI_SUCCESS &&
        MPI_T_cvar_get_info(idx, NULL, NULL, &verb, &type, NULL, NULL, NULL, &bind, &scope) ==
            MPI_SUCCESS &&
        MPI_T_cvar_handle_alloc(idx, NULL, &h, &count) == MPI_SUCCESS) {
        if (count == 1 && (type == MPI_C_BOOL || type == MPI_INT) &&
            MPI_T_cvar_read(h, &v) == MPI_SUCCESS)
            on = type == MPI_C_BOOL ? v.b : v.i != 0;
        MPI_T_cvar_handle_free(&h);
    }
    MPI_T_finalize();
    LSAN_ON();
    return on;
}

const char *opt_mpi_fault_mode(void)
{
    int on = ft_enabled();
    if (on > 0)
        return HAVE_ULFM ? "ULFM is on (mpirun --with-ft ulfm): a rank that dies is dropped at once"
                         : "fault tolerance is on, but shockopt was built without mpi-ext.h's "
                           "ULFM: a rank that dies is dropped once its chunk is late";
    if (on == 0)
        return "Open MPI 5 without ULFM (mpirun --with-ft ulfm): a rank that dies ends the job "
               "(the checkpoint stays: resume it), or under mpirun --enable-recovery is dropped "
               "once its chunk is late";
    return NULL; /* Open MPI 4: --enable-recovery is mpirun's, not visible here */
}

int opt_mpi_end_mode(opt_mpi_t *m)
{
    if (!m || m->rank != 0 || m->dropped == 0)
        return OPT_MPI_END_FINALIZE;
    opt_mpi_failed_ranks(m, m->failed);
    for (int r = 1; r < m->size; r++)
        if (m->gone[r] && !m->failed[r]) /* silent, not known dead: perhaps stopped */
            return ft_enabled() > 0 ? OPT_MPI_END_ABORT_HELD : OPT_MPI_END_ABORT;
    /* each dropped rank is dead, said ULFM: MPI_Finalize does not wait for it
     * (measured on 5.0.9: a killed rank, the others' MPI_Finalize 0.1 s) */
    return OPT_MPI_END_FINALIZE;
}

int opt_mpi_end(opt_mpi_t *m, int status)
{
    if (opt_mpi_end_mode(m) == OPT_MPI_END_FINALIZE) {
        opt_mpi_free(m);
        return status;
    }
    /* ranks 0 and 1 waited in MPI_Finalize, rank 0 spinning, until a stopped
     * rank 2 continued (SHOCKOPT_MPI_TIMEOUT_S=2, kill -STOP) */
    opt_mpi_release(m);
    fflush(NULL);
    MPI_Abort(MPI_COMM_WORLD, status);
    return status; /* MPI_Abort does not return */
}

int opt_mpi_dropped(const opt_mpi_t *m)
{
    return m && m->rank == 0 ? m->dropped : 0;
}
