/* case_tables — the tables of a case file (case_load.h): Tables 4 and 5's
 * bands, the design space of eq. 15, the named designs and the s-N points,
 * each row checked as it is read. */
#include <math.h>
#include <string.h>

#include "bands.h"
#include "case_load.h"
#include "case_schema.h"
#include "units.h"

static const char *const band_keys[] = {"velocity_m_per_s", "min_N", "nominal_N", "max_N",
                                        "tolerance_pct",    NULL};
static const char *const design_keys[] = {"name", "levels", "note", NULL};
static const char *const sn_point_keys[] = {"stress_MPa", "cycles", NULL};

int case_load_bands(const case_load_ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *b = config_lookup(cfg, "bands");
    if (!b)
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing group 'bands' (Tables 4 and 5)", x->file);
    int rc = case_load_need_type(x, b, config_setting_is_group(b), "a group { }");
    static const char *const dirs[] = {"rebound", "compression", NULL};
    if (rc || (rc = case_load_check_unknown(x, b, dirs, -1, NULL)))
        return rc;
    for (int k = 0; k < DIR_COUNT; k++) {
        config_setting_t *l;
        if ((rc = case_load_require(x, b, dirs[k], &l)))
            return rc;
        if ((rc = case_load_need_type(x, l, config_setting_is_list(l), "a list ( ) of band rows")))
            return rc;
        int n = config_setting_length(l);
        if (n < 1 || n > CASE_MAX_BAND_ROWS)
            return case_load_fail(x, l, "needs 1..%d rows, found %d", CASE_MAX_BAND_ROWS, n);
        band_t *band = &c->band[k];
        band->n = n;
        for (int i = 0; i < n; i++) {
            config_setting_t *r = config_setting_get_elem(l, (unsigned)i);
            if ((rc = case_load_need_type(x, r, config_setting_is_group(r),
                                          "a row { velocity_m_per_s = ...; min_N = ...; ... }")))
                return rc;
            if ((rc = case_load_check_unknown(x, r, band_keys, -1, NULL)))
                return rc;
            band_row_t *row = &band->row[i];
            if ((rc = case_load_get_num(x, r, bands_field_key(BAND_VELOCITY), &row->velocity)) ||
                (rc = case_load_get_num(x, r, bands_field_key(BAND_MIN), &row->fmin)) ||
                (rc = case_load_get_num(x, r, bands_field_key(BAND_NOMINAL), &row->fnom)) ||
                (rc = case_load_get_num(x, r, bands_field_key(BAND_MAX), &row->fmax)) ||
                (rc = case_load_get_num(x, r, bands_field_key(BAND_TOLERANCE), &row->tol_pct)))
                return rc;
            /* the next row is not read yet: check against the rows so far */
            band->n = i + 1;
            err_t why = {0};
            band_field_t at;
            if (bands_check_row(band, i, &at, &why))
                return case_load_fail(x, config_setting_get_member(r, bands_field_key(at)), "%s",
                                      why.msg);
        }
    }
    return SO_OK;
}

