/* shockopt plot --format png|svg|pdf and shockopt report: each format is
 * rendered and read back (PNG signature and IHDR size, %PDF and its text
 * through pdftotext, the SVG's text, the HTML page's text and its inline
 * SVGs' ids), the legend names every design; bad
 * formats and outputs exit 2; the files are replaced atomically. */
#include "test_util.h"

#include "cli_harness.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static bool have_pdftotext;

static int setup(void **state)
{
    (void)state;
    if (harness_open("cli_picture"))
        return -1;
    have_pdftotext = system("command -v pdftotext >/dev/null 2>&1") == 0;
    if (!have_pdftotext)
        fprintf(stderr, "# pdftotext (poppler-utils, share/bootstrap.sh) is not installed: the "
                        "PDFs' text is not checked, only their signature and size\n");
    /* a small quasi-static front for the front plot and the report */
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

/* The bytes of DIR/name and their count (NULL, 0 when it cannot be read). */
static unsigned char *read_bin(const char *name, size_t *n)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    *n = 0;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)len + 1);
    *n = fread(b, 1, (size_t)len, f);
    b[*n] = 0;
    fclose(f);
    return b;
}

static void expect(const char *what, const char *text, const char *const *want)
{
    for (; *want; want++)
        if (!strstr(text, *want))
            fail_msg("%s: missing '%s' in:\n%.3000s", what, *want, text);
}

/* A PNG of w x h pixels (its IHDR) and more than min bytes. */
static void check_png(const char *name, unsigned w, unsigned h, size_t min)
{
    size_t n;
    unsigned char *b = read_bin(name, &n);
    if (!b || n < 33 || memcmp(b, "\x89PNG\r\n\x1a\n", 8) || memcmp(b + 12, "IHDR", 4))
        fail_msg("%s: not a PNG (%zu bytes)", name, n);
    unsigned pw = (unsigned)b[16] << 24 | (unsigned)b[17] << 16 | (unsigned)b[18] << 8 | b[19];
    unsigned ph = (unsigned)b[20] << 24 | (unsigned)b[21] << 16 | (unsigned)b[22] << 8 | b[23];
    if (pw != w || ph != h || n <= min)
        fail_msg("%s: %ux%u, %zu bytes (want %ux%u, > %zu bytes)", name, pw, ph, n, w, h, min);
    free(b);
}

/* A PDF of more than min bytes whose text (pdftotext) holds want. */
static void check_pdf(const char *name, size_t min, const char *const *want)
{
    size_t n;
    unsigned char *b = read_bin(name, &n);
    if (!b || n <= min || memcmp(b, "%PDF-", 5))
        fail_msg("%s: not a PDF of > %zu bytes (%zu bytes)", name, min, n);
    free(b);
    if (!have_pdftotext)
        return;
    char cmd[900];
    snprintf(cmd, sizeof cmd, "cd %s && pdftotext -layout %s %s.txt", dir, name, name);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s.txt", name);
    char *text = (char *)read_bin(cmd, &n);
    assert_non_null(text);
    expect(name, text, want);
    free(text);
}

static void check_svg(const char *name, size_t min, const char *const *want)
{
    size_t n;
    char *b = (char *)read_bin(name, &n);
    if (!b || n <= min || !strstr(b, "<svg") || strncmp(b, "<?xml", 5))
        fail_msg("%s: not an SVG of > %zu bytes (%zu bytes)", name, min, n);
    expect(name, b, want);
    free(b);
}

static void ok(const char *args)
{
    run_t r = run("%s", args);
    if (r.status != 0)
        fail_msg("%s: exit %d: %s", args, r.status, r.err);
    assert_string_equal(r.out, ""); /* a picture goes to its file only */
    done(&r);
}

