/* The reports of shockopt eval: text, side by side, CSV, JSON. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "cli.h"
#include "fatigue.h"
#include "cli_eval.h"
#include "damper_problem.h"
#include "units.h"
#include "utf8.h"

static const char *df_mode_name(df_mode_t m)
{
    return m == DF_MEAN_ABS ? "mean_abs" : "signed_mean";
}

static const char *combine_name(combine_t c)
{
    return c == COMBINE_MAX ? "max" : "mean";
}

static int total_discs(const design_t *d)
{
    return d->discs[0] + d->discs[1];
}

static int distinct_thickness(const design_t *d)
{
    return d->thickness[0] == d->thickness[1] ? 1 : 2;
}

/* The discs the stacks list beyond the design's own (a tapered or crossover
 * stack's other entries, the same for every design), and the distinct
 * thicknesses of all of them with the design's into *distinct (found by
 * review: "11 discs in all" of a 4 + 2 + 1 tapered stack counted the design's
 * alone). */
static int listed_discs(const case_t *c, const design_t *d, int *distinct)
{
    double seen[2 + 2 * CASE_MAX_SHIMS];
    int ns = 0, extra = 0;
    seen[ns++] = d->thickness[0];
    if (d->thickness[1] != d->thickness[0])
        seen[ns++] = d->thickness[1];
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < c->valve[k].stack.n; i++) {
            const shim_entry_t *en = &c->valve[k].stack.entry[i];
            if (en->design || en->count < 1)
                continue;
            extra += en->count;
            int j = 0;
            while (j < ns && seen[j] != en->thickness)
                j++;
            if (j == ns)
                seen[ns++] = en->thickness;
        }
    *distinct = ns;
    return extra;
}

static int npts_of(const eval_qs_t *r)
{
    return r->n_band[0] + r->n_band[1];
}

static void print_life(FILE *f, double life)
{
    if (isinf(life))
        fprintf(f, "infinite (at or below the endurance limit)");
    else if (fatigue_static_failure(life))
        fprintf(f,
                "under one cycle (%.3g: the stress is far past the s-N curve's data, a "
                "static failure)",
                life);
    else
        fprintf(f, "%.3g cycles", life);
}

static void report_psd_text(FILE *f, const case_t *c, const psd_part_t *p)
{
    const objective_params_t *o = &c->objectives;
    char a[CLI_NUM_LEN], b[CLI_NUM_LEN];
    if (!p->wanted) {
        fprintf(f, "  eps_PSD: not computed (--no-psd)\n");
        return;
    }
    if (!p->ok) {
        fprintf(f, "  eps_PSD: FAILED: %s\n", p->error);
        return;
    }
    fprintf(f,
            "  eps_PSD = %.6g   (eq. 13, %g-%g Hz step %g, tol %g dB, alpha %g, / %s, target %s)\n"
            "  eps_psd_se = %s   (standard error of eps_PSD from the record's Welch segments; "
            "eps_PSD %s)\n",
            p->eps, o->psd_f_lo, o->psd_f_hi, o->psd_f_step, o->psd_tol, o->psd_alpha,
            o->psd_norm == PSD_NORM_POINTS ? "points" : "span (b - a)",
            o->psd_target == PSD_TARGET_FILE ? o->psd_target_file : "baseline spectrum + offset",
            cli_num(a, p->eps_se), cli_num(b, p->eps));
    fprintf(f,
            "  mount travel = %.4g mm   (the top mount's peak deflection on the rig from its "
            "static one, over the %g s record)\n",
            p->mount_peak / MM, c->excitation.record);
    char d[512], w[768];
    sim_tracking_describe(&p->tracking, d, sizeof d);
    if (d[0])
        fprintf(f, "  rig test: %s\n", d);
    if (sim_tracking_warning(&p->tracking, w, sizeof w))
        fprintf(f, "  WARNING: %s\n", w);
    fprintf(f,
            "  solver: %.3g s simulated, %ld steps, %ld right-hand sides (+%ld for Jacobians), "
            "%ld error-test / %ld convergence failures, %.3g s CPU\n",
            p->stats.simulated, p->stats.steps, p->stats.rhs_evals, p->stats.lin_rhs_evals,
            p->stats.err_test_fails, p->stats.conv_fails, p->stats.wall);
}

