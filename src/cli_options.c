/* cli_options — the option table: the declarations several commands share,
 * reading a command's list, its check (one meaning per letter) and the
 * --help text made from it.  Measured against git's parse-options: typed
 * declarations with their help, per-command lists, the table checked at
 * every parse (git's parse_options_check), the usage generated from it. */
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "opt_limits.h"

/* ------------------------------------------------ the common declarations */

/* --set GROUP.KEY=VALUE or a top-level KEY=VALUE: the syntax (the key and
 * value are the loader's). */
static int set_syntax(const char *arg, char *msg, size_t len)
{
    const char *eq = strchr(arg, '=');
    if (eq && eq != arg && eq[1])
        return 0;
    snprintf(msg, len,
             "--set '%s': expected GROUP.KEY=VALUE, e.g. --set damper.gas_pressure_bar=25", arg);
    return -1;
}

const cli_option_t cli_opt_case = {
    .type = CLI_STRING,
    .letter = 'c',
    .name = "case",
    .argh = "CASE",
    .help = "case file (default: the built-in paper case; - reads standard input)",
    .flags = CLI_F_NO_SETTING};
const cli_option_t cli_opt_design = {
    .type = CLI_STRING,
    .letter = 'd',
    .name = "design",
    .argh = "D",
    .help =
        "six 1-based level numbers as in eq. 15 (3,7,3,4,1,8 or \"3 7 3 4 1 8\") or the name of a "
        "design in the case, e.g. 19 (default: the case's reference_design)"};
const cli_option_t cli_opt_values = {
    .type = CLI_STRING,
    .letter = 'v',
    .name = "values",
    .argh = "K=V,...",
    .help = "physical values on top of the design: h_c, h_r (mm), n_c, n_r (discs), s_F, s_x, e.g. "
            "h_c=0.2,n_c=7"};
const cli_option_t cli_opt_set = {
    .type = CLI_STRING,
    .letter = 's',
    .name = "set",
    .argh = "K=V",
    .help =
        "change one case value (GROUP.KEY=VALUE) in the file's units, checked as the file is, e.g. "
        "--set damper.gas_pressure_bar=25 (repeatable)",
    .max = CLI_MAX_LIST,
    .check = set_syntax};
const cli_option_t cli_opt_out = {.type = CLI_STRING,
                                  .letter = 'o',
                                  .name = "out",
                                  .argh = "FILE",
                                  .help = "write to FILE instead of standard output",
                                  .flags = CLI_F_NO_SETTING};
const cli_option_t cli_opt_loops = {.type = CLI_STRING,
                                    .name = "loops",
                                    .argh = "FILE",
                                    .help = "also write the force-displacement loops there (CSV)",
                                    .flags = CLI_F_NO_SETTING};
/* The range is the optimizer's (opt_limits.h): one thread limit. */
const cli_option_t cli_opt_threads = {
    .type = CLI_INT,
    .letter = 'j',
    .name = "threads",
    .argh = "N",
    .help = "worker threads (0: all cores); the results do not depend "
            "on N",
    .flags = CLI_F_NO_SETTING,
    .i = {OPT_MIN_THREADS, OPT_MAX_THREADS}};
const cli_option_t cli_opt_seed = {
    .type = CLI_INT, .name = "seed", .argh = "S", .help = "random seed", .i = {0, CLI_NO_LIMIT}};
const cli_option_t cli_opt_no_psd = {
    .type = CLI_FLAG,
    .name = "no-psd",
    .help = "skip eps_PSD (the rig simulations): the quasi-static part only, fast"};
/* optimize and enumerate: each use says what races (its own help) */
const cli_option_t cli_opt_race = {.type = CLI_FLAG, .name = "race", .help = "race on the rig"};
const cli_option_t cli_opt_csv = {.type = CLI_FLAG, .name = "csv", .help = "the results as CSV"};
const cli_option_t cli_opt_quiet = {.type = CLI_FLAG,
                                    .letter = 'q',
                                    .name = "quiet",
                                    .help = "no progress on stderr (errors still)",
                                    .flags = CLI_F_NO_SETTING};
const cli_option_t cli_opt_samples = {.type = CLI_INT,
                                      .name = "samples",
                                      .argh = "N",
                                      .help = "Monte Carlo samples",
                                      .i = {16, 100000000}};
const cli_option_t cli_opt_force = {.type = CLI_FLAG,
                                    .name = "force",
                                    .help = "replace the results of an earlier run in DIR",
                                    .flags = CLI_F_NO_SETTING};
const cli_option_t cli_opt_columns = {
    .type = CLI_STRING,
    .name = "columns",
    .argh = "MAP",
    .help =
        "the measured file's columns by header name, e.g. v=speed,F=load (f=, dB= for a spectrum)"};
