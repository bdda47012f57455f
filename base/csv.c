#include "csv.h"

#include <stdbool.h>
#include "infile.h"
#include "numfmt.h"
#include "utf8.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

struct csv_table {
    char path[1024];
    int rows, cols, header;
    char **names; /* cols entries when header */
    double *v;    /* rows x cols, NaN for empty cells */
    int *line;    /* rows */
    int *fields;  /* rows: the fields the row had (a short row's missing cells are NaN) */
    /* csv_table_read_text: the cells that are not numbers (NaN in v), by
     * their index row * cols + column, increasing */
    bool text_ok;
    bool decimal_comma; /* ';' separates whatever the first line has (--decimal-comma) */
    long ntext, captext;
    long *text_at;
    char **text;
};

void csv_table_free(csv_table_t *t)
{
    if (!t)
        return;
    if (t->names)
        for (int j = 0; j < t->cols; j++)
            free(t->names[j]);
    free(t->names);
    free(t->v);
    free(t->line);
    free(t->fields);
    for (long k = 0; k < t->ntext; k++)
        free(t->text[k]);
    free(t->text_at);
    free(t->text);
    free(t);
}

/* Keep the text of cell (row, j) (csv_table_read_text); SO_ERR_RUN without
 * memory. */
static int keep_text(csv_table_t *t, int row, int j, const char *s)
{
    if (t->ntext == t->captext) {
        long nc = t->captext ? 2 * t->captext : 64;
        long *at = realloc(t->text_at, sizeof *at * (size_t)nc);
        if (at)
            t->text_at = at;
        char **tx = at ? realloc(t->text, sizeof *tx * (size_t)nc) : NULL;
        if (!tx)
            return SO_ERR_RUN;
        t->text = tx;
        t->captext = nc;
    }
    char *copy = strdup(s);
    if (!copy)
        return SO_ERR_RUN;
    t->text_at[t->ntext] = (long)row * t->cols + j;
    t->text[t->ntext++] = copy;
    return SO_OK;
}

/* Scans p, the rest of a record, from inside a quoted field or not: whether
 * it ends inside one (RFC 4180: a field whose first character after blanks
 * is '"' runs to the next lone '"', separators and line breaks in it its
 * text, "" a quote), its record then going on on the next line; *semi (may
 * be NULL) set when a ';' separates two fields (outside quotes).  A quote
 * inside an unquoted field is text (12" wheel).  Each line is scanned once
 * (a record over many lines had been rescanned from its start: quadratic). */
static bool quotes_open_after(const char *p, const char *seps, bool inside, bool *semi)
{
    for (;;) {
        if (!inside) {
            while (*p == ' ' || *p == '\t')
                p++;
            inside = *p == '"';
            p += inside;
        }
        for (; inside; p++) {
            if (!*p)
                return true;
            if (*p == '"' && p[1] == '"')
                p++;
            else if (*p == '"')
                inside = false;
        }
        p += strcspn(p, seps);
        if (!*p)
            return false;
        if (*p == ';' && semi)
            *semi = true;
        p++;
    }
}

/* A field of a decimal-comma file (';' separates) that reads as a number
 * with its ',' as '.' ("0,13") gets '.'; any other keeps its commas (a
 * header's or a note's text). */
static void decimal_comma(char *s)
{
    char buf[64];
    size_t n = strlen(s);
    if (!strchr(s, ',') || n >= sizeof buf)
        return;
    for (size_t i = 0; i <= n; i++)
        buf[i] = s[i] == ',' ? '.' : s[i];
    char *end;
    (void)strtod(buf, &end);
    if (end != buf && *end == '\0')
        memcpy(s, buf, n);
}

/* Split record line in place into fields (at most max); returns the count,
 * or -1 with *bad at text after a quoted field's closing quote.  seps: ",;"
 * or, in a file of decimal commas, ";" alone.  A quoted field (quotes_open_after)
 * loses its quotes, "" reads as one; an unquoted one its blanks around. */
