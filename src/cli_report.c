/* shockopt report: one page for a set of designs, to mail to a customer:
 * F-v against the bands, PSD against the target, stresses, s-N, the front
 * with the designs marked, the objectives and constraints (eval's rows) and
 * the case's digest.  The plots are the program's (ui/plots, as `plot`
 * draws them), drawn with cairo (ui/picture) as a PDF, SVG or PNG page. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_eval.h"
#include "cli_picture.h"
#include "cli_report_impl.h"
#include "damper_problem.h"
#include "plots.h"
#include "units.h"
#include "vibration.h"

/* an A4 page in points; a PNG at 150 dpi */
#define PAGE_W   595.28
#define PAGE_H   841.89
#define PAGE_DPI 150.0

static const cli_use_t report_options[] = {
    {&cli_opt_case, CLI_AT(report_args_t, case_path)},
    {&cli_opt_design, CLI_AT(report_args_t, levels),
     .help = "a design of the page: six 1-based level numbers (3,7,3,4,1,8) or the name of a "
             "design in the case; repeated: the designs side by side, the first drawn as the "
             "design and the others over it",
     .max = REPORT_MAX, .flags = CLI_F_REQUIRED},
    {&cli_opt_values, CLI_AT(report_args_t, values)},
    {&cli_opt_set, CLI_AT(report_args_t, sets)},
    {&cli_opt_front, CLI_AT(report_args_t, front),
     .help = "the pareto.csv (optimize, enumerate or the TUI) whose front the page shows with "
             "the designs marked; without it the designs alone"},
    {&cli_opt_no_psd, CLI_AT(report_args_t, no_psd),
     .help = "skip the rig simulations: no PSD plot and no eps_PSD (fast)"},
    {&cli_opt_format, CLI_AT(report_args_t, format),
     .help = "pdf (the default), svg, png (150 dpi) or html (a web page, its plots inline "
             "SVG); -o FILE's extension also picks it"},
    {&cli_opt_out, CLI_AT(report_args_t, out), .help = "the report's file",
     .flags = CLI_F_REQUIRED},
    {.opt = NULL}};

void report_set_free(report_set_t *s)
{
    for (int i = 0; i < REPORT_MAX; i++)
        vib_result_free(&s->vr[i]);
    vib_result_free(&s->ref_vr);
}

/* The designs: picked, evaluated quasi-statically and, unless --no-psd, on
 * the rig against the target.  An exit status, the message printed. */
