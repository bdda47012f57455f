#include "evaluate.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fatigue.h"
#include "objectives.h"

/* What one direction contributes to a verdict: a function of that direction's
 * stack, valve geometry, band and the case's fluid, damper and objective
 * settings alone (MODEL.md §4: the two directions' paths are independent). */
typedef struct {
    int n_band;
    double band_force[CASE_MAX_BAND_ROWS];
    bool in_band[CASE_MAX_BAND_ROWS];
    double deviation_pct[CASE_MAX_BAND_ROWS];
    double min_chamber_pressure;
    double stress[CASE_MAX_STRESS_V];
    double lift[CASE_MAX_STRESS_V];
    int stress_entry[CASE_MAX_STRESS_V];
    double eps_df, eps_s, band_violation;
    int n_out_of_band;
    bool cavitating[CASE_MAX_BAND_ROWS];
    int n_cavitating;
    double cavitation_velocity;
} qs_dir_t;

/* The band points where the chamber is at the floor (evaluate.h): out of
 * band, by the force the floor withholds. */
static void cavitation_violation(const band_t *b, const double *demand, qs_dir_t *r)
{
    for (int i = 0; i < b->n; i++) {
        if (!r->cavitating[i])
            continue;
        r->n_cavitating++;
        r->band_violation += (demand[i] - r->band_force[i]) / fabs(b->row[i].fmax - b->row[i].fmin);
        if (r->in_band[i])
            r->n_out_of_band++; /* in band by force, yet cavitating */
        r->in_band[i] = false;
    }
}

/* Band forces (by band_dm, the damper at the bands' temperature), stresses
 * (by dm, at the operating temperature) and the direction's objectives
 * (eq. 11, 14). */
static int evaluate_direction(const case_t *c, damper_t *band_dm, damper_t *dm, direction_t k,
                              qs_dir_t *r, err_t *e)
{
    const objective_params_t *o = &c->objectives;
    double sign = k == DIR_REBOUND ? 1.0 : -1.0, demand[CASE_MAX_BAND_ROWS];
    const band_t *b = &c->band[k];
    memset(r, 0, sizeof *r);
    r->n_band = b->n;
    r->min_chamber_pressure = INFINITY;
    int rc = damper_cavitation_velocity(band_dm, k, &r->cavitation_velocity, e);
    for (int i = 0; !rc && i < b->n; i++) {
        damper_point_t pt;
        if ((rc = damper_quasi_static(band_dm, sign * b->row[i].velocity, &pt, e)))
            break;
        double f = fabs(pt.force); /* D7: magnitudes in both directions */
        r->band_force[i] = f;
        demand[i] = fabs(pt.force_demand);
        r->cavitating[i] = pt.cavitating;
        r->in_band[i] = f >= b->row[i].fmin && f <= b->row[i].fmax;
        r->deviation_pct[i] = 100.0 * (f - b->row[i].fnom) / b->row[i].fnom;
        r->min_chamber_pressure =
            fmin(r->min_chamber_pressure, fmin(pt.p_rebound, pt.p_compression));
    }
    if (rc)
        return rc;
    r->eps_df = objectives_df_direction(b, r->band_force, o->df_mode, o->df_alpha);
    r->band_violation = objectives_band_violation(b, r->band_force, &r->n_out_of_band);
    cavitation_violation(b, demand, r);
    for (int i = 0; i < o->n_stress_v; i++) {
        damper_point_t pt;
        int rc = damper_quasi_static(dm, sign * o->stress_velocity[i], &pt, e);
        if (rc)
            return rc;
        r->stress[i] = pt.net.stress;
        r->lift[i] = pt.net.lift;
        r->stress_entry[i] = pt.net.critical_entry;
    }
    r->eps_s = objectives_stress_valve(r->stress, o->n_stress_v, o->stress_ref, o->stress_tol,
                                       o->stress_alpha);
    return SO_OK;
}

/* The design's verdict from its two directions (paper §6, eq. 12, 14). */
static void combine(const case_t *c, const design_t *d, const qs_dir_t r[DIR_COUNT], eval_qs_t *out)
{
    const objective_params_t *o = &c->objectives;
    memset(out, 0, sizeof *out);
    out->design = *d;
    out->n_stress_v = o->n_stress_v;
    for (int k = 0; k < DIR_COUNT; k++) {
        out->n_band[k] = r[k].n_band;
        memcpy(out->band_force[k], r[k].band_force, sizeof r[k].band_force);
        memcpy(out->in_band[k], r[k].in_band, sizeof r[k].in_band);
        memcpy(out->deviation_pct[k], r[k].deviation_pct, sizeof r[k].deviation_pct);
        out->min_chamber_pressure[k] = r[k].min_chamber_pressure;
        memcpy(out->stress[k], r[k].stress, sizeof r[k].stress);
        memcpy(out->lift[k], r[k].lift, sizeof r[k].lift);
        memcpy(out->stress_entry[k], r[k].stress_entry, sizeof r[k].stress_entry);
        out->eps_df_dir[k] = r[k].eps_df;
        out->eps_s_valve[k] = r[k].eps_s;
        out->band_violation += r[k].band_violation;
        out->n_out_of_band += r[k].n_out_of_band;
        out->cavitation_velocity[k] = r[k].cavitation_velocity;
        memcpy(out->cavitating[k], r[k].cavitating, sizeof r[k].cavitating);
        out->n_cavitating += r[k].n_cavitating;
    }
    out->band_temperature = evaluate_band_temperature(c);
    out->eps_df = objectives_combine(out->eps_df_dir[0], out->eps_df_dir[1], o->df_combine);
    evaluate_stress_verdict(c, d->thickness, out);
}

