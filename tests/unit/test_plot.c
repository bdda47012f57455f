/* ui/plot: golden-text tests in UTF-8 (braille) and ASCII modes, ticks. */
#include "test_util.h"

#include <math.h>
#include <string.h>

#include "case_io.h"
#include "evaluate.h"
#include "plot.h"
#include "plots.h"
#include "units.h"
#include "utf8.h"

static char *render(plot_mode_t mode)
{
    plot_t *p = plot_create(40, 12, mode);
    assert_non_null(p);
    plot_set_title(p, "test");
    plot_set_labels(p, "v [m/s]", "F [N]");
    plot_set_range(p, 0, 2, 0, 1000);
    plot_series(p, 0, "curve", '*');
    plot_series(p, 1, "band", '+');
    double x[21], y[21];
    for (int i = 0; i <= 20; i++) {
        x[i] = 0.1 * i;
        y[i] = 500 * x[i];
    }
    plot_line(p, 0, x, y, 21);
    const double bx[] = {0.5, 1.0, 1.5}, by[] = {300, 600, 900};
    plot_points(p, 1, bx, by, 3);
    plot_mark(p, 1, 1.0, 100, '@');
    plot_render(p);
    size_t cap = 4096, len = 0;
    char *out = malloc(cap);
    out[0] = '\0';
    for (int r = 0; r < plot_height(p); r++)
        len += (size_t)snprintf(out + len, cap - len, "%s\n", plot_row(p, r));
    /* colour map: the marked point belongs to series 1, axes to none */
    int found = 0;
    for (int r = 0; r < plot_height(p); r++)
        for (int c = 0; c < plot_width(p); c++)
            found |= plot_cell_series(p, r, c) == 1;
    assert_true(found);
    assert_int_equal(plot_cell_series(p, plot_height(p) - 3, 4), -1); /* the axis */
    plot_free(p);
    return out;
}

