/* shockopt plot: every kind prints a plot of the requested size with its
 * legend and axis labels; bad options exit 2 with a message. */
#include "test_util.h"

#include "cli_harness.h"

#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static int setup(void **state)
{
    (void)state;
    if (harness_open("cli_plot"))
        return -1;
    /* a small quasi-static front for `plot front` */
    run_t r = run("optimize --no-psd --pop 12 --gens 4 --out front 2>/dev/null");
    int ok = r.status == 0;
    done(&r);
    return ok ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

/* Lines of out, each of exactly w characters (UTF-8 counted as one). */
static void assert_grid(const char *out, int w, int h)
{
    int lines = 0;
    for (const char *s = out; *s; lines++) {
        const char *nl = strchr(s, '\n');
        assert_non_null(nl);
        int cols = 0;
        for (const char *q = s; q < nl; q++)
            cols += ((unsigned char)*q & 0xC0) != 0x80;
        if (cols != w)
            fail_msg("line %d has %d columns, not %d:\n%s", lines + 1, cols, w, out);
        s = nl + 1;
    }
    if (lines != h)
        fail_msg("%d lines, not %d:\n%s", lines, h, out);
}

static void expect(const char *out, const char *const *want)
{
    for (; *want; want++)
        if (!strstr(out, *want))
            fail_msg("missing '%s' in:\n%s", *want, out);
}

static void each_kind_sized_with_legend(void **state)
{
    (void)state;
    static const char *const curves[] = {"F [N]",   "v [m/s]",      "design",    "band min/max",
                                         "nominal", "reference 19", "design 19", NULL};
    static const char *const psd[] = {
        "L [dB re 1 (m/s^2)^2/Hz]", "f [Hz]", "design", "target", "eps_PSD 0.1", NULL};
    static const char *const stress[] = {"sigma [MPa]", "|v| [m/s]", "rebound", "compression",
                                         "allowable",   "endurance", NULL};
    static const char *const sn[] = {"sigma [MPa]", "log10 N [cycles]", "s-N",
                                     "endurance",   "design",           NULL};
    static const char *const front[] = {"eps_S", "eps_DF", "front", "Pareto front", NULL};
    static const struct {
        const char *args;
        const char *const *want;
        int w, h;
    } k[] = {
        {"curves", curves, 72, 20},
        {"psd", psd, 64, 18},
        {"stress", stress, 100, 30},
        {"sn --design 14", sn, 60, 16},
        {"front --front front/pareto.csv", front, 50, 14},
    };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        run_t r = run("plot %s --ascii --width %d --height %d", k[i].args, k[i].w, k[i].h);
        if (r.status != 0)
            fail_msg("plot %s: exit %d: %s", k[i].args, r.status, r.err);
        assert_grid(r.out, k[i].w, k[i].h);
        expect(r.out, k[i].want);
        for (const char *s = r.out; *s; s++)
            assert_true((unsigned char)*s < 128); /* --ascii: 7-bit only */
        done(&r);
    }
    /* an out-of-band design's points are marked and explained */
    run_t r = run("plot curves --design 14 --ascii");
    assert_int_equal(r.status, 0);
    assert_grid(r.out, 80, 24);
    expect(r.out, (const char *const[]){"out of band", "!", "design 14", NULL});
    done(&r);
}

static void braille_grid_envelope(void **state)
{
    (void)state;
    /* braille dots in a UTF-8 locale unless --ascii; the grid and the
     * scatter envelope on request */
    run_t r = run("plot curves --help >/dev/null && "
                  "LC_ALL=C.UTF-8 %s plot curves --width 70 --height 20 --envelope --grid",
                  bin);
    assert_int_equal(r.status, 0);
    assert_grid(r.out, 70, 20);
    assert_non_null(strstr(r.out, "\xe2\xa0")); /* U+28xx braille */
    assert_non_null(strstr(r.out, "\xc2\xb7")); /* the grid's middle dots */
    expect(r.out, (const char *const[]){"P5-P95 (scatter)", NULL});
    done(&r);
    r = run("plot curves --width 70 --height 20 --ascii");
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.out, "P5-P95"));
    assert_null(strchr(r.out, '.') ? strstr(r.out, " . ") : NULL); /* no grid */
    done(&r);
}

/* The rows of out from row `from` on: how many cells hold glyph g. */
static int glyphs_from(const char *out, int from, char g)
{
    int n = 0, row = 0;
    for (const char *s = out; *s; s++) {
        if (*s == '\n')
            row++;
        else if (row >= from && *s == g)
            n++;
    }
    return n;
}

/* The row of out holding text, or -1. */
static int row_of(const char *out, const char *text)
{
    const char *at = strstr(out, text);
    int row = 0;
    for (const char *s = out; at && s < at; s++)
        row += *s == '\n';
    return at ? row : -1;
}

/* plot psd --design A: the case's reference_design's spectrum (19) is drawn
 * with its own glyph and named in the legend, beside A's and the target; a
 * design that is the reference draws it once (no second simulation). */
static void psd_reference_spectrum(void **state)
{
    (void)state;
    run_t r = run("plot psd --design 14 --ascii --width 80 --height 24");
    if (r.status != 0)
        fail_msg("plot psd --design 14: exit %d: %s", r.status, r.err);
    assert_grid(r.out, 80, 24);
    expect(r.out, (const char *const[]){"* design 14", "+ target", "o reference 19", NULL});
    int top = row_of(r.out, "o reference 19");
    if (glyphs_from(r.out, top + 1, 'o') < 20)
        fail_msg("the reference's spectrum is not drawn (%d o's):\n%s",
                 glyphs_from(r.out, top + 1, 'o'), r.out);
    done(&r);
    r = run("plot psd --design 14 --design 3 --ascii --width 80 --height 24");
    assert_int_equal(r.status, 0);
    expect(r.out, (const char *const[]){"o reference 19", "^ design 3", NULL});
    assert_true(glyphs_from(r.out, row_of(r.out, "^ design 3") + 1, '^') >= 20);
    done(&r);
}

static void bad_options_exit_2(void **state)
{
    (void)state;
    static const struct {
        const char *args, *msg;
    } k[] = {
        {"", "which plot?"},
        {"bogus", "unknown plot 'bogus'"},
        {"curves --width 5", "--width '5' must be an integer in 20..1000"},
        {"curves --height 2x", "--height '2x' must be an integer in 6..500"},
        {"front", "front needs --front FILE"},
        {"front --front nonexistent.csv", "nonexistent.csv"},
        {"psd --envelope", "--envelope is for the curves plot only"},
        {"curves --front front/pareto.csv", "--front is for the front plot only"},
        {"curves --design 99,1,1,1,1,1", "design"},
        {"curves extra", "unexpected argument 'extra'"},
        {"curves --nonsense", "Try 'shockopt plot --help'"},
    };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        run_t r = run("plot %s", k[i].args);
        if (r.status != 2 || !strstr(r.err, k[i].msg) || !strstr(r.err, "shockopt plot"))
            fail_msg("plot %s: exit %d, stderr '%s' (want 2 and '%s')", k[i].args, r.status, r.err,
                     k[i].msg);
        assert_string_equal(r.out, "");
        done(&r);
    }
    run_t r = run("plot --help");
    assert_int_equal(r.status, 0);
    expect(r.out, (const char *const[]){"curves", "psd", "front", "stress", "sn", "--front FILE",
                                        "--width", "--ascii", NULL});
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_kind_sized_with_legend),
        cmocka_unit_test(braille_grid_envelope),
        cmocka_unit_test(psd_reference_spectrum),
        cmocka_unit_test(bad_options_exit_2),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
