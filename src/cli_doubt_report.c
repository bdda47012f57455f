/* shockopt doubt's report (cli_doubt.h): per variant who is on the front,
 * who left and who joined; per design its rank under every variant and its
 * verdict (doubt_verdict); the conclusions that hold.  Text, --json, or
 * --csv (a row per variant and design, what the TUI's Pareto screen reads). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_doubt.h"
#include "units.h"

/* Column codes of the parameters in the per-design table. */
static const char *const codes[UNC_COUNT] = {"c_tm", "v_s", "F_c", "chk", "K", "zeta"};

/* "19 [3 7 3 4 1 8]" (a design of the case by name) or "[3 7 3 4 1 10]". */
static void label(const case_t *c, const double *x, char *buf, size_t n)
{
    int lv[CASE_NVARS];
    for (int j = 0; j < CASE_NVARS; j++)
        lv[j] = (int)x[j] + 1;
    const char *name = NULL;
    for (int k = 0; k < c->n_designs && !name; k++)
        if (!memcmp(c->design[k].level, lv, sizeof lv))
            name = c->design[k].name;
    dp_design_label(name, lv, buf, n);
}

static const double *xi(const doubt_t *d, int i)
{
    return d->x + (size_t)i * CASE_NVARS;
}

static const double *fi(const doubt_t *d, int k, int i)
{
    return d->f + ((size_t)k * d->n + i) * d->m;
}

/* eps_PSD of design i under variant k, NaN where the rig was not run. */
static double eps_psd(const doubt_t *d, int k, int i)
{
    if (d->m < 3 || doubt_front(d, k, i) < 0 || fi(d, k, i)[1] == DP_PSD_SKIPPED)
        return NAN;
    return fi(d, k, i)[1];
}

/* The mean change of eps_PSD of the nominal front under variant k (paired:
 * the same designs on the same excitation), NaN without the rig. */
static double mean_shift(const doubt_t *d, int k, int *count)
{
    double s = 0;
    *count = 0;
    for (int i = 0; i < d->n; i++) {
        double a = eps_psd(d, 0, i), b = eps_psd(d, k, i);
        if (doubt_front(d, 0, i) > 0 && !isnan(a) && !isnan(b)) {
            s += b - a;
            ++*count;
        }
    }
    return *count ? s / *count : NAN;
}

static void variant_name(const doubt_variant_t *v, char *buf, size_t n)
{
    snprintf(buf, n, "%s %s", doubt_param_name(v->param), doubt_side_name(v->side));
}

/* The designs of variant k with pred: on its front (what 1), off it though
 * on the nominal's (2), on it though off the nominal's (3). */
static int list_of(const doubt_t *d, const case_t *c, int k, int what, char *buf, size_t n)
{
    size_t at = 0;
    int cnt = 0;
    buf[0] = '\0';
    for (int r = 1; what == 1 && r <= d->n; r++) /* in rank order */
        for (int i = 0; i < d->n; i++)
            if (doubt_front(d, k, i) == r) {
                char l[80];
                label(c, xi(d, i), l, sizeof l);
                at += (size_t)snprintf(buf + at, at < n ? n - at : 0, "%s%s", cnt++ ? ", " : "", l);
            }
    for (int i = 0; what != 1 && i < d->n; i++) {
        bool nom = doubt_front(d, 0, i) > 0, now = doubt_front(d, k, i) > 0;
        if ((what == 2 && nom && !now) || (what == 3 && !nom && now)) {
            char l[80];
            label(c, xi(d, i), l, sizeof l);
            at += (size_t)snprintf(buf + at, at < n ? n - at : 0, "%s%s%s", cnt++ ? ", " : "", l,
                                   doubt_front(d, k, i) == DOUBT_INFEASIBLE ? " (infeasible)"
                                   : doubt_front(d, k, i) == DOUBT_FAILED   ? " (failed)"
                                                                            : "");
        }
    }
    return cnt;
}

