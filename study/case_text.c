/* case_text — the case file's text as libconfig's scanner will read it, looked
 * at before libconfig parses it (case_load.h):
 *
 * - @include is refused.  libconfig opens an included file itself, past every
 *   check case_io_load_file makes (a FIFO hangs the reader, a 20 MB file
 *   stalls the scanner), and Debian 12's libconfig 1.5 has no hook to check
 *   it (config_set_include_func is 1.7's).  A case is one file.
 * - Integer literals past 32 bits are refused: libconfig 1.5 keeps an integer
 *   without L in an int (atoi: 4294967356 reads 60, 99999999999999999999
 *   reads -1) and says nothing.  The text's integer literals are counted in
 *   order; after the parse, the same count over the tree's integer settings
 *   (document order) finds the key of the one to refuse.
 *
 * The token rules are those of libconfig's lib/scanner.l (1.5 to 1.8):
 * comments / * * /, # and //, strings with \" and \\, names
 * [A-Za-z*][-A-Za-z0-9_*]*, and flex's longest match among float, integer,
 * integer64 (L, LL), hex and hex64. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_load.h"

/* The text is taken in runs (strspn, strchr, strstr) rather than character by
 * character: under the fuzz targets' instrumentation, which calls back on every
 * comparison, the character loops were 60 % of a load of the paper case. */
static size_t digits(const char *p)
{
    return strspn(p, "0123456789"); /* isdigit's, in every locale */
}

/* [eE][-+]?[0-9]+ */
static size_t exponent_len(const char *p)
{
    if (*p != 'e' && *p != 'E')
        return 0;
    size_t n = 1 + (p[1] == '+' || p[1] == '-');
    size_t d = digits(p + n);
    return d ? n + d : 0;
}

/* ([-+]?([0-9]*)?\.[0-9]*([eE][-+]?[0-9]+)?)|([-+]?([0-9]+)(\.[0-9]*)?[eE][-+]?[0-9]+) */
static size_t float_len(const char *p)
{
    size_t s = *p == '+' || *p == '-', i = digits(p + s), best = 0;
    if (p[s + i] == '.') {
        size_t n = s + i + 1;
        n += digits(p + n);
        best = n + exponent_len(p + n);
    }
    if (i) {
        size_t n = s + i;
        if (p[n] == '.')
            n += 1 + digits(p + n + 1);
        size_t e = exponent_len(p + n);
        if (e && n + e > best)
            best = n + e;
    }
    return best;
}

/* An L or LL suffix (integer64, hex64). */
static size_t suffix_len(const char *p)
{
    return p[0] != 'L' ? 0 : p[1] == 'L' ? 2 : 1;
}

/* The integer literal at p (decimal or hex, its suffix included), or 0 when
 * the longest match there is not an integer. *hex says which. */
static size_t integer_len(const char *p, int *hex)
{
    size_t s = *p == '+' || *p == '-', d = digits(p + s), dec = d ? s + d : 0, hx = 0;
    if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X') && isxdigit((unsigned char)p[2])) {
        hx = 2;
        while (isxdigit((unsigned char)p[hx]))
            hx++;
    }
    if (dec)
        dec += suffix_len(p + dec);
    if (hx)
        hx += suffix_len(p + hx);
    size_t fl = float_len(p), best = dec > hx ? dec : hx;
    if (best == 0 || fl >= best) /* float is the earlier rule: it wins a tie */
        return 0;
    *hex = hx > dec;
    return best;
}

/* Does the literal (len bytes at p) hold a value that libconfig keeps as it
 * is written, -2^31..2^31-1?  *wrapped: what libconfig 1.5 reads instead
 * (strtol's value, saturated when it overflows, into an int); *exact: what
 * a later libconfig reads (its int64). */
static int fits_32_bits(const char *p, size_t len, int hex, long long *wrapped, long long *exact)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%.*s", (int)len, p);
    errno = 0;
    if (hex) {
        unsigned long long u = strtoull(buf, NULL, 16);
        *exact = (long long)u;
        *wrapped = (long long)(int)(unsigned)u;
        return len < sizeof buf && errno == 0 && u <= INT_MAX;
    }
    long long v = strtoll(buf, NULL, 10);
    int ok = len < sizeof buf && errno == 0 && v >= INT_MIN && v <= INT_MAX;
    *exact = v;
    *wrapped = (long long)(int)(unsigned)(unsigned long long)v;
    return ok;
}

static const char *skip_comment(const char *p, int *line)
{
    if (p[0] == '/' && p[1] == '*') {
        const char *end = strstr(p + 2, "*/");
        const char *stop = end ? end : p + strlen(p);
        for (const char *nl = p + 2; (nl = memchr(nl, '\n', (size_t)(stop - nl))); nl++)
            (*line)++;
        return end ? end + 2 : stop;
    }
    const char *nl = strchr(p, '\n'); /* # or //: to the end of the line */
    return nl ? nl : p + strlen(p);
}

static const char *skip_string(const char *p, int *line)
{
    for (p++; *p && *p != '"'; p++) {
        if (p[0] == '\\' && (p[1] == '\\' || p[1] == '"'))
            p++;
        else
            *line += *p == '\n';
    }
    return *p ? p + 1 : p;
}

