/* cli_measured — measured tables with units (cli_measured.h). */
#include "cli_measured.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "units.h"

/* A header's unit: in brackets ("Velocity [in/s]"), else, for a header that
 * is not one of the aliases as it stands, a unit suffix in the program's own
 * style ("velocity_mm_per_s"); 1 with name and unit, 0 when it states none. */
static int header_unit(const char *header, const char *const *aliases, unit_quantity_t q,
                       char *name, size_t name_len, char *unit, size_t unit_len)
{
    if (units_split_header(header, name, name_len, unit, unit_len))
        return 1;
    for (const char *const *a = aliases; *a; a++)
        if (!strcasecmp(header, *a))
            return 0; /* velocity_m_per_s is the alias itself: --units may still apply */
    return units_split_suffix(q, header, name, name_len, unit, unit_len);
}

/* The column whose header, its unit aside, is one of aliases; -1. */
static int find_with_unit(const csv_table_t *t, const char *const *aliases, unit_quantity_t q)
{
    char name[128], unit[64];
    for (int j = 0; j < csv_table_cols(t); j++)
        if (header_unit(csv_table_name(t, j), aliases, q, name, sizeof name, unit, sizeof unit))
            for (const char *const *a = aliases; *a; a++)
                if (!strcasecmp(name, *a))
                    return j;
    return -1;
}

int cli_measured_column(const csv_table_t *t, const char *columns, const char *units,
                        const char *role, const char *const *aliases, int position,
                        unit_quantity_t q, double *to_si, err_t *e)
{
    char buf[128];
    int j = -1;
    *to_si = 1.0;
    if (!cli_map_get(columns, role, buf, sizeof buf) && csv_table_has_header(t)) {
        err_t ignore = {0};
        j = csv_table_find(t, aliases, &ignore);
        if (j < 0)
            j = find_with_unit(t, aliases, q);
    }
    if (j < 0 && (j = cli_table_column(t, columns, role, aliases, position, e)) < 0)
        return -1;
    char name[128], unit[64], given[64];
    int in_header =
        header_unit(csv_table_name(t, j), aliases, q, name, sizeof name, unit, sizeof unit);
    const char *opt = cli_map_get(units, role, given, sizeof given);
    double fh = 1.0, fo = 1.0;
    if (in_header && units_to_si(q, unit, &fh, e) != SO_OK) {
        err_prefix(e, "%s: column '%s'", csv_table_path(t), csv_table_name(t, j));
        return -1;
    }
    if (opt && units_to_si(q, opt, &fo, e) != SO_OK) {
        err_prefix(e, "--units %s=%s", role, opt);
        return -1;
    }
    if (in_header && opt && fh != fo) {
        err_set(e, SO_ERR_INPUT, "%s: column '%s' is in %s, --units says %s=%s", csv_table_path(t),
                csv_table_name(t, j), unit, role, opt);
        return -1;
    }
    *to_si = in_header ? fh : fo;
    return j;
}

int cli_measured_speed_check(const char *path, const double *v, int n, double to_si, err_t *e)
{
    double top = 0;
    for (int i = 0; i < n; i++)
        top = fmax(top, fabs(v[i]));
    if (top > CLI_MEASURED_SPEED_MAX)
        return err_set(e, SO_ERR_INPUT,
                       "%s: velocities up to %.4g m/s, beyond any damper dyno's (at most %g m/s): "
                       "%s; name the unit in the header ('Velocity [in/s]', 'v (mm/s)') or give "
                       "--units v=in/s",
                       path, top, CLI_MEASURED_SPEED_MAX,
                       to_si == 1.0 ? "a file in mm/s or in/s read as m/s?"
                                    : "is the unit the header or --units gives the file's?");
    if (n > 0 && top < CLI_MEASURED_SPEED_MIN)
        return err_set(e, SO_ERR_INPUT,
                       "%s: no velocity above %.4g m/s (a dyno test reaches at least %g m/s): "
                       "a file in m/s whose header or --units says mm/s?",
                       path, top, CLI_MEASURED_SPEED_MIN);
    return SO_OK;
}

double cli_measured_fit(const double *y, const double *m, int n)
{
    double my = 0, se = 0, syy = 0;
    for (int i = 0; i < n; i++)
        my += y[i];
    my /= n;
    for (int i = 0; i < n; i++) {
        se += (m[i] - y[i]) * (m[i] - y[i]);
        syy += (y[i] - my) * (y[i] - my);
    }
    return syy > 0 ? 100.0 * (1.0 - sqrt(se / syy)) : (se == 0 ? 100.0 : -INFINITY);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int cli_measured_force_check(const char *path, const double *y, const double *m, int n, err_t *e)
{
    /* forces the model gives this many times over (or a fraction of): a file
     * in these units read as newtons, or newtons read as kN */
    static const struct {
        double factor;
        const char *unit;
    } mistakes[] = {{LBF, "lbf"}, {KGF, "kgf"}, {DAN, "daN"}, {KN, "kN"}};
    double *r = malloc(sizeof *r * (size_t)(n > 0 ? n : 1));
    if (!r)
        return err_set(e, SO_ERR_RUN, "out of memory for %d points", n);
    int k = 0;
    for (int i = 0; i < n; i++)
        if (y[i] != 0 && m[i] / y[i] > 0)
            r[k++] = m[i] / y[i];
    qsort(r, (size_t)k, sizeof *r, cmp_double);
    double med = k ? (k % 2 ? r[k / 2] : 0.5 * (r[k / 2 - 1] + r[k / 2])) : NAN;
    free(r);
    double fit = cli_measured_fit(y, m, n);
    for (size_t u = 0; k && fit < 50 && u < sizeof mistakes / sizeof mistakes[0]; u++) {
        double f = mistakes[u].factor;
        for (int inverse = 0; inverse < 2; inverse++) {
            double s = inverse ? 1 / f : f;
            if (fabs(med / s - 1) > 0.1)
                continue;
            char why[96];
            snprintf(why, sizeof why,
                     inverse ? "forces in N read as %s?" : "forces in %s read as N?",
                     mistakes[u].unit);
            return err_set(e, SO_ERR_INPUT,
                           "%s: the model's forces are %.3g times the measured ones (median; fit "
                           "%.1f %%): %s Name the unit in the header ('Force [lbf]', 'F (kN)') "
                           "or give --units F=UNIT",
                           path, med, fit, why);
        }
    }
    return SO_OK;
}
