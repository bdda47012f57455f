/* damper_problem — the case as an opt/ problem: set-up, the evaluation of a
 * design, the NSGA-II options and the first population (damper_problem.h).
 * The ranking and the result files are in dp_results.c. */
#include "damper_problem.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "case_io.h"
#include "csv.h"
#include "evaluate.h"
#include "refine.h"
#include "robust.h"
#include "seeding.h"

int dp_design_of(const case_t *c, const double *x, design_t *d)
{
    int level[CASE_NVARS];
    for (int j = 0; j < CASE_NVARS; j++)
        level[j] = (int)x[j] + 1; /* opt/ counts levels from 0, eq. 15 from 1 */
    return case_design_from_levels(c, level, d, NULL);
}

int dp_eval_status(int st)
{
    return errno == ENOMEM ? OPT_EVAL_NOMEM : st;
}

/* The rig's eps_PSD of a design that met the other constraints (f[1], and
 * its standard error and the PSD limit in g): 0, or 2 when the solve failed. */
static int damper_eval_psd(const damper_problem_t *dp, const design_t *d, const double *x,
                           double *f, double *g)
{
    vib_result_t v;
    int rc = vibration_evaluate(dp->vib, dp->c, d, &v, NULL);
    if (!rc && dp->records)
        rc = dp_records_put(dp->records, x, &v.rec, NULL);
    f[1] = v.eps;
    g[DP_G_PSD_SE] = isfinite(v.eps_se) ? -v.eps_se : 0.0; /* 0: unknown (one segment) */
    vib_result_free(&v);
    if (rc)
        return 2; /* a failed solve marks the design failed; the run goes on */
    if (dp->c->constraints.max_psd_error > 0)
        g[2] = f[1] - dp->c->constraints.max_psd_error;
    dp_travel_put(dp->c, v.mount_peak, f, g);
    return 0;
}

int dp_objectives(const case_t *c, bool with_rig)
{
    return !with_rig ? 2 : c->optimizer.travel_objective ? 4 : 3;
}

bool dp_psd_within_limit(const case_t *c, double eps_psd)
{
    return c->constraints.max_psd_error <= 0 || eps_psd <= c->constraints.max_psd_error;
}

bool dp_rig_feasible(const case_t *c, double eps_psd, double mount_peak)
{
    return dp_psd_within_limit(c, eps_psd) && !(dp_travel_excess(c, mount_peak) > 0);
}

dp_verdict_t dp_verdict(const case_t *c, bool qs_feasible, dp_rig_t rig, double eps_psd,
                        double mount_peak)
{
    char limits[200];
    if (!qs_feasible)
        return DP_INFEASIBLE;
    if (rig == DP_RIG_FAILED)
        return DP_RIG_RUN_FAILED;
    if (rig == DP_RIG_SKIPPED)
        return dp_rig_limits(c, limits, sizeof limits) ? DP_NOT_JUDGED : DP_FEASIBLE;
    return dp_rig_feasible(c, eps_psd, mount_peak) ? DP_FEASIBLE : DP_INFEASIBLE;
}

int dp_rig_limits(const case_t *c, char *buf, size_t len)
{
    char a[CSV_NUM_LEN];
    int n = 0;
    buf[0] = '\0';
    if (c->constraints.mount_travel > 0) {
        snprintf(buf, len, "constraints.mount_travel_mm = %s mm",
                 csv_format_double(a, c->constraints.mount_travel / MM));
        n++;
    }
    if (c->constraints.max_psd_error > 0) {
        size_t l = strlen(buf);
        snprintf(buf + l, len - l, "%sconstraints.max_psd_error = %s", n ? " and " : "",
                 csv_format_double(a, c->constraints.max_psd_error));
        n++;
    }
    return n;
}

void dp_verdict_reason(const case_t *c, dp_verdict_t v, char *buf, size_t len)
{
    char limits[200];
    buf[0] = '\0';
    if (v == DP_NOT_JUDGED) {
        int n = dp_rig_limits(c, limits, sizeof limits);
        snprintf(buf, len, "%s need%s the rig run: eps_PSD not computed (--no-psd)", limits,
                 n > 1 ? "" : "s");
    } else if (v == DP_RIG_RUN_FAILED) {
        snprintf(buf, len, "eps_PSD failed: a failed design is not feasible");
    }
}

double dp_travel_excess(const case_t *c, double peak)
{
    double limit = c->constraints.mount_travel;
    return limit > 0 ? (peak - limit) / limit : 0.0;
}

void dp_travel_put(const case_t *c, double peak, double *f, double *g)
{
    g[DP_G_MOUNT] = -peak;
    g[DP_G_TRAVEL] = dp_travel_excess(c, peak);
    if (c->optimizer.travel_objective)
        f[DP_F_TRAVEL] = peak;
}

