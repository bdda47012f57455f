/* mpi_impl — the state of the MPI backend, shared by mpi_pool.c (set-up,
 * rank 0) and mpi_serve.c (the other ranks); private to opt/. */
#ifndef OPT_MPI_IMPL_H
#define OPT_MPI_IMPL_H

#include <mpi.h>
#include <stddef.h>

#include "mpi_pool.h"

/* Under LeakSanitizer, what Open MPI allocates in MPI_Init and MPI_Finalize
 * (its components, which it unloads, so no suppression can name them) is not
 * shockopt's: those two calls (and mpi_fault.c's MPI_T_init_thread ..
 * MPI_T_finalize) run with leak tracking off; everything else,
 * Open MPI included, stays checked (tests/mpi/lsan.supp names its libraries). */
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#define LSAN_OFF() __lsan_disable()
#define LSAN_ON()  __lsan_enable()
#else
#define LSAN_OFF() ((void)0)
#define LSAN_ON()  ((void)0)
#endif

enum { TAG_HELLO = 1, TAG_WORK, TAG_RESULT, TAG_STOP };

/* Chunks per rank and batch: enough that a rank finishing early finds work,
 * few enough that messages stay a small part of a chunk's time. */
#define CHUNKS_PER_RANK 4

typedef struct {
    int start, count; /* the chunk a rank evaluates now; count 0: idle */
} chunk_t;

struct opt_mpi {
    int rank, size;
    int attached;
    opt_problem_t prob; /* the problem served (rank 0) */
    int *threads;       /* per rank; 0: not taking part */
    long *designs;
    double *busy;        /* s evaluating */
    double t0;           /* attach */
    int lost;            /* a rank dropped, not yet reported, or -1 */
    int dropped;         /* ranks dropped (or never greeted) since create */
    unsigned char *gone; /* per rank: one of them */
    chunk_t *run;        /* per rank: what it evaluates now */
    chunk_t *queue;
    int nqueue;            /* chunks given back by dropped ranks */
    double *sent;          /* per rank: when its chunk was sent (MPI_Wtime) */
    unsigned char *failed; /* per rank: failed, said ULFM (mpi_fault.c) */
    double failed_checked; /* when it was last asked (MPI_Wtime) */
    double slowest;        /* the longest a chunk took to come back, s */
    double timeout;        /* a rank silent longer than this and 10 x slowest is dropped */
    double *buf;           /* a message */
    size_t bufsize;        /* doubles */
};

/* m->buf holds at least n doubles: 0, or -1 when out of memory. */
int opt_mpi_ensure_buf(opt_mpi_t *m, size_t n);
/* Sleep ns nanoseconds (< 1 s). */
void opt_mpi_nap(long ns);
/* Free m's memory (no message, no MPI_Finalize). */
void opt_mpi_release(opt_mpi_t *m);

/* mpi_fault.c, rank 0: failed[r] (m->size entries) set for each rank r > 0
 * Open MPI knows failed (ULFM at run time: mpirun --with-ft ulfm); returns
 * their number (0 without ULFM). */
int opt_mpi_failed_ranks(opt_mpi_t *m, unsigned char *failed);

#endif