dp_verdict_t eval_verdict(const case_t *c, const eval_one_t *one)
{
    const psd_part_t *p = &one->psd;
    dp_rig_t rig = !p->wanted ? DP_RIG_SKIPPED : p->ok ? DP_RIG_RAN : DP_RIG_FAILED;
    return dp_verdict(c, one->r.feasible, rig, p->eps, p->mount_peak);
}

/* A rig limit's line without the rig's numbers: not judged, and why. */
static void rig_limit_not_judged(FILE *f, const psd_part_t *psd, const char *limit)
{
    fprintf(f, "  %s -- NOT JUDGED (%s)\n", limit,
            !psd->wanted ? "eps_PSD not computed: --no-psd" : "the rig run failed");
}

static void report_forces_text(FILE *f, const case_t *c, const eval_qs_t *r)
{
    const objective_params_t *o = &c->objectives;
    fprintf(f, "Damping force%s against the tolerance bands (magnitudes)\n",
            c->damper.gas_force_compensation ? " (gas force compensated)" : "");
    fprintf(f, "  %-12s %8s %9s %9s %9s %9s %8s  %s\n", "direction", "v [m/s]", "F [N]", "min [N]",
            "nom [N]", "max [N]", "dev [%]", "in band");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_band[k]; i++) {
            const band_row_t *b = &c->band[k].row[i];
            fprintf(f, "  %-12s %8.3f %9.1f %9.1f %9.1f %9.1f %+8.2f  %s\n",
                    direction_name((direction_t)k), b->velocity, r->band_force[k][i], b->fmin,
                    b->fnom, b->fmax, r->deviation_pct[k][i],
                    r->cavitating[k][i] ? "NO (cavitates)"
                    : r->in_band[k][i]  ? "yes"
                                        : "NO");
        }
    fluid_params_t fl;
    damper_params_t dp; /* the gas at the bands' oil temperature */
    if (damper_operating_at(c, r->band_temperature, &fl, &dp, NULL) == SO_OK)
        fprintf(f,
                "  at %.1f K oil: %.4g cSt, %.4g kg/m^3; gas %.4g bar (charged %.4g bar at "
                "%.1f K)\n",
                r->band_temperature, fl.kinematic_viscosity / CST, fl.density,
                dp.gas_pressure / BAR, c->damper.gas_pressure / BAR,
                c->damper.gas_charge_temperature);
    /* a listed stack (model.md §5.2) names the entry its critical disc is in */
    bool listed = c->valve[DIR_REBOUND].stack.n > 1 || c->valve[DIR_COMPRESSION].stack.n > 1;
    fprintf(f, "\nDisc stress (critical = %s disc of each stack)\n",
            listed ? "the most stressed" : "thickest");
    fprintf(f, "  %-12s %8s %13s %10s%s\n", "valve", "v [m/s]", "sigma [MPa]", "lift [mm]",
            listed ? "  stack entry" : "");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_stress_v; i++) {
            fprintf(f, "  %-12s %8.3f %13.1f %10.4f", direction_name((direction_t)k),
                    o->stress_velocity[i], r->stress[k][i] / MPA, r->lift[k][i] / MM);
            if (listed)
                fprintf(f, "  %11d", r->stress_entry[k][i] + 1);
            fputc('\n', f);
        }
    fprintf(f, "\nCritical stress: %.1f MPa, %s valve, %.3g mm disc", r->critical_stress / MPA,
            direction_name(r->critical_valve), r->critical_thickness / MM);
    const shim_stack_t *st = &c->valve[r->critical_valve].stack;
    if (st->n > 1) {
        const shim_entry_t *en = &st->entry[r->critical_entry];
        double dia = en->diameter > 0 ? en->diameter : 2 * c->valve[r->critical_valve].outer_radius;
        fprintf(f, " (stack entry %d of %d, %.4g mm diameter%s)", r->critical_entry + 1, st->n,
                dia / MM, en->design ? ", the design's" : "");
    }
    fprintf(f, "; fatigue life ");
    print_life(f, r->life);
}

