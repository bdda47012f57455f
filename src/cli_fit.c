/* shockopt fit: calibrate one direction's valve geometry (GSL least squares). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"
#include "case_io.h"
#include "cli.h"
#include "csv.h"
#include "fit.h"

static void fit_usage(FILE *f)
{
    fprintf(f,
            "usage: shockopt fit [-c CASE] --direction rebound|compression [--design LEVELS|NAME]\n"
            "                    [--target band|FILE.csv] [--params LIST]\n"
            "                    [--stress-target MPA@V] [-o OUT.cfg]\n\n"
            "Fit one direction's unknown valve geometry by bounded nonlinear least squares\n"
            "(GSL trust region) so that the design's quasi-static damping force matches the\n"
            "target: the band's nominal curve (default) or a measured CSV of velocity_m_per_s,\n"
            "force_N (magnitudes or signed). Residuals are relative, (F - F_target)/F_target.\n\n"
            "  -c, --case FILE        case to start from (default: built-in)\n"
            "  -r, --direction DIR    rebound or compression (required)\n"
            "  -d, --design ...       stack the targets belong to (default: reference design)\n"
            "  -t, --target T         band | FILE.csv\n"
            "  -p, --params LIST      free values among outer_radius, preload, bleed_area,\n"
            "                         port_area (default preload,bleed_area,port_area)\n"
            "  -s, --stress-target S  also set the stress factor c_sigma so that the critical\n"
            "                         disc of this direction sees S MPa at V m/s, e.g. 1007@2.5\n"
            "  -o, --output FILE      write the case with the fitted values (atomically)\n"
            "  -h, --help             this text\n\n"
            "Prints the fitted values and the residual per point on stdout.\n");
}

static int parse_params(const char *s, bool use[FIT_NPARAMS])
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    memset(use, 0, sizeof(bool) * FIT_NPARAMS);
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        int k = 0;
        while (k < FIT_NPARAMS && strcmp(t, fit_param_names[k]))
            k++;
        if (k == FIT_NPARAMS) {
            fprintf(stderr,
                    "shockopt fit: unknown parameter '%s' (allowed: outer_radius, preload, "
                    "bleed_area, port_area)\n",
                    t);
            return EXIT_USAGE;
        }
        use[k] = true;
    }
    return EXIT_OK;
}

int cli_fit(int argc, char **argv)
{
    static const struct option opts[] = {{"case", required_argument, NULL, 'c'},
                                         {"direction", required_argument, NULL, 'r'},
                                         {"design", required_argument, NULL, 'd'},
                                         {"target", required_argument, NULL, 't'},
                                         {"params", required_argument, NULL, 'p'},
                                         {"stress-target", required_argument, NULL, 's'},
                                         {"output", required_argument, NULL, 'o'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    const char *case_path = NULL, *levels = NULL, *target = "band", *out = NULL;
    const char *params = "preload,bleed_area,port_area", *stress = NULL;
    int dir = -1, ch;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:r:d:t:p:s:o:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'r':
            dir = !strcmp(optarg, "rebound")       ? DIR_REBOUND
                  : !strcmp(optarg, "compression") ? DIR_COMPRESSION
                                                   : -2;
            if (dir == -2) {
                fprintf(stderr, "shockopt fit: --direction must be rebound or compression\n");
                return EXIT_USAGE;
            }
            break;
        case 'd':
            levels = optarg;
            break;
        case 't':
            target = optarg;
            break;
        case 'p':
            params = optarg;
            break;
        case 's':
            stress = optarg;
            break;
        case 'o':
            out = optarg;
            break;
        case 'h':
            fit_usage(stdout);
            return EXIT_OK;
        default:
            fit_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (dir < 0 || optind < argc) {
        fprintf(stderr, "shockopt fit: %s\n",
                dir < 0 ? "--direction is required" : "unexpected argument");
        fit_usage(stderr);
        return EXIT_USAGE;
    }
    double s_mpa = 0, s_v = 0;
    if (stress &&
        (sscanf(stress, "%lf@%lf", &s_mpa, &s_v) != 2 || !(s_mpa > 0) || !(s_v > 0) || s_v > 20)) {
        fprintf(stderr, "shockopt fit: --stress-target '%s' must be MPA@V, e.g. 1007@2.5\n",
                stress);
        return EXIT_USAGE;
    }
    int rc = EXIT_OK;
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    fit_problem_t *p = calloc(1, sizeof *p);
    fit_result_t *r = calloc(1, sizeof *r);
    if (!c || !p || !r) {
        rc = EXIT_RUN;
        goto cleanup;
    }
    if ((rc = cli_load_case(case_path, c)))
        goto cleanup;
    int level[CASE_NVARS];
    bool have_levels;
    char label[256];
    if ((rc = cli_pick_design(c, levels, NULL, &p->design, level, &have_levels, label,
                              sizeof label)))
        goto cleanup;
    if ((rc = parse_params(params, p->use)))
        goto cleanup;
    p->dir = (direction_t)dir;
    fit_default_bounds(&c->valve[dir], p);
    if (!strcmp(target, "band")) {
        const band_t *b = &c->band[dir];
        p->n = b->n;
        for (int i = 0; i < b->n; i++) {
            p->velocity[i] = b->row[i].velocity;
            p->force[i] = b->row[i].fnom;
        }
    } else {
        double *cols[2] = {p->velocity, p->force};
        if (csv_read_table(target, 2, cols, FIT_MAX_POINTS, &p->n, &e) != SO_OK) {
            fprintf(stderr, "shockopt fit: %s\n", e.msg);
            rc = EXIT_USAGE;
            goto cleanup;
        }
        for (int i = 0; i < p->n; i++) {
            p->velocity[i] = fabs(p->velocity[i]);
            p->force[i] = fabs(p->force[i]);
            if (!(p->velocity[i] > 0) || !(p->force[i] > 0)) {
                fprintf(stderr, "shockopt fit: %s: row %d: velocity and force must be non-zero\n",
                        target, i + 1);
                rc = EXIT_USAGE;
                goto cleanup;
            }
        }
    }
    if (fit_valve(c, p, r, &e) != SO_OK) {
        fprintf(stderr, "shockopt fit: %s\n", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    printf("fit of the %s valve, design %s, target %s: %d iterations (%s)\n",
           direction_name((direction_t)dir), label, target, r->iterations, r->stop_reason);
    static const double from_file[FIT_NPARAMS] = {MM, MM, MM2, MM2};
    static const char *const units[FIT_NPARAMS] = {"mm", "mm", "mm^2", "mm^2"};
    for (int k = 0; k < FIT_NPARAMS; k++) {
        const double vb[] = {r->before.outer_radius, r->before.preload, r->before.bleed_area,
                             r->before.port_area};
        const double va[] = {r->after.outer_radius, r->after.preload, r->after.bleed_area,
                             r->after.port_area};
        printf("  %-13s %-5s %12.6g -> %12.6g %s\n", fit_param_names[k],
               p->use[k] ? "free" : "fixed", vb[k] / from_file[k], va[k] / from_file[k], units[k]);
    }
    printf("  %8s %10s %10s %10s\n", "v [m/s]", "target [N]", "model [N]", "resid [%]");
    for (int i = 0; i < p->n; i++)
        printf("  %8.3f %10.1f %10.1f %+10.3f\n", p->velocity[i], p->force[i], r->model_force[i],
               r->residual_pct[i]);
    printf("  rms %.3f %%, max |residual| %.3f %%\n", r->rms_pct, r->max_abs_pct);
    if (stress) {
        double cs;
        if (fit_stress_factor(c, &p->design, (direction_t)dir, s_v, s_mpa * MPA, &cs, &e)) {
            fprintf(stderr, "shockopt fit: %s\n", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        printf("  stress_factor %.6g -> %.6g (%g MPa at %g m/s)\n", c->disc.stress_factor, cs,
               s_mpa, s_v);
        c->disc.stress_factor = cs;
    }
    if (out) {
        if (case_io_save(out, c, &e) != SO_OK) {
            fprintf(stderr, "shockopt fit: %s\n", e.msg);
            rc = EXIT_RUN;
            goto cleanup;
        }
        printf("wrote %s\n", out);
    }
cleanup:
    free(c);
    free(p);
    free(r);
    return rc;
}
