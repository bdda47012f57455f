/* mpi_pool — a batch backend of opt_pool across MPI ranks (Open MPI).
 *
 * Every rank loads the same problem from the same arguments.  Rank 0 runs the
 * optimizer: opt_pool_evaluate on the attached problem splits the batch into
 * chunks of consecutive indices and hands them out dynamically (a rank that
 * finishes gets the next chunk: costs of designs differ 1000-fold), evaluating
 * chunks itself between messages.  The other ranks serve: they evaluate the
 * chunks they get on their own threads and send back, for each design, its
 * status, objectives and constraints (doubles).  Results land at each
 * design's index, so a run gives the same bits for any number of ranks and
 * threads.  opt/ knows nothing of the problem: only vectors travel.
 *
 * MPI is initialized only when the process was started by mpirun or srun
 * (opt_mpi_launched), so a plain run never touches it.  Errors return
 * (MPI_ERRORS_RETURN): a rank whose messages fail is dropped and its chunk
 * re-queued, never waited for.  Without MPI (meson -Dmpi=disabled) the same
 * API exists: one rank, and a multi-rank launch is refused. */
#ifndef OPT_MPI_POOL_H
#define OPT_MPI_POOL_H

#include <stdatomic.h>
#include <stdint.h>

#include "err.h"
#include "pool.h"
#include "problem.h"

typedef struct opt_mpi opt_mpi_t;

/* 1 when this build has MPI. */
int opt_mpi_built(void);
/* 1 when the environment says an MPI launcher started this process
 * (Open MPI's mpirun, or srun / a PMI launcher). */
int opt_mpi_launched(void);
/* The number of ranks the launcher announced (1 when it did not say; 0 when
 * not launched). */
int opt_mpi_env_size(void);

/* Initialize MPI when launched (else *out = NULL: one rank, nothing to do).
 * SO_OK, or SO_ERR_INPUT (a multi-rank launch of a build without MPI) /
 * SO_ERR_RUN (MPI_Init failed, out of memory) with e set. */
int opt_mpi_create(opt_mpi_t **out, err_t *e);
/* Rank 0: tell every serving rank to stop; every rank: MPI_Finalize.  NULL ok. */
void opt_mpi_free(opt_mpi_t *m);
/* How the job ends on rank 0 (opt_mpi_end): MPI_Finalize (no rank dropped,
 * or every dropped one dead, said ULFM); MPI_Abort, which ends the job (plain
 * mpirun, Open MPI 4.1.4 and 5.0.9); MPI_Abort under ULFM, which ends rank 0
 * only: Open MPI keeps a fault-tolerant job going (so does 4.1.4's
 * --enable-recovery, which this cannot see), and mpirun then waits for a
 * dropped rank that is stopped, not dead, until it continues or is killed. */
enum { OPT_MPI_END_FINALIZE, OPT_MPI_END_ABORT, OPT_MPI_END_ABORT_HELD };
int opt_mpi_end_mode(opt_mpi_t *m);
/* The end of a job on every rank, returning status: opt_mpi_free, or on rank
 * 0 after a rank was dropped that may be only stopped (opt_mpi_end_mode),
 * MPI_Abort(status) instead of MPI_Finalize, which would wait for it; mpirun
 * exits with status (Open MPI 4.1.4 and 5.0.9), and the call does not
 * return. */
int opt_mpi_end(opt_mpi_t *m, int status);
int opt_mpi_rank(const opt_mpi_t *m); /* 0 for NULL */
int opt_mpi_size(const opt_mpi_t *m); /* 1 for NULL */

/* Every rank, before opt_mpi_attach or opt_mpi_serve*: what the ranks must
 * share to pool their evaluations — the caller's hash of what its problems
 * compute (its input and program version): a rank that read other input
 * would evaluate another problem, and its results would mix into rank 0's
 * unseen.  The serving ranks send it in their greeting; rank 0 compares.
 * 0 (the default): none given, compared all the same (a rank that gives one
 * differs from a rank that does not). */
void opt_mpi_set_signature(opt_mpi_t *m, uint64_t sig);
/* Rank 0, after opt_mpi_attach: whether rank r greeted with a signature
 * other than rank 0's (0 for NULL, other ranks, a rank whose set-up failed). */
int opt_mpi_differs(const opt_mpi_t *m, int r);

