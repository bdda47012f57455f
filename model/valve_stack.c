#include "units.h"
#include "valve_stack.h"

#include <math.h>
#include <string.h>

#include "roark.h"

int valve_stack_roark(double a, double b, double r0, double nu, double *k_y, double *k_m, err_t *e)
{
    if (!(b > 0 && b < a && r0 >= b && r0 < a && nu > 0 && nu < 0.5))
        return err_set(e, SO_ERR_INPUT,
                       "valve geometry needs 0 < clamp radius b (%g mm) <= load radius r0 "
                       "(%g mm) < outer radius a (%g mm)",
                       b / MM, r0 / MM, a / MM);
    double x = b / a, s = r0 / a;
    double la = log(a / b), l0 = log(a / r0);
    double s2 = s * s;
    /* Roark Table 11.2 constants (MODEL.md §5): C_i = F_i(a), L_i = G_i(a) */
    double c2 = roark_f2(x, la);
    double c3 = roark_f3(x, la);
    double c8 = roark_f8(x, nu);
    double c9 = roark_f9(x, la, nu);
    double l11 = roark_g11(s, l0);
    double l17 = roark_g17(s, l0, nu);
    /* Case 2L: M_rb = -q a^2 [C9 (1 - s^2)/(2x) - L17] / C8,  Q_b = q (a^2 - r0^2)/(2b) */
    double km = -(c9 * (1.0 - s2) / (2.0 * x) - l17) / c8;
    double qb = (1.0 - s2) / (2.0 * x); /* Q_b / (q a) */
    /* y_a = M_rb a^2 C2/D + Q_b a^3 C3/D - q a^4 L11/D */
    *k_m = km;
    *k_y = km * c2 + qb * c3 - l11;
    return SO_OK;
}

double valve_stack_c_sigma(const valve_geometry_t *g, const disc_material_t *m)
{
    return g->stress_factor > 0 ? g->stress_factor : m->stress_factor;
}

static void set_common(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m)
{
    s->a = g->outer_radius;
    s->b = g->clamp_radius;
    s->r0 = g->load_radius;
    s->E = m->youngs_modulus;
    s->nu = m->poisson_ratio;
    s->c_sigma = valve_stack_c_sigma(g, m);
    s->preload = g->preload;
    s->law = NULL;
    s->design_entry = -1;
}

/* The discs of the entries, each entry's plate by its diameter (consecutive
 * entries of one diameter lie together: one plate). */
static int expand_entries(valve_stack_t *s, err_t *e)
{
    s->n = 0;
    s->n_layers = 0;
    for (int k = 0; k < s->n_entries; k++) {
        valve_stack_entry_t *en = &s->entry[k];
        if (k == 0 || en->radius != s->entry[k - 1].radius) {
            if (s->n_layers == STACK_LAW_MAX_LAYERS)
                return err_set(e, SO_ERR_INPUT, "more than %d diameters in the stack",
                               STACK_LAW_MAX_LAYERS);
            s->layer_h3[s->n_layers] = 0.0;
            s->layer_hmax[s->n_layers++] = 0.0;
        }
        en->layer = s->n_layers - 1;
        if (en->count < 1 || s->n + en->count > VALVE_STACK_MAX_DISCS)
            return err_set(e, SO_ERR_INPUT, "disc count %d outside 1..%d", s->n + en->count,
                           VALVE_STACK_MAX_DISCS);
        if (!(en->thickness > 0))
            return err_set(e, SO_ERR_INPUT, "disc %d thickness %g mm must be > 0", s->n + 1,
                           en->thickness / MM);
        for (int j = 0; j < en->count; j++) {
            s->h[s->n] = en->thickness;
            s->disc_layer[s->n++] = (unsigned char)en->layer;
            s->layer_h3[en->layer] += en->thickness * en->thickness * en->thickness;
            s->layer_hmax[en->layer] = fmax(s->layer_hmax[en->layer], en->thickness);
        }
    }
    s->sum_h3 = 0.0;
    for (int i = 0; i < s->n; i++)
        s->sum_h3 += s->h[i] * s->h[i] * s->h[i];
    s->D = s->E * s->sum_h3 / (12.0 * (1.0 - s->nu * s->nu)); /* §5 stack rigidity */
    return SO_OK;
}

int valve_stack_init(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m, int n,
                     const double *h, err_t *e)
{
    if (n < 1 || n > VALVE_STACK_MAX_DISCS)
        return err_set(e, SO_ERR_INPUT, "disc count %d outside 1..%d", n, VALVE_STACK_MAX_DISCS);
    set_common(s, g, m);
    s->n_entries = n;
    for (int i = 0; i < n; i++)
        s->entry[i] = (valve_stack_entry_t){g->outer_radius, h[i], 1, 0};
    int rc = expand_entries(s, e);
    if (rc)
        return rc;
    return valve_stack_roark(s->a, s->b, s->r0, s->nu, &s->k_y, &s->k_m, e);
}

int valve_stack_init_uniform(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m,
                             int n, double h, err_t *e)
{
    if (n < 1 || n > VALVE_STACK_MAX_DISCS)
        return err_set(e, SO_ERR_INPUT, "disc count %d outside 1..%d", n, VALVE_STACK_MAX_DISCS);
    set_common(s, g, m);
    s->n_entries = 1;
    s->entry[0] = (valve_stack_entry_t){g->outer_radius, h, n, 0};
    int rc = expand_entries(s, e);
    if (rc)
        return rc;
    return valve_stack_roark(s->a, s->b, s->r0, s->nu, &s->k_y, &s->k_m, e);
}