/* Every plot as a PNG: its size from --size (default 800x500). */
static void png_of_every_plot(void **state)
{
    (void)state;
    ok("plot curves --design 19 --design 14 --design 3,7,2,9,1,10 -o curves.png");
    check_png("curves.png", 800, 500, 8000);
    ok("plot stress --design 19 --design 14 --format png -o stress.png --size 640x400");
    check_png("stress.png", 640, 400, 8000);
    ok("plot sn --design 19 --design 14 -o sn.PNG --size 500x300");
    check_png("sn.PNG", 500, 300, 5000);
    ok("plot front --front front/pareto.csv -o front.png");
    check_png("front.png", 800, 500, 5000);
    ok("plot curves --difference --design 19 --design 14 -o diff.png");
    check_png("diff.png", 800, 500, 8000);
}

/* PDF and SVG: the axis labels with their units, each design named in the
 * legend, the title. */
static void pdf_and_svg_name_the_series(void **state)
{
    (void)state;
    ok("plot curves --design 19 --design 14 --format pdf -o curves.pdf");
    check_pdf("curves.pdf", 4000,
              (const char *const[]){"v [m/s]", "F [N]", "design 19", "design 14", "band min/max",
                                    "nominal", "reference 19", "damping force vs rod velocity",
                                    NULL});
    ok("plot stress --design 19 --design 14 -o stress.svg");
    check_svg("stress.svg", 4000,
              (const char *const[]){"design 19 rebound", "design 19 compression", "design 14",
                                    "allowable", "endurance", "|v| [m/s]", "σ [MPa]",
                                    "critical disc stress vs rod speed", "<title>", NULL});
    ok("plot curves --difference --design 19 --design 14 -o diff.svg");
    check_svg(
        "diff.svg", 4000,
        (const char *const[]){"F − F_ref [N]", "design 19", "design 14", "reference 19 (0)", NULL});
    /* the PSD plot runs the rig: a 2 s record */
    ok("plot psd --design 19 --design 14 --set excitation.record_s=2 -o psd.pdf");
    check_pdf("psd.pdf", 4000,
              (const char *const[]){"f [Hz]", "L [dB re 1 (m/s²)²/Hz]", "design 19", "design 14",
                                    "target", "eps_PSD", NULL});
}

/* report: one page, both designs, the objectives, the section titles and the
 * case's digest; a single page as PNG (A4 at 150 dpi) and SVG. */
static void report_of_two_designs(void **state)
{
    (void)state;
    ok("report --design 19 --design 14 --no-psd --front front/pareto.csv -o report.pdf");
    check_pdf("report.pdf", 20000,
              (const char *const[]){
                  "shockopt report: design 19 and 14", "damping force vs rod velocity",
                  "rod acceleration A_f vs target", "critical disc stress vs rod speed",
                  "s-N curve", "Pareto front of front/pareto.csv", "objectives and constraints",
                  "design 19", "design 14", "eps_df", "eps_s", "critical stress", "feasible",
                  "stress <= 1600 MPa", "digest", "not computed (--no-psd)", NULL});
    if (have_pdftotext) { /* one page (pdfinfo is poppler-utils' too) */
        run_t r = run("report --help >/dev/null && pdfinfo report.pdf | grep '^Pages:'");
        assert_int_equal(r.status, 0);
        expect("pdfinfo", r.out, (const char *const[]){"Pages:", " 1\n", NULL});
        done(&r);
    }
    ok("report --design 19 --design 14 --no-psd -o report.png");
    check_png("report.png", 1240, 1754, 50000);
    ok("report --design 19 --design 3,7,2,9,1,10 --set excitation.record_s=2 -o report.svg");
    check_svg("report.svg", 20000,
              (const char *const[]){"design 19", "design [3 7 2 9 1 10]", "eps_psd", "target",
                                    "the designs in objective space (no --front given)", NULL});
}

/* A report of one design names it in every legend, as one of two is
 * ("design" alone beside "reference 19" before). */
