/* sim_model — the right-hand side of the dyno and rig ODEs (MODEL.md §3, §7)
 * and its analytic Jacobian, for simulate.c's CVODE driver. */
#include "sim_model.h"

#include <math.h>
#include <string.h>

#include "damper.h"
#include "fluid.h"
#include "rig.h"
#include "units.h"

/* V_g = V_g0 (p_g0 / p_c)^(1/n) (§3); pow() is a measurable share of the
 * right-hand side, so the isothermal default skips it. */
static double gas_volume(const damper_params_t *p, double pc)
{
    double r = p->gas_pressure / pc;
    return p->gas_volume * (p->polytropic_index == 1.0 ? r : pow(r, 1.0 / p->polytropic_index));
}

/* dK_eff/dp of MODEL.md §2.  With N = 1/rho_o + zRT/p, D = 1/(rho_o K) + zRT/p^2
 * and rho_o' = rho_o/K: N' = -D, D' = -1/(rho_o K^2) - 2 zRT/p^3, so
 * K_eff' = (N' D - N D')/D^2 = -1 + K_eff (1/(rho_o K^2) + 2 zRT/p^3)/D. */
static double bulk_modulus_slope(const fluid_params_t *f, double p, double ro, double k_eff)
{
    double k = f->bulk_modulus, pg = p - f->cavitation_pressure; /* gas at p - p_cav */
    double zrt = f->gas_mass_ratio * f->gas_constant * f->temperature;
    double den = 1.0 / (ro * k) + zrt / (pg * pg);
    return -1.0 + k_eff * (1.0 / (ro * k * k) + 2.0 * zrt / (pg * pg * pg)) / den;
}

int sim_ctx_operating(sim_ctx_t *s, err_t *e)
{
    return damper_operating_at(s->c, s->c->fluid.temperature, &s->fluid, &s->damper, e);
}

double sim_chamber_pressure(const sim_ctx_t *s, double u)
{
    const double w = SIM_CAVITY_SCALE, p_sw = s->fluid.cavitation_pressure + w;
    return u >= p_sw ? u : s->fluid.cavitation_pressure + w * exp((u - p_sw) / w);
}

double sim_chamber_state(const sim_ctx_t *s, double p)
{
    const double w = SIM_CAVITY_SCALE, p_sw = s->fluid.cavitation_pressure + w;
    return p >= p_sw ? p : p_sw + w * log((p - s->fluid.cavitation_pressure) / w);
}

/* dp/du of sim_chamber_pressure at state u (1 above the switch). */
static double chamber_slope(const sim_ctx_t *s, double u, double p)
{
    return u >= s->fluid.cavitation_pressure + SIM_CAVITY_SCALE
               ? 1.0
               : (p - s->fluid.cavitation_pressure) / SIM_CAVITY_SCALE;
}

/* The damper chambers' outputs, and their partial derivatives with respect to
 * (p_r, p_c, x, x'). */
enum { L_PR, L_PC, L_X, L_XD, L_N };
typedef struct {
    double dpr, dpc; /* dp_r/dt, dp_c/dt, Pa/s */
    double fd;       /* F_d, N */
    double pw;       /* dissipated power dp Q + friction x', W */
} damper_out_t;
typedef struct {
    double dpr[L_N], dpc[L_N], fd[L_N], pw[L_N];
} damper_lin_t;

/* Intermediate values of one evaluation of §3, kept for the linearization. */
typedef struct {
    double pr, pc, xd, vr, vg, vc, dp, q, dq, rho_r, rho_c, mdot, kr, kc;
    double gr, gc;     /* dp/du of the chamber states (sim_chamber_pressure) */
    double ro_r, ro_c; /* pure-oil densities */
    double inflow_r, num_c, cap_c, friction;
} damper_terms_t;