/* From which speed the design cavitates (evaluate.h), per direction. */
static void report_cavitation_text(FILE *f, const case_t *c, const eval_qs_t *r)
{
    for (int k = 0; k < DIR_COUNT; k++) {
        double v = r->cavitation_velocity[k], vmax = 0.0;
        int n = 0;
        for (int i = 0; i < r->n_band[k]; i++) {
            vmax = fmax(vmax, c->band[k].row[i].velocity);
            n += r->cavitating[k][i];
        }
        fprintf(f, "  cavitation in %s: ", direction_name((direction_t)k));
        if (isinf(v))
            fprintf(f, "none (the compression chamber stays at the gas pressure) -- ok\n");
        else if (n)
            fprintf(f,
                    "from %.3g m/s (the rebound chamber at the %.3g bar floor) -- VIOLATED at "
                    "%d band point%s\n",
                    v, c->fluid.cavitation_pressure / BAR, n, n > 1 ? "s" : "");
        else
            fprintf(f, "from %.3g m/s, above the bands' %.3g m/s -- ok\n", v, vmax);
    }
}

void eval_report_text(FILE *f, const case_t *c, const char *case_name, const eval_one_t *one)
{
    const eval_qs_t *r = &one->r;
    const psd_part_t *psd = &one->psd;
    const design_t *d = &r->design;
    const objective_params_t *o = &c->objectives;
    const int *level = one->level;
    fprintf(f, "shockopt eval: case %s, design %s", case_name, one->label);
    if (one->have_levels && one->label[0] != '[')
        fprintf(f, " = [%d %d %d %d %d %d]", level[0], level[1], level[2], level[3], level[4],
                level[5]);
    int distinct, extra = listed_discs(c, d, &distinct);
    fprintf(f,
            "\n  compression stack %d x %.3g mm, rebound stack %d x %.3g mm, top mount s_F %.3g, "
            "s_x %.3g\n",
            d->discs[DIR_COMPRESSION], d->thickness[DIR_COMPRESSION] / MM, d->discs[DIR_REBOUND],
            d->thickness[DIR_REBOUND] / MM, d->force_factor, d->displacement_factor);
    if (extra)
        fprintf(f,
                "  %d discs in all (the design's %d, the stacks' other entries %d), %d distinct "
                "thickness%s (the preferences count the design's: %d and %d)\n\n",
                total_discs(d) + extra, total_discs(d), extra, distinct, distinct > 1 ? "es" : "",
                total_discs(d), distinct_thickness(d));
    else
        fprintf(f, "  %d discs in all, %d distinct thickness%s\n\n", total_discs(d),
                distinct_thickness(d), distinct_thickness(d) > 1 ? "es" : "");
    report_forces_text(f, c, r);
    fprintf(f, "\n\nObjectives\n");
    fprintf(f,
            "  eps_DF = %.6g   (eq. 11-12, %s, alpha %g, %s of rebound %.6g and compression "
            "%.6g)\n",
            r->eps_df, df_mode_name(o->df_mode), o->df_alpha, combine_name(o->df_combine),
            r->eps_df_dir[DIR_REBOUND], r->eps_df_dir[DIR_COMPRESSION]);
    fprintf(f,
            "  eps_S  = %.6g   (eq. 14, alpha %g, tol %g MPa, ref %g MPa, %s of rebound %.6g "
            "and compression %.6g)\n",
            r->eps_s, o->stress_alpha, o->stress_tol / MPA, o->stress_ref / MPA,
            combine_name(o->stress_combine), r->eps_s_valve[DIR_REBOUND],
            r->eps_s_valve[DIR_COMPRESSION]);
    report_psd_text(f, c, psd);
    fprintf(f, "\nConstraints\n");
    int npts = r->n_band[0] + r->n_band[1];
    fprintf(f, "  forces in band:  %d of %d points%s%s\n", npts - r->n_out_of_band, npts,
            r->n_out_of_band ? " -- VIOLATED" : " -- ok",
            c->constraints.force_in_band ? "" : " (not enforced)");
    if (r->n_cavitating)
        fprintf(f, "  of them cavitating: %d (the chamber cannot give the band's force)\n",
                r->n_cavitating);
    fprintf(f, "  critical stress: %.1f MPa <= %.1f MPa -- %s\n", r->critical_stress / MPA,
            c->constraints.max_stress / MPA, r->stress_excess <= 0 ? "ok" : "VIOLATED");
    report_cavitation_text(f, c, r);
    bool rig = psd->wanted && psd->ok;
    char limit[128];
    if (c->constraints.max_psd_error > 0 && rig)
        fprintf(f, "  eps_PSD: %.4g <= %.4g -- %s\n", psd->eps, c->constraints.max_psd_error,
                dp_psd_within_limit(c, psd->eps) ? "ok" : "VIOLATED");
    else if (c->constraints.max_psd_error > 0) {
        snprintf(limit, sizeof limit, "eps_PSD <= %.4g", c->constraints.max_psd_error);
        rig_limit_not_judged(f, psd, limit);
    }
    if (c->constraints.mount_travel > 0 && rig)
        fprintf(f, "  mount travel: %.4g mm <= %.4g mm -- %s\n", psd->mount_peak / MM,
                c->constraints.mount_travel / MM,
                dp_travel_excess(c, psd->mount_peak) > 0 ? "VIOLATED" : "ok");
    else if (c->constraints.mount_travel > 0) {
        snprintf(limit, sizeof limit, "mount travel <= %.4g mm", c->constraints.mount_travel / MM);
        rig_limit_not_judged(f, psd, limit);
    }
    dp_verdict_t v = eval_verdict(c, one);
    char why[400];
    dp_verdict_reason(c, v, why, sizeof why);
    if (v == DP_NOT_JUDGED)
        fprintf(f, "  design is NOT JUDGED: the quasi-static constraints hold, but %s\n", why);
    else if (v == DP_RIG_RUN_FAILED)
        fprintf(f, "  design is INFEASIBLE (%s)\n", why);
    else
        fprintf(f, "  design is %s\n", v == DP_FEASIBLE ? "FEASIBLE" : "INFEASIBLE");
}

