/* case_load — libconfig text in, a validated case_t out (case_io.h): the
 * load context (file, line and key of each message), the schema's fields and
 * groups, and the entry points.  The tables are read in case_tables.c, the
 * cross-field rules checked in case_check.c (case_load.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "case_load.h"
#include "bands.h"
#include "case_schema.h"
#include "infile.h"
#include "csv.h"
#include "units.h"
#include "vibration.h"
#include <libconfig.h>
#include <sys/stat.h>

#include "default_case.h" /* generated: shockopt_default_case[] */

/* ------------------------------------------------------------ load context */

static const char *src_file(const case_load_ctx_t *x, const config_setting_t *s)
{
    const char *f = s ? config_setting_source_file(s) : NULL;
    return f ? f : x->file;
}

static int line_of(const config_setting_t *s)
{
    int l = s ? config_setting_source_line(s) : 0;
    return l > 0 ? l : 1;
}

/* Full dotted path of a setting, e.g. "bands.rebound[2].min_N". */
void case_load_path(const config_setting_t *s, char *buf, size_t n)
{
    const config_setting_t *chain[32];
    int k = 0;
    for (const config_setting_t *p = s; p && !config_setting_is_root(p) && k < 32;
         p = config_setting_parent(p))
        chain[k++] = p;
    buf[0] = '\0';
    size_t len = 0;
    for (int i = k - 1; i >= 0; i--) {
        const char *nm = config_setting_name(chain[i]);
        char piece[96];
        if (nm)
            snprintf(piece, sizeof piece, "%s%s", len ? "." : "", nm);
        else
            snprintf(piece, sizeof piece, "[%d]", config_setting_index(chain[i]));
        len += (size_t)snprintf(buf + len, len < n ? n - len : 0, "%s", piece);
    }
}

int case_load_fail(const case_load_ctx_t *x, const config_setting_t *s, const char *fmt, ...)
{
    char msg[768], path[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    case_load_path(s, path, sizeof path);
    return err_set_at(x->e, SO_ERR_INPUT, src_file(x, s), line_of(s),
                      path[0] ? path : "(top level)", "%s", msg);
}

static int edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int d[64][64];
    for (int i = 0; i <= la; i++)
        d[i][0] = i;
    for (int j = 0; j <= lb; j++)
        d[0][j] = j;
    for (int i = 1; i <= la; i++)
        for (int j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
            d[i][j] = c < del ? (c < ins ? c : ins) : (del < ins ? del : ins);
        }
    return d[la][lb];
}

/* Reject members of group s whose names are not in keys[] (or extra). */
int case_load_check_unknown(const case_load_ctx_t *x, const config_setting_t *s,
                            const char *const *keys, int nkeys, const char *extra)
{
    int n = config_setting_length(s);
    for (int i = 0; i < n; i++) {
        const config_setting_t *m = config_setting_get_elem(s, (unsigned)i);
        const char *nm = config_setting_name(m);
        if (!nm)
            continue;
        int known = extra && !strcmp(nm, extra);
        for (int k = 0; !known && (nkeys < 0 ? keys[k] != NULL : k < nkeys); k++)
            known = !strcmp(nm, keys[k]);
        if (known)
            continue;
        /* the suggestion only for an unknown key: the edit distance to every
         * key for every member was 70 % of loading the paper case (release
         * build: 2.9 ms a load before, 0.8 ms after, whole processes side by side) */
        const char *best = NULL;
        int bestd = 4;
        for (int k = 0; nkeys < 0 ? keys[k] != NULL : k < nkeys; k++) {
            int dd = edit_distance(nm, keys[k]);
            if (dd < bestd) {
                bestd = dd;
                best = keys[k];
            }
        }
        if (best)
            return case_load_fail(x, m, "unknown key (did you mean '%s'?)", best);
        return case_load_fail(x, m, "unknown key");
    }
    return SO_OK;
}