static void report_of_one_design_names_it(void **state)
{
    (void)state;
    ok("report --design 14 --no-psd -o one.svg");
    check_svg("one.svg", 20000,
              (const char *const[]){"\ndesign 14\n", "\ndesign 14 rebound\n",
                                    "\ndesign 14 compression\n", "\nreference 19\n", NULL});
    size_t n;
    char *b = (char *)read_bin("one.svg", &n);
    assert_null(strstr(b, "\ndesign\n"));
    assert_null(strstr(b, "\ndesign rebound\n"));
    free(b);
}

/* Every id="..." of text[0..n) into ids (at most max, each at most 63
 * characters); returns their count. */
static int ids_of(const char *text, const char *end, char (*ids)[64], int max)
{
    int k = 0;
    for (const char *p = text; (p = strstr(p, " id=\"")) && p < end && k < max; p += 5) {
        size_t len = strcspn(p + 5, "\"");
        snprintf(ids[k++], 64, "%.*s", (int)(len < 63 ? len : 63), p + 5);
    }
    return k;
}

static bool has_id(char (*ids)[64], int n, const char *id, size_t len)
{
    for (int i = 0; i < n; i++)
        if (strlen(ids[i]) == len && !strncmp(ids[i], id, len))
            return true;
    return false;
}

/* An HTML page whose SVGs (want_svg of them) carry their own ids: every id
 * of the page unique, every reference (href="#X", url(#X)) of an SVG to an
 * id of that SVG (a browser would draw another plot's glyph otherwise). */
static void check_html_svgs(const char *b, int want_svg)
{
    enum { MAX_IDS = 4000 };
    char(*ids)[64] = calloc(MAX_IDS, 64);
    int n = ids_of(b, b + strlen(b), ids, MAX_IDS);
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (!strcmp(ids[i], ids[j]))
                fail_msg("id \"%s\" twice in the page", ids[i]);
    int svgs = 0, refs = 0;
    for (const char *s = b; (s = strstr(s, "<svg")); s++, svgs++) {
        const char *end = strstr(s, "</svg>");
        assert_non_null(end);
        char(*own)[64] = calloc(MAX_IDS, 64);
        int m = ids_of(s, end, own, MAX_IDS);
        static const char *const marks[] = {"href=\"#", "url(#"};
        for (int k = 0; k < 2; k++)
            for (const char *r = s; (r = strstr(r, marks[k])) && r < end; r++, refs++) {
                const char *id = r + strlen(marks[k]);
                size_t len = strcspn(id, "\")");
                if (!has_id(own, m, id, len))
                    fail_msg("SVG %d refers to #%.*s, not one of its ids", svgs, (int)len, id);
            }
        free(own);
    }
    assert_int_equal(svgs, want_svg);
    assert_true(refs > 10 * svgs); /* cairo's glyphs are referenced: the check saw them */
    free(ids);
}

/* report -o FILE.html: one web page, its title and the case's digest as
 * text, the objectives as an HTML table, the five plots as inline SVG
 * (their legends in their text), no XML declaration inside, and each SVG's
 * ids its own. */