/* ------------------------------------------------------------ side by side */

int eval_report_items(const case_t *c, const eval_one_t *one, eval_item_t *it)
{
    const eval_qs_t *r = &one->r;
    int n = 0;
#define ITEM(UNIT, V, ...)                                                                         \
    do {                                                                                           \
        snprintf(it[n].name, sizeof it[n].name, __VA_ARGS__);                                      \
        snprintf(it[n].unit, sizeof it[n].unit, "%s", UNIT);                                       \
        it[n].own_delta = false;                                                                   \
        it[n].text[0] = '\0';                                                                      \
        it[n++].v = (V);                                                                           \
    } while (0)
    bool psd = one->psd.wanted && one->psd.ok;
    ITEM("-", r->eps_df, "eps_df");
    ITEM("-", psd ? one->psd.eps : NAN, "eps_psd");
    ITEM("-", psd ? one->psd.eps_se : NAN, "eps_psd_se");
    /* its delta: the paired SE of the eps_psd delta, not a difference of SEs */
    it[n - 1].own_delta = true;
    it[n - 1].delta = one->psd.paired ? one->psd.delta_se : NAN;
    ITEM("mm", psd ? one->psd.mount_peak / MM : NAN, "mount travel");
    ITEM("-", r->eps_s, "eps_s");
    ITEM("MPa", r->critical_stress / MPA, "critical stress");
    ITEM("cycles", r->life, "fatigue life");
    int distinct, extra = listed_discs(c, &r->design, &distinct);
    (void)distinct;
    /* every disc, a listed stack's other entries too, as the text's "in all"
     * (it counted the design's alone) */
    ITEM("-", (double)(total_discs(&r->design) + extra), "discs in all");
    ITEM("-", (double)(npts_of(r) - r->n_out_of_band), "points in band");
    dp_verdict_t v = eval_verdict(c, one); /* not judged: no number, the cell says it */
    ITEM("-", v == DP_NOT_JUDGED ? NAN : (double)(v == DP_FEASIBLE), "feasible");
    if (v == DP_NOT_JUDGED)
        snprintf(it[n - 1].text, sizeof it[n - 1].text, "not judged");
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_band[k]; i++)
            ITEM("N", r->band_force[k][i], "F %s %g m/s", direction_name((direction_t)k),
                 c->band[k].row[i].velocity);
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_stress_v; i++)
            ITEM("MPa", r->stress[k][i] / MPA, "sigma %s %g m/s", direction_name((direction_t)k),
                 c->objectives.stress_velocity[i]);
#undef ITEM
    return n;
}

/* The characters of s (UTF-8; a stray byte one). */
static int text_chars(const char *s)
{
    int n = 0;
    for (; *s; s += utf8_len(s))
        n++;
    return n;
}

/* s right-aligned in a column of w characters, after a blank. */
static void cell_text(FILE *f, const char *s, int w)
{
    fprintf(f, " %*s", w + (int)strlen(s) - text_chars(s), s);
}

static void cell(FILE *f, double v, int w)
{
    char num[32];
    if (isnan(v))
        snprintf(num, sizeof num, "-");
    else if (isinf(v))
        snprintf(num, sizeof num, "%s", v > 0 ? "inf" : "-inf");
    else
        snprintf(num, sizeof num, "%.6g", v);
    cell_text(f, num, w);
}

