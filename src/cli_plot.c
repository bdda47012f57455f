/* shockopt plot: the TUI's text plots (the same builders, ui/plots, and
 * rasterizer, ui/plot) printed to stdout, for a quick look over SSH and for
 * reports, or the same recorded plot drawn as a picture (ui/picture: PNG,
 * SVG, PDF).  No ncurses is initialised. */
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cli.h"
#include "cli_picture.h"
#include "damper_problem.h"
#include "evaluate.h"
#include "plots.h"
#include "robust.h"
#include "vibration.h"

/* as the TUI's e key; --envelope's help prints it */
#define PLOT_ENVELOPE_SAMPLES 1000
#define PLOT_STR_(x)          #x
#define PLOT_STR(x)           PLOT_STR_(x)

typedef enum { K_CURVES, K_PSD, K_FRONT, K_STRESS, K_SN } plot_kind_t;

typedef struct {
    const char *case_path, *values, *front, *out, *size;
    cli_list_t levels; /* --design, repeated: the first is the design, the others overlaid */
    cli_sets_t sets;
    long w, h;
    bool ascii, grid, envelope, difference;
    int format;  /* --format: a word's index, -1 not given */
    int picture; /* the picture_format_t written, -1: text */
    plot_kind_t kind;
} plot_args_t;

static const cli_option_t opt_width = {.type = CLI_INT,
                                       .letter = 'W',
                                       .name = "width",
                                       .argh = "W",
                                       .help = "the text plot's columns (default 80)",
                                       .i = {PLOT_MIN_W, 1000}};
static const cli_option_t opt_height = {.type = CLI_INT,
                                        .letter = 'H',
                                        .name = "height",
                                        .argh = "H",
                                        .help = "the text plot's lines (default 24)",
                                        .i = {PLOT_MIN_H, 500}};
static const cli_option_t opt_grid = {
    .type = CLI_FLAG, .name = "grid", .help = "dotted lines at the ticks"};
static const cli_option_t opt_envelope = {
    .type = CLI_FLAG,
    .name = "envelope",
    .help = "curves: the P5-P95 band forces under the case's tolerances (" PLOT_STR(
        PLOT_ENVELOPE_SAMPLES) " Monte Carlo samples, seed 1, as robust)"};
static const cli_option_t opt_difference = {
    .type = CLI_FLAG,
    .name = "difference",
    .help = "curves: F - F_ref, each design's force less the reference design's (the band "
            "too)"};

static const cli_use_t plot_options[] = {
    {&cli_opt_case, CLI_AT(plot_args_t, case_path)},
    {&cli_opt_design, CLI_AT(plot_args_t, levels),
     .help = "six 1-based level numbers as in eq. 15 "
             "(3,7,3,4,1,8) or the name of a design in the "
             "case (default: its reference_design); "
             "repeated: the designs overlaid, each with its "
             "own glyph, named in the legend",
     .max = 1 + PLOTS_MAX_OVERLAY},
    {&cli_opt_values, CLI_AT(plot_args_t, values)},
    {&cli_opt_set, CLI_AT(plot_args_t, sets)},
    {&opt_width, CLI_AT(plot_args_t, w)},
    {&opt_height, CLI_AT(plot_args_t, h)},
    {&cli_opt_ascii, CLI_AT(plot_args_t, ascii)},
    {&opt_grid, CLI_AT(plot_args_t, grid)},
    {&opt_envelope, CLI_AT(plot_args_t, envelope)},
    {&opt_difference, CLI_AT(plot_args_t, difference)},
    {&cli_opt_front, CLI_AT(plot_args_t, front), .help = "front: the pareto.csv to plot"},
    {&cli_opt_format, CLI_AT(plot_args_t, format), .words = cli_picture_plot_formats},
    {&cli_opt_out, CLI_AT(plot_args_t, out),
     .help = "write to FILE (a picture: PNG, SVG or PDF by "
             "--format or the extension) instead of "
             "standard output"},
    {&cli_opt_size, CLI_AT(plot_args_t, size)},
    {.opt = NULL}};