static void report_as_html(void **state)
{
    (void)state;
    ok("report --design 19 --design 14 --no-psd --front front/pareto.csv -o report.html");
    size_t n;
    char *b = (char *)read_bin("report.html", &n);
    assert_non_null(b);
    assert_int_equal(strncmp(b, "<!DOCTYPE html>", 15), 0);
    expect("report.html", b,
           (const char *const[]){"<title>shockopt report: design 19 and 14</title>",
                                 "<h1>shockopt report: design 19 and 14</h1>", "digest",
                                 "design: 19 [3 7 3 4 1 8]; 14 [2 7 4 8 1 8]",
                                 "<th>quantity</th><th>unit</th><th>19</th><th>14</th>",
                                 "<td>eps_df</td>", "<td>stress &lt;= 1600 MPa</td>",
                                 "damping force vs rod velocity", "design 14", "reference 19",
                                 "Pareto front of front/pareto.csv", "not computed (--no-psd)",
                                 "</body>\n</html>\n", NULL});
    assert_null(strstr(b, "<?xml"));
    /* the PSD figure's caption says what its plot shows (it said "the rig's
     * force" under the rod acceleration's spectrum) */
    expect("report.html", b,
           (const char *const[]){"<figcaption>Power spectral density of the rod acceleration "
                                 "A_f, L in dB re 1 (m/s²)²/Hz, against the target",
                                 NULL});
    assert_null(strstr(b, "force against the target"));
    check_html_svgs(b, 5);
    free(b);
    /* --format html picks it too: the same page but for the settings line
     * (the arguments given) */
    ok("report --design 19 --design 14 --no-psd --front front/pareto.csv --format html -o "
       "page.htm");
    run_t r = run("--version >/dev/null && grep -v '^settings: ' report.html >a.html && grep -v "
                  "'^settings: ' page.htm >b.html && cmp a.html b.html");
    assert_int_equal(r.status, 0);
    done(&r);
}

/* The circles (paths with a curve, "C") drawn outside <defs> in the SVG
 * of b that holds title: the markers of the series drawn with circles
 * (the reference's 'o') and their legend sample; the glyphs of the text
 * are <defs>' and are not counted. */
static int circles_in(const char *b, const char *title)
{
    const char *svg = b, *at = strstr(b, title);
    for (const char *q = b; (q = strstr(q, "<svg")) && q < at; q++)
        svg = q;
    const char *end = strstr(svg, "</svg>"), *defs_end = strstr(svg, "</defs>");
    const char *p = defs_end && defs_end < end ? defs_end : svg;
    int k = 0;
    for (; (p = strstr(p, "<path")) && p < end; p++) {
        const char *d = strstr(p, " d=\""), *close = strchr(p, '>');
        const char *c = d ? strstr(d, " C ") : NULL;
        k += d && c && c < close;
    }
    return k;
}

/* The overlays' colours (ui/picture_plot.c's styles 6-9: Okabe and Ito's
 * green, purple, orange and sky blue). */
static const double overlay_rgb[4][3] = {
    {0.000, 0.620, 0.451}, {0.800, 0.475, 0.655}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914}};

typedef struct {
    int strokes;  /* paths stroked in the colour: legend sample, markers, lines */
    int lines;    /* of them with 20 segments or more: a curve */
    double width; /* the last curve's stroke width */
} ink_t;

/* The paths of the SVG body b (from its </defs>: the glyphs are not
 * counted) stroked in colour rgb (within half a percent), read from
 * cairo's style="...stroke:rgb(R%,G%,B%)" or stroke="rgb(R%, G%, B%)". */
static ink_t ink_of(const char *b, const double *rgb)
{
    ink_t k = {0, 0, 0};
    const char *p = strstr(b, "</defs>");
    for (p = p ? p : b; (p = strstr(p, "<path")); p++) {
        const char *close = strchr(p, '>');
        const char *c = strstr(p, "stroke:rgb("), *a = strstr(p, "stroke=\"rgb(");
        c = c && c < close ? c + 11 : a && a < close ? a + 12 : NULL;
        double r, g, bl;
        if (!c || sscanf(c, " %lf%% , %lf%% , %lf%%", &r, &g, &bl) != 3 ||
            fabs(r / 100 - rgb[0]) > 0.005 || fabs(g / 100 - rgb[1]) > 0.005 ||
            fabs(bl / 100 - rgb[2]) > 0.005)
            continue;
        k.strokes++;
        const char *d = strstr(p, " d=\"");
        int seg = 0;
        for (const char *q = d && d < close ? d : close; q && q < close && (q = strstr(q, " L "));
             q++)
            seg += q < close;
        k.lines += seg >= 20;
        const char *sw = strstr(p, "stroke-width");
        if (seg >= 20 && sw && sw < close)
            sscanf(sw + 12, "%*[:=\"]%lf", &k.width);
    }
    return k;
}