/* The designs side by side: one row per quantity, Δ = design − the first. */
void eval_report_side_by_side(FILE *f, const case_t *c, const char *case_name,
                              const eval_one_t *all, int n)
{
    eval_item_t *it = calloc((size_t)n * EVAL_MAX_ITEMS, sizeof *it);
    if (!it)
        return;
    int rows = 0;
    for (int k = 0; k < n; k++)
        rows = eval_report_items(c, &all[k], it + (size_t)k * EVAL_MAX_ITEMS);
    fprintf(f,
            "shockopt eval: case %s, %d designs side by side (delta = design - %s; in the "
            "eps_psd_se row the paired standard error of the eps_psd delta, from the "
            "per-segment differences on the common excitation)\n\n",
            case_name, n, all[0].label);
    /* the columns as wide as the longest name: never cut (two names cut to
     * 14 characters could read the same) */
    int w = 14;
    for (int k = 0; k < n; k++)
        w = text_chars(all[k].label) > w ? text_chars(all[k].label) : w;
    fprintf(f, "%-26s %-7s", "quantity", "unit");
    for (int k = 0; k < n; k++) {
        cell_text(f, all[k].label, w);
        if (k)
            cell_text(f, "delta", w);
    }
    fputc('\n', f);
    for (int i = 0; i < rows; i++) {
        fprintf(f, "%-26s %-7s", it[i].name, it[i].unit);
        double v0 = it[i].v;
        for (int k = 0; k < n; k++) {
            double v = it[(size_t)k * EVAL_MAX_ITEMS + (size_t)i].v;
            const eval_item_t *ik = &it[(size_t)k * EVAL_MAX_ITEMS + (size_t)i];
            if (ik->text[0])
                cell_text(f, ik->text, w);
            else
                cell(f, v, w);
            if (k && ik->own_delta)
                cell(f, ik->delta, w);
            else if (k)
                cell(f, isinf(v) || isinf(v0) ? NAN : v - v0, w);
        }
        fputc('\n', f);
    }
    free(it);
}

/* ------------------------------------------------------------ the rig's test */

/* The figures of a rig run's test as carried out (sim_tracking_t), NAN
 * without a run (--no-psd, a failure, a target from a file): amplitude in
 * dB of the command's rms, tracking error as a share of it, the shares
 * saturated and starved in %, and as_asked 1 / 0 by sim_tracking_warning
 * (NAN: no run). */
typedef struct {
    double amplitude_db, tracking_error, saturated_pct, starved_pct, as_asked;
} rig_figures_t;

static rig_figures_t rig_figures(const sim_tracking_t *tr, bool ran)
{
    char w[768];
    if (!ran || tr->samples < 1 || !(tr->command_rms > 0))
        return (rig_figures_t){NAN, NAN, NAN, NAN, NAN};
    return (rig_figures_t){sim_tracking_amplitude_db(tr), tr->error_rms / tr->command_rms,
                           100.0 * tr->saturated, 100.0 * tr->starved,
                           sim_tracking_warning(tr, w, sizeof w) ? 0.0 : 1.0};
}

/* ------------------------------------------------------------ CSV */

static void csv_row(FILE *f, const char *design, const char *section, const char *dir, double v,
                    const char *qty, double value, const char *unit, const band_row_t *b,
                    int in_band, double dev)
{
    if (design) { /* a name with a comma or a quote is one field (RFC 4180) */
        csv_put_text(f, design, false);
        fputc(',', f);
    }
    fprintf(f, "%s,%s,", section, dir);
    if (isfinite(v))
        cli_put_num(f, v);
    fprintf(f, ",%s,", qty);
    if (!isnan(value))
        cli_put_num(f, value);
    fprintf(f, ",%s,", unit);
    if (b) {
        cli_put_num(f, b->fmin);
        fputc(',', f);
        cli_put_num(f, b->fnom);
        fputc(',', f);
        cli_put_num(f, b->fmax);
        fprintf(f, ",%d,", in_band);
        cli_put_num(f, dev);
    } else {
        fprintf(f, ",,,,");
    }
    fputc('\n', f);
}

