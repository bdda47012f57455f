/* shockopt compare: the model against a measured force-velocity table or
 * spectrum, columns found by header name. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_compare_loops.h"
#include "cli_measured.h"
#include "csv.h"
#include "cvp.h"
#include "damper.h"
#include "vibration.h"

typedef struct {
    const char *case_path, *levels, *values, *out, *measured, *columns, *units, *summary, *loops;
    int kind; /* -1: from the columns, else K_FORCE or K_PSD */
    cli_sets_t sets;
    int decimal_comma;
} compare_args_t;

enum { K_FORCE, K_PSD, K_RECORD };
static const char *const kinds[] = {"force", "psd", "record", NULL};

static const cli_option_t opt_measured = {.type = CLI_STRING,
                                          .letter = 'm',
                                          .name = "measured",
                                          .argh = "FILE",
                                          .help = "the measurement (CSV)",
                                          .flags = CLI_F_REQUIRED | CLI_F_FILE_IN};
static const cli_option_t opt_kind = {
    .type = CLI_CHOICE,
    .name = "kind",
    .help = "what the file holds: an F-v table, a spectrum, or a dyno's raw record (time, "
            "position, force: its peak-velocity points are compared) (default: from its columns; "
            "needed without a header)",
    .words = kinds};
static const cli_option_t opt_summary = {.type = CLI_STRING,
                                         .name = "summary",
                                         .argh = "FILE",
                                         .help = "the summary to FILE instead of standard error",
                                         .flags = CLI_F_NO_SETTING};

static const cli_use_t compare_options[] = {
    {&opt_measured, CLI_AT(compare_args_t, measured)},
    {&opt_kind, CLI_AT(compare_args_t, kind)},
    {&cli_opt_case, CLI_AT(compare_args_t, case_path)},
    {&cli_opt_design, CLI_AT(compare_args_t, levels)},
    {&cli_opt_values, CLI_AT(compare_args_t, values)},
    {&cli_opt_set, CLI_AT(compare_args_t, sets)},
    {&cli_opt_columns, CLI_AT(compare_args_t, columns)},
    {&cli_opt_units, CLI_AT(compare_args_t, units)},
    {&cli_opt_decimal_comma, CLI_AT(compare_args_t, decimal_comma)},
    {&cli_opt_out, CLI_AT(compare_args_t, out)},
    {&opt_summary, CLI_AT(compare_args_t, summary)},
    {&cli_opt_loops, CLI_AT(compare_args_t, loops),
     .help = "a raw record's loops to FILE (CSV): each test point's last whole cycle beside the "
             "model's dyno loop at its stroke and peak velocity, at the same displacement; the "
             "energy per cycle and the rms difference in the summary"},
    {.opt = NULL}};

static const char *const v_names[] = {"velocity_m_per_s", "velocity", "v", "speed",
                                      "v_m_per_s",        NULL};
static const char *const f_names[] = {"force_N", "force", "F", "F_N", "load_N", NULL};
static const char *const hz_names[] = {"frequency_Hz", "frequency", "freq", "f", "Hz", NULL};
static const char *const db_names[] = {"level_dB", "level", "dB", "psd_dB", NULL};
static const char *const t_names[] = {"time_s", "time", "t", NULL};
static const char *const x_names[] = {"position_m", "position", "x", "displacement",
                                      "disp",       "pos",      NULL};

/* The measured points: x (velocity or frequency), y (force or level). */
typedef struct {
    int n, psd, record; /* record: the points are a raw record's peak-velocity points */
    double *x, *y;
    double *samples;  /* a record's time, position and force columns, SI */
    cli_record_t raw; /* ... and its strokes, for --loops */
} measured_t;

/* A raw record: time, position and force columns (any of their units),
 * reduced to its peak-velocity points (cvp.h). */
