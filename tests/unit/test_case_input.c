/* Issue 24's input defects: integers past 32 bits (libconfig 1.5 wraps them
 * silently), @include (libconfig opens the file past every check), the
 * syntax error's message, the cross-field rules the rig needs, and the
 * messages of a failed baseline, an unreadable checkpoint, '-' for a CSV
 * input and a failed write, a checkpoint edited after it was written; the scanner's and the
 * number printer's fast paths (the plain loops' results).  The loader directly and the
 * binary (each run under timeout(1): a hang fails the test instead of stalling the suite). */
#include "test_util.h"

#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "case_io.h"
#include "case_schema.h"
#include "cli_harness.h"

/* ------------------------------------------------------------ helpers */

/* text with the first "find" replaced by "repl" (malloc'd); *line (may be
 * NULL): the line of the replacement. */
static char *replaced(const char *text, const char *find, const char *repl, int *line)
{
    const char *pos = strstr(text, find);
    if (!pos)
        fail_msg("'%s' not in the case", find);
    size_t pre = (size_t)(pos - text), lf = strlen(find), lr = strlen(repl);
    char *out = malloc(strlen(text) - lf + lr + 1);
    memcpy(out, text, pre);
    memcpy(out + pre, repl, lr);
    strcpy(out + pre + lr, pos + lf);
    if (line) {
        *line = 1;
        for (const char *p = out; p < out + pre; p++)
            *line += *p == '\n';
    }
    return out;
}

static char *default_with(const char *find, const char *repl, int *line)
{
    return replaced(case_io_default_text(), find, repl, line);
}

static void write_file(const char *name, const char *text)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* SCRIPT through sh in the test directory, $B the binary, bounded by
 * timeout(1) (status 124: it hung). */
