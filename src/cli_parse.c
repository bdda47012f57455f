/* cli_parse — a command line read by its command's option table
 * (cli_options.h): the program's only getopt_long, the values checked
 * against their declared type and range, and the '# settings:' line. */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "build_id.h"
#include "cli.h"

/* getopt_long's tables of one command: its options, then the two every
 * command takes (help, version).  getopt answers a long option with
 * VAL_BASE + its index. */
enum { VAL_BASE = 256 };
typedef struct {
    struct option longopts[CLI_MAX_OPTIONS + CLI_NBUILTIN + 1];
    char shortopts[3 * (CLI_MAX_OPTIONS + CLI_NBUILTIN) + 1];
    int n; /* options in longopts */
} getopt_tables_t;

static int build_tables(const cli_command_t *cmd, getopt_tables_t *t)
{
    int rc = cli_options_check(cmd);
    if (rc)
        return rc;
    int n = cli_option_count(cmd), m = 0;
    size_t s = 0;
    t->n = n + CLI_NBUILTIN;
    for (int k = 0; k < t->n; k++) {
        const cli_use_t *u = cli_option_at(cmd, k);
        const cli_option_t *o = u->opt;
        int target = k;
        if (o->type == CLI_ALIAS)
            target = (int)(cli_option_named(cmd, o->alias_of, strlen(o->alias_of)) - cmd->options);
        const cli_option_t *to = cli_option_at(cmd, target)->opt;
        t->longopts[m++] = (struct option){
            o->name, cli_takes_arg(to) ? required_argument : no_argument, NULL, VAL_BASE + target};
        if (o->letter) {
            t->shortopts[s++] = (char)o->letter;
            if (cli_takes_arg(o))
                t->shortopts[s++] = ':';
        }
    }
    t->longopts[m] = (struct option){NULL, 0, NULL, 0};
    t->shortopts[s] = '\0';
    return EXIT_OK;
}

/* The use getopt_long answered with ch (a letter or VAL_BASE + index). */
static int getopt_index(const cli_command_t *cmd, const getopt_tables_t *t, int ch)
{
    if (ch >= VAL_BASE && ch < VAL_BASE + t->n)
        return ch - VAL_BASE;
    for (int k = 0; ch > 0 && ch < VAL_BASE && k < t->n; k++)
        if (cli_option_at(cmd, k)->opt->letter == ch)
            return k;
    return -1;
}

/* ------------------------------------------------ values */

/* What a value of u must be, for its error message. */
static void must_be(const cli_use_t *u, bool syntax, char *buf, size_t len)
{
    const cli_option_t *o = u->opt;
    long lo, hi;
    char range[128];
    cli_use_limits(u, &lo, &hi);
    cli_use_range(u, range, sizeof range);
    if (o->type == CLI_CHOICE)
        cli_words(cli_use_words(u), ", ", " or ", buf, len);
    else if (o->type == CLI_NUMBER)
        snprintf(buf, len, "a number in %s", range);
    else if (hi == CLI_NO_LIMIT && lo > 0)
        snprintf(buf, len, "an integer >= %ld", lo);
    else if (hi == CLI_NO_LIMIT || (syntax && (o->flags & CLI_F_TWO_STEP)))
        snprintf(buf, len, "%s", lo >= 0 ? "a non-negative integer" : "an integer");
    else
        snprintf(buf, len, "%s%s", o->flags & CLI_F_TWO_STEP ? "in " : "an integer in ", range);
}

static int value_error(const char *sub, const cli_use_t *u, const char *arg, bool syntax)
{
    char what[256];
    must_be(u, syntax, what, sizeof what);
    return cli_usage_error(sub, "--%s '%s' must be %s", u->opt->name, arg, what);
}