const cli_option_t cli_opt_units = {
    .type = CLI_STRING,
    .name = "units",
    .argh = "MAP",
    .help = "the measured file's units where its header names none, e.g. v=in/s,F=lbf (v: m/s, "
            "mm/s, cm/s, in/s, ft/s; F: N, kN, daN, kgf, lbf)"};
const cli_option_t cli_opt_decimal_comma = {.type = CLI_FLAG,
                                            .name = "decimal-comma",
                                            .help =
                                                "the file separates its fields with ';' and has "
                                                "',' as the decimal point (a file whose first "
                                                "line has a ';' is read that way without it)"};
const cli_option_t cli_opt_ascii = {
    .type = CLI_FLAG,
    .name = "ascii",
    .help = "7-bit characters, one glyph per series (the default in a non-UTF-8 locale; otherwise "
            "braille dots for lines)"};

const cli_option_t cli_opt_json = {.type = CLI_FLAG, .name = "json", .help = "the results as JSON"};
const cli_option_t cli_opt_detach = {
    .type = CLI_FLAG,
    .name = "detach",
    .help = "run in the background, in a process of its own that outlives the terminal (no "
            "SIGHUP; its output appended to DIR/run.log): print DIR and return once it started; "
            "without --out DIR a new directory in the runs folder (shockopt runs lists it)",
    .flags = CLI_F_NO_SETTING};
const cli_option_t cli_opt_runs_dir = {
    .type = CLI_STRING,
    .name = "runs-dir",
    .argh = "DIR",
    .help = "the runs folder (default $SHOCKOPT_RUNS_DIR, else $XDG_STATE_HOME/shockopt/runs, "
            "else ~/.local/state/shockopt/runs)",
    .flags = CLI_F_NO_SETTING};

/* A front written by optimize, enumerate or the TUI (plot, doubt). */
const cli_option_t cli_opt_front = {.type = CLI_STRING,
                                    .name = "front",
                                    .argh = "FILE",
                                    .help = "a pareto.csv",
                                    .flags = CLI_F_FILE_IN};

/* Every command takes these two (declared here only: no command lists them). */
static const cli_option_t opt_help = {
    .type = CLI_FLAG, .letter = 'h', .name = "help", .help = "this text"};
static const cli_option_t opt_version = {
    .type = CLI_FLAG, .letter = 'V', .name = "version", .help = "the program's version"};
static const cli_use_t builtin_uses[CLI_NBUILTIN] = {{.opt = &opt_help}, {.opt = &opt_version}};

/* ------------------------------------------------ the table and its check */

int cli_option_count(const cli_command_t *cmd)
{
    int n = 0;
    while (cmd->options && cmd->options[n].opt)
        n++;
    return n;
}

const cli_use_t *cli_option_at(const cli_command_t *cmd, int k)
{
    int n = cli_option_count(cmd);
    return k < n ? &cmd->options[k] : &builtin_uses[k - n];
}

/* The use of cmd with the long name (exact), or NULL. */
const cli_use_t *cli_option_named(const cli_command_t *cmd, const char *name, size_t len)
{
    int n = cli_option_count(cmd);
    for (int k = 0; k < n + CLI_NBUILTIN; k++) {
        const cli_use_t *u = cli_option_at(cmd, k);
        if (strlen(u->opt->name) == len && !strncmp(u->opt->name, name, len))
            return u;
    }
    return NULL;
}

const cli_use_t *cli_option_lettered(const cli_command_t *cmd, int letter)
{
    int n = cli_option_count(cmd);
    for (int k = 0; letter && k < n + CLI_NBUILTIN; k++)
        if (cli_option_at(cmd, k)->opt->letter == letter)
            return cli_option_at(cmd, k);
    return NULL;
}

const cli_command_t *cli_command_named(const char *name)
{
    for (const cli_command_t *const *c = cli_commands; *c; c++)
        if (!strcmp(name, (*c)->name))
            return *c;
    return NULL;
}

int cli_use_max(const cli_use_t *u)
{
    return u->max ? u->max : u->opt->max;
}

void cli_use_limits(const cli_use_t *u, long *lo, long *hi)
{
    *lo = u->lo || u->hi ? u->lo : u->opt->i.lo;
    *hi = u->lo || u->hi ? u->hi : u->opt->i.hi;
}

/* "a, b or c" from a NULL-terminated list. */
void cli_words(const char *const *w, const char *sep, const char *last, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; w[i] && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s", i == 0 ? "" : w[i + 1] ? sep : last, w[i]);
}

const char *const *cli_use_words(const cli_use_t *u)
{
    return u->words ? u->words : u->opt->words;
}

