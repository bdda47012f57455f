/* Issue 23 on the command line: top-level keys set with --set (the
 * loader's checks), plots that overlay several designs (each with its own
 * glyph, named in the legend), the stress plot's velocity range, the
 * sensitivity table's numbers at 80 columns, --quiet, and every --set
 * example of --help and the man page. */
#include "test_util.h"

#include "cli_harness.h"

#include <stdbool.h>
#include <string.h>

static int setup(void **state)
{
    (void)state;
    return harness_open("cli_compare");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

/* --set reference_design=14: a top-level key, checked as the file is (a
 * name that is not a design is refused with the loader's message). */
static void set_top_level_key(void **state)
{
    (void)state;
    run_t r = run("eval --no-psd --csv --set reference_design=14");
    assert_int_equal(r.status, 0);
    run_t d = run("eval --no-psd --csv --design 14");
    assert_int_equal(d.status, 0);
    assert_string_equal(body(r.out), body(d.out));
    assert_non_null(strstr(r.out, "# design: 14 [2 7 4 8 1 8]"));
    done(&r);
    done(&d);
    r = run("case show --set reference_design=14");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "designs (reference: 14)"));
    done(&r);
    r = run("case default > p.cfg && %s case save p.cfg saved.cfg --set reference_design=14 && "
            "grep '^reference_design' saved.cfg",
            bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "reference_design = \"14\";"));
    done(&r);
    r = run("eval --no-psd --set reference_design=99");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "reference_design: \"99\" is not a design in 'designs'"));
    assert_null(strstr(r.err, "edited case:")); /* no line of a text the user never saw */
    done(&r);
    r = run("eval --no-psd --set reference_desing=14");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "unknown key (did you mean 'reference_design'?)"));
    done(&r);
}

/* How often glyph g is in the rows of out from row `from` (0-based) on:
 * the data area, below the legend. */
static int glyphs_below(const char *out, int from, char g)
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

/* The number of legend rows: those before the first y tick or axis row ("|"
 * or "+" after the tick labels). */
static int legend_rows(const char *out)
{
    int row = 0;
    for (const char *s = out; *s; row++) {
        const char *nl = strchr(s, '\n');
        size_t k = strspn(s, " 0123456789.-e+");
        if (s[k] == '|' || (k > 0 && s[k - 1] == '+'))
            return row;
        s = nl ? nl + 1 : s + strlen(s);
    }
    return row;
}

/* Issue 23 item 1: `plot curves --design A --design B` overlays both (it
 * plotted the last one only, exit 0), each with its own glyph as well as
 * colour, named in the legend. */
static void plot_overlays_designs(void **state)
{
    (void)state;
    run_t r = run("plot curves --design 3,7,2,9,1,10 --design 14 --ascii");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "design [3 7 2 9 1 10]"));
    assert_non_null(strstr(r.out, " with 14"));
    assert_non_null(strstr(r.out, "* design [3 7 2 9 1 10]"));
    assert_non_null(strstr(r.out, "^ design 14"));
    int top = legend_rows(r.out);
    assert_true(top >= 2);
    assert_true(glyphs_below(r.out, top, '*') > 20); /* both curves drawn */
    assert_true(glyphs_below(r.out, top, '^') > 20);
    done(&r);
    /* the same designs alone: 14's curve is the overlay's */
    run_t a = run("plot curves --design 14 --ascii");
    assert_int_equal(a.status, 0);
    assert_null(strstr(a.out, "^ design"));
    done(&a);
    r = run("plot curves --design 3,7,2,9,1,10 --design 14 --design 3");
    assert_int_equal(r.status, 0);
    done(&r);
    r = run("plot curves --design 1,1,1,1,1,1 --design 2,2,2,2,2,2 --design 3,3,3,3,3,3 "
            "--design 4,4,4,4,4,4 --design 5,5,5,5,5,5 --design 19");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "at most 5 --design"));
    done(&r);
    /* every kind takes them */
    const char *const kinds[] = {"stress", "sn", "psd"};
    for (int k = 0; k < 3; k++) {
        r = run("plot %s --design 19 --design 14 --ascii", kinds[k]);
        assert_int_equal(r.status, 0);
        if (!strstr(r.out, "^ design 14"))
            fail_msg("plot %s: no overlay in the legend:\n%s", kinds[k], r.out);
        assert_true(glyphs_below(r.out, legend_rows(r.out), '^') >= 1);
        done(&r);
    }
}

/* In braille (UTF-8) every line is dots: the reference, the band and an
 * overlay carry their glyphs on their lines, and their legend samples show
 * them ("⠒o reference 19"; before, the design, the band and the reference
 * were the same dots told apart by colour only). */
