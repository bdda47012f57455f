/* The option table from outside (issue 19, src/cli_options.c): the man page
 * against every command's options (each is in the command's section of
 * share/shockopt.1: its synopsis, and described there or under COMMON
 * OPTIONS; the page names no option a command does not take), one meaning
 * per letter, --help without a terminal, values checked against the declared
 * range, and the '# settings:' line made from the table.  The commands and
 * their options come from the binary's --help, which the table generates:
 * "  -d, --design D   ..." and "      --csv   ...". */
#include <ctype.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "cli_harness.h"

enum { MAX_CMDS = 32, MAX_OPTS = 48, NAME_LEN = 40 };

typedef struct {
    char name[NAME_LEN];
    char letter; /* 0: none */
    int alias;   /* "the same as --X": documented, not in the synopsis */
} opt_t;

typedef struct {
    char name[NAME_LEN];
    opt_t opt[MAX_OPTS];
    int n;
} cmd_t;

static cmd_t cmds[MAX_CMDS];
static int problems; /* of the running test: each printed, all counted */
static int n_cmds;
static char *man; /* share/shockopt.1 */

/* "  -d, --design D  help" or "      --csv  help": the option, or 0. */
static int option_line(const char *line, opt_t *o)
{
    memset(o, 0, sizeof *o);
    const char *s = line;
    if (!strncmp(s, "  -", 3) && s[3] && s[4] == ',' && s[5] == ' ') {
        o->letter = s[3];
        s += 6;
    } else if (!strncmp(s, "      --", 8)) {
        s += 6;
    } else {
        return 0;
    }
    if (strncmp(s, "--", 2))
        return 0;
    s += 2;
    size_t n = strspn(s, "abcdefghijklmnopqrstuvwxyz0123456789-");
    if (!n || n >= NAME_LEN)
        return 0;
    memcpy(o->name, s, n);
    o->alias = strstr(s, "  the same as --") != NULL;
    return 1;
}

/* The commands of `shockopt --help` and the options of each `--help`. */
static int read_commands(void)
{
    run_t r = run("--help");
    const char *p = strstr(r.out, "\ncommands:\n");
    if (r.status != 0 || !p) {
        done(&r);
        return -1;
    }
    for (p += 11; !strncmp(p, "  ", 2) && n_cmds < MAX_CMDS; p = strchr(p, '\n') + 1)
        sscanf(p, " %39s", cmds[n_cmds++].name);
    done(&r);
    for (int i = 0; i < n_cmds; i++) {
        run_t h = run("%s --help", cmds[i].name);
        if (h.status != 0) {
            done(&h);
            return -1;
        }
        for (char *line = strtok(h.out, "\n"); line && cmds[i].n < MAX_OPTS;
             line = strtok(NULL, "\n"))
            cmds[i].n += option_line(line, &cmds[i].opt[cmds[i].n]);
        done(&h);
    }
    return 0;
}

static int setup(void **state)
{
    (void)state;
    char path[600];
    const char *src = getenv("SHOCKOPT_SRCDIR");
    if (harness_open("man") || !src || read_commands())
        return -1;
    snprintf(path, sizeof path, "%s/share/shockopt.1", src);
    man = slurp(path);
    return man[0] ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    free(man);
    return harness_close();
}

