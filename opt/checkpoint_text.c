/* checkpoint_text — a checkpoint's values written, its file read, the
 * per-item checksums of its nsga2 group (checkpoint_text.h). */
#include "checkpoint_text.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "hash.h"

/* ------------------------------------------------------------ values */

/* The shortest text that reads back to v (csv_format_double: a fifth of one
 * "%.17g", which took 40 % of a quasi-static optimize's CPU when every
 * generation rewrites the memo), with -0 kept (a memo's rows are compared
 * bytewise) and ".0" where it would read as a libconfig integer. */
void ckpt_put_num(FILE *f, double v)
{
    char b[CSV_NUM_LEN + 2];
    if (!isfinite(v)) {
        fputs("0.0", f);
        return;
    }
    if (v == 0 && signbit(v)) {
        fputs("-0.0", f);
        return;
    }
    csv_format_double(b, v);
    if (!strpbrk(b, ".eE"))
        strcat(b, ".0");
    fputs(b, f);
}

void ckpt_put_vec(FILE *f, const char *name, const double *a, int n)
{
    fprintf(f, "  %s = [", name);
    for (int j = 0; j < n; j++) {
        if (j)
            fputs(", ", f);
        ckpt_put_num(f, a[j]);
    }
    fputs("];\n", f);
}

void ckpt_put_rows(FILE *f, const char *name, const double *a, int n, int w)
{
    fprintf(f, "  %s = (", name);
    for (int i = 0; i < n; i++) {
        fputs(i ? ",\n    [" : "\n    [", f);
        for (int j = 0; j < w; j++) {
            if (j)
                fputs(", ", f);
            ckpt_put_num(f, a[(size_t)i * w + j]);
        }
        fputc(']', f);
    }
    fputs(" );\n", f);
}

void ckpt_put_ints(FILE *f, const char *name, const int *a, int n)
{
    fprintf(f, "  %s = [", name);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s%d", i ? ", " : "", a[i]);
    fputs("];\n", f);
}

/* ------------------------------------------------------------ checksums */

void ckpt_sums_init(ckpt_sums_t *s)
{
    memset(s, 0, sizeof *s);
}

/* n bytes into the current item (none before the first). */
static void add(ckpt_sums_t *s, const char *p, size_t n)
{
    if (s->n > 0 && !s->overflow)
        s->sum[s->n - 1] = hash_fnv1a(s->sum[s->n - 1], p, n);
}

static void begin_item(ckpt_sums_t *s)
{
    if (s->n >= CKPT_SUM_MAX_ITEMS) {
        s->overflow = 1;
        return;
    }
    s->name[s->n][0] = '\0';
    s->sum[s->n] = HASH_FNV1A_INIT;
    s->n++;
    s->naming = 1;
}

static void name_char(ckpt_sums_t *s, char c)
{
    if (s->overflow)
        return;
    char *nm = s->name[s->n - 1];
    size_t l = strlen(nm);
    if (l + 1 >= CKPT_SUM_NAME) {
        s->overflow = 1;
        return;
    }
    nm[l] = c;
    nm[l + 1] = '\0';
}

/* One byte of the group: a line "  NAME = ..." begins item NAME (two spaces
 * and a lower-case letter: a continuation row has four spaces), "};" ends
 * the group; the first bytes of a line wait until they say which. */
static void group_byte(ckpt_sums_t *s, char c, long col)
{
    if (col < 2 && c != '\n') {
        s->head[col] = c;
        if (col == 1 && s->head[0] == '}' && c == ';')
            s->phase = 2;
        return;
    }
    if (col <= 2) { /* the line's first bytes are known: whose they are */
        if (col == 2 && s->head[0] == ' ' && s->head[1] == ' ' && islower((unsigned char)c))
            begin_item(s);
        add(s, s->head, (size_t)col);
    }
    if (s->naming && (c == ' ' || c == '=' || c == '\n'))
        s->naming = 0;
    else if (s->naming)
        name_char(s, c);
    add(s, &c, 1);
}

void ckpt_sums_feed(ckpt_sums_t *s, const char *text, size_t n)
{
    static const char start[] = "nsga2 = {";
    for (size_t i = 0; i < n && s->phase < 2; i++) {
        char c = text[i];
        long col = s->col++;
        if (c == '\n')
            s->col = 0;
        if (s->phase == 1) {
            group_byte(s, c, col);
        } else if (col < (long)sizeof start - 1) {
            s->head[0] = col == 0 || s->head[0] ? (c == start[col]) : 0;
        } else if (c == '\n' && col == (long)sizeof start - 1 && s->head[0]) {
            s->phase = 1; /* the line "nsga2 = {" itself: no item's */
        }
    }
}