static void plot_reference_has_its_glyph(void **state)
{
    (void)state;
    run_t r = run("plot curves --design 3,7,2,9,1,10 --design 14 >/dev/null; LANG=C.UTF-8 "
                  "LC_ALL=C.UTF-8 %s plot curves --design 3,7,2,9,1,10 --design 14",
                  bin);
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\u2812o reference 19"));
    assert_non_null(strstr(r.out, "\u2812+ band min/max"));
    assert_non_null(strstr(r.out, "\u2812^ design 14"));
    assert_non_null(strstr(r.out, "\u2812\u2812 design [3 7 2 9 1 10]")); /* the design: its line */
    int top = legend_rows(r.out);
    assert_true(glyphs_below(r.out, top, 'o') >= 5);
    assert_true(glyphs_below(r.out, top, '^') >= 5);
    assert_true(glyphs_below(r.out, top, '+') >= 12); /* each band row, min and max */
    done(&r);
}

/* The stress plot's range holds every speed eq. 14 uses (2.5 m/s in the
 * paper's case; it ended at 2 m/s) and marks eq. 14's point. */
static void stress_plot_covers_eq14(void **state)
{
    (void)state;
    run_t r = run("plot stress --ascii");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "@ eq. 14: 1007 MPa at 2.5 m/s"));
    const char *ax = strstr(r.out, "|v| [m/s]");
    assert_non_null(ax);
    /* the tick labels' row (above the x label) ends with 2.5 */
    const char *end = ax;
    while (end > r.out && end[-1] != '\n')
        end--; /* start of the x label's row */
    const char *lab = end - 1;
    while (lab > r.out && lab[-1] != '\n')
        lab--;
    char ticks[256];
    snprintf(ticks, sizeof ticks, "%.*s", (int)(end - 1 - lab), lab);
    char *last = ticks + strlen(ticks);
    while (last > ticks && last[-1] == ' ')
        *--last = '\0';
    while (last > ticks && last[-1] != ' ')
        last--;
    if (strcmp(last, "2.5"))
        fail_msg("last x tick '%s' (ticks '%s'):\n%s", last, ticks, r.out);
    assert_true(glyphs_below(r.out, legend_rows(r.out), '@') == 1);
    done(&r);
}

/* --difference: F - F_ref, the 5-26 N a +-2500 N axis hides (issue 23). */
static void plot_difference(void **state)
{
    (void)state;
    run_t r = run("plot curves --design 3,7,3,5,1,8 --difference --ascii");
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "force less the reference 19's"));
    assert_non_null(strstr(r.out, "o reference 19 (0)"));
    /* the y ticks: a few hundred newtons, not thousands */
    double lo = 0, hi = 0;
    for (const char *s = r.out; *s;) {
        char *e;
        double v = strtod(s, &e);
        if (e != s && *e == '+') {
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        const char *nl = strchr(s, '\n');
        s = nl ? nl + 1 : s + strlen(s);
    }
    if (!(hi > 0 && hi <= 400 && lo < 0 && lo >= -400))
        fail_msg("difference axis [%g, %g]:\n%s", lo, hi, r.out);
    done(&r);
    r = run("plot stress --difference");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "--difference is for the curves and psd plots only"));
    done(&r);
    /* the PSD's: L - L_ref in dB, the reference the zero line, a few dB */
    r = run("plot psd --design 14 --difference --ascii --set excitation.record_s=2");
    if (r.status != 0 || !strstr(r.out, "rod acceleration A_f less the reference 19's") ||
        !strstr(r.out, "L - L_ref [dB]") || !strstr(r.out, "reference 19 (0)"))
        fail_msg("exit %d:\n%s%s", r.status, r.out, r.err);
    done(&r);
}

/* The text with every run of blanks (line ends included) one space and the
 * man page's "\\-" as "-": wrapped help lines joined. */
static char *flatten(const char *in)
{
    char *out = malloc(strlen(in) + 1), *o = out;
    for (const char *s = in; *s; s++) {
        if (*s == '\\' && s[1] == '-') {
            *o++ = '-';
            s++;
        } else if (*s == ' ' || *s == '\n' || *s == '\t') {
            if (o > out && o[-1] != ' ')
                *o++ = ' ';
        } else {
            *o++ = *s;
        }
    }
    *o = '\0';
    return out;
}

/* Is tok a real KEY=VALUE (a lower-case key, not a placeholder such as
 * GROUP.KEY=VALUE or K=V)? */
