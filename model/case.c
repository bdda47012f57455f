#include "case.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "csv.h"
#include "units.h"

static const char *const var_label[CASE_NVARS] = {
    "x1 compression thickness", "x2 compression discs",      "x3 rebound thickness",
    "x4 rebound discs",         "x5 top-mount force factor", "x6 top-mount displacement factor",
};

const char *direction_name(direction_t d)
{
    return d == DIR_REBOUND ? "rebound" : "compression";
}

int case_design_from_levels(const case_t *c, const int level[CASE_NVARS], design_t *out, err_t *e)
{
    double v[CASE_NVARS];
    for (int i = 0; i < CASE_NVARS; i++) {
        if (level[i] < 1 || level[i] > c->levels[i].n)
            return err_set(e, SO_ERR_INPUT, "design level %d of %s is outside 1..%d", level[i],
                           var_label[i], c->levels[i].n);
        v[i] = c->levels[i].value[level[i] - 1];
    }
    out->thickness[DIR_COMPRESSION] = v[VAR_HC];
    out->discs[DIR_COMPRESSION] = (int)lround(v[VAR_NC]);
    out->thickness[DIR_REBOUND] = v[VAR_HR];
    out->discs[DIR_REBOUND] = (int)lround(v[VAR_NR]);
    out->force_factor = v[VAR_SF];
    out->displacement_factor = v[VAR_SX];
    return SO_OK;
}

int case_check_level_value(const case_t *c, int var, int level, double value, const char *path,
                           int line, const char *column, err_t *e)
{
    double want = c->levels[var].value[level - 1] / (var == VAR_HC || var == VAR_HR ? MM : 1.0);
    if (fabs(value - want) <= 1e-9 * fmax(1.0, fabs(want)))
        return SO_OK;
    char got_s[CSV_NUM_LEN], want_s[CSV_NUM_LEN];
    return err_set_at(e, SO_ERR_INPUT, path, line, column,
                      "%s in the file, but level %d of x%d in this case is %s: the file was made "
                      "with another design space; read it with its own case (-c)",
                      csv_format_double(got_s, value), level, var + 1,
                      csv_format_double(want_s, want));
}

int case_find_design(const case_t *c, const char *name)
{
    for (int i = 0; i < c->n_designs; i++)
        if (strcmp(c->design[i].name, name) == 0)
            return i;
    return -1;
}

/* A --design that is one word but no design's name: say which names there
 * are, as well as the level form. */
static int not_a_name(const case_t *c, const char *text, err_t *e)
{
    char names[256] = "";
    size_t len = 0;
    for (int i = 0; i < c->n_designs && len < sizeof names; i++) {
        int w = snprintf(names + len, sizeof names - len, "%s%s", i ? ", " : "", c->design[i].name);
        len += w > 0 ? (size_t)w : 0;
    }
    if (c->n_designs == 0)
        return err_set(e, SO_ERR_INPUT,
                       "--design '%s': the case names no designs; give 6 comma-separated level "
                       "numbers (e.g. 3,7,3,4,1,8)",
                       text);
    return err_set(e, SO_ERR_INPUT,
                   "--design '%s': no design of that name in the case (named: %s), nor 6 "
                   "comma-separated level numbers (e.g. 3,7,3,4,1,8)",
                   text, names);
}

int case_parse_levels(const case_t *c, const char *text, int level[CASE_NVARS], err_t *e)
{
    if (!strchr(text, ','))
        return not_a_name(c, text, e);
    const char *p = text;
    for (int i = 0; i < CASE_NVARS; i++) {
        char *end;
        errno = 0;
        long v = strtol(p, &end, 10);
        if (end == p || errno)
            return err_set(e, SO_ERR_INPUT,
                           "--design '%s': expected 6 comma-separated level numbers "
                           "(e.g. 3,7,3,4,1,8)",
                           text);
        if (v < 1 || v > c->levels[i].n) /* before the cast: 4294967299 is no 3 */
            return err_set(e, SO_ERR_INPUT, "--design '%s': x%d's level %ld is outside 1..%d", text,
                           i + 1, v, c->levels[i].n);
        level[i] = (int)v;
        p = end;
        if (i < CASE_NVARS - 1) {
            if (*p != ',')
                return err_set(e, SO_ERR_INPUT,
                               "--design '%s': expected 6 comma-separated level numbers", text);
            p++;
        }
    }
    if (*p != '\0')
        return err_set(e, SO_ERR_INPUT, "--design '%s': trailing text after 6 levels", text);
    design_t d;
    return case_design_from_levels(c, level, &d, e);
}

int case_parse_values(const char *text, design_t *out, err_t *e)
{
    char buf[512];
    if (strlen(text) >= sizeof buf)
        return err_set(e, SO_ERR_INPUT, "--values: too long");
    strcpy(buf, text);
    design_t d = *out;
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
         tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq)
            return err_set(e, SO_ERR_INPUT, "--values: '%s' is not key=value", tok);
        *eq = '\0';
        char *end;
        errno = 0;
        double v = strtod(eq + 1, &end);
        if (end == eq + 1 || *end || errno || !isfinite(v))
            return err_set(e, SO_ERR_INPUT, "--values: '%s' is not a number", eq + 1);
        /* the ranges a case's levels take (case.h), so a value is refused
         * here exactly when a level of it would be (found by review: 1..50
         * discs here, 64 in a case; s_F 1e-300 taken, then no root) */
        if (!strcmp(tok, "h_c") || !strcmp(tok, "h_r")) {
            if (!(v >= CASE_MIN_THICKNESS_MM && v <= CASE_MAX_THICKNESS_MM))
                return err_set(e, SO_ERR_INPUT, "--values: %s = %g mm outside [%g, %g] mm", tok, v,
                               CASE_MIN_THICKNESS_MM, CASE_MAX_THICKNESS_MM);
            d.thickness[tok[2] == 'c' ? DIR_COMPRESSION : DIR_REBOUND] = v * MM;
        } else if (!strcmp(tok, "n_c") || !strcmp(tok, "n_r")) {
            if (v != floor(v) || v < 1 || v > CASE_MAX_DISCS)
                return err_set(e, SO_ERR_INPUT, "--values: %s = %g must be an integer in 1..%d",
                               tok, v, CASE_MAX_DISCS);
            d.discs[tok[2] == 'c' ? DIR_COMPRESSION : DIR_REBOUND] = (int)v;
        } else if (!strcmp(tok, "s_f") || !strcmp(tok, "s_F") || !strcmp(tok, "s_x")) {
            if (!(v >= CASE_MIN_MOUNT_FACTOR && v <= CASE_MAX_MOUNT_FACTOR))
                return err_set(e, SO_ERR_INPUT, "--values: %s = %g outside [%g, %g]", tok, v,
                               CASE_MIN_MOUNT_FACTOR, CASE_MAX_MOUNT_FACTOR);
            if (tok[2] == 'x')
                d.displacement_factor = v;
            else
                d.force_factor = v;
        } else {
            return err_set(e, SO_ERR_INPUT,
                           "--values: unknown key '%s' (allowed: h_c, n_c, h_r, n_r in mm and "
                           "counts; s_F, s_x factors)",
                           tok);
        }
    }
    *out = d;
    return SO_OK;
}
