/* ui/picture without the program: which bytes are UTF-8 (what cairo takes:
 * anything else stops its drawing), a text with a stray byte drawn with
 * U+FFFD in its place and the texts after it drawn too, and a picture whose
 * drawing failed not written. */
#include "test_util.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "picture.h"
#include "utf8.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/shockopt_picture_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    picture_release_fonts();
    return system(cmd) == 0 ? 0 : -1;
}

static void utf8_valid_by_rfc3629(void **state)
{
    (void)state;
    static const struct {
        const char *s;
        size_t n;
    } k[] = {
        {"a", 1},
        {"\xC3\xBC", 2},         /* ü */
        {"\xE2\x88\x92", 3},     /* − */
        {"\xF0\x9F\x98\x80", 4}, /* U+1F600 */
        {"\xF4\x8F\xBF\xBF", 4}, /* U+10FFFF, the last */
        {"\xFCr", 0},            /* Latin-1 ü */
        {"\x80", 0},             /* a continuation alone */
        {"\xC0\xAF", 0},         /* overlong '/' */
        {"\xC1\xBF", 0},         /* overlong */
        {"\xE0\x80\xAF", 0},     /* overlong '/' in three */
        {"\xED\xA0\x80", 0},     /* U+D800, a surrogate */
        {"\xF0\x80\x80\xAF", 0}, /* overlong in four */
        {"\xF4\x90\x80\x80", 0}, /* U+110000 */
        {"\xF5\x80\x80\x80", 0}, /* no such lead byte */
        {"\xC3", 0},             /* cut short by the NUL */
        {"\xE2\x88", 0},         /* cut short */
        {"\xE2\x88!", 0},        /* cut short by an ASCII byte */
    };
    for (size_t i = 0; i < sizeof k / sizeof *k; i++)
        if (utf8_valid(k[i].s) != k[i].n)
            fail_msg("case %zu: %zu bytes, want %zu", i, utf8_valid(k[i].s), k[i].n);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    s[fread(s, 1, (size_t)n, f)] = '\0';
    fclose(f);
    return s;
}

/* The <use> elements (cairo's glyphs placed) of an SVG's body. */
static int glyphs_drawn(const char *svg)
{
    int n = 0;
    for (const char *p = strstr(svg, "</defs>"); p && (p = strstr(p, "<use")); p++)
        n++;
    return n;
}

/* Draws "j<byte>rgen" and "after" into path: glyphs drawn, or -1. */
static int draw_two(const char *path, const char *first, err_t *e)
{
    picture_t *pic = NULL;
    if (picture_create(PICTURE_SVG, 200, 100, 1, &pic, e))
        return -1;
    picture_text(pic, 10, 20, 10, false, first);
    picture_text(pic, 10, 50, 10, true, "after");
    int rc = picture_write(pic, path, e);
    picture_free(pic);
    char *b = rc ? NULL : slurp(path);
    int n = b ? glyphs_drawn(b) : -1;
    free(b);
    return n;
}

/* A stray byte is U+FFFD in the picture and in its <desc>; the text after
 * it is drawn (cairo stopped at it: "after" was missing from the body). */
static void stray_byte_is_replaced(void **state)
{
    (void)state;
    char good[128], bad[128];
    snprintf(good, sizeof good, "%s/good.svg", dir);
    snprintf(bad, sizeof bad, "%s/bad.svg", dir);
    err_t e = {0};
    int ng = draw_two(good, "j\xC3\xBCrgen", &e), nb = draw_two(bad, "j\xFCrgen", &e);
    if (ng < 11 || nb != ng)
        fail_msg("glyphs drawn: %d with a valid ü, %d with a stray byte (%s)", ng, nb, e.msg);
    char *b = slurp(bad);
    assert_non_null(b);
    assert_non_null(strstr(b, "<desc>j\xEF\xBF\xBDrgen\nafter\n</desc>"));
    assert_null(strchr(b, '\xFC'));
    free(b);
}

/* A drawing that failed (cairo's context in an error state: here a font
 * of size NaN, a matrix without an inverse) is an error, and no file. */
static void failed_drawing_is_not_written(void **state)
{
    (void)state;
    for (int fmt = PICTURE_PNG; fmt <= PICTURE_PDF; fmt++) {
        char path[128];
        snprintf(path, sizeof path, "%s/failed.%s", dir, picture_format_names[fmt]);
        picture_t *pic = NULL;
        err_t e = {0};
        assert_int_equal(picture_create((picture_format_t)fmt, 200, 100, 1, &pic, &e), SO_OK);
        picture_text(pic, 10, 20, NAN, false, "nothing");
        picture_text(pic, 10, 50, 10, false, "more");
        int rc = picture_write(pic, path, &e);
        picture_free(pic);
        if (rc == SO_OK || !strstr(e.msg, "drawing the picture failed"))
            fail_msg("%s: rc %d, '%s'", path, rc, e.msg);
        assert_int_equal(access(path, F_OK), -1);
    }
}

/* A word wider than the line breaks after its '/'s (a long path in the
 * report's digest ran off the page: it stood alone on its line); the
 * lines joined again (no blank after a '/') are the text. */