static bool real_assignment(const char *tok)
{
    const char *eq = strchr(tok, '=');
    if (!eq || eq == tok || !eq[1])
        return false;
    for (const char *s = tok; s < eq; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_' || *s == '.'))
            return false;
    return true;
}

/* Every --set example of text: the word after "--set" or "-s", and any
 * GROUP.KEY=VALUE (a dotted lower-case key) after "e.g.", run through the
 * loader (a swept one A:B:N or V1,V2 through sweep); returns how many. */
static int run_set_examples(const char *where, const char *text)
{
    char *flat = flatten(text), *save = NULL, prev[256] = "", eg[256] = "";
    int n = 0;
    for (char *w = strtok_r(flat, " ", &save); w; w = strtok_r(NULL, " ", &save)) {
        char tok[256];
        snprintf(tok, sizeof tok, "%s", w);
        size_t l = strlen(tok);
        while (l > 0 && strchr(";,).'`\"", tok[l - 1]))
            tok[--l] = '\0';
        const char *eq = strchr(tok, '=');
        bool dotted = eq && memchr(tok, '.', (size_t)(eq - tok));
        bool after_set = !strcmp(prev, "--set") || !strcmp(prev, "-s");
        if (real_assignment(tok) && (after_set || (dotted && !strcmp(eg, "e.g.")))) {
            const char *val = strchr(tok, '=') + 1;
            run_t r = strpbrk(val, ":,") ? run("sweep --set %s --no-psd -q -o /dev/null", tok)
                                         : run("case show --set %s > /dev/null", tok);
            if (r.status != 0)
                fail_msg("%s: the --set example '%s' fails (exit %d): %s", where, tok, r.status,
                         r.err);
            done(&r);
            n++;
        }
        snprintf(eg, sizeof eg, "%s", prev);
        snprintf(prev, sizeof prev, "%s", w);
        if (!strcmp(w, "e.g.")) /* the word after it */
            snprintf(eg, sizeof eg, "e.g.");
    }
    free(flat);
    return n;
}

/* Issue 23 item 6: every --set example of --help (each command's), of the
 * usage error and of the man page works — the usage error's e.g. was
 * gas.pressure_bar, an unknown key; the man page's example command lines
 * with --set run as they are. */
static void set_examples_work(void **state)
{
    (void)state;
    run_t list = run("--help");
    assert_int_equal(list.status, 0);
    int examples = 0, commands = 0;
    const char *s = strstr(list.out, "commands:");
    assert_non_null(s);
    for (s = strchr(s, '\n'); s && s[1] == ' ' && s[2] == ' '; s = strchr(s + 1, '\n')) {
        char cmd[32];
        if (sscanf(s + 1, " %31s", cmd) != 1)
            break;
        run_t h = run("%s --help", cmd);
        assert_int_equal(h.status, 0);
        examples += run_set_examples(cmd, h.out);
        commands++;
        done(&h);
    }
    done(&list);
    assert_true(commands >= 15);
    run_t u = run("eval --set nonsense");
    assert_int_equal(u.status, 2);
    int in_usage = run_set_examples("the usage error", u.err);
    assert_int_equal(in_usage, 1);
    done(&u);
    char path[600];
    snprintf(path, sizeof path, "%s/share/shockopt.1", getenv("SHOCKOPT_SRCDIR"));
    char *man = slurp(path);
    assert_true(strlen(man) > 1000);
    int in_man = run_set_examples("shockopt.1", man);
    /* the EXAMPLES lines with --set, run as written */
    char *ex = strstr(man, ".SH EXAMPLES"), *end = ex ? strstr(ex, ".fi") : NULL;
    assert_non_null(end);
    *end = '\0';
    int lines = 0;
    for (char *line = strtok(ex, "\n"); line; line = strtok(NULL, "\n")) {
        if (!strstr(line, "\\-\\-set"))
            continue;
        char cmd[2048] = "", *o = cmd;
        for (const char *q = line; *q && o < cmd + sizeof cmd - 600; q++) {
            if (!strncmp(q, "shockopt ", 9)) { /* the binary under test */
                o += snprintf(o, 600, "%s ", bin);
                q += 8;
            } else if (q[0] == '\\' && q[1] == '-') {
                *o++ = '-';
                q++;
            } else {
                *o++ = *q;
            }
        }
        *o = '\0';
        run_t r = run("--version > /dev/null && %s > /dev/null", cmd);
        if (r.status != 0)
            fail_msg("shockopt.1 EXAMPLES: '%s' fails (exit %d): %s", line, r.status, r.err);
        done(&r);
        lines++;
    }
    free(man);
    print_message("--set examples: %d in --help, %d in the man page, %d EXAMPLES lines\n", examples,
                  in_man, lines);
    assert_true(examples >= 2);
    assert_true(in_man >= 4);
    assert_true(lines >= 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(set_top_level_key),
        cmocka_unit_test(plot_overlays_designs),
        cmocka_unit_test(plot_reference_has_its_glyph),
        cmocka_unit_test(stress_plot_covers_eq14),
        cmocka_unit_test(plot_difference),
        cmocka_unit_test(set_examples_work),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