/* A design's status when the rig must still run (the quasi-static part
 * found it feasible): damper_eval_qs's "not decided". */
#define DP_NEEDS_RIG (-1)

/* The quasi-static part: eps_DF, eps_S, the band, stress and yield
 * constraints; the status (0, 1 failed) when that decides the design (no
 * rig, or infeasible: eps_PSD skipped), else DP_NEEDS_RIG with d set. */
static int damper_eval_qs(const damper_problem_t *dp, const double *x, design_t *d, double *f,
                          double *g)
{
    eval_qs_t r;
    int m = dp_objectives(dp->c, dp->vib != NULL);
    /* a failed design's numbers are 0, not what the buffer held: the memo,
     * the checkpoint and evaluations.csv keep them (its status says failed) */
    for (int j = 0; j < m; j++)
        f[j] = 0.0;
    for (int j = 0; j < DP_NCON; j++)
        g[j] = 0.0;
    if (dp_design_of(dp->c, x, d) || evaluate_quasi_static_cached(dp->c, d, dp->cache, &r, NULL))
        return 1;
    f[0] = r.eps_df;
    f[DP_F_S(m)] = r.eps_s;
    g[0] = dp->c->constraints.force_in_band ? r.band_violation : 0.0;
    g[1] = r.stress_excess; /* PSD, SE, yield, travel (0 above): below, where they apply */
    if (dp_yield_on(dp->c)) {
        double y;
        if (!dp->yield || robust_yield_cached(dp->yield, d, &y, NULL))
            return 1;
        g[DP_G_YIELD] = dp->c->optimizer.min_yield - y;
        if (dp->c->optimizer.yield_objective)
            f[0] = 1.0 - y; /* yield_loss: the robust objective in eps_DF's place */
    }
    if (!dp->vib)
        return 0;
    if (g[0] > 0 || g[1] > 0 || g[DP_G_YIELD] > 0) {
        f[1] = DP_PSD_SKIPPED;
        if (m == 4)
            f[DP_F_TRAVEL] = DP_PSD_SKIPPED;
        return 0;
    }
    return DP_NEEDS_RIG;
}

static int damper_eval_design(const damper_problem_t *dp, const double *x, double *f, double *g)
{
    design_t d;
    int st = damper_eval_qs(dp, x, &d, f, g);
    return st == DP_NEEDS_RIG ? damper_eval_psd(dp, &d, x, f, g) : st;
}

/* A design's status: 0, the design's failure (1 quasi-static, 2 the rig),
 * or OPT_EVAL_NOMEM when an allocation failed during it. */
static int damper_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)worker;
    errno = 0;
    return dp_eval_status(damper_eval_design(ctx, x, f, g));
}

/* The screen (opt_screen_fn): the quasi-static part decides every design
 * that needs no rig run, with the numbers damper_eval gives it. */
static int damper_screen(void *ctx, int worker, const double *x, double *f, double *g, int *st)
{
    (void)worker;
    design_t d;
    errno = 0;
    int s = damper_eval_qs(ctx, x, &d, f, g);
    if (s == DP_NEEDS_RIG)
        return 0;
    *st = dp_eval_status(s);
    return 1;
}

/* A design's record travels with its numbers when it was evaluated on
 * another MPI rank (problem.h's side result): the refine's pruning and
 * pareto.csv's pairings find it on rank 0 as after a threaded run; the
 * serving rank lets its copy go as it packs it. */
static int damper_aux_get(void *ctx, const double *x, double *aux, int cap)
{
    const damper_problem_t *dp = ctx;
    return dp->records ? dp_records_pack(dp->records, x, aux, cap, true) : 0;
}

static int damper_aux_put(void *ctx, const double *x, const double *aux, int n)
{
    const damper_problem_t *dp = ctx;
    return dp->records ? dp_records_put_packed(dp->records, x, aux, n) : 0;
}