/* d/d(p_r, p_c, x, x') of the §3 equations, from the terms of one evaluation. */
static void damper_linearize(const sim_ctx_t *s, const damper_terms_t *m, const damper_out_t *out,
                             damper_lin_t *l)
{
    const damper_params_t *p = &s->damper;
    const fluid_params_t *fl = &s->fluid;
    const double n = p->polytropic_index, ap = p->piston_area, ar = s->a_reb;
    double rho_r1 = m->rho_r / m->kr, rho_c1 = m->rho_c / m->kc; /* rho' = rho / K_eff (§2) */
    double kr1 = bulk_modulus_slope(fl, m->pr, m->ro_r, m->kr);
    double kc1 = bulk_modulus_slope(fl, m->pc, m->ro_c, m->kc);
    double rho_m = 0.5 * (m->rho_r + m->rho_c);
    double mdot_pr = 0.5 * rho_r1 * m->q + rho_m * m->dq;
    double mdot_pc = 0.5 * rho_c1 * m->q - rho_m * m->dq;
    /* dp_r/dt = K_r / V_r (A_reb x' - mdot/rho_r), V_r = V_r0 - A_reb x */
    double in_pr = -(mdot_pr / m->rho_r - m->mdot * rho_r1 / (m->rho_r * m->rho_r));
    double in_pc = -mdot_pc / m->rho_r;
    l->dpr[L_PR] = kr1 / m->vr * m->inflow_r + m->kr / m->vr * in_pr;
    l->dpr[L_PC] = m->kr / m->vr * in_pc;
    l->dpr[L_X] = m->kr * m->inflow_r * ar / (m->vr * m->vr);
    l->dpr[L_XD] = m->kr / m->vr * ar;
    /* dp_c/dt = num / cap, num = mdot/rho_c - A_com x', cap = V_c/K_c + V_g/(n p_c) */
    double num_pr = mdot_pr / m->rho_c;
    double num_pc = mdot_pc / m->rho_c - m->mdot * rho_c1 / (m->rho_c * m->rho_c);
    double vg_pc = -m->vg / (n * m->pc), vc_pc = -vg_pc;
    double cap_pc = vc_pc / m->kc - m->vc * kc1 / (m->kc * m->kc) + vg_pc / (n * m->pc) -
                    m->vg / (n * m->pc * m->pc);
    double cap_x = ap / m->kc;
    l->dpc[L_PR] = num_pr / m->cap_c;
    l->dpc[L_PC] = (num_pc - out->dpc * cap_pc) / m->cap_c;
    l->dpc[L_X] = -out->dpc * cap_x / m->cap_c;
    l->dpc[L_XD] = -ap / m->cap_c;
    /* F_d = p_r A_reb - p_c A_com + p_atm A_rod + friction(x') */
    double fslope = damper_friction_slope(p, m->xd);
    l->fd[L_PR] = ar;
    l->fd[L_PC] = -ap;
    l->fd[L_X] = 0.0;
    l->fd[L_XD] = fslope;
    l->pw[L_PR] = m->q + m->dp * m->dq;
    l->pw[L_PC] = -l->pw[L_PR];
    l->pw[L_X] = 0.0;
    l->pw[L_XD] = fslope * m->xd + m->friction;
}

/* The rates and partial derivatives of §3 with respect to the chamber
 * pressures turned into those of the chamber states (sim_chamber_pressure):
 * u' = p'/g with g = dp/du, and in the log region g' = g/w. */
static void chamber_states(const damper_terms_t *m, damper_out_t *out, damper_lin_t *l)
{
    if (m->gr == 1.0 && m->gc == 1.0)
        return; /* both chambers above the switch: the states are the pressures */
    double ur = out->dpr / m->gr, uc = out->dpc / m->gc;
    if (l) {
        double hr = m->gr == 1.0 ? 0.0 : 1.0 / SIM_CAVITY_SCALE;
        double hc = m->gc == 1.0 ? 0.0 : 1.0 / SIM_CAVITY_SCALE;
        /* d(p'/g)/du = (dp'/dp) g_j / g - p' g'/g^2 on the diagonal */
        l->dpr[L_PR] = l->dpr[L_PR] - ur * hr;
        l->dpr[L_PC] *= m->gc / m->gr;
        l->dpr[L_X] /= m->gr;
        l->dpr[L_XD] /= m->gr;
        l->dpc[L_PC] = l->dpc[L_PC] - uc * hc;
        l->dpc[L_PR] *= m->gr / m->gc;
        l->dpc[L_X] /= m->gc;
        l->dpc[L_XD] /= m->gc;
        l->fd[L_PR] *= m->gr;
        l->fd[L_PC] *= m->gc;
        l->pw[L_PR] *= m->gr;
        l->pw[L_PC] *= m->gc;
    }
    out->dpr = ur;
    out->dpc = uc;
}

