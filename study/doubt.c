/* doubt — a front under the model's uncertain parameters (doubt.h). */
#include "doubt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "csv.h"
#include "pareto.h"
#include "pool.h"
#include "units.h"
#include "vibration.h"

typedef struct {
    const char *name, *key, *unit;
    double scale; /* SI -> unit */
} param_info_t;

static const param_info_t params[UNC_COUNT] = {
    [UNC_TOP_MOUNT_DAMPING] = {"top_mount_damping", "top_mount.damping_Ns_per_m", "N s/m", 1},
    [UNC_FRICTION_SMOOTHING] = {"friction_smoothing", "damper.friction_smoothing_velocity_m_per_s",
                                "mm/s", MM},
    [UNC_SEAL_FRICTION] = {"seal_friction", "damper.coulomb_friction_N", "N", 1},
    [UNC_CHECK_RAMP] = {"check_ramp",
                        "restrictions.check_open_pressure_bar, check_full_pressure_bar", "bar",
                        BAR},
    [UNC_BULK_MODULUS] = {"bulk_modulus", "fluid.bulk_modulus_Pa", "GPa", 1e9},
    [UNC_GAS_MASS_RATIO] = {"entrained_gas", "fluid.gas_oil_mass_ratio", "", 1},
};

const char *doubt_param_name(int p)
{
    return p >= 0 && p < UNC_COUNT ? params[p].name : "nominal";
}
const char *doubt_param_key(int p)
{
    return p >= 0 && p < UNC_COUNT ? params[p].key : "";
}
const char *doubt_param_unit(int p)
{
    return p >= 0 && p < UNC_COUNT ? params[p].unit : "";
}
double doubt_param_scale(int p)
{
    return p >= 0 && p < UNC_COUNT ? params[p].scale : 1;
}

const char *doubt_side_name(int side)
{
    return side == DOUBT_LOW ? "low" : side == DOUBT_HIGH ? "high" : "nominal";
}

/* The parameter's place in a case (the ramp: its opening pressure; *full
 * its full-open one). */
static double *param_at(case_t *c, int p, double **full)
{
    *full = NULL;
    switch (p) {
    case UNC_TOP_MOUNT_DAMPING:
        return &c->top_mount.damping;
    case UNC_FRICTION_SMOOTHING:
        return &c->damper.friction_smoothing_velocity;
    case UNC_SEAL_FRICTION:
        return &c->damper.coulomb_friction;
    case UNC_CHECK_RAMP:
        *full = &c->restriction.check_full_pressure;
        return &c->restriction.check_open_pressure;
    case UNC_BULK_MODULUS:
        return &c->fluid.bulk_modulus;
    default:
        return &c->fluid.gas_mass_ratio;
    }
}

double doubt_param_nominal(const case_t *c, int p, double *value2)
{
    double *full;
    const double *at = param_at((case_t *)c, p, &full); /* read only */
    *value2 = full ? *full : 0;
    return *at;
}

void doubt_value_text(const doubt_variant_t *v, char *buf, size_t n)
{
    double s = doubt_param_scale(v->param);
    const char *u = doubt_param_unit(v->param);
    if (v->param == UNC_CHECK_RAMP)
        snprintf(buf, n, "%g-%g %s", v->value / s, v->value2 / s, u);
    else
        snprintf(buf, n, "%g%s%s", v->value / s, u[0] ? " " : "", u);
}

int doubt_variants(const case_t *c, doubt_variant_t out[DOUBT_MAX_VARIANTS])
{
    const model_uncertainty_params_t *u = &c->model_uncertainty;
    int nv = 0;
    out[nv++] = (doubt_variant_t){.param = -1, .side = DOUBT_NOMINAL};
    for (int p = 0; p < UNC_COUNT; p++) {
        bool ramp = p == UNC_CHECK_RAMP;
        double lo2 = ramp ? u->check_full_low : 0, hi2 = ramp ? u->check_full_high : 0;
        if (u->low[p] == 0 && u->high[p] == 0 && lo2 == 0 && hi2 == 0)
            continue; /* not varied */
        double nom2, nom = doubt_param_nominal(c, p, &nom2);
        out[nv++] =
            (doubt_variant_t){p, DOUBT_LOW, u->low[p], lo2, u->low[p] == nom && lo2 == nom2};
        out[nv++] =
            (doubt_variant_t){p, DOUBT_HIGH, u->high[p], hi2, u->high[p] == nom && hi2 == nom2};
    }
    return nv;
}