static int split(char *line, char **field, int max, const char *seps, const char **bad)
{
    int n = 0;
    char *s = line;
    for (;;) {
        while (*s == ' ' || *s == '\t')
            s++;
        if (n < max)
            field[n] = s;
        n++;
        char *end, sep;
        if (*s == '"') { /* unquote in place: the text only shrinks */
            char *r = s + 1, *w = s;
            while (*r && !(*r == '"' && r[1] != '"')) {
                if (*r == '"') /* "" */
                    r++;
                *w++ = *r++;
            }
            end = *r ? r + 1 : r; /* past the closing quote (the lines were joined) */
            while (*end == ' ' || *end == '\t')
                end++;
            if (*end && !strchr(seps, *end)) {
                *bad = end;
                return -1;
            }
            sep = *end;
            *w = '\0';
        } else {
            end = s + strcspn(s, seps);
            sep = *end;
            char *t = end;
            while (t > s && isspace((unsigned char)t[-1]))
                t--;
            *t = '\0';
        }
        if (!sep)
            break;
        s = end + 1;
    }
    return n;
}

/* 1: a number (finite or not), 0: empty, -1: not a number. */
static int parse_num(const char *s, double *v)
{
    if (!*s) {
        *v = NAN;
        return 0;
    }
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (end != s && *end == '\0') ? 1 : -1;
}

static int grow(csv_table_t *t, int *cap)
{
    int nc = *cap ? *cap * 2 : 256;
    double *v = realloc(t->v, sizeof *v * (size_t)nc * (size_t)t->cols);
    if (!v)
        return -1;
    t->v = v;
    int *l = realloc(t->line, sizeof *l * (size_t)nc);
    if (!l)
        return -1;
    t->line = l;
    int *nf = realloc(t->fields, sizeof *nf * (size_t)nc);
    if (!nf)
        return -1;
    t->fields = nf;
    *cap = nc;
    return 0;
}

/* Cell text s as a message shows it (buf, n bytes): at most 40 characters
 * ("..." after), a control byte or one that begins no UTF-8 character as
 * \xNN (a binary file's bytes had gone to the terminal as they were, and a
 * 2 MB number had pushed the reason out of the message). */
static const char *shown(const char *s, char *buf, size_t n)
{
    size_t w = 0;
    int chars = 0;
    while (*s && chars < 40 && w + 8 < n) {
        size_t k = utf8_valid(s);
        unsigned char c = (unsigned char)*s;
        if (k == 0 || c < 0x20 || c == 0x7f) {
            w += (size_t)snprintf(buf + w, n - w, "\\x%02X", c);
            s++;
        } else {
            memcpy(buf + w, s, k);
            w += k;
            s += k;
        }
        chars++;
    }
    buf[w] = '\0';
    if (*s && w + 4 < n)
        memcpy(buf + w, "...", 4);
    return buf;
}

/* The header line's n names (a name given twice is refused where it is
 * looked up, csv_table_find: a dyno's export may repeat a channel nothing
 * reads). */
static int take_header(csv_table_t *t, char **field, int n, err_t *e)
{
    t->header = 1;
    t->cols = n;
    t->names = calloc((size_t)n, sizeof *t->names);
    if (!t->names)
        return err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
    for (int j = 0; j < n; j++)
        if (!(t->names[j] = strdup(field[j])))
            return err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
    return 0;
}

/* Data line lineno (n fields) as row t->rows: missing cells NAN, a cell that
 * is not a finite number an error naming its column. */
