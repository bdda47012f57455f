/* dyno_loop — one force-displacement loop on the dyno (dyno_loop.h). */
#include "dyno_loop.h"

#include <math.h>
#include <stdlib.h>

#include "damper.h"
#include "simulate.h"

int dyno_loop_run(const case_t *c, const design_t *d, double amplitude, double frequency,
                  int cycles, dyno_loop_t *out, err_t *e)
{
    *out = (dyno_loop_t){0};
    if (!(amplitude > 0 && frequency > 0 && cycles >= 2 && cycles <= 100))
        return err_set(e, SO_ERR_INPUT, "dyno: amplitude %g m, %g Hz, %d cycles", amplitude,
                       frequency, cycles);
    sim_options_t o;
    simulate_default_options(c, SIM_DYNO, &o);
    o.dyno_frequency = frequency;
    o.dyno_amplitude = amplitude;
    o.out_rate = DYNO_LOOP_SAMPLES * frequency;
    o.t_end = cycles / frequency;
    o.t_record = (cycles - 1) / frequency; /* the last cycle */
    sim_result_t r;
    int rc = simulate_run(c, d, &o, &r, e);
    double *b = rc ? NULL : malloc(sizeof *b * 3 * (size_t)r.n);
    if (!rc && !b)
        rc = err_set(e, SO_ERR_RUN, "dyno: out of memory for %d samples", r.n);
    if (!rc) {
        /* gas force compensation: the static gas force at each sample's
         * stroke (MODEL.md §3: "at that stroke position"; at x = 0 only it
         * left +-13 N at +-25 mm in the loop: found by review) */
        bool comp = c->damper.gas_force_compensation;
        *out = (dyno_loop_t){r.n, b, b + r.n, b + 2 * r.n, frequency, amplitude};
        for (int i = 0; i < r.n; i++) {
            out->x[i] = r.extension[i];
            out->v[i] = r.velocity[i];
            out->f[i] =
                r.force[i] - (comp ? damper_static_gas_force(&r.damper, r.extension[i]) : 0.0);
        }
    }
    sim_result_free(&r);
    return rc;
}

void dyno_loop_free(dyno_loop_t *l)
{
    free(l->x); /* v and f share its block */
    *l = (dyno_loop_t){0};
}

double dyno_loop_force_at(const double *x, const double *v, const double *f, int n, double at,
                          int dir)
{
    int near = -1; /* the branch's sample nearest to at, for a turning point */
    double lo_all = INFINITY, hi_all = -INFINITY;
    for (int i = 0; i + 1 < n; i++) {
        if ((v[i] > 0) != (dir > 0) || (v[i + 1] > 0) != (dir > 0))
            continue;
        double lo = fmin(x[i], x[i + 1]), hi = fmax(x[i], x[i + 1]);
        lo_all = fmin(lo_all, lo);
        hi_all = fmax(hi_all, hi);
        if (near < 0 || fabs(x[i] - at) < fabs(x[near] - at))
            near = i;
        if (at < lo || at > hi)
            continue;
        double w = hi > lo ? (at - x[i]) / (x[i + 1] - x[i]) : 0.0;
        return f[i] + w * (f[i + 1] - f[i]);
    }
    /* just past the branch's turning point (a record's sample a little
     * beyond the model's stroke): the force there */
    if (near >= 0 && fabs(x[near] - at) <= DYNO_LOOP_REACH * (hi_all - lo_all))
        return f[near];
    return NAN;
}

double dyno_loop_energy(const double *x, const double *f, int n)
{
    double w = 0;
    for (int i = 0; i < n; i++) {
        int j = i + 1 < n ? i + 1 : 0;
        w += 0.5 * (f[i] + f[j]) * (x[j] - x[i]);
    }
    return w;
}
