/* nsga2_progress — what NSGA-II says of a run between generations: the
 * progress record (front size, best values, the normalized hypervolume in
 * its fixed box) and the stop rules that read it.  Part of nsga2
 * (nsga2_impl.h). */
#include <math.h>
#include <stdlib.h>

#include "nsga2_impl.h"

/* The progress HV's box, from the first generation with a feasible design
 * (see nsga2_options_t). */
static void set_box(nsga2_t *s)
{
    const nsga2_options_t *o = &s->o;
    int nd = o->hv_ref_designs < o->n_initial ? o->hv_ref_designs : o->n_initial;
    if (nd > s->N)
        nd = s->N;
    int any = 0;
    for (int i = 0; i < s->N; i++)
        any |= s->st[i] == 0 && s->cv[i] <= 0;
    if (!any)
        return;
    for (int j = 0; j < s->m; j++) {
        double lo = INFINITY, hi = -INFINITY, named = -INFINITY;
        for (int i = 0; i < s->N; i++) {
            if (s->st[i] != 0 || s->cv[i] > 0)
                continue;
            double v = s->f[(size_t)i * s->m + j];
            lo = fmin(lo, v);
            hi = fmax(hi, v);
            if (i < nd)
                named = fmax(named, v);
        }
        double mg = o->hv_ref_margin > 0 ? o->hv_ref_margin : 0.1, r;
        s->box_free[j] = o->have_hv_ideal ? 0 : NSGA2_BOX_IDEAL_FREE;
        if (o->have_hv_ref)
            r = o->hv_ref[j];
        else if (isfinite(named) && named != 0)
            r = named + mg * fabs(named);
        else {
            double w = fmax(hi - lo, fabs(hi));
            r = hi + mg * (w > 0 ? w : 1.0);
            s->box_free[j] |= NSGA2_BOX_REF_FREE;
        }
        s->ref[j] = r;
        if (o->have_hv_ideal)
            s->ideal[j] = o->hv_ideal[j];
        else
            s->ideal[j] = lo < r ? lo - (r - lo) : r - 1.0;
        if (!(s->ideal[j] < s->ref[j]))
            s->ideal[j] = s->ref[j] - 1.0; /* a degenerate box: unit width */
    }
    s->have_ref = 1;
    s->box_gen = s->gen;
}

/* The box widened to hold the archive's n members f where it has one beyond
 * it, by set_box's rules, at the ends set_box took from the first generation
 * (box_free; the options' ends and the named designs' reference stay): a
 * member beyond the reference adds nothing to the HV and one below the ideal
 * is clipped to it, so the HV could not see the front's progress there
 * (found by review: a sparse first generation's small box stopped a run
 * whose front still grew).  The HV history before it is in the old box: the
 * stall window starts again at this generation (box_gen).  Returns whether
 * it widened. */
static int widen_box(nsga2_t *s, const double *f, int n)
{
    const nsga2_options_t *o = &s->o;
    double mg = o->hv_ref_margin > 0 ? o->hv_ref_margin : 0.1;
    int widened = 0;
    for (int j = 0; j < s->m; j++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < n; i++) {
            lo = fmin(lo, f[(size_t)i * s->m + j]);
            hi = fmax(hi, f[(size_t)i * s->m + j]);
        }
        if ((s->box_free[j] & NSGA2_BOX_REF_FREE) && hi > s->ref[j]) {
            double w = fmax(hi - lo, fabs(hi));
            s->ref[j] = hi + mg * (w > 0 ? w : 1.0);
            widened = 1;
        }
        if ((s->box_free[j] & NSGA2_BOX_IDEAL_FREE) && lo < s->ideal[j]) {
            s->ideal[j] = lo - (s->ref[j] - lo);
            widened = 1;
        }
    }
    if (widened)
        s->box_gen = s->gen;
    return widened;
}

/* Archive members beyond the box [ideal, ref] in some objective. */
static int count_outside(const nsga2_t *s, const double *f, int n)
{
    int outside = 0;
    for (int i = 0; s->have_ref && i < n; i++) {
        int out = 0;
        for (int j = 0; j < s->m; j++)
            out |= f[(size_t)i * s->m + j] > s->ref[j] || f[(size_t)i * s->m + j] < s->ideal[j];
        outside += out;
    }
    return outside;
}

/* The archive's n members' hypervolume in the box, normalized: *hv in
 * [0, 1] (exact for any number of objectives: pareto_hypervolume's WFG
 * beyond three; a 4-objective archive of 1000 members costs ~30 ms).  SO_OK,
 * or SO_ERR_RUN (out of memory) with s->err set. */