/* Damper chamber model, MODEL.md §3, from the chambers' states ur, uc
 * (sim_chamber_pressure); lin (may be NULL) gets the partial derivatives
 * with respect to (u_r, u_c, x, x'); without rates only F_d (for an output
 * sample: no valve flow, no fluid law).  Returns -1 if a pressure or volume
 * left the physical range. */
static int damper_rhs(const sim_ctx_t *s, double ur, double uc, double x, double xd,
                      const double *uv, double *duv, damper_out_t *out, damper_lin_t *lin,
                      bool rates)
{
    const damper_params_t *p = &s->damper;
    const fluid_params_t *fl = &s->fluid;
    double pr = sim_chamber_pressure(s, ur), pc = sim_chamber_pressure(s, uc);
    damper_terms_t m = {.pr = pr, .pc = pc, .xd = xd, .dq = 0.0};
    if (!(pr > fl->cavitation_pressure) || !(pc > fl->cavitation_pressure) || !isfinite(pr) ||
        !isfinite(pc))
        return -1;
    m.vr = p->rebound_volume - s->a_reb * x;
    m.vg = gas_volume(p, pc);
    m.vc = p->compression_volume + p->gas_volume + p->piston_area * x - m.vg;
    if (!(m.vr > 0.0) || !(m.vc > 0.0))
        return -1;
    m.friction = damper_friction(p, xd);
    out->fd = pr * s->a_reb - pc * p->piston_area + p->atmospheric_pressure * p->rod_area +
              m.friction; /* §3 */
    if (!rates)
        return 0;
    m.dp = pr - pc;
    if (s->vd) /* the flow from the valves' lifts, which move (model.md §4.1) */
        m.q = valve_dyn_eval(s->vd, m.dp, uv, duv);
    else
        m.q = s->lut ? valve_lut_flow(s->lut, m.dp, lin ? &m.dq : NULL)
                     : valve_net_flow(s->net, m.dp, NULL);
    if (!isfinite(m.q))
        return -1;
    fluid_state_t fr, fc;
    fluid_state(fl, pr, &fr);
    fluid_state(fl, pc, &fc);
    m.rho_r = fr.density;
    m.rho_c = fc.density;
    m.ro_r = fr.oil_density;
    m.ro_c = fc.oil_density;
    /* one mass flow leaves one chamber and enters the other: oil mass is conserved
     * exactly by the equations (§10 item 5); the mean density keeps it smooth */
    m.mdot = 0.5 * (m.rho_r + m.rho_c) * m.q;
    m.kr = fr.bulk_modulus;
    m.kc = fc.bulk_modulus;
    m.inflow_r = s->a_reb * xd - m.mdot / m.rho_r;
    m.num_c = m.mdot / m.rho_c - p->piston_area * xd;
    m.cap_c = m.vc / m.kc + m.vg / (p->polytropic_index * pc);
    out->dpr = m.kr / m.vr * m.inflow_r; /* §3 */
    out->dpc = m.num_c / m.cap_c;        /* §3 */
    out->pw = m.dp * m.q + m.friction * xd;
    if (lin)
        damper_linearize(s, &m, out, lin);
    m.gr = chamber_slope(s, ur, pr);
    m.gc = chamber_slope(s, uc, pc);
    chamber_states(&m, out, lin);
    return 0;
}

static double command_eval(const sim_ctx_t *s, double t, double *rdot)
{
    if (s->o->command_fn)
        return s->o->command_fn(t, rdot, s->o->command_arg);
    if (s->o->excitation) {
        double r;
        excitation_eval(s->o->excitation, t, &r, rdot);
        return r;
    }
    *rdot = 0.0;
    return 0.0;
}