/* Each of four overlays drawn, not only named: its colour on its legend
 * sample and, in the plot, on its curves (their count) and markers (a
 * picture whose draw_op skipped a series still said every name in its
 * <desc>, which is all the checks above read). */
static void every_overlay_drawn(void **state)
{
    (void)state;
    static const struct {
        const char *kind;
        int lines, strokes; /* per overlay, at least */
    } k[] = {
        {"curves", 1, 8}, /* its force curve with markers, the legend's sample */
        {"stress", 2, 8}, /* both valves */
        {"sn", 0, 2},     /* its critical disc's marker and the legend's */
    };
    for (size_t i = 0; i < sizeof k / sizeof *k; i++) {
        char cmd[300], name[32];
        snprintf(name, sizeof name, "over_%s.svg", k[i].kind);
        snprintf(cmd, sizeof cmd,
                 "plot %s --design 19 --design 14 --design 3,7,2,9,1,10 --design 2,2,2,2,2,2 "
                 "--design 4,4,4,4,4,4 -o %s",
                 k[i].kind, name);
        ok(cmd);
        size_t n;
        char *b = (char *)read_bin(name, &n);
        assert_non_null(b);
        for (int o = 0; o < 4; o++) {
            ink_t ink = ink_of(b, overlay_rgb[o]);
            if (ink.lines != k[i].lines || ink.strokes < k[i].strokes)
                fail_msg("%s: overlay %d: %d curves, %d strokes (want %d, >= %d)", name, o + 1,
                         ink.lines, ink.strokes, k[i].lines, k[i].strokes);
        }
        free(b);
    }
}

/* A picture larger than the default 800x500 draws its text and lines as
 * much larger (they kept their 13-unit font and 2.3-unit curve at any
 * --size): the design's curve twice as wide at 1600x1000, the same at
 * 800x500 and 640x400 as before. */
static void text_and_lines_grow_with_the_size(void **state)
{
    (void)state;
    static const double blue[3] = {0.000, 0.447, 0.698}; /* the design's */
    static const struct {
        const char *size;
        double width; /* 1.6 x fs / 9 */
    } k[] = {{"800x500", 1.6 * 13 / 9},
             {"1600x1000", 1.6 * 26 / 9},
             {"3200x1000", 1.6 * 26 / 9},
             {"640x400", 1.6 * 11.636 / 9}};
    for (size_t i = 0; i < sizeof k / sizeof *k; i++) {
        char cmd[200];
        snprintf(cmd, sizeof cmd, "plot curves --size %s -o grow.svg", k[i].size);
        ok(cmd);
        size_t n;
        char *b = (char *)read_bin("grow.svg", &n);
        assert_non_null(b);
        ink_t ink = ink_of(b, blue);
        if (ink.lines != 1 || fabs(ink.width - k[i].width) > 0.01)
            fail_msg("--size %s: %d curves, width %g (want %g)", k[i].size, ink.lines, ink.width,
                     k[i].width);
        free(b);
    }
}

/* The reference's spectrum on the report's PSD plot (issue 23 item 1): #14
 * on the page, the case's reference #19 run on the rig too, its curve drawn
 * with its markers (o: circles), not only named in the legend. */
static void report_reference_spectrum(void **state)
{
    (void)state;
    ok("report --design 14 --set excitation.record_s=2 -o refpsd.html");
    size_t n;
    char *b = (char *)read_bin("refpsd.html", &n);
    assert_non_null(b);
    assert_non_null(strstr(b, "reference 19"));
    int k = circles_in(b, "rod acceleration A_f vs target");
    if (k < 5)
        fail_msg("the PSD plot has %d circles: the reference's spectrum is not drawn", k);
    free(b);
}

/* Two designs whose names differ at their end: each legend names its own
 * (cut at 47 bytes both read "design customer-proposal-2025-front-left-
 * damper-"); a legend too narrow for a name shortens it in the middle, its
 * end kept. */