void evaluate_stress_verdict(const case_t *c, const double thickness[DIR_COUNT], eval_qs_t *out)
{
    const objective_params_t *o = &c->objectives;
    out->eps_s = o->stress_combine == COMBINE_MAX
                     ? fmax(out->eps_s_valve[0], out->eps_s_valve[1])
                     : 0.5 * (out->eps_s_valve[0] + out->eps_s_valve[1]);
    /* Paper §6: the highest velocity is critical, then the most stressed valve. */
    int top = 0;
    for (int i = 1; i < o->n_stress_v; i++)
        if (o->stress_velocity[i] > o->stress_velocity[top])
            top = i;
    out->critical_valve = out->stress[DIR_REBOUND][top] >= out->stress[DIR_COMPRESSION][top]
                              ? DIR_REBOUND
                              : DIR_COMPRESSION;
    out->critical_stress = out->stress[out->critical_valve][top];
    out->critical_thickness = thickness[out->critical_valve];
    out->critical_entry = out->stress_entry[out->critical_valve][top];
    const shim_stack_t *st = &c->valve[out->critical_valve].stack;
    if (st->n > 0 && !st->entry[out->critical_entry].design) /* model.md §5.2 */
        out->critical_thickness = st->entry[out->critical_entry].thickness;
    out->life = fatigue_life(&c->sn, out->critical_stress);
    out->stress_excess =
        (out->critical_stress - c->constraints.max_stress) / c->constraints.max_stress;
    out->feasible =
        out->stress_excess <= 0.0 && (!c->constraints.force_in_band || out->n_out_of_band == 0);
}

double evaluate_band_temperature(const case_t *c)
{
    return c->constraints.band_temperature > 0 ? c->constraints.band_temperature
                                               : c->fluid.temperature;
}

int evaluate_band_damper(const case_t *c, const design_t *d, damper_t **out, err_t *e)
{
    return damper_create_at(c, d, evaluate_band_temperature(c), out, e);
}

/* The damper at the bands' temperature: dm itself when it is the operating one. */
static int band_damper(const case_t *c, const design_t *d, damper_t *dm, damper_t **band_dm,
                       err_t *e)
{
    double tb = evaluate_band_temperature(c);
    *band_dm = dm;
    return tb == c->fluid.temperature ? SO_OK : damper_create_at(c, d, tb, band_dm, e);
}

int evaluate_quasi_static_with(const case_t *c, const design_t *d, damper_t *dm, eval_qs_t *out,
                               err_t *e)
{
    qs_dir_t r[DIR_COUNT];
    damper_t *bdm = NULL;
    int rc = band_damper(c, d, dm, &bdm, e);
    for (int k = 0; !rc && k < DIR_COUNT; k++)
        rc = evaluate_direction(c, bdm, dm, (direction_t)k, &r[k], e);
    if (bdm != dm)
        damper_free(bdm);
    if (rc)
        return rc;
    combine(c, d, r, out);
    return SO_OK;
}

int evaluate_quasi_static(const case_t *c, const design_t *d, eval_qs_t *out, err_t *e)
{
    return evaluate_quasi_static_cached(c, d, NULL, out, e);
}

/* ---------------- the per-direction cache ----------------
 * Keyed by the values a direction's result depends on, serialized as doubles
 * (no padding bytes, no pointers): a case edited anywhere (TUI, fit) gives
 * new keys, so nothing needs invalidating.  A hit is compared in full, never
 * by hash alone.  The values are a deterministic function of the key, so a
 * hit returns the bits a recomputation would: results do not depend on the
 * thread count or the order of evaluations. */

#define KEY_MAX      (64 + 5 * CASE_MAX_BAND_ROWS + CASE_MAX_STRESS_V + 1 + 4 * CASE_MAX_SHIMS)
#define CACHE_LIMIT  4096 /* entries; a full cache is emptied (a few MB) */
#define CACHE_SLOTS0 256  /* initial table size (a power of two) */