/* Tidy rows of one design; design (NULL: no design column) names it. */
void eval_report_csv(FILE *f, const case_t *c, const eval_one_t *one, const char *design)
{
    const eval_qs_t *r = &one->r;
    const psd_part_t *psd = &one->psd;
    const char *dn = design;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_band[k]; i++) {
            const band_row_t *b = &c->band[k].row[i];
            csv_row(f, dn, "band", direction_name((direction_t)k), b->velocity, "force",
                    r->band_force[k][i], "N", b, r->in_band[k][i], r->deviation_pct[k][i]);
        }
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_stress_v; i++) {
            double v = c->objectives.stress_velocity[i];
            csv_row(f, dn, "stress", direction_name((direction_t)k), v, "stress",
                    r->stress[k][i] / MPA, "MPa", NULL, 0, 0);
            csv_row(f, dn, "stress", direction_name((direction_t)k), v, "lift", r->lift[k][i] / MM,
                    "mm", NULL, 0, 0);
        }
    for (int k = 0; k < DIR_COUNT; k++) {
        csv_row(f, dn, "objective", direction_name((direction_t)k), NAN, "eps_df", r->eps_df_dir[k],
                "-", NULL, 0, 0);
        csv_row(f, dn, "objective", direction_name((direction_t)k), NAN, "eps_s", r->eps_s_valve[k],
                "-", NULL, 0, 0);
    }
    csv_row(f, dn, "objective", "", NAN, "eps_df", r->eps_df, "-", NULL, 0, 0);
    csv_row(f, dn, "objective", "", NAN, "eps_s", r->eps_s, "-", NULL, 0, 0);
    /* the same rows whether or not eps_PSD was computed: blank values */
    bool ok = psd->wanted && psd->ok;
    csv_row(f, dn, "objective", "", NAN, "eps_psd", ok ? psd->eps : NAN, "-", NULL, 0, 0);
    csv_row(f, dn, "objective", "", NAN, "eps_psd_se", ok ? psd->eps_se : NAN, "-", NULL, 0, 0);
    if (psd->paired) { /* against the first design: the difference and its paired SE */
        csv_row(f, dn, "objective", "", NAN, "eps_psd_delta", ok ? psd->delta : NAN, "-", NULL, 0,
                0);
        csv_row(f, dn, "objective", "", NAN, "eps_psd_delta_se", ok ? psd->delta_se : NAN, "-",
                NULL, 0, 0);
    }
    csv_row(f, dn, "rig", "", NAN, "mount_travel", ok ? psd->mount_peak / MM : NAN, "mm", NULL, 0,
            0);
    /* the rig's test as carried out: the design's run and the target's
     * (blank: not run, or the target a file) */
    const char *sec[] = {"rig", "target_rig"};
    const rig_figures_t fig[] = {rig_figures(&psd->tracking, ok),
                                 rig_figures(&psd->target_tracking, psd->wanted)};
    for (int k = 0; k < 2; k++) {
        csv_row(f, dn, sec[k], "", NAN, "amplitude", fig[k].amplitude_db, "dB", NULL, 0, 0);
        csv_row(f, dn, sec[k], "", NAN, "tracking_error", fig[k].tracking_error, "-", NULL, 0, 0);
        csv_row(f, dn, sec[k], "", NAN, "valve_saturated", fig[k].saturated_pct, "%", NULL, 0, 0);
        csv_row(f, dn, sec[k], "", NAN, "load_pressure_starved", fig[k].starved_pct, "%", NULL, 0,
                0);
        csv_row(f, dn, sec[k], "", NAN, "test_as_asked", fig[k].as_asked, "-", NULL, 0, 0);
    }
    csv_row(f, dn, "solver", "", NAN, "simulated", ok ? psd->stats.simulated : NAN, "s", NULL, 0,
            0);
    csv_row(f, dn, "solver", "", NAN, "steps", ok ? (double)psd->stats.steps : NAN, "-", NULL, 0,
            0);
    csv_row(f, dn, "solver", "", NAN, "rhs_evals", ok ? (double)psd->stats.rhs_evals : NAN, "-",
            NULL, 0, 0);
    csv_row(f, dn, "solver", "", NAN, "err_test_fails",
            ok ? (double)psd->stats.err_test_fails : NAN, "-", NULL, 0, 0);
    csv_row(f, dn, "solver", "", NAN, "conv_fails", ok ? (double)psd->stats.conv_fails : NAN, "-",
            NULL, 0, 0);
    csv_row(f, dn, "summary", direction_name(r->critical_valve), NAN, "critical_stress",
            r->critical_stress / MPA, "MPa", NULL, 0, 0);
    csv_row(f, dn, "summary", direction_name(r->critical_valve), NAN, "fatigue_life", r->life,
            "cycles", NULL, 0, 0);
    csv_row(f, dn, "constraint", "", NAN, "points_out_of_band", r->n_out_of_band, "-", NULL, 0, 0);
    csv_row(f, dn, "constraint", "", NAN, "band_violation", r->band_violation, "-", NULL, 0, 0);
    csv_row(f, dn, "constraint", "", NAN, "stress_excess", r->stress_excess, "-", NULL, 0, 0);
    csv_row(f, dn, "constraint", "", NAN, "travel_excess",
            ok ? dp_travel_excess(c, psd->mount_peak) : NAN, "-", NULL, 0, 0);
    dp_verdict_t verdict = eval_verdict(c, one); /* not judged: blank */
    csv_row(f, dn, "constraint", "", NAN, "feasible",
            verdict == DP_NOT_JUDGED ? NAN : (double)(verdict == DP_FEASIBLE), "-", NULL, 0, 0);
    for (int k = 0; k < DIR_COUNT; k++) /* inf: no cavitation in that direction */
        csv_row(f, dn, "constraint", direction_name((direction_t)k), NAN, "cavitation_velocity",
                r->cavitation_velocity[k], "m/s", NULL, 0, 0);
    csv_row(f, dn, "constraint", "", NAN, "points_cavitating", r->n_cavitating, "-", NULL, 0, 0);
    csv_row(f, dn, "summary", "", NAN, "band_temperature", r->band_temperature, "K", NULL, 0, 0);
}