static void put_header(FILE *f, const doubt_args_t *a, const case_t *c, const doubt_set_t *s,
                       const doubt_t *d)
{
    fprintf(f, "model doubt: %d front designs from %s and %d near misses (%s%s)\n", s->nfront,
            s->source, s->n - s->nfront, s->near_rule,
            s->near_found > s->n - s->nfront ? ", the first kept: --near" : "");
    if (d->record_s > 0)
        fprintf(f,
                "eps_PSD on the front's %g s record; every variant on the one excitation, seed "
                "%d (paired); the PSD target (design %s %+g dB) %s\n",
                d->record_s, c->excitation.seed, c->objectives.baseline,
                c->objectives.psd_target_offset,
                a->fixed_target ? "the nominal model's for every variant (--fixed-target)"
                                : "re-run under each variant");
    else
        fprintf(f, "without the rig (eps_DF and eps_S): only the quasi-static model's parameters "
                   "act\n");
}

static void put_variants(FILE *f, const case_t *c, const doubt_t *d)
{
    fprintf(f, "\n%-24s %-15s %5s %9s  %s\n", "variant", "value", "front", "d eps_PSD",
            "rank order / left / joined");
    for (int k = 0; k < d->nv; k++) {
        char vn[64], val[64], buf[2048];
        variant_name(&d->v[k], vn, sizeof vn);
        if (k == 0)
            snprintf(val, sizeof val, "-");
        else
            doubt_value_text(&d->v[k], val, sizeof val);
        int cnt, nf = list_of(d, c, k, 1, buf, sizeof buf);
        double sh = mean_shift(d, k, &cnt);
        fprintf(f, "%-24s %-15s %5d ", k ? vn : "nominal", val, nf);
        if (isnan(sh) || k == 0)
            fprintf(f, "%9s  ", "");
        else
            fprintf(f, "%+9.4f  ", sh);
        fprintf(f, "%s\n", nf ? buf : "(no feasible design)");
        if (k == 0)
            continue;
        if (list_of(d, c, k, 2, buf, sizeof buf))
            fprintf(f, "%52s left: %s\n", "", buf);
        if (list_of(d, c, k, 3, buf, sizeof buf))
            fprintf(f, "%52s joined: %s\n", "", buf);
    }
}

static void put_designs(FILE *f, const case_t *c, const doubt_t *d)
{
    fprintf(f, "\nrank on each variant's front (- off it, x infeasible, ! failed; nom: nominal)\n");
    fprintf(f, "%-22s %4s", "design", "nom");
    for (int k = 1; k < d->nv; k++)
        fprintf(f, " %4s%c", codes[d->v[k].param], d->v[k].side == DOUBT_LOW ? '-' : '+');
    fprintf(f, "  verdict\n");
    for (int i = 0; i < d->n; i++) {
        char l[80], v[512];
        label(c, xi(d, i), l, sizeof l);
        fprintf(f, "%-22s", l);
        for (int k = 0; k < d->nv; k++) {
            int r = doubt_front(d, k, i);
            char cell[16];
            snprintf(cell, sizeof cell, "%d", r);
            fprintf(f, " %*s", k ? 5 : 4,
                    r > 0                   ? cell
                    : r == DOUBT_OFF        ? "-"
                    : r == DOUBT_INFEASIBLE ? "x"
                                            : "!");
        }
        doubt_verdict(d, i, v, sizeof v);
        fprintf(f, "  %s\n", v);
    }
}

/* Variant k changes nothing: the same front in the same order. */
static bool same_as_nominal(const doubt_t *d, int k)
{
    for (int i = 0; i < d->n; i++)
        if (doubt_front(d, k, i) != doubt_front(d, 0, i) &&
            (doubt_front(d, k, i) > 0 || doubt_front(d, 0, i) > 0))
            return false;
    return true;
}

/* The variants that leave no feasible design, one line ("" when none). */
static int empty_variants(const doubt_t *d, char *buf, size_t n)
{
    size_t at = 0;
    int cnt = 0;
    buf[0] = '\0';
    for (int k = 1; k < d->nv; k++)
        if (doubt_front_empty(d, k)) {
            char vn[64];
            variant_name(&d->v[k], vn, sizeof vn);
            at += (size_t)snprintf(buf + at, at < n ? n - at : 0, "%s%s", cnt++ ? ", " : "", vn);
        }
    return cnt;
}