static int store_int(const char *sub, const cli_use_t *u, const char *arg, void *dst)
{
    long lo, hi;
    char *end;
    cli_use_limits(u, &lo, &hi);
    errno = 0;
    long v = strtol(arg, &end, 10);
    if (end == arg || *end || errno == ERANGE)
        return value_error(sub, u, arg, true);
    if (v < lo || v > hi || (u->size == sizeof(int) && (v < INT_MIN || v > INT_MAX)))
        return value_error(sub, u, arg, false);
    if (u->size == sizeof(long))
        *(long *)dst = v;
    else
        *(int *)dst = (int)v;
    return EXIT_OK;
}

static int store_number(const char *sub, const cli_use_t *u, const char *arg, double *dst)
{
    const cli_option_t *o = u->opt;
    char *end;
    double v = strtod(arg, &end);
    if (end == arg || *end || !isfinite(v))
        return value_error(sub, u, arg, true);
    if (!((o->flags & CLI_F_OPEN_LO) ? v > o->d.lo : v >= o->d.lo) || !(v <= o->d.hi))
        return value_error(sub, u, arg, false);
    *dst = v * (o->d.scale ? o->d.scale : 1.0);
    return EXIT_OK;
}

int cli_file_in_dash(const char *sub, const char *what)
{
    return cli_usage_error(sub,
                           "%s -: standard input is not read here: give a file name "
                           "(save the data to a file first)",
                           what);
}

static int store_string(const char *sub, const cli_use_t *u, const char *arg, void *dst)
{
    char msg[512];
    if (u->opt->check && u->opt->check(arg, msg, sizeof msg))
        return cli_usage_error(sub, "%s", msg);
    if ((u->opt->flags & CLI_F_FILE_IN) && !strcmp(arg, "-")) {
        char what[80];
        snprintf(what, sizeof what, "--%s", u->opt->name);
        return cli_file_in_dash(sub, what);
    }
    if (cli_use_max(u) <= 1) {
        *(const char **)dst = arg;
        return EXIT_OK;
    }
    cli_list_t *l = dst;
    if (l->n >= cli_use_max(u) || l->n >= CLI_MAX_LIST)
        return cli_usage_error(sub, "at most %d --%s options", cli_use_max(u), u->opt->name);
    l->item[l->n++] = arg;
    return EXIT_OK;
}

static int store(const char *sub, const cli_use_t *u, const char *arg, void *args)
{
    void *dst = (char *)args + u->offset;
    switch (u->opt->type) {
    case CLI_FLAG:
        if (u->size == sizeof(bool))
            *(bool *)dst = true;
        else
            *(int *)dst = 1;
        return EXIT_OK;
    case CLI_STRING:
        return store_string(sub, u, arg, dst);
    case CLI_INT:
        return store_int(sub, u, arg, dst);
    case CLI_NUMBER:
        return store_number(sub, u, arg, dst);
    case CLI_CHOICE:
        for (int i = 0; cli_use_words(u)[i]; i++)
            if (!strcmp(arg, cli_use_words(u)[i])) {
                *(int *)dst = i;
                return EXIT_OK;
            }
        return value_error(sub, u, arg, true);
    default:
        return EXIT_OK;
    }
}

/* ------------------------------------------------ parsing */

/* After getopt_long's message for an option this command lacks: when
 * another command has it, say so ("--loops is not an option of psd; dyno
 * takes it"). */
static void hint_elsewhere(const cli_command_t *cmd, int argc, char **argv)
{
    const char *arg = optind >= 1 && optind <= argc ? argv[optind - 1] : "";
    size_t len = 0;
    int letter = 0;
    if (optopt == 0 && !strncmp(arg, "--", 2)) {
        arg += 2;
        len = strcspn(arg, "=");
    } else if (optopt > 0 && optopt < VAL_BASE && isalpha(optopt)) {
        letter = optopt;
    }
    const char *who[64] = {0}; /* the commands that take it, NULL-terminated */
    const char *name = NULL;
    int n_who = 0;
    for (const cli_command_t *const *c = cli_commands; *c && (len || letter); c++) {
        int n = cli_option_count(*c);
        for (int k = 0; k < n; k++) {
            const cli_option_t *o = (*c)->options[k].opt;
            if (letter ? o->letter != letter
                       : strlen(o->name) != len || strncmp(o->name, arg, len) != 0)
                continue;
            if (*c == cmd)
                return; /* its own option: getopt's message was another one */
            name = o->name;
            if (n_who < (int)(sizeof who / sizeof *who) - 1)
                who[n_who++] = (*c)->name;
        }
    }
    if (!name)
        return;
    char opt[80];
    if (letter)
        snprintf(opt, sizeof opt, "-%c (--%s)", letter, name);
    else
        snprintf(opt, sizeof opt, "--%s", name);
    char names[512];
    cli_words(who, ", ", " and ", names, sizeof names);
    cli_error(cmd->name, "%s is not an option of %s; %s take%s it", opt, cmd->name, names,
              n_who == 1 ? "s" : "");
}