int report_evaluate(const report_args_t *a, const case_t *c, report_set_t *s)
{
    err_t e = {0};
    int rc;
    for (int i = 0; i < a->levels.n && i < REPORT_MAX; i++) {
        eval_one_t *o = &s->one[i];
        if ((rc = cli_pick_design_ex("report", c, a->levels.item[i], i ? NULL : a->values, &s->d[i],
                                     o->level, &o->have_levels, o->label, sizeof o->label)))
            return rc;
        s->n++;
        if (evaluate_quasi_static(c, &s->d[i], &o->r, &e)) {
            cli_error("report", "design %s: %s", o->label, e.msg);
            return e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        }
        o->qs_ok = true;
    }
    int k = case_find_design(c, c->reference_design);
    s->ref_is = -1;
    if (k >= 0 && !case_design_from_levels(c, c->design[k].level, &s->ref, NULL)) {
        s->ref_name = c->design[k].name;
        for (int i = 0; i < s->n && s->ref_is < 0; i++)
            if (!memcmp(s->one[i].level, c->design[k].level, sizeof s->one[i].level) &&
                s->one[i].have_levels)
                s->ref_is = i;
    }
    for (int i = 0; a->no_psd && i < s->n; i++)
        if (eval_verdict(c, &s->one[i]) == DP_NOT_JUDGED) {
            char why[400];
            dp_verdict_reason(c, DP_NOT_JUDGED, why, sizeof why);
            fprintf(stderr, "shockopt report: warning: design %s: feasibility not judged: %s\n",
                    s->one[i].label, why);
        }
    if (a->no_psd)
        return EXIT_OK;
    vibration_t *vib = NULL;
    rc = EXIT_OK;
    if (vibration_create(c, true, &vib, &e)) {
        cli_error("report", "%s", e.msg);
        return EXIT_RUN;
    }
    const psd_levels_t *t = vibration_target(vib);
    if (t) {
        s->target = *t;
        s->have_target = true;
    }
    s->target_tracking = *vibration_target_tracking(vib);
    for (int i = 0; i < s->n && !rc; i++) {
        psd_part_t *p = &s->one[i].psd;
        p->wanted = true;
        if (vibration_evaluate(vib, c, &s->d[i], &s->vr[i], &e)) {
            cli_error("report", "design %s: eps_PSD failed: %s", s->one[i].label, e.msg);
            rc = EXIT_RUN;
            break;
        }
        p->ok = true;
        p->eps = s->vr[i].eps;
        p->eps_se = s->vr[i].eps_se;
        p->mount_peak = s->vr[i].mount_peak;
        p->tracking = s->vr[i].tracking;
    }
    char w[4096];
    if (!rc && report_rig_warnings(c, s, w, sizeof w)) /* as on the page */
        fprintf(stderr, "shockopt report: warning: %s\n", w + strlen("WARNING: "));
    /* the reference's spectrum on the PSD plot: its own run unless it is one
     * of the page's designs */
    if (!rc && s->ref_name && s->ref_is < 0 &&
        vibration_evaluate(vib, c, &s->ref, &s->ref_vr, &e)) {
        cli_error("report", "the reference %s: eps_PSD failed: %s", s->ref_name, e.msg);
        rc = EXIT_RUN;
    }
    vibration_free(vib);
    return rc;
}

/* The plots' input: the first design, the others over it, the reference. */
void report_plot_input(const case_t *c, const report_set_t *s, plots_input_t *in)
{
    /* named even alone: a page mailed on says which design it shows (the
     * reference, named, is on every plot beside it) */
    *in = (plots_input_t){.c = c, .d = &s->d[0], .qs = &s->one[0].r, .d_name = s->one[0].label};
    if (s->ref_name) {
        in->ref = &s->ref;
        in->ref_name = s->ref_name;
    }
    for (int i = 1; i < s->n; i++) {
        in->overlay[in->n_overlay] = &s->d[i];
        in->overlay_name[in->n_overlay] = s->one[i].label;
        in->overlay_levels[in->n_overlay++] = s->vr[i].levels.n ? &s->vr[i].levels : NULL;
    }
    if (s->vr[0].levels.n)
        in->levels = &s->vr[0].levels;
    const vib_result_t *rv = s->ref_is >= 0 ? &s->vr[s->ref_is] : &s->ref_vr;
    if (s->ref_name && rv->levels.n)
        in->ref_levels = &rv->levels;
    if (s->have_target)
        in->target = &s->target;
}

/* The front of --front (eps_DF against eps_S) or, without it, the designs
 * alone; each design marked with its glyph of the other plots. */