/* Design i's verdict as a conclusion. */
static void put_design_conclusion(FILE *f, const case_t *c, const doubt_t *d, int i)
{
    char l[80], v[512];
    label(c, xi(d, i), l, sizeof l);
    doubt_verdict(d, i, v, sizeof v);
    int lo = d->n, hi = 0;
    for (int k = 0; k < d->nv; k++) {
        int r = doubt_front(d, k, i);
        lo = r > 0 && r < lo ? r : lo;
        hi = r > hi ? r : hi;
    }
    if (!strcmp(v, "holds (rank 1 throughout)"))
        fprintf(f, "  - %s is rank 1 under every variation\n", l);
    else if (!strcmp(v, "holds"))
        fprintf(f, "  - %s stays on the front under every variation (rank %d to %d)\n", l, lo, hi);
    else if (!strncmp(v, "leaves with ", 12))
        fprintf(f, "  - %s's place depends on the model: it leaves the front with %s\n", l, v + 12);
    else if (!strncmp(v, "near miss (joins with ", 22))
        fprintf(f, "  - near miss %s joins the front with %.*s\n", l, (int)strlen(v + 22) - 1,
                v + 22);
}

/* Designs a and b share their stacks (x1..x4: the valves; x5, x6 the mount). */
static bool same_stacks(const doubt_t *d, int a, int b)
{
    return !memcmp(xi(d, a), xi(d, b), sizeof(double) * 4);
}

/* The nominal front's stack pairs: those that keep a place on every front
 * (on another mount, maybe) and, per variant, the designs that moved to
 * another mount with the same stacks. */
static void put_stacks(FILE *f, const case_t *c, const doubt_t *d)
{
    for (int i = 0; i < d->n; i++) {
        if (doubt_front(d, 0, i) <= 0)
            continue;
        bool first = true, held = true;
        for (int j = 0; j < i; j++)
            first &= !(doubt_front(d, 0, j) > 0 && same_stacks(d, i, j));
        for (int k = 1; first && k < d->nv; k++) {
            bool any = doubt_front_empty(d, k);
            for (int j = 0; !any && j < d->n; j++)
                any = doubt_front(d, k, j) > 0 && same_stacks(d, i, j);
            held &= any;
        }
        const double *x = xi(d, i);
        if (first && held)
            fprintf(f,
                    "  - stacks [%d %d %d %d] (x1..x4) keep a place on the front under every "
                    "variation with a feasible design\n",
                    (int)x[0] + 1, (int)x[1] + 1, (int)x[2] + 1, (int)x[3] + 1);
    }
    for (int k = 1; k < d->nv; k++) {
        char vn[64], moves[1024] = "";
        size_t at = 0;
        variant_name(&d->v[k], vn, sizeof vn);
        for (int i = 0; i < d->n; i++) {
            if (doubt_front(d, 0, i) <= 0 || doubt_front(d, k, i) > 0)
                continue;
            for (int j = 0; j < d->n; j++)
                if (j != i && same_stacks(d, i, j) && doubt_front(d, k, j) > 0 &&
                    doubt_front(d, 0, j) <= 0) {
                    char a[80], b[80];
                    label(c, xi(d, i), a, sizeof a);
                    label(c, xi(d, j), b, sizeof b);
                    at += (size_t)snprintf(moves + at, at < sizeof moves ? sizeof moves - at : 0,
                                           "%s%s -> %s", at ? ", " : "", a, b);
                    break;
                }
        }
        if (moves[0])
            fprintf(f, "  - with %s the same stacks win on another mount: %s\n", vn, moves);
    }
}

/* The conclusions, one a line. */
static void put_conclusions(FILE *f, const case_t *c, const doubt_t *d)
{
    char none[1024];
    int ne = empty_variants(d, none, sizeof none);
    fprintf(f, "\nconclusions that hold (%d variants, one parameter at a time):\n", d->nv - 1);
    if (ne)
        fprintf(f,
                "  - %s leave%s no feasible design: the front itself depends on %s (the "
                "lines below are about the other %d variants)\n",
                none, ne > 1 ? "" : "s", ne > 1 ? "them" : "it", d->nv - 1 - ne);
    for (int i = 0; i < d->n; i++)
        put_design_conclusion(f, c, d, i);
    put_stacks(f, c, d);
    int r1 = -1;
    for (int i = 0; i < d->n; i++)
        r1 = doubt_front(d, 0, i) == 1 ? i : r1;
    for (int k = 1; k < d->nv; k++) {
        char vn[64], l[80];
        variant_name(&d->v[k], vn, sizeof vn);
        int now = -1;
        for (int i = 0; i < d->n; i++)
            now = doubt_front(d, k, i) == 1 ? i : now;
        if (now != r1 && now >= 0) {
            label(c, xi(d, now), l, sizeof l);
            fprintf(f, "  - with %s rank 1 is %s\n", vn, l);
        }
    }
    for (int p = 0; p < UNC_COUNT; p++) {
        int kl = -1, kh = -1;
        for (int k = 1; k < d->nv; k++)
            if (d->v[k].param == p)
                *(d->v[k].side == DOUBT_LOW ? &kl : &kh) = k;
        if (kl < 0)
            fprintf(f, "  - %s (%s) not varied: model_uncertainty gives it no range\n",
                    doubt_param_name(p), doubt_param_key(p));
        else if (same_as_nominal(d, kl) && same_as_nominal(d, kh))
            fprintf(f, "  - %s changes neither the front nor its ranking\n", doubt_param_name(p));
    }
}

