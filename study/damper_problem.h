/* damper_problem — the case as an opt/ problem (damper_problem.c), and what
 * shockopt writes about a front: ranking with the customer's preferences, CSV
 * and result case (dp_results.c). */
#ifndef SHOCKOPT_DAMPER_PROBLEM_H
#define SHOCKOPT_DAMPER_PROBLEM_H

#include <stdint.h>
#include <stdio.h>

#include "case.h"
#include "evaluate.h"
#include "memo.h"
#include "mpi_pool.h"
#include "nsga2.h"
#include "problem.h"
#include "records.h"
#include "vibration.h"

/* g of a design: band violation, stress excess, PSD excess (constraints,
 * <= 0 satisfied), then DP_G_PSD_SE = -(standard error of eps_PSD), never
 * positive so it never constrains: carried in g so that the memo, the
 * checkpoint and any batch backend keep it with the design; then
 * DP_G_YIELD = optimizer.min_yield - yield under the tolerances (robust
 * optimization, study/robust's per-stack yield; 0 when min_yield is 0);
 * DP_G_TRAVEL = (peak mount travel - constraints.mount_travel) / that limit
 * (0 without a limit or without the rig); DP_G_MOUNT = -(the top mount's
 * peak travel on the rig, m), carried like the SE (0: the rig not run). */
#define DP_NCON     7
#define DP_G_BAND   0
#define DP_G_STRESS 1
#define DP_G_PSD    2
#define DP_G_PSD_SE 3
#define DP_G_YIELD  4
#define DP_G_TRAVEL 5
#define DP_G_MOUNT  6
/* 1 for the values g only carries (never constraints) */
#define DP_G_CARRIED(j) ((j) == DP_G_PSD_SE || (j) == DP_G_MOUNT)
/* f of a design with m objectives: eps_DF (or 1 - yield) at 0, eps_PSD at 1
 * (m >= 3), eps_S at DP_F_S(m), the mount travel (m) at DP_F_TRAVEL (m = 4,
 * optimizer.travel_objective) */
#define DP_F_S(m)   ((m) == 2 ? 1 : 2)
#define DP_F_TRAVEL 3
/* eps_PSD of a design that violates the band or stress constraint: its rig
 * simulation is skipped, since no spectrum can make it feasible (constraint-
 * domination compares infeasible designs by their violation only). */
#define DP_PSD_SKIPPED 1e9
/* The variables of the two valve stacks (case.h's VAR_HC .. VAR_NR); the
 * top mount's two are the others */
#define DP_STACK_VARS                                                                              \
    ((uint64_t)1 << VAR_HC | (uint64_t)1 << VAR_NC | (uint64_t)1 << VAR_HR | (uint64_t)1 << VAR_NR)

typedef struct {
    const case_t *c;
    const vibration_t *vib;           /* shared, read-only; NULL: eps_DF and eps_S only */
    qs_cache_t *cache;                /* per-direction quasi-static results (NULL: none) */
    dp_records_t *records;            /* each simulated design's vibration record, for the
                                         paired comparisons of refine.h and pareto.csv
                                         (NULL: without the rig) */
    struct robust_yield_cache *yield; /* per-stack yields for min_yield (NULL: off) */
    opt_mpi_t *mpi;                   /* rank 0 of several: refine's long-record runs go
                                         across the ranks (refine_long.h); NULL: here */
} damper_problem_t;

/* Samples of the min_yield constraint's yield (optimizer.yield_samples, 0 =
 * 1000) and its seed: the yield `shockopt robust --samples N` reports (its
 * default seed 1). */
long dp_yield_samples(const case_t *c);
/* 1 when designs get a yield: optimizer.min_yield > 0 or yield_objective
 * (then f[0] = 1 - yield, "yield_loss", in eps_DF's place). */
int dp_yield_on(const case_t *c);
#define DP_YIELD_SEED 1

/* The objectives of c with the rig (with_rig) or without: 2, 3, or 4 with
 * optimizer.travel_objective. */
int dp_objectives(const case_t *c, bool with_rig);

/* eps_PSD within the case's limit (constraints.max_psd_error; 0 = no limit). */
bool dp_psd_within_limit(const case_t *c, double eps_psd);
/* The rig's constraints of a design: the PSD limit and the top mount's travel
 * limit (dp_travel_excess) on its eps_PSD and peak travel (m). */
bool dp_rig_feasible(const case_t *c, double eps_psd, double mount_peak);

/* A design's verdict on every constraint of the case: the one rule of eval
 * (text, side by side, CSV, JSON), eval --designs, sweep, report and the
 * TUI's Design screen.  The
 * rig's limits (constraints.max_psd_error, constraints.mount_travel_mm) are
 * judged on its run alone: without it (--no-psd) a design that meets the
 * quasi-static constraints is not judged, never FEASIBLE; a failed rig run
 * (the design's or the target's) is a failed design, not feasible. */
