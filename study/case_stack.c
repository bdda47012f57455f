#include "case_stack.h"

#include <stdlib.h>

#include <math.h>
#include <string.h>

#include "case_io.h"
#include "case_schema.h"
#include "damper.h"
#include "units.h"
#include "valve_stack.h"

static const field_t *shim_field(const char *key)
{
    for (int i = 0; i < case_schema_n_shim_fields; i++)
        if (!strcmp(case_schema_shim_fields[i].key, key))
            return &case_schema_shim_fields[i];
    return NULL;
}

static void put_key(FILE *f, const char *key, const shim_entry_t *en)
{
    fprintf(f, "%s = ", key);
    case_schema_put_value(f, shim_field(key), (const char *)en, 0);
    fputs("; ", f);
}

void case_stack_write(FILE *f, const valve_geometry_t *g, const char *indent)
{
    const shim_stack_t *st = &g->stack;
    if (st->n == 0)
        return;
    fprintf(f, "%sstack = (  # the discs from the seat outwards (model.md §5.2)\n", indent);
    for (int i = 0; i < st->n; i++) {
        const shim_entry_t *en = &st->entry[i];
        fprintf(f, "%s  { ", indent);
        if (en->diameter > 0)
            put_key(f, "diameter_mm", en);
        if (en->design)
            put_key(f, "design", en);
        else {
            put_key(f, "thickness_mm", en);
            put_key(f, "count", en);
        }
        fprintf(f, "}%s\n", i + 1 < st->n ? "," : "");
    }
    fprintf(f, "%s);\n", indent);
}

/* The junction load on valve k's stack at the highest stress velocity, for
 * the reference design. */
static int reference_load(const case_t *c, direction_t k, const design_t *d, double *v, double *u,
                          err_t *e)
{
    const objective_params_t *o = &c->objectives;
    *v = 0.0;
    for (int i = 0; i < o->n_stress_v; i++)
        *v = fmax(*v, o->stress_velocity[i]);
    damper_t *dm = NULL;
    damper_point_t pt;
    int rc = damper_create(c, d, &dm, e);
    if (!rc)
        rc = damper_quasi_static(dm, k == DIR_REBOUND ? *v : -*v, &pt, e);
    damper_free(dm);
    *u = rc ? 0.0 : pt.net.dp_junction;
    return rc;
}

/* Whether entry i of a stack listed by its discs' sizes (radii or
 * diameters: only their order counts) is narrower than a disc before it and
 * one after it: between those two, beyond its radius, its thickness is a gap
 * (model.md §5.2, a crossover).  The one rule for the view's flag and the
 * summary's "ring". */
static bool is_crossover(const double *size, int n, int i)
{
    bool before = false, after = false;
    for (int j = 0; j < n; j++) {
        before |= j < i && size[j] > size[i];
        after |= j > i && size[j] > size[i];
    }
    return before && after;
}

int case_stack_view(const case_t *c, const design_t *d, direction_t k, case_stack_view_t *out,
                    err_t *e)
{
    memset(out, 0, sizeof *out);
    out->critical = -1;
    out->gap_closing = INFINITY;
    out->listed = c->valve[k].stack.n > 0;
    valve_stack_t s;
    if (valve_stack_init_design(&s, &c->valve[k], &c->disc, d->discs[k], d->thickness[k], e))
        return e->code;
    err_t why = {0};
    bool have = reference_load(c, k, d, &out->velocity, &out->junction, &why) == SO_OK;
    if (!have)
        snprintf(out->why, sizeof out->why, "%.250s", why.msg);
    out->n = s.n_entries < CASE_MAX_SHIMS ? s.n_entries : CASE_MAX_SHIMS;
    double radius[CASE_MAX_SHIMS];
    for (int i = 0; i < out->n; i++)
        radius[i] = s.entry[i].radius;
    for (int i = 0; i < out->n; i++) {
        const valve_stack_entry_t *en = &s.entry[i];
        out->row[i] =
            (case_stack_row_t){2 * en->radius,
                               en->thickness,
                               en->count,
                               i == s.design_entry,
                               is_crossover(radius, out->n, i),
                               have ? valve_stack_entry_stress(&s, i, out->junction) : NAN};
    }
    if (have)
        out->critical = valve_stack_critical_entry(&s, out->junction);
    if (s.law && isfinite(stack_law_gap_closing(s.law)))
        out->gap_closing = stack_law_gap_closing(s.law);
    valve_stack_free(&s);
    return SO_OK;
}