static void long_path_breaks_at_slashes(void **state)
{
    (void)state;
    const char *text = "case: /home/jurgen/customer-projects/front-axle/iteration-0042/case.cfg, "
                       "digest 7fcad2c5";
    char path[128];
    snprintf(path, sizeof path, "%s/wrap.svg", dir);
    picture_t *pic = NULL;
    err_t e = {0};
    assert_int_equal(picture_create(PICTURE_SVG, 400, 200, 1, &pic, &e), SO_OK);
    double dy = picture_text_wrap(pic, 10, 20, 120, 8, false, text);
    assert_int_equal(picture_write(pic, path, &e), SO_OK);
    picture_free(pic);
    char *b = slurp(path), *desc = b ? strstr(b, "<desc>") : NULL;
    assert_non_null(desc);
    assert_non_null(strstr(b, "<title>case: /home/jurgen/")); /* the whole text */
    char joined[256] = "";
    int lines = 0, slashed = 0;
    const char *stop = strstr(desc, "</desc>");
    for (char *l = desc + 6, *nl; (nl = strchr(l, '\n')) && nl < stop; l = nl + 1, lines++) {
        size_t at = strlen(joined);
        bool glue = at && joined[at - 1] == '/';
        snprintf(joined + at, sizeof joined - at, "%s%.*s", at && !glue ? " " : "", (int)(nl - l),
                 l);
        slashed += nl > l && nl[-1] == '/';
    }
    if (strcmp(joined, text) || slashed < 2 || dy < 1.25 * 8 * (lines - 1) - 1e-9)
        fail_msg("%d lines (%d after a '/', dy %g):\n%.*s", lines, slashed, dy, (int)(stop - desc),
                 desc);
    free(b);
}

/* picture_plots_write (`plot -o`, the TUI's I): the plots side by side in
 * one picture of n w x h (the PNG's IHDR), the SVG's <title> the first
 * plot's and its <desc> every plot's texts, the bytes the file's; a name
 * that is no picture's is refused naming the formats, and no file. */
static void plots_side_by_side(void **state)
{
    (void)state;
    plot_t *p[2] = {plot_create(40, 12, PLOT_BRAILLE), plot_create(40, 12, PLOT_BRAILLE)};
    assert_true(p[0] && p[1]);
    const double x[] = {0, 1, 2}, y[] = {1, 3, 2};
    for (int i = 0; i < 2; i++) {
        plot_set_title(p[i], i ? "right plot" : "left plot");
        plot_set_labels(p[i], i ? "v [m/s]" : "eps_DF", "F [N]");
        plot_set_range(p[i], 0, 2, 0, 4);
        plot_series(p[i], 0, "design", '*');
        plot_line(p[i], 0, x, y, 3);
    }
    const plot_t *const *pp = (const plot_t *const *)p;
    char path[128];
    err_t e = {0};
    long long bytes = 0;
    snprintf(path, sizeof path, "%s/two.png", dir);
    assert_int_equal(picture_plots_write(pp, 2, PICTURE_PNG, 300, 200, NULL, path, &bytes, &e),
                     SO_OK);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    unsigned char h[24];
    assert_int_equal(fread(h, 1, sizeof h, f), sizeof h);
    fseek(f, 0, SEEK_END);
    assert_int_equal(ftell(f), bytes);
    fclose(f);
    assert_memory_equal(h, "\x89PNG\r\n\x1a\n", 8);
    assert_int_equal((h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19], 600);
    assert_int_equal((h[20] << 24) | (h[21] << 16) | (h[22] << 8) | h[23], 200);
    snprintf(path, sizeof path, "%s/two.svg", dir);
    assert_int_equal(picture_plots_write(pp, 2, PICTURE_SVG, 300, 200, NULL, path, NULL, &e),
                     SO_OK);
    char *b = slurp(path);
    assert_non_null(b);
    assert_non_null(strstr(b, "<title>left plot</title>"));
    assert_non_null(strstr(b, "\nright plot\n"));
    assert_non_null(strstr(b, "\nv [m/s]\n"));
    free(b);
    /* a caption goes on every title (the TUI's design) */
    assert_int_equal(picture_plots_write(pp, 2, PICTURE_SVG, 300, 200, "design 19 [3 7 3 4 1 8]",
                                         path, NULL, &e),
                     SO_OK);
    b = slurp(path);
    assert_non_null(b);
    assert_non_null(strstr(b, "<title>left plot, design 19 [3 7 3 4 1 8]</title>"));
    assert_non_null(strstr(b, "\nright plot, design 19 [3 7 3 4 1 8]\n"));
    free(b);
    snprintf(path, sizeof path, "%s/two.jpg", dir);
    assert_int_equal(picture_format_require(path, &e), -1);
    assert_non_null(strstr(e.msg, "two.jpg: .jpg pictures are not written"));
    assert_non_null(strstr(e.msg, ".png, .svg or .pdf"));
    assert_int_equal(picture_format_require("figs.d/plot", &e), -1);
    assert_non_null(strstr(e.msg, "figs.d/plot: no extension"));
    assert_int_equal(picture_format_require("Plot.PDF", &e), PICTURE_PDF);
    assert_int_equal(access(path, F_OK), -1);
    plot_free(p[0]);
    plot_free(p[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(utf8_valid_by_rfc3629),
        cmocka_unit_test(stray_byte_is_replaced),
        cmocka_unit_test(failed_drawing_is_not_written),
        cmocka_unit_test(long_path_breaks_at_slashes),
        cmocka_unit_test(plots_side_by_side),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
