/* case_field — the case's scalar fields for editors (case_io.h). */
#define _GNU_SOURCE /* fopencookie */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "case_schema.h"
#include "hash.h"
#include "units.h"

/* ------------------------------------------------- field access for editors */

/* Group k of the editable ones: the schema's groups, then the top-level
 * keys (group path ""); NULL past the last. */
static const group_t *edit_group(int k)
{
    return k < case_schema_ngroups    ? &case_schema_groups[k]
           : k == case_schema_ngroups ? &case_schema_root
                                      : NULL;
}

/* The editable fields are the schema's scalar fields, in file order, then
 * the scalar top-level keys. */
static const field_t *field_at(int i, const group_t **g)
{
    for (int k = 0; edit_group(k); k++) {
        const group_t *gr = edit_group(k);
        for (int j = 0; j < gr->n; j++) {
            if (gr->f[j].type == FT_DARRAY)
                continue;
            if (i-- == 0) {
                *g = gr;
                return &gr->f[j];
            }
        }
    }
    return NULL;
}

int case_io_field_count(void)
{
    int n = 0;
    for (int k = 0; edit_group(k); k++)
        for (int j = 0; j < edit_group(k)->n; j++)
            n += edit_group(k)->f[j].type != FT_DARRAY;
    return n;
}

int case_io_field_find(const char *group, const char *key)
{
    for (int i = 0, n = case_io_field_count(); i < n; i++) {
        const group_t *g = NULL;
        const field_t *f = field_at(i, &g);
        if (f && g && !strcmp(g->path, group) && !strcmp(f->key, key))
            return i;
    }
    return -1;
}

const char *case_io_list_key(const char *path)
{
    /* the tables and lists (case_tables.c, the stack entries, the s-N
     * points) by their first component or group */
    static const struct {
        const char *prefix, *what;
    } tables[] = {{"bands", "the tolerance bands' rows"},
                  {"design_space", "the levels of a design variable"},
                  {"designs", "the named designs"},
                  {"fatigue.points", "the measured s-N points"},
                  {"valves.rebound.stack", "the rebound stack's entries"},
                  {"valves.compression.stack", "the compression stack's entries"}};
    for (size_t k = 0; k < sizeof tables / sizeof tables[0]; k++) {
        size_t n = strlen(tables[k].prefix);
        if (!strncmp(path, tables[k].prefix, n) && strchr(".[", path[n]) && path[n])
            return tables[k].what;
        if (!strcmp(path, tables[k].prefix))
            return tables[k].what;
    }
    /* the schema's arrays (FT_DARRAY: not editable one value at a time) */
    const char *dot = strrchr(path, '.');
    for (int k = 0; dot && edit_group(k); k++) {
        const group_t *g = edit_group(k);
        if (strlen(g->path) != (size_t)(dot - path) || strncmp(g->path, path, (size_t)(dot - path)))
            continue;
        for (int j = 0; j < g->n; j++)
            if (g->f[j].type == FT_DARRAY && !strcmp(g->f[j].key, dot + 1))
                return g->f[j].doc;
    }
    return NULL;
}

int case_io_field_info(int i, case_field_info_t *out)
{
    const group_t *g;
    const field_t *f = field_at(i, &g);
    if (!f)
        return -1;
    out->group = g->path;
    out->key = f->key;
    out->unit = strcmp(f->unit, "-") ? f->unit : "";
    out->doc = f->doc;
    out->numeric = f->type == FT_DOUBLE || f->type == FT_NUM_OR_INF || f->type == FT_INT;
    out->lo = out->numeric ? f->lo : 0;
    out->hi = out->numeric ? f->hi : 0;
    out->lo_open = (f->flags & F_LO_OPEN) != 0;
    out->hi_open = (f->flags & F_HI_OPEN) != 0;
    switch (f->type) {
    case FT_DOUBLE:
    case FT_NUM_OR_INF:
        case_schema_range_text(f, out->range, sizeof out->range);
        break;
    case FT_INT:
        snprintf(out->range, sizeof out->range, "%.0f..%.0f", f->lo, f->hi);
        break;
    case FT_BOOL:
        snprintf(out->range, sizeof out->range, "yes | no");
        break;
    case FT_ENUM: {
        out->range[0] = '\0';
        for (int k = 0; f->names[k]; k++) {
            size_t l = strlen(out->range);
            snprintf(out->range + l, sizeof out->range - l, "%s%s", k ? " | " : "", f->names[k]);
        }
        break;
    }
    default:
        snprintf(out->range, sizeof out->range, "text");
        break;
    }
    return 0;
}