int case_load_design_space(const case_load_ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *g = config_lookup(cfg, "design_space");
    if (!g)
        return err_set(x->e, SO_ERR_INPUT,
                       "%s:1: missing group 'design_space' (levels of x1..x6, eq. 15)", x->file);
    int rc = case_load_need_type(x, g, config_setting_is_group(g), "a group { }");
    if (rc || (rc = case_load_check_unknown(x, g, case_schema_var_keys, CASE_NVARS, NULL)))
        return rc;
    for (int v = 0; v < CASE_NVARS; v++) {
        config_setting_t *a;
        if ((rc = case_load_require(x, g, case_schema_var_keys[v], &a)))
            return rc;
        int t = config_setting_type(a);
        if ((rc = case_load_need_type(x, a, t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST,
                                      "an array [ ] of levels")))
            return rc;
        int n = config_setting_length(a);
        if (n < 1 || n > CASE_MAX_LEVELS)
            return case_load_fail(x, a,
                                  "needs 1..%d levels, found %d (an empty level list leaves "
                                  "nothing to choose)",
                                  CASE_MAX_LEVELS, n);
        int is_count = v == VAR_NC || v == VAR_NR;
        int is_thick = v == VAR_HC || v == VAR_HR;
        c->levels[v].n = n;
        for (int i = 0; i < n; i++) {
            config_setting_t *el = config_setting_get_elem(a, (unsigned)i);
            int et = config_setting_type(el);
            if (is_count) {
                if ((rc = case_load_need_type(x, el,
                                              et == CONFIG_TYPE_INT || et == CONFIG_TYPE_INT64,
                                              "an integer disc count")))
                    return rc;
                long long k = config_setting_get_int64(el);
                if (k < 1 || k > CASE_MAX_DISCS)
                    return case_load_fail(x, el, "disc count %lld out of range (allowed 1..%d)", k,
                                          CASE_MAX_DISCS);
                c->levels[v].value[i] = (double)k;
            } else {
                if ((rc = case_load_need_type(x, el, case_load_is_number(el), "a number")))
                    return rc;
                double val = case_load_num_value(el);
                double hi = is_thick ? CASE_MAX_THICKNESS_MM : CASE_MAX_MOUNT_FACTOR;
                double lo = is_thick ? CASE_MIN_THICKNESS_MM : CASE_MIN_MOUNT_FACTOR;
                if (!(val >= lo && val <= hi))
                    return case_load_fail(x, el, "level %g out of range (allowed [%g, %g]%s)", val,
                                          lo, hi, is_thick ? " mm" : "");
                c->levels[v].value[i] = is_thick ? val * MM : val;
            }
            /* a value given twice is the same designs twice: an enumeration
             * evaluated them again and a front could hold both (found by a
             * probe of bad inputs: [1, ..., 7, 7, 9, 10] was taken) */
            for (int j = 0; j < i; j++)
                if (c->levels[v].value[j] == c->levels[v].value[i])
                    return case_load_fail(x, el,
                                          "level %d repeats level %d's value %g: each level "
                                          "of a variable is another value",
                                          i + 1, j + 1,
                                          is_thick ? c->levels[v].value[i] / MM
                                                   : c->levels[v].value[i]);
        }
    }
    return SO_OK;
}