static void put_text(FILE *f, const doubt_args_t *a, const case_t *c, const doubt_set_t *s,
                     const doubt_t *d)
{
    put_header(f, a, c, s, d);
    put_variants(f, c, d);
    put_designs(f, c, d);
    put_conclusions(f, c, d);
}

/* ------------------------------------------------------------------ CSV */

static void put_num(FILE *f, double v)
{
    if (isfinite(v))
        cli_put_num(f, v);
    fputc(',', f);
}

static int put_csv(FILE *f, const doubt_args_t *a, const case_t *c, const doubt_t *d, int argc,
                   char **argv)
{
    char about[128];
    if (d->record_s > 0)
        snprintf(about, sizeof about, "%d designs (%d on the front), record %g s", d->n, d->nfront,
                 d->record_s);
    else
        snprintf(about, sizeof about, "%d designs (%d on the front), without the rig", d->n,
                 d->nfront);
    int rc = cli_csv_header(f, &cli_cmd_doubt, a->case_path, c, about, argc, argv);
    if (rc)
        return rc;
    fputs("parameter,side,value,value2,unit,role,x1,x2,x3,x4,x5,x6,eps_df,eps_psd,eps_s,"
          "eps_psd_se,feasible,front_rank,status,verdict\n",
          f);
    for (int k = 0; k < d->nv; k++)
        for (int i = 0; i < d->n; i++) {
            const doubt_variant_t *v = &d->v[k];
            double s = doubt_param_scale(v->param);
            fprintf(f, "%s,%s,", doubt_param_name(v->param), doubt_side_name(v->side));
            put_num(f, k ? v->value / s : NAN);
            put_num(f, k && v->param == UNC_CHECK_RAMP ? v->value2 / s : NAN);
            fprintf(f, "%s,%s,", k ? doubt_param_unit(v->param) : "",
                    i < d->nfront ? "front" : "near");
            for (int j = 0; j < CASE_NVARS; j++)
                fprintf(f, "%d,", (int)xi(d, i)[j] + 1);
            int r = doubt_front(d, k, i);
            const double *fv = fi(d, k, i);
            const double *g = d->g + ((size_t)k * d->n + i) * DP_NCON;
            bool ok = r != DOUBT_FAILED;
            put_num(f, ok ? fv[0] : NAN);
            put_num(f, ok ? eps_psd(d, k, i) : NAN);
            put_num(f, ok ? fv[DP_F_S(d->m)] : NAN);
            put_num(f,
                    ok && !isnan(eps_psd(d, k, i)) && g[DP_G_PSD_SE] < 0 ? -g[DP_G_PSD_SE] : NAN);
            fprintf(f, "%s,%d,%s,", ok ? (r == DOUBT_INFEASIBLE ? "0" : "1") : "", r > 0 ? r : 0,
                    r == DOUBT_FAILED       ? "failed"
                    : r == DOUBT_INFEASIBLE ? "infeasible"
                    : r > 0                 ? "front"
                                            : "off");
            char vd[512];
            doubt_verdict(d, i, vd, sizeof vd);
            fprintf(f, "%s\n", vd); /* no comma in it: one cell */
        }
    return EXIT_OK;
}

/* ------------------------------------------------------------------ JSON */