typedef enum {
    DP_RIG_SKIPPED, /* not run (--no-psd) */
    DP_RIG_FAILED,  /* eps_PSD failed */
    DP_RIG_RAN,
} dp_rig_t;
typedef enum {
    DP_FEASIBLE,
    DP_INFEASIBLE,     /* a constraint violated */
    DP_RIG_RUN_FAILED, /* eps_PSD failed: not feasible */
    DP_NOT_JUDGED,     /* the quasi-static constraints hold; a rig limit is set, the rig not run */
} dp_verdict_t;
/* qs_feasible: the quasi-static constraints (eval_qs_t.feasible); eps_psd
 * and mount_peak (m) count with DP_RIG_RAN only. */
dp_verdict_t dp_verdict(const case_t *c, bool qs_feasible, dp_rig_t rig, double eps_psd,
                        double mount_peak);
/* The rig limits the case sets, by their keys ("constraints.mount_travel_mm =
 * 0.5 mm and constraints.max_psd_error = 0.1"; "" when none); their count. */
int dp_rig_limits(const case_t *c, char *buf, size_t len);
/* Why a verdict is not a judgement on every constraint, for the reports:
 * DP_NOT_JUDGED "constraints.mount_travel_mm = 0.5 mm needs the rig run:
 * eps_PSD not computed (--no-psd)", DP_RIG_RUN_FAILED "eps_PSD failed: a failed
 * design is not feasible"; "" for the others. */
void dp_verdict_reason(const case_t *c, dp_verdict_t v, char *buf, size_t len);

/* A design's peak mount travel on the rig (m) into g (DP_G_MOUNT, and
 * DP_G_TRAVEL against constraints.mount_travel) and, with
 * optimizer.travel_objective, f[DP_F_TRAVEL]: one rule for the screening
 * and the long record. */
void dp_travel_put(const case_t *c, double peak, double *f, double *g);
/* The travel constraint of a peak travel (m): (peak - limit) / limit, <= 0
 * met; 0 without a limit (constraints.mount_travel 0). */
double dp_travel_excess(const case_t *c, double peak);

/* Objectives: eps_DF (1 - yield with optimizer.yield_objective), [eps_PSD,] eps_S
 * [, the mount travel (optimizer.travel_objective)].  Variables: the
 * six level indices (0-based).  SO_OK, or SO_ERR_RUN (out of memory for the
 * quasi-static cache, the yield cache or the vibration records) with e set,
 * "damper problem set-up: ...", and nothing left to free.  A design whose
 * evaluation runs out of memory gets OPT_EVAL_NOMEM (the run stops), one that
 * fails to evaluate for any other reason is a failed design. */
int damper_problem_setup(damper_problem_t *dp, const case_t *c, const vibration_t *vib,
                         opt_problem_t *p, err_t *e);
/* Free what setup allocated (the quasi-static cache). */
void damper_problem_free(damper_problem_t *dp);

/* The design of a level vector as opt/ holds it (0-based levels): SO_OK, or
 * SO_ERR_INPUT outside the case's levels. */
int dp_design_of(const case_t *c, const double *x, design_t *d);
/* The design's values in the files' units (thickness mm, discs, factors) and
 * their columns' names (pareto.csv, evaluations.csv, eval --designs, eval
 * --json), x1..x6's order: the one place that says them. */
extern const char *const dp_value_cols[CASE_NVARS];
void dp_design_file_values(const design_t *d, double v[CASE_NVARS]);
/* The status of an evaluation made with errno cleared before it and
 * returning st (0 or a failed design's code): OPT_EVAL_NOMEM when an
 * allocation failed on the way (errno ENOMEM), whatever it returned: a
 * module may have taken the failure for a verdict (a yield sample counted
 * out of band); no verdict on the design then, the run stops. */
int dp_eval_status(int st);

/* NSGA-II options from the case's optimizer group (callers override what
 * their command line or screen sets). */
void dp_nsga2_options(const case_t *c, nsga2_options_t *o);

/* The first population (paper §4): the case's named designs and, with
 * optimizer.seed_weighted_sum, the best designs of short weighted-sum runs.
 * initial holds DP_MAX_INITIAL designs; *warm (free with opt_memo_free; NULL
 * when there was no seeding) gets the seeding's evaluations for o->warm;
 * *seeded the designs the weighted-sum runs added.  Sets o->initial,
 * o->n_initial and o->warm.  SO_OK (a cancel during the seeding too: fewer
 * seeds), or SO_ERR_RUN (out of memory) with e set, "first population: ...",
 * and *warm NULL: a first population without the seeds would be another run. */
#define DP_MAX_INITIAL (CASE_MAX_DESIGNS + OPT_MAX_OBJ + 1)
int dp_initial_population(const case_t *c, const opt_problem_t *p, nsga2_options_t *o,
                          double *initial, opt_memo_t **warm, int *seeded, err_t *e);