typedef struct {
    int n;
    double v[KEY_MAX];
} qs_key_t;

typedef struct {
    uint64_t hash;
    qs_key_t key;
    qs_dir_t value;
} qs_entry_t;

struct qs_cache {
    pthread_mutex_t lock;
    qs_entry_t **slot; /* open addressing, linear probing */
    size_t n_slots, n_entries;
    long hits, misses;
};

static void key_put(qs_key_t *k, double x)
{
    k->v[k->n++] = x;
}

static void key_put_all(qs_key_t *k, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        key_put(k, v[i]);
}

/* The damper, fluid and restriction values every direction's result reads. */
static void shared_key(const case_t *c, qs_key_t *k)
{
    const damper_params_t *p = &c->damper;
    const restriction_params_t *r = &c->restriction;
    const fluid_params_t *fl = &c->fluid;
    const double v[] = {p->rod_area,
                        p->piston_area,
                        p->rebound_volume,
                        p->compression_volume,
                        p->gas_volume,
                        p->gas_pressure,
                        p->polytropic_index,
                        p->atmospheric_pressure,
                        p->coulomb_friction,
                        p->friction_smoothing_velocity,
                        p->viscous_friction,
                        p->gas_force_compensation,
                        fl->density,
                        fl->kinematic_viscosity,
                        fl->bulk_modulus,
                        fl->gas_mass_ratio,
                        fl->gas_constant,
                        fl->temperature,
                        fl->ref_pressure,
                        r->discharge_coefficient,
                        r->critical_reynolds,
                        r->check_open_pressure,
                        r->check_full_pressure,
                        r->seal_diameter,
                        r->seal_clearance,
                        r->seal_length,
                        fl->viscosity_slope,
                        fl->viscosity_reference,
                        fl->viscosity_40c,
                        fl->viscosity_100c,
                        fl->iso_vg,
                        fl->density_reference,
                        fl->thermal_expansion,
                        fl->cavitation_pressure,
                        p->gas_charge_temperature,
                        c->constraints.band_temperature,
                        c->disc.youngs_modulus,
                        c->disc.poisson_ratio,
                        c->disc.stress_factor};
    key_put_all(k, v, sizeof v / sizeof v[0]);
}

/* Everything direction k's result reads: damper_quasi_static (damper, fluid,
 * restrictions, this valve's geometry, disc material, this stack) and the
 * direction's band and objective settings. */
static void direction_key(const case_t *c, const design_t *d, direction_t dir, qs_key_t *k)
{
    const valve_geometry_t *g = &c->valve[dir];
    const objective_params_t *o = &c->objectives;
    const band_t *b = &c->band[dir];
    const double v[] = {
        dir,           g->outer_radius,   g->clamp_radius,  g->load_radius,  g->preload,
        g->bleed_area, g->port_area,      g->stress_factor, g->bleed_length, g->bleed_slot_height,
        g->seat_land,  d->thickness[dir], d->discs[dir],    o->df_mode,      o->df_alpha,
        o->stress_ref, o->stress_tol,     o->stress_alpha,  o->n_stress_v,   b->n};
    k->n = 0;
    shared_key(c, k);
    key_put_all(k, v, sizeof v / sizeof v[0]);
    for (int i = 0; i < o->n_stress_v && i < CASE_MAX_STRESS_V; i++)
        key_put(k, o->stress_velocity[i]);
    key_put(k, g->stack.n); /* the listed stack (model.md §5.2) */
    for (int i = 0; i < g->stack.n; i++) {
        key_put(k, g->stack.entry[i].diameter);
        key_put(k, g->stack.entry[i].thickness);
        key_put(k, g->stack.entry[i].count);
        key_put(k, g->stack.entry[i].design);
    }
    for (int i = 0; i < b->n && i < CASE_MAX_BAND_ROWS; i++) {
        key_put(k, b->row[i].velocity);
        key_put(k, b->row[i].fmin);
        key_put(k, b->row[i].fnom);
        key_put(k, b->row[i].fmax);
    }
}

/* 64-bit mix of the key's bit patterns (splitmix64 finalizer per word). */
static uint64_t key_hash(const qs_key_t *k)
{
    uint64_t h = 0x9e3779b97f4a7c15u ^ (uint64_t)k->n;
    for (int i = 0; i < k->n; i++) {
        uint64_t w;
        memcpy(&w, &k->v[i], sizeof w);
        h ^= w + 0x9e3779b97f4a7c15u + (h << 6) + (h >> 2);
        h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9u;
        h = (h ^ (h >> 27)) * 0x94d049bb133111ebu;
        h ^= h >> 31;
    }
    return h;
}

static bool key_equal(const qs_key_t *a, const qs_key_t *b)
{
    return a->n == b->n && memcmp(a->v, b->v, sizeof(double) * (size_t)a->n) == 0;
}