static char *golden(const char *name)
{
    const char *src = getenv("SHOCKOPT_SRCDIR");
    char path[1024];
    snprintf(path, sizeof path, "%s/tests/data/golden/%s", src ? src : ".", name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = calloc(1, 8192);
    size_t n = fread(buf, 1, 8191, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void check(plot_mode_t mode, const char *name)
{
    char *out = render(mode), *want = golden(name);
    if (!want || getenv("SHOCKOPT_UPDATE_GOLDEN")) {
        /* print the rendering so a reviewer can freeze it */
        fprintf(stderr, "---- %s ----\n%s", name, out);
        if (!want)
            fail_msg("golden file %s missing", name);
    }
    if (strcmp(out, want))
        fail_msg("%s differs:\n%s\nexpected:\n%s", name, out, want);
    free(out);
    free(want);
}

static void golden_ascii(void **state)
{
    (void)state;
    check(PLOT_ASCII, "plot_ascii.txt");
    char *out = render(PLOT_ASCII);
    for (const char *s = out; *s; s++)
        assert_true((unsigned char)*s < 128); /* 7-bit only */
    free(out);
}

static void golden_braille(void **state)
{
    (void)state;
    check(PLOT_BRAILLE, "plot_braille.txt");
    char *out = render(PLOT_BRAILLE);
    assert_non_null(strstr(out, "\xe2\xa0")); /* braille patterns U+28xx present */
    free(out);
}

static void ticks_125(void **state)
{
    (void)state;
    double t[16];
    int n = plot_ticks(0, 1000, 6, t);
    assert_int_equal(n, 6);
    assert_close(t[1], 200, 0, 1e-9);
    n = plot_ticks(-2.5, 2.5, 6, t);
    assert_close(t[1] - t[0], 1.0, 0, 1e-12);
    assert_close(t[0], -2, 0, 1e-12);
    n = plot_ticks(0.013, 0.087, 5, t);
    assert_close(t[1] - t[0], 0.02, 1e-9, 0);
    for (int i = 0; i < n; i++)
        assert_true(t[i] >= 0.013 - 1e-12 && t[i] <= 0.087 + 1e-12);
    assert_int_equal(plot_ticks(1, 1, 5, t), 0);
    /* two ticks at least, inside the range, where the step for max leaves
     * one or none: [0.3, 2.9] (step 5), a range grown to a tiny negative
     * start (only 0), one that is all between two multiples */
    const double lo[] = {0.3, -1.234e-05, 0.001355}, hi[] = {2.9, 3.3, 0.001405};
    for (int k = 0; k < 3; k++) {
        n = plot_ticks(lo[k], hi[k], 2, t);
        assert_int_equal(n, 2);
        assert_true(t[0] >= lo[k] && t[1] <= hi[k] && t[1] > t[0]);
    }
    /* of more than max finer ticks, the first and last: the ends labelled */
    n = plot_ticks(0.001355, 0.001405, 2, t);
    assert_close(t[0], 0.00136, 1e-9, 0);
    assert_close(t[1], 0.0014, 1e-9, 0);
}

/* Words (labels) of a row. */
static int words(const char *row)
{
    int n = 0;
    for (const char *s = row; *s; s++)
        n += (s == row || s[-1] == ' ') && *s != ' ';
    return n;
}

/* Pareto's eps_DF-eps_S projection at 80 columns (25 wide): an x range
 * grown a hair below 0 labels two ticks or more, never "-1.234e-05". */
static void narrow_x_axis_two_labels(void **state)
{
    (void)state;
    const double x0[] = {-1.234e-05, 0.001355, 0.0013, 0.3};
    const double x1[] = {3.3, 0.001405, 3.31, 2.9};
    for (int k = 0; k < 4; k++) {
        plot_t *p = plot_create(25, 10, PLOT_ASCII);
        plot_set_labels(p, "eps_DF", "eps_S");
        plot_set_range(p, x0[k], x1[k], 7.3, 8.7);
        plot_render(p);
        const char *labels = plot_row(p, plot_height(p) - 2);
        if (words(labels) < 2 || strstr(labels, "e-"))
            fail_msg("x range [%g, %g]: tick labels \"%s\"", x0[k], x1[k], labels);
        plot_free(p);
    }
}

/* Characters (columns) of a UTF-8 row. */
static int cols(const char *s)
{
    int n = 0;
    for (; *s; s += (int)utf8_len(s))
        n++;
    return n;
}

static char *all_rows(const plot_t *p)
{
    size_t cap = (size_t)plot_height(p) * ((size_t)plot_width(p) * 4 + 1) + 1, len = 0;
    char *out = malloc(cap);
    out[0] = '\0';
    for (int r = 0; r < plot_height(p); r++)
        len += (size_t)snprintf(out + len, cap - len, "%s\n", plot_row(p, r));
    return out;
}

/* Every row is exactly w columns, whatever the labels' UTF-8. */
static void rows_have_width(const plot_t *p)
{
    for (int r = 0; r < plot_height(p); r++)
        if (cols(plot_row(p, r)) != plot_width(p))
            fail_msg("row %d has %d columns, not %d: '%s'", r, cols(plot_row(p, r)), plot_width(p),
                     plot_row(p, r));
}

/* A narrow plot: the legend wraps onto more rows and keeps every series,
 * each sample coloured as its series. */
static void legend_wraps_complete_coloured(void **state)
{
    (void)state;
    static const char *const names[] = {"design", "band min/max", "nominal", "reference 19",
                                        "out of band"};
    static const char glyphs[] = "*+xo!";
    for (int mode = 0; mode < 2; mode++) {
        plot_t *p = plot_create(30, 14, (plot_mode_t)mode);
        plot_set_labels(p, "v [m/s]", "F [N]");
        plot_set_title(p, "force");
        plot_set_range(p, 0, 1, 0, 1);
        double x[2] = {0, 1}, y[2] = {0, 1};
        for (int i = 0; i < 5; i++)
            plot_series(p, i, names[i], glyphs[i]);
        plot_line(p, 0, x, y, 2);
        plot_render(p);
        assert_true(plot_legend_rows(p) >= 3);
        char *out = all_rows(p);
        for (int i = 0; i < 5; i++)
            if (!strstr(out, names[i]))
                fail_msg("legend lacks '%s':\n%s", names[i], out);
        /* the sample before each name carries the series' colour */
        for (int i = 0; i < 5; i++) {
            int found = 0;
            for (int r = 0; r < plot_legend_rows(p); r++) {
                const char *row = plot_row(p, r), *at = strstr(row, names[i]);
                if (!at)
                    continue;
                int c = 0;
                for (const char *s = row; s < at; s += (int)utf8_len(s))
                    c++;
                found = plot_cell_series(p, r, c - 2) == i;
            }
            if (!found)
                fail_msg("legend sample of '%s' not coloured as series %d:\n%s", names[i], i, out);
        }
        rows_have_width(p);
        free(out);
        plot_free(p);
    }
}

/* Count the y tick labels: '+' on the y axis above the x axis. */
static int y_ticks(const plot_t *p)
{
    int n = 0;
    for (int r = plot_legend_rows(p); r < plot_height(p) - 3; r++) {
        const char *row = plot_row(p, r);
        const char *bar = strpbrk(row, "|+");
        n += bar && *bar == '+';
    }
    return n;
}

static plot_t *sized(int w, int h, bool grid)
{
    plot_t *p = plot_create(w, h, PLOT_ASCII);
    plot_set_labels(p, "x [1]", "y [1]");
    plot_set_range(p, 0, 10, -3, 3);
    plot_set_grid(p, grid);
    plot_series(p, 0, "s", '*');
    double x[2] = {0, 10}, y[2] = {-3, 3};
    plot_line(p, 0, x, y, 2);
    plot_render(p);
    return p;
}

/* 1-2-5 ticks whose density follows the size. */
static void tick_density_follows_size(void **state)
{
    (void)state;
    plot_t *small = sized(40, 12, false), *large = sized(160, 48, false);
    int ns = y_ticks(small), nl = y_ticks(large);
    assert_true(ns >= 3);
    assert_true(nl >= 2 * ns);
    /* the x tick labels: more of them on the wide plot */
    const char *xs = plot_row(small, plot_height(small) - 2),
               *xl = plot_row(large, plot_height(large) - 2);
    int cs = 0, cl = 0;
    for (const char *s = xs; *s; s++)
        cs += (s == xs || s[-1] == ' ') && *s != ' ';
    for (const char *s = xl; *s; s++)
        cl += (s == xl || s[-1] == ' ') && *s != ' ';
    assert_true(cl > cs);
    assert_true(cs >= 3);
    plot_free(small);
    plot_free(large);
}

static void grid_toggles(void **state)
{
    (void)state;
    plot_t *off = sized(60, 20, false), *on = sized(60, 20, true);
    char *a = all_rows(off), *b = all_rows(on);
    assert_null(strchr(a, '.'));
    assert_non_null(strchr(b, '.'));
    free(a);
    free(b);
    plot_free(off);
    plot_free(on);
}

/* A note (e.g. "computing") in the data area; UTF-8 labels keep the width. */
static void note_and_utf8_labels(void **state)
{
    (void)state;
    plot_t *p = plot_create(70, 16, PLOT_BRAILLE);
    plot_set_labels(p, "f [Hz]", "L [dB re 1 (m/s²)²/Hz]");
    plot_set_range(p, 1, 30, -20, 5);
    plot_set_note(p, "ε_PSD computing…");
    plot_series(p, 0, "design", '*');
    plot_render(p);
    assert_non_null(strstr(plot_row(p, 0), "L [dB re 1 (m/s²)²/Hz]"));
    char *out = all_rows(p);
    assert_non_null(strstr(out, "ε_PSD computing…"));
    rows_have_width(p);
    free(out);
    plot_free(p);
}

/* The force plot's y-range holds the band even when the design misses it
 * (#14 is far out of band): every band min/max value is inside the range,
 * so the band's line appears on the plot near both extremes. */
static void force_plot_band_inside(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load(NULL, c, &e), SO_OK);
    design_t d;
    int k = case_find_design(c, "14");
    assert_true(k >= 0);
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &d, &e), SO_OK);
    eval_qs_t qs;
    assert_int_equal(evaluate_quasi_static(c, &d, &qs, &e), SO_OK);
    /* a design far below the band: halve the band's forces' scale by
     * raising the band instead, so the design misses it entirely */
    for (int dir = 0; dir < DIR_COUNT; dir++)
        for (int i = 0; i < c->band[dir].n; i++) {
            band_row_t *b = &c->band[dir].row[i];
            b->fmin *= 4;
            b->fnom *= 4;
            b->fmax *= 4;
        }
    design_t ref;
    int k19 = case_find_design(c, "19");
    assert_int_equal(case_design_from_levels(c, c->design[k19].level, &ref, &e), SO_OK);
    plots_input_t in = {.c = c, .d = &d, .qs = &qs, .ref = &ref, .ref_name = "19"};
    plot_t *p = plot_create(80, 24, PLOT_ASCII);
    plots_force(p, &in);
    plot_render(p);
    char *out = all_rows(p);
    /* the band is drawn ('+' in the data area) in the top and bottom rows */
    int top = plot_legend_rows(p), bottom = plot_height(p) - 4, band_top = 0, band_bottom = 0;
    for (int r = top; r < top + 3; r++)
        for (int col = 6; col < 80; col++)
            band_top |= plot_cell_series(p, r, col) == 1;
    for (int r = bottom - 2; r <= bottom; r++)
        for (int col = 6; col < 80; col++)
            band_bottom |= plot_cell_series(p, r, col) == 1;
    if (!band_top || !band_bottom)
        fail_msg("band clipped:\n%s", out);
    /* and the y tick labels reach the band's extremes (within one step) */
    double bmax = 0, bmin = 0, tmax = -INFINITY, tmin = INFINITY, t[32];
    int nt = 0;
    for (int i = 0; i < c->band[DIR_REBOUND].n; i++)
        bmax = fmax(bmax, c->band[DIR_REBOUND].row[i].fmax);
    for (int i = 0; i < c->band[DIR_COMPRESSION].n; i++)
        bmin = fmin(bmin, -c->band[DIR_COMPRESSION].row[i].fmax);
    for (int r = top; r < plot_height(p) - 3 && nt < 32; r++) {
        const char *row = plot_row(p, r);
        char *end;
        double v = strtod(row, &end);
        if (end != row && *end == '+') {
            t[nt++] = v;
            tmax = fmax(tmax, v);
            tmin = fmin(tmin, v);
        }
    }
    assert_true(nt >= 3);
    double step = fabs(t[0] - t[1]);
    if (!(tmax >= bmax - step && tmin <= bmin + step))
        fail_msg("y range [%g, %g] (step %g) misses the band [%g, %g]:\n%s", tmin, tmax, step, bmin,
                 bmax, out);
    for (int i = 0; i < 5; i++) {
        static const char *const names[] = {"design", "band min/max", "nominal", "reference 19",
                                            "out of band"};
        if (!strstr(out, names[i]))
            fail_msg("force legend lacks %s:\n%s", names[i], out);
    }
    free(out);
    plot_free(p);
    free(c);
}