int report_front_plot(const report_args_t *a, const case_t *c, const report_set_t *s, plot_t *p)
{
    double *x = NULL, *f = NULL, *g = NULL;
    int m = 2, n = 0;
    err_t e = {0};
    if (a->front && (n = dp_read_pareto(a->front, c, &x, &f, &g, &m, &e)) < 0) {
        cli_error("report", "%s", e.msg);
        return EXIT_USAGE;
    }
    int i1 = m == 4 ? 2 : m - 1; /* eps_S (a fourth objective is the travel) */
    for (int i = 0; m == 4 && i < n; i++)
        for (int j = 0; j < 3; j++)
            f[3 * i + j] = f[4 * i + j];
    m = m == 4 ? 3 : m;
    if (n > 0)
        plots_front(p, m, n, f, 0, i1, -1, false);
    else
        plot_set_labels(p, plots_objective_label(2, 0, false), plots_objective_label(2, 1, false));
    char t[300];
    if (a->front)
        snprintf(t, sizeof t, "Pareto front of %s, %d designs, and the designs", a->front, n);
    else
        snprintf(t, sizeof t, "the designs in objective space (no --front given)");
    plot_set_title(p, t);
    double x0, x1, y0, y1;
    plot_get_range(p, &x0, &x1, &y0, &y1);
    if (!n) /* the range is the designs' */
        x0 = y0 = INFINITY, x1 = y1 = -INFINITY;
    for (int i = 0; i < s->n; i++) {
        const eval_qs_t *r = &s->one[i].r;
        int id = i ? plots_overlay_series(i - 1) : 2;
        char glyph = i ? plots_overlay_glyph(i - 1) : '@', name[300];
        snprintf(name, sizeof name, "design %s", s->one[i].label);
        plot_series(p, id, name, glyph);
        plot_mark(p, id, r->eps_df, r->eps_s, glyph);
        x0 = fmin(x0, r->eps_df), x1 = fmax(x1, r->eps_df);
        y0 = fmin(y0, r->eps_s), y1 = fmax(y1, r->eps_s);
    }
    double mx = fmax(0.06 * (x1 - x0), 1e-3 * fmax(fabs(x0), 1)),
           my = fmax(0.06 * (y1 - y0), 1e-3 * fmax(fabs(y0), 1));
    plot_set_range(p, x0 - mx, x1 + mx, y0 - my, y1 + my);
    free(x);
    free(f);
    free(g);
    return EXIT_OK;
}

/* One cell of the table: "%.4g", "-" for NaN, "inf". */
static void cell_num(char *b, size_t n, double v)
{
    if (isnan(v))
        snprintf(b, n, "-");
    else if (isinf(v))
        snprintf(b, n, "%sinf", v < 0 ? "-" : "");
    else
        snprintf(b, n, "%.4g", v);
}

int report_table_cells(const case_t *c, const report_set_t *s, report_cells_t *txt)
{
    int rows = 1;
    eval_item_t *it = calloc(EVAL_MAX_ITEMS, sizeof *it);
    if (!it)
        return -1;
    memset(txt, 0, sizeof *txt);
    snprintf((*txt)[0][0], REPORT_CELL, "quantity");
    snprintf((*txt)[0][1], REPORT_CELL, "unit");
    for (int k = 0; k < s->n; k++) {
        snprintf((*txt)[0][2 + k], REPORT_CELL, "%.*s", REPORT_CELL - 1, s->one[k].label);
        int n = eval_report_items(c, &s->one[k], it);
        for (int i = 0, r = 1; i < n && r < REPORT_ROWS - 1; i++, r++) {
            snprintf((*txt)[r][0], REPORT_CELL, "%s", it[i].name);
            snprintf((*txt)[r][1], REPORT_CELL, "%s", it[i].unit);
            if (it[i].text[0]) /* feasible: "not judged" */
                snprintf((*txt)[r][2 + k], REPORT_CELL, "%s", it[i].text);
            else
                cell_num((*txt)[r][2 + k], REPORT_CELL, it[i].v);
            rows = r + 1 > rows ? r + 1 : rows;
            if (!strcmp(it[i].name, "feasible"))
                break;
        }
    }
    free(it);
    int r = rows++; /* the limits, each design's verdict */
    snprintf((*txt)[r][0], REPORT_CELL, "stress <= %.0f MPa", c->constraints.max_stress / MPA);
    snprintf((*txt)[r][1], REPORT_CELL, "limit");
    for (int k = 0; k < s->n; k++)
        snprintf((*txt)[r][2 + k], REPORT_CELL, "%s",
                 s->one[k].r.stress_excess <= 0 ? "ok" : "VIOLATED");
    if (c->constraints.max_psd_error > 0) {
        r = rows++;
        snprintf((*txt)[r][0], REPORT_CELL, "eps_psd <= %.4g", c->constraints.max_psd_error);
        snprintf((*txt)[r][1], REPORT_CELL, "limit");
        for (int k = 0; k < s->n; k++)
            snprintf((*txt)[r][2 + k], REPORT_CELL, "%s",
                     !s->one[k].psd.ok                           ? "not judged"
                     : dp_psd_within_limit(c, s->one[k].psd.eps) ? "ok"
                                                                 : "VIOLATED");
    }
    if (c->constraints.mount_travel > 0) {
        r = rows++;
        snprintf((*txt)[r][0], REPORT_CELL, "travel <= %.4g mm", c->constraints.mount_travel / MM);
        snprintf((*txt)[r][1], REPORT_CELL, "limit");
        for (int k = 0; k < s->n; k++)
            snprintf((*txt)[r][2 + k], REPORT_CELL, "%s",
                     !s->one[k].psd.ok                                   ? "not judged"
                     : dp_travel_excess(c, s->one[k].psd.mount_peak) > 0 ? "VIOLATED"
                                                                         : "ok");
    }
    return rows;
}