/* A front to report. */
typedef struct {
    const case_t *c;
    int m;                  /* objectives: 2, 3 or 4 (DP_F_S, DP_F_TRAVEL) */
    const opt_memo_t *memo; /* every evaluation, or NULL */
    int n;
    const double *x, *f, *g; /* the front: n x 6, n x m, n x DP_NCON */
    /* the long-record re-evaluation (refine.h), or NULL: evaluations.csv
     * gets both fidelities, pareto.csv says which record its eps_PSD is from */
    const struct dp_refined *refined;
    double psd_record_s; /* record length of the front's eps_PSD values */
    /* ranking (eq. 10 and preferences) */
    double minkowski_c;
    int normalize;
    double p0[4];     /* reference point */
    double weight[3]; /* total discs, distinct thicknesses, fatigue life */
    /* '#' lines written first in pareto.csv and evaluations.csv (what made
     * them: version, case, settings), or NULL */
    const char *comment;
    /* the paired comparison against rank 1 (dp_pair_vs_first): the
     * screening record's vibration_t (dp_results_init sets it) and the run's
     * records (damper_problem_t.records); a refined front brings its own.
     * NULL: pareto.csv's eps_psd_vs_rank1 columns are blank */
    const vibration_t *pair_vib;
    dp_records_t *pair_records;
} dp_results_t;

/* Ranking settings from the case (preferences group; reference = utopia or a
 * named design's objectives, computed here). */
int dp_results_init(dp_results_t *r, const case_t *c, const vibration_t *vib, int m, err_t *e);
/* The same for a front read from a file whose eps_PSD is from record_s (0:
 * none, or the case's): P0 made there (dp_reference_point, its own rig run),
 * r->psd_record_s set; no paired columns (pair_vib NULL). */
int dp_results_init_at(dp_results_t *r, const case_t *c, int m, double record_s, err_t *e);
/* P0 of a named reference design again, on the record the front's eps_PSD
 * values come from (vib: made at record_s; the refine's long record): a
 * reference scored on the screening record against a long-record front was
 * no distance from itself (found by review: #19 on the front, 0.0014 from
 * its own P0). */
int dp_results_reference_at(dp_results_t *r, const vibration_t *vib, double record_s, err_t *e);
/* The same point for a front read elsewhere (the TUI's): c's named reference
 * design's objectives for m objectives, eps_PSD at record_s (0: c's own
 * record), or the origin; into p0[4]. */
int dp_reference_point(const case_t *c, int m, double record_s, double p0[4], err_t *e);
/* The same point from a design given by its 1-based levels (the TUI's
 * Design screen's design as the reference): its objectives, eps_PSD by its
 * own rig at record_s (0: c's record) — a refined front's long record, where
 * the screen's own eps_PSD is from c's record. */
int dp_design_point(const case_t *c, const int level[CASE_NVARS], int m, double record_s,
                    double p0[4], err_t *e);

/* Score each front member: normalized Minkowski distance + sum of weighted
 * preference terms (each in [0, 1]: total discs, distinct thicknesses - 1,
 * 1 - normalized log10 life).  order[] sorts by score (best first).
 * SO_OK, or SO_ERR_RUN when out of memory, with e set. */
int dp_rank(const dp_results_t *r, double *dist, double *score, int *order, err_t *e);
/* order[] of n scores, ascending, NaN last, ties by index: O(n log n)
 * (qsort); SO_ERR_RUN without memory, with e set. */
int dp_rank_order(const double *score, int n, int *order, err_t *e);

/* Each front row's eps_PSD minus rank 1's (order[0]) and the paired standard
 * error of that difference (vibration_paired_diff: the jackknife of the
 * per-segment differences on the common excitation), from the records of
 * the record the front's eps_PSD is from (the refined front's long ones, or
 * the screening's, a missing one simulated again); rank 1 itself 0 and 0;
 * NAN where there is no eps_PSD or no record to pair.  SO_OK, or
 * SO_ERR_RUN when out of memory, with e set. */
int dp_pair_vs_first(const dp_results_t *r, const int *order, double *diff, double *se, err_t *e);

/* pareto.csv and evaluations.csv: results->comment, a header line, one row
 * a design; numbers as csv_format_double; evaluations.csv's feasible column
 * is 1 or 0 (blank for a failed evaluation), its eps_PSD cells blank where
 * the rig was not run. */
int dp_write_pareto(FILE *fp, const void *results);
int dp_write_evaluations(FILE *fp, const void *results);
/* DIR/result.cfg: the case with the top-ranked design as reference_design "optimum". */
int dp_write_result_case(const char *dir, const dp_results_t *r, const char *note, err_t *e);

/* Read a pareto.csv written by dp_write_pareto into x (n x 6, 0-based levels),
 * f (n x m) and g (n x DP_NCON); returns n, or -1 with a message (also when
 * its '# settings' line names other objectives than the case gives). */
int dp_read_pareto(const char *path, const case_t *c, double **x, double **f, double **g, int *m,
                   err_t *e);
/* The record length the front's eps_PSD values are from (its psd_record_s
 * column), 0 when it has none (no rig, or an older file); SO_ERR_INPUT for
 * rows of different records. */
int dp_pareto_record(const char *path, double *record_s, err_t *e);

/* Write DIR/NAME atomically (atomic_file) with writer; e names the failed step. */
int dp_write_atomic(const char *dir, const char *name, int (*writer)(FILE *f, const void *arg),
                    const void *arg, err_t *e);

#endif