/* A stale PSD plot says so and names the curve the previous design's. */
/* The force curve drawn with the bands is the model at the bands'
 * temperature (found by review: it was the operating one's while the
 * bands were checked at constraints.band_temperature_K). */
static void force_curve_at_the_bands_temperature(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    design_t d;
    int l19[6] = {3, 7, 3, 4, 1, 8};
    assert_int_equal(case_design_from_levels(c, l19, &d, NULL), SO_OK);
    double v[2][41], f[2][41];
    int n0 = plots_force_curve(c, &d, 0.13, v[0], f[0], 41); /* the operating one's */
    c->constraints.band_temperature = 253.0;
    int n1 = plots_force_curve(c, &d, 0.13, v[1], f[1], 41);
    assert_int_equal(n0, 41);
    assert_int_equal(n1, 41);
    eval_qs_t *q = calloc(1, sizeof *q);
    assert_int_equal(evaluate_quasi_static(c, &d, q, NULL), SO_OK);
    /* 0.13 m/s, the band's first rebound row, is the sweep's last point */
    assert_close(v[1][40], c->band[DIR_REBOUND].row[0].velocity, 1e-12, 0);
    assert_close(fabs(f[1][40]), q->band_force[DIR_REBOUND][0], 1e-9, 0);
    assert_true(fabs(f[1][40] / f[0][40] - 1) > 0.01); /* the cold oil's force differs */
    free(q);
    free(c);
}