static int store_row(csv_table_t *t, char **field, int n, int lineno, err_t *e)
{
    double *row = t->v + (size_t)t->rows * (size_t)t->cols;
    for (int j = 0; j < t->cols; j++) {
        row[j] = NAN;
        if (j >= n)
            continue;
        int k = parse_num(field[j], &row[j]);
        if (k < 0 && t->text_ok) {
            row[j] = NAN;
            if (keep_text(t, t->rows, j, field[j]))
                return err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
            continue;
        }
        char key[400], buf[400]; /* the header's name shown escaped, as the cell */
        const char *col = t->header && t->names[j][0] ? shown(t->names[j], key, sizeof key) : NULL;
        if (!col) {
            snprintf(key, sizeof key, "column %d", j + 1);
            col = key;
        }
        if (k < 0)
            return err_set_at(e, SO_ERR_INPUT, t->path, lineno, col, "'%s' is not a number",
                              shown(field[j], buf, sizeof buf));
        if (k > 0 && !isfinite(row[j]))
            return err_set_at(e, SO_ERR_INPUT, t->path, lineno, col, "'%s' is not a finite number",
                              shown(field[j], buf, sizeof buf));
    }
    t->fields[t->rows] = n;
    t->line[t->rows++] = lineno;
    return SO_OK;
}

enum { CSV_MAX_FIELDS = 4096 };

/* *buf of *cap bytes holding at least need: doubled (a record over many
 * lines costs its length); -1 without memory. */
static int reserve(char **buf, size_t *cap, size_t need)
{
    if (need <= *cap)
        return 0;
    size_t nc = need > 2 * *cap ? need : 2 * *cap;
    char *r = realloc(*buf, nc);
    if (!r)
        return -1;
    *buf = r;
    *cap = nc;
    return 0;
}

/* getline's got bytes hold a NUL: no text file (the line's strings stop at it). */
static bool has_nul(const char *line, ssize_t got)
{
    return got >= 0 && (size_t)got != strlen(line);
}