static const char *type_name(int t)
{
    switch (t) {
    case CONFIG_TYPE_GROUP:
        return "a group { }";
    case CONFIG_TYPE_INT:
    case CONFIG_TYPE_INT64:
        return "an integer";
    case CONFIG_TYPE_FLOAT:
        return "a number";
    case CONFIG_TYPE_STRING:
        return "a string";
    case CONFIG_TYPE_BOOL:
        return "true/false";
    case CONFIG_TYPE_ARRAY:
        return "an array [ ]";
    case CONFIG_TYPE_LIST:
        return "a list ( )";
    default:
        return "unknown";
    }
}

int case_load_is_number(const config_setting_t *s)
{
    int t = config_setting_type(s);
    return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 || t == CONFIG_TYPE_FLOAT;
}

double case_load_num_value(const config_setting_t *s)
{
    int t = config_setting_type(s);
    if (t == CONFIG_TYPE_FLOAT)
        return config_setting_get_float(s);
    return (double)config_setting_get_int64(s);
}

static int check_range(const case_load_ctx_t *x, const config_setting_t *s, const field_t *f,
                       double v)
{
    if (!case_schema_in_range(f, v)) {
        char r[128];
        case_schema_range_text(f, r, sizeof r);
        return case_load_fail(x, s, "value %g is out of range (allowed %s)", v, r);
    }
    return SO_OK;
}

int case_load_require(const case_load_ctx_t *x, const config_setting_t *group, const char *key,
                      config_setting_t **out)
{
    *out = config_setting_get_member(group, key);
    if (!*out)
        return case_load_fail(x, group, "missing key '%s'", key);
    return SO_OK;
}

int case_load_need_type(const case_load_ctx_t *x, const config_setting_t *s, int ok,
                        const char *want)
{
    if (!ok)
        return case_load_fail(x, s, "expected %s, found %s", want,
                              type_name(config_setting_type(s)));
    return SO_OK;
}

/* One loader per field type; load_field picks the one the schema names. */
static int load_number(const case_load_ctx_t *x, const config_setting_t *s, const field_t *f,
                       double *dst)
{
    if (f->type == FT_NUM_OR_INF && config_setting_type(s) == CONFIG_TYPE_STRING) {
        const char *t = config_setting_get_string(s);
        if (strcmp(t, "inf") != 0)
            return case_load_fail(x, s, "expected a number or \"inf\", found \"%s\"", t);
        *dst = INFINITY;
        return SO_OK;
    }
    int rc = case_load_need_type(x, s, case_load_is_number(s),
                                 f->type == FT_NUM_OR_INF ? "a number or \"inf\"" : "a number");
    if (rc)
        return rc;
    double v = case_load_num_value(s);
    if ((rc = check_range(x, s, f, v)))
        return rc;
    *dst = v * f->scale;
    return SO_OK;
}

static int load_int(const case_load_ctx_t *x, const config_setting_t *s, const field_t *f, int *dst)
{
    int t = config_setting_type(s);
    int rc =
        case_load_need_type(x, s, t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64, "an integer");
    if (rc)
        return rc;
    long long v = config_setting_get_int64(s);
    if (!case_schema_int_in_range(f, v)) {
        char r[64];
        case_schema_int_range_text(f, r, sizeof r);
        return case_load_fail(x, s, "value %lld is out of range (allowed %s)", v, r);
    }
    *dst = (int)v;
    return SO_OK;
}

static int load_string(const case_load_ctx_t *x, const config_setting_t *s, const field_t *f,
                       char *dst)
{
    int rc = case_load_need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING, "a string");
    if (rc)
        return rc;
    const char *t = config_setting_get_string(s);
    if (strlen(t) >= f->len)
        return case_load_fail(x, s, "string longer than %zu characters", f->len - 1);
    strcpy(dst, t);
    return SO_OK;
}

