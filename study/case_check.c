/* case_check — the rules of a case file that involve more than one key
 * (case_load.h): valve geometry, pressures (the rig's supply above its
 * tank), viscosity law, areas, the PSD band and grid against the sampling
 * (two Welch segments or more for eps_PSD's standard error), the named
 * references. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "case_load.h"
#include "excitation.h"
#include "units.h"
#include "vibration.h"

/* The eq. 13 grid against the Welch bins (spectrum_band_levels averages the
 * bins within band_halfwidth_Hz of each grid frequency, vibration.c refuses
 * a grid point without one), and the target file when there is one: what
 * `eval`/`psd` would refuse after a simulation, refused here. */
static int check_psd_grid(const case_load_ctx_t *x, const config_t *cfg, const case_t *c)
{
    const objective_params_t *o = &c->objectives;
    const excitation_params_t *ex = &c->excitation;
    const spectrum_params_t *sp = &c->spectrum;
    double points = floor((o->psd_f_hi - o->psd_f_lo) / o->psd_f_step + 1e-9) + 1;
    if (points > VIB_MAX_POINTS)
        return case_load_fail(x, config_lookup(cfg, "objectives.psd_step_Hz"),
                              "%g Hz from %g to %g Hz gives %.0f frequencies (at most %d)",
                              o->psd_f_step, o->psd_f_lo, o->psd_f_hi, points, VIB_MAX_POINTS);
    double df = ex->sample_rate / sp->segment; /* bin k at k fs / segment */
    int top = sp->segment / 2;
    for (int j = 0; j < (int)points; j++) {
        double f = o->psd_f_lo + j * o->psd_f_step;
        double k = fmin(fmax(round(f / df), 0), top);
        if (!(fabs(k * df - f) <= sp->band_halfwidth + 1e-9))
            return case_load_fail(
                x, config_lookup(cfg, "spectrum.segment_samples"),
                "no spectrum bin within band_halfwidth_Hz %g Hz of %g Hz: bins are "
                "sample_rate_Hz / segment_samples = %g Hz apart (raise segment_samples "
                "or band_halfwidth_Hz)",
                sp->band_halfwidth, f, df);
    }
    if (o->psd_target != PSD_TARGET_FILE)
        return SO_OK;
    /* vibration_read_target reads through base/csv: a directory, a device
     * or an oversized file is refused there, with its name */
    const config_setting_t *at = config_lookup(cfg, "objectives.psd_target_file");
    psd_levels_t *lv = malloc(sizeof *lv);
    if (!lv)
        return err_set(x->e, SO_ERR_RUN, "out of memory");
    err_t why = {0};
    int rc = vibration_read_target(c, o->psd_target_file, lv, &why);
    free(lv);
    if (rc)
        return case_load_fail(x, at, "%s", why.msg);
    return SO_OK;
}

/* The rig's pressures, the excitation's filter and sampling, the Welch
 * segments of its record (the rules a rig run needs). */