/* The plates of a listed stack as the law takes them (model.md §5.2). */
static int make_law(valve_stack_t *s, err_t *e)
{
    stack_layer_t layer[STACK_LAW_MAX_LAYERS] = {{0}};
    for (int k = 0; k < s->n_entries; k++) {
        const valve_stack_entry_t *en = &s->entry[k];
        stack_layer_t *y = &layer[en->layer];
        y->radius = en->radius;
        y->thickness += en->count * en->thickness;
    }
    for (int l = 0; l < s->n_layers; l++)
        layer[l].rigidity = s->E * s->layer_h3[l] / (12.0 * (1.0 - s->nu * s->nu));
    stack_geometry_t sg = {s->b, s->r0, s->a, s->nu, s->n_layers, layer};
    return stack_law_create(&sg, &s->law, e);
}

int valve_stack_init_design(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m,
                            int n, double h, err_t *e)
{
    const shim_stack_t *l = &g->stack;
    if (l->n == 0) {
        int rc = valve_stack_init_uniform(s, g, m, n, h, e);
        s->design_entry = 0;
        return rc;
    }
    set_common(s, g, m);
    s->n_entries = l->n;
    for (int k = 0; k < l->n; k++) {
        const shim_entry_t *se = &l->entry[k];
        double r = se->diameter > 0 ? 0.5 * se->diameter : g->outer_radius;
        s->entry[k] = se->design ? (valve_stack_entry_t){r, h, n, 0}
                                 : (valve_stack_entry_t){r, se->thickness, se->count, 0};
        if (se->design)
            s->design_entry = k;
    }
    int rc = expand_entries(s, e);
    if (rc)
        return rc;
    if (s->n_layers == 1 && s->entry[0].radius == s->a) /* the discs of §5.1 */
        return valve_stack_roark(s->a, s->b, s->r0, s->nu, &s->k_y, &s->k_m, e);
    return make_law(s, e);
}

void valve_stack_free(valve_stack_t *s)
{
    if (s) {
        stack_law_free(s->law);
        s->law = NULL;
    }
}

double valve_stack_deflection(const valve_stack_t *s, double q)
{
    if (s->law)
        return stack_law_deflection(s->law, q);
    double a2 = s->a * s->a;
    return fabs(s->k_y * q * a2 * a2 / s->D); /* §5: y_a = K_y q a^4 / D */
}

double valve_stack_lift(const valve_stack_t *s, double q)
{
    double z = valve_stack_deflection(s, q) - s->preload;
    return z > 0.0 ? z : 0.0;
}

/* The moment a plate's discs share, N m/m: the root moment of §5.1, or the
 * plate's largest in the stack (§5.2). */
static double layer_moment(const valve_stack_t *s, int layer, double q)
{
    if (s->law)
        return stack_law_moment(s->law, layer, q, NULL);
    return fabs(s->k_m * q * s->a * s->a); /* M_rb per unit circumference, N m/m */
}

double valve_stack_disc_stress(const valve_stack_t *s, int i, double q)
{
    if (!s->law) /* §5: moment share h_i^3 / sum h^3 */
        return s->c_sigma * 6.0 * layer_moment(s, 0, q) * s->h[i] / s->sum_h3;
    int l = s->disc_layer[i];
    return s->c_sigma * 6.0 * layer_moment(s, l, q) * s->h[i] / s->layer_h3[l];
}

double valve_stack_entry_stress(const valve_stack_t *s, int k, double q)
{
    int disc = 0;
    for (int j = 0; j < k; j++)
        disc += s->entry[j].count;
    return valve_stack_disc_stress(s, disc, q);
}

int valve_stack_critical_disc(const valve_stack_t *s)
{
    int k = 0;
    for (int i = 1; i < s->n; i++)
        if (s->h[i] > s->h[k])
            k = i;
    return k;
}

int valve_stack_critical_entry(const valve_stack_t *s, double q)
{
    int best = 0;
    double top = -1.0;
    for (int k = 0; k < s->n_entries; k++) {
        double sk = valve_stack_entry_stress(s, k, q);
        if (sk > top) {
            top = sk;
            best = k;
        }
    }
    return best;
}

double valve_stack_max_stress(const valve_stack_t *s, double q)
{
    if (!s->law)
        return valve_stack_disc_stress(s, valve_stack_critical_disc(s), q);
    double top = 0.0;
    for (int l = 0; l < s->n_layers; l++)
        top =
            fmax(top, s->c_sigma * 6.0 * layer_moment(s, l, q) * s->layer_hmax[l] / s->layer_h3[l]);
    return top;
}

double valve_stack_opening_pressure(const valve_stack_t *s)
{
    if (s->law)
        return stack_law_pressure_for(s->law, s->preload);
    double a2 = s->a * s->a;
    return s->preload * s->D / (fabs(s->k_y) * a2 * a2);
}

double valve_stack_pressure_for_lift(const valve_stack_t *s, double z)
{
    double w = fmax(z, 0.0) + s->preload; /* the deflection that lifts it by z */
    if (s->law)
        return stack_law_pressure_for(s->law, w);
    double a2 = s->a * s->a;
    return w * s->D / (fabs(s->k_y) * a2 * a2);
}
