#include "evaluate.h"

#include <math.h>
#include <string.h>

#include "fatigue.h"
#include "objectives.h"

int evaluate_quasi_static_with(const case_t *c, const design_t *d, damper_t *dm, eval_qs_t *out,
                               err_t *e)
{
    const objective_params_t *o = &c->objectives;
    memset(out, 0, sizeof *out);
    out->design = *d;
    for (int k = 0; k < DIR_COUNT; k++) {
        double sign = k == DIR_REBOUND ? 1.0 : -1.0;
        const band_t *b = &c->band[k];
        out->n_band[k] = b->n;
        out->min_chamber_pressure[k] = INFINITY;
        for (int i = 0; i < b->n; i++) {
            damper_point_t pt;
            int rc = damper_quasi_static(dm, sign * b->row[i].velocity, &pt, e);
            if (rc)
                return rc;
            double f = fabs(pt.force); /* D7: magnitudes in both directions */
            out->band_force[k][i] = f;
            out->in_band[k][i] = f >= b->row[i].fmin && f <= b->row[i].fmax;
            out->deviation_pct[k][i] = 100.0 * (f - b->row[i].fnom) / b->row[i].fnom;
            out->min_chamber_pressure[k] =
                fmin(out->min_chamber_pressure[k], fmin(pt.p_rebound, pt.p_compression));
        }
        out->eps_df_dir[k] =
            objectives_df_direction(b, out->band_force[k], o->df_mode, o->df_alpha);
        int nout = 0;
        out->band_violation += objectives_band_violation(b, out->band_force[k], &nout);
        out->n_out_of_band += nout;

        out->n_stress_v = o->n_stress_v;
        for (int i = 0; i < o->n_stress_v; i++) {
            damper_point_t pt;
            int rc = damper_quasi_static(dm, sign * o->stress_velocity[i], &pt, e);
            if (rc)
                return rc;
            out->stress[k][i] = pt.net.stress;
            out->lift[k][i] = pt.net.lift;
        }
        out->eps_s_valve[k] = objectives_stress_valve(out->stress[k], o->n_stress_v, o->stress_ref,
                                                      o->stress_tol, o->stress_alpha);
    }
    out->eps_df = objectives_combine(out->eps_df_dir[0], out->eps_df_dir[1], o->df_combine);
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
    out->critical_thickness = d->thickness[out->critical_valve];
    out->life = fatigue_life(&c->sn, out->critical_stress);
    out->stress_excess =
        (out->critical_stress - c->constraints.max_stress) / c->constraints.max_stress;
    out->feasible =
        out->stress_excess <= 0.0 && (!c->constraints.force_in_band || out->n_out_of_band == 0);
    return SO_OK;
}

int evaluate_quasi_static(const case_t *c, const design_t *d, eval_qs_t *out, err_t *e)
{
    damper_t *dm = NULL;
    int rc = damper_create(c, d, &dm, e);
    if (rc)
        return rc;
    rc = evaluate_quasi_static_with(c, d, dm, out, e);
    damper_free(dm);
    return rc;
}