static int read_record(const compare_args_t *a, const csv_table_t *t, measured_t *m, err_t *e)
{
    double st = 1, sx = 1, sf = 1;
    int jt = cli_measured_column(t, a->columns, a->units, "t", t_names, 0, UNIT_TIME, &st, e);
    int jx = jt < 0 ? -1
                    : cli_measured_column(t, a->columns, a->units, "x", x_names, 1, UNIT_POSITION,
                                          &sx, e);
    int jf =
        jx < 0 ? -1
               : cli_measured_column(t, a->columns, a->units, "F", f_names, 2, UNIT_FORCE, &sf, e);
    if (jf < 0)
        return SO_ERR_INPUT;
    int n = csv_table_rows(t), rc = SO_OK, k = 0;
    double *col = malloc(sizeof *col * 3 * (size_t)(n + 1));
    cvp_point_t *pts = NULL;
    if (!col)
        return err_set(e, SO_ERR_RUN, "out of memory for %d rows", n);
    double *tt = col, *xx = col + n, *ff = col + 2 * n;
    for (int i = 0; !rc && i < n; i++) {
        if (csv_table_number(t, i, jt, 0, &tt[i], e) || csv_table_number(t, i, jx, 0, &xx[i], e) ||
            csv_table_number(t, i, jf, 0, &ff[i], e))
            rc = SO_ERR_INPUT;
        tt[i] *= st;
        xx[i] *= sx;
        ff[i] *= sf;
    }
    if (!rc && (rc = cvp_points(tt, xx, ff, n, &pts, &k, e)) != SO_OK)
        err_prefix(e, "%s", a->measured);
    if (!rc && (!(m->x = malloc(sizeof(double) * (size_t)k)) ||
                !(m->y = malloc(sizeof(double) * (size_t)k))))
        rc = err_set(e, SO_ERR_RUN, "out of memory for %d points", k);
    for (int i = 0; !rc && i < k; i++) {
        m->x[i] = pts[i].velocity;
        m->y[i] = pts[i].force;
    }
    m->n = rc ? 0 : k;
    m->record = 1;
    m->samples = col; /* kept for the loops */
    m->raw = (cli_record_t){n, tt, xx, ff, pts, rc ? 0 : k};
    if (!rc)
        rc = cli_measured_speed_check(a->measured, m->x, m->n, sx / st, e);
    return rc;
}

static int read_measured(const compare_args_t *a, measured_t *m, err_t *e)
{
    csv_table_t *t = NULL;
    int rc = cli_table_read(a->measured, a->decimal_comma, &t, e);
    if (rc)
        return rc;
    int header = csv_table_has_header(t);
    err_t ignore = {0};
    double unused;
    if (a->kind == K_RECORD || (a->kind < 0 && header &&
                                cli_measured_column(t, a->columns, a->units, "t", t_names, -1,
                                                    UNIT_TIME, &unused, &ignore) >= 0 &&
                                cli_measured_column(t, a->columns, a->units, "x", x_names, -1,
                                                    UNIT_POSITION, &unused, &ignore) >= 0)) {
        rc = read_record(a, t, m, e);
        csv_table_free(t);
        return rc;
    }
    if (a->kind >= 0) {
        m->psd = a->kind == K_PSD;
    } else if (!header) {
        csv_table_free(t);
        return err_set(e, SO_ERR_INPUT,
                       "%s: no header line: name the columns (velocity_m_per_s,force_N or "
                       "frequency_Hz,level_dB) or give --kind force|psd for the columns in "
                       "that order",
                       a->measured);
    } else {
        /* by the columns: a level column (or a mapped one) means a spectrum */
        m->psd = cli_table_column(t, a->columns, "dB", db_names, -1, &ignore) >= 0 &&
                 cli_table_column(t, a->columns, "f", hz_names, -1, &ignore) >= 0;
    }
    double sx = 1, sy = 1; /* the columns' units to SI */
    int jx = cli_measured_column(t, a->columns, a->units, m->psd ? "f" : "v",
                                 m->psd ? hz_names : v_names, 0,
                                 m->psd ? UNIT_FREQUENCY : UNIT_VELOCITY, &sx, e);
    int jy = jx < 0 ? -1
                    : cli_measured_column(t, a->columns, a->units, m->psd ? "dB" : "F",
                                          m->psd ? db_names : f_names, 1,
                                          m->psd ? UNIT_LEVEL : UNIT_FORCE, &sy, e);
    m->n = csv_table_rows(t);
    if (jx < 0 || jy < 0) {
        rc = SO_ERR_INPUT;
    } else if (!(m->x = malloc(sizeof(double) * (size_t)(m->n + 1))) ||
               !(m->y = malloc(sizeof(double) * (size_t)(m->n + 1)))) {
        rc = err_set(e, SO_ERR_RUN, "out of memory for %d rows", m->n);
    }
    for (int i = 0; !rc && i < m->n; i++) {
        if (csv_table_number(t, i, jx, 0, &m->x[i], e) ||
            csv_table_number(t, i, jy, 0, &m->y[i], e))
            rc = SO_ERR_INPUT;
        m->x[i] *= sx;
        m->y[i] *= sy;
    }
    if (!rc && !m->psd)
        rc = cli_measured_speed_check(a->measured, m->x, m->n, sx, e);
    csv_table_free(t);
    return rc;
}