static int read_rows(csv_table_t *t, FILE *f, err_t *e)
{
    char *line = NULL;
    size_t len = 0;
    int lineno = 0, cap = 0, rc = SO_OK, semi = -1;
    char **field = malloc(sizeof *field * CSV_MAX_FIELDS);
    if (!field)
        return err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
    char *rec = NULL; /* a record whose quoted field goes on over lines, joined */
    size_t rec_cap = 0;
    ssize_t got;
    while ((got = getline(&line, &len, f)) >= 0) {
        lineno++;
        char *p = line;
        if (has_nul(line, got)) {
            rc = err_set_at(e, SO_ERR_INPUT, t->path, lineno, NULL, "not a text file (a NUL byte)");
            break;
        }
        if (lineno == 1 && (unsigned char)p[0] == 0xEF && (unsigned char)p[1] == 0xBB &&
            (unsigned char)p[2] == 0xBF)
            p += 3; /* UTF-8 byte-order mark (spreadsheet exports) */
        p[strcspn(p, "\r\n")] = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\0')
            continue;
        if (semi < 0 && t->decimal_comma)
            semi = 1;
        if (semi < 0) {        /* the first line decides: ';' separates, ',' is a decimal point */
            bool seen = false; /* a ';' between fields, not one quoted in a note */
            (void)quotes_open_after(p, ",;", false, &seen);
            semi = seen;
        }
        const char *seps = semi ? ";" : ","; /* a ';' in a comma file's cell is its text */
        int start = lineno;
        if (quotes_open_after(p, seps, false, NULL)) {
            size_t used = strlen(p);
            bool open = true, stop = false;
            if (reserve(&rec, &rec_cap, used + 1)) {
                rc = err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
                break;
            }
            memcpy(rec, p, used + 1);
            while (open) {
                ssize_t more = getline(&line, &len, f);
                if (has_nul(line, more)) {
                    rc = err_set_at(e, SO_ERR_INPUT, t->path, lineno + 1, NULL,
                                    "not a text file (a NUL byte)");
                    stop = true;
                    break;
                }
                if (more < 0) {
                    if (feof(f) && !ferror(f))
                        rc = err_set_at(e, SO_ERR_INPUT, t->path, start, NULL,
                                        "a quoted field is not closed (no '\"' before the end "
                                        "of the file)");
                    stop = true; /* else a read error or no memory: said below */
                    break;
                }
                lineno++;
                line[strcspn(line, "\r\n")] = '\0';
                size_t add = strlen(line);
                if (reserve(&rec, &rec_cap, used + add + 2)) {
                    rc = err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
                    stop = true;
                    break;
                }
                rec[used++] = '\n'; /* the line break is the field's text */
                memcpy(rec + used, line, add + 1);
                used += add;
                open = quotes_open_after(line, seps, true, NULL);
            }
            if (stop)
                break;
            p = rec;
        }
        const char *bad = NULL;
        int n = split(p, field, CSV_MAX_FIELDS, seps, &bad);
        if (n < 0) {
            /* the line of the text in a record over several: the record's last
             * less the line breaks after it (split has left those as they were) */
            int at = lineno;
            for (const char *q = bad; *q; q++)
                at -= *q == '\n';
            char sb[400];
            rc = err_set_at(e, SO_ERR_INPUT, t->path, at, NULL,
                            "text after a quoted field's closing quote: '%s'",
                            shown(bad, sb, sizeof sb));
            break;
        }
        if (semi) /* "0,13" is 0.13 */
            for (int j = 0; j < n && j < CSV_MAX_FIELDS; j++)
                decimal_comma(field[j]);
        if (n > CSV_MAX_FIELDS) {
            rc = err_set_at(e, SO_ERR_INPUT, t->path, start, NULL, "more than %d columns",
                            CSV_MAX_FIELDS);
            break;
        }
        if (t->cols == 0) { /* the first line: header or data? */
            int text = 0;
            for (int j = 0; j < n; j++) {
                double v;
                text |= parse_num(field[j], &v) < 0;
            }
            if (text) {
                if ((rc = take_header(t, field, n, e)))
                    break;
                continue;
            }
            t->cols = n;
        }
        int extra = 0; /* fields past the header's with text (blank ones: a trailing ',') */
        for (int j = t->cols; j < n && j < CSV_MAX_FIELDS; j++)
            extra += field[j][0] != '\0';
        if (extra) { /* never a value in the wrong column (it took the first ones) */
            rc = err_set_at(e, SO_ERR_INPUT, t->path, start, NULL, "%d fields, but the %s has %d%s",
                            n, t->header ? "header" : "first row", t->cols,
                            semi ? ""
                                 : " (decimal commas? a file that writes 0,13 separates its "
                                   "fields with ';')");
            break;
        }
        if (t->rows == cap && grow(t, &cap)) {
            rc = err_set(e, SO_ERR_RUN, "%s: out of memory", t->path);
            break;
        }
        if ((rc = store_row(t, field, n, start, e)))
            break;
    }
    /* getline's -1 before the end: a read error, or its buffer's growth failed */
    if (!rc && ferror(f))
        rc = err_set(e, SO_ERR_INPUT, "%s: read error: %s", t->path, strerror(errno));
    else if (!rc && !feof(f))
        rc = err_set(e, SO_ERR_RUN, "%s: line %d: out of memory", t->path, lineno + 1);
    free(rec);
    free(field);
    free(line);
    return rc;
}