int qs_cache_create(qs_cache_t **out, err_t *e)
{
    qs_cache_t *c = calloc(1, sizeof *c);
    if (c)
        c->slot = calloc(CACHE_SLOTS0, sizeof *c->slot);
    if (!c || !c->slot || pthread_mutex_init(&c->lock, NULL)) {
        if (c)
            free(c->slot);
        free(c);
        return err_set(e, SO_ERR_RUN, "out of memory for the quasi-static cache");
    }
    c->n_slots = CACHE_SLOTS0;
    *out = c;
    return SO_OK;
}

static void cache_clear(qs_cache_t *c)
{
    for (size_t i = 0; i < c->n_slots; i++) {
        free(c->slot[i]);
        c->slot[i] = NULL;
    }
    c->n_entries = 0;
}

void qs_cache_free(qs_cache_t *c)
{
    if (!c)
        return;
    cache_clear(c);
    free(c->slot);
    pthread_mutex_destroy(&c->lock);
    free(c);
}

void qs_cache_stats(qs_cache_t *c, long *hits, long *misses)
{
    pthread_mutex_lock(&c->lock);
    *hits = c->hits;
    *misses = c->misses;
    pthread_mutex_unlock(&c->lock);
}

/* Slot of key k: its entry or the empty slot where it belongs (lock held). */
static size_t cache_find(const qs_cache_t *c, const qs_key_t *k, uint64_t h)
{
    size_t i = (size_t)h & (c->n_slots - 1);
    while (c->slot[i] && !(c->slot[i]->hash == h && key_equal(&c->slot[i]->key, k)))
        i = (i + 1) & (c->n_slots - 1);
    return i;
}

/* Double the table (lock held); on failure the table stays as it was. */
static void cache_grow(qs_cache_t *c)
{
    qs_entry_t **old = c->slot;
    size_t n_old = c->n_slots;
    qs_entry_t **slot = calloc(2 * n_old, sizeof *slot);
    if (!slot)
        return;
    c->slot = slot;
    c->n_slots = 2 * n_old;
    for (size_t i = 0; i < n_old; i++)
        if (old[i])
            c->slot[cache_find(c, &old[i]->key, old[i]->hash)] = old[i];
    free(old);
}

static bool cache_get(qs_cache_t *c, const qs_key_t *k, uint64_t h, qs_dir_t *out)
{
    pthread_mutex_lock(&c->lock);
    const qs_entry_t *en = c->slot[cache_find(c, k, h)];
    if (en)
        *out = en->value;
    if (en)
        c->hits++;
    else
        c->misses++;
    pthread_mutex_unlock(&c->lock);
    return en != NULL;
}

/* Insert (an allocation failure only costs a later recomputation). */
static void cache_put(qs_cache_t *c, const qs_key_t *k, uint64_t h, const qs_dir_t *v)
{
    qs_entry_t *en = malloc(sizeof *en);
    if (!en)
        return;
    en->hash = h;
    en->key = *k;
    en->value = *v;
    pthread_mutex_lock(&c->lock);
    if (c->n_entries >= CACHE_LIMIT)
        cache_clear(c);
    if (2 * (c->n_entries + 1) > c->n_slots)
        cache_grow(c);
    size_t i = cache_find(c, k, h);
    if (!c->slot[i] && 2 * (c->n_entries + 1) <= c->n_slots) {
        c->slot[i] = en; /* another thread may have put the same key meanwhile */
        c->n_entries++;
        en = NULL;
    }
    pthread_mutex_unlock(&c->lock);
    free(en);
}

int evaluate_quasi_static_cached(const case_t *c, const design_t *d, qs_cache_t *cache,
                                 eval_qs_t *out, err_t *e)
{
    qs_dir_t r[DIR_COUNT];
    qs_key_t key[DIR_COUNT];
    uint64_t hash[DIR_COUNT] = {0};
    bool have[DIR_COUNT] = {false, false};
    for (int k = 0; cache && k < DIR_COUNT; k++) {
        direction_key(c, d, (direction_t)k, &key[k]);
        hash[k] = key_hash(&key[k]);
        have[k] = cache_get(cache, &key[k], hash[k], &r[k]);
    }
    if (!have[0] || !have[1]) {
        damper_t *dm = NULL, *bdm = NULL;
        int rc = damper_create(c, d, &dm, e);
        if (!rc)
            rc = band_damper(c, d, dm, &bdm, e);
        for (int k = 0; !rc && k < DIR_COUNT; k++)
            if (!have[k] && !(rc = evaluate_direction(c, bdm, dm, (direction_t)k, &r[k], e)) &&
                cache)
                cache_put(cache, &key[k], hash[k], &r[k]);
        if (bdm != dm)
            damper_free(bdm);
        damper_free(dm);
        if (rc)
            return rc;
    }
    combine(c, d, r, out);
    return SO_OK;
}