static int plot_parse(int argc, char **argv, plot_args_t *a)
{
    static const char *const kinds[] = {"curves", "psd", "front", "stress", "sn"};
    *a = (plot_args_t){.format = -1};
    int first, rc = cli_parse(&cli_cmd_plot, argc, argv, a, &first);
    if (rc)
        return rc;
    if ((rc = cli_picture_target("plot", a->format, a->out, CLI_ACCEPT_TEXT, &a->picture)))
        return rc;
    if (a->picture >= 0 && (a->w || a->h || a->ascii))
        return cli_usage_error("plot", "--width, --height and --ascii are the text plot's: a "
                                       "picture's size is --size WxH");
    if (a->picture < 0 && a->size)
        return cli_usage_error("plot", "--size is a picture's: the text plot's is --width and "
                                       "--height");
    a->w = a->w ? a->w : 80;
    a->h = a->h ? a->h : 24;
    if (first >= argc)
        return cli_usage_error("plot", "which plot? curves, psd, front, stress or sn");
    if (first + 1 < argc)
        return cli_usage_error("plot", "unexpected argument '%s'", argv[first + 1]);
    int k = -1;
    for (int i = 0; i < 5; i++)
        if (!strcmp(argv[first], kinds[i]))
            k = i;
    if (k < 0)
        return cli_usage_error("plot", "unknown plot '%s': curves, psd, front, stress or sn",
                               argv[first]);
    a->kind = (plot_kind_t)k;
    if (a->kind == K_FRONT && !a->front)
        return cli_usage_error("plot", "front needs --front FILE (a pareto.csv written by "
                                       "optimize, enumerate or the TUI's export)");
    if (a->kind != K_FRONT && a->front)
        return cli_usage_error("plot", "--front is for the front plot only");
    if (a->kind == K_FRONT && (a->levels.n || a->values))
        return cli_usage_error("plot", "front plots a file: --design and --values do not apply");
    if (a->kind != K_CURVES && a->envelope)
        return cli_usage_error("plot", "--envelope is for the curves plot only");
    if (a->kind != K_CURVES && a->kind != K_PSD && a->difference)
        return cli_usage_error("plot", "--difference is for the curves and psd plots only (F - "
                                       "F_ref, L - L_ref)");
    if (a->envelope && a->difference)
        return cli_usage_error("plot", "--difference shows no envelope: give one of them");
    if (a->picture >= 0)
        return EXIT_OK; /* the picture's labels are UTF-8 (sigma as σ) */
    if (!a->ascii) {    /* braille needs UTF-8 */
        setlocale(LC_CTYPE, "");
        a->ascii = strcmp(nl_langinfo(CODESET), "UTF-8") != 0;
    }
    return EXIT_OK;
}

/* The front of a pareto.csv, eps_DF against eps_S. */
static int plot_front_file(const plot_args_t *a, const case_t *c, plot_t *p)
{
    double *x = NULL, *f = NULL, *g = NULL;
    int m = 0;
    err_t e = {0};
    int n = dp_read_pareto(a->front, c, &x, &f, &g, &m, &e);
    if (n < 0) {
        cli_error("plot", "%s", e.msg);
        return EXIT_USAGE;
    }
    if (m == 4) { /* the travel objective (optimizer.travel_objective): the plot shows the
                     three of the paper */
        for (int i = 0; i < n; i++)
            for (int j = 0; j < 3; j++)
                f[3 * i + j] = f[4 * i + j];
        m = 3;
    }
    char title[96];
    snprintf(title, sizeof title, "Pareto front, %d designs", n);
    plot_set_title(p, title);
    plots_front(p, m, n, f, 0, m - 1, -1, a->grid);
    free(x);
    free(f);
    free(g);
    return EXIT_OK;
}

/* The rig simulation of a design for the PSD plot: its levels into *levels,
 * the target into *target when not NULL. */
static int plot_psd_run(const case_t *c, const vibration_t *vib, const design_t *d,
                        vib_result_t *vr, double *eps)
{
    err_t e = {0};
    int rc = vibration_evaluate(vib, c, d, vr, &e);
    if (rc)
        cli_error("plot", "%s", e.msg);
    else
        *eps = vr->eps;
    return rc ? EXIT_RUN : EXIT_OK;
}

/* The PSD plot: the design's, the reference's (the design's own when they
 * are one: ref_is_d) and every overlay's levels against the target. */