static void psd_stale_marked(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load(NULL, c, &e), SO_OK);
    psd_levels_t l = {.n = 3, .freq = {1, 2, 3}, .db = {-10, -5, -8}};
    plots_input_t in = {.c = c, .levels = &l, .target = &l, .psd_stale = true};
    plot_t *p = plot_create(80, 20, PLOT_ASCII);
    plots_psd(p, &in);
    plot_render(p);
    char *out = all_rows(p);
    assert_non_null(strstr(out, "computing..."));
    assert_non_null(strstr(out, "previous design"));
    assert_non_null(strstr(out, "L [dB re 1 (m/s^2)^2/Hz]"));
    free(out);
    plot_free(p);
    in.psd_stale = false;
    p = plot_create(80, 20, PLOT_BRAILLE);
    plots_psd(p, &in);
    plot_render(p);
    out = all_rows(p);
    assert_null(strstr(out, "computing"));
    assert_null(strstr(out, "previous"));
    assert_non_null(strstr(out, "L [dB re 1 (m/s²)²/Hz]"));
    free(out);
    plot_free(p);
    free(c);
}

/* A plot too small for its legend keeps its axes: the legend gives way. */
static void tiny_plot_keeps_axes(void **state)
{
    (void)state;
    plot_t *p = plot_create(PLOT_MIN_W, PLOT_MIN_H, PLOT_ASCII);
    plot_set_labels(p, "v [m/s]", "F [N]");
    plot_set_title(p, "a title far too long for this plot");
    plot_set_range(p, 0, 1, 0, 1);
    static const char *const names[] = {"design", "band min/max", "nominal", "reference"};
    for (int i = 0; i < 4; i++)
        plot_series(p, i, names[i], "*+xo"[i]);
    double x[2] = {0, 1}, y[2] = {0, 1};
    plot_line(p, 0, x, y, 2);
    plot_render(p);
    rows_have_width(p);
    char *out = all_rows(p);
    assert_non_null(strstr(plot_row(p, PLOT_MIN_H - 3), "+-")); /* the x axis */
    assert_non_null(strstr(plot_row(p, PLOT_MIN_H - 1), "v [m/s]"));
    for (int r = plot_legend_rows(p); r < PLOT_MIN_H; r++)
        if (strstr(plot_row(p, r), "design") || strstr(plot_row(p, r), "title"))
            fail_msg("legend text in data row %d:\n%s", r, out);
    free(out);
    plot_free(p);
}