static int check_rig_and_sampling(const case_load_ctx_t *x, const config_t *cfg, const case_t *c)
{
    const objective_params_t *o = &c->objectives;
    const rig_params_t *rg = &c->rig; /* the servo valve drives oil from supply to tank */
    if (!(rg->tank_pressure < rg->supply_pressure))
        return case_load_fail(x, config_lookup(cfg, "rig.tank_pressure_bar"),
                              "%g bar must be below rig.supply_pressure_bar (%g bar): the servo "
                              "valve drives oil from the supply to the tank",
                              rg->tank_pressure / BAR, rg->supply_pressure / BAR);
    const excitation_params_t *ex = &c->excitation;
    if (!(ex->sample_rate > 4.0 * ex->cutoff))
        return case_load_fail(x, config_lookup(cfg, "excitation.sample_rate_Hz"),
                              "must exceed 4 x cutoff_Hz (%g Hz)", ex->cutoff);
    if (ex->filter_order % 2)
        return case_load_fail(x, config_lookup(cfg, "excitation.filter_order"),
                              "must be even (cascaded second-order sections)");
    double need = excitation_preroll_needed(ex);
    if (ex->kind == EXC_GAUSSIAN && ex->preroll < need)
        return case_load_fail(x, config_lookup(cfg, "excitation.preroll_s"),
                              "%g s is shorter than the noise filter needs to settle at "
                              "cutoff_Hz %g, filter_order %d (its start from rest decays to %g "
                              "of the response in %.3g s): allowed at least %.3g s",
                              ex->preroll, ex->cutoff, ex->filter_order, EXCITATION_SETTLED, need,
                              need);
    if (!(o->psd_f_hi < 0.5 * ex->sample_rate))
        return case_load_fail(x, config_lookup(cfg, "objectives.psd_high_Hz"),
                              "must be below the Nyquist frequency %g Hz", 0.5 * ex->sample_rate);
    if ((double)c->spectrum.segment > ex->record * ex->sample_rate)
        return case_load_fail(x, config_lookup(cfg, "spectrum.segment_samples"),
                              "segment longer than the record (%g samples)",
                              ex->record * ex->sample_rate);
    int segments = vibration_record_segments(c);
    if (segments < 2)
        return case_load_fail(
            x, config_lookup(cfg, "spectrum.segment_samples"),
            "%d samples at overlap %g give %d Welch segment of the excitation.record_s %g s "
            "record at %g Hz: eps_psd_se needs 2 or more (a shorter segment or a longer "
            "excitation.record_s)",
            c->spectrum.segment, c->spectrum.overlap, segments, ex->record, ex->sample_rate);
    if (ex->long_record_s > 0 && !(ex->long_record_s > ex->record))
        return case_load_fail(x, config_lookup(cfg, "excitation.long_record_s"),
                              "must exceed record_s (%g s) to refine the front, or be 0 (off)",
                              ex->record);
    return SO_OK;
}