/* Rank 0: batches of prob given to pool go across the ranks from now on
 * (other problems stay on pool's threads).  Waits for each serving rank's
 * greeting (its thread count, or that its set-up failed: that rank is then
 * left out).  prob must outlive the pool's use.  SO_OK (also on other ranks
 * and for m NULL), SO_ERR_RUN (out of memory) with e set: not attached, or
 * SO_ERR_INPUT when a rank's signature differs (opt_mpi_differs): not
 * attached, nothing evaluated (the stop goes to every rank at free). */
int opt_mpi_attach(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, err_t *e);
/* Rank 0, after attach: batches of prob (problem id 1 .. OPT_MPI_MAX_PROBLEMS
 * - 1: the serving ranks' probs[id], opt_mpi_serve_all) given to any pool
 * with the backend go across the ranks too, until the call with prob NULL
 * (prob must outlive that).  A problem with a side result (problem.h's aux)
 * has it carried back.  SO_OK (also on other ranks and for m NULL), or
 * SO_ERR_INPUT for an id out of range. */
#define OPT_MPI_MAX_PROBLEMS 4
int opt_mpi_attach_also(opt_mpi_t *m, int id, const opt_problem_t *prob, err_t *e);
/* Rank 0: have every serving rank prepare its problem id (problem.h's
 * prepare) now, without waiting for them. */
void opt_mpi_prepare(opt_mpi_t *m, int id);
/* Rank 0: give pool the backend (batches of the attached problems go across
 * the ranks), for a pool other than the one attached; m NULL: nothing. */
void opt_mpi_use(opt_mpi_t *m, opt_pool_t *pool);
/* A rank whose chunk has not come back after max(seconds, 10 x the slowest
 * chunk of its problem so far) is dropped and its chunk handed to the others (a dead rank
 * under mpirun --enable-recovery, a stopped or hung one; without a recovery
 * option mpirun ends the job when a rank dies; under Open MPI 5's mpirun
 * --with-ft ulfm a dead rank is dropped at once: mpi_fault.c).
 * Default OPT_MPI_TIMEOUT_S. */
#define OPT_MPI_TIMEOUT_S 120.0
void opt_mpi_set_timeout(opt_mpi_t *m, double seconds);

/* Other ranks: greet rank 0, then evaluate chunks of prob on pool until rank 0
 * says stop.  pool or prob NULL: this rank's set-up failed (it only waits for
 * the stop).  cancel (may be NULL): designs not started when it is set come
 * back as OPT_CANCELLED. */
int opt_mpi_serve(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *prob, atomic_int *cancel,
                  err_t *e);
/* The same for n problems (at most OPT_MPI_MAX_PROBLEMS): probs[id] serves
 * rank 0's problem id (0: the one attached; opt_mpi_attach_also). */
int opt_mpi_serve_all(opt_mpi_t *m, opt_pool_t *pool, const opt_problem_t *probs, int n,
                      atomic_int *cancel, err_t *e);

/* Load balance on rank 0 since attach: ranks taking part, designs evaluated
 * by rank r, the fraction of the wall time rank r spent evaluating, and
 * whether rank r is still taking part.  */
int opt_mpi_alive(const opt_mpi_t *m);
long opt_mpi_designs(const opt_mpi_t *m, int r);
double opt_mpi_busy(const opt_mpi_t *m, int r);
int opt_mpi_rank_alive(const opt_mpi_t *m, int r);
/* A rank dropped since the last call (its chunk was re-queued), or -1. */
int opt_mpi_lost(opt_mpi_t *m);
/* Rank 0: the ranks dropped since create, never greeted ones included (0 on
 * other ranks and for NULL). */
int opt_mpi_dropped(const opt_mpi_t *m);
/* Rank 0: the designs a serving rank returned out of memory (OPT_EVAL_NOMEM:
 * no verdict, and that rank's memory is not this one's) that rank 0 then
 * evaluated itself, since create (0 on other ranks and for NULL). */
long opt_mpi_retried(const opt_mpi_t *m);
/* What a rank that dies will do to this job, when the library says (Open
 * MPI 5: whether mpirun --with-ft ulfm turned fault tolerance on), for the
 * run's log; NULL when it does not say (Open MPI 4, no MPI). */
const char *opt_mpi_fault_mode(void);

#endif