static int table_read(const char *path, bool text_ok, bool decimal_comma, csv_table_t **out,
                      err_t *e)
{
    *out = NULL;
    int rc = infile_check(path, CSV_MAX_BYTES, "a CSV", NULL, e);
    if (rc)
        return rc;
    FILE *f = fopen(path, "r");
    if (!f)
        return err_set(e, SO_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    csv_table_t *t = calloc(1, sizeof *t);
    if (!t) {
        fclose(f);
        return err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    }
    snprintf(t->path, sizeof t->path, "%s", path);
    t->text_ok = text_ok;
    t->decimal_comma = decimal_comma;
    rc = read_rows(t, f, e);
    fclose(f);
    if (rc) {
        csv_table_free(t);
        return rc;
    }
    *out = t;
    return SO_OK;
}

int csv_table_read(const char *path, csv_table_t **out, err_t *e)
{
    return table_read(path, false, false, out, e);
}

int csv_table_read_text(const char *path, csv_table_t **out, err_t *e)
{
    return table_read(path, true, false, out, e);
}

int csv_table_read_decimal_comma(const char *path, csv_table_t **out, err_t *e)
{
    return table_read(path, true, true, out, e);
}

const char *csv_table_text(const csv_table_t *t, int i, int j)
{
    long key = (long)i * t->cols + j, lo = 0, hi = t->ntext;
    while (lo < hi) { /* text_at increases: cells are kept in file order */
        long mid = lo + (hi - lo) / 2;
        if (t->text_at[mid] < key)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < t->ntext && t->text_at[lo] == key ? t->text[lo] : NULL;
}

const char *csv_table_path(const csv_table_t *t)
{
    return t->path;
}

int csv_table_rows(const csv_table_t *t)
{
    return t->rows;
}

int csv_table_cols(const csv_table_t *t)
{
    return t->cols;
}

int csv_table_has_header(const csv_table_t *t)
{
    return t->header;
}

const char *csv_table_name(const csv_table_t *t, int j)
{
    return t->header && j >= 0 && j < t->cols ? t->names[j] : "";
}

int csv_table_find(const csv_table_t *t, const char *const *names, err_t *e)
{
    int found = -1;
    for (int j = 0; t->header && j < t->cols; j++)
        for (const char *const *n = names; *n; n++)
            if (strcasecmp(t->names[j], *n) == 0) {
                if (found >= 0) { /* which one? (the first had been taken silently) */
                    char b1[400], b2[400];
                    err_set(e, SO_ERR_INPUT,
                            "%s: columns %d ('%s') and %d ('%s') both match '%s': rename one",
                            t->path, found + 1, shown(t->names[found], b1, sizeof b1), j + 1,
                            shown(t->names[j], b2, sizeof b2), names[0]);
                    return -1;
                }
                found = j;
                break;
            }
    if (found >= 0)
        return found;
    char have[512] = "";
    size_t len = 0;
    for (int j = 0; t->header && j < t->cols && len < sizeof have; j++) {
        char buf[400];
        len += (size_t)snprintf(have + len, sizeof have - len, "%s%s", j ? ", " : "",
                                shown(t->names[j], buf, sizeof buf));
    }
    err_set(e, SO_ERR_INPUT, "%s: no column '%s'%s%s%s", t->path, names[0],
            t->header ? " (the file has: " : " (the file has no header line)", have,
            t->header ? ")" : "");
    return -1;
}

int csv_table_line(const csv_table_t *t, int i)
{
    return i >= 0 && i < t->rows ? t->line[i] : 0;
}

double csv_table_value(const csv_table_t *t, int i, int j)
{
    if (i < 0 || i >= t->rows || j < 0 || j >= t->cols)
        return NAN;
    return t->v[(size_t)i * (size_t)t->cols + (size_t)j];
}

int csv_table_number(const csv_table_t *t, int i, int j, int integral, double *v, err_t *e)
{
    double x = csv_table_value(t, i, j);
    char key[400];
    const char *col = csv_table_name(t, j);
    if (!col[0])
        snprintf(key, sizeof key, "column %d", j + 1);
    col = col[0] ? shown(col, key, sizeof key) : key;
    const char *text = csv_table_text(t, i, j);
    char buf[400];
    if (text) /* a text cell (csv_table_read_text) in a column that is used */
        return err_set_at(e, SO_ERR_INPUT, t->path, csv_table_line(t, i), col,
                          "'%s' is not a number", shown(text, buf, sizeof buf));
    if (isnan(x) && i >= 0 && i < t->rows && j >= t->fields[i])
        return err_set_at(e, SO_ERR_INPUT, t->path, csv_table_line(t, i), col,
                          "the row ends after %d field%s (column %d of %d is missing)",
                          t->fields[i], t->fields[i] == 1 ? "" : "s", j + 1, t->cols);
    if (isnan(x))
        return err_set_at(e, SO_ERR_INPUT, t->path, csv_table_line(t, i), col, "empty cell");
    if (integral && x != floor(x))
        return err_set_at(e, SO_ERR_INPUT, t->path, csv_table_line(t, i), col,
                          "%.17g is not a whole number", x);
    *v = x;
    return SO_OK;
}

int csv_read_table(const char *path, int ncols, double **cols, int max_rows, int *rows, err_t *e)
{
    csv_table_t *t;
    int rc = csv_table_read(path, &t, e);
    if (rc)
        return rc;
    int n = t->rows;
    if (n == 0)
        rc = err_set(e, SO_ERR_INPUT, "%s: no data rows", path);
    else if (t->cols < ncols)
        rc = err_set_at(e, SO_ERR_INPUT, path, t->line[0], NULL,
                        "expected %d numbers separated by commas", ncols);
    else if (n > max_rows)
        rc = err_set_at(e, SO_ERR_INPUT, path, t->line[max_rows], NULL, "more than %d rows",
                        max_rows);
    for (int i = 0; !rc && i < n; i++)
        for (int c = 0; c < ncols && !rc; c++)
            if (csv_table_number(t, i, c, 0, &cols[c][i], e))
                rc = SO_ERR_INPUT;
    if (!rc)
        *rows = n;
    csv_table_free(t);
    return rc;
}

/* The digits of numfmt_shortest laid out as printf's %.Ng lays out N
 * significant digits (N their count): fixed for decimal exponents -4 <= E <
 * N, d.ddde+XX otherwise; and whole numbers below 1e15 always fixed. */
const char *csv_format_double(char buf[CSV_NUM_LEN], double v)
{
    if (isnan(v))
        return strcpy(buf, "nan");
    if (isinf(v))
        return strcpy(buf, v > 0 ? "inf" : "-inf");
    if (v == 0) /* -0 prints as 0 */
        return strcpy(buf, "0");
    numfmt_decimal_t d = numfmt_shortest(v);
    char dig[20];
    int n = 0;
    for (uint64_t x = d.digits; x; x /= 10)
        n++;
    for (int i = n - 1; i >= 0; i--, d.digits /= 10)
        dig[i] = (char)('0' + d.digits % 10);
    int e = n - 1 + d.exp10; /* v = d.ddd 10^e */
    char *p = buf;
    if (v < 0)
        *p++ = '-';
    if ((e >= -4 && e < n) || (e >= 0 && e < 15)) {
        if (e < 0) {
            *p++ = '0';
            *p++ = '.';
            for (int i = 0; i < -e - 1; i++)
                *p++ = '0';
            memcpy(p, dig, (size_t)n);
            p += n;
        } else {
            for (int i = 0; i < n || i <= e; i++) {
                if (i == e + 1)
                    *p++ = '.';
                *p++ = i < n ? dig[i] : '0';
            }
        }
    } else {
        *p++ = dig[0];
        if (n > 1)
            *p++ = '.';
        memcpy(p, dig + 1, (size_t)(n - 1));
        p += n - 1;
        *p++ = 'e';
        *p++ = e < 0 ? '-' : '+';
        int a = e < 0 ? -e : e;
        if (a >= 100)
            *p++ = (char)('0' + a / 100);
        *p++ = (char)('0' + a / 10 % 10);
        *p++ = (char)('0' + a % 10);
    }
    *p = '\0';
    return buf;
}

void csv_put_double(FILE *f, double v)
{
    char buf[CSV_NUM_LEN];
    fputs(csv_format_double(buf, v), f);
}

void csv_put_text(FILE *f, const char *s, bool always)
{
    size_t n = strlen(s);
    bool blank_end = n && (strchr(" \t", s[0]) || strchr(" \t", s[n - 1])); /* the reader trims */
    if (!always && !blank_end && !s[strcspn(s, ",;\"\r\n")]) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}