/* The position command r(t) and r'(t).  CVODE evaluates the right-hand side
 * several times at one t (Newton iterations, the Jacobian, the output sample),
 * and the command depends on t alone: the last value is kept (per run). */
double sim_command(sim_ctx_t *s, double t, double *rdot)
{
    if (s->cmd_valid && t == s->cmd_t) {
        *rdot = s->cmd_rdot;
        return s->cmd_r;
    }
    s->cmd_r = command_eval(s, t, &s->cmd_rdot);
    s->cmd_t = t;
    s->cmd_valid = true;
    *rdot = s->cmd_rdot;
    return s->cmd_r;
}

/* The damper as the rig sees it: F_d and the chamber rates at extension x. */
static int rig_damper(const sim_ctx_t *s, const double *u, double *du, double x, double xd,
                      damper_out_t *out, damper_lin_t *lin, bool rates)
{
    memset(out, 0, sizeof *out);
    switch (s->o->damper) {
    case SIM_DAMPER_HYDRAULIC:
        return damper_rhs(s, u[S_PR], u[S_PC], x, xd, s->iv >= 0 ? u + s->iv : NULL,
                          s->iv >= 0 && du ? du + s->iv : NULL, out, lin, rates);
    case SIM_DAMPER_LOCKED:
        out->fd = s->f_static + LOCK_STIFFNESS * x + s->lock_damping * xd;
        if (lin) {
            memset(lin, 0, sizeof *lin);
            lin->fd[L_X] = LOCK_STIFFNESS;
            lin->fd[L_XD] = s->lock_damping;
        }
        return 0;
    case SIM_DAMPER_NONE:
        if (lin)
            memset(lin, 0, sizeof *lin);
        return 0;
    }
    return -1;
}

/* The controller output before saturation (§7, D9), for command r(t), r'(t). */
static double controller(const sim_ctx_t *s, double ref, double rdot, const double *u)
{
    const rig_params_t *r = &s->c->rig;
    double err = ref - u[S_XA], errd = rdot - u[S_XAD];
    return r->output_scale * (r->p_gain * err + r->i_gain * u[S_IE] + r->d_gain * errd +
                              r->ff_gain * rdot - r->dp_feedback * (u[S_PA] - u[S_PB]));
}

double sim_rig_control(const sim_ctx_t *s, double ref, double rdot, const double *u)
{
    return controller(s, ref, rdot, u);
}

/* The coupled rig of MODEL.md §7.  Without rates only the force balance (F_d,
 * y'', x_a''): an output sample needs no valve flows, command or controller. */
static int rig_eval(double t, const double *u, double *du, sim_ctx_t *s, double *rod_acc,
                    double *fd_out, bool rates)
{
    const rig_params_t *r = &s->c->rig;
    double x = (u[S_Y] - s->y0) - u[S_XA], xd = u[S_YD] - u[S_XAD];
    damper_out_t dm;
    if (rig_damper(s, u, du, x, xd, &dm, NULL, rates))
        return -1;
    du[S_PR] = dm.dpr;
    du[S_PC] = dm.dpc;
    double ftm = top_mount_force(&s->c->top_mount, s->d, u[S_Y], u[S_YD]);
    double yacc = (-ftm - dm.fd) / s->c->damper.moving_mass; /* m1 y'' = -F_tm - F_d */
    double dpab = u[S_PA] - u[S_PB];
    double a = r->piston_area;
    double va = r->chamber_volume + a * u[S_XA], vb = r->chamber_volume - a * u[S_XA];
    if (!(va > 0) || !(vb > 0))
        return -1;
    du[S_XAD] = (a * dpab - r->piston_friction * u[S_XAD] + dm.fd) / r->piston_mass;
    du[S_YD] = yacc;
    if (rod_acc)
        *rod_acc = yacc;
    if (fd_out)
        *fd_out = dm.fd;
    if (!rates)
        return 0;
    double rdot, ref = sim_command(s, t, &rdot);
    double err = ref - u[S_XA];
    double ctl = controller(s, ref, rdot, u);
    double sat = ctl > 1.0 ? 1.0 : ctl < -1.0 ? -1.0 : ctl;
    double wv = 2.0 * M_PI * r->valve_frequency;
    if (s->o->spool_blocked) {
        du[S_XS] = du[S_XSD] = 0.0;
    } else {
        du[S_XS] = u[S_XSD];
        du[S_XSD] = wv * wv * (sat - u[S_XS]) - 2.0 * r->valve_damping * wv * u[S_XSD];
    }
    double qa, qb;
    rig_valve_flows(r, s->o->spool_blocked ? 0.0 : u[S_XS], u[S_PA], u[S_PB], &qa, &qb);
    double leak = r->leak_coefficient * dpab;
    du[S_PA] = r->bulk_modulus / va * (qa - a * u[S_XAD] - leak);
    du[S_PB] = r->bulk_modulus / vb * (-qb + a * u[S_XAD] + leak);
    du[S_XA] = u[S_XAD];
    du[S_Y] = u[S_YD];
    du[S_IE] = err;
    if (s->iw >= 0) {
        du[s->iw + E_W] = dm.fd * xd;
        du[s->iw + E_D] = dm.pw;
    }
    return 0;
}