static int plot_psd(const case_t *c, const design_t *d, const design_t *over, bool ref_is_d,
                    plots_input_t *in, plot_t *p, double *eps)
{
    vibration_t *vib = NULL;
    err_t e = {0};
    vib_result_t *vr = calloc(2 + PLOTS_MAX_OVERLAY, sizeof *vr);
    int rc = vr ? EXIT_OK : EXIT_RUN;
    if (!rc && vibration_create(c, true, &vib, &e)) {
        cli_error("plot", "%s", e.msg);
        rc = EXIT_RUN;
    }
    psd_levels_t target;
    double eps_o;
    if (!rc && !(rc = plot_psd_run(c, vib, d, &vr[0], eps))) {
        const psd_levels_t *t = vibration_target(vib);
        in->levels = &vr[0].levels;
        if (t) {
            target = *t;
            in->target = &target;
        }
    }
    if (!rc && in->ref && ref_is_d)
        in->ref_levels = in->levels;
    else if (!rc && in->ref && !(rc = plot_psd_run(c, vib, in->ref, &vr[1], &eps_o)))
        in->ref_levels = &vr[1].levels;
    for (int i = 0; !rc && i < in->n_overlay; i++)
        if (!(rc = plot_psd_run(c, vib, &over[i], &vr[2 + i], &eps_o)))
            in->overlay_levels[i] = &vr[2 + i].levels;
    if (!rc)
        plots_psd(p, in);
    for (int i = 0; vr && i < 2 + PLOTS_MAX_OVERLAY; i++)
        vib_result_free(&vr[i]);
    free(vr);
    vibration_free(vib);
    return rc;
}

/* The overlays: --design after the first, each with its name. */
static int plot_overlays(const plot_args_t *a, const case_t *c, design_t *over, char (*label)[256],
                         plots_input_t *in)
{
    int level[CASE_NVARS], rc;
    bool have;
    for (int i = 1; i < a->levels.n && i <= PLOTS_MAX_OVERLAY; i++) {
        if ((rc = cli_pick_design_ex("plot", c, a->levels.item[i], NULL, &over[i - 1], level, &have,
                                     label[i - 1], sizeof label[i - 1])))
            return rc;
        in->overlay[in->n_overlay] = &over[i - 1];
        in->overlay_name[in->n_overlay++] = label[i - 1];
    }
    return EXIT_OK;
}

static int plot_design(const plot_args_t *a, const case_t *c, plot_t *p)
{
    design_t d, ref, over[PLOTS_MAX_OVERLAY];
    int level[CASE_NVARS], rc;
    bool have_levels;
    char label[256], olabel[PLOTS_MAX_OVERLAY][256];
    if ((rc = cli_pick_design_ex("plot", c, a->levels.n ? a->levels.item[0] : NULL, a->values, &d,
                                 level, &have_levels, label, sizeof label)))
        return rc;
    err_t e = {0};
    eval_qs_t qs;
    if (evaluate_quasi_static(c, &d, &qs, &e)) {
        cli_error("plot", "design %s: %s", label, e.msg);
        return EXIT_RUN;
    }
    plots_input_t in = {.c = c, .d = &d, .qs = &qs, .grid = a->grid, .difference = a->difference};
    if ((rc = plot_overlays(a, c, over, olabel, &in)))
        return rc;
    int k = case_find_design(c, c->reference_design);
    bool ref_is_d = false;
    if (k >= 0 && !case_design_from_levels(c, c->design[k].level, &ref, NULL)) {
        in.ref = &ref;
        in.ref_name = c->design[k].name;
        ref_is_d = have_levels && !memcmp(c->design[k].level, level, sizeof level);
    } else if (a->difference) {
        cli_error("plot", "--difference: the reference design %s does not evaluate",
                  c->reference_design);
        return EXIT_RUN;
    }
    if (in.n_overlay || in.ref) /* several designs: each named in the legend */
        in.d_name = label;
    robust_result_t rr;
    if (a->envelope) {
        robust_options_t o = {PLOT_ENVELOPE_SAMPLES, 1, 0};
        if (robust_run(c, &d, &o, &rr, &e)) {
            cli_error("plot", "%s", e.msg);
            return EXIT_RUN;
        }
        in.robust = &rr;
    }
    double eps = NAN;
    switch (a->kind) {
    case K_CURVES:
        plots_force(p, &in);
        break;
    case K_PSD:
        rc = plot_psd(c, &d, over, ref_is_d, &in, p, &eps);
        break;
    case K_STRESS:
        plots_stress(p, &in);
        break;
    default:
        plots_sn(p, &in);
        break;
    }
    if (!rc) { /* the design (and eps_PSD) in the plot's title */
        char t[1600];
        char dl[300]; /* its name and levels, as the TUI's pictures and '# design:' lines */
        dp_design_label(label, have_levels ? level : NULL, dl, sizeof dl);
        snprintf(t, sizeof t, "%s, design %s", plot_title(p), dl);
        for (int i = 0; i < in.n_overlay; i++)
            snprintf(t + strlen(t), sizeof t - strlen(t), "%s%s", i ? ", " : " with ", olabel[i]);
        if (isfinite(eps))
            snprintf(t + strlen(t), sizeof t - strlen(t), ", eps_PSD %.4f", eps);
        plot_set_title(p, t);
    }
    return rc;
}