/* Issue 23: a marked line carries its glyph in braille (every few cells
 * of a long line, at each point of a short one), its legend sample is the
 * dash and the glyph, its marks stay over a line drawn later, and each
 * marked cell is coloured as its series; ASCII is unchanged. */
static void marked_lines_carry_their_glyph(void **state)
{
    (void)state;
    double x[41], y[41], z[41], bx[3] = {0.2, 1.0, 1.8}, by[3] = {700, 800, 900};
    for (int i = 0; i <= 40; i++) {
        x[i] = 0.05 * i;
        y[i] = 500 * x[i];
        z[i] = 500 * x[i]; /* a second line on top of the first */
    }
    for (int marked = 0; marked < 2; marked++) {
        plot_t *p = plot_create(60, 16, PLOT_BRAILLE);
        assert_non_null(p);
        plot_set_range(p, 0, 2, 0, 1000);
        plot_series(p, 0, "reference", 'o');
        plot_series(p, 1, "band", '+');
        plot_series(p, 2, "design", '*');
        plot_series_marks(p, 0, marked);
        plot_series_marks(p, 1, marked);
        plot_line(p, 0, x, y, 41);
        plot_line(p, 1, bx, by, 3);
        plot_line(p, 2, x, z, 41); /* the design over the reference */
        plot_render(p);
        /* the glyphs in the data area, by the series whose cell they are */
        int os = 0, pluses = 0, cells0 = 0, top = plot_legend_rows(p);
        for (int r = top; r < plot_height(p); r++) {
            const char *q = plot_row(p, r);
            for (int c = 0; c < plot_width(p) && *q; c++) {
                int ser = plot_cell_series(p, r, c);
                os += ser == 0 && *q == 'o';
                pluses += ser == 1 && *q == '+';
                cells0 += ser == 0;
                q += (int)utf8_len(q);
            }
        }
        char *out = all_rows(p);
        if (marked) {
            assert_non_null(strstr(out, "\u2812o reference"));
            assert_non_null(strstr(out, "\u2812+ band"));
            assert_non_null(strstr(out, "\u2812\u2812 design")); /* not marked: its dash */
            assert_true(os >= 5);         /* the reference's glyphs, kept under the design's line */
            assert_int_equal(os, cells0); /* what shows of it is its glyph */
            assert_int_equal(pluses, 3);  /* a short line: one at each point */
            assert_true(plot_series_marked(p, 0));
        } else {
            assert_non_null(strstr(out, "\u2812\u2812 reference"));
            assert_int_equal(cells0, 0); /* all under the design's dots */
            assert_int_equal(pluses, 0);
            assert_false(plot_series_marked(p, 0));
        }
        free(out);
        plot_free(p);
    }
    plot_t *p = plot_create(60, 16, PLOT_ASCII); /* ASCII: no marks needed or drawn */
    plot_series(p, 0, "reference", 'o');
    plot_series_marks(p, 0, true);
    plot_line(p, 0, x, y, 41);
    plot_render(p);
    assert_false(plot_series_marked(p, 0));
    plot_free(p);
}

