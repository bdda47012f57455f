#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int csv_read_table(const char *path, int ncols, double **cols, int max_rows, int *rows, err_t *e)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return err_set(e, SO_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    char line[4096];
    int lineno = 0, n = 0, rc = SO_OK, seen_data = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || *p == '\0')
            continue;
        double v[64];
        int k = 0, numeric = 1;
        for (char *s = p; k < ncols && k < 64;) {
            char *end;
            errno = 0;
            v[k] = strtod(s, &end);
            if (end == s || errno || !isfinite(v[k])) {
                numeric = 0;
                break;
            }
            k++;
            while (*end == ' ' || *end == '\t')
                end++;
            if (*end == ',' || *end == ';')
                end++;
            else if (k < ncols) {
                numeric = 0;
                break;
            }
            s = end;
        }
        if (!numeric) {
            if (!seen_data) {
                seen_data = 1; /* header line */
                continue;
            }
            rc = err_set(e, SO_ERR_INPUT, "%s:%d: expected %d numbers separated by commas", path,
                         lineno, ncols);
            goto cleanup;
        }
        seen_data = 1;
        if (n >= max_rows) {
            rc = err_set(e, SO_ERR_INPUT, "%s:%d: more than %d rows", path, lineno, max_rows);
            goto cleanup;
        }
        for (int c = 0; c < ncols; c++)
            cols[c][n] = v[c];
        n++;
    }
    if (n == 0)
        rc = err_set(e, SO_ERR_INPUT, "%s: no data rows", path);
    *rows = n;
cleanup:
    fclose(f);
    return rc;
}

void csv_put_double(FILE *f, double v)
{
    char buf[40];
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            break;
    }
    fputs(buf, f);
}