int damper_problem_setup(damper_problem_t *dp, const case_t *c, const vibration_t *vib,
                         opt_problem_t *p, err_t *e)
{
    memset(p, 0, sizeof *p);
    memset(dp, 0, sizeof *dp);
    dp->c = c;
    dp->vib = vib;
    int rc = qs_cache_create(&dp->cache, e);
    if (!rc && dp_yield_on(c))
        rc = robust_yield_cache_create(c, dp_yield_samples(c), DP_YIELD_SEED, &dp->yield, e);
    if (!rc && vib) /* the refine's and pareto.csv's paired comparisons */
        rc = dp_records_create(&dp->records, e);
    if (rc) {
        damper_problem_free(dp);
        return err_prefix(e, "damper problem set-up");
    }
    if (c->optimizer.travel_objective && !vib) {
        damper_problem_free(dp);
        return err_set(e, SO_ERR_INPUT,
                       "damper problem set-up: optimizer.travel_objective needs the rig (the "
                       "mount's travel is the rig run's): not with --no-psd");
    }
    p->nvar = CASE_NVARS;
    p->nobj = dp_objectives(c, vib != NULL);
    p->ncon = DP_NCON;
    for (int j = 0; j < CASE_NVARS; j++)
        p->levels[j] = c->levels[j].n;
    p->eval = damper_eval;
    p->screen = damper_screen;
    p->aux_get = damper_aux_get;
    p->aux_put = damper_aux_put;
    p->ctx = dp;
    /* what each value depends on (opt/problem.h, the separable enumeration):
     * eps_DF (or the yield), eps_S and the band, stress and yield
     * constraints on the valve stacks only; eps_PSD, the mount's travel and
     * the rig's constraints on all six (undeclared) */
    p->obj_vars[0] = p->obj_vars[DP_F_S(p->nobj)] = DP_STACK_VARS;
    p->con_vars[0] = p->con_vars[1] = p->con_vars[DP_G_YIELD] = DP_STACK_VARS;
    return SO_OK;
}

int dp_yield_on(const case_t *c)
{
    return c->optimizer.min_yield > 0 || c->optimizer.yield_objective;
}

long dp_yield_samples(const case_t *c)
{
    return c->optimizer.yield_samples > 0 ? c->optimizer.yield_samples : 1000;
}

void damper_problem_free(damper_problem_t *dp)
{
    robust_yield_cache_free(dp->yield);
    dp->yield = NULL;
    qs_cache_free(dp->cache);
    dp->cache = NULL;
    dp_records_free(dp->records);
    dp->records = NULL;
}

void dp_nsga2_options(const case_t *c, nsga2_options_t *o)
{
    const optimizer_params_t *op = &c->optimizer;
    nsga2_default_options(o);
    o->population = op->population;
    o->generations = op->generations;
    o->seed = (uint64_t)op->seed;
    o->threads = op->threads;
    o->pareto_fraction = op->pareto_fraction;
    o->crossover_fraction = op->crossover_fraction;
    o->mutation_rate = op->mutation_rate;
    o->max_evaluations = op->max_evaluations;
    o->max_time = op->max_time;
    o->stall_generations = op->stall_generations;
    o->hv_tolerance = op->hv_tolerance;
    /* progress HV: reference = the first generation's worst feasible value of
     * each objective + 10 % of its value (max(range, |value|): the value, the
     * objectives being >= 0; the named designs alone make a box
     * around #19 that every other front design lies outside of: the HV then
     * stays at 0.008 all run); the objectives are >= 0 (outer absolute values
     * of eq. 11-14), so the box starts at 0 */
    o->hv_ref_designs = 0;
    o->hv_ref_margin = 0.1;
    o->have_hv_ideal = 1;
    for (int j = 0; j < OPT_MAX_OBJ; j++)
        o->hv_ideal[j] = 0.0;
}

int dp_initial_population(const case_t *c, const opt_problem_t *p, nsga2_options_t *o,
                          double *initial, opt_memo_t **warm, int *seeded, err_t *e)
{
    int ni = 0;
    for (int i = 0; i < c->n_designs; i++, ni++)
        for (int j = 0; j < CASE_NVARS; j++)
            initial[ni * CASE_NVARS + j] = c->design[i].level[j] - 1;
    *warm = NULL;
    *seeded = 0;
    if (c->optimizer.seed_weighted_sum) {
        int rc = opt_memo_create(CASE_NVARS, p->nobj, DP_NCON, warm, e), pop_ws;
        pop_ws = o->population / 4 > 8 ? o->population / 4 : 8;
        int ns =
            rc ? -1 : opt_weighted_sum_seeds(p, o, pop_ws, 5, initial + ni * CASE_NVARS, *warm, e);
        if (ns < 0) {
            opt_memo_free(*warm);
            *warm = NULL;
            return err_prefix(e, "first population");
        }
        *seeded = ns;
        ni += ns;
        o->warm = *warm;
    }
    o->n_initial = ni < o->population ? ni : o->population;
    o->initial = initial;
    return SO_OK;
}

/* P0 = the named reference design's objectives, evaluated on case c (its
 * record the one vib was made at). */
/* The objectives of the design at 1-based level[] (named name in messages)
 * for r->m objectives into r->p0, eps_PSD by vib. */
static int design_p0(dp_results_t *r, const case_t *c, const vibration_t *vib,
                     const int level[CASE_NVARS], const char *name, err_t *e)
{
    if (r->m >= 3 && !vib)
        return err_set(e, SO_ERR_INPUT, "%s: eps_PSD needs the rig", name);
    damper_problem_t dp;
    opt_problem_t p;
    int rc = damper_problem_setup(&dp, c, r->m >= 3 ? vib : NULL, &p, e);
    if (rc)
        return rc;
    double x[CASE_NVARS], g[DP_NCON];
    for (int j = 0; j < CASE_NVARS; j++)
        x[j] = level[j] - 1;
    int st = p.eval(p.ctx, 0, x, r->p0, g);
    if (st)
        rc = err_set(e, SO_ERR_RUN, "%s could not be evaluated%s", name,
                     st == OPT_EVAL_NOMEM ? ": out of memory" : "");
    damper_problem_free(&dp);
    return rc;
}

