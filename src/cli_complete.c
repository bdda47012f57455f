/* cli_complete — candidates for the shell's completion (cli_complete.h). */
#include "cli_complete.h"

#include <ctype.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "cli.h"
#include "cli_options.h"

static bool starts_with(const char *s, const char *prefix)
{
    return !strncmp(s, prefix, strlen(prefix));
}

static void put(FILE *out, const char *cur, const char *cand)
{
    if (starts_with(cand, cur))
        fprintf(out, "%s\n", cand);
}

/* The option a word names: "--set", "-s"; NULL for anything else. */
static const cli_use_t *option_of(const cli_command_t *cmd, const char *w)
{
    if (w[0] != '-' || !w[1])
        return NULL;
    if (w[1] == '-') {
        size_t len = strcspn(w + 2, "=");
        return cli_option_named(cmd, w + 2, len);
    }
    return w[2] ? NULL : cli_option_lettered(cmd, w[1]); /* -s4 and bundles: not a word of
                                                          * their own */
}

/* The option an alias stands for, or the option itself. */
static const cli_option_t *resolved(const cli_command_t *cmd, const cli_option_t *o)
{
    if (o->type == CLI_ALIAS && o->alias_of) {
        const cli_use_t *u = cli_option_named(cmd, o->alias_of, strlen(o->alias_of));
        if (u)
            return u->opt;
    }
    return o;
}

static void commands(FILE *out, const char *cur)
{
    for (const cli_command_t *const *c = cli_commands; *c; c++)
        put(out, cur, (*c)->name);
    put(out, cur, "help");
}

static void options(FILE *out, const cli_command_t *cmd, const char *cur)
{
    int n = cli_option_count(cmd) + CLI_NBUILTIN;
    char buf[128];
    for (int k = 0; k < n; k++) {
        const cli_option_t *o = cli_option_at(cmd, k)->opt;
        snprintf(buf, sizeof buf, "--%s", o->name);
        put(out, cur, buf);
    }
}

/* GROUP.KEY= for every key --set takes (the schema's scalar fields). */
static void set_keys(FILE *out, const char *cur)
{
    if (strchr(cur, '=')) /* the value: the key's own business */
        return;
    char buf[400];
    for (int k = 0; k < case_io_field_count(); k++) {
        case_field_info_t fi;
        if (case_io_field_info(k, &fi) != SO_OK)
            continue;
        snprintf(buf, sizeof buf, "%s%s%s=", fi.group, fi.group[0] ? "." : "", fi.key);
        put(out, cur, buf);
    }
}

/* The case the words name (-c FILE / --case FILE), else the built-in one;
 * a case that does not load has no names to offer (no message: the shell's
 * line is no place for one). */
static void design_names(FILE *out, int n, char **words, const char *cur)
{
    const char *path = NULL;
    for (int i = 1; i + 1 < n - 1; i++) /* the words before the one completed */
        if (!strcmp(words[i], "-c") || !strcmp(words[i], "--case"))
            path = words[i + 1];
    for (int i = 1; i < n - 1; i++)
        if (starts_with(words[i], "--case="))
            path = words[i] + strlen("--case=");
    if (path && !strcmp(path, "-"))
        return;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (c && case_io_load(path, c, &e) == SO_OK)
        for (int k = 0; k < c->n_designs; k++)
            put(out, cur, c->design[k].name);
    free(c);
}

/* The words an operand may be ("check FILE | show [FILE]" -> check, show;
 * "curves|psd" -> curves, psd; "[list] [DIR...]" -> list): the first word of
 * each alternative when it is a lower-case word, not a placeholder. */
static void operand_words(FILE *out, const char *spec, const char *cur)
{
    if (!spec)
        return;
    const char *s = spec;
    while (*s) {
        s += strspn(s, " |[");
        size_t len = strcspn(s, " |[]");
        char word[64];
        bool lower = len > 0 && len < sizeof word && islower((unsigned char)s[0]);
        for (size_t i = 0; lower && i < len; i++)
            lower = islower((unsigned char)s[i]) || s[i] == '-';
        if (lower) {
            memcpy(word, s, len);
            word[len] = '\0';
            put(out, cur, word);
        }
        s += strcspn(s, "|"); /* the rest of this alternative is its operands */
    }
}

/* Whether an operand is given among words[1 .. n-2] (options and their
 * arguments aside). */
static bool has_operand(const cli_command_t *cmd, int n, char **words)
{
    for (int i = 1; i < n - 1; i++) {
        const cli_use_t *u = option_of(cmd, words[i]);
        if (u) {
            if (cli_takes_arg(resolved(cmd, u->opt)) && !strchr(words[i], '='))
                i++;
        } else if (words[i][0] != '-') {
            return true;
        }
    }
    return false;
}

/* The argument of option o (the previous word): its choices, the case's keys
 * or designs; nothing (file names) for the rest. */
static void argument(FILE *out, const cli_use_t *u, const cli_option_t *o, int n, char **words,
                     const char *cur)
{
    if (o->type == CLI_CHOICE && o->words) {
        for (const char *const *w = o == u->opt ? cli_use_words(u) : o->words; *w; w++)
            put(out, cur, *w);
    } else if (o == &cli_opt_set) {
        set_keys(out, cur);
    } else if (o == &cli_opt_design) {
        design_names(out, n, words, cur);
    }
}

int cli_complete(FILE *out, int n, char **words)
{
    if (n < 1)
        return EXIT_OK;
    const char *cur = words[n - 1];
    if (n == 1) {
        if (cur[0] == '-') {
            put(out, cur, "--help");
            put(out, cur, "--version");
        } else {
            commands(out, cur);
        }
        return EXIT_OK;
    }
    if (!strcmp(words[0], "help")) {
        if (n == 2)
            commands(out, cur);
        return EXIT_OK;
    }
    const cli_command_t *cmd = cli_command_named(words[0]);
    if (!cmd)
        return EXIT_OK;
    const cli_use_t *prev = n >= 3 ? option_of(cmd, words[n - 2]) : NULL;
    if (prev && !strchr(words[n - 2], '=')) {
        const cli_option_t *o = resolved(cmd, prev->opt);
        if (cli_takes_arg(o)) {
            argument(out, prev, o, n, words, cur);
            return EXIT_OK;
        }
    }
    if (cur[0] == '-') {
        options(out, cmd, cur);
    } else if (!has_operand(cmd, n, words)) {
        operand_words(out, cmd->operands, cur);
        for (const char *const *f = cmd->forms; f && *f; f++)
            operand_words(out, *f, cur);
    }
    return EXIT_OK;
}
