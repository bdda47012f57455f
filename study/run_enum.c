/* run_enum — the enumerations' steps of the run object (run.h): every
 * design and the front of them, or the separable race (dp_race.h); their
 * front as the run's results.  Split from run.c (its set-up, steps and end)
 * to keep each file to one subject. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dp_race.h"
#include "enumerate.h"
#include "pareto.h"
#include "pool.h"
#include "run_impl.h"

static int memo_front(run_t *r, int *nf, err_t *e)
{
    const opt_memo_t *memo = r->memo;
    int n = opt_memo_count(memo), m = r->prob.nobj, rc = SO_OK;
    double *f = malloc(sizeof(double) * (size_t)(n ? n : 1) * m);
    double *cv = malloc(sizeof(double) * (size_t)(n ? n : 1));
    int *idx = malloc(sizeof(int) * (size_t)(n ? n : 1));
    for (int i = 0; f && cv && idx && i < n; i++) {
        memcpy(f + (size_t)i * m, opt_memo_f(memo, i), sizeof(double) * m);
        double v = opt_memo_status(memo, i) ? INFINITY : 0;
        for (int j = 0; j < DP_NCON; j++)
            v += fmax(0.0, opt_memo_g(memo, i)[j]);
        cv[i] = v;
    }
    *nf = f && cv && idx ? pareto_filter(f, cv, n, m, idx, NULL) : -1;
    if (*nf >= 0) {
        r->fx = malloc(sizeof(double) * (size_t)(*nf ? *nf : 1) * CASE_NVARS);
        r->ff = malloc(sizeof(double) * (size_t)(*nf ? *nf : 1) * m);
        r->fg = malloc(sizeof(double) * (size_t)(*nf ? *nf : 1) * DP_NCON);
    }
    if (*nf < 0 || !r->fx || !r->ff || !r->fg)
        rc = err_set(e, SO_ERR_RUN, "out of memory for %d designs", n);
    for (int a = 0; !rc && a < *nf; a++) {
        memcpy(r->fx + (size_t)a * CASE_NVARS, opt_memo_x(memo, idx[a]),
               sizeof(double) * CASE_NVARS);
        memcpy(r->ff + (size_t)a * m, opt_memo_f(memo, idx[a]), sizeof(double) * m);
        memcpy(r->fg + (size_t)a * DP_NCON, opt_memo_g(memo, idx[a]), sizeof(double) * DP_NCON);
    }
    free(f);
    free(cv);
    free(idx);
    return rc;
}

/* progress.cfg's front (runs list / show, the TUI's Runs screen): its size
 * and each objective's best value over it, as an optimization's generations
 * report them (nsga2's front_stats). */
static void front_progress(run_t *r, int n, const double *f)
{
    int m = r->p.m < OPT_MAX_OBJ ? r->p.m : OPT_MAX_OBJ;
    r->p.front_size = n;
    for (int j = 0; j < m; j++) {
        r->p.best[j] = n > 0 ? INFINITY : 0.0;
        for (int i = 0; i < n; i++)
            r->p.best[j] = fmin(r->p.best[j], f[(size_t)i * r->p.m + j]);
    }
}

/* The front of every evaluation as the run's results (the files are written
 * at the end, run_finish, after the refine); cancelled: a partial front. */
static int enumerate_front(run_t *r, bool cancelled, err_t *e)
{
    int nf = 0, rc;
    if ((rc = memo_front(r, &nf, e)) || (r->o.dir && (rc = run_results_init(r, e))))
        return rc;
    r->res.memo = r->memo;
    r->res.n = nf;
    r->res.x = r->fx;
    r->res.f = r->ff;
    r->res.g = r->fg;
    front_progress(r, nf, r->ff);
    r->p.stop = cancelled ? NSGA2_CANCELLED : NSGA2_EVALUATIONS;
    snprintf(r->note, sizeof r->note, "%s",
             cancelled ? "top-ranked design of a cancelled enumerate (partial front)"
                       : "top-ranked design of the exact front (enumerate)");
    return SO_OK;
}

/* Every design, the front of them. */
int run_step_enumerate(run_t *r, err_t *e)
{
    /* a batch is a barrier for the ranks: give each rank as many designs */
    int rc = opt_enumerate(&r->prob, r->pool, 512 * opt_mpi_size(r->o.mpi), r->memo, r->o.cancel,
                           run_on_batch, r, &r->done, e);
    r->p.evaluations = r->p.unique = r->done;
    return rc ? rc : enumerate_front(r, atomic_load(r->o.cancel), e);
}

/* The long-record front's results (the refine's or the race's). */
int run_use_refined(run_t *r, err_t *e)
{
    const dp_refined_t *d = r->refined;
    if (r->res.c && dp_results_reference_at(&r->res, d->vib, d->record_s, e))
        return SO_ERR_RUN; /* the front stays the short record's: nothing written of it */
    r->res.n = d->nf;
    r->res.x = d->fx;
    r->res.f = d->ff;
    r->res.g = d->fg;
    r->res.refined = d;
    r->res.psd_record_s = d->record_s;
    /* progress.cfg's front (runs show, the TUI's refine note) is the
     * results' from now on, not the last generation's short-record one */
    front_progress(r, d->nf, d->ff);
    return SO_OK;
}

/* Every design as the separable enumeration sees it: the memo, the
 * long-record front; a cancel keeps the memo's short-record front. */
int run_step_race(run_t *r, err_t *e)
{
    dp_race_stats_t st;
    run_say(r, false, "separable enumerate: the stacks quasi-static, each pair's mounts raced");
    r->p.state = RUN_REFINING;
    int rc = dp_race_enumerate(&r->dp, &r->prob, r->pool, r->so.threads, r->o.cancel, run_on_refine,
                               r, r->memo, &r->refined, &st, e);
    r->p.state = RUN_RUNNING;
    r->done = opt_memo_count(r->memo);
    r->p.evaluations = r->p.unique = r->done;
    bool cancelled = run_cancelled(r);
    if (cancelled) {
        dp_refined_free(r->refined);
        r->refined = NULL;
    }
    if (rc && !cancelled)
        return rc;
    if ((rc = enumerate_front(r, cancelled, e)) || cancelled)
        return rc;
    run_log_race(r, &st);
    if (r->refined) {
        if ((rc = run_use_refined(r, e)))
            return rc;
        run_say(
            r, true,
            "separable enumerate: %ld designs, %ld pairs feasible, %ld at %g s, %d on the front",
            r->done, st.feasible, st.rig_runs[st.rungs - 1], r->refined->record_s, r->refined->nf);
    }
    return SO_OK;
}