int sim_rig_rhs(double t, const double *u, double *du, sim_ctx_t *s, double *rod_acc,
                double *fd_out)
{
    return rig_eval(t, u, du, s, rod_acc, fd_out, true);
}

int sim_rig_outputs(double t, const double *u, sim_ctx_t *s, double *fd, double *rod_acc,
                    double *act_acc)
{
    double du[SIM_STATES_MAX];
    int rc = rig_eval(t, u, du, s, rod_acc, fd, false);
    *act_acc = rc ? 0.0 : du[S_XAD];
    return rc;
}

/* Column-major n x n Jacobian entry (the layout of SUNDIALS' dense matrix). */
#define JE(i, j) jac[(size_t)(j) * (size_t)n + (size_t)(i)]

/* Add a damper partial-derivative row g (w.r.t. p_r, p_c, x, x') times f to row
 * i of the rig Jacobian, through x = y - y0 - x_a and x' = y' - x_a'. */
static void rig_chain(double *jac, int n, int i, const double g[L_N], double f, bool pressures)
{
    if (pressures) {
        JE(i, S_PR) += f * g[L_PR];
        JE(i, S_PC) += f * g[L_PC];
    }
    JE(i, S_Y) += f * g[L_X];
    JE(i, S_XA) -= f * g[L_X];
    JE(i, S_YD) += f * g[L_XD];
    JE(i, S_XAD) -= f * g[L_XD];
}

