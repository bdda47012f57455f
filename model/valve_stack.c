#include "units.h"
#include "valve_stack.h"

#include <math.h>

int valve_stack_roark(double a, double b, double r0, double nu, double *k_y, double *k_m, err_t *e)
{
    if (!(b > 0 && b < a && r0 >= b && r0 < a && nu > 0 && nu < 0.5))
        return err_set(e, SO_ERR_INPUT,
                       "valve geometry needs 0 < clamp radius b (%g mm) <= load radius r0 "
                       "(%g mm) < outer radius a (%g mm)",
                       b / MM, r0 / MM, a / MM);
    double x = b / a, s = r0 / a;
    double la = log(a / b), l0 = log(a / r0);
    double x2 = x * x, s2 = s * s, s4 = s2 * s2;
    /* Roark Table 11.2 constants (MODEL.md §5) */
    double c2 = 0.25 * (1.0 - x2 * (1.0 + 2.0 * la));
    double c3 = 0.25 * x * ((x2 + 1.0) * la + x2 - 1.0);
    double c8 = 0.5 * (1.0 + nu + (1.0 - nu) * x2);
    double c9 = x * (0.5 * (1.0 + nu) * la + 0.25 * (1.0 - nu) * (1.0 - x2));
    double l11 = (1.0 / 64.0) * (1.0 + 4.0 * s2 - 5.0 * s4 - 4.0 * s2 * (2.0 + s2) * l0);
    double l17 = 0.25 * (1.0 - 0.25 * (1.0 - nu) * (1.0 - s4) - s2 * (1.0 + (1.0 + nu) * l0));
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

int valve_stack_init(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m, int n,
                     const double *h, err_t *e)
{
    if (n < 1 || n > VALVE_STACK_MAX_DISCS)
        return err_set(e, SO_ERR_INPUT, "disc count %d outside 1..%d", n, VALVE_STACK_MAX_DISCS);
    s->a = g->outer_radius;
    s->b = g->clamp_radius;
    s->r0 = g->load_radius;
    s->E = m->youngs_modulus;
    s->nu = m->poisson_ratio;
    s->c_sigma = valve_stack_c_sigma(g, m);
    s->preload = g->preload;
    s->n = n;
    s->sum_h3 = 0.0;
    for (int i = 0; i < n; i++) {
        if (!(h[i] > 0))
            return err_set(e, SO_ERR_INPUT, "disc %d thickness %g mm must be > 0", i + 1,
                           h[i] / MM);
        s->h[i] = h[i];
        s->sum_h3 += h[i] * h[i] * h[i];
    }
    s->D = s->E * s->sum_h3 / (12.0 * (1.0 - s->nu * s->nu)); /* §5 stack rigidity */
    return valve_stack_roark(s->a, s->b, s->r0, s->nu, &s->k_y, &s->k_m, e);
}

int valve_stack_init_uniform(valve_stack_t *s, const valve_geometry_t *g, const disc_material_t *m,
                             int n, double h, err_t *e)
{
    double hs[VALVE_STACK_MAX_DISCS];
    if (n < 1 || n > VALVE_STACK_MAX_DISCS)
        return err_set(e, SO_ERR_INPUT, "disc count %d outside 1..%d", n, VALVE_STACK_MAX_DISCS);
    for (int i = 0; i < n; i++)
        hs[i] = h;
    return valve_stack_init(s, g, m, n, hs, e);
}

double valve_stack_deflection(const valve_stack_t *s, double q)
{
    double a2 = s->a * s->a;
    return fabs(s->k_y * q * a2 * a2 / s->D); /* §5: y_a = K_y q a^4 / D */
}

double valve_stack_lift(const valve_stack_t *s, double q)
{
    double z = valve_stack_deflection(s, q) - s->preload;
    return z > 0.0 ? z : 0.0;
}

double valve_stack_disc_stress(const valve_stack_t *s, int i, double q)
{
    double m = fabs(s->k_m * q * s->a * s->a);         /* M_rb per unit circumference, N m/m */
    return s->c_sigma * 6.0 * m * s->h[i] / s->sum_h3; /* §5: moment share h_i^3/sum h^3 */
}

int valve_stack_critical_disc(const valve_stack_t *s)
{
    int k = 0;
    for (int i = 1; i < s->n; i++)
        if (s->h[i] > s->h[k])
            k = i;
    return k;
}

double valve_stack_max_stress(const valve_stack_t *s, double q)
{
    return valve_stack_disc_stress(s, valve_stack_critical_disc(s), q);
}

double valve_stack_opening_pressure(const valve_stack_t *s)
{
    double a2 = s->a * s->a;
    return s->preload * s->D / (fabs(s->k_y) * a2 * a2);
}