static int reference_p0(dp_results_t *r, const case_t *c, const vibration_t *vib, int k, err_t *e)
{
    char name[sizeof c->preferences.reference + 32];
    snprintf(name, sizeof name, "reference design %s", c->preferences.reference);
    return design_p0(r, c, vib, c->design[k].level, name, e);
}

/* The ranking settings of c (preferences group) into r, P0 the origin. */
static void ranking_of(dp_results_t *r, const case_t *c, int m, const vibration_t *vib)
{
    memset(r, 0, sizeof *r);
    const preference_params_t *pr = &c->preferences;
    r->c = c;
    r->m = m;
    r->pair_vib = m >= 3 ? vib : NULL;
    r->minkowski_c = pr->minkowski_c;
    r->normalize = pr->normalize;
    r->weight[0] = pr->weight_total_discs;
    r->weight[1] = pr->weight_distinct_thickness;
    r->weight[2] = pr->weight_fatigue_life;
}

/* A copy of c at record_s (0: c's own record), or NULL out of memory. */
static case_t *case_at_record(const case_t *c, double record_s, err_t *e)
{
    case_t *at = malloc(sizeof *at);
    if (!at) {
        err_set(e, SO_ERR_RUN, "out of memory");
        return NULL;
    }
    *at = *c;
    if (record_s > 0)
        at->excitation.record = record_s;
    return at;
}

int dp_results_init(dp_results_t *r, const case_t *c, const vibration_t *vib, int m, err_t *e)
{
    ranking_of(r, c, m, vib);
    int k = case_find_design(c, c->preferences.reference);
    if (k < 0)
        return SO_OK;                     /* utopia: the origin (eq. 9) */
    return reference_p0(r, c, vib, k, e); /* a reference design: its own objectives are P0 */
}

int dp_results_init_at(dp_results_t *r, const case_t *c, int m, double record_s, err_t *e)
{
    ranking_of(r, c, m, NULL);
    r->psd_record_s = m >= 3 ? record_s : 0;
    return dp_reference_point(c, m, m >= 3 ? record_s : 0, r->p0, e);
}

/* P0 from c's named design k (reference_p0's words) or, k < 0, from the
 * design at level[], eps_PSD by its own rig at record_s (0: c's record; m < 3:
 * no rig). */
static int point_at(const case_t *c, int k, const int level[CASE_NVARS], int m, double record_s,
                    double p0[4], err_t *e)
{
    memset(p0, 0, sizeof(double) * 4);
    case_t *at = case_at_record(c, m >= 3 ? record_s : 0, e);
    if (!at)
        return SO_ERR_RUN;
    vibration_t *vib = NULL;
    dp_results_t r = {.c = at, .m = m};
    int rc = m >= 3 ? vibration_create(at, true, &vib, e) : SO_OK;
    if (!rc)
        rc = k >= 0 ? reference_p0(&r, at, vib, k, e)
                    : design_p0(&r, at, vib, level, "the design", e);
    if (!rc)
        memcpy(p0, r.p0, sizeof r.p0);
    vibration_free(vib);
    free(at);
    return rc;
}

int dp_reference_point(const case_t *c, int m, double record_s, double p0[4], err_t *e)
{
    int k = case_find_design(c, c->preferences.reference);
    if (k < 0) {
        memset(p0, 0, sizeof(double) * 4);
        return SO_OK; /* utopia: the origin (eq. 9) */
    }
    return point_at(c, k, NULL, m, record_s, p0, e);
}

int dp_design_point(const case_t *c, const int level[CASE_NVARS], int m, double record_s,
                    double p0[4], err_t *e)
{
    memset(p0, 0, sizeof(double) * 4);
    design_t d;
    if (case_design_from_levels(c, level, &d, e))
        return SO_ERR_INPUT;
    return point_at(c, -1, level, m, record_s, p0, e);
}

int dp_results_reference_at(dp_results_t *r, const vibration_t *vib, double record_s, err_t *e)
{
    int k = case_find_design(r->c, r->c->preferences.reference);
    if (k < 0 || r->m < 3)
        return SO_OK; /* the origin, or no eps_PSD: nothing depends on the record */
    case_t *at = case_at_record(r->c, record_s, e);
    if (!at)
        return SO_ERR_RUN;
    int rc = reference_p0(r, at, vib, k, e);
    free(at);
    return rc ? err_prefix(e, "at the %g s record", record_s) : SO_OK;
}