/* Rows of the actuator chambers, servo valve, spool and controller (§7). */
static void rig_jac_actuator(sim_ctx_t *s, double t, const double *u, double *jac)
{
    const rig_params_t *r = &s->c->rig;
    const int n = s->n;
    const double a = r->piston_area, beta = r->bulk_modulus, cl = r->leak_coefficient;
    double xs = s->o->spool_blocked ? 0.0 : u[S_XS];
    double qa, qb, qa_xs, qa_pa, qb_xs, qb_pb;
    rig_valve_flows(r, xs, u[S_PA], u[S_PB], &qa, &qb);
    rig_valve_flows_jac(r, xs, u[S_PA], u[S_PB], &qa_xs, &qa_pa, &qb_xs, &qb_pb);
    if (s->o->spool_blocked)
        qa_xs = qb_xs = 0.0;
    double va = r->chamber_volume + a * u[S_XA], vb = r->chamber_volume - a * u[S_XA];
    double leak = cl * (u[S_PA] - u[S_PB]);
    /* dp_A/dt = K/V_A (Q_A - A x_a' - C_L (p_A - p_B)), V_A = V_A0 + A x_a */
    JE(S_PA, S_PA) = beta / va * (qa_pa - cl);
    JE(S_PA, S_PB) = beta / va * cl;
    JE(S_PA, S_XS) = beta / va * qa_xs;
    JE(S_PA, S_XAD) = -beta * a / va;
    JE(S_PA, S_XA) = -beta * a / (va * va) * (qa - a * u[S_XAD] - leak);
    /* dp_B/dt = K/V_B (-Q_B + A x_a' + C_L (p_A - p_B)), V_B = V_B0 - A x_a */
    JE(S_PB, S_PB) = beta / vb * (-qb_pb - cl);
    JE(S_PB, S_PA) = beta / vb * cl;
    JE(S_PB, S_XS) = -beta / vb * qb_xs;
    JE(S_PB, S_XAD) = beta * a / vb;
    JE(S_PB, S_XA) = beta * a / (vb * vb) * (-qb + a * u[S_XAD] + leak);
    JE(S_XA, S_XAD) = 1.0;
    JE(S_XAD, S_PA) += a / r->piston_mass;
    JE(S_XAD, S_PB) -= a / r->piston_mass;
    JE(S_XAD, S_XAD) -= r->piston_friction / r->piston_mass;
    JE(S_IE, S_XA) = -1.0; /* d/dt IE = r(t) - x_a */
    if (s->o->spool_blocked)
        return;
    /* x_s'' = w^2 (sat(u) - x_s) - 2 zeta w x_s'; sat' = 1 inside [-1, 1] */
    double rdot, ref = sim_command(s, t, &rdot);
    double wv = 2.0 * M_PI * r->valve_frequency, ctl = controller(s, ref, rdot, u);
    JE(S_XS, S_XSD) = 1.0;
    JE(S_XSD, S_XS) = -wv * wv;
    JE(S_XSD, S_XSD) = -2.0 * r->valve_damping * wv;
    if (fabs(ctl) < 1.0) {
        double g = wv * wv * r->output_scale;
        JE(S_XSD, S_XA) -= g * r->p_gain;
        JE(S_XSD, S_XAD) -= g * r->d_gain;
        JE(S_XSD, S_IE) += g * r->i_gain;
        JE(S_XSD, S_PA) -= g * r->dp_feedback;
        JE(S_XSD, S_PB) += g * r->dp_feedback;
    }
}

/* The analytic Jacobian of rig_rhs, jac zeroed by the caller. */
static int rig_jac(sim_ctx_t *s, double t, const double *u, double *jac)
{
    const int n = s->n;
    const double m1 = s->c->damper.moving_mass, ma = s->c->rig.piston_mass;
    double x = (u[S_Y] - s->y0) - u[S_XA], xd = u[S_YD] - u[S_XAD];
    damper_out_t dm;
    damper_lin_t l;
    if (rig_damper(s, u, NULL, x, xd, &dm, &l, true))
        return -1;
    if (s->o->damper == SIM_DAMPER_HYDRAULIC) {
        rig_chain(jac, n, S_PR, l.dpr, 1.0, true);
        rig_chain(jac, n, S_PC, l.dpc, 1.0, true);
    }
    bool hyd = s->o->damper == SIM_DAMPER_HYDRAULIC; /* F_d depends on the pressures */
    /* m1 y'' = -F_tm(y, y') - F_d */
    JE(S_Y, S_YD) = 1.0;
    rig_chain(jac, n, S_YD, l.fd, -1.0 / m1, hyd);
    JE(S_YD, S_Y) -= top_mount_tangent_stiffness(&s->c->top_mount, s->d, u[S_Y]) / m1;
    JE(S_YD, S_YD) -= s->c->top_mount.damping / m1;
    /* m_a x_a'' = A (p_A - p_B) - c_a x_a' + F_d */
    rig_chain(jac, n, S_XAD, l.fd, 1.0 / ma, hyd);
    rig_jac_actuator(s, t, u, jac);
    if (s->iw >= 0) {
        /* W' = F_d x', D' = dp Q + friction x' */
        rig_chain(jac, n, s->iw + E_W, l.fd, xd, hyd);
        JE(s->iw + E_W, S_YD) += dm.fd;
        JE(s->iw + E_W, S_XAD) -= dm.fd;
        rig_chain(jac, n, s->iw + E_D, l.pw, 1.0, hyd);
    }
    return 0;
}