static void long_design_names_told_apart(void **state)
{
    (void)state;
    run_t r =
        run("case default | sed 's/^designs = ($/designs = (\\n"
            "  { name = \"customer-proposal-2025-front-left-damper-revA\"; levels = [3, 7, 3, "
            "5, 2, 8]; },\\n"
            "  { name = \"customer-proposal-2025-front-left-damper-revB\"; levels = [2, 7, 4, "
            "8, 1, 8]; },/' >long.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    const char *both = "--design customer-proposal-2025-front-left-damper-revA --design "
                       "customer-proposal-2025-front-left-damper-revB";
    char cmd[600];
    snprintf(cmd, sizeof cmd, "plot stress -c long.cfg %s -o long.svg", both);
    ok(cmd);
    check_svg("long.svg", 4000,
              (const char *const[]){"\ndesign customer-proposal-2025-front-left-damper-revA "
                                    "rebound\n",
                                    "\ndesign customer-proposal-2025-front-left-damper-revA "
                                    "compression\n",
                                    "\ndesign customer-proposal-2025-front-left-damper-revB\n",
                                    NULL});
    snprintf(cmd, sizeof cmd, "plot stress -c long.cfg %s -o narrow.svg --size 200x300", both);
    ok(cmd);
    check_svg("narrow.svg", 4000,
              (const char *const[]){"\xE2\x80\xA6", "-damper-revA rebound\n",
                                    "-damper-revA compression\n", "damper-revB\n", NULL});
    /* the report's title of four designs wraps on the page (it ran off
     * the A4 page on one line); the SVG's <title> is the whole of it */
    snprintf(cmd, sizeof cmd, "report --no-psd -c long.cfg %s --design 19 --design 14 -o lt.svg",
             both);
    ok(cmd);
    const char *title = "shockopt report: design customer-proposal-2025-front-left-damper-revA, "
                        "customer-proposal-2025-front-left-damper-revB, 19 and 14";
    char whole[300];
    snprintf(whole, sizeof whole, "<title>%s</title>", title);
    check_svg("lt.svg", 20000, (const char *const[]){whole, NULL});
    size_t n;
    char *b = (char *)read_bin("lt.svg", &n), *desc = strstr(b, "<desc>");
    assert_non_null(desc);
    snprintf(whole, sizeof whole, "<desc>%s\n", title); /* the first text drawn */
    assert_int_equal(strncmp(desc, "<desc>shockopt report: design ", 30), 0);
    assert_null(strstr(desc, whole));
    /* the table's column heads: the names shortened in the middle, told
     * apart by their ends (found by review: whole names shrank the table's
     * font past reading and still ran off the page) */
    assert_non_null(strstr(desc, "\ncustome\xE2\x80\xA6per-revA\n"));
    assert_non_null(strstr(desc, "\ncustome\xE2\x80\xA6per-revB\n"));
    free(b);
}

/* The <use> elements of an SVG's body: the glyphs cairo drew. */
static int glyphs_in(const char *b)
{
    int n = 0;
    for (const char *p = strstr(b, "</defs>"); p && (p = strstr(p, "<use")); p++)
        n++;
    return n;
}

/* A case in a Latin-1 directory ("j\xfcrgen", not UTF-8): the report draws
 * all of its page (cairo stopped drawing at the path's byte: a blank page,
 * exit 0) with U+FFFD for the byte, and writes no byte that is not UTF-8
 * into its SVG or its web page. */
static void latin1_case_path(void **state)
{
    (void)state;
    run_t r = run("case default >def.cfg && mkdir -p \"$(printf 'j\\374rgen')\" jxrgen && cp "
                  "def.cfg \"$(printf 'j\\374rgen')\"/case.cfg && cp def.cfg jxrgen/case.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    ok("report --no-psd -c \"$(printf 'j\\374rgen')\"/case.cfg --design 19 -o lat.svg");
    ok("report --no-psd -c jxrgen/case.cfg --design 19 -o asc.svg");
    ok("report --no-psd -c \"$(printf 'j\\374rgen')\"/case.cfg --design 19 -o lat.html");
    size_t n;
    char *lat = (char *)read_bin("lat.svg", &n), *asc = (char *)read_bin("asc.svg", &n);
    char *html = (char *)read_bin("lat.html", &n);
    assert_non_null(lat);
    assert_non_null(asc);
    assert_non_null(html);
    if (glyphs_in(lat) != glyphs_in(asc) || glyphs_in(asc) < 500)
        fail_msg("glyphs drawn: %d with the Latin-1 path, %d with an ASCII one", glyphs_in(lat),
                 glyphs_in(asc));
    for (const char *b = lat; b; b = b == lat ? html : NULL) {
        assert_null(strchr(b, '\xfc'));
        assert_non_null(strstr(b, "case: j\xEF\xBF\xBDrgen/case.cfg"));
    }
    check_html_svgs(html, 5);
    free(lat);
    free(asc);
    free(html);
}

/* Bad formats and outputs: exit 2 with a message, nothing written. */
static void bad_format_or_output_exit_2(void **state)
{
    (void)state;
    static const struct {
        const char *args, *msg;
    } k[] = {
        {"plot curves --format gif -o x.gif", "--format 'gif' must be text, png, svg or pdf"},
        {"plot curves --format png", "a png picture is written to a file: give -o FILE.png"},
        {"plot curves --format svg -o x.pdf", "--format svg, but -o x.pdf names a pdf file"},
        {"plot curves -o nonexistent/x.png", "nonexistent"},
        {"plot curves --format pdf -o .", "not a regular file"},
        {"plot curves -o x.png --width 100", "--width, --height and --ascii are the text plot's"},
        {"plot curves --size 800x500", "--size is a picture's"},
        {"plot curves -o x.png --size 8x5", "--size '8x5' must be WxH"},
        {"report --design 19 --format text -o r.txt", "a report is a page"},
        {"report --design 19", "--out"},
        {"report -o r.pdf", "--design"},
        {"report --design 19 -o nonexistent/r.pdf", "nonexistent"},
        {"report --design 19 -o r.png --format pdf", "--format pdf, but -o r.png names a png"},
        {"plot curves -o x.html", "html is a report's format"},
        {"plot curves --format html -o x.txt", "--format 'html' must be text, png, svg or pdf"},
        {"report --design 19 --format html -o r.pdf", "--format html, but -o r.pdf names a pdf"},
        /* a picture format not written here: the text plot went under its name */
        {"plot curves -o x.JPG", "-o x.JPG: jpg pictures are not written; png, svg or pdf"},
        {"plot curves --format png -o x.gif", "--format png, but -o x.gif names a gif file"},
        {"report --design 19 -o r.eps", "eps pictures are not written; png, svg or pdf (or html)"},
        /* the text plot's -o checked as a picture's, before the computing
         * (the rig ran first, then "creating a temporary file failed", 1) */
        {"plot curves --format text -o t.png", "--format text, but -o t.png names a png file"},
        {"plot curves --format text -o t.html", "--format text, but -o t.html names a html file"},
        {"plot psd -o nonexistent/x", "-o nonexistent/x: nonexistent"},
        {"plot curves -o ''", "-o '': an empty file name"},
        {"report --design 19 -o ''", "-o '': an empty file name"},
        {"report --design 19 --format text -o r.txt", "--format pdf, svg, png or html"},
        /* another extension is no PDF's (found by review: a PDF named r.txt) */
        {"report --design 19 --no-psd -o r.txt",
         "-o r.txt: a txt file is no page of report: name it .pdf, .svg, .png or .html"},
    };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        run_t r = run("%s", k[i].args);
        if (r.status != 2 || !strstr(r.err, k[i].msg))
            fail_msg("%s: exit %d, stderr '%s' (want 2 and '%s')", k[i].args, r.status, r.err,
                     k[i].msg);
        done(&r);
    }
    run_t r = run(
        "ls x.gif x.JPG x.png x.pdf x.html x.txt r.txt r.pdf r.png r.eps t.png t.html 2>/dev/null");
    assert_string_equal(r.out, ""); /* nothing written */
    done(&r);
    r = run("plot --help && %s report --help", bin);
    assert_int_equal(r.status, 0);
    expect("help", r.out,
           (const char *const[]){"--format text|png|svg|pdf", "--size WxH", "-o, --out FILE",
                                 "shockopt report", "--front FILE", "--no-psd", NULL});
    done(&r);
}

