/* dp_race — the separable enumeration of the damper problem (issue 22):
 * eps_DF, eps_S and the band, stress and yield constraints depend on the
 * valve stacks only (damper_problem_setup declares it), so the outer loop
 * evaluates every stack combination quasi-statically (the --no-psd part)
 * and drops the infeasible ones; the designs of each feasible pair (its top
 * mounts) race on the rig under the common excitation (opt/race.h):
 * rung 0 at the case's record (excitation.record_s), then records 4 times
 * longer up to excitation.long_record_s, a design dropped when a pair's best
 * beats it by more than k paired standard errors, k by Bonferroni for a
 * family-wise chance DP_RACE_ALPHA of dropping a front design, from Student's
 * t with the rung's jackknife degrees of freedom (its record's Welch segments
 * - 1: a 2 s record's 7 segments give 6, and a normal margin would be
 * optimistic there: README, bench_psd_se).  The front is made from the
 * long-record values only.
 *
 * The result is what an enumeration with its refine gives: the memo holds
 * every design (the infeasible stacks' designs with their quasi-static
 * values and the rig skipped, the others with their rung-0 values) and the
 * refined front the last rung's designs. */
#ifndef SHOCKOPT_DP_RACE_H
#define SHOCKOPT_DP_RACE_H

#include <stdatomic.h>

#include "pool.h"
#include "race.h"
#include "refine.h"

#define DP_RACE_ALPHA 0.05

typedef struct dp_race_stats {
    long stacks, feasible; /* stack combinations, feasible ones; a refinement's: the
                            * screened designs it races, their stack pairs */
    int rungs;             /* records of the rungs, s */
    double record_s[OPT_RACE_MAX_RUNGS];
    long rig_runs[OPT_RACE_MAX_RUNGS]; /* designs run at each rung */
    double simulated_s;                /* rig seconds simulated (transient + record a run) */
    double k[OPT_RACE_MAX_RUNGS];      /* each rung's margin, standard errors (not the last's) */
    double df[OPT_RACE_MAX_RUNGS];     /* its SEs' degrees of freedom: Welch segments - 1 */
    long comparisons;
} dp_race_stats_t;

/* The race's records (the ladder): record_s, 4 times longer each, up to
 * long_record_s, at most OPT_RACE_MAX_RUNGS; into record_s[], their count. */
int dp_race_ladder(const case_t *c, double *record_s);
/* The problem id across the MPI ranks of rung's runs, a rung between the
 * first and the last (each rank serves those its case's ladder has,
 * refine_long.h, after the long record's DP_LONG_MPI_ID), or -1: rank 0's
 * threads only (no room among OPT_MPI_MAX_PROBLEMS, or not such a rung). */
int dp_race_rung_mpi_id(const case_t *c, int rung);

/* Seconds one rig run at a record of record_s simulates (the transient and
 * the record): the unit of the run logs' cost figures. */
double dp_rig_seconds(const case_t *c, double record_s);

/* Why c cannot race (a limit or objective that depends on the mount and is
 * judged per design: constraints.max_psd_error, mount_travel_mm,
 * optimizer.travel_objective; no rig or no long record), or NULL. */
const char *dp_race_refusal(const damper_problem_t *dp, const opt_problem_t *p);

/* The separable enumeration of dp's problem p (p->eval at the short record
 * on pool for rung 0; the longer rungs on threads of their own) into memo
 * (empty, the problem's sizes) and *refined.  SO_OK; SO_ERR_INPUT (the case
 * cannot race: dp_race_refusal's reason); SO_ERR_RUN (out of memory, a
 * cancel: "cancelled") with e set. */
int dp_race_enumerate(const damper_problem_t *dp, const opt_problem_t *p, opt_pool_t *pool,
                      int threads, atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                      opt_memo_t *memo, dp_refined_t **refined, dp_race_stats_t *st, err_t *e);

/* The refinement as a race (optimizer.refine_race; optimize's and the full
 * enumeration's): the screen's simulated designs feasible in band, stress and
 * yield (memo: the run's evaluations at the short record), grouped by their
 * stacks, race from their screen values (rung 0: no rig run) up the ladder
 * to the long record as the separable enumeration's mounts do; *refined as
 * dp_refine's, its front from the last rung's values.  st: the rungs
 * (rig_runs[0] the designs raced, run by the screen: simulated_s counts the
 * longer rungs only), stacks = those designs, feasible = their pairs.
 * SO_OK; SO_ERR_INPUT (dp_race_refusal's reason, or not 3 objectives);
 * SO_ERR_RUN (out of memory, "cancelled") with e set. */
int dp_race_refine(const damper_problem_t *dp, const opt_problem_t *p, const opt_memo_t *memo,
                   int threads, atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                   dp_refined_t **refined, dp_race_stats_t *st, err_t *e);

#endif