/* The objectives and constraints drawn as a table; returns its height. */
static double table(picture_t *pic, const case_t *c, const report_set_t *s, double x, double y,
                    double w)
{
    const char *cell[(REPORT_ROWS + 1) * REPORT_COLS] = {0};
    report_cells_t *txt = malloc(sizeof *txt);
    int cols = 2 + s->n, rows = txt ? report_table_cells(c, s, txt) : -1;
    if (rows < 0) {
        free(txt);
        return 0;
    }
    /* a design's column as wide as its numbers: a long name shortened in
     * the middle (its ends tell designs apart), not the whole table's font
     * shrunk past reading and off the page (found by review) */
    char head[REPORT_COLS][REPORT_CELL];
    for (int j = 2; j < cols; j++) {
        plot_text_middle(head[j], sizeof head[j], (*txt)[0][j], REPORT_HEAD_COLS, false);
        snprintf((*txt)[0][j], REPORT_CELL, "%s", head[j]);
    }
    for (int i = 0; i < rows; i++)
        for (int j = 0; j < cols; j++)
            cell[i * cols + j] = (*txt)[i][j];
    double h = picture_table(pic, x, y, w, rows, cols, cell, 7);
    free(txt);
    return h;
}

void report_title(const report_set_t *s, char *t, size_t n)
{
    snprintf(t, n, "shockopt report: design ");
    for (int i = 0; i < s->n; i++)
        snprintf(t + strlen(t), n - strlen(t), "%s%s", i ? (i + 1 < s->n ? ", " : " and ") : "",
                 s->one[i].label);
}

int report_digest(const report_args_t *a, const case_t *c, const report_set_t *s, int argc,
                  char **argv, char *about, size_t n)
{
    char dl[REPORT_MAX * 300] = "";
    for (int i = 0; i < s->n; i++) {
        char one[300];
        dp_design_label(s->one[i].label, s->one[i].have_levels ? s->one[i].level : NULL, one,
                         sizeof one);
        snprintf(dl + strlen(dl), sizeof dl - strlen(dl), "%s%s", i ? "; " : "", one);
    }
    return cli_csv_header_text(about, n, &cli_cmd_report, a->case_path, c, dl, argc, argv);
}

void report_settings(const report_args_t *a, const case_t *c, char *t, size_t n)
{
    double vs = 0;
    for (int i = 0; i < c->objectives.n_stress_v; i++)
        vs = fmax(vs, c->objectives.stress_velocity[i]);
    snprintf(t, n,
             "reference design %s; bands of %d rebound and %d compression points; stress (eq. 14) "
             "at %.3g m/s, allowable %.0f MPa, endurance %.0f MPa; eps_PSD (eq. 13) over "
             "%.3g-%.3g Hz, %s",
             c->reference_design, c->band[DIR_REBOUND].n, c->band[DIR_COMPRESSION].n, vs,
             c->constraints.max_stress / MPA, c->sn.endurance_stress / MPA, c->objectives.psd_f_lo,
             c->objectives.psd_f_hi, a->no_psd ? "not computed (--no-psd)" : "");
    if (!a->no_psd)
        snprintf(t + strlen(t), n - strlen(t), "%.3g s record", c->excitation.record);
}