/* The output replaces its file atomically (base/atomic_file): the mode
 * stays, no temporary file is left, and a failed run leaves it as it was;
 * -o of a text plot writes what standard output shows. */
static void written_atomically(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/kept.svg", dir);
    FILE *f = fopen(path, "w");
    fputs("old", f);
    fclose(f);
    chmod(path, 0600);
    run_t r = run("plot curves --design 99,1,1,1,1,1 -o kept.svg");
    assert_int_equal(r.status, 2);
    done(&r);
    size_t n;
    char *b = (char *)read_bin("kept.svg", &n);
    assert_string_equal(b, "old");
    free(b);
    ok("plot curves -o kept.svg");
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);
    check_svg("kept.svg", 4000, (const char *const[]){"design", NULL});
    r = run("ls -a | grep -c '\\.tmp\\.' || true");
    assert_string_equal(r.out, "0\n");
    done(&r);
    r = run("plot sn --ascii --width 60 --height 16 -o sn.txt && %s plot sn --ascii --width 60 "
            "--height 16 | cmp - sn.txt",
            bin);
    assert_int_equal(r.status, 0);
    done(&r);
}

/* Two runs give the same bytes: a PNG and an SVG always, a PDF (whose
 * creation date is the time) with SOURCE_DATE_EPOCH set. */