/* max - min of v[0..n) */
static double spread(const double *v, int n)
{
    double lo = v[0], hi = v[0];
    for (int i = 1; i < n; i++) {
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
    }
    return hi - lo;
}

/* The model at the measured points. */
static int model_values(const case_t *c, const design_t *d, const compare_args_t *a,
                        const measured_t *ms, double *m, err_t *e)
{
    int rc = SO_OK;
    if (ms->psd) {
        vibration_t *vib = NULL;
        spectrum_t full = {0};
        psd_levels_t lv;
        rc = vibration_create(c, false, &vib, e);
        if (!rc)
            rc = vibration_levels(vib, c, d, &lv, &full, NULL, e);
        for (int i = 0; !rc && i < ms->n; i++) {
            double sum = 0;
            int cnt = 0;
            for (int k = 0; k < full.nbins; k++)
                if (fabs(full.freq[k] - ms->x[i]) <= c->spectrum.band_halfwidth + 1e-9) {
                    sum += full.psd[k];
                    cnt++;
                }
            if (!cnt)
                rc = err_set(e, SO_ERR_INPUT, "%s: %g Hz is outside the spectrum", a->measured,
                             ms->x[i]);
            else
                m[i] = 10 * log10(fmax(sum / cnt, 1e-300));
        }
        spectrum_free(&full);
        vibration_free(vib);
        return rc;
    }
    damper_t *dm = NULL;
    if ((rc = damper_create(c, d, &dm, e)))
        return SO_ERR_INPUT;
    for (int i = 0; !rc && i < ms->n; i++) {
        damper_point_t p;
        if (!(rc = damper_quasi_static(dm, ms->x[i], &p, e)))
            m[i] = p.force;
    }
    damper_free(dm);
    return rc;
}

/* One row a point: the values in their units, error = model - measured,
 * and for forces deviation_pct = 100 (|model| - |measured|) / |measured|, the
 * magnitudes' deviation as eval's deviation_pct (D7: a compression force 362
 * N of the model against 356 measured is +1.7 %, not -1.7 %); a spectrum's
 * has none (a percentage of a level in dB means nothing: 0.79 dB was 285 %).
 * Found by review. */
static void write_points(FILE *f, const measured_t *ms, const double *m)
{
    const char *u = ms->psd ? "dB" : "N";
    fprintf(f, "%s,measured_%s,model_%s,error_%s,deviation_pct\n",
            ms->psd ? "frequency_Hz" : "velocity_m_per_s", u, u, u);
    for (int i = 0; i < ms->n; i++) {
        double err = m[i] - ms->y[i];
        double dev =
            !ms->psd && ms->y[i] != 0 ? 100 * (fabs(m[i]) - fabs(ms->y[i])) / fabs(ms->y[i]) : NAN;
        const double row[] = {ms->x[i], ms->y[i], m[i], err, dev};
        for (int k = 0; k < 5; k++) {
            if (k)
                fputc(',', f);
            if (!isnan(row[k]))
                cli_put_num(f, row[k]);
        }
        fputc('\n', f);
    }
}