/* ------------------------------------------------------------ JSON */

/* PREFIX_amplitude_dB ... PREFIX_test_as_asked: the figures, null where
 * there are none. */
static void json_rig(FILE *f, const char *prefix, rig_figures_t g)
{
    fprintf(f, "\"%s_amplitude_dB\": ", prefix);
    cli_json_num(f, g.amplitude_db);
    fprintf(f, ", \"%s_tracking_error\": ", prefix);
    cli_json_num(f, g.tracking_error);
    fprintf(f, ", \"%s_valve_saturated_pct\": ", prefix);
    cli_json_num(f, g.saturated_pct);
    fprintf(f, ", \"%s_load_pressure_starved_pct\": ", prefix);
    cli_json_num(f, g.starved_pct);
    fprintf(f, ", \"%s_test_as_asked\": %s", prefix,
            isnan(g.as_asked) ? "null"
            : g.as_asked > 0  ? "true"
                              : "false");
}

static void json_design(FILE *f, const case_t *c, const eval_one_t *one)
{
    const eval_qs_t *r = &one->r;
    const psd_part_t *p = &one->psd;
    bool ok = p->wanted && p->ok;
    fprintf(f, "{\"design\": ");
    cli_json_str(f, one->label);
    fprintf(f, ", \"levels\": ");
    if (one->have_levels)
        fprintf(f, "[%d, %d, %d, %d, %d, %d]", one->level[0], one->level[1], one->level[2],
                one->level[3], one->level[4], one->level[5]);
    else
        fputs("null", f);
    /* the design's physical values, named as the CSV files' columns (a
     * --values design has no levels, and a levels design said none) */
    double dv[CASE_NVARS];
    dp_design_file_values(&r->design, dv);
    for (int k = 0; k < CASE_NVARS; k++) {
        fprintf(f, "%s\"%s\": ", k ? ", " : ", \"values\": {", dp_value_cols[k]);
        cli_json_num(f, dv[k]);
    }
    fputc('}', f);
    fprintf(f, ",\n  \"eps_df\": ");
    cli_json_num(f, r->eps_df);
    fprintf(f, ", \"eps_s\": ");
    cli_json_num(f, r->eps_s);
    fprintf(f, ", \"eps_psd\": ");
    cli_json_num(f, ok ? p->eps : NAN);
    fprintf(f, ", \"eps_psd_se\": ");
    cli_json_num(f, ok ? p->eps_se : NAN);
    if (p->paired) { /* against the first design, paired */
        fprintf(f, ", \"eps_psd_delta\": ");
        cli_json_num(f, ok ? p->delta : NAN);
        fprintf(f, ", \"eps_psd_delta_se\": ");
        cli_json_num(f, ok ? p->delta_se : NAN);
    }
    fprintf(f, ", \"mount_travel_mm\": ");
    cli_json_num(f, ok ? p->mount_peak / MM : NAN);
    /* the rig's test as carried out (sim_tracking_t); null without the rig */
    fputs(",\n  ", f);
    json_rig(f, "rig", rig_figures(&p->tracking, ok));
    fprintf(f, ",\n  \"critical_stress_MPa\": ");
    cli_json_num(f, r->critical_stress / MPA);
    fprintf(f, ", \"critical_valve\": \"%s\", \"fatigue_life_cycles\": ",
            direction_name(r->critical_valve));
    cli_json_num(f, r->life); /* JSON has no infinity: null, and said so beside it */
    /* below the endurance limit, the best case, not "not computed" (found by
     * review: a script sorting on the life took the best design for missing) */
    fprintf(f, ", \"fatigue_life_infinite\": %s", isinf(r->life) && r->life > 0 ? "true" : "false");
    fprintf(f, ",\n  \"points_out_of_band\": %d, \"points_cavitating\": %d, ", r->n_out_of_band,
            r->n_cavitating);
    fprintf(f, "\"cavitation_velocity_m_per_s\": {\"rebound\": "); /* null: none */
    cli_json_num(f, r->cavitation_velocity[DIR_REBOUND]);
    fprintf(f, ", \"compression\": ");
    cli_json_num(f, r->cavitation_velocity[DIR_COMPRESSION]);
    fprintf(f, "}, \"stress_excess\": ");
    cli_json_num(f, r->stress_excess);
    /* null: not judged (a rig limit without the rig); the reason beside it */
    dp_verdict_t v = eval_verdict(c, one);
    char why[400];
    dp_verdict_reason(c, v, why, sizeof why);
    fprintf(f, ", \"feasible\": %s, \"feasible_reason\": ",
            v == DP_NOT_JUDGED ? "null"
            : v == DP_FEASIBLE ? "true"
                               : "false");
    if (why[0])
        cli_json_str(f, why);
    else
        fputs("null", f);
    fprintf(f, ",\n  \"bands\": [");
    int first = 1;
    for (int k = 0; k < DIR_COUNT; k++)
        for (int i = 0; i < r->n_band[k]; i++) {
            const band_row_t *b = &c->band[k].row[i];
            fprintf(f, "%s\n    {\"direction\": \"%s\", \"velocity_m_per_s\": ", first ? "" : ",",
                    direction_name((direction_t)k));
            cli_json_num(f, b->velocity);
            fprintf(f, ", \"force_N\": ");
            cli_json_num(f, r->band_force[k][i]);
            fprintf(f, ", \"min_N\": ");
            cli_json_num(f, b->fmin);
            fprintf(f, ", \"max_N\": ");
            cli_json_num(f, b->fmax);
            fprintf(f, ", \"in_band\": %s}", r->in_band[k][i] ? "true" : "false");
            first = 0;
        }
    fprintf(f, "],\n  \"error\": ");
    if (p->wanted && !p->ok)
        cli_json_str(f, p->error);
    else
        fputs("null", f);
    fputc('}', f);
}