int case_io_field_format(const case_t *c, int i, char *buf, size_t n)
{
    const group_t *g;
    const field_t *f = field_at(i, &g);
    if (!f)
        return -1;
    const char *base = (const char *)c + g->base;
    FILE *m = fmemopen(buf, n, "w");
    if (!m)
        return -1;
    case_schema_put_value(m, f, base, 1);
    fclose(m);
    return 0;
}

int case_io_field_parse(case_t *c, int i, const char *text, err_t *e)
{
    const group_t *g;
    const field_t *f = field_at(i, &g);
    if (!f)
        return err_set(e, SO_ERR_INPUT, "no such field");
    char *base = (char *)c + g->base, *end;
    void *dst = base + f->off;
    char r[128];
    switch (f->type) {
    case FT_DOUBLE:
    case FT_NUM_OR_INF: {
        if (f->type == FT_NUM_OR_INF && !strcmp(text, "inf")) {
            *(double *)dst = INFINITY;
            return SO_OK;
        }
        errno = 0;
        double v = strtod(text, &end);
        case_schema_range_text(f, r, sizeof r);
        if (end != text && !*end && errno == ERANGE && fabs(v) > 1)
            /* strtod's HUGE_VAL: not the value typed, nor "inf" (found by review) */
            return err_set(e, SO_ERR_INPUT,
                           "%s.%s: '%s' refused: beyond the largest number (%.3g): allowed %s",
                           g->path, f->key, text, DBL_MAX, r);
        if (end == text || *end || errno || !case_schema_in_range(f, v))
            return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed %s", g->path, f->key,
                           text, r);
        *(double *)dst = v * f->scale;
        return SO_OK;
    }
    case FT_INT: {
        errno = 0;
        long long v = strtoll(text, &end, 10);
        if (end == text || *end || errno || !case_schema_int_in_range(f, v)) {
            case_schema_int_range_text(f, r, sizeof r);
            return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed integers %s", g->path,
                           f->key, text, r);
        }
        *(int *)dst = (int)v;
        return SO_OK;
    }
    case FT_BOOL:
        if (!strcmp(text, "yes") || !strcmp(text, "true") || !strcmp(text, "1"))
            *(bool *)dst = true;
        else if (!strcmp(text, "no") || !strcmp(text, "false") || !strcmp(text, "0"))
            *(bool *)dst = false;
        else
            return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed yes or no", g->path,
                           f->key, text);
        return SO_OK;
    case FT_ENUM:
        for (int k = 0; f->names[k]; k++)
            if (!strcmp(text, f->names[k])) {
                *(int *)dst = k;
                return SO_OK;
            }
        case_field_info_t info;
        case_io_field_info(i, &info);
        return err_set(e, SO_ERR_INPUT, "%s.%s: '%s' refused: allowed %s", g->path, f->key, text,
                       info.range);
    case FT_STRING: {
        /* the form case_io_field_format shows, "19", reads back as 19 */
        size_t len = strlen(text);
        char unq[256];
        if (len >= 2 && text[0] == '"' && text[len - 1] == '"' && len - 2 < sizeof unq) {
            snprintf(unq, sizeof unq, "%.*s", (int)(len - 2), text + 1);
            text = unq;
        }
        if (strlen(text) >= f->len) /* a top-level key (path "") without the dot */
            return err_set(e, SO_ERR_INPUT, "%s%s%s: longer than %zu characters", g->path,
                           g->path[0] ? "." : "", f->key, f->len - 1);
        strcpy((char *)dst, text);
        return SO_OK;
    }
    }
    return err_set(e, SO_ERR_INPUT, "%s.%s cannot be edited here", g->path, f->key);
}