static int load_enum(const case_load_ctx_t *x, const config_setting_t *s, const field_t *f,
                     int *dst)
{
    int rc = case_load_need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING, "a string");
    if (rc)
        return rc;
    const char *t = config_setting_get_string(s);
    char allowed[256] = "";
    for (int k = 0; f->names[k]; k++) {
        if (!strcmp(t, f->names[k])) {
            *dst = k;
            return SO_OK;
        }
        size_t l = strlen(allowed);
        snprintf(allowed + l, sizeof allowed - l, "%s\"%s\"", k ? ", " : "", f->names[k]);
    }
    return case_load_fail(x, s, "\"%s\" is not allowed (allowed: %s)", t, allowed);
}

static int load_darray(const case_load_ctx_t *x, const config_setting_t *s, const field_t *f,
                       double *arr, int *count)
{
    int t = config_setting_type(s);
    int rc = case_load_need_type(x, s, t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST,
                                 "an array [ ] of numbers");
    if (rc)
        return rc;
    int n = config_setting_length(s);
    if (n < 1 || (size_t)n > f->len)
        return case_load_fail(x, s, "needs 1..%zu values, found %d", f->len, n);
    for (int i = 0; i < n; i++) {
        const config_setting_t *el = config_setting_get_elem(s, (unsigned)i);
        if ((rc = case_load_need_type(x, el, case_load_is_number(el), "a number")))
            return rc;
        double v = case_load_num_value(el);
        if ((rc = check_range(x, el, f, v)))
            return rc;
        arr[i] = v * f->scale;
    }
    *count = n;
    return SO_OK;
}

int case_load_field(const case_load_ctx_t *x, const config_setting_t *g, const field_t *f,
                    char *base)
{
    config_setting_t *s;
    if ((f->flags & F_OPTIONAL) && !config_setting_get_member(g, f->key))
        return SO_OK; /* the zero value of c (calloc) is its default */
    int rc = case_load_require(x, g, f->key, &s);
    if (rc)
        return rc;
    void *dst = base + f->off;
    switch (f->type) {
    case FT_NUM_OR_INF:
    case FT_DOUBLE:
        return load_number(x, s, f, dst);
    case FT_INT:
        return load_int(x, s, f, dst);
    case FT_BOOL:
        if ((rc = case_load_need_type(x, s, config_setting_type(s) == CONFIG_TYPE_BOOL,
                                      "true or false")))
            return rc;
        *(bool *)dst = config_setting_get_bool(s) != 0;
        return SO_OK;
    case FT_STRING:
        return load_string(x, s, f, dst);
    case FT_ENUM:
        return load_enum(x, s, f, dst);
    case FT_DARRAY:
        return load_darray(x, s, f, dst, (int *)(base + f->count_off));
    }
    return case_load_fail(x, s, "internal: unknown field type");
}

static int load_group(const case_load_ctx_t *x, const config_t *cfg, const group_t *g, case_t *c)
{
    config_setting_t *s = config_lookup(cfg, g->path);
    if (!s && g->optional)
        return SO_OK; /* c is zeroed: every scatter off */
    if (!s) {
        /* name the enclosing group's line when it exists */
        char parent[64];
        snprintf(parent, sizeof parent, "%s", g->path);
        char *dot = strrchr(parent, '.');
        config_setting_t *p = NULL;
        if (dot) {
            *dot = '\0';
            p = config_lookup(cfg, parent);
        }
        if (p)
            return case_load_fail(x, p, "missing group '%s'", dot + 1);
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing group '%s' (%s)", x->file, g->path,
                       g->doc);
    }
    int rc = case_load_need_type(x, s, config_setting_is_group(s), "a group { }");
    if (rc)
        return rc;
    const char *keys[64];
    for (int i = 0; i < g->n; i++)
        keys[i] = g->f[i].key;
    if ((rc = case_load_check_unknown(x, s, keys, g->n, g->extra)))
        return rc;
    for (int i = 0; i < g->n; i++)
        if ((rc = case_load_field(x, s, &g->f[i], (char *)c + g->base)))
            return rc;
    return SO_OK;
}

