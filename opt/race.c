#include "race.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pareto.h"

double opt_race_margin(double alpha, double comparisons, double df)
{
    double p = alpha / (comparisons > 1 ? comparisons : 1);
    return df > 0 ? gsl_cdf_tdist_Qinv(p, df) : gsl_cdf_ugaussian_Qinv(p);
}

void opt_race_result_free(opt_race_result_t *r)
{
    free(r->front);
    free(r->value);
    free(r->reached);
    memset(r, 0, sizeof *r);
}

/* The state of one race. */
typedef struct {
    int n, m, raced, ngroups;
    const double *f;
    const int *group;
    const opt_race_options_t *o;
    opt_race_result_t *r;
    int *alive, nalive; /* ids still in the race */
    int *best;          /* per group: its least value at this rung, or -1 */
    double *scratch;    /* values of one batch */
} race_t;

/* a no worse than b in every exact objective */
static int no_worse(const race_t *s, int a, int b)
{
    const double *fa = s->f + (size_t)a * s->m, *fb = s->f + (size_t)b * s->m;
    for (int j = 0; j < s->m; j++)
        if (j != s->raced && fa[j] > fb[j])
            return 0;
    return 1;
}

/* The comparisons a rung can make against a front design (race.h): per
 * group (at most one front design each), the designs no worse than it in
 * every exact objective, its own group's included. */
static double family(const race_t *s)
{
    int *first = s->best, *size = s->best + s->ngroups; /* scratch before the race */
    for (int g = 0; g < s->ngroups; g++)
        first[g] = -1, size[g] = 0;
    for (int i = 0; i < s->n; i++) {
        if (first[s->group[i]] < 0)
            first[s->group[i]] = i;
        size[s->group[i]]++;
    }
    double total = 0;
    for (int g = 0; g < s->ngroups; g++)
        for (int h = 0; first[g] >= 0 && h < s->ngroups; h++)
            if (first[h] >= 0 && no_worse(s, first[h], first[g]))
                total += size[h];
    return total;
}

/* Evaluate the alive designs at rung: the failed ones leave. */
static int run_rung(race_t *s, int rung, err_t *e)
{
    int *st = (int *)(s->best + s->ngroups); /* n ints after best */
    int rc = s->o->evaluate(s->o->ctx, rung, s->nalive, s->alive, s->scratch, st, e);
    if (rc)
        return rc;
    s->r->evaluated[rung] = s->nalive;
    int k = 0;
    for (int i = 0; i < s->nalive; i++) {
        int id = s->alive[i];
        s->r->value[id] = s->scratch[i];
        s->r->reached[id] = st[i] ? -1 : rung;
        if (!st[i])
            s->alive[k++] = id;
    }
    s->nalive = k;
    return SO_OK;
}

/* Drop what some group's best beats with confidence at this rung. */
static int prune(race_t *s, int rung, err_t *e)
{
    for (int g = 0; g < s->ngroups; g++)
        s->best[g] = -1;
    for (int i = 0; i < s->nalive; i++) {
        int id = s->alive[i], g = s->group[id];
        if (s->best[g] < 0 || s->r->value[id] < s->r->value[s->best[g]])
            s->best[g] = id;
    }
    int k = 0;
    for (int i = 0; i < s->nalive; i++) {
        int b = s->alive[i], keep = 1;
        for (int g = 0; keep && g < s->ngroups; g++) {
            int a = s->best[g];
            if (a < 0 || a == b || !(s->r->value[a] < s->r->value[b]) || !no_worse(s, a, b))
                continue;
            double diff, se;
            int rc = s->o->paired(s->o->ctx, rung, a, b, &diff, &se, e);
            if (rc)
                return rc;
            s->r->comparisons++;
            if (isfinite(se) && se > 0 && diff > s->r->k[rung] * se)
                keep = 0;
        }
        if (keep)
            s->alive[k++] = b;
    }
    s->nalive = k;
    return SO_OK;
}