int case_load_designs(const case_load_ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *l = config_lookup(cfg, "designs");
    if (!l)
        return err_set(x->e, SO_ERR_INPUT, "%s:1: missing list 'designs'", x->file);
    int rc = case_load_need_type(x, l, config_setting_is_list(l), "a list ( ) of designs");
    if (rc)
        return rc;
    int n = config_setting_length(l);
    if (n < 1 || n > CASE_MAX_DESIGNS)
        return case_load_fail(x, l, "needs 1..%d designs, found %d", CASE_MAX_DESIGNS, n);
    c->n_designs = n;
    for (int i = 0; i < n; i++) {
        config_setting_t *d = config_setting_get_elem(l, (unsigned)i);
        named_design_t *nd = &c->design[i];
        if ((rc = case_load_need_type(x, d, config_setting_is_group(d),
                                      "a design { name = ...; levels = [...]; }")))
            return rc;
        if ((rc = case_load_check_unknown(x, d, design_keys, -1, NULL)))
            return rc;
        config_setting_t *s;
        if ((rc = case_load_require(x, d, "name", &s)) ||
            (rc = case_load_need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING,
                                      "a string")))
            return rc;
        const char *nm = config_setting_get_string(s);
        if (!nm[0] || strlen(nm) >= sizeof nd->name)
            return case_load_fail(x, s, "design name must have 1..%zu characters",
                                  sizeof nd->name - 1);
        for (int j = 0; j < i; j++)
            if (!strcmp(c->design[j].name, nm))
                return case_load_fail(x, s, "design name \"%s\" is used twice", nm);
        strcpy(nd->name, nm);
        nd->note[0] = '\0';
        if ((s = config_setting_get_member(d, "note"))) {
            if ((rc = case_load_need_type(x, s, config_setting_type(s) == CONFIG_TYPE_STRING,
                                          "a string")))
                return rc;
            const char *t = config_setting_get_string(s);
            if (strlen(t) >= sizeof nd->note)
                return case_load_fail(x, s, "note longer than %zu characters", sizeof nd->note - 1);
            strcpy(nd->note, t);
        }
        if ((rc = case_load_require(x, d, "levels", &s)))
            return rc;
        int t = config_setting_type(s);
        if ((rc = case_load_need_type(x, s, t == CONFIG_TYPE_ARRAY || t == CONFIG_TYPE_LIST,
                                      "an array of 6 level indices")))
            return rc;
        if (config_setting_length(s) != CASE_NVARS)
            return case_load_fail(x, s, "needs %d level indices (x1..x6), found %d", CASE_NVARS,
                                  config_setting_length(s));
        for (int v = 0; v < CASE_NVARS; v++) {
            config_setting_t *el = config_setting_get_elem(s, (unsigned)v);
            int et = config_setting_type(el);
            if ((rc = case_load_need_type(x, el, et == CONFIG_TYPE_INT || et == CONFIG_TYPE_INT64,
                                          "an integer level index")))
                return rc;
            long long k = config_setting_get_int64(el);
            if (k < 1 || k > c->levels[v].n)
                return case_load_fail(x, el,
                                      "level x%d = %lld is outside design_space.%s (allowed 1..%d)",
                                      v + 1, k, case_schema_var_keys[v], c->levels[v].n);
            nd->level[v] = (int)k;
        }
    }
    return SO_OK;
}

int case_load_sn_points(const case_load_ctx_t *x, const config_t *cfg, case_t *c)
{
    config_setting_t *l = config_lookup(cfg, "fatigue.points");
    c->sn.n_points = 0;
    if (!l)
        return SO_OK; /* optional: the power law alone */
    int rc = case_load_need_type(x, l, config_setting_is_list(l), "a list ( ) of s-N points");
    if (rc)
        return rc;
    int n = config_setting_length(l);
    if (n == 0)
        return SO_OK;
    if (n < 2 || n > CASE_MAX_SN_POINTS)
        return case_load_fail(x, l, "needs 0 or 2..%d points, found %d", CASE_MAX_SN_POINTS, n);
    for (int i = 0; i < n; i++) {
        config_setting_t *p = config_setting_get_elem(l, (unsigned)i);
        if ((rc = case_load_need_type(x, p, config_setting_is_group(p),
                                      "a point { stress_MPa = ...; cycles = ...; }")) ||
            (rc = case_load_check_unknown(x, p, sn_point_keys, -1, NULL)))
            return rc;
        double s, nc;
        if ((rc = case_load_get_num(x, p, "stress_MPa", &s)) ||
            (rc = case_load_get_num(x, p, "cycles", &nc)))
            return rc;
        if (!(s > 0) || !(nc >= 1))
            return case_load_fail(x, p, "stress must be > 0 MPa and cycles >= 1");
        if (i > 0 && !(s * MPA > c->sn.point_stress[i - 1]))
            return case_load_fail(x, p, "stresses must increase");
        if (i > 0 && !(nc <= c->sn.point_cycles[i - 1]))
            return case_load_fail(x, p, "cycles must not increase with stress");
        c->sn.point_stress[i] = s * MPA;
        c->sn.point_cycles[i] = nc;
    }
    c->sn.n_points = n;
    return SO_OK;
}

/* valves.*.stack (model.md §5.2): the entries from the seat outwards, their
 * keys as the schema gives them (case_schema_shim_fields); one entry is the
 * design's, and the list must make a stack on its valve. */
