/* ui/plot: golden-text tests in UTF-8 (braille) and ASCII modes, ticks. */
#include "test_util.h"

#include <string.h>

#include "plot.h"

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
    assert_int_equal(plot_cell_series(p, 1, 8), -1);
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
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(golden_ascii),
        cmocka_unit_test(golden_braille),
        cmocka_unit_test(ticks_125),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