static void same_bytes_twice(void **state)
{
    (void)state;
    run_t r = run("--version >/dev/null && for i in 1 2; do SOURCE_DATE_EPOCH=86400 %s plot sn "
                  "--design 14 -o p$i.pdf && %s plot sn -o p$i.png && %s plot sn -o p$i.svg || "
                  "exit 9; done && cmp p1.pdf p2.pdf && cmp p1.png p2.png && cmp p1.svg p2.svg",
                  bin, bin, bin);
    if (r.status != 0)
        fail_msg("exit %d: %s%s", r.status, r.out, r.err);
    done(&r);
    size_t n;
    char *b = (char *)read_bin("p1.pdf", &n);
    /* the docinfo past the streams' NULs; cairo 1.16 writes the date
     * without its "D:" (pdfinfo reads it) */
    const char *date = NULL;
    for (size_t i = 0; i + 40 < n && !date; i++)
        if (!memcmp(b + i, "/CreationDate (", 15))
            date = b + i + 15;
    assert_non_null(date);
    assert_non_null(strstr(date, "19700102000000"));
    assert_true(strstr(date, "19700102000000") < date + 4);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(png_of_every_plot),
        cmocka_unit_test(pdf_and_svg_name_the_series),
        cmocka_unit_test(report_of_two_designs),
        cmocka_unit_test(report_reference_spectrum),
        cmocka_unit_test(report_as_html),
        cmocka_unit_test(bad_format_or_output_exit_2),
        cmocka_unit_test(written_atomically),
        cmocka_unit_test(same_bytes_twice),
        cmocka_unit_test(latin1_case_path),
        cmocka_unit_test(long_design_names_told_apart),
        cmocka_unit_test(every_overlay_drawn),
        cmocka_unit_test(report_of_one_design_names_it),
        cmocka_unit_test(text_and_lines_grow_with_the_size),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