/* A growing buffer behind a FILE whose failed growth fails the write, so
 * that ferror sees it (glibc's open_memstream drops a write it cannot hold
 * without setting the error flag or errno). */
typedef struct {
    char *buf;
    size_t len, cap;
    int failed; /* a growth failed (errno may say something else by the end) */
} text_sink_t;

static ssize_t sink_write(void *cookie, const char *data, size_t n)
{
    text_sink_t *t = cookie;
    if (t->len + n + 1 > t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 16384;
        while (cap < t->len + n + 1)
            cap *= 2;
        char *b = realloc(t->buf, cap);
        if (!b) {
            t->failed = 1;
            return -1;
        }
        t->buf = b;
        t->cap = cap;
    }
    memcpy(t->buf + t->len, data, n);
    t->len += n;
    t->buf[t->len] = '\0';
    return (ssize_t)n;
}

/* The case as canonical file text (case_io_write into memory): the one
 * serialisation that validation and the digest both read.  *out is malloc'd. */
static int canonical_text(const case_t *c, char **out, err_t *e)
{
    text_sink_t t = {0};
    FILE *m = fopencookie(&t, "w", (cookie_io_functions_t){.write = sink_write});
    if (!m)
        return err_set(e, SO_ERR_RUN, "the case's text: out of memory");
    int rc = case_io_write(m, c, e); /* checks ferror */
    if (fclose(m) != 0 || t.failed)  /* fclose: the last buffered write */
        rc = err_set(e, SO_ERR_RUN, "the case's text: out of memory");
    if (!rc && !t.buf)
        rc = err_set(e, SO_ERR_RUN, "the case's text: empty");
    if (rc) {
        free(t.buf);
        return rc;
    }
    *out = t.buf;
    return SO_OK;
}

int case_io_validate(const case_t *c, err_t *e)
{
    static const char name[] = "edited case";
    char *buf = NULL;
    int rc = canonical_text(c, &buf, e);
    if (!rc) {
        case_t *tmp = malloc(sizeof *tmp);
        rc = tmp ? case_io_load_string(buf, name, tmp, e)
                 : err_set(e, SO_ERR_RUN, "checking the edited case: out of memory");
        free(tmp);
    }
    free(buf);
    /* the line of the canonical text means nothing to the user (no one saw
     * that text), the key does: "KEY: problem" */
    char at[300];
    if (rc && e && e->line > 0 && !strcmp(e->file, name) &&
        snprintf(at, sizeof at, "%s:%d: ", name, e->line) > 0 && !strncmp(e->msg, at, strlen(at))) {
        memmove(e->msg, e->msg + strlen(at), strlen(e->msg + strlen(at)) + 1);
        e->file[0] = '\0';
        e->line = 0;
    }
    return rc;
}

uint64_t case_io_text_hash(const char *text)
{
    uint64_t h = HASH_FNV1A_INIT;
    const char *run = text; /* the text since the last part hashed */
    bool in_string = false;
    for (const char *p = text; *p; p++) {
        if (in_string) {
            if (*p == '\\' && p[1])
                p++; /* an escaped character, a quote included */
            else if (*p == '"')
                in_string = false;
        } else if (*p == '"') {
            in_string = true;
        } else if (*p == '#') {
            const char *end = p;
            while (end > run && (end[-1] == ' ' || end[-1] == '\t'))
                end--;
            h = hash_fnv1a(h, run, (size_t)(end - run));
            while (p[1] && p[1] != '\n')
                p++;
            run = p + 1; /* the newline is the next part's */
        }
    }
    return hash_fnv1a(h, run, strlen(run));
}

int case_io_digest(const case_t *c, char out[CASE_DIGEST_LEN + 1], err_t *e)
{
    char *buf = NULL;
    int rc = canonical_text(c, &buf, e);
    if (rc)
        return err_prefix(e, "the case's digest");
    /* an identity check against accidents (another case, an edited file),
     * not a defence against forgery, so no cryptographic hash */
    uint64_t h = case_io_text_hash(buf);
    free(buf);
    snprintf(out, CASE_DIGEST_LEN + 1, "%016" PRIx64, h);
    return SO_OK;
}
