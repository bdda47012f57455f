/* shockopt fit: calibrate one direction's valve geometry (GSL least squares). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"
#include "case_io.h"
#include "cli.h"
#include "cli_measured.h"
#include "csv.h"
#include "evaluate.h"
#include "fit.h"
#include "valve_stack.h"

static int parse_params(const char *s, bool use[FIT_NPARAMS])
{
    char buf[256], allowed[128] = "";
    for (int k = 0; k < FIT_NPARAMS; k++) /* the names the messages list, fit's own */
        snprintf(allowed + strlen(allowed), sizeof allowed - strlen(allowed), "%s%s", k ? ", " : "",
                 fit_param_names[k]);
    snprintf(buf, sizeof buf, "%s", s);
    memset(use, 0, sizeof(bool) * FIT_NPARAMS);
    int n = 0;
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        int k = 0;
        while (k < FIT_NPARAMS && strcmp(t, fit_param_names[k]))
            k++;
        if (k == FIT_NPARAMS) {
            fprintf(stderr, "shockopt fit: unknown parameter '%s' (allowed: %s)\n", t, allowed);
            return EXIT_USAGE;
        }
        if (use[k]) { /* it had been taken once, silently */
            fprintf(stderr, "shockopt fit: -p names %s twice\n", t);
            return EXIT_USAGE;
        }
        use[k] = true;
        n++;
    }
    if (!n) { /* -p "": a usage error, not the target's ("the band: no free parameter") */
        fprintf(stderr, "shockopt fit: -p names no parameter (allowed: %s)\n", allowed);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

/* A measured target: columns by name; in a signed file (velocities of both
 * signs) only the rows of dir (rebound: v > 0). */
static int read_target(const char *path, const char *columns, const char *units, int decimal_comma,
                       direction_t dir, fit_problem_t *p)
{
    static const char *const v_names[] = {"velocity_m_per_s", "velocity", "v", "speed",
                                          "v_m_per_s",        NULL};
    static const char *const f_names[] = {"force_N", "force", "F", "F_N", "load_N", NULL};
    csv_table_t *t = NULL;
    err_t e = {0};
    int rc = cli_table_read(path, decimal_comma, &t, &e), jv = -1, jf = -1;
    double sv = 1, sf = 1; /* the columns' units to SI */
    if (!rc &&
        (jv = cli_measured_column(t, columns, units, "v", v_names, 0, UNIT_VELOCITY, &sv, &e)) >= 0)
        jf = cli_measured_column(t, columns, units, "F", f_names, 1, UNIT_FORCE, &sf, &e);
    if (!rc && (jv < 0 || jf < 0))
        rc = SO_ERR_INPUT;
    int n = rc ? 0 : csv_table_rows(t), neg = 0, pos = 0;
    for (int i = 0; i < n && !rc; i++) {
        double v = csv_table_value(t, i, jv);
        neg += v < 0;
        pos += v > 0;
    }
    p->n = 0;
    for (int i = 0; i < n && !rc; i++) {
        double v, f;
        if (csv_table_number(t, i, jv, 0, &v, &e) || csv_table_number(t, i, jf, 0, &f, &e)) {
            rc = SO_ERR_INPUT;
            break;
        }
        if (neg && pos && (dir == DIR_REBOUND ? v <= 0 : v >= 0))
            continue; /* the other direction's row of a signed file */
        if (!(v != 0) || !(f != 0)) {
            rc = err_set_at(&e, SO_ERR_INPUT, path, csv_table_line(t, i), NULL,
                            "velocity and force must be non-zero");
            break;
        }
        if (p->n == FIT_MAX_POINTS) {
            rc = err_set_at(&e, SO_ERR_INPUT, path, csv_table_line(t, i), NULL,
                            "more than %d points", FIT_MAX_POINTS);
            break;
        }
        p->velocity[p->n] = fabs(v) * sv;
        p->force[p->n++] = fabs(f) * sf;
    }
    if (!rc && p->n == 0)
        rc = err_set(&e, SO_ERR_INPUT, "%s: no %s rows", path, direction_name(dir));
    if (!rc)
        rc = cli_measured_speed_check(path, p->velocity, p->n, sv, &e);
    csv_table_free(t);
    if (rc) {
        cli_error("fit", "%s", e.msg);
        return e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
    }
    return EXIT_OK;
}

typedef struct {
    const char *case_path, *levels, *target, *out, *params, *stress, *columns, *units;
    cli_sets_t sets;
    int dir, decimal_comma;
    double s_mpa, s_v; /* --stress-target MPA@V */
} fit_args_t;

/* In the order of direction_t. */
static const char *const directions[] = {"rebound", "compression", NULL};

static const cli_option_t opt_direction = {.type = CLI_CHOICE,
                                           .letter = 'r',
                                           .name = "direction",
                                           .help = "the valve to fit",
                                           .flags = CLI_F_REQUIRED,
                                           .words = directions};
static const cli_option_t opt_target = {
    .type = CLI_STRING,
    .letter = 't',
    .name = "target",
    .argh = "T",
    .help = "band (the band's nominal curve, the default) or FILE.csv",
    .flags = CLI_F_FILE_IN};
static const cli_option_t opt_params = {
    .type = CLI_STRING,
    .letter = 'p',
    .name = "params",
    .argh = "LIST",
    .help = "free values among outer_radius, preload, bleed_area, port_area (default "
            "preload,bleed_area,port_area)"};
static const cli_option_t opt_stress_target = {
    .type = CLI_STRING,
    .name = "stress-target",
    .argh = "MPA@V",
    .help =
        "also set the stress factor c_sigma so that the critical disc of this direction sees MPA "
        "at V m/s, e.g. 1007@2.5"};
static const cli_option_t opt_output = {.type = CLI_ALIAS, .name = "output", .alias_of = "out"};

static const cli_use_t fit_options[] = {
    {&cli_opt_case, CLI_AT(fit_args_t, case_path),
     .help = "the case to start from (default: "
             "the built-in one; - reads standard "
             "input)"},
    {&opt_direction, CLI_AT(fit_args_t, dir)},
    {&cli_opt_design, CLI_AT(fit_args_t, levels),
     .help = "the design whose stack the targets belong to (default: the reference design)"},
    {&opt_target, CLI_AT(fit_args_t, target)},
    {&opt_params, CLI_AT(fit_args_t, params)},
    {&opt_stress_target, CLI_AT(fit_args_t, stress)},
    {&cli_opt_set, CLI_AT(fit_args_t, sets)},
    {&cli_opt_columns, CLI_AT(fit_args_t, columns),
     .help = "the measured file's columns by header name, e.g. v=speed,F=load"},
    {&cli_opt_units, CLI_AT(fit_args_t, units)},
    {&cli_opt_decimal_comma, CLI_AT(fit_args_t, decimal_comma)},
    {&cli_opt_out, CLI_AT(fit_args_t, out), .argh = "OUT.cfg",
     .help = "write the case with the fitted values there (atomically)"},
    {.opt = &opt_output},
    {.opt = NULL}};

/* Options into *a; EXIT_OK to go on, CLI_DONE after --help, else the exit code. */
static int fit_parse_args(int argc, char **argv, fit_args_t *a)
{
    *a = (fit_args_t){.target = "band", .params = "preload,bleed_area,port_area", .dir = -1};
    int rc = cli_parse(&cli_cmd_fit, argc, argv, a, NULL);
    if (rc)
        return rc;
    if ((rc = cli_map_check("fit", "columns", a->columns, "v,F")) ||
        (rc = cli_map_check("fit", "units", a->units, "v,F")))
        return rc;
    if (a->stress && sscanf(a->stress, "%lf@%lf", &a->s_mpa, &a->s_v) != 2)
        return cli_usage_error("fit", "--stress-target '%s' must be MPA@V, e.g. 1007@2.5",
                               a->stress);
    if (a->stress && (!(a->s_mpa > 0) || !(a->s_v > 0) || a->s_v > 20))
        return cli_usage_error("fit",
                               "--stress-target '%s': the stress must be above 0 MPa and the rod "
                               "speed in (0, 20] m/s",
                               a->stress); /* the form was right (it said "must be MPA@V") */
    return EXIT_OK;
}

/* The fit's target: the band's nominal curve or a measured file. */
static int fit_target(const fit_args_t *a, const case_t *c, fit_problem_t *p)
{
    if (strcmp(a->target, "band") != 0) { /* measured at the operating temperature (say so) */
        p->temperature = c->fluid.temperature;
        return read_target(a->target, a->columns, a->units, a->decimal_comma, (direction_t)a->dir,
                           p);
    }
    const band_t *b = &c->band[a->dir];
    p->temperature = evaluate_band_temperature(c); /* the band's forces hold there */
    p->n = b->n;
    for (int i = 0; i < b->n; i++) {
        p->velocity[i] = b->row[i].velocity;
        p->force[i] = b->row[i].fnom;
    }
    return EXIT_OK;
}

static void fit_print(const fit_problem_t *p, const fit_result_t *r, const char *label,
                      const char *target)
{
    printf("fit of the %s valve, design %s, target %s at %.1f K oil: %d iterations (%s)\n",
           direction_name(p->dir), label, target, p->temperature, r->iterations, r->stop_reason);
    static const double from_file[FIT_NPARAMS] = {MM, MM, MM2, MM2};
    static const char *const units[FIT_NPARAMS] = {"mm", "mm", "mm^2", "mm^2"};
    const double vb[] = {r->before.outer_radius, r->before.preload, r->before.bleed_area,
                         r->before.port_area};
    const double va[] = {r->after.outer_radius, r->after.preload, r->after.bleed_area,
                         r->after.port_area};
    for (int k = 0; k < FIT_NPARAMS; k++)
        printf("  %-13s %-5s %12.6g -> %12.6g %s%s\n", fit_param_names[k],
               p->use[k] ? "free" : "fixed", vb[k] / from_file[k], va[k] / from_file[k], units[k],
               r->at_bound[k] ? "  (at its bound: the targets want beyond it)" : "");
    printf("  %8s %10s %10s %10s\n", "v [m/s]", "target [N]", "model [N]", "resid [%]");
    for (int i = 0; i < p->n; i++)
        printf("  %8.3f %10.1f %10.1f %+10.3f\n", p->velocity[i], p->force[i], r->model_force[i],
               r->residual_pct[i]);
    printf("  rms %.3f %%, max |residual| %.3f %%\n", r->rms_pct, r->max_abs_pct);
}

/* --stress-target: the valve's c_sigma so that the critical disc sees it. */
static int fit_stress(const fit_args_t *a, case_t *c, const design_t *d)
{
    err_t e = {0};
    double cs;
    direction_t dir = (direction_t)a->dir;
    if (fit_stress_factor(c, d, dir, a->s_v, a->s_mpa * MPA, &cs, &e)) {
        cli_error("fit", "%s", e.msg);
        return EXIT_RUN;
    }
    printf("  stress_factor %.6g -> %.6g (%g MPa at %g m/s; valves.%s.stress_factor)\n",
           valve_stack_c_sigma(&c->valve[dir], &c->disc), cs, a->s_mpa, a->s_v,
           direction_name(dir));
    c->valve[dir].stress_factor = cs;
    return EXIT_OK;
}

int cli_fit(int argc, char **argv)
{
    fit_args_t a;
    int rc = fit_parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    fit_problem_t *p = calloc(1, sizeof *p);
    fit_result_t *r = calloc(1, sizeof *r);
    if (!c || !p || !r) {
        cli_error("fit", "out of memory");
        rc = EXIT_RUN;
        goto cleanup;
    }
    /* -o before the fit (an unwritable directory exited 1 after it, the fit lost) */
    if (a.out && !strcmp(a.out, "-")) { /* it wrote a file named '-' */
        rc = cli_usage_error("fit", "-o -: the fitted case goes to a file (the fit's report is "
                                    "on standard output)");
        goto cleanup;
    }
    if (a.out && (rc = cli_out_check("fit", a.out)))
        goto cleanup;
    if ((rc = cli_load_case_set("fit", a.case_path, &a.sets, c)))
        goto cleanup;
    int level[CASE_NVARS];
    bool have_levels;
    char label[256];
    if ((rc = cli_pick_design_ex("fit", c, a.levels, NULL, &p->design, level, &have_levels, label,
                                 sizeof label)))
        goto cleanup;
    if ((rc = parse_params(a.params, p->use)))
        goto cleanup;
    p->dir = (direction_t)a.dir;
    fit_default_bounds(&c->valve[a.dir], p);
    if ((rc = fit_target(&a, c, p)))
        goto cleanup;
    if (fit_valve(c, p, r, &e) != SO_OK) {
        const char *tg = a.target && strcmp(a.target, "band") ? a.target : "the band";
        cli_error("fit", "%s%s%s", e.code == SO_ERR_INPUT ? tg : "",
                  e.code == SO_ERR_INPUT ? ": " : "", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    fit_print(p, r, label, a.target);
    if (!r->converged) { /* not a fit to keep (found by review: -o written, exit 0) */
        cli_error("fit", "no convergence in %d iterations (%s)%s%s", r->iterations, r->stop_reason,
                  a.out ? ": nothing written to " : "", a.out ? a.out : "");
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (a.stress && (rc = fit_stress(&a, c, &p->design)))
        goto cleanup;
    if (a.out) {
        if (case_io_save(a.out, c, &e) != SO_OK) {
            cli_error("fit", "%s", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        printf("wrote %s\n", a.out);
    }
cleanup:
    free(c);
    free(p);
    free(r);
    return rc;
}

const cli_command_t cli_cmd_fit = {
    .name = "fit",
    .summary = "calibrate one direction's valve geometry to target forces",
    .run = cli_fit,
    .about = "Fit one direction's unknown valve geometry by bounded nonlinear least squares\n"
             "(GSL trust region) so that the design's quasi-static damping force matches the\n"
             "target: the band's nominal curve (default) or a measured CSV with velocity and\n"
             "force columns, found by header name as in compare (velocity_m_per_s, force_N and\n"
             "their aliases; --columns maps others).  Magnitudes, or signed (rebound > 0): then\n"
             "only the rows of the fitted direction are used.  Residuals are relative,\n"
             "(F - F_target)/F_target.\n",
    .options = fit_options,
    .notes = "Prints the fitted values and the residual per point on stdout.\n"};