int case_load_get_num(const case_load_ctx_t *x, const config_setting_t *g, const char *key,
                      double *v)
{
    config_setting_t *s;
    int rc = case_load_require(x, g, key, &s);
    if (rc)
        return rc;
    if ((rc = case_load_need_type(x, s, case_load_is_number(s), "a number")))
        return rc;
    *v = case_load_num_value(s);
    if (!isfinite(*v))
        return case_load_fail(x, s, "not a finite number");
    return SO_OK;
}

static int load_config(const case_load_ctx_t *x, config_t *cfg, case_t *out)
{
    /* Heap, not stack: case_t is large and this may run on a small thread stack. */
    case_t *c = calloc(1, sizeof *c);
    if (!c)
        return err_set(x->e, SO_ERR_RUN, "out of memory");
    int rc = case_load_check_unknown(x, config_root_setting(cfg), case_schema_root_keys, -1, NULL);
    config_setting_t *valves = config_lookup(cfg, "valves");
    if (!rc && valves) {
        static const char *const dirs[] = {"rebound", "compression", NULL};
        rc = case_load_need_type(x, valves, config_setting_is_group(valves), "a group { }");
        if (!rc)
            rc = case_load_check_unknown(x, valves, dirs, -1, NULL);
    }
    for (int i = 0; !rc && i < case_schema_ngroups; i++)
        rc = load_group(x, cfg, &case_schema_groups[i], c);
    if (!rc)
        rc = case_load_sn_points(x, cfg, c);
    if (!rc)
        rc = case_load_bands(x, cfg, c);
    if (!rc)
        rc = case_load_design_space(x, cfg, c);
    if (!rc)
        rc = case_load_designs(x, cfg, c);
    if (!rc)
        rc = case_load_stacks(x, cfg, c);
    if (!rc)
        rc = case_load_cross_check(x, cfg, c);
    if (!rc)
        *out = *c; /* all or nothing */
    free(c);
    return rc;
}

/* Line n (from 1) of text into buf without its comment: blanks trimmed, a
 * control character as '?' (a CR left out), cut with "..." past 72
 * characters; "" when nothing is left. */
static void line_text(const char *text, int n, char *buf, size_t len)
{
    const char *p = text;
    for (int l = 1; l < n && p; l++)
        if ((p = strchr(p, '\n')))
            p++;
    size_t k = 0;
    int quoted = 0;
    while (p && (*p == ' ' || *p == '\t'))
        p++;
    for (; p && *p && *p != '\n' && k + 4 < len && k < 72; p++) {
        if (!quoted && (*p == '#' || (p[0] == '/' && p[1] == '/')))
            break; /* the comment: not what libconfig read */
        quoted ^= *p == '"' && (p == text || p[-1] != '\\');
        if (*p != '\r')
            buf[k++] = (unsigned char)*p < 0x20 || *p == 0x7f ? '?' : *p;
    }
    if (p && *p && *p != '\n' && *p != '#' && *p != '/' && k + 4 <= len)
        k += (size_t)snprintf(buf + k, len - k, "...");
    while (k > 0 && (buf[k - 1] == ' ' || buf[k - 1] == '\t'))
        k--;
    buf[k] = '\0';
}

/* libconfig's reason once ("syntax error", "mismatched element type in
 * array", ...) and the line it points at, or the last non-blank line before
 * it (an error at the end of a group is often found on the next line). */