static void problem(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void problem(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "shockopt.1: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    problems++;
}

static const opt_t *find_opt(const cmd_t *c, const char *name, char letter)
{
    for (int k = 0; k < c->n; k++)
        if (name ? !strcmp(c->opt[k].name, name) : c->opt[k].letter == letter)
            return &c->opt[k];
    return NULL;
}

static int builtin(const char *name)
{
    return !strcmp(name, "help") || !strcmp(name, "version");
}

/* ------------------------------------------------ the page */

/* A copy of the lines of s..end without the font escapes (\fB \fR \fI \fP). */
static char *plain(const char *s, const char *end)
{
    char *out = malloc((size_t)(end - s) + 1), *o = out;
    while (s < end) {
        if (s[0] == '\\' && s[1] == 'f' && s + 2 < end) {
            s += 3;
            continue;
        }
        *o++ = *s++;
    }
    *o = '\0';
    return out;
}

/* The text of the section that starts with the line head (".SS eval"), up to
 * the next .SS or .SH; NULL when the page has none. */
static char *section(const char *head)
{
    char want[80];
    snprintf(want, sizeof want, "\n%s\n", head);
    const char *s = strstr(man, want);
    if (!s)
        return NULL;
    s += strlen(want);
    const char *e = s;
    while (*e && strncmp(e, ".SS ", 4) && strncmp(e, ".SH ", 4))
        e = strchr(e, '\n') ? strchr(e, '\n') + 1 : e + strlen(e);
    return plain(s, e);
}

/* The lines of sec that name options: the synopsis lines ("shockopt SUB ..."
 * when sub is given) or the tags of .TP. */
static char *option_lines(const char *sec, const char *sub)
{
    char *out = calloc(1, strlen(sec) + 2), *o = out, head[80];
    snprintf(head, sizeof head, "shockopt %s", sub ? sub : "");
    int after_tp = 0;
    for (const char *l = sec; *l;) {
        const char *nl = strchr(l, '\n');
        size_t n = nl ? (size_t)(nl - l) : strlen(l);
        if ((sub && !strncmp(l, head, strlen(head))) || (!sub && after_tp))
            o += sprintf(o, "%.*s\n", (int)n, l);
        after_tp = !strncmp(l, ".TP", 3);
        l += n + (nl != NULL);
    }
    return out;
}

typedef struct {
    char name[NAME_LEN]; /* long name; "" for a letter alone */
    char letter;         /* a letter ("\-d"), or the letter paired with name ("\-d, \-\-design") */
} token_t;

/* A long name after its "\-\-" ("no\-psd" is no-psd); returns its end. */
static const char *long_name(const char *q, char name[NAME_LEN])
{
    size_t n = 0;
    while (n + 1 < NAME_LEN && (isalnum((unsigned char)*q) ||
                                (!strncmp(q, "\\-", 2) && isalnum((unsigned char)q[2])))) {
        if (*q == '\\')
            q++;
        name[n++] = *q++;
    }
    name[n] = '\0';
    return q;
}

/* The next option in the roff text base from *s: "\-\-no\-psd", "\-c" or
 * the pair "\-d, \-\-design"; 0 at the end. */
static int next_token(const char *base, const char **s, token_t *t)
{
    for (const char *p = *s; *p; p++) {
        if (strncmp(p, "\\-", 2))
            continue;
        memset(t, 0, sizeof *t);
        if (!strncmp(p + 2, "\\-", 2) && isalnum((unsigned char)p[4])) {
            *s = long_name(p + 4, t->name);
            return 1;
        }
        char prev = p > base ? p[-1] : ' ';
        if (strchr(" [|(,\n", prev) && isalpha((unsigned char)p[2]) &&
            !isalnum((unsigned char)p[3])) {
            t->letter = p[2];
            const char *q = p + 3;
            if (!strncmp(q, ", \\-\\-", 6) && isalnum((unsigned char)q[6]))
                q = long_name(q + 6, t->name);
            *s = q;
            return 1;
        }
    }
    return 0;
}

/* Each option the lines name, resolved against command c (NULL: against
 * every command): a message for one that is not its option, or whose letter
 * differs; marks in named[] the options named. */
static void check_named(const char *what, const char *lines, const cmd_t *c, int *named)
{
    token_t t;
    for (const char *s = lines; next_token(lines, &s, &t);) {
        const opt_t *o = NULL;
        for (int i = 0; !o && i < n_cmds; i++)
            if (!c || &cmds[i] == c)
                o = find_opt(&cmds[i], t.name[0] ? t.name : NULL, t.letter);
        if (!o) {
            char text[2 * NAME_LEN];
            snprintf(text, sizeof text, "%s%.1s%s%s%s", t.letter ? "-" : "", &t.letter,
                     t.letter && t.name[0] ? ", " : "", t.name[0] ? "--" : "", t.name);
            problem("%s names %s, which is no option of %s", what, text,
                    c ? c->name : "any command");
            continue;
        }
        if (t.letter && t.name[0] && o->letter != t.letter)
            problem("%s: -%c, --%s, but --%s is -%c", what, t.letter, t.name, o->name,
                    o->letter ? o->letter : '?');
        if (named && c)
            named[o - c->opt] = 1;
    }
}

/* Every command has a section whose synopsis lists each of its options and
 * names no other; each option is described in the section or under COMMON
 * OPTIONS. */
static void every_option_in_the_man_page(void **state)
{
    (void)state;
    problems = 0;
    assert_true(n_cmds >= 16);
    char *common = section(".SH COMMON OPTIONS");
    assert_non_null(common);
    char *common_tags = option_lines(common, NULL);
    check_named("COMMON OPTIONS", common_tags, NULL, NULL);
    for (int i = 0; i < n_cmds; i++) {
        const cmd_t *c = &cmds[i];
        char head[64];
        snprintf(head, sizeof head, ".SS %s", c->name);
        char *sec = section(head);
        if (!sec) {
            problem("the man page has no section '%s'", head);
            continue;
        }
        char *syn = option_lines(sec, c->name), *tags = option_lines(sec, NULL);
        int in_syn[MAX_OPTS] = {0}, in_tags[MAX_OPTS] = {0}, in_common[MAX_OPTS] = {0};
        check_named(head, syn, c, in_syn);
        check_named(head, tags, c, in_tags);
        token_t t;
        for (const char *s = common_tags; next_token(common_tags, &s, &t);) {
            const opt_t *o = find_opt(c, t.name[0] ? t.name : NULL, t.letter);
            if (o)
                in_common[o - c->opt] = 1;
        }
        for (int k = 0; k < c->n; k++) {
            const opt_t *o = &c->opt[k];
            if (builtin(o->name))
                continue;
            if (!o->alias && !in_syn[k])
                problem("%s: --%s is missing from the synopsis", head, o->name);
            if (!in_tags[k] && !in_common[k])
                problem("%s: --%s is described neither there nor under COMMON OPTIONS", head,
                        o->name);
        }
        free(syn);
        free(tags);
        free(sec);
    }
    assert_int_equal(problems, 0);
    assert_non_null(strstr(common_tags, "\\-h, \\-\\-help"));
    assert_non_null(strstr(common_tags, "\\-V, \\-\\-version"));
    free(common_tags);
    free(common);
}

/* The reverse for the page's command sections: none for a command that
 * does not exist. */
static void no_section_without_a_command(void **state)
{
    (void)state;
    problems = 0;
    for (const char *s = strstr(man, "\n.SS "); s; s = strstr(s + 1, "\n.SS ")) {
        char name[NAME_LEN] = "";
        sscanf(s + 5, "%39s", name);
        int found = 0;
        for (int i = 0; i < n_cmds; i++)
            found |= !strcmp(cmds[i].name, name);
        if (!found)
            problem("the man page has a section for '%s', which is no command", name);
    }
    assert_int_equal(problems, 0);
}

/* -d is --design wherever a command takes -d (fit's -S for --set is gone). */
static void one_meaning_per_letter(void **state)
{
    (void)state;
    problems = 0;
    for (int i = 0; i < n_cmds; i++)
        for (int k = 0; k < cmds[i].n; k++)
            for (int j = 0; cmds[i].opt[k].letter && j < n_cmds; j++) {
                const opt_t *o = find_opt(&cmds[j], NULL, cmds[i].opt[k].letter);
                if (o && strcmp(o->name, cmds[i].opt[k].name))
                    problem("-%c is --%s in %s but --%s in %s", o->letter, cmds[i].opt[k].name,
                            cmds[i].name, o->name, cmds[j].name);
                const opt_t *same = find_opt(&cmds[j], cmds[i].opt[k].name, 0);
                if (same && same->letter != cmds[i].opt[k].letter)
                    problem("--%s is -%c in %s but not in %s", same->name, cmds[i].opt[k].letter,
                            cmds[i].name, cmds[j].name);
            }
    assert_int_equal(problems, 0);
    const cmd_t *fit = NULL;
    for (int i = 0; i < n_cmds; i++)
        fit = strcmp(cmds[i].name, "fit") ? fit : &cmds[i];
    assert_non_null(fit);
    assert_string_equal(find_opt(fit, NULL, 's')->name, "set");
    assert_null(find_opt(fit, NULL, 'S'));
}

/* --help needs no terminal (the TUI's too: it used to exit 2), goes to
 * stdout with exit 0 and lists the options; help SUB is the same text. */
static void help_without_a_terminal(void **state)
{
    (void)state;
    /* `shockopt tui --help | head`, with the status of shockopt itself */
    run_t r = run("--version >/dev/null; (%s tui --help; echo $? > status.txt) | head -3", bin);
    char path[300];
    snprintf(path, sizeof path, "%s/status.txt", dir);
    char *st = slurp(path);
    if (r.status != 0 || strcmp(st, "0\n") ||
        strncmp(r.out, "usage: shockopt tui [-c CASE] [--ascii] [--mono]", 48))
        fail_msg("tui --help | head: exit %s: %s%s", st, r.out, r.err);
    free(st);
    done(&r);
    r = run("tui --help");
    run_t h = run("help tui");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, h.out);
    for (const char *const *o =
             (const char *const[]){"--ascii", "--mono", "--no-mouse", "-c, --case", "-h, --help",
                                   "-V, --version", NULL};
         *o; o++)
        if (!strstr(r.out, *o))
            fail_msg("tui --help lacks %s:\n%s", *o, r.out);
    done(&h);
    done(&r);
    r = run("tui --version");
    assert_int_equal(r.status, 0);
    assert_int_equal(strncmp(r.out, "shockopt ", 9), 0);
    done(&r);
    r = run("tui --bogus"); /* refused before the terminal is looked for */
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "shockopt tui: unrecognized option '--bogus'"));
    assert_non_null(strstr(r.err, "Try 'shockopt tui --help'"));
    done(&r);
}