/* The recorded drawing calls read back (plot_op_at: what ui/picture draws)
 * are the calls made, in order, with their data; and the force plot's design
 * line is the design's force curve (plots_force_curve), so a picture shows
 * the numbers the text plot shows. */
static void recorded_calls_read_back(void **state)
{
    (void)state;
    plot_t *p = plot_create(40, 12, PLOT_BRAILLE);
    double x[3] = {0, 1, 2}, y[3] = {5, NAN, 7};
    plot_set_labels(p, "v [m/s]", "F [N]");
    plot_set_range(p, 0, 2, 0, 10);
    plot_series(p, 3, "reference", 'o');
    plot_series_marks(p, 3, true);
    plot_line(p, 3, x, y, 3);
    plot_mark(p, 4, 1, 6, '!');
    assert_int_equal(plot_op_count(p), 2);
    plot_op_t o = plot_op_at(p, 0);
    assert_int_equal(o.kind, PLOT_OP_LINE);
    assert_int_equal(o.series, 3);
    assert_int_equal(o.n, 3);
    assert_true(o.x[2] == 2 && o.y[0] == 5 && isnan(o.y[1]));
    o = plot_op_at(p, 1);
    assert_int_equal(o.kind, PLOT_OP_MARK);
    assert_int_equal(o.glyph, '!');
    assert_string_equal(plot_series_name(p, 3), "reference");
    assert_null(plot_series_name(p, 4)); /* not declared: not in the legend */
    assert_int_equal(plot_series_glyph(p, 3), 'o');
    assert_true(plot_series_marks_on(p, 3) && plot_series_has_line(p, 3));
    assert_false(plot_series_has_line(p, 4));
    assert_string_equal(plot_xlabel(p), "v [m/s]");
    double x0, x1, y0, y1;
    plot_get_range(p, &x0, &x1, &y0, &y1);
    assert_true(x0 == 0 && x1 == 2 && y0 == 0 && y1 == 10);
    plot_free(p);

    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load(NULL, c, &e), SO_OK);
    design_t d;
    assert_int_equal(case_design_from_levels(c, c->design[case_find_design(c, "19")].level, &d, &e),
                     SO_OK);
    plots_input_t in = {.c = c, .d = &d};
    p = plot_create(80, 24, PLOT_BRAILLE);
    plots_force(p, &in);
    enum { N = 161 }; /* plots.c's FORCE_N */
    double v[N], f[N];
    int n = plots_force_curve(c, &d, plots_force_vmax(c), v, f, N), found = 0;
    for (int i = 0; i < plot_op_count(p); i++) {
        o = plot_op_at(p, i);
        if (o.kind != PLOT_OP_LINE || o.series != 0)
            continue;
        found++;
        assert_int_equal(o.n, n);
        for (int j = 0; j < n; j++)
            assert_true(o.x[j] == v[j] && o.y[j] == f[j]);
    }
    assert_int_equal(found, 1);
    plot_free(p);
    free(c);
}

/* plot_text_middle: a text that fits is kept; a longer one keeps its start
 * and its end (the larger half) around "…" or "...", whole characters, at
 * most cols columns and n - 1 bytes. */
static void text_shortened_in_the_middle(void **state)
{
    (void)state;
    const char *a = "customer-proposal-2025-front-left-damper-revA";
    char b[PLOT_NAME_LEN];
    plot_text_middle(b, sizeof b, a, 80, false);
    assert_string_equal(b, a);
    plot_text_middle(b, sizeof b, a, 20, false);
    assert_string_equal(b, "customer-\xE2\x80\xA6"
                           "amper-revA");
    plot_text_middle(b, sizeof b, a, 20, true);
    assert_string_equal(b, "customer...mper-revA");
    assert_int_equal(strlen(b), 20);
    plot_text_middle(b, 16, a, 80, true); /* the bytes bound it */
    assert_string_equal(b, "custom...r-revA");
    /* UTF-8 characters are not cut: "ü" is two bytes, one column */
    plot_text_middle(b, 12, "\xC3\xBC\xC3\xBC\xC3\xBC\xC3\xBC\xC3\xBC\xC3\xBC\xC3\xBC\xC3\xBC", 80,
                     true);
    assert_string_equal(b, "\xC3\xBC\xC3\xBC...\xC3\xBC\xC3\xBC");
}

