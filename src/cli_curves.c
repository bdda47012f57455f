/* shockopt curves: the quasi-static force-velocity characteristic as CSV. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "curves.h"
#include "damper.h"
#include "fv_curve.h"

typedef struct {
    const char *case_path, *levels, *values, *out;
    cli_sets_t sets;
    double vmax;
    long npts;
} curves_args_t;

static const cli_option_t opt_vmax = {.type = CLI_NUMBER,
                                      .name = "vmax",
                                      .argh = "V",
                                      .help = "largest speed (default 2.5)",
                                      .flags = CLI_F_OPEN_LO,
                                      .d = {0, 20, "m/s", 1}};
static const cli_option_t opt_points = {.type = CLI_INT,
                                        .name = "points",
                                        .argh = "N",
                                        .help = "grid points (default 201)",
                                        .flags = CLI_F_TWO_STEP,
                                        .i = {3, 100001}};

static const cli_use_t curves_options[] = {{&cli_opt_case, CLI_AT(curves_args_t, case_path)},
                                           {&cli_opt_design, CLI_AT(curves_args_t, levels)},
                                           {&cli_opt_values, CLI_AT(curves_args_t, values)},
                                           {&cli_opt_set, CLI_AT(curves_args_t, sets)},
                                           {&opt_vmax, CLI_AT(curves_args_t, vmax)},
                                           {&opt_points, CLI_AT(curves_args_t, npts)},
                                           {&cli_opt_out, CLI_AT(curves_args_t, out)},
                                           {.opt = NULL}};

int cli_curves(int argc, char **argv)
{
    curves_args_t a = {.vmax = FV_CURVE_VMAX, .npts = FV_CURVE_POINTS};
    int rc = cli_parse(&cli_cmd_curves, argc, argv, &a, NULL);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    damper_t *dm = NULL;
    err_t e = {0};
    FILE *f = NULL;
    case_t *c = malloc(sizeof *c);
    if (!c)
        return cli_error("curves", "out of memory"), EXIT_RUN;
    if ((rc = cli_load_case_set("curves", a.case_path, &a.sets, c)))
        goto cleanup;
    design_t d;
    int level[CASE_NVARS];
    bool have_levels;
    char label[256];
    if ((rc = cli_pick_design_ex("curves", c, a.levels, a.values, &d, level, &have_levels, label,
                                 sizeof label)))
        goto cleanup;
    if (damper_create(c, &d, &dm, &e) != SO_OK) {
        cli_error("curves", "%s", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    cli_out_t out;
    if ((rc = cli_out_open(&out, a.out, "curves")))
        goto cleanup;
    f = out.f;
    char dl[300];
    dp_design_label(label, have_levels ? level : NULL, dl, sizeof dl);
    double vcav; /* where a chamber reaches the floor (damper.h); rebound: never */
    if ((rc = cli_csv_header(f, &cli_cmd_curves, a.case_path, c, dl, argc, argv))) {
    } else if (damper_cavitation_velocity(dm, DIR_COMPRESSION, &vcav, &e) != SO_OK ||
               (fprintf(f,
                        "# cavitation: compression from %.4g m/s (the rebound chamber at the %g "
                        "bar floor), rebound none\n",
                        vcav, c->fluid.cavitation_pressure / BAR),
                curves_write(f, dm, a.vmax, (int)a.npts, &e) != SO_OK)) {
        cli_error("curves", "%s", e.msg);
        rc = EXIT_RUN;
    }
    int wr = cli_out_close(&out, !rc);
    if (!rc)
        rc = wr;
cleanup:
    damper_free(dm);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_curves = {
    .name = "curves",
    .summary = "force-velocity curve of a design on a fine grid (CSV)",
    .run = cli_curves,
    .about = "Write the quasi-static force-velocity characteristic of a design as CSV on a\n"
             "uniform velocity grid from -vmax (compression) to +vmax (rebound): force,\n"
             "pressure drop, junction pressure, disc lift, critical disc stress, flow.\n",
    .options = curves_options};