/* The text plot's rows, to the -o file (atomically) or standard output. */
static int write_rows(FILE *f, const void *arg, err_t *e)
{
    (void)e;
    const plot_t *p = arg;
    for (int r = 0; r < plot_height(p); r++)
        fprintf(f, "%s\n", plot_row(p, r));
    return ferror(f) ? SO_ERR_RUN : SO_OK;
}

/* The plot as the options ask: the text rows or a picture (the same
 * recorded plot drawn with cairo, ui/picture). */
static int plot_output(const plot_args_t *a, plot_t *p)
{
    err_t e = {0};
    if (a->picture < 0) {
        plot_render(p);
        if (!a->out || !strcmp(a->out, "-"))
            return write_rows(stdout, p, &e) ? EXIT_RUN : EXIT_OK;
    } else {
        double w, h;
        int rc = cli_picture_size("plot", a->size, PICTURE_PLOT_W, PICTURE_PLOT_H, &w, &h);
        if (rc)
            return rc;
        const plot_t *one = p;
        picture_plots_write(&one, 1, (picture_format_t)a->picture, w, h, NULL, a->out, NULL, &e);
        picture_release_fonts();
    }
    if (!e.code && a->picture < 0)
        atomic_file_write(a->out, write_rows, p, NULL, &e);
    if (e.code)
        cli_error("plot", "%s", e.msg);
    return e.code ? EXIT_RUN : EXIT_OK;
}

int cli_plot(int argc, char **argv)
{
    plot_args_t a;
    int rc = plot_parse(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    plot_t *p =
        plot_create((int)a.w, (int)a.h, a.ascii && a.picture < 0 ? PLOT_ASCII : PLOT_BRAILLE);
    if (!c || !p) {
        cli_error("plot", "out of memory");
        free(c);
        plot_free(p);
        return EXIT_RUN;
    }
    if (!(rc = cli_load_case_set("plot", a.case_path, &a.sets, c)))
        rc = a.kind == K_FRONT ? plot_front_file(&a, c, p) : plot_design(&a, c, p);
    if (!rc)
        rc = plot_output(&a, p);
    plot_free(p);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_plot = {
    .name = "plot",
    .summary = "the TUI's plots (curves, psd, front, stress, s-N): text, or PNG/SVG/PDF",
    .run = cli_plot,
    .operands = "curves|psd|front|stress|sn",
    .about = "Print one of the terminal UI's plots of a design as text on stdout:\n"
             "  curves  damping force vs rod velocity with the tolerance band, nominal\n"
             "          points, the case's reference design and out-of-band marks;\n"
             "          --difference: F - F_ref against the reference design\n"
             "  psd     rod-acceleration levels A_f against the target (eq. 13; runs the\n"
             "          rig simulation of the design, a few seconds); --difference:\n"
             "          L - L_ref in dB, the reference's spectrum the zero line\n"
             "  front   a Pareto front read from --front FILE (a pareto.csv written by\n"
             "          optimize, enumerate or the TUI's export): eps_DF against eps_S,\n"
             "          the points of a three-objective front split by eps_PSD.  Nothing\n"
             "          is optimized: without --front it is refused.\n"
             "  stress  critical disc stress of each valve vs rod speed, with the\n"
             "          allowable and the endurance stress\n"
             "  sn      the s-N curve with the design's critical disc\n"
             "Several --design: the first is the design, the others are drawn over it,\n"
             "each with its own glyph as well as colour, named in the legend.\n"
             "--format png|svg|pdf -o FILE (or -o FILE.png, .svg, .pdf) draws the same plot\n"
             "as a picture (cairo): each series its own colour and line style, its glyph a\n"
             "marker, named in the legend; axes with their units and ticks.\n",
    .options = plot_options};