/* The front of the designs that reached the last rung, from its values. */
static int last_front(race_t *s, err_t *e)
{
    int n = s->nalive, m = s->m;
    double *f = malloc(sizeof(double) * (size_t)m * (size_t)(n ? n : 1));
    int *idx = malloc(sizeof(int) * (size_t)(n ? n : 1));
    s->r->front = malloc(sizeof(int) * (size_t)(n ? n : 1));
    if (!f || !idx || !s->r->front) {
        free(f);
        free(idx);
        return err_set(e, SO_ERR_RUN, "race: out of memory for the front");
    }
    for (int i = 0; i < n; i++) {
        int id = s->alive[i];
        memcpy(f + (size_t)m * i, s->f + (size_t)m * id, sizeof(double) * (size_t)m);
        f[(size_t)m * i + s->raced] = s->r->value[id];
    }
    int nf = pareto_filter(f, NULL, n, m, idx, e);
    for (int i = 0; i < nf; i++)
        s->r->front[i] = s->alive[idx[i]];
    s->r->nfront = nf < 0 ? 0 : nf;
    free(f);
    free(idx);
    return nf < 0 ? SO_ERR_RUN : SO_OK;
}

int opt_race_run(int n, int m, int raced, const double *f, const int *group, int ngroups,
                 const opt_race_options_t *o, opt_race_result_t *out, err_t *e)
{
    memset(out, 0, sizeof *out);
    for (int r = 0; r < OPT_RACE_MAX_RUNGS; r++)
        if (!(o->df[r] >= 0))
            return err_set(e, SO_ERR_INPUT, "race: rung %d's degrees of freedom %g (allowed >= 0)",
                           r, o->df[r]);
    if (o->rungs < 1 || o->rungs > OPT_RACE_MAX_RUNGS || !(o->alpha > 0 && o->alpha < 1) ||
        raced < 0 || raced >= m || n < 0 || ngroups < 1 || !o->evaluate || !o->paired)
        return err_set(e, SO_ERR_INPUT, "race: rungs 1..%d, alpha in (0, 1), a raced objective",
                       OPT_RACE_MAX_RUNGS);
    for (int i = 0; i < n; i++)
        if (group[i] < 0 || group[i] >= ngroups)
            return err_set(e, SO_ERR_INPUT, "race: design %d in group %d of %d", i, group[i],
                           ngroups);
    size_t k = (size_t)(n ? n : 1);
    race_t s = {.n = n,
                .m = m,
                .raced = raced,
                .ngroups = ngroups,
                .f = f,
                .group = group,
                .o = o,
                .r = out};
    s.alive = malloc(sizeof(int) * k);
    s.best = malloc(sizeof(int) * (2 * (size_t)ngroups + k)); /* + statuses, sizes */
    s.scratch = malloc(sizeof(double) * k);
    out->value = malloc(sizeof(double) * k);
    out->reached = malloc(sizeof(int) * k);
    int rc = s.alive && s.best && s.scratch && out->value && out->reached
                 ? SO_OK
                 : err_set(e, SO_ERR_RUN, "race: out of memory for %d designs", n);
    double comparisons = rc ? 0 : family(&s) * (o->rungs - 1); /* the Bonferroni count */
    for (int r = 0; !rc && r + 1 < o->rungs; r++)
        out->k[r] = opt_race_margin(o->alpha, comparisons, o->df[r]);
    for (int i = 0; !rc && i < n; i++) {
        s.alive[i] = i;
        out->value[i] = NAN;
        out->reached[i] = -1;
    }
    s.nalive = rc ? 0 : n;
    for (int rung = 0; !rc && rung < o->rungs; rung++)
        if (!(rc = run_rung(&s, rung, e)) && rung + 1 < o->rungs)
            rc = prune(&s, rung, e);
    if (!rc)
        rc = last_front(&s, e);
    free(s.alive);
    free(s.best);
    free(s.scratch);
    if (rc)
        opt_race_result_free(out);
    return rc;
}