void sim_dyno_stroke(const sim_ctx_t *s, double t, double *x, double *xd)
{
    double w = 2.0 * M_PI * s->o->dyno_frequency, a = s->o->dyno_amplitude;
    *x = a * sin(w * t);
    *xd = a * w * cos(w * t);
    if (s->o->pulse_velocity != 0.0) {
        /* a 5 ms half-sine velocity pulse at t = 10 ms: a violent rebound blow */
        const double t0 = 10 * MS, tp = 5 * MS;
        double vp = s->o->pulse_velocity;
        if (t > t0 && t < t0 + tp) {
            *xd += vp * sin(M_PI * (t - t0) / tp);
            *x += vp * tp / M_PI * (1.0 - cos(M_PI * (t - t0) / tp));
        } else if (t >= t0 + tp) {
            *x += 2.0 * vp * tp / M_PI;
        }
    }
}

int sim_dyno_rhs(double t, const double *u, double *du, const sim_ctx_t *s, double *fd_out)
{
    double x, xd;
    damper_out_t dm;
    sim_dyno_stroke(s, t, &x, &xd);
    if (damper_rhs(s, u[D_PR], u[D_PC], x, xd, s->iv >= 0 ? u + s->iv : NULL,
                   s->iv >= 0 ? du + s->iv : NULL, &dm, NULL, true))
        return -1;
    du[D_PR] = dm.dpr;
    du[D_PC] = dm.dpc;
    if (s->iw >= 0) {
        du[s->iw + E_W] = dm.fd * xd;
        du[s->iw + E_D] = dm.pw;
    }
    if (fd_out)
        *fd_out = dm.fd;
    return 0;
}

/* The dyno's Jacobian: the stroke is imposed, only the pressures are states. */
static int dyno_jac(const sim_ctx_t *s, double t, const double *u, double *jac)
{
    const int n = s->n;
    double x, xd;
    damper_out_t dm;
    damper_lin_t l;
    sim_dyno_stroke(s, t, &x, &xd);
    if (damper_rhs(s, u[D_PR], u[D_PC], x, xd, NULL, NULL, &dm, &l, true))
        return -1;
    JE(D_PR, D_PR) = l.dpr[L_PR];
    JE(D_PR, D_PC) = l.dpr[L_PC];
    JE(D_PC, D_PR) = l.dpc[L_PR];
    JE(D_PC, D_PC) = l.dpc[L_PC];
    if (s->iw >= 0)
        for (int j = 0; j < 2; j++) {
            JE(s->iw + E_W, j) = l.fd[j] * xd;
            JE(s->iw + E_D, j) = l.pw[j];
        }
    return 0;
}
#undef JE

int sim_rhs(sim_ctx_t *s, double t, const double *u, double *du)
{
    return s->o->mode == SIM_DYNO ? sim_dyno_rhs(t, u, du, s, NULL)
                                  : sim_rig_rhs(t, u, du, s, NULL, NULL);
}

/* df/du at (t, u), column-major n x n. */
int sim_jac(sim_ctx_t *s, double t, const double *u, double *jac)
{
    memset(jac, 0, sizeof(double) * (size_t)s->n * (size_t)s->n);
    if (s->vd)
        return -1; /* no analytic Jacobian of the valves' lifts */
    return s->o->mode == SIM_DYNO ? dyno_jac(s, t, u, jac) : rig_jac(s, t, u, jac);
}

double sim_oil_mass(const sim_ctx_t *s, double ur, double uc, double x)
{
    const damper_params_t *p = &s->damper;
    double pr = sim_chamber_pressure(s, ur), pc = sim_chamber_pressure(s, uc);
    double vr = p->rebound_volume - s->a_reb * x;
    double vg = gas_volume(p, pc);
    double vc = p->compression_volume + p->gas_volume + p->piston_area * x - vg;
    return fluid_density(&s->fluid, pr) * vr + fluid_density(&s->fluid, pc) * vc;
}
