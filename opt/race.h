/* race — the search of a separable problem (problem.h: obj_vars), issue 22.
 * The designs come in groups: every objective but one ("raced") depends on
 * the outer variables only, so within a group they are equal and known
 * exactly; the raced objective is a noisy estimate whose error shrinks with
 * the fidelity (a longer record), and two designs' estimates at the same
 * fidelity can be compared paired (common random numbers), with a standard
 * error of their difference.
 *
 * Successive halving over the fidelities 0 .. rungs - 1: every design is
 * evaluated at rung 0; at each rung but the last, design b is dropped when
 * some group's best design a at that rung (the least raced value) is no
 * worse in every exact objective and its paired difference value(b) -
 * value(a) exceeds k standard errors; the designs left are evaluated at the
 * next rung.  The front is made from the last rung's values only.
 *
 * The margin k: a design b on the last rung's front has, against every a
 * that is no worse in the exact objectives, a true difference <= 0 (else a
 * would dominate it).  With the estimate of a difference normal about the
 * last rung's difference and its standard error no larger than the one
 * estimated (a longer record continues a shorter one: the rung's error
 * includes the last rung's), one comparison drops b with a chance of at most
 * Q(k) = P(Z > k) — with the standard error taken as exact; estimated with
 * df degrees of freedom (e.g. a delete-one jackknife over M blocks: M - 1), the ratio is
 * Student's t and the chance at most T_df(k) = P(T_df > k), so each rung has
 * its own margin k_r from its df_r.  The front holds at most one design per group (ties
 * aside), and the design of group G can only be compared with the designs
 * of the groups no worse than G in every exact objective (G's own
 * included), at each of the rungs - 1 rungs that drop; which of them are
 * compared (a group's best at the rung) may depend on the data, the union
 * bound counts them all.  Bonferroni over those sum_G n(G) * (rungs - 1)
 * comparisons gives k_r = T_df_r^-1(alpha / that count) (Q^-1 where df_r is
 * 0), so the chance that the race drops any front design is at most alpha.  Without a dropped front
 * design the last rung's front of the designs left is the front of all
 * designs at the last rung (every other design is dominated by a front
 * design, which is left). */
#ifndef OPT_RACE_H
#define OPT_RACE_H

#include "err.h"

#define OPT_RACE_MAX_RUNGS 8

typedef struct {
    int rungs;    /* 1 .. OPT_RACE_MAX_RUNGS; the last is the front's fidelity */
    double alpha; /* family-wise chance of dropping a front design, (0, 1) */
    /* Evaluate designs id[0..n) at rung r: value[i], status[i] (0, or a
     * failed design: it leaves the race).  SO_OK, or an error (a cancel, out
     * of memory) with e set: the race stops with it. */
    int (*evaluate)(void *ctx, int rung, int n, const int *id, double *value, int *status,
                    err_t *e);
    /* value(b) - value(a) at rung r and its paired standard error (not
     * finite or <= 0: unknown, no verdict).  SO_OK or an error as above. */
    int (*paired)(void *ctx, int rung, int a, int b, double *diff, double *se, err_t *e);
    void *ctx;
    /* the degrees of freedom of rung r's standard errors; 0: taken as exact
     * (every entry >= 0, the unused rungs' too: zero-initialize) */
    double df[OPT_RACE_MAX_RUNGS];
} opt_race_options_t;

typedef struct {
    double k[OPT_RACE_MAX_RUNGS];       /* each rung's margin in standard errors (not the last's) */
    long evaluated[OPT_RACE_MAX_RUNGS]; /* designs evaluated at each rung */
    long comparisons;                   /* paired comparisons made */
    int nfront, *front;                 /* the front: design ids, ascending */
    double *value;                      /* n: each design's value at its last rung */
    int *reached;                       /* n: the last rung it was evaluated at, -1 failed */
} opt_race_result_t;

/* The margin k for alpha over `comparisons` comparisons, standard errors of
 * df degrees of freedom: T_df^-1(alpha / comparisons), Student's t (GSL's
 * gsl_cdf_tdist_Qinv); df 0: taken as exact, Q^-1 of the normal. */
double opt_race_margin(double alpha, double comparisons, double df);

/* Race n designs: f (n x m, row-major; column `raced` is ignored) the exact
 * objectives, group[i] in 0..ngroups-1.  SO_OK with out filled (free with
 * opt_race_result_free); SO_ERR_INPUT (bad options), SO_ERR_RUN (out of
 * memory) or the callbacks' error, with e set. */
int opt_race_run(int n, int m, int raced, const double *f, const int *group, int ngroups,
                 const opt_race_options_t *o, opt_race_result_t *out, err_t *e);
void opt_race_result_free(opt_race_result_t *r);

#endif
