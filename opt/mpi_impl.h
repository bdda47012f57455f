/* mpi_impl — the state of the MPI backend, shared by mpi_pool.c (set-up,
 * rank 0) and mpi_serve.c (the other ranks); private to opt/. */
#ifndef OPT_MPI_IMPL_H
#define OPT_MPI_IMPL_H

#include <mpi.h>
#include <stddef.h>
#include <stdint.h>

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

enum { TAG_HELLO = 1, TAG_WORK, TAG_RESULT, TAG_STOP, TAG_PREPARE };

/* A greeting: [threads (0: the rank's set-up failed), the signature's high
 * and low 32 bits] (opt_mpi_set_signature: each half exact in a double). */
#define OPT_MPI_HELLO_LEN 3
static inline double opt_mpi_sig_half(uint64_t sig, int high)
{
    return (double)(high ? sig >> 32 : sig & UINT32_C(0xffffffff));
}

/* A chunk: [start, count, problem, then count x nvar variables]; its result:
 * [start, count, busy s, then per design: status, f, g, n, n doubles of its
 * side result (problem.h's aux)]. */
#define OPT_MPI_WORK_HEAD   3
#define OPT_MPI_RESULT_HEAD 3

/* Chunks per rank and batch: enough that a rank finishing early finds work,
 * few enough that messages stay a small part of a chunk's time. */
#define CHUNKS_PER_RANK 4

typedef struct {
    int start, count; /* the chunk a rank evaluates now; count 0: idle */
} chunk_t;

struct opt_mpi {
    int rank, size;
    int attached;
    int greeted;            /* rank 0: the greetings are in (gather_hellos ran) */
    uint64_t signature;     /* opt_mpi_set_signature */
    unsigned char *differs; /* rank 0, per rank: greeted with another signature */
    /* the problems served (rank 0): 0 the one attached, the others while
     * opt_mpi_attach_also has them */
    opt_problem_t probs[OPT_MPI_MAX_PROBLEMS];
    unsigned char served[OPT_MPI_MAX_PROBLEMS];
    int *threads; /* per rank; 0: not taking part */
    long *designs;
    double *busy;        /* s evaluating */
    double t0;           /* attach */
    int lost;            /* a rank dropped, not yet reported, or -1 */
    int dropped;         /* ranks dropped (or never greeted) since create */
    long retried;        /* designs a serving rank had no memory for, run on rank 0 */
    unsigned char *gone; /* per rank: one of them */
    chunk_t *run;        /* per rank: what it evaluates now */
    chunk_t *queue;
    int nqueue;                           /* chunks given back by dropped ranks */
    double *sent;                         /* per rank: when its chunk was sent (MPI_Wtime) */
    unsigned char *failed;                /* per rank: failed, said ULFM (mpi_fault.c) */
    double failed_checked;                /* when it was last asked (MPI_Wtime) */
    double slowest[OPT_MPI_MAX_PROBLEMS]; /* per problem: the longest a chunk took, s */
    double timeout; /* a rank silent longer than this and 10 x slowest is dropped */
    double *buf;    /* a message */
    size_t bufsize; /* doubles */
};

/* m->buf holds at least n doubles: 0, or -1 when out of memory. */
int opt_mpi_ensure_buf(opt_mpi_t *m, size_t n);
/* Sleep ns nanoseconds (< 1 s). */
void opt_mpi_nap(long ns);

/* A rank waiting for a message naps, it does not spin (Open MPI's blocking
 * calls spin, and take a core from the evaluations): the first nap
 * OPT_MPI_NAP_FIRST_NS, each next one twice the last, up to
 * OPT_MPI_NAP_SHORT_NS while the wait is younger than OPT_MPI_NAP_SHORT_S
 * (within a batch: the next design or result is on its way, and a nap's
 * length is latency on every design: capped at 0.5 and 2 ms, 2 ranks ran at
 * 0.90 of 2 threads), then up to OPT_MPI_NAP_LONG_NS (rank 0 sorts, writes
 * or refines: waking then costs CPU, not time).  ns: the last nap (0 before
 * the first); waited_s: how long the wait has lasted. */
#define OPT_MPI_NAP_FIRST_NS 20000L
#define OPT_MPI_NAP_SHORT_NS 50000L
#define OPT_MPI_NAP_SHORT_S  0.05
#define OPT_MPI_NAP_LONG_NS  2000000L
long opt_mpi_nap_next(long ns, double waited_s);
/* Free m's memory (no message, no MPI_Finalize). */
void opt_mpi_release(opt_mpi_t *m);

/* mpi_batch.c, rank 0: the pool's backend (an opt_pool_backend_fn, ctx the
 * opt_mpi_t): the batch across the ranks, screened first when the problem
 * screens; 0 for a problem other than the one attached. */
int opt_mpi_backend(void *ctx, opt_pool_t *pool, const opt_problem_t *prob, int n, const double *x,
                    double *f, double *g, int *st, atomic_int *cancel);

/* mpi_fault.c, rank 0: failed[r] (m->size entries) set for each rank r > 0
 * Open MPI knows failed (ULFM at run time: mpirun --with-ft ulfm); returns
 * their number (0 without ULFM). */
int opt_mpi_failed_ranks(opt_mpi_t *m, unsigned char *failed);

#endif