int report_rig_warnings(const case_t *c, const report_set_t *s, char *t, size_t n)
{
    char w[900];
    int k = 0;
    t[0] = '\0';
    if (vibration_target_warning(c, &s->target_tracking, w, sizeof w)) {
        snprintf(t, n, "WARNING: %s", w);
        k++;
    }
    for (int i = 0; i < s->n; i++)
        if (s->one[i].psd.ok && sim_tracking_warning(&s->one[i].psd.tracking, w, sizeof w)) {
            size_t l = strlen(t);
            snprintf(t + l, n - l, "%sdesign %s: %s", k ? "; " : "WARNING: ", s->one[i].label, w);
            k++;
        }
    return k;
}

/* The page's head: its title, the case's digest (the '#' lines every CSV
 * starts with: version, case with its content digest, designs, settings)
 * and the case's key settings.  Returns the height used. */
static double head(picture_t *pic, const report_args_t *a, const case_t *c, const report_set_t *s,
                   double x, double y, int argc, char **argv)
{
    char t[1600], about[4096];
    report_title(s, t, sizeof t);
    /* wrapped: five long names ran off the page */
    double cy = y + 30 + picture_text_wrap(pic, x, y + 13, PAGE_W - 2 * x, 13, true, t);
    picture_text(pic, x, cy, 8, true, "case");
    if (report_digest(a, c, s, argc, argv, about, sizeof about))
        return -1;
    for (char *l = about, *nl; *l; l = nl + 1) {
        if (!(nl = strchr(l, '\n')))
            nl = l + strlen(l) - 1;
        else
            *nl = '\0';
        cy += picture_text_wrap(pic, x + 30, cy, PAGE_W - 2 * x - 30, 7, false,
                                l[0] == '#' ? l + 2 : l) +
              9;
    }
    report_settings(a, c, t, sizeof t);
    cy += picture_text_wrap(pic, x + 30, cy, PAGE_W - 2 * x - 30, 7, false, t);
    char w[4096]; /* the rig's test not as asked: the spectra are of another test */
    if (report_rig_warnings(c, s, w, sizeof w))
        cy += 9 + picture_text_wrap(pic, x + 30, cy + 9, PAGE_W - 2 * x - 30, 7, true, w);
    return cy + 6 - y;
}

const report_panel_t report_panels[REPORT_PANELS] = {
    {plots_force, "Damping force against rod velocity, with the customer's bands "
                  "(eq. 11-12: eps_DF)"},
    /* what plots_psd draws: the rod's acceleration spectrum, not a force */
    {plots_psd, "Power spectral density of the rod acceleration A_f, L in dB re 1 (m/s²)²/Hz, "
                "against the target (eq. 13: eps_PSD)"},
    {plots_stress, "Valve disc stress against rod velocity (eq. 14: eps_S)"},
    {plots_sn, "Fatigue: the critical discs on the s-N curve"},
};

plot_t *report_panel_plot(const report_args_t *a, int k, const plots_input_t *in)
{
    plot_t *p = plot_create(80, 24, PLOT_BRAILLE);
    if (!p)
        return NULL;
    report_panels[k].build(p, in);
    if (report_panels[k].build == plots_psd && a->no_psd)
        plot_set_note(p, "not computed (--no-psd)");
    return p;
}