int eval_report_json(FILE *f, const case_t *c, const char *case_name, const eval_one_t *all, int n,
                     err_t *e)
{
    char digest[CASE_DIGEST_LEN + 1]; /* the case's content, as the CSV headers give it */
    if (case_io_digest(c, digest, e) != SO_OK)
        return e->code;
    fprintf(f, "{\"program\": \"shockopt %s\", \"case\": ", SHOCKOPT_VERSION);
    cli_json_str(f, case_name);
    fprintf(f, ", \"case_digest\": \"%s\"", digest);
    /* the PSD target's rig run (the baseline's), the one every eps_PSD is
     * against: null when it is a file or was not run (--no-psd) */
    fputs(",\n ", f);
    json_rig(f, "target_rig", rig_figures(&all[0].psd.target_tracking, all[0].psd.wanted));
    fprintf(f, ",\n \"designs\": [");
    for (int k = 0; k < n; k++) {
        fputs(k ? ",\n " : "\n ", f);
        json_design(f, c, &all[k]);
    }
    fprintf(f, "]}\n");
    return SO_OK;
}

void eval_report_csv_header(FILE *f, int with_design)
{
    fprintf(f,
            "%ssection,direction,velocity_m_per_s,quantity,value,unit,min,nominal,max,"
            "in_band,deviation_pct\n",
            with_design ? "design," : "");
}
