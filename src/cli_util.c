/* cli_util — what every subcommand shares: the message prefix, checked
 * output, number printing, the case with --set overrides, design names and
 * measured tables read by column name. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "case_io.h"
#include "cli.h"
#include "csv.h"
#include "damper_problem.h"
#include "infile.h"
#include "units.h"

void cli_error(const char *sub, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, sub ? "shockopt %s: " : "shockopt: ", sub);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_usage_error(const char *sub, const char *fmt, ...)
{
    if (fmt) {
        va_list ap;
        va_start(ap, fmt);
        fprintf(stderr, "shockopt %s: ", sub);
        vfprintf(stderr, fmt, ap);
        fputc('\n', stderr);
        va_end(ap);
    }
    fprintf(stderr, "Try 'shockopt %s --help'\n", sub);
    return EXIT_USAGE;
}

int cli_out_refuse_empty(const char *sub, const char *path)
{
    if (path && !*path) { /* "" is "." to the system: "is a directory", after the computing */
        cli_error(sub, "-o '': an empty file name");
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_out_check(const char *sub, const char *path)
{
    return cli_out_check_as(sub, "-o ", path);
}

int cli_out_check_as(const char *sub, const char *label, const char *path)
{
    if (cli_out_refuse_empty(sub, path))
        return EXIT_USAGE;
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        cli_error(sub, "%s: not a regular file", path);
        return EXIT_USAGE;
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    err_t e = {0};
    if (atomic_file_check_dir(dir, &e)) {
        cli_error(sub, "%s%s: %s", label, path, e.msg);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_out_open(cli_out_t *o, const char *path, const char *sub)
{
    *o = (cli_out_t){.path = path, .sub = sub};
    if (!path || !strcmp(path, "-")) {
        o->f = stdout;
        return EXIT_OK;
    }
    if (cli_out_refuse_empty(sub, path)) /* found by review: ": is a directory" */
        return EXIT_USAGE;
    struct stat st; /* a device or a pipe has no temporary file to rename */
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
        if (!(o->f = fopen(path, "w")))
            return cli_error(sub, "%s: %s", path, strerror(errno)), EXIT_USAGE;
        return EXIT_OK;
    }
    err_t e = {0};
    if (atomic_file_open(path, &o->tmp, &e)) {
        cli_error(sub, "%s", e.msg);
        return e.code == SO_ERR_INPUT || errno == ENOENT || errno == EACCES ? EXIT_USAGE : EXIT_RUN;
    }
    o->f = atomic_file_stream(o->tmp);
    return EXIT_OK;
}

int cli_out_close(cli_out_t *o, bool complete)
{
    FILE *f = o->f;
    if (!f)
        return EXIT_OK;
    o->f = NULL;
    if (o->tmp) { /* the file replaced whole, or left as it was */
        atomic_file_t *t = o->tmp;
        o->tmp = NULL;
        err_t e = {0};
        if (!complete) {
            atomic_file_abort(t);
            return EXIT_OK;
        }
        if (atomic_file_commit(t, NULL, &e)) {
            cli_error(o->sub, "%s", e.msg);
            return EXIT_RUN;
        }
        return EXIT_OK;
    }
    const char *name = f == stdout ? "standard output" : o->path;
    int bad = fflush(f) != 0 || ferror(f);
    int err = errno;
    if (f != stdout && fclose(f) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    if (bad) {
        cli_error(o->sub, "%s: write error: %s", name, strerror(err ? err : EIO));
        if (f == stdout) /* reported: main's final check of stdout stays quiet */
            clearerr(stdout);
        return EXIT_RUN;
    }
    return EXIT_OK;
}

const char *cli_num(char buf[CLI_NUM_LEN], double v)
{
    return csv_format_double(buf, v);
}

void cli_put_num(FILE *f, double v)
{
    csv_put_double(f, v);
}

/* ------------------------------------------------------------ --set */

/* Levenshtein distance of two short strings (for "did you mean"). */
static int edit_distance(const char *a, const char *b)
{
    enum { N = 96 };
    size_t la = strlen(a), lb = strlen(b);
    if (la >= N || lb >= N)
        return 1000;
    int row[N];
    for (size_t j = 0; j <= lb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* Field index of "group.key" (the key after the last dot) or of a
 * top-level "key" (reference_design), or -1 with the loader's message for an
 * unknown key, "did you mean" included. */
int cli_field_lookup(const char *path, err_t *e)
{
    char group[160];
    const char *dot = strrchr(path, '.');
    if (dot && (size_t)(dot - path) >= sizeof group) {
        err_set(e, SO_ERR_INPUT, "%s: expected GROUP.KEY or a top-level KEY", path);
        return -1;
    }
    /* no dot: the key is the whole path, its group "" */
    const char *key = dot ? dot + 1 : path;
    size_t glen = dot ? (size_t)(dot - path) : 0;
    memcpy(group, path, glen);
    group[glen] = '\0';
    int i = case_io_field_find(group, key);
    if (i >= 0)
        return i;
    const char *list = case_io_list_key(path);
    if (list) { /* a key of the case, not a value --set takes (found by review: "unknown key") */
        err_set(e, SO_ERR_INPUT,
                "%s: %s, a list in the case file: --set changes single values; edit the list in "
                "a case file (`shockopt case default > my.cfg` writes one) and give it with -c",
                path, list);
        return -1;
    }
    /* a group's name alone ("fluid"): it holds keys, name one (it said
     * "unknown key", found by a probe of bad inputs) */
    char keys[240] = "";
    int nk = 0;
    size_t lp = strlen(path);
    for (int k = 0; k < case_io_field_count(); k++) {
        case_field_info_t fi; /* the group or one inside it ("valves": valves.rebound.*) */
        if (case_io_field_info(k, &fi) == SO_OK && !strncmp(fi.group, path, lp) &&
            (fi.group[lp] == '\0' || fi.group[lp] == '.')) {
            size_t l = strlen(keys);
            if (nk < 4)
                snprintf(keys + l, sizeof keys - l, "%s%s.%s", nk ? ", " : "", fi.group, fi.key);
            nk++;
        }
    }
    if (nk) {
        err_set(e, SO_ERR_INPUT, "%s is a group of the case: give GROUP.KEY, e.g. %s%s", path, keys,
                nk > 4 ? ", ..." : "");
        return -1;
    }
    int best = -1, bestd = 4;
    char full[400], bestname[400] = "";
    for (int k = 0; k < case_io_field_count(); k++) {
        case_field_info_t fi;
        if (case_io_field_info(k, &fi) != SO_OK)
            continue;
        snprintf(full, sizeof full, "%s%s%s", fi.group, fi.group[0] ? "." : "", fi.key);
        /* the whole path, or the key alone (a key given in the wrong group) */
        char joined[400];
        snprintf(joined, sizeof joined, "%s_%s", group, key); /* gas.pressure: gas_pressure */
        int d = edit_distance(path, full), dk = edit_distance(key, fi.key),
            dj = edit_distance(joined, fi.key);
        if (dk < d)
            d = dk;
        if (dj < d)
            d = dj;
        if (d < bestd) {
            bestd = d;
            best = k;
            snprintf(bestname, sizeof bestname, "%s", full);
        }
    }
    if (best >= 0)
        err_set(e, SO_ERR_INPUT, "%s: unknown key (did you mean '%s'?)", path, bestname);
    else
        err_set(e, SO_ERR_INPUT, "%s: unknown key", path);
    return -1;
}

int cli_apply_set(case_t *c, const char *item, err_t *e)
{
    const char *eq = strchr(item, '=');
    char path[400];
    if (!eq || (size_t)(eq - item) >= sizeof path)
        return err_set(e, SO_ERR_INPUT, "--set '%s': expected GROUP.KEY=VALUE", item);
    memcpy(path, item, (size_t)(eq - item));
    path[eq - item] = '\0';
    int i = cli_field_lookup(path, e);
    if (i < 0)
        return err_prefix(e, "--set %s", item);
    if (case_io_field_parse(c, i, eq + 1, e) != SO_OK) {
        /* a number out of range: the loader's words for the same mistake */
        case_field_info_t fi;
        char *end;
        double v = strtod(eq + 1, &end);
        bool outside =
            case_io_field_info(i, &fi) == SO_OK && fi.numeric &&
            (v < fi.lo || v > fi.hi || (fi.lo_open && v == fi.lo) || (fi.hi_open && v == fi.hi));
        /* only a number outside: 1e3 for an integer is in range, and the
         * field's own message (an integer wanted) is the right one */
        if (outside && end != eq + 1 && !*end && isfinite(v)) {
            char num[CLI_NUM_LEN];
            err_set(e, SO_ERR_INPUT, "%s: value %s is out of range (allowed %s)", path,
                    cli_num(num, v), fi.range);
        }
        return err_prefix(e, "--set %s", item);
    }
    return SO_OK;
}

/* The whole of stdin as a string (for -c -). */
static char *read_stdin(err_t *e)
{
    size_t cap = 8192, n = 0;
    char *s = malloc(cap);
    if (!s) {
        err_set(e, SO_ERR_RUN, "out of memory");
        return NULL;
    }
    for (;;) {
        if (n + 1 >= cap) {
            if (cap > CASE_MAX_FILE_BYTES) {
                free(s);
                err_set(e, SO_ERR_INPUT, "standard input: larger than %d bytes: not a case file",
                        CASE_MAX_FILE_BYTES);
                return NULL;
            }
            char *t = realloc(s, cap * 2);
            if (!t) {
                free(s);
                err_set(e, SO_ERR_RUN, "out of memory");
                return NULL;
            }
            s = t;
            cap *= 2;
        }
        size_t got = fread(s + n, 1, cap - 1 - n, stdin);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(stdin)) {
        free(s);
        err_set(e, SO_ERR_INPUT, "standard input: %s", strerror(errno));
        return NULL;
    }
    if (n == 0) { /* not a case with a missing group: nothing at all */
        free(s);
        err_set(e, SO_ERR_INPUT,
                "standard input is empty: -c - reads a case file from it (e.g. shockopt case "
                "default | shockopt eval -c -)");
        return NULL;
    }
    /* the file's rules for standard input too (found by review: 2 MiB and a
     * NUL byte, which cut the text short, passed here and not as a file) */
    if (n > CASE_MAX_FILE_BYTES || memchr(s, '\0', n)) {
        if (n > CASE_MAX_FILE_BYTES)
            err_set(e, SO_ERR_INPUT, "standard input: larger than %d bytes: not a case file",
                    CASE_MAX_FILE_BYTES);
        else
            err_set(e, SO_ERR_INPUT, "standard input: not a text file (contains a NUL byte)");
        free(s);
        return NULL;
    }
    s[n] = '\0';
    return s;
}

int cli_load_case_set(const char *sub, const char *path, const cli_sets_t *sets, case_t *c)
{
    err_t e = {0};
    int rc;
    if (path && !strcmp(path, "-")) {
        char *text = read_stdin(&e);
        rc = text ? case_io_load_string(text, "<stdin>", c, &e) : e.code;
        free(text);
    } else {
        rc = case_io_load(path, c, &e);
    }
    for (int k = 0; !rc && sets && k < sets->n; k++)
        rc = cli_apply_set(c, sets->item[k], &e);
    if (!rc && sets && sets->n && (rc = case_io_validate(c, &e)) != SO_OK)
        err_prefix(&e, "after --set"); /* the cross-field rules of the file */
    if (rc) {
        cli_error(sub, "%s", e.msg);
        return e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
    }
    return EXIT_OK;
}

int cli_load_case(const char *path, case_t *c)
{
    return cli_load_case_set(NULL, path, NULL, c);
}

/* ------------------------------------------------------------ designs */

int cli_parse_design(const case_t *c, const char *text, int level[CASE_NVARS], char *label,
                     size_t label_len, err_t *e)
{
    int k = case_find_design(c, text);
    if (k >= 0) {
        memcpy(level, c->design[k].level, sizeof c->design[k].level);
        snprintf(label, label_len, "%s", c->design[k].name);
        return SO_OK;
    }
    /* "3 7 3 4 1 8" and "[3 7 3 4 1 8]", as the program prints them, too */
    char buf[256];
    size_t n = 0;
    int digits_only = 1;
    for (const char *s = text; *s && n + 1 < sizeof buf; s++) {
        if (*s == '[' || *s == ']')
            continue;
        char ch = (*s == ' ' || *s == '\t') ? ',' : *s;
        if (ch == ',' && (n == 0 || buf[n - 1] == ','))
            continue;
        if (ch != ',' && (ch < '0' || ch > '9') && ch != '-' && ch != '+')
            digits_only = 0;
        buf[n++] = ch;
    }
    while (n && buf[n - 1] == ',')
        n--;
    buf[n] = '\0';
    if (!digits_only || !n) {
        char names[512] = "";
        size_t len = 0;
        for (int i = 0; i < c->n_designs && len < sizeof names; i++)
            len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", i ? ", " : "",
                                    c->design[i].name);
        return err_set(e, SO_ERR_INPUT,
                       "--design '%s': no design of that name in the case (its designs: %s), "
                       "and not %d level numbers",
                       text, c->n_designs ? names : "none", CASE_NVARS);
    }
    if (case_parse_levels(c, buf, level, e) != SO_OK) {
        /* the message names the option once, as the user typed it */
        char own[300];
        snprintf(own, sizeof own, "--design '%s': ", buf);
        if (e && !strncmp(e->msg, own, strlen(own)))
            memmove(e->msg, e->msg + strlen(own), strlen(e->msg + strlen(own)) + 1);
        return err_prefix(e, "--design '%s'", text);
    }
    snprintf(label, label_len, "[%d %d %d %d %d %d]", level[0], level[1], level[2], level[3],
             level[4], level[5]);
    return SO_OK;
}

int cli_pick_design(const case_t *c, const char *levels_opt, const char *values_opt, design_t *d,
                    int level[CASE_NVARS], bool *have_levels, char *label, size_t label_len)
{
    return cli_pick_design_ex(NULL, c, levels_opt, values_opt, d, level, have_levels, label,
                              label_len);
}

int cli_pick_design_ex(const char *sub, const case_t *c, const char *levels_opt,
                       const char *values_opt, design_t *d, int level[CASE_NVARS],
                       bool *have_levels, char *label, size_t label_len)
{
    err_t e = {0};
    int ref = case_find_design(c, c->reference_design);
    memcpy(level, c->design[ref].level, sizeof c->design[ref].level);
    *have_levels = true;
    snprintf(label, label_len, "%s", c->design[ref].name);
    if (levels_opt && cli_parse_design(c, levels_opt, level, label, label_len, &e) != SO_OK) {
        cli_error(sub, "%s", e.msg);
        return EXIT_USAGE;
    }
    if (case_design_from_levels(c, level, d, &e) != SO_OK) {
        cli_error(sub, "%s", e.msg);
        return EXIT_USAGE;
    }
    if (values_opt) {
        if (case_parse_values(values_opt, d, &e) != SO_OK) {
            cli_error(sub, "%s", e.msg);
            return EXIT_USAGE;
        }
        *have_levels = false;
        snprintf(label, label_len, "values %s", values_opt);
    }
    return EXIT_OK;
}

/* ------------------------------------------------------------ measured tables */

int cli_table_read(const char *path, int decimal_comma, csv_table_t **out, err_t *e)
{
    /* the reader's own mode (a temporary copy with the commas rewritten had
     * named itself and the rewritten text in messages: '/tmp/shockopt-csv-
     * TqevBg:3: force_N: '2.5.5'', found by a probe of bad inputs) */
    return decimal_comma ? csv_table_read_decimal_comma(path, out, e)
                         : csv_table_read_text(path, out, e);
}

int cli_map_check(const char *sub, const char *opt, const char *map, const char *roles)
{
    for (const char *s = map; s && *s;) {
        const char *end = strchr(s, ','), *eq = strchr(s, '=');
        size_t l = end ? (size_t)(end - s) : strlen(s);
        size_t lr = eq && (size_t)(eq - s) < l ? (size_t)(eq - s) : l;
        bool known = false;
        for (const char *r = roles; *r && lr > 0;) {
            size_t k = strcspn(r, ",");
            known |= k == lr && !strncmp(r, s, lr);
            r += k + (r[k] == ',');
        }
        if (lr == l || lr + 1 == l) /* no '=', or nothing after it */
            return cli_usage_error(sub, "--%s '%.*s': give ROLE=NAME (roles %s)", opt, (int)l, s,
                                   roles);
        if (!known) /* a typo had been ignored: the default column read instead */
            return cli_usage_error(sub, "--%s '%.*s': '%.*s' is not one of %s", opt, (int)l, s,
                                   (int)lr, s, roles);
        s = end ? end + 1 : NULL;
    }
    return EXIT_OK;
}

/* The header name that --columns maps role to ("v=speed,F=load"), or NULL. */
const char *cli_map_get(const char *map, const char *role, char *buf, size_t len)
{
    size_t lr = strlen(role);
    for (const char *s = map; s && *s;) {
        const char *end = strchr(s, ',');
        size_t l = end ? (size_t)(end - s) : strlen(s);
        if (l > lr && !strncmp(s, role, lr) && s[lr] == '=') {
            snprintf(buf, len, "%.*s", (int)(l - lr - 1), s + lr + 1);
            return buf;
        }
        s = end ? end + 1 : NULL;
    }
    return NULL;
}

int cli_table_column(const csv_table_t *t, const char *map, const char *role,
                     const char *const *aliases, int position, err_t *e)
{
    char buf[128];
    const char *name = cli_map_get(map, role, buf, sizeof buf);
    if (name) {
        const char *one[] = {name, NULL};
        return csv_table_find(t, one, e);
    }
    if (!csv_table_has_header(t)) {
        if (position >= 0 && position < csv_table_cols(t))
            return position;
        err_set(e, SO_ERR_INPUT,
                "%s: no header line: name the columns (%s, ...) or map them with --columns",
                csv_table_path(t), aliases[0]);
        return -1;
    }
    int j = csv_table_find(t, aliases, e);
    if (j < 0) {
        char names[256] = "";
        size_t l = 0;
        for (const char *const *a = aliases; *a && l < sizeof names; a++)
            l +=
                (size_t)snprintf(names + l, sizeof names - l, "%s%s", a == aliases ? "" : ", ", *a);
        err_prefix(e, "%s (column names accepted: %s; or --columns %s=NAME)", role, names, role);
    }
    return j;
}

/* ------------------------------------------------------------ header comments */

int cli_csv_header(FILE *f, const cli_command_t *cmd, const char *case_path, const case_t *c,
                   const char *design, int argc, char **argv)
{
    char settings[CLI_SETTINGS_LEN];
    cli_settings(cmd, argc, argv, settings, sizeof settings);
    err_t e = {0};
    if (dp_records_about_write(
            f, &(dp_records_about_t){cmd->name, case_path, c, design, -1, settings, NULL, 0}, &e)) {
        cli_error(cmd->name, "%s", e.msg);
        return EXIT_RUN;
    }
    return EXIT_OK;
}

int cli_csv_header_text(char *buf, size_t len, const cli_command_t *cmd, const char *case_path,
                        const case_t *c, const char *design, int argc, char **argv)
{
    char settings[CLI_SETTINGS_LEN];
    cli_settings(cmd, argc, argv, settings, sizeof settings);
    err_t e = {0};
    buf[0] = '\0';
    if (dp_records_about_text(
            &(dp_records_about_t){cmd->name, case_path, c, design, -1, settings, NULL, 0}, buf, len,
            &e)) {
        cli_error(cmd->name, "%s", e.msg);
        return EXIT_RUN;
    }
    return EXIT_OK;
}

/* ------------------------------------------------------------ JSON */

void cli_json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

/* A number, or null for NaN and infinities (JSON has neither). */
void cli_json_num(FILE *f, double v)
{
    if (isfinite(v))
        cli_put_num(f, v);
    else
        fputs("null", f);
}