void ckpt_sums_put(FILE *f, const ckpt_sums_t *s)
{
    fputs("checksums = {\n", f);
    for (int i = 0; i < s->n; i++)
        fprintf(f, "  %s = \"%016" PRIx64 "\";\n", s->name[i], s->sum[i]);
    fputs("};\n", f);
}

int ckpt_sums_add(ckpt_sums_t *s, const char *name, const char *hex, const char *path, err_t *e)
{
    char *end;
    errno = 0;
    unsigned long long v = strtoull(hex, &end, 16);
    if (strlen(hex) != 16 || *end || errno)
        return err_set(e, SO_ERR_INPUT, "%s: checkpoint key checksums.%s: not 16 hex digits", path,
                       name);
    if (s->n >= CKPT_SUM_MAX_ITEMS || strlen(name) >= CKPT_SUM_NAME || !*name)
        return err_set(e, SO_ERR_INPUT,
                       "%s: checkpoint key checksums: over %d entries or a name over %d "
                       "characters",
                       path, CKPT_SUM_MAX_ITEMS, CKPT_SUM_NAME - 1);
    strcpy(s->name[s->n], name);
    s->sum[s->n++] = (uint64_t)v;
    return SO_OK;
}

static int find(const ckpt_sums_t *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (!strcmp(s->name[i], name))
            return i;
    return -1;
}

int ckpt_sums_check(const ckpt_sums_t *have, const ckpt_sums_t *want, const char *path, err_t *e)
{
    if (have->overflow || have->phase != 2)
        return err_set(e, SO_ERR_INPUT,
                       "%s: checkpoint group nsga2: not as written (over %d items, a name over "
                       "%d characters, or no end)",
                       path, CKPT_SUM_MAX_ITEMS, CKPT_SUM_NAME - 1);
    for (int i = 0; i < have->n; i++) {
        int k = find(want, have->name[i]);
        if (k < 0)
            return err_set(e, SO_ERR_INPUT,
                           "%s: checkpoint key %s: no checksum (not written with the "
                           "checkpoint)",
                           path, have->name[i]);
        if (want->sum[k] != have->sum[i])
            return err_set(e, SO_ERR_INPUT,
                           "%s: checkpoint key %s: changed since the checkpoint was written "
                           "(checksum %016" PRIx64 ", the text's %016" PRIx64 ")",
                           path, have->name[i], want->sum[k], have->sum[i]);
    }
    for (int k = 0; k < want->n; k++)
        if (find(have, want->name[k]) < 0)
            return err_set(e, SO_ERR_INPUT,
                           "%s: checkpoint key %s: in checksums but not in the nsga2 group "
                           "(removed since it was written)",
                           path, want->name[k]);
    return SO_OK;
}

/* ------------------------------------------------------------ the file */

/* The line of an @include directive, or 0: libconfig would open the named
 * file unchecked (a FIFO never ends).  The checkpoint writer writes none,
 * and its strings never span a line. */
static int include_line(const char *text)
{
    int line = 1;
    for (const char *p = text; *p; line++) {
        p += strspn(p, " \t");
        if (!strncmp(p, "@include", 8))
            return line;
        const char *nl = strchr(p, '\n');
        if (!nl)
            break;
        p = nl + 1;
    }
    return 0;
}

int ckpt_read_text(const char *path, long long max_bytes, char **out, err_t *e)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return err_set(e, errno == ENOMEM ? SO_ERR_RUN : SO_ERR_INPUT,
                       "%s: cannot open the checkpoint: %s", path, strerror(errno));
    char *buf = NULL;
    size_t len = 0, cap = 0;
    int rc = SO_OK;
    for (;;) {
        if (len + 1 >= cap) {
            size_t ncap = cap ? 2 * cap : 65536;
            char *b = realloc(buf, ncap);
            if (!b) {
                rc = err_set(e, SO_ERR_RUN, "%s: out of memory reading the checkpoint", path);
                break;
            }
            buf = b;
            cap = ncap;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, f);
        len += got;
        if (got == 0 || (long long)len > max_bytes)
            break;
    }
    if (!rc && ferror(f))
        rc = err_set(e, SO_ERR_INPUT, "%s: cannot read the checkpoint: %s", path,
                     strerror(errno ? errno : EIO));
    else if (!rc && (long long)len > max_bytes)
        rc = err_set(e, SO_ERR_INPUT, "%s: over %lld bytes: not a checkpoint", path, max_bytes);
    else if (!rc && memchr(buf, '\0', len))
        rc = err_set(e, SO_ERR_INPUT, "%s: not a text file (a NUL byte)", path);
    int inc = 0;
    if (!rc) {
        buf[len] = '\0';
        if ((inc = include_line(buf)))
            rc = err_set(e, SO_ERR_INPUT, "%s:%d: @include in a checkpoint (not written by one)",
                         path, inc);
    }
    fclose(f);
    if (rc) {
        free(buf);
        return rc;
    }
    *out = buf;
    return SO_OK;
}
