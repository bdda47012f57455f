/* refine — the multi-fidelity front (issue 9).  Optimization and enumeration
 * screen every design at the case's short record (excitation.record_s); its
 * eps_PSD carries a sampling error larger than the differences between
 * front designs.  Then every feasible design that the short-record front does
 * not dominate with confidence is simulated again at the long record
 * (excitation.long_record_s), and the front is made from those values.
 *
 * "Dominated with confidence": some front design p is no worse in eps_DF and
 * eps_S and better in eps_PSD by more than k paired standard errors
 * (optimizer.refine_margin_se, default 2), the standard error of the
 * difference estimated from the two designs' records on the same excitation
 * (vibration_paired_diff: common random numbers cancel most of the error).
 * With a PSD limit a design p prunes others only when it meets the limit with
 * the same confidence.  With the travel objective a pruning design is no
 * worse in the travel either; with a travel limit a design over it at the
 * short record is no candidate (the long record continues the short one:
 * its peak is never lower), and the pruning designs are the short front of
 * the designs not known to exceed it at the long record: each is run there
 * first, one over the limit is dropped and the front taken again. */
#ifndef SHOCKOPT_REFINE_H
#define SHOCKOPT_REFINE_H

#include <stdatomic.h>

#include "damper_problem.h"

typedef struct dp_refined {
    double record_s; /* the long record */
    long screened;   /* feasible, simulated designs at the short record */
    int n;           /* re-evaluated at the long record */
    double *x;       /* n x CASE_NVARS, 0-based levels */
    double *eps, *se;
    double *travel; /* the top mount's peak travel at the long record, m */
    int *status;    /* 0 ok, else the evaluation failed */
    /* the front from the long-record values: nf designs */
    int nf;
    double *fx, *ff, *fg; /* nf x 6, nf x m (dp_objectives), nf x DP_NCON */
    /* the long record's vibration_t and each re-evaluated design's record on
     * it, for the paired comparisons of the front (pareto.csv's
     * eps_psd_vs_rank1_se) */
    vibration_t *vib;
    dp_records_t *records;
} dp_refined_t;

/* dp: the problem the screening ran (its records are used when it kept
 * them, otherwise designs are simulated at the short record again, with the
 * same bits).  memo: every evaluation of the run.  cancel (may be NULL)
 * stops the long-record runs: SO_ERR_RUN "cancelled". */
int dp_refine(const damper_problem_t *dp, const opt_memo_t *memo, int threads, atomic_int *cancel,
              dp_refined_t **out, err_t *e);
/* The same, reporting its progress: progress(arg, 0, n) once the n
 * candidates are chosen, then progress(arg, done, n) after each long-record
 * run.  Called from the pool's threads (the callback guards what it
 * shares); progress may be NULL. */
typedef void (*dp_refine_progress_fn)(void *arg, int done, int total);
int dp_refine_progress(const damper_problem_t *dp, const opt_memo_t *memo, int threads,
                       atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                       dp_refined_t **out, err_t *e);
/* The long-record front of the given designs only: memo rows rows[n] (all
 * feasible at the short record), each run at the long record, the front
 * made from those values (the separable enumeration's last rung, race.h);
 * r->screened is n.  Progress and errors as dp_refine_progress. */
int dp_refine_rows(const damper_problem_t *dp, const opt_memo_t *memo, const int *rows, int n,
                   int threads, atomic_int *cancel, dp_refine_progress_fn progress, void *arg,
                   dp_refined_t **out, err_t *e);
/* 1 when memo row i is a refinement candidate: evaluated, band and stress
 * met (the yield too: else the rig was skipped, f[1] DP_PSD_SKIPPED),
 * simulated, and not over the travel limit at the short record (the long
 * record continues the short one: its peak is never lower). */
int dp_refine_candidate(const opt_memo_t *memo, int i);
/* The objectives f[m], violation *cv and constraints g[DP_NCON] of
 * re-evaluated design i (memo row row) from the long record: eps_PSD and the
 * travel there, the PSD and travel limits judged on them, a failed
 * evaluation infeasible (cv inf).  The front's rule, and evaluations.csv's
 * `feasible` for the designs run there. */
void dp_refined_values(const case_t *c, const opt_memo_t *memo, int row, const dp_refined_t *r,
                       int i, int m, double *f, double *cv, double *g);
void dp_refined_free(dp_refined_t *r);
/* Index of design x among the re-evaluated ones, or -1. */
int dp_refined_find(const dp_refined_t *r, const double *x);

/* 1 when the case asks for a re-evaluation (long_record_s > record_s). */
int dp_refine_enabled(const case_t *c);

#endif