/* is_name_char's in every locale */
#define NAME_ASCII "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_*"

static int is_name_char(int c)
{
    return isalnum(c) || c == '-' || c == '_' || c == '*';
}

/* @include, an integer or a float (is_name_char's are names' own) */
static int may_start_literal(char c)
{
    return c == '@' || c == '+' || c == '-' || c == '.' || (c >= '0' && c <= '9');
}

int case_text_scan(const case_load_ctx_t *x, const char *text, case_text_scan_t *out)
{
    memset(out, 0, sizeof *out);
    int line = 1, ordinal = 0;
    for (const char *p = text; *p;) {
        int hex = 0;
        size_t n;
        if (*p == ' ' || *p == '\t' || *p == '\r') {
            p += strspn(p, " \t\r");
        } else if (*p == '\n') {
            line++;
            p++;
        } else if (*p == '#' || (p[0] == '/' && (p[1] == '/' || p[1] == '*'))) {
            p = skip_comment(p, &line);
        } else if (*p == '"') {
            p = skip_string(p, &line);
        } else if (isalpha((unsigned char)*p) || *p == '*') {
            for (;; p++) { /* the ASCII name characters at once, then the locale's */
                p += strspn(p, NAME_ASCII);
                if (!is_name_char((unsigned char)*p))
                    break;
            }
        } else if (!may_start_literal(*p)) {
            p++; /* punctuation: no literal starts here */
        } else if (*p == '@' && !strncmp(p, "@include", 8)) {
            return err_set_at(x->e, SO_ERR_INPUT, x->file, line, "@include",
                              "not supported: a case is one file (libconfig would open the "
                              "included file unchecked; copy its settings into this one)");
        } else if ((n = integer_len(p, &hex)) > 0) {
            long long wrapped, exact;
            if (!out->line && !fits_32_bits(p, n, hex, &wrapped, &exact)) {
                out->line = line;
                out->ordinal = ordinal;
                out->wrapped = wrapped;
                out->exact = exact;
                snprintf(out->text, sizeof out->text, "%.*s", (int)n, p);
            }
            ordinal++;
            p += n;
        } else {
            size_t f = float_len(p);
            p += f ? f : 1;
        }
    }
    return SO_OK;
}

/* The ordinal-th integer setting under s in document order (*k counts). */
static const config_setting_t *nth_integer(const config_setting_t *s, int ordinal, int *k)
{
    int t = config_setting_type(s);
    if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)
        return (*k)++ == ordinal ? s : NULL;
    if (t != CONFIG_TYPE_GROUP && t != CONFIG_TYPE_LIST && t != CONFIG_TYPE_ARRAY)
        return NULL;
    for (int i = 0, n = config_setting_length(s); i < n; i++) {
        const config_setting_t *hit =
            nth_integer(config_setting_get_elem(s, (unsigned)i), ordinal, k);
        if (hit)
            return hit;
    }
    return NULL;
}

/* The schema field of s (a scalar of a group of case_schema_groups), or NULL. */
static const field_t *field_of(const config_setting_t *s)
{
    const char *key = config_setting_name(s);
    const config_setting_t *g = config_setting_parent(s);
    if (!key || !g)
        return NULL;
    char path[256];
    case_load_path(g, path, sizeof path);
    for (int i = 0; i < case_schema_ngroups; i++)
        if (!strcmp(case_schema_groups[i].path, path))
            for (int j = 0; j < case_schema_groups[i].n; j++)
                if (!strcmp(case_schema_groups[i].f[j].key, key))
                    return &case_schema_groups[i].f[j];
    return NULL;
}

int case_text_check_ints(const case_load_ctx_t *x, const config_t *cfg,
                         const case_text_scan_t *scan)
{
    if (!scan->line)
        return SO_OK;
    int k = 0;
    const config_setting_t *s = nth_integer(config_root_setting(cfg), scan->ordinal, &k);
    long long v = s ? config_setting_get_int64(s) : 0;
    /* the same literal: what libconfig 1.5 read (wrapped) or a later one (exact) */
    if (!s || (v != scan->wrapped && v != scan->exact))
        return err_set_at(x->e, SO_ERR_INPUT, x->file, scan->line, NULL,
                          "integer %s does not fit in 32 bits (-2147483648..2147483647)",
                          scan->text);
    const field_t *f = field_of(s);
    if (f && f->type == FT_INT) {
        char r[64];
        case_schema_int_range_text(f, r, sizeof r);
        return case_load_fail(x, s, "value %s is out of range (allowed %s)", scan->text, r);
    }
    if (f && !strpbrk(scan->text, "xXL")) /* a number field */
        return case_load_fail(x, s,
                              "integer %s does not fit in 32 bits (libconfig reads %lld): a "
                              "larger number needs a decimal point or an exponent (%s.0)",
                              scan->text, v, scan->text);
    return case_load_fail(x, s, "integer %s does not fit in 32 bits (libconfig reads %lld)",
                          scan->text, v);
}