int doubt_apply(const case_t *c, const doubt_variant_t *v, case_t *out, err_t *e)
{
    *out = *c;
    if (v->param < 0)
        return SO_OK;
    double *full, *at = param_at(out, v->param, &full);
    *at = v->value;
    if (full)
        *full = v->value2;
    char what[96];
    doubt_value_text(v, what, sizeof what);
    int rc = case_io_validate(out, e);
    return rc ? err_prefix(e, "model_uncertainty: %s %s (%s)", doubt_param_name(v->param),
                           doubt_side_name(v->side), what)
              : SO_OK;
}

void doubt_free(doubt_t *d)
{
    if (!d)
        return;
    free(d->x);
    free(d->f);
    free(d->g);
    free(d->status);
    free(d->front);
    free(d);
}

static int alloc(doubt_t *d, const double *x, err_t *e)
{
    size_t nn = (size_t)(d->n ? d->n : 1), kn = (size_t)d->nv * nn;
    d->x = malloc(sizeof(double) * nn * CASE_NVARS);
    d->f = malloc(sizeof(double) * kn * (size_t)d->m);
    d->g = malloc(sizeof(double) * kn * DP_NCON);
    d->status = calloc(kn, sizeof(int));
    d->front = calloc(kn, sizeof(int));
    if (!d->x || !d->f || !d->g || !d->status || !d->front)
        return err_set(e, SO_ERR_RUN, "doubt: out of memory for %d designs", d->n);
    memcpy(d->x, x, sizeof(double) * (size_t)d->n * CASE_NVARS);
    return SO_OK;
}

/* The front of variant k's results and its ranking (dp_rank under the
 * variant case vc: the same rule as pareto.csv's). */
static int rank_front(doubt_t *d, int k, const case_t *vc, const vibration_t *vib, err_t *e)
{
    int n = d->n, m = d->m;
    const double *f = d->f + (size_t)k * n * m, *g = d->g + (size_t)k * n * DP_NCON;
    const int *st = d->status + (size_t)k * n;
    int *fr = d->front + (size_t)k * n;
    size_t nn = (size_t)(n ? n : 1);
    double *cv = malloc(sizeof(double) * nn),
           *buf = malloc(sizeof(double) * nn * (2 + m + 6 + DP_NCON));
    int *idx = malloc(sizeof(int) * nn), *order = malloc(sizeof(int) * nn);
    int rc = cv && buf && idx && order ? SO_OK : err_set(e, SO_ERR_RUN, "doubt: out of memory");
    for (int i = 0; !rc && i < n; i++) {
        double v = 0;
        for (int j = 0; j < DP_NCON; j++)
            v += DP_G_CARRIED(j) ? 0 : fmax(0.0, g[(size_t)i * DP_NCON + j]);
        cv[i] = st[i] ? INFINITY : v;
        fr[i] = st[i] ? DOUBT_FAILED : v > 0 ? DOUBT_INFEASIBLE : DOUBT_OFF;
    }
    int nf = rc ? -1 : pareto_filter(f, cv, n, m, idx, e);
    if (!rc && nf < 0)
        rc = SO_ERR_RUN;
    dp_results_t r;
    if (!rc && nf > 0 && !(rc = dp_results_init(&r, vc, vib, m, e))) {
        double *dist = buf, *score = buf + nn, *fx = buf + 2 * nn, *ff = fx + nn * CASE_NVARS;
        double *fg = ff + nn * (size_t)m;
        for (int a = 0; a < nf; a++) {
            memcpy(fx + (size_t)a * CASE_NVARS, d->x + (size_t)idx[a] * CASE_NVARS,
                   sizeof(double) * CASE_NVARS);
            memcpy(ff + (size_t)a * m, f + (size_t)idx[a] * m, sizeof(double) * (size_t)m);
            memcpy(fg + (size_t)a * DP_NCON, g + (size_t)idx[a] * DP_NCON,
                   sizeof(double) * DP_NCON);
        }
        r.n = nf;
        r.x = fx;
        r.f = ff;
        r.g = fg;
        if (!(rc = dp_rank(&r, dist, score, order, e)))
            for (int a = 0; a < nf; a++)
                fr[idx[order[a]]] = a + 1;
        /* pareto_filter keeps one of equal points: a feasible design equal
         * in every objective to a ranked one has its rank too (found by
         * review: of two mount copies without the rig one was on the front,
         * the other a near miss) */
        for (int i = 0; !rc && i < n; i++)
            for (int a = 0; fr[i] == DOUBT_OFF && a < nf; a++)
                if (!memcmp(f + (size_t)i * m, f + (size_t)idx[a] * m, sizeof(double) * (size_t)m))
                    fr[i] = fr[idx[a]];
    }
    free(cv);
    free(buf);
    free(idx);
    free(order);
    return rc;
}