void case_stack_show(FILE *f, const case_t *c, direction_t k)
{
    int ref = case_find_design(c, c->reference_design);
    design_t d;
    case_stack_view_t *v = malloc(sizeof *v);
    err_t e = {0};
    if (!v)
        err_set(&e, SO_ERR_RUN, "out of memory");
    if (!v || ref < 0 || case_design_from_levels(c, c->design[ref].level, &d, &e) ||
        case_stack_view(c, &d, k, v, &e)) {
        fprintf(f, "  stack: not shown (%s)\n", e.msg);
        free(v);
        return;
    }
    fprintf(f, "  stack -- discs from the seat outwards (model.md §5.2)%s; design %s",
            v->listed ? "" : ", not listed: the design's at the outer radius", c->reference_design);
    if (v->critical >= 0)
        fprintf(f, ", stresses at %g m/s (junction %.4g bar)\n", v->velocity, v->junction / BAR);
    else
        fprintf(f, "; stresses not computed (%s)\n", v->why);
    fprintf(f, "    %2s %14s %15s %6s %-14s %12s\n", "#", "diameter [mm]", "thickness [mm]",
            "count", "", "sigma [MPa]");
    for (int i = 0; i < v->n; i++) {
        const case_stack_row_t *r = &v->row[i];
        char note[96] = "", sig[32] = "";
        if (r->crossover)
            snprintf(note, sizeof note, "  crossover: %.3g mm gap beyond %.4g mm",
                     r->count * r->thickness / MM, r->diameter / MM);
        if (v->critical >= 0)
            snprintf(sig, sizeof sig, "%.1f", r->sigma / MPA);
        fprintf(f, "    %2d %14.4g %15.4g %6d %-14s %12s%s%s\n", i + 1, r->diameter / MM,
                r->thickness / MM, r->count, r->design ? "design" : "", sig,
                i == v->critical ? "  critical" : "", note);
    }
    if (isfinite(v->gap_closing))
        fprintf(f, "    the crossover gap closes at %.4g bar junction pressure\n",
                v->gap_closing / BAR);
    int x = k == DIR_REBOUND ? VAR_HR : VAR_HC;
    fprintf(f,
            "    clamp diameter %.4g mm, preload %.4g mm; design entry: thickness x%d (%s), "
            "count x%d (%s)\n",
            2 * c->valve[k].clamp_radius / MM, c->valve[k].preload / MM, x + 1,
            case_schema_var_keys[x], x + 2, case_schema_var_keys[x + 1]);
    free(v);
}

void case_stack_summary(const case_t *c, const design_t *d, direction_t k, char *buf, size_t n)
{
    const shim_stack_t *st = &c->valve[k].stack;
    const shim_entry_t paper = {.design = true};
    int m = st->n ? st->n : 1;
    double dia[CASE_MAX_SHIMS];
    for (int i = 0; i < m; i++) {
        const shim_entry_t *en = st->n ? &st->entry[i] : &paper;
        dia[i] = en->diameter > 0 ? en->diameter : 2 * c->valve[k].outer_radius;
    }
    size_t len = 0;
    buf[0] = '\0';
    for (int i = 0; i < m && len < n; i++) {
        const shim_entry_t *en = st->n ? &st->entry[i] : &paper;
        int w = snprintf(buf + len, n - len, "%s%dx%.3g @%.4g%s", i ? ", " : "",
                         en->design ? d->discs[k] : en->count,
                         (en->design ? d->thickness[k] : en->thickness) / MM, dia[i] / MM,
                         is_crossover(dia, m, i) ? " ring" : "");
        len += w > 0 ? (size_t)w : 0;
    }
}