/* A value outside the declared range is refused naming the range; the
 * letters every command shares work where they did not (-j, -s). */
static void ranges_and_letters(void **state)
{
    (void)state;
    const struct {
        const char *cmd, *want;
    } bad[] = {
        {"optimize --no-psd --threads 2000 --out t",
         "--threads '2000' must be an integer in 0..1024"},
        {"robust -j 1025", "--threads '1025' must be an integer in 0..1024"},
        {"dyno --stroke-mm 300", "--stroke-mm '300' must be a number in (0, 200] mm"},
        {"curves --vmax 0", "--vmax '0' must be a number in (0, 20] m/s"},
        {"compare --measured x.csv --kind spectrum", "--kind 'spectrum' must be force, psd or record"},
        {"fit --direction up", "--direction 'up' must be rebound or compression"},
        {"robust --seed -1", "--seed '-1' must be a non-negative integer"},
        {"psd --loops l.csv", "--loops is not an option of psd; dyno and compare take it"},
        {"curves -j 2", "-j (--threads) is not an option of curves; eval, optimize, enumerate"},
        {"fit -S disc.poisson_ratio=0.29 --direction rebound", "invalid option -- 'S'"},
        {"compare", "--measured FILE is required"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        run_t r = run("%s", bad[i].cmd);
        if (r.status != 2 || !strstr(r.err, bad[i].want) || !strstr(r.err, "Try 'shockopt "))
            fail_msg("%s: exit %d, want '%s' in: %s", bad[i].cmd, r.status, bad[i].want, r.err);
        done(&r);
    }
    /* fit -s is --set now; simulate and case take -s too */
    run_t r = run("fit -s disc.poisson_ratio=0.5 --direction rebound");
    assert_int_equal(r.status, 2);
    assert_non_null(strstr(r.err, "disc.poisson_ratio"));
    done(&r);
    r = run("case show -s damper.gas_pressure_bar=25 | grep -c 'gas_pressure_bar  *25.0 bar'");
    assert_int_equal(r.status, 0);
    done(&r);
}

/* The settings line comes from the table: short letters, unique prefixes
 * and --opt=value give the canonical long names; outputs, the case and the
 * threads are left out. */
static void settings_from_the_table(void **state)
{
    (void)state;
    run_t a = run("curves -d 14 --poi 5 -s damper.gas_pressure_bar=25 -o a.csv && "
                  "grep '^# settings' a.csv"),
          b = run("curves --design=14 --points=5 --set damper.gas_pressure_bar=25 --out b.csv "
                  "-c - < /dev/null 2>/dev/null; %s case default | %s curves --design 14 "
                  "--points 5 --set=damper.gas_pressure_bar=25 -c - > b.csv && grep '^# "
                  "settings' b.csv",
                  bin, bin);
    assert_int_equal(a.status, 0);
    assert_int_equal(b.status, 0);
    assert_string_equal(a.out,
                        "# settings: --design=14 --points=5 --set=damper.gas_pressure_bar=25\n");
    assert_string_equal(a.out, b.out);
    done(&a);
    done(&b);
    run_t r = run("robust -d 19 --samples 16 -j 2 --csv --seed 4 | grep '^# settings'");
    assert_string_equal(r.out, "# settings: --design=19 --samples=16 --csv --seed=4\n");
    done(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_option_in_the_man_page),
        cmocka_unit_test(no_section_without_a_command),
        cmocka_unit_test(one_meaning_per_letter),
        cmocka_unit_test(help_without_a_terminal),
        cmocka_unit_test(ranges_and_letters),
        cmocka_unit_test(settings_from_the_table),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