static int progress_hv(nsga2_t *s, const double *f, int n, double *hv)
{
    double t0 = nsga2_now();
    *hv = 0;
    if (!s->have_ref)
        n = 0;
    if (n > s->hvcap) {
        double *b = realloc(s->hvbuf, sizeof(double) * (size_t)n * s->m);
        if (!b)
            return err_set(&s->err, SO_ERR_RUN,
                           "optimizer: out of memory for the hypervolume of %d designs", n);
        s->hvbuf = b;
        s->hvcap = n;
    }
    if (n > 0) {
        double vol = 1;
        for (int j = 0; j < s->m; j++)
            vol *= s->ref[j] - s->ideal[j];
        for (size_t i = 0; i < (size_t)n * s->m; i++)
            s->hvbuf[i] = fmax(f[i], s->ideal[i % s->m]); /* clipped to the box */
        double v = pareto_hypervolume(s->hvbuf, n, s->m, s->ref);
        if (v < 0)
            return err_set(&s->err, SO_ERR_RUN,
                           "optimizer: out of memory for the hypervolume of %d designs", n);
        *hv = fmin(fmax(v / vol, 0.0), 1.0);
    }
    s->timing.hv += nsga2_now() - t0;
    return SO_OK;
}

/* What the progress record says of the archive: size, best values, HV
 * (the archive of three or more objectives is filtered on reading). */
static int front_stats(nsga2_t *s)
{
    opt_progress_t *p = &s->prog;
    double t0 = nsga2_now();
    const double *x, *f;
    int na = opt_archive_get(s->archive, &x, &f, NULL, &s->err);
    if (na < 0)
        return s->err.code;
    p->front_size = na;
    s->outside = count_outside(s, f, na);
    if (s->outside > 0 && widen_box(s, f, na))
        s->outside = count_outside(s, f, na); /* fixed ends may still leave some out */
    for (int j = 0; j < s->m; j++) {
        p->best[j] = INFINITY;
        for (int i = 0; i < na; i++)
            p->best[j] = fmin(p->best[j], f[(size_t)i * s->m + j]);
    }
    s->timing.archive += nsga2_now() - t0;
    int rc = progress_hv(s, f, na, &p->hv);
    if (rc)
        return rc;
    s->hv_gen = s->gen;
    if (s->gen >= 0 && s->gen <= s->o.generations)
        s->hv[s->gen] = p->hv;
    return SO_OK;
}

int nsga2_update_progress(nsga2_t *s)
{
    opt_progress_t *p = &s->prog;
    if (!s->have_ref && s->gen >= 0)
        set_box(s);
    p->generation = s->gen;
    p->evaluations = s->evaluations;
    p->unique = s->unique;
    /* the front's figures only when something reads them */
    s->hv_gen = -2;
    int rc = s->o.progress || s->o.stall_generations > 0 ? front_stats(s) : SO_OK;
    if (rc)
        return rc;
    p->elapsed = s->elapsed_before + nsga2_now() - s->t0;
    p->eta = s->gen > 0 ? p->elapsed / (s->gen + 1) * (s->o.generations - s->gen) : 0;
    if (s->o.progress)
        s->o.progress(p, s->o.progress_arg);
    return SO_OK;
}

nsga2_stop_t nsga2_check_stop(const nsga2_t *s)
{
    if (s->o.cancel && atomic_load(s->o.cancel))
        return NSGA2_CANCELLED;
    if (s->gen >= s->o.generations)
        return NSGA2_GENERATIONS;
    if (s->o.max_evaluations > 0 && s->unique >= s->o.max_evaluations)
        return NSGA2_EVALUATIONS;
    if (s->o.max_time > 0 && s->prog.elapsed >= s->o.max_time)
        return NSGA2_TIME;
    /* the window compares HVs of one box: it starts where the box was fixed
     * or last widened (widen_box); while a front member lies beyond an end
     * the options or the named designs fixed, the HV cannot tell progress */
    int w = s->o.stall_generations;
    if (w > 0 && s->have_ref && s->gen - s->box_gen >= w && s->outside == 0) {
        double now_hv = s->hv[s->gen], then = s->hv[s->gen - w];
        if (now_hv - then <= s->o.hv_tolerance * fmax(fabs(now_hv), 1e-300))
            return NSGA2_STALL;
    }
    return NSGA2_RUNNING;
}

nsga2_stop_t nsga2_resumed(nsga2_t *s, double elapsed_before)
{
    s->elapsed_before = elapsed_before;
    s->t0 = nsga2_now();
    s->stop = NSGA2_RUNNING;
    if (nsga2_update_progress(s))
        return s->stop = NSGA2_FAILED;
    return s->stop = nsga2_check_stop(s);
}

const opt_progress_t *nsga2_progress(nsga2_t *s)
{
    if (s->hv_gen != s->gen && front_stats(s))
        s->stop = NSGA2_FAILED; /* nsga2_step and nsga2_error report it */
    return &s->prog;
}

int nsga2_hv_box(const nsga2_t *s, double *ref, double *ideal, int *generation)
{
    for (int j = 0; j < s->m; j++) {
        ref[j] = s->have_ref ? s->ref[j] : 0;
        ideal[j] = s->have_ref ? s->ideal[j] : 0;
    }
    *generation = s->have_ref ? s->box_gen : -1;
    return s->have_ref;
}