/* A design's name of the case's longest (CASE_NAME_LEN - 1 bytes) is a
 * legend name whole with the words around it, and two that differ at the
 * end keep their ends (cut at 47 bytes, "...-revA" and "...-revB" were the
 * same "design customer-proposal-2025-front-left-damper-"); a legend
 * narrower than a name shows it shortened in the middle. */
static void legend_names_keep_their_ends(void **state)
{
    (void)state;
    char longest[CASE_NAME_LEN], name[PLOT_NAME_LEN + 32];
    memset(longest, 'n', sizeof longest - 1);
    longest[sizeof longest - 1] = '\0';
    longest[sizeof longest - 2] = 'Z';
    plot_t *p = plot_create(40, 14, PLOT_ASCII);
    plot_series(p, 0, "design customer-proposal-2025-front-left-damper-revA", '*');
    plot_series(p, 1, "design customer-proposal-2025-front-left-damper-revB", 'x');
    snprintf(name, sizeof name, "reference %s (endurance: right edge)", longest);
    plot_series(p, 2, name, 'o');
    assert_string_equal(plot_series_name(p, 0),
                        "design customer-proposal-2025-front-left-damper-revA");
    assert_string_equal(plot_series_name(p, 1),
                        "design customer-proposal-2025-front-left-damper-revB");
    assert_string_equal(plot_series_name(p, 2), name);
    plot_set_range(p, 0, 1, 0, 1);
    plot_render(p);
    char *out = all_rows(p);
    if (!strstr(out, "-revA") || !strstr(out, "-revB") || !strstr(out, "right edge)"))
        fail_msg("the legend lost a name's end:\n%s", out);
    free(out);
    plot_free(p);
}

/* The stress plot's reference on series 3, the reference's on every plot
 * (a picture's vermillion dash-dot with circles), its lines drawn there;
 * the endurance line on a series of its own (it took 3 and the reference
 * was drawn grey dotted, the P5-P95 envelope's style). */
static void stress_reference_on_its_series(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load(NULL, c, &e), SO_OK);
    design_t d, ref;
    assert_int_equal(case_design_from_levels(c, c->design[case_find_design(c, "14")].level, &d, &e),
                     SO_OK);
    assert_int_equal(
        case_design_from_levels(c, c->design[case_find_design(c, "19")].level, &ref, &e), SO_OK);
    plots_input_t in = {.c = c, .d = &d, .ref = &ref, .ref_name = "19"};
    plot_t *p = plot_create(80, 24, PLOT_BRAILLE);
    plots_stress(p, &in);
    assert_string_equal(plot_series_name(p, 3), "reference 19");
    assert_int_equal(plot_series_glyph(p, 3), 'o');
    int endurance = -1, ref_lines = 0;
    for (int id = 0; id < PLOT_MAX_SERIES; id++)
        if (plot_series_name(p, id) && !strcmp(plot_series_name(p, id), "endurance"))
            endurance = id;
    assert_true(endurance >= 0 && endurance != 3 && endurance != 5);
    for (int i = 0; i < plot_op_count(p); i++) {
        plot_op_t o = plot_op_at(p, i);
        ref_lines += o.kind == PLOT_OP_LINE && o.series == 3;
        if (o.kind == PLOT_OP_LINE && o.series == endurance)
            assert_true(o.n == 2 && o.y[0] == c->sn.endurance_stress / MPA);
    }
    assert_int_equal(ref_lines, 2); /* its rebound and compression valves */
    plot_free(p);
    free(c);
}

/* A whole tick of up to six digits is printed whole (%.4g wrote 10 kN as
 * "1e+04" and 12.5 kN as "1.25e+04"); others as %.4g; no "-0". */