static void write_summary(FILE *f, const char *label, const compare_args_t *a, const measured_t *ms,
                          const double *m)
{
    int n = ms->n;
    double my = 0, mm = 0;
    for (int i = 0; i < n; i++) {
        my += ms->y[i];
        mm += m[i];
    }
    my /= n;
    mm /= n;
    double se = 0, sxy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; i++) {
        double err = m[i] - ms->y[i];
        se += err * err;
        sxy += (ms->y[i] - my) * (m[i] - mm);
        sxx += (m[i] - mm) * (m[i] - mm);
        syy += (ms->y[i] - my) * (ms->y[i] - my);
    }
    double fit = cli_measured_fit(ms->y, m, n); /* the one definition, as the unit check uses it */
    double corr = sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : NAN;
    char rms[CLI_NUM_LEN];
    fprintf(f, "design %s vs %s (%s, %d points): fit %.4f %%, correlation %.6f, rms error %s %s\n",
            label, a->measured,
            ms->psd      ? "spectrum"
            : ms->record ? "peak-velocity points of the record"
                         : "force-velocity",
            n, fit, corr, cli_num(rms, sqrt(se / n)), ms->psd ? "dB" : "N");
}

/* The model's values against the measurement before anything is written:
 * forces a unit factor explains (cli_measured_force_check), a model without
 * spread (no correlation).  EXIT_OK or EXIT_USAGE/EXIT_RUN after the message. */