static int load_stack_entry(const case_load_ctx_t *x, config_setting_t *s, shim_entry_t *en)
{
    const char *keys[8];
    for (int i = 0; i < case_schema_n_shim_fields; i++)
        keys[i] = case_schema_shim_fields[i].key;
    int rc =
        case_load_need_type(x, s, config_setting_is_group(s),
                            "an entry { diameter_mm = ...; thickness_mm = ...; count = ...; }");
    if (rc || (rc = case_load_check_unknown(x, s, keys, case_schema_n_shim_fields, NULL)))
        return rc;
    for (int i = 0; i < case_schema_n_shim_fields; i++)
        if ((rc = case_load_field(x, s, &case_schema_shim_fields[i], (char *)en)))
            return rc;
    static const char *const design_set[] = {"thickness_mm", "count"};
    for (int i = 0; i < 2; i++) {
        config_setting_t *m = config_setting_get_member(s, design_set[i]);
        if (en->design && m)
            return case_load_fail(x, m, "the design sets it (design = true): remove it");
        if (!en->design && !m)
            return case_load_fail(x, s, "missing key '%s'", design_set[i]);
    }
    return SO_OK;
}

static int load_stack(const case_load_ctx_t *x, config_setting_t *l, int k, case_t *c)
{
    valve_geometry_t *g = &c->valve[k];
    shim_stack_t *st = &g->stack;
    int rc = case_load_need_type(x, l, config_setting_is_list(l), "a list ( ) of stack entries");
    if (rc)
        return rc;
    int n = config_setting_length(l), designs = 0, discs = 0;
    if (n < 1 || n > CASE_MAX_SHIMS)
        return case_load_fail(x, l, "needs 1..%d entries, found %d", CASE_MAX_SHIMS, n);
    for (int i = 0; i < n; i++) {
        config_setting_t *s = config_setting_get_elem(l, (unsigned)i);
        shim_entry_t *en = &st->entry[i];
        if ((rc = load_stack_entry(x, s, en)))
            return rc;
        double d = en->diameter > 0 ? en->diameter : 2 * g->outer_radius;
        config_setting_t *at = config_setting_get_member(s, "diameter_mm");
        if (!(d > 2 * g->clamp_radius))
            return case_load_fail(x, at ? at : s, "%g mm must exceed the clamp diameter %g mm",
                                  d / MM, 2 * g->clamp_radius / MM);
        if (i == 0 && d < 2 * g->outer_radius)
            return case_load_fail(x, at,
                                  "the face discs (%g mm) must cover the seat, %g mm "
                                  "(2 x outer_radius_mm)",
                                  d / MM, 2 * g->outer_radius / MM);
        designs += en->design;
        discs += en->count;
    }
    st->n = n;
    int v = k == DIR_REBOUND ? VAR_NR : VAR_NC, most = 0;
    for (int i = 0; i < c->levels[v].n; i++)
        if (lround(c->levels[v].value[i]) > most)
            most = (int)lround(c->levels[v].value[i]);
    if (designs != 1)
        return case_load_fail(
            x, l,
            "needs one entry with design = true (its thickness and count are x%d and "
            "x%d), found %d",
            v, v + 1, designs);
    if (discs + most > CASE_MAX_DISCS)
        return case_load_fail(x, l, "%d discs with the design's most (%d): at most %d",
                              discs + most, most, CASE_MAX_DISCS);
    return SO_OK;
}

int case_load_stacks(const case_load_ctx_t *x, const config_t *cfg, case_t *c)
{
    for (int k = 0; k < DIR_COUNT; k++) {
        char path[64];
        snprintf(path, sizeof path, "valves.%s.stack", direction_name((direction_t)k));
        config_setting_t *l = config_lookup(cfg, path);
        int rc = l ? load_stack(x, l, k, c) : SO_OK;
        if (rc)
            return rc;
    }
    return SO_OK;
}