static int syntax_error(const case_load_ctx_t *x, const config_t *cfg, const char *text)
{
    const char *f = config_error_file(cfg), *why = config_error_text(cfg);
    /* libconfig's words for an array of mixed types, with what to write
     * (found by a probe of bad inputs: levels = [3, 7, 3, 4, 1, 2.5]) */
    if (why && !strcmp(why, "mismatched element type in array"))
        why = "mismatched element type in array (an array [ ] holds one type: integers such as "
              "a level or a count as 7, reals as 0.2 or 7.0, text in quotes)";
    int line = config_error_line(cfg);
    char at[96] = "";
    int from = line;
    for (; from >= 1 && !at[0]; from--)
        line_text(text, from, at, sizeof at);
    if (!at[0])
        return err_set(x->e, SO_ERR_INPUT, "%s:%d: %s", f ? f : x->file, line,
                       why ? why : "syntax error");
    if (from + 1 == line)
        return err_set(x->e, SO_ERR_INPUT, "%s:%d: %s at '%s'", f ? f : x->file, line,
                       why ? why : "syntax error", at);
    return err_set(x->e, SO_ERR_INPUT, "%s:%d: %s after '%s' (line %d)", f ? f : x->file, line,
                   why ? why : "syntax error", at, from + 1);
}

int case_io_load_string(const char *text, const char *name, case_t *out, err_t *e)
{
    /* a UTF-8 byte-order mark (an editor's or a spreadsheet's): skipped, as
     * the CSV reader skips it (libconfig had said "syntax error at '\xEF\xBB\xBF'",
     * an invisible character; found by a probe of bad inputs) */
    if (!strncmp(text, "\xEF\xBB\xBF", 3))
        text += 3;
    case_load_ctx_t x = {name, e};
    case_text_scan_t scan;
    int rc = case_text_scan(&x, text, &scan); /* before libconfig opens an @include */
    if (rc)
        return rc;
    config_t cfg;
    config_init(&cfg);
    config_set_auto_convert(&cfg, CONFIG_TRUE);
    /* libconfig does not check every allocation of its parser: one that
     * fails loses a key's name or a string silently (the key then reads as
     * absent, or as another value).  errno says so: ENOMEM after the parse
     * is a case not read, whatever libconfig returned. */
    errno = 0;
    int parsed = config_read_string(&cfg, text) == CONFIG_TRUE;
    rc = errno == ENOMEM ? err_set(e, SO_ERR_RUN, "%s: out of memory reading the case", name)
         : !parsed       ? syntax_error(&x, &cfg, text)
                         : case_text_check_ints(&x, &cfg, &scan);
    if (!rc)
        rc = load_config(&x, &cfg, out);
    config_destroy(&cfg);
    return rc;
}

int case_io_load_file(const char *path, case_t *out, err_t *e)
{
    /* Read the whole file first: a directory or a device is refused with a
     * message (libconfig's scanner would exit() or spin on them), and the
     * size cap keeps its quadratic scanner from stalling on a huge file. */
    long long size;
    int rc = infile_check(path, CASE_MAX_FILE_BYTES, "a case file", &size, e);
    if (rc)
        return rc;
    FILE *f = fopen(path, "r");
    if (!f)
        return err_set(e, SO_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    char *text = malloc((size_t)size + 1);
    size_t n = text ? fread(text, 1, (size_t)size, f) : 0;
    if (!text)
        rc = err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    else if (ferror(f))
        rc = err_set(e, SO_ERR_INPUT, "%s: read error: %s", path, strerror(errno));
    else if (memchr(text, '\0', n))
        rc = err_set(e, SO_ERR_INPUT, "%s: not a text file (contains a NUL byte)", path);
    fclose(f);
    if (!rc) {
        text[n] = '\0';
        rc = case_io_load_string(text, path, out, e);
    }
    free(text);
    return rc;
}

const char *case_io_default_text(void)
{
    return shockopt_default_case;
}

int case_io_load_default(case_t *out, err_t *e)
{
    return case_io_load_string(shockopt_default_case, "<built-in paper case>", out, e);
}

int case_io_load(const char *path, case_t *out, err_t *e)
{
    return path ? case_io_load_file(path, out, e) : case_io_load_default(out, e);
}