/* Rules that involve more than one key. */
int case_load_cross_check(const case_load_ctx_t *x, const config_t *cfg, case_t *c)
{
    for (int k = 0; k < DIR_COUNT; k++) {
        const valve_geometry_t *g = &c->valve[k];
        char path[64];
        snprintf(path, sizeof path, "valves.%s.load_radius_mm", direction_name((direction_t)k));
        if (!(g->clamp_radius <= g->load_radius && g->load_radius < g->outer_radius))
            return case_load_fail(
                x, config_lookup(cfg, path),
                "needs clamp radius b %g mm <= load radius r0 %g mm < outer radius a "
                "%g mm",
                g->clamp_radius / MM, g->load_radius / MM, g->outer_radius / MM);
    }
    const restriction_params_t *r = &c->restriction;
    if (!(r->check_open_pressure < r->check_full_pressure))
        return case_load_fail(x, config_lookup(cfg, "restrictions.check_full_pressure_bar"),
                              "must exceed check_open_pressure_bar (%g bar)",
                              r->check_open_pressure / BAR);
    case_fluid_resolve(c, config_lookup(cfg, "fluid.viscosity_reference_K") != NULL,
                       config_lookup(cfg, "fluid.density_reference_K") != NULL,
                       config_lookup(cfg, "damper.gas_charge_temperature_K") != NULL);
    const char *key = NULL; /* the temperature rules (case_fluid.c) */
    err_t why = {0};
    if (case_fluid_check(c, &key, &why)) {
        config_setting_t *at = config_lookup(cfg, key);
        char group[32];
        snprintf(group, sizeof group, "%.*s", (int)strcspn(key, "."), key);
        return case_load_fail(x, at ? at : config_lookup(cfg, group), "%s%s%s", at ? "" : key,
                              at ? "" : ": ", why.msg);
    }
    const damper_params_t *d = &c->damper;
    if (!(d->rod_area < d->piston_area))
        return case_load_fail(x, config_lookup(cfg, "damper.rod_area_m2"),
                              "rod area must be smaller than the piston area %g m^2",
                              d->piston_area);
    /* a valve's discs lie on the piston: none wider than its bore (found by
     * review: a 99 mm disc on the 35.7 mm piston was taken, its forces
     * changed without a word) */
    double bore = 2 * sqrt(d->piston_area / M_PI);
    for (int k = 0; k < DIR_COUNT; k++) {
        const valve_geometry_t *g = &c->valve[k];
        const char *dn = direction_name((direction_t)k);
        char path[80];
        if (2 * g->outer_radius > bore) {
            snprintf(path, sizeof path, "valves.%s.outer_radius_mm", dn);
            return case_load_fail(x, config_lookup(cfg, path),
                                  "a disc of %.4g mm diameter is wider than the piston's %.4g mm "
                                  "bore (damper.piston_area_m2 %g m^2)",
                                  2 * g->outer_radius / MM, bore / MM, d->piston_area);
        }
        for (int i = 0; i < g->stack.n; i++)
            if (g->stack.entry[i].diameter > bore) {
                snprintf(path, sizeof path, "valves.%s.stack", dn);
                config_setting_t *st = config_lookup(cfg, path);
                config_setting_t *en = st ? config_setting_get_elem(st, (unsigned)i) : NULL;
                return case_load_fail(
                    x, en ? en : st,
                    "valves.%s.stack[%d].diameter_mm: %.4g mm, wider than the piston's %.4g mm "
                    "bore (damper.piston_area_m2 %g m^2)",
                    dn, i, g->stack.entry[i].diameter / MM, bore / MM, d->piston_area);
            }
    }
    const objective_params_t *o = &c->objectives;
    if (!(o->psd_f_lo < o->psd_f_hi))
        return case_load_fail(x, config_lookup(cfg, "objectives.psd_high_Hz"),
                              "%g Hz must exceed psd_low_Hz (%g Hz): the band of eq. 13 is "
                              "psd_low_Hz to psd_high_Hz",
                              o->psd_f_hi, o->psd_f_lo);
    if (o->psd_target == PSD_TARGET_FILE && !o->psd_target_file[0])
        return case_load_fail(x, config_lookup(cfg, "objectives.psd_target_file"),
                              "psd_target = \"file\" needs a file name");
    if (case_find_design(c, o->baseline) < 0)
        return case_load_fail(x, config_lookup(cfg, "objectives.baseline"),
                              "\"%s\" is not a design in 'designs'", o->baseline);
    config_setting_t *rd = config_lookup(cfg, "reference_design");
    if (!rd)
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing key 'reference_design'", x->file);
    int rc = case_load_need_type(x, rd, config_setting_type(rd) == CONFIG_TYPE_STRING, "a string");
    if (rc)
        return rc;
    const char *rn = config_setting_get_string(rd);
    if (strlen(rn) >= sizeof c->reference_design || case_find_design(c, rn) < 0)
        return case_load_fail(x, rd, "\"%s\" is not a design in 'designs'", rn);
    strcpy(c->reference_design, rn);
    const preference_params_t *p = &c->preferences;
    if (strcmp(p->reference, "utopia") != 0 && case_find_design(c, p->reference) < 0)
        return case_load_fail(x, config_lookup(cfg, "preferences.reference"),
                              "\"%s\" is neither \"utopia\" nor a design in 'designs'",
                              p->reference);
    if ((rc = check_rig_and_sampling(x, cfg, c)) || (rc = case_load_uncertainty(x, cfg, c)))
        return rc;
    /* the constraint's limit is constraints.max_stress_MPa; the disc
     * material's allowable stress bounds it (a lower limit is a safety
     * factor).  Found by review: the material's value was read and never
     * used, so an edit of it changed nothing, silently. */
    if (c->constraints.max_stress > c->disc.allowable_stress)
        return case_load_fail(x, config_lookup(cfg, "constraints.max_stress_MPa"),
                              "%g MPa is above disc.allowable_stress_MPa (%g MPa): the stress "
                              "limit may not exceed the disc material's allowable stress "
                              "(allowed up to %g MPa)",
                              c->constraints.max_stress / MPA, c->disc.allowable_stress / MPA,
                              c->disc.allowable_stress / MPA);
    if (c->optimizer.travel_objective && c->optimizer.no_psd) /* the travel is the rig's */
        return case_load_fail(x, config_lookup(cfg, "optimizer.travel_objective"),
                              "needs the rig: optimizer.no_psd must be false");
    return check_psd_grid(x, cfg, c);
}