/* The argument's name in help and usage: the command's, the declaration's,
 * or a choice's words ("force|psd"). */
const char *cli_use_argh(const cli_use_t *u, char *buf, size_t len)
{
    if (u->opt->type == CLI_CHOICE) {
        cli_words(cli_use_words(u), "|", "|", buf, len);
        return buf;
    }
    return u->argh ? u->argh : u->opt->argh;
}

/* The allowed range as help and messages print it ("" when there is none):
 * "3..100001", "(0, 20] m/s". */
const char *cli_use_range(const cli_use_t *u, char *buf, size_t len)
{
    const cli_option_t *o = u->opt;
    long lo, hi;
    cli_use_limits(u, &lo, &hi);
    buf[0] = '\0';
    if (o->type == CLI_INT && hi != CLI_NO_LIMIT)
        snprintf(buf, len, "%ld..%ld", lo, hi);
    else if (o->type == CLI_NUMBER)
        snprintf(buf, len, "%c%g, %g]%s%s", o->flags & CLI_F_OPEN_LO ? '(' : '[', o->d.lo, o->d.hi,
                 o->d.unit ? " " : "", o->d.unit ? o->d.unit : "");
    return buf;
}

bool cli_takes_arg(const cli_option_t *o)
{
    return o->type != CLI_FLAG && o->type != CLI_ALIAS;
}

/* Whether a use's narrower words are the declaration's first ones. */
static bool words_prefix(const cli_use_t *u)
{
    if (!u->words)
        return true;
    int i = 0;
    for (; u->words[i]; i++)
        if (!u->opt->words[i] || strcmp(u->words[i], u->opt->words[i]))
            return false;
    return i > 0;
}

/* Whether the field u stores into has a size its type can fill (FLAG: a
 * bool or an int; INT: an int or a long; STRING given more than once: a
 * cli_list_t). */
static bool size_ok(const cli_use_t *u)
{
    const cli_option_t *o = u->opt;
    switch (o->type) {
    case CLI_FLAG:
        return u->size == sizeof(bool) || u->size == sizeof(int);
    case CLI_STRING:
        return u->size == (cli_use_max(u) > 1 ? sizeof(cli_list_t) : sizeof(const char *));
    case CLI_INT:
        return u->size == sizeof(int) || u->size == sizeof(long);
    case CLI_NUMBER:
        return u->size == sizeof(double);
    case CLI_CHOICE:
        return u->size == sizeof(int) && o->words && o->words[0] && words_prefix(u);
    case CLI_ALIAS:
        return u->size == 0 && o->alias_of;
    default:
        return false;
    }
}

/* One use against every use of every command: a letter and a long name
 * each belong to one declaration. */
static const char *clash(const cli_use_t *u)
{
    for (const cli_command_t *const *c = cli_commands; *c; c++) {
        int n = cli_option_count(*c);
        for (int k = 0; k < n + CLI_NBUILTIN; k++) {
            const cli_option_t *o = cli_option_at(*c, k)->opt;
            if (o == u->opt)
                continue;
            if (!strcmp(o->name, u->opt->name))
                return "its long name is declared twice";
            if (o->letter && o->letter == u->opt->letter)
                return "its letter has another meaning in another command";
        }
    }
    return NULL;
}

/* git's parse_options_check: a table that would parse wrongly is refused
 * before any option is read (a programming error, exit 1). */
int cli_options_check(const cli_command_t *cmd)
{
    int n = cli_option_count(cmd);
    if (n > CLI_MAX_OPTIONS) {
        cli_error(cmd->name, "internal error: more than %d options", CLI_MAX_OPTIONS);
        return EXIT_RUN;
    }
    for (int k = 0; k < n; k++) {
        const cli_use_t *u = &cmd->options[k];
        const char *why = !size_ok(u) ? "its type does not fit the field it is stored in" : NULL;
        for (int j = 0; !why && j < k; j++)
            if (!strcmp(cmd->options[j].opt->name, u->opt->name))
                why = "the command lists it twice";
        if (!why && u->opt->type == CLI_ALIAS)
            why = cli_option_named(cmd, u->opt->alias_of, strlen(u->opt->alias_of))
                      ? NULL
                      : "no such option";
        if (!why)
            why = clash(u);
        if (why) {
            cli_error(cmd->name, "internal error: option --%s: %s", u->opt->name, why);
            return EXIT_RUN;
        }
    }
    return EXIT_OK;
}

/* ------------------------------------------------ --help */

enum { HELP_WIDTH = 79, HELP_COLUMN_MAX = 30 };

/* Words of text from column col, wrapped at HELP_WIDTH with the next lines
 * indented by indent; returns the column reached. */