/* Valve k's list, made the paper's { design = true; } when the case lists none. */
static shim_stack_t *listed(case_t *c, direction_t k)
{
    shim_stack_t *st = &c->valve[k].stack;
    if (st->n == 0) {
        st->n = 1;
        st->entry[0] = (shim_entry_t){.design = true};
    }
    return st;
}

int case_stack_edit(case_t *c, direction_t k, int i, case_stack_field_t f, double x, err_t *e)
{
    shim_stack_t *st = listed(c, k);
    if (i < 0 || i >= st->n)
        return err_set(e, SO_ERR_INPUT, "%s stack: no entry %d (1..%d)", direction_name(k), i + 1,
                       st->n);
    shim_entry_t *en = &st->entry[i];
    if (f != CASE_STACK_DIAMETER && en->design)
        return err_set(e, SO_ERR_INPUT,
                       "%s stack entry %d: the design sets its thickness and count (x%d, x%d: "
                       "the Design screen)",
                       direction_name(k), i + 1, (k == DIR_REBOUND ? VAR_HR : VAR_HC) + 1,
                       (k == DIR_REBOUND ? VAR_HR : VAR_HC) + 2);
    if (f == CASE_STACK_COUNT && (x != floor(x) || !(x >= 1 && x <= CASE_MAX_DISCS)))
        return err_set(e, SO_ERR_INPUT, "count %g: a whole number of discs, 1..%d", x,
                       CASE_MAX_DISCS);
    if (f == CASE_STACK_DIAMETER)
        en->diameter = x;
    else if (f == CASE_STACK_THICKNESS)
        en->thickness = x;
    else
        en->count = (int)x;
    return SO_OK;
}

int case_stack_insert(case_t *c, direction_t k, int i, err_t *e)
{
    shim_stack_t *st = listed(c, k);
    if (st->n >= CASE_MAX_SHIMS)
        return err_set(e, SO_ERR_INPUT, "%s stack: at most %d entries", direction_name(k),
                       CASE_MAX_SHIMS);
    if (i < 0 || i >= st->n)
        return err_set(e, SO_ERR_INPUT, "%s stack: no entry %d (1..%d)", direction_name(k), i + 1,
                       st->n);
    const valve_geometry_t *g = &c->valve[k];
    const shim_entry_t *at = &st->entry[i];
    double dia = at->diameter > 0 ? at->diameter : 2 * g->outer_radius;
    shim_entry_t n = {.diameter = fmax(dia - 2 * MM, 2 * g->clamp_radius + 1 * MM),
                      .thickness = at->design ? 0.2 * MM : at->thickness,
                      .count = 1};
    memmove(&st->entry[i + 2], &st->entry[i + 1], sizeof n * (size_t)(st->n - i - 1));
    st->entry[i + 1] = n;
    st->n++;
    return SO_OK;
}

int case_stack_remove(case_t *c, direction_t k, int i, err_t *e)
{
    shim_stack_t *st = listed(c, k);
    if (i < 0 || i >= st->n)
        return err_set(e, SO_ERR_INPUT, "%s stack: no entry %d (1..%d)", direction_name(k), i + 1,
                       st->n);
    if (st->entry[i].design)
        return err_set(e, SO_ERR_INPUT, "%s stack entry %d is the design's: not removed (x%d, x%d)",
                       direction_name(k), i + 1, (k == DIR_REBOUND ? VAR_HR : VAR_HC) + 1,
                       (k == DIR_REBOUND ? VAR_HR : VAR_HC) + 2);
    memmove(&st->entry[i], &st->entry[i + 1], sizeof st->entry[0] * (size_t)(st->n - i - 1));
    st->n--;
    return SO_OK;
}