static run_t sh(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static run_t sh(const char *fmt, ...)
{
    char script[4096], cmd[8192], o[512], e[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(script, sizeof script, fmt, ap);
    va_end(ap);
    snprintf(o, sizeof o, "%s/stdout", dir);
    snprintf(e, sizeof e, "%s/stderr", dir);
    snprintf(cmd, sizeof cmd, "cd %s && B=%s timeout -k 5 60 sh -c '%s' >%s 2>%s </dev/null", dir,
             bin, script, o, e);
    int st = system(cmd);
    run_t r = {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
    return r;
}

static void expect_in(const char *hay, const char *needle)
{
    if (!strstr(hay, needle))
        fail_msg("'%s' not in: %s", needle, hay);
}

/* The loader refuses text with SO_ERR_INPUT, its message starting
 * "NAME:LINE:" and holding each of the NULL-ended texts. */
static void expect_refused(const char *text, int line, ...)
{
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    int rc = case_io_load_string(text, "t.cfg", c, &e);
    free(c);
    if (rc != SO_ERR_INPUT)
        fail_msg("loaded (rc %d), expected a refusal at line %d", rc, line);
    char at[64];
    snprintf(at, sizeof at, "t.cfg:%d:", line);
    if (strncmp(e.msg, at, strlen(at)) != 0)
        fail_msg("expected '%s' in: %s", at, e.msg);
    va_list ap;
    va_start(ap, line);
    for (const char *s; (s = va_arg(ap, const char *));)
        expect_in(e.msg, s);
    va_end(ap);
}

static case_t *expect_loads(const char *text)
{
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (case_io_load_string(text, "t.cfg", c, &e) != SO_OK)
        fail_msg("refused: %s", e.msg);
    return c;
}

/* ------------------------------------------------ integers past 32 bits */

typedef struct {
    const char *find, *repl, *key, *says;
} wrap_t;

static const wrap_t wraps[] = {
    /* libconfig 1.5 reads 60, then -1: both "checked fine" before */
    {"population = 60;", "population = 4294967356;",
     "optimizer.population:", "value 4294967356 is out of range (allowed 4..50000)"},
    {"population = 60;", "population = 99999999999999999999;",
     "optimizer.population:", "value 99999999999999999999 is out of range (allowed 4..50000)"},
    /* wraps to 0, in range */
    {"seed = 1;", "seed = -4294967296;",
     "excitation.seed:", "value -4294967296 is out of range (allowed 0..2147483647)"},
    {"seed = 1;", "seed = 2147483648;", "excitation.seed:", "(allowed 0..2147483647)"},
    {"seed = 1;", "seed = 0x100000001;", "excitation.seed:", "value 0x100000001 is out of range"},
    /* a number field written as an integer: 1410065408 Pa, in range */
    {"bulk_modulus_Pa = 1.6e9;", "bulk_modulus_Pa = 10000000000;", "fluid.bulk_modulus_Pa:",
     "integer 10000000000 does not fit in 32 bits (libconfig reads 1410065408): a larger number "
     "needs a decimal point or an exponent (10000000000.0)"},
    /* a table: level 4294967297 reads 1 */
    {"levels = [3, 7, 3, 4, 1, 8];", "levels = [3, 7, 3, 4, 1, 4294967297];",
     "designs[0].levels[5]:", "integer 4294967297 does not fit in 32 bits (libconfig reads 1)"},
};

static void integers_past_32_bits_refused(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof wraps / sizeof wraps[0]; i++) {
        int line;
        char *text = default_with(wraps[i].find, wraps[i].repl, &line);
        expect_refused(text, line, wraps[i].key, wraps[i].says, NULL);
        free(text);
    }
}

/* --set refuses the same value by the same range ("4..50000"). */
static void set_refuses_the_same_range(void **state)
{
    (void)state;
    case_t *c = expect_loads(case_io_default_text());
    int k = case_io_field_find("optimizer", "population");
    assert_true(k >= 0);
    err_t e = {0};
    assert_int_equal(case_io_field_parse(c, k, "4294967356", &e), SO_ERR_INPUT);
    expect_in(e.msg, "optimizer.population");
    expect_in(e.msg, "allowed integers 4..50000");
    assert_int_equal(case_io_field_parse(c, k, "99999999999999999999", &e), SO_ERR_INPUT);
    expect_in(e.msg, "allowed integers 4..50000");
    /* a number beyond a double's range is no inf: said as what it is, and a
     * field that takes inf says so in its range */
    k = case_io_field_find("preferences", "minkowski_c");
    assert_true(k >= 0);
    assert_int_equal(case_io_field_parse(c, k, "1e400", &e), SO_ERR_INPUT);
    expect_in(e.msg, "preferences.minkowski_c: '1e400' refused: beyond the largest number "
                     "(1.8e+308): allowed [0.1, 20] or inf");
    assert_int_equal(case_io_field_parse(c, k, "inf", &e), SO_OK);
    assert_true(isinf(c->preferences.minkowski_c));
    k = case_io_field_find("damper", "gas_pressure_bar");
    assert_true(k >= 0);
    assert_int_equal(case_io_field_parse(c, k, "-1e400", &e), SO_ERR_INPUT);
    expect_in(e.msg, "beyond the largest number");
    assert_null(strstr(e.msg, "or inf"));
    free(c);
}

/* Literals in comments and strings, within 32 bits, with L, or with a
 * decimal point are read as they are written. */
static void integers_read_as_written(void **state)
{
    (void)state;
    char *a = default_with("seed = 1;", "seed = 2147483647; # not 99999999999999999999", NULL);
    char *b = default_with("note = \"paper best (Minkowski), Table 7\";",
                           "note = \"4294967356 \\\" 99999999999999999999\";", NULL);
    char *t = default_with("bulk_modulus_Pa = 1.6e9;", "bulk_modulus_Pa = 10000000000.0;", NULL);
    char *d = default_with("population = 60;", "population = 64L; /* 4294967356 */", NULL);
    case_t *c = expect_loads(a);
    assert_int_equal(c->excitation.seed, 2147483647);
    free(c);
    c = expect_loads(b);
    assert_string_equal(c->design[0].note, "4294967356 \" 99999999999999999999");
    free(c);
    c = expect_loads(t);
    assert_true(c->fluid.bulk_modulus == 1e10);
    free(c);
    c = expect_loads(d);
    assert_int_equal(c->optimizer.population, 64);
    free(c);
    free(a);
    free(b);
    free(t);
    free(d);
}

/* The scanner's runs (white space, names, comments) end where libconfig's
 * tokens do: a literal after a block comment of three lines is found on its
 * own line, tabs and CRs are white space, digits inside a name are the
 * name's, and an unterminated comment or string at the end hides what
 * follows (libconfig 1.5 reads such a file). */
static void scanner_runs_end_at_the_tokens(void **state)
{
    (void)state;
    int line;
    char *a = default_with("seed = 1;", "/* one\n two\n three */ seed = 4294967296;", &line);
    expect_refused(a, line + 2, "excitation.seed:", "value 4294967296 is out of range", NULL);
    free(a);
    a = default_with("seed = 1;", "seed =\t\r\t 4294967296 ;", &line);
    expect_refused(a, line, "excitation.seed:", "value 4294967296 is out of range", NULL);
    free(a);
    a = default_with("seed = 1;", "seed = 1; x4294967356 = 1;", &line);
    expect_refused(a, line, "excitation.x4294967356:", "unknown key", NULL);
    free(a);
    const char *tails[] = {"/* 4294967296", "\n\"4294967296"};
    for (size_t i = 0; i < sizeof tails / sizeof tails[0]; i++) {
        const char *d = case_io_default_text();
        char *t = malloc(strlen(d) + strlen(tails[i]) + 1);
        strcpy(t, d);
        strcat(t, tails[i]);
        free(expect_loads(t));
        free(t);
    }
}

/* The first "%.*g" of y's 17 neighbours that reads back to si, prec by
 * prec: the plain search case_schema_fmt_num makes in fewer steps. */
static double plain_shortest(double si, double scale)
{
    double y = si / scale, cand[17] = {y}, up = y, dn = y;
    for (int i = 0; i < 8; i++) {
        cand[1 + 2 * i] = up = nextafter(up, INFINITY);
        cand[2 + 2 * i] = dn = nextafter(dn, -INFINITY);
    }
    char b[64];
    for (int prec = 1; prec <= 17; prec++)
        for (int k = 0; k < 17; k++) {
            snprintf(b, sizeof b, "%.*g", prec, cand[k]);
            if (strtod(b, NULL) * scale == si)
                return strtod(b, NULL);
        }
    return y;
}

/* The case file's numbers: the value the plain search finds, for values of
 * 1 to 17 digits in the units of the schema (mm, bar, MPa, cSt, ...). */
static void numbers_as_the_plain_search_finds(void **state)
{
    (void)state;
    const double scales[] = {1, 1e-3, 1e-6, 1e5, 1e6, 1e9, 1e-9, 0.1, 3.6, 1.0 / 60};
    srand(24);
    for (int i = 0; i < 2000; i++) {
        double scale = scales[i % 10];
        int digits = 1 + i % 17;
        double mant = (double)rand() / RAND_MAX * 10, p = pow(10, rand() % 13 - 6);
        char typed[64];
        snprintf(typed, sizeof typed, "%.*g", digits, (i & 1 ? -mant : mant) * p);
        double si = strtod(typed, NULL) * scale;
        char b[64];
        case_schema_fmt_num(b, sizeof b, si, scale);
        if (strtod(b, NULL) != plain_shortest(si, scale))
            fail_msg("%.17g / %g printed as %s, the plain search finds %.17g", si, scale, b,
                     plain_shortest(si, scale));
    }
}

/* The binary: case check and case save refuse, save writes nothing. */
static void cli_refuses_wrapped_integer(void **state)
{
    (void)state;
    char *text = default_with("population = 60;", "population = 4294967356;", NULL);
    write_file("pop.cfg", text);
    /* the line of the key in the default case (it moves as keys are added) */
    int line = 1;
    for (const char *q = text; q < strstr(text, "population = 4294967356;"); q++)
        line += *q == '\n';
    free(text);
    char want[128];
    snprintf(want, sizeof want,
             "pop.cfg:%d: optimizer.population: value 4294967356 is out of range", line);
    run_t r = sh("$B case check pop.cfg");
    assert_int_equal(r.status, 2);
    expect_in(r.err, want);
    done(&r);
    r = sh("$B case save pop.cfg out.cfg; test ! -e out.cfg");
    assert_int_equal(r.status, 0); /* the test: no out.cfg */
    expect_in(r.err, "optimizer.population: value 4294967356 is out of range");
    done(&r);
}

/* ------------------------------------------------------------ @include */

static void include_refused_unread(void **state)
{
    (void)state;
    char path[600];
    snprintf(path, sizeof path, "%s/ff", dir);
    assert_int_equal(mkfifo(path, 0600), 0);
    int line;
    char *inc = default_with("fluid = {", "@include \"ff\"\nfluid = {", &line);
    write_file("fifo.cfg", inc);
    /* a FIFO no one writes: libconfig's fopen blocks for ever */
    run_t r = sh("$B case check fifo.cfg");
    assert_int_not_equal(r.status, 124);
    assert_int_equal(r.status, 2);
    char at[64];
    snprintf(at, sizeof at, "fifo.cfg:%d: @include: not supported: a case is one file", line);
    expect_in(r.err, at);
    done(&r);
    /* -c - (standard input) too */
    r = sh("$B case check - < fifo.cfg");
    assert_int_equal(r.status, 2);
    expect_in(r.err, "<stdin>:");
    expect_in(r.err, "@include: not supported");
    done(&r);
    /* 20 MB of comment in the included file, over the 1 MB cap of a case */
    snprintf(path, sizeof path, "%s/big.cfg", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("# ", f);
    for (int i = 0; i < 20 * 1024; i++)
        fprintf(f, "%01023d", 0);
    fputs("\n", f);
    fclose(f);
    char *big = default_with("fluid = {", "   @include \"big.cfg\"\nfluid = {", NULL);
    write_file("big_inc.cfg", big);
    r = sh("$B case check big_inc.cfg");
    assert_int_equal(r.status, 2);
    expect_in(r.err, "big_inc.cfg:");
    expect_in(r.err, "@include: not supported");
    done(&r);
    /* in a comment or a string it is text: loads, and the FIFO is not opened */
    char *ok =
        default_with("fluid = {", "# @include \"ff\"\n/* @include \"ff\" */ fluid = {", NULL);
    write_file("comment.cfg", ok);
    r = sh("$B case check comment.cfg");
    assert_int_equal(r.status, 0);
    done(&r);
    /* the loader: the line and the key of the message */
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load_string(inc, "t.cfg", c, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, line);
    assert_string_equal(e.key, "@include");
    free(c);
    free(inc);
    free(big);
    free(ok);
}

/* ------------------------------------------------------------ messages */

static void syntax_error_says_it_once_with_the_line(void **state)
{
    (void)state;
    int line;
    char *text = default_with("temperature_K = 309.0;", "temperature_K = 309.0 ;;", &line);
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load_string(text, "t.cfg", c, &e), SO_ERR_INPUT);
    if (strstr(e.msg, "syntax error: syntax error"))
        fail_msg("twice: %s", e.msg);
    expect_in(e.msg, "syntax error at 'temperature_K = 309.0 ;;'");
    free(text);
    /* an error found at the end of the text: the last line before it */
    const char *open = "fluid = {\n  bulk_modulus_Pa = 1.6e9;\n\n";
    assert_int_equal(case_io_load_string(open, "t.cfg", c, &e), SO_ERR_INPUT);
    expect_in(e.msg, "after 'bulk_modulus_Pa = 1.6e9;' (line 2)");
    free(c);
}

static void rig_pressures_cross_checked(void **state)
{
    (void)state;
    char *a = default_with("supply_pressure_bar = 210.0;", "supply_pressure_bar = 50.0;", NULL);
    int line;
    char *b = replaced(a, "tank_pressure_bar = 1.0;", "tank_pressure_bar = 90.0;", &line);
    expect_refused(b, line, "rig.tank_pressure_bar: 90 bar must be below",
                   "rig.supply_pressure_bar (50 bar)", NULL);
    free(a);
    free(b);
    /* equal: no flow either way */
    a = default_with("supply_pressure_bar = 210.0;", "supply_pressure_bar = 1.0;", NULL);
    b = replaced(a, "tank_pressure_bar = 1.0;", "tank_pressure_bar = 1.0;", &line);
    expect_refused(b, line, "rig.tank_pressure_bar: 1 bar must be below", NULL);
    free(a);
    free(b);
}

/* The stress limit and the disc material's allowable stress: the limit may
 * be lower (a safety factor), not higher; an edit of the allowable that the
 * limit exceeds is refused at the limit's line (found by review: the
 * allowable was read and never used, so its edit changed nothing). */
static void stress_limit_within_the_allowable(void **state)
{
    (void)state;
    int line;
    char *a = default_with("allowable_stress_MPa = 1600.0;", "allowable_stress_MPa = 900.0;", NULL);
    char *b = replaced(a, "max_stress_MPa = 1600.0;", "max_stress_MPa = 1600.0;", &line);
    expect_refused(b, line, "constraints.max_stress_MPa: 1600 MPa is above",
                   "disc.allowable_stress_MPa (900 MPa)", "allowed up to 900 MPa", NULL);
    free(b);
    b = replaced(a, "max_stress_MPa = 1600.0;", "max_stress_MPa = 800.0;", &line);
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    char path[600];
    write_file("limit.cfg", b);
    snprintf(path, sizeof path, "%s/limit.cfg", dir);
    if (case_io_load_file(path, c, &e))
        fail_msg("%s", e.msg);
    assert_true(c->constraints.max_stress == 800e6);
    free(c);
    free(a);
    free(b);
}

/* One Welch segment: eps_PSD has no standard error (nan).  The boundary is
 * the model's: 8192 samples need a record of 12288 + 1 samples (3 s at
 * 4096 Hz, overlap 0.5), and psd then gives a finite eps_psd_se. */
static void one_welch_segment_refused(void **state)
{
    (void)state;
    int line;
    char *a = default_with("segment_samples = 2048;", "segment_samples = 8192;", &line);
    expect_refused(a, line, "spectrum.segment_samples: 8192 samples at overlap 0.5 give 1 Welch",
                   "excitation.record_s 2 s", "eps_psd_se needs 2 or more", NULL);
    free(a);
    /* the command line's --set by the same rule; 2.99 s: 12247 samples */
    run_t r = sh("$B case default > p.cfg; $B case check p.cfg --set spectrum.segment_samples=8192 "
                 "--set excitation.record_s=2.99");
    assert_int_equal(r.status, 2);
    expect_in(r.err, "spectrum.segment_samples: 8192 samples at overlap 0.5 give 1 Welch segment");
    done(&r);
    r = sh("$B psd -o psd.csv --set spectrum.segment_samples=8192 --set excitation.record_s=3");
    assert_int_equal(r.status, 0);
    expect_in(r.err, "eps_psd_se = ");
    if (strstr(r.err, "eps_psd_se = nan"))
        fail_msg("two segments and no standard error: %s", r.err);
    done(&r);
}

/* A failed baseline rig run: its reason, not "eps_PSD failed: " and nothing. */
static void failed_baseline_gives_its_reason(void **state)
{
    (void)state;
    run_t r = sh("$B eval --set solver.max_steps=100");
    assert_int_equal(r.status, 1);
    expect_in(r.out, "eps_PSD: FAILED: baseline design 14: CVODE failed");
    expect_in(r.err, "eps_PSD failed: baseline design 14: CVODE failed");
    for (const char *p = r.err; (p = strstr(p, "failed: ")); p++)
        if (p[8] == '\n' || p[8] == '\0')
            fail_msg("an empty reason in: %s", r.err);
    for (const char *p = r.out; (p = strstr(p, "FAILED: ")); p++)
        if (p[8] == '\n' || p[8] == '\0')
            fail_msg("an empty reason in: %s", r.out);
    done(&r);
}

/* An unreadable checkpoint: open's reason (as root: the resume runs as
 * nobody, for whom mode 000 is unreadable). */
static void unreadable_checkpoint_names_the_reason(void **state)
{
    (void)state;
    run_t r = sh("$B optimize --pop 8 --gens 1 --no-psd --threads 1 -o run 2>/dev/null && "
                 "chmod 755 . run && chmod 644 run/* && chmod 000 run/checkpoint.cfg && "
                 "if [ $(id -u) = 0 ]; then setpriv --reuid=65534 --regid=65534 --clear-groups "
                 "$B optimize --resume run; else $B optimize --resume run; fi");
    assert_int_equal(r.status, 2);
    expect_in(r.err, "run/checkpoint.cfg: cannot open the checkpoint: Permission denied");
    if (strstr(r.err, "file I/O error"))
        fail_msg("libconfig's words: %s", r.err);
    done(&r);
}

static void dash_for_a_csv_input_refused(void **state)
{
    (void)state;
    static const char *const cmds[][2] = {
        {"eval --designs - --no-psd", "--designs -: standard input is not read here"},
        {"rank -", "PARETO.csv -: standard input is not read here"},
        {"plot front --front -", "--front -: standard input is not read here"},
        {"fit -r rebound -t -", "--target -: standard input is not read here"},
        {"compare -m -", "--measured -: standard input is not read here"},
    };
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        run_t r = sh("$B %s", cmds[i][0]);
        assert_int_equal(r.status, 2);
        expect_in(r.err, cmds[i][1]);
        if (strstr(r.err, "cannot open"))
            fail_msg("%s: %s", cmds[i][0], r.err);
        done(&r);
    }
}

/* A write refused by the file size limit (EFBIG, SIGXFSZ ignored): the
 * summary says what the directory holds, not "results in DIR/". */
static void failed_write_summary_says_what_is_there(void **state)
{
    (void)state;
    run_t r = sh("trap \"\" XFSZ; ulimit -f 2; $B optimize --pop 8 --gens 2 --no-psd "
                 "--threads 1 -o fw");
    assert_int_equal(r.status, 1);
    expect_in(r.err, "fw/checkpoint.cfg: writing failed: File too large");
    expect_in(r.err, "stopped by the error above after generation 0");
    expect_in(r.err, "no results written in fw/ (run.log says how far the run got)");
    if (strstr(r.err, "results in fw/"))
        fail_msg("claims results: %s", r.err);
    done(&r);
}

/* A checkpoint edited after it was written (issue 24: edited objective
 * values, statuses, archive entries and memo rows resumed with exit 0 and
 * went into pareto.csv): refused, naming the item; and 20 single-bit flips
 * across the solver state, each refused. */
static void tampered_checkpoint_refused_by_item(void **state)
{
    (void)state;
    run_t r = sh("$B optimize --pop 8 --gens 2 --no-psd --threads 1 -o t0 2>/dev/null");
    assert_int_equal(r.status, 0);
    done(&r);
    static const char *const edits[][2] = {
        {"/archive_f = (/{n;s/\\[[^]]*\\]/[0.0001, 1.0]/}", "checkpoint key archive_f: changed"},
        {"/pop_f = (/{n;s/\\[[0-9.e+-]*,/[0.5,/}", "checkpoint key pop_f: changed"},
        {"s/pop_status = \\[0,/pop_status = [1,/", "checkpoint key pop_status: changed"},
        {"/memo = (/{n;n;s/, [0-9.e+-]*\\]/, 9.5]/}", "checkpoint key memo: changed"},
        {"s/elapsed_s = [0-9.e+-]*;/elapsed_s = 99.0;/", "checkpoint key elapsed_s: changed"},
        {"s/^  hv = \\[[0-9.e+-]*,/  hv = [0.5,/", "checkpoint key hv: changed"},
        {"/^checksums = {/,/^};/d", "no checksums group"},
        {"/pop_g = (/{n;s/\\[[0-9.e+-]*,/[-5.0,/}", "checkpoint key pop_g: changed"},
        /* a count past long: refused, not read as LONG_MAX and cast to -1
         * (found by review: "--gens: generations -1" with no --gens given) */
        {"s/\"generations=2\"/\"generations=99999999999999999999\"/",
         "run record: generations missing or not a count (allowed 0..2147483647)"},
    };
    for (size_t i = 0; i < sizeof edits / sizeof edits[0]; i++) {
        r = sh("rm -rf t1 && cp -r t0 t1 && cp t1/pareto.csv before.csv && "
               "sed -i \"%s\" t1/checkpoint.cfg && ! cmp -s t0/checkpoint.cfg t1/checkpoint.cfg "
               "&& $B optimize --resume t1; s=$?; cmp -s before.csv t1/pareto.csv || s=99; exit $s",
               edits[i][0]);
        if (r.status != 2 || !strstr(r.err, edits[i][1]))
            fail_msg("edit %zu (%s): status %d, expected 2 and '%s': %s", i, edits[i][0], r.status,
                     edits[i][1], r.err);
        done(&r);
    }
    char path[600];
    snprintf(path, sizeof path, "%s/t0/checkpoint.cfg", dir);
    char *text = slurp(path);
    const char *from = strstr(text, "\nnsga2 = {\n"), *to = from ? strstr(from, "\n};\n") : NULL;
    assert_non_null(to);
    from += strlen("\nnsga2 = {\n");
    for (int k = 0; k < 20; k++) {
        char *copy = strdup(text);
        size_t at = (size_t)(from - text) + (size_t)((to - from) * (2 * k + 1) / 40);
        copy[at] ^= 1;
        r = sh("rm -rf t2 && cp -r t0 t2");
        done(&r);
        snprintf(path, sizeof path, "%s/t2/checkpoint.cfg", dir);
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        fputs(copy, f);
        fclose(f);
        r = sh("$B optimize --resume t2");
        if (r.status != 2)
            fail_msg("flip at byte %zu ('%c' -> '%c'): status %d: %s", at, text[at], copy[at],
                     r.status, r.err);
        done(&r);
        free(copy);
    }
    free(text);
}

static int setup(void **state)
{
    (void)state;
    return harness_open("case_input");
}

static int teardown(void **state)
{
    (void)state;
    return harness_close();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(integers_past_32_bits_refused),
        cmocka_unit_test(set_refuses_the_same_range),
        cmocka_unit_test(stress_limit_within_the_allowable),
        cmocka_unit_test(integers_read_as_written),
        cmocka_unit_test(scanner_runs_end_at_the_tokens),
        cmocka_unit_test(numbers_as_the_plain_search_finds),
        cmocka_unit_test(cli_refuses_wrapped_integer),
        cmocka_unit_test(include_refused_unread),
        cmocka_unit_test(syntax_error_says_it_once_with_the_line),
        cmocka_unit_test(rig_pressures_cross_checked),
        cmocka_unit_test(one_welch_segment_refused),
        cmocka_unit_test(failed_baseline_gives_its_reason),
        cmocka_unit_test(unreadable_checkpoint_names_the_reason),
        cmocka_unit_test(dash_for_a_csv_input_refused),
        cmocka_unit_test(failed_write_summary_says_what_is_there),
        cmocka_unit_test(tampered_checkpoint_refused_by_item),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