/* Variant k: its case, its PSD target, the designs on the pool. */
static int run_variant(doubt_t *d, int k, const case_t *c, const doubt_options_t *o,
                       const vibration_t *fixed, opt_pool_t *pool, err_t *e)
{
    case_t *vc = malloc(sizeof *vc);
    if (!vc)
        return err_set(e, SO_ERR_RUN, "doubt: out of memory");
    vibration_t *vib = NULL;
    damper_problem_t dp;
    opt_problem_t p;
    int rc = doubt_apply(c, &d->v[k], vc, e);
    char what[96];
    doubt_value_text(&d->v[k], what, sizeof what);
    if (!rc && o->with_rig && !fixed && (rc = vibration_create(vc, true, &vib, e)))
        err_prefix(e, "%s %s (%s): the PSD target", doubt_param_name(d->v[k].param),
                   doubt_side_name(d->v[k].side), what);
    const vibration_t *use = fixed ? fixed : vib;
    if (!rc && !(rc = damper_problem_setup(&dp, vc, use, &p, e))) {
        size_t off = (size_t)k * d->n;
        opt_pool_evaluate(pool, &p, d->n, d->x, d->f + off * d->m, d->g + off * DP_NCON,
                          d->status + off, o->cancel);
        for (int i = 0; !rc && i < d->n; i++)
            if (d->status[off + i] == OPT_EVAL_NOMEM)
                rc = err_set(e, SO_ERR_RUN, "doubt: out of memory evaluating a design");
            else if (d->status[off + i] == OPT_CANCELLED)
                rc = err_set(e, SO_ERR_RUN, "cancelled");
        damper_problem_free(&dp);
        if (!rc)
            rc = rank_front(d, k, vc, use, e);
    }
    vibration_free(vib);
    free(vc);
    return rc;
}

/* A variant at the nominal value: the nominal's results. */
static void copy_nominal(doubt_t *d, int k)
{
    size_t n = (size_t)d->n, off = (size_t)k * n;
    memcpy(d->f + off * d->m, d->f, sizeof(double) * n * (size_t)d->m);
    memcpy(d->g + off * DP_NCON, d->g, sizeof(double) * n * DP_NCON);
    memcpy(d->status + off, d->status, sizeof(int) * n);
    memcpy(d->front + off, d->front, sizeof(int) * n);
}

int doubt_run(const case_t *c, const double *x, int n, int nfront, const doubt_options_t *o,
              doubt_t **out, err_t *e)
{
    *out = NULL;
    doubt_t *d = calloc(1, sizeof *d);
    case_t *rc_case = malloc(sizeof *rc_case);
    opt_pool_t *pool = NULL;
    int rc = d && rc_case ? SO_OK : err_set(e, SO_ERR_RUN, "doubt: out of memory");
    if (!rc) {
        *rc_case = *c; /* the front's record, on the case's one seeded excitation */
        rc_case->excitation.record = o->with_rig ? o->record_s : c->excitation.record;
        rc_case->excitation.long_record_s = 0;
        d->n = n;
        d->nfront = nfront;
        d->nv = doubt_variants(c, d->v);
        d->m = dp_objectives(c, o->with_rig);
        d->record_s = o->with_rig ? o->record_s : 0;
        rc = alloc(d, x, e);
    }
    if (!rc)
        rc = opt_pool_create(o->threads, &pool, e);
    vibration_t *fixed = NULL; /* the nominal model's PSD target for every variant */
    if (!rc && o->with_rig && o->fixed_target && (rc = vibration_create(rc_case, true, &fixed, e)))
        err_prefix(e, "the PSD target");
    for (int k = 0; !rc && k < d->nv; k++) {
        if (d->v[k].same)
            copy_nominal(d, k);
        else
            rc = run_variant(d, k, rc_case, o, fixed, pool, e);
        if (!rc && o->progress)
            o->progress(o->arg, k + 1, d->nv);
    }
    vibration_free(fixed);
    opt_pool_free(pool);
    free(rc_case);
    if (rc) {
        doubt_free(d);
        return rc;
    }
    *out = d;
    return SO_OK;
}

/* "seal_friction high + check_ramp low/high": the variants (by parameter)
 * where design i is on the front (on) or off it (!on). */