/* After the options: the required ones, and operands where none are taken. */
static int check_given(const cli_command_t *cmd, const bool *seen, int argc, char **argv)
{
    if (!cmd->operands && optind < argc)
        return cli_usage_error(cmd->name, "unexpected argument '%s'", argv[optind]);
    int n = cli_option_count(cmd);
    for (int k = 0; k < n; k++) {
        const cli_use_t *u = &cmd->options[k];
        if (((u->flags | u->opt->flags) & CLI_F_REQUIRED) && !seen[k])
            return cli_usage_error(cmd->name, "--%s %s is required", u->opt->name,
                                   cli_use_argh(u, (char[256]){0}, 256));
    }
    return EXIT_OK;
}

int cli_parse(const cli_command_t *cmd, int argc, char **argv, void *args, int *first)
{
    getopt_tables_t t;
    bool seen[CLI_MAX_OPTIONS + CLI_NBUILTIN] = {false};
    int rc = build_tables(cmd, &t), ch, n = cli_option_count(cmd);
    if (rc)
        return rc;
    opterr = 1; /* getopt's own words for an unknown option, after "shockopt SUB: " */
    optind = 0; /* glibc: start afresh */
    while ((ch = getopt_long(argc, argv, t.shortopts, t.longopts, NULL)) != -1) {
        int k = getopt_index(cmd, &t, ch);
        if (k < 0) {
            hint_elsewhere(cmd, argc, argv);
            return cli_usage_error(cmd->name, NULL);
        }
        if (k == n) {
            cli_help(stdout, cmd);
            return CLI_DONE;
        }
        if (k == n + 1) {
            cli_version(stdout);
            return CLI_DONE;
        }
        seen[k] = true;
        if ((rc = store(cmd->name, &cmd->options[k], optarg, args)))
            return rc;
    }
    if ((rc = check_given(cmd, seen, argc, argv)))
        return rc;
    if (first)
        *first = optind;
    return EXIT_OK;
}

/* ------------------------------------------------ the settings line */

void cli_settings(const cli_command_t *cmd, int argc, char **argv, char *buf, size_t len)
{
    getopt_tables_t t;
    size_t n = 0;
    buf[0] = '\0';
    if (build_tables(cmd, &t))
        return;
    int ch, saved = opterr, nu = cli_option_count(cmd);
    opterr = 0; /* the command has parsed (and reported) this line already */
    optind = 0;
    while ((ch = getopt_long(argc, argv, t.shortopts, t.longopts, NULL)) != -1) {
        int k = getopt_index(cmd, &t, ch);
        if (k < 0 || k >= nu || (cmd->options[k].opt->flags & CLI_F_NO_SETTING) || n >= len)
            continue;
        n += (size_t)snprintf(buf + n, len - n, "%s--%s%s%s", n ? " " : "",
                              cmd->options[k].opt->name, optarg ? "=" : "", optarg ? optarg : "");
    }
    for (int i = optind; i < argc && n < len; i++) /* operands (input files) */
        n += (size_t)snprintf(buf + n, len - n, "%s%s", n ? " " : "", argv[i]);
    opterr = saved;
    optind = 1;
}

void cli_version(FILE *f)
{
    fprintf(f, "shockopt %s (build %s)\n", SHOCKOPT_VERSION, SHOCKOPT_BUILD_ID);
}