static void tick_labels_whole_numbers(void **state)
{
    (void)state;
    static const struct {
        double v;
        const char *s;
    } k[] = {{10000, "10000"},         {-20000, "-20000"}, {12500, "12500"},
             {999999, "999999"},       {1e6, "1e+06"},     {0.5, "0.5"},
             {1.25e-5, "1.25e-05"},    {-0.0, "0"},        {3, "3"},
             {15000 + 1e-12, "15000"}, {2.5, "2.5"}};
    char b[32];
    for (size_t i = 0; i < sizeof k / sizeof *k; i++) {
        plot_tick_label(b, sizeof b, k[i].v);
        if (strcmp(b, k[i].s))
            fail_msg("%.17g: '%s', want '%s'", k[i].v, b, k[i].s);
    }
    /* a force plot's axis to 20 kN reads in whole newtons */
    plot_t *p = plot_create(60, 16, PLOT_ASCII);
    plot_set_range(p, 0, 1, -20000, 20000);
    plot_render(p);
    char *out = all_rows(p);
    if (!strstr(out, "10000") || strstr(out, "e+04"))
        fail_msg("the y ticks:\n%s", out);
    free(out);
    plot_free(p);
}

/* The s-N plot's mark of the design (series 2) and the plot's x range for
 * a design whose life is life. */
static void sn_mark(const case_t *c, double life, double *mx, double *x0, double *x1)
{
    eval_qs_t qs = {.life = life, .critical_stress = 1.2 * c->sn.endurance_stress};
    plots_input_t in = {.c = c, .qs = &qs};
    plot_t *p = plot_create(80, 24, PLOT_BRAILLE);
    plots_sn(p, &in);
    double y0, y1;
    plot_get_range(p, x0, x1, &y0, &y1);
    *mx = NAN;
    for (int i = 0; i < plot_op_count(p); i++) {
        plot_op_t o = plot_op_at(p, i);
        if (o.kind == PLOT_OP_MARK && o.series == 2)
            *mx = o.x[0];
    }
    plot_free(p);
}

/* Every finite life is drawn where it is on the s-N plot, inside the range
 * (401 cycles was left of the fixed 10^3..10^9: named, not drawn), and
 * apart from the right edge an infinite life is drawn at (10^8.97 was
 * drawn at 10^8.95 as if infinite); the range stays 10^3..10^9 when the
 * lives are in it. */
static void sn_range_holds_every_life(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load(NULL, c, &e), SO_OK);
    c->sn.n_points = 0;
    c->sn.endurance_cycles = 2e6;
    double mx, x0, x1, inf_x, ix0, ix1;
    sn_mark(c, INFINITY, &inf_x, &ix0, &ix1);
    assert_true(ix0 == 3 && ix1 == 9 && inf_x > 8.9 && inf_x < 9);
    sn_mark(c, 401, &mx, &x0, &x1);
    assert_close(mx, log10(401), 1e-12, 0);
    if (!(x0 < mx - 0.2 && x1 == 9))
        fail_msg("401 cycles at %g on %g..%g", mx, x0, x1);
    sn_mark(c, pow(10, 8.97), &mx, &x0, &x1);
    assert_close(mx, 8.97, 1e-12, 0);
    c->sn.endurance_cycles = pow(10, 8.97); /* N_D itself near the edge */
    double nx, nx0, nx1, ninf, n0, n1;
    sn_mark(c, 1e8, &nx, &nx0, &nx1);
    sn_mark(c, INFINITY, &ninf, &n0, &n1);
    if (!(x1 > 8.97 + 0.2 && nx1 > 8.97 + 0.2 && ninf > 8.97 + 0.2 && x0 == 3))
        fail_msg("10^8.97 cycles on %g..%g; N_D 10^8.97: range %g..%g, an infinite life at %g", x0,
                 x1, nx0, nx1, ninf);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(golden_ascii),
        cmocka_unit_test(sn_range_holds_every_life),
        cmocka_unit_test(tick_labels_whole_numbers),
        cmocka_unit_test(stress_reference_on_its_series),
        cmocka_unit_test(text_shortened_in_the_middle),
        cmocka_unit_test(legend_names_keep_their_ends),
        cmocka_unit_test(golden_braille),
        cmocka_unit_test(ticks_125),
        cmocka_unit_test(narrow_x_axis_two_labels),
        cmocka_unit_test(legend_wraps_complete_coloured),
        cmocka_unit_test(tick_density_follows_size),
        cmocka_unit_test(grid_toggles),
        cmocka_unit_test(note_and_utf8_labels),
        cmocka_unit_test(force_plot_band_inside),
        cmocka_unit_test(force_curve_at_the_bands_temperature),
        cmocka_unit_test(psd_stale_marked),
        cmocka_unit_test(tiny_plot_keeps_axes),
        cmocka_unit_test(marked_lines_carry_their_glyph),
        cmocka_unit_test(recorded_calls_read_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