static void list_variants(const doubt_t *d, int i, bool on, char *buf, size_t n)
{
    size_t at = strlen(buf);
    int any = 0;
    for (int p = 0; p < UNC_COUNT && at < n; p++) {
        int sides = 0;
        for (int k = 1; k < d->nv; k++)
            if (d->v[k].param == p && (doubt_front(d, k, i) > 0) == on && !doubt_front_empty(d, k))
                sides |= 1 << d->v[k].side;
        if (!sides)
            continue;
        const char *which = sides == (1 << DOUBT_LOW | 1 << DOUBT_HIGH) ? "low/high"
                            : sides & (1 << DOUBT_LOW)                  ? "low"
                                                                        : "high";
        at += (size_t)snprintf(buf + at, n - at, "%s%s %s", any++ ? " + " : "", doubt_param_name(p),
                               which);
    }
}

bool doubt_front_empty(const doubt_t *d, int k)
{
    for (int i = 0; i < d->n; i++)
        if (doubt_front(d, k, i) > 0)
            return false;
    return true;
}

void doubt_verdict(const doubt_t *d, int i, char *buf, size_t n)
{
    bool nominal = doubt_front(d, 0, i) > 0, always = true, never = true, first = true;
    for (int k = 0; k < d->nv; k++) {
        if (doubt_front_empty(d, k))
            continue; /* no design is feasible there: no verdict on one */
        int r = doubt_front(d, k, i);
        always &= r > 0;
        never &= r <= 0;
        first &= r == 1;
    }
    if (nominal && always)
        snprintf(buf, n, "%s", first ? "holds (rank 1 throughout)" : "holds");
    else if (nominal) {
        snprintf(buf, n, "leaves with ");
        list_variants(d, i, false, buf, n);
    } else if (never)
        snprintf(buf, n, "near miss");
    else {
        snprintf(buf, n, "near miss (joins with ");
        list_variants(d, i, true, buf, n);
        size_t at = strlen(buf);
        snprintf(buf + at, n > at ? n - at : 0, ")");
    }
}

int doubt_read_csv(const char *path, doubt_verdicts_t *out, err_t *e)
{
    memset(out, 0, sizeof *out);
    csv_table_t *t;
    if (csv_table_read_text(path, &t, e))
        return SO_ERR_INPUT;
    static const char *const xs[CASE_NVARS] = {"x1", "x2", "x3", "x4", "x5", "x6"};
    int js = csv_table_find(t, (const char *[]){"side", NULL}, NULL);
    int jv = csv_table_find(t, (const char *[]){"verdict", NULL}, NULL), jx[CASE_NVARS];
    int rc = js < 0 || jv < 0 ? SO_ERR_INPUT : SO_OK, n = csv_table_rows(t);
    for (int j = 0; !rc && j < CASE_NVARS; j++)
        rc = (jx[j] = csv_table_find(t, (const char *[]){xs[j], NULL}, NULL)) < 0 ? SO_ERR_INPUT
                                                                                  : SO_OK;
    if (rc)
        err_set(e, SO_ERR_INPUT,
                "%s: not a doubt CSV (shockopt doubt --csv: side, x1..x6, verdict columns)", path);
    out->x = rc ? NULL : malloc(sizeof(double) * (size_t)(n ? n : 1) * CASE_NVARS);
    out->verdict = rc ? NULL : malloc(sizeof *out->verdict * (size_t)(n ? n : 1));
    if (!rc && (!out->x || !out->verdict))
        rc = err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    for (int i = 0; !rc && i < n; i++) {
        const char *side = csv_table_text(t, i, js), *v = csv_table_text(t, i, jv);
        if (!side || strcmp(side, "nominal") != 0)
            continue;
        for (int j = 0; j < CASE_NVARS; j++)
            out->x[(size_t)out->n * CASE_NVARS + j] = csv_table_value(t, i, jx[j]) - 1;
        snprintf(out->verdict[out->n++], sizeof *out->verdict, "%s", v ? v : "");
    }
    csv_table_free(t);
    if (rc)
        doubt_verdicts_free(out);
    return rc;
}

void doubt_verdicts_free(doubt_verdicts_t *v)
{
    free(v->x);
    free(v->verdict);
    memset(v, 0, sizeof *v);
}

const char *doubt_verdict_of(const doubt_verdicts_t *v, const double *x)
{
    for (int i = 0; v && i < v->n; i++)
        if (!memcmp(v->x + (size_t)i * CASE_NVARS, x, sizeof(double) * CASE_NVARS))
            return v->verdict[i];
    return NULL;
}