static int check_model(const compare_args_t *a, const measured_t *ms, const double *m)
{
    err_t e = {0};
    if (!ms->psd && cli_measured_force_check(a->measured, ms->y, m, ms->n, &e)) {
        cli_error("compare", "%s", e.msg);
        return e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
    }
    if (spread(m, ms->n) == 0) {
        cli_error("compare",
                  "%s: the model gives %g at every point: no correlation to report (measure at "
                  "different %s)",
                  a->measured, m[0], ms->psd ? "frequencies" : "velocities");
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

/* What the measurement must be for the comparison asked: EXIT_OK, or
 * EXIT_USAGE after the message. */
static int check_measured(const compare_args_t *a, const measured_t *ms)
{
    if (a->loops && !ms->record)
        return cli_usage_error("compare",
                               "--loops: %s is not a raw record (time, position and force "
                               "columns, or --kind record)",
                               a->measured);
    /* the fit divides by the spread of the measurement, the correlation by
     * both spreads: one row or a constant column has neither */
    if (ms->n < 2 || spread(ms->y, ms->n) == 0) {
        cli_error("compare",
                  "%s: %s: fit and correlation need at least 2 rows with different measured "
                  "values",
                  a->measured,
                  ms->n < 2 ? (ms->n ? "one row" : "no rows") : "every measured value is equal");
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_compare(int argc, char **argv)
{
    compare_args_t a = {.kind = -1};
    int rc = cli_parse(&cli_cmd_compare, argc, argv, &a, NULL);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    /* v, F: force-velocity; f, dB: a spectrum; t, x (and F): a record */
    if ((rc = cli_map_check("compare", "columns", a.columns, "v,F,f,dB,t,x")) ||
        (rc = cli_map_check("compare", "units", a.units, "v,F,f,dB,t,x")))
        return rc;
    case_t *c = malloc(sizeof *c);
    measured_t ms = {0};
    double *m = NULL;
    FILE *f = NULL, *sf = NULL;
    cli_out_t out = {0}, sout = {0}, lout = {0};
    err_t e = {0};
    design_t d;
    char label[256];
    int level[CASE_NVARS];
    bool have;
    if (!c)
        return cli_error("compare", "out of memory"), EXIT_RUN;
    if ((rc = cli_load_case_set("compare", a.case_path, &a.sets, c)) ||
        (rc = cli_pick_design_ex("compare", c, a.levels, a.values, &d, level, &have, label,
                                 sizeof label)))
        goto cleanup;
    if (read_measured(&a, &ms, &e)) {
        cli_error("compare", "%s", e.msg);
        rc = e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
        goto cleanup;
    }
    if ((rc = check_measured(&a, &ms)))
        goto cleanup;
    if (!(m = calloc((size_t)ms.n, sizeof *m))) {
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (model_values(c, &d, &a, &ms, m, &e)) {
        cli_error("compare", "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    if ((rc = check_model(&a, &ms, m)))
        goto cleanup;
    if ((rc = cli_out_open(&out, a.out, "compare")) ||
        (a.summary && (rc = cli_out_open(&sout, a.summary, "compare"))) ||
        (a.loops && (rc = cli_out_open(&lout, a.loops, "compare"))))
        goto cleanup;
    f = out.f;
    sf = sout.f;
    char dl[300];
    dp_design_label(label, have ? level : NULL, dl, sizeof dl);
    if ((rc = cli_csv_header(f, &cli_cmd_compare, a.case_path, c, dl, argc, argv)))
        goto cleanup;
    write_points(f, &ms, m);
    write_summary(sf ? sf : stderr, label, &a, &ms, m);
    if (a.loops && !(rc = cli_csv_header(lout.f, &cli_cmd_compare, a.case_path, c, dl, argc, argv)))
        rc = cli_compare_loops(a.measured, c, &d, label, &ms.raw, lout.f, sf ? sf : stderr);
cleanup:;
    int wr = cli_out_close(&out, !rc);
    rc = rc ? rc : wr;
    wr = cli_out_close(&sout, !rc);
    rc = rc ? rc : wr;
    wr = cli_out_close(&lout, !rc);
    rc = rc ? rc : wr;
    free(c);
    free(ms.x);
    free(ms.y);
    free(ms.samples);
    free((void *)ms.raw.pts);
    free(m);
    return rc;
}

const cli_command_t cli_cmd_compare = {
    .name = "compare",
    .summary = "model against a measured force-velocity table or spectrum",
    .run = cli_compare,
    .about = "Compare the model with a measurement, as the paper's Table 8 and Fig. 14 do:\n"
             "  force: FILE has a velocity and a force column (signed: rebound > 0); the model\n"
             "         is the quasi-static characteristic at the same velocities;\n"
             "  psd:   FILE has a frequency and a level (dB) column; the model is the rod-\n"
             "         acceleration spectrum (A_f averaged over +- band_halfwidth_Hz).\n"
             "Columns are found by header name: velocity_m_per_s (or velocity, v, speed,\n"
             "v_m_per_s), force_N (force, F, F_N, load_N), frequency_Hz (frequency, freq, f,\n"
             "Hz), level_dB (level, dB, psd_dB); --columns v=NAME,F=NAME (f=, dB= for a\n"
             "spectrum) maps others; a unit in the header (\"Velocity [in/s]\", \"F (kN)\",\n"
             "velocity_mm_per_s, force_kN) is converted.  The kind follows the columns unless\n"
             "--kind is given; a file without a header needs --kind and has the columns in\n"
             "that order.\n"
             "Writes the error per point as CSV (stdout or -o FILE) and the summary -- the\n"
             "percentage fit 100 (1 - |y - m| / |y - mean(y)|) (normalized RMS, as MATLAB's\n"
             "compare), the correlation coefficient and the rms error -- to stderr (or\n"
             "--summary FILE).  A raw record (time, position, force: --kind record) gives a\n"
             "point per stroke (its peak velocity and the force there); --loops FILE writes\n"
             "each of its test points' last cycle beside the model's dyno loop at the same\n"
             "stroke and peak velocity, and the summary the energy per cycle of both.\n",
    .options = compare_options};