static void put_json(FILE *f, const case_t *c, const doubt_set_t *s, const doubt_t *d)
{
    fputs("{\"record_s\": ", f);
    cli_json_num(f, d->record_s > 0 ? d->record_s : NAN);
    fprintf(f, ", \"seed\": %d, \"front_source\": ", c->excitation.seed);
    cli_json_str(f, s->source);
    fputs(", \"near_rule\": ", f);
    cli_json_str(f, s->near_rule);
    fputs(",\n \"variants\": [", f);
    for (int k = 0; k < d->nv; k++) {
        const doubt_variant_t *v = &d->v[k];
        double sc = doubt_param_scale(v->param);
        fprintf(f, "%s\n  {\"parameter\": ", k ? "," : "");
        cli_json_str(f, doubt_param_name(v->param));
        fputs(", \"key\": ", f);
        cli_json_str(f, doubt_param_key(v->param));
        fputs(", \"side\": ", f);
        cli_json_str(f, doubt_side_name(v->side));
        fputs(", \"value\": ", f);
        cli_json_num(f, k ? v->value / sc : NAN);
        if (v->param == UNC_CHECK_RAMP) {
            fputs(", \"value2\": ", f);
            cli_json_num(f, v->value2 / sc);
        }
        fputs(", \"unit\": ", f);
        cli_json_str(f, doubt_param_unit(v->param));
        int cnt;
        fputs(", \"mean_eps_psd_shift\": ", f);
        cli_json_num(f, k ? mean_shift(d, k, &cnt) : NAN);
        fputs(", \"front\": [", f);
        int nf = 0;
        for (int r = 1; r <= d->n; r++)
            for (int i = 0; i < d->n; i++)
                if (doubt_front(d, k, i) == r)
                    fprintf(f, "%s%d", nf++ ? ", " : "", i);
        fputs("]}", f);
    }
    fputs("],\n \"designs\": [", f);
    for (int i = 0; i < d->n; i++) {
        char l[80], vd[512];
        label(c, xi(d, i), l, sizeof l);
        doubt_verdict(d, i, vd, sizeof vd);
        fprintf(f, "%s\n  {\"index\": %d, \"label\": ", i ? "," : "", i);
        cli_json_str(f, l);
        fputs(", \"levels\": [", f);
        for (int j = 0; j < CASE_NVARS; j++)
            fprintf(f, "%s%d", j ? ", " : "", (int)xi(d, i)[j] + 1);
        fprintf(f, "], \"role\": \"%s\", \"verdict\": ", i < d->nfront ? "front" : "near");
        cli_json_str(f, vd);
        fputs(", \"by_variant\": [", f);
        for (int k = 0; k < d->nv; k++) {
            int r = doubt_front(d, k, i);
            fprintf(f, "%s{\"front_rank\": %d, \"feasible\": %s, \"eps_df\": ", k ? ", " : "",
                    r > 0 ? r : 0, r >= 0 ? "true" : "false");
            cli_json_num(f, r != DOUBT_FAILED ? fi(d, k, i)[0] : NAN);
            fputs(", \"eps_psd\": ", f);
            cli_json_num(f, eps_psd(d, k, i));
            fputs(", \"eps_s\": ", f);
            cli_json_num(f, r != DOUBT_FAILED ? fi(d, k, i)[DP_F_S(d->m)] : NAN);
            fputs("}", f);
        }
        fputs("]}", f);
    }
    fputs("]}\n", f);
}

int cli_doubt_report(const doubt_args_t *a, const case_t *c, const doubt_set_t *s, const doubt_t *d,
                     int argc, char **argv)
{
    /* -o FILE: the CSV there and the report (text or --json) on standard
     * output; --csv: the CSV alone (on standard output without -o) */
    cli_out_t out = {0};
    int rc = cli_out_open(&out, a->out, "doubt"); /* no -o: standard output */
    if (rc)
        return rc;
    rc = a->out || a->csv ? put_csv(out.f, a, c, d, argc, argv) : EXIT_OK;
    if (a->out) { /* the CSV whole, or PATH as it was */
        int wr = cli_out_close(&out, !rc);
        rc = rc ? rc : wr;
    }
    if (!rc && !a->csv) {
        if (a->json)
            put_json(stdout, c, s, d);
        else
            put_text(stdout, a, c, s, d);
    }
    if (!a->out) { /* standard output flushed and checked (main's finish checks it too) */
        int wr = cli_out_close(&out, !rc);
        rc = rc ? rc : wr;
    }
    return rc;
}