/* The page: head, the four plots, the front and the table (A4 portrait). */
static int page(picture_t *pic, const report_args_t *a, const case_t *c, const report_set_t *s,
                int argc, char **argv)
{
    const double pw = PAGE_W, ph = PAGE_H;
    const double m = 28, gap = 8;
    double top = head(pic, a, c, s, m, m, argc, argv);
    if (top < 0) {
        cli_error("report", "the case's digest does not fit the page's head");
        return EXIT_RUN;
    }
    top += m + 6;
    double w = (pw - 2 * m - gap) / 2, h = (ph - m - top - 2 * gap) / 3;
    plots_input_t in;
    report_plot_input(c, s, &in);
    /* the four plots two by two, then the front beside the table */
    for (int k = 0; k < REPORT_PANELS; k++) {
        plot_t *q = report_panel_plot(a, k, &in);
        if (!q) {
            cli_error("report", "out of memory drawing the page");
            return EXIT_RUN;
        }
        picture_plot(pic, q, m + (k % 2) * (w + gap), top + (k / 2) * (h + gap), w, h);
        plot_free(q);
    }
    plot_t *p = plot_create(80, 24, PLOT_BRAILLE);
    int rc = p ? report_front_plot(a, c, s, p) : EXIT_RUN;
    if (!p)
        cli_error("report", "out of memory drawing the page");
    if (!rc)
        picture_plot(pic, p, m, top + 2 * (h + gap), w, h);
    plot_free(p);
    double ty = top + 2 * (h + gap);
    picture_text(pic, m + w + gap + 6, ty + 10, 7.5, true, "objectives and constraints");
    table(pic, c, s, m + w + gap + 6, ty + 14, w - 12);
    return rc;
}

static int report_parse(int argc, char **argv, report_args_t *a, int *fmt)
{
    *a = (report_args_t){.format = -1};
    int first, rc = cli_parse(&cli_cmd_report, argc, argv, a, &first);
    if (rc)
        return rc;
    if (a->format == CLI_FORMAT_TEXT)
        return cli_usage_error("report", "a report is a page: --format pdf, svg, png or html");
    return cli_picture_target("report", a->format, a->out, CLI_ACCEPT_HTML, fmt);
}

int cli_report(int argc, char **argv)
{
    report_args_t a;
    int fmt, rc = report_parse(argc, argv, &a, &fmt);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    case_t *c = malloc(sizeof *c);
    report_set_t *s = calloc(1, sizeof *s);
    picture_t *pic = NULL;
    err_t e = {0};
    rc = !c || !s ? EXIT_RUN : cli_load_case_set("report", a.case_path, &a.sets, c);
    if (!rc)
        rc = report_evaluate(&a, c, s);
    bool drew = !rc;
    if (!rc && fmt == CLI_PICTURE_HTML && report_html(&a, c, s, argc, argv, &e))
        rc = EXIT_RUN;
    else if (!rc && fmt != CLI_PICTURE_HTML) {
        if (picture_create((picture_format_t)fmt, PAGE_W, PAGE_H, PAGE_DPI / 72, &pic, &e))
            rc = EXIT_RUN;
        if (!rc)
            rc = page(pic, &a, c, s, argc, argv);
        if (!rc && picture_write(pic, a.out, &e))
            rc = EXIT_RUN;
    }
    if (e.code)
        cli_error("report", "%s", e.msg);
    picture_free(pic);
    if (drew)
        picture_release_fonts();
    if (s)
        report_set_free(s);
    free(s);
    free(c);
    return rc;
}

const cli_command_t cli_cmd_report = {
    .name = "report",
    .summary = "one page for a set of designs (PDF, SVG, PNG or HTML): plots, objectives, the case",
    .run = cli_report,
    .about = "Draw one A4 page for the designs given (up to 5, the first as the design and the\n"
             "others over it, each its own colour, line style and marker, as plot draws them):\n"
             "force vs velocity against the bands, the PSD against the target (the rig\n"
             "simulation of each design; --no-psd leaves it out), the disc stresses up to the\n"
             "fastest stress velocity, the s-N curve, the front of --front PARETO.csv with the\n"
             "designs marked (without it the designs alone, eps_DF against eps_S), the\n"
             "objectives and constraints (eval's rows) and the case's digest: the version, the\n"
             "case with its content digest, the designs and the settings, as every CSV's '#'\n"
             "lines say, and the case's key settings.  PDF by default; -o FILE's extension or\n"
             "--format picks SVG or PNG (150 dpi), or HTML: one self-contained web page with\n"
             "the same plots as inline SVG, the table and the digest as text (to mail or\n"
             "put on a wiki).  The file is written atomically.\n",
    .options = report_options};