static int put_words(FILE *f, const char *text, int col, int indent, const char *breaks)
{
    for (const char *s = text; *s;) {
        int w = (int)strcspn(s, breaks);
        if (col != indent && col + 1 + w > HELP_WIDTH)
            col = fprintf(f, "\n%*s", indent, "") - 1;
        else if (col != indent)
            col += fprintf(f, " ");
        col += fprintf(f, "%.*s", w, s);
        s += w;
        s += strspn(s, breaks);
    }
    return col;
}

/* The usage line's item of u: "[-c CASE]", "[-s K=V]...", "--measured FILE". */
static void usage_item(const cli_use_t *u, char *buf, size_t len)
{
    char a[256], tok[96];
    const char *argh = cli_takes_arg(u->opt) ? cli_use_argh(u, a, sizeof a) : NULL;
    bool req = (u->flags | u->opt->flags) & CLI_F_REQUIRED;
    if (u->opt->letter)
        snprintf(tok, sizeof tok, "-%c", u->opt->letter);
    else
        snprintf(tok, sizeof tok, "--%s", u->opt->name);
    snprintf(buf, len, "%s%s%s%s%s%s", req ? "" : "[", tok, argh ? " " : "", argh ? argh : "",
             req ? "" : "]", cli_use_max(u) > 1 ? "..." : "");
}

/* "usage: shockopt SUB OPERANDS [-c CASE] ..." wrapped under the command,
 * then the further forms. */
static void put_usage(FILE *f, const cli_command_t *cmd)
{
    int col = fprintf(f, "usage: shockopt %s", cmd->name), indent = col + 1;
    if (cmd->operands)
        col += fprintf(f, " %s", cmd->operands);
    for (int k = 0, n = cli_option_count(cmd); k < n; k++) {
        char item[400];
        if (cmd->options[k].opt->type == CLI_ALIAS)
            continue;
        usage_item(&cmd->options[k], item, sizeof item);
        col = put_words(f, item, col, indent, "\n");
    }
    fputc('\n', f);
    for (const char *const *form = cmd->forms; form && *form; form++)
        fprintf(f, "   or: shockopt %s %s\n", cmd->name, *form);
}

/* "  -c, --case CASE" or "      --vmax V" (an alias: its option's argument). */
static int option_column(const cli_command_t *cmd, const cli_use_t *u, char *buf, size_t len)
{
    const cli_option_t *o = u->opt;
    const cli_use_t *to =
        o->type == CLI_ALIAS ? cli_option_named(cmd, o->alias_of, strlen(o->alias_of)) : u;
    char a[256];
    const char *argh = cli_takes_arg(to->opt) ? cli_use_argh(to, a, sizeof a) : NULL;
    return snprintf(buf, len, "  %c%c%s--%s%s%s", o->letter ? '-' : ' ',
                    o->letter ? o->letter : ' ', o->letter ? ", " : "  ", o->name, argh ? " " : "",
                    argh ? argh : "");
}

/* The help of u: the command's words or the declaration's, and the range. */
static void option_help(const cli_use_t *u, char *buf, size_t len)
{
    char range[128];
    if (u->opt->type == CLI_ALIAS) {
        snprintf(buf, len, "the same as --%s", u->opt->alias_of);
        return;
    }
    cli_use_range(u, range, sizeof range);
    snprintf(buf, len, "%s%s%s", u->help ? u->help : u->opt->help, range[0] ? "; allowed " : "",
             range);
}

void cli_help(FILE *f, const cli_command_t *cmd)
{
    int n = cli_option_count(cmd), width = 0;
    char col[200], help[1200];
    put_usage(f, cmd);
    if (cmd->about)
        fprintf(f, "\n%s%s", cmd->about, cmd->about[strlen(cmd->about) - 1] == '\n' ? "" : "\n");
    for (int k = 0; k < n + CLI_NBUILTIN; k++) {
        int w = option_column(cmd, cli_option_at(cmd, k), col, sizeof col) + 2;
        if (w > width && w <= HELP_COLUMN_MAX)
            width = w;
    }
    fputc('\n', f);
    for (int k = 0; k < n + CLI_NBUILTIN; k++) {
        const cli_use_t *u = cli_option_at(cmd, k);
        int c = option_column(cmd, u, col, sizeof col);
        fputs(col, f);
        if (c + 2 > width) /* a long one: its help on the next line */
            c = fprintf(f, "\n") - 1;
        fprintf(f, "%*s", width - c, "");
        option_help(u, help, sizeof help);
        put_words(f, help, width, width, " ");
        fputc('\n', f);
    }
    if (cmd->notes)
        fprintf(f, "\n%s%s", cmd->notes, cmd->notes[strlen(cmd->notes) - 1] == '\n' ? "" : "\n");
}
