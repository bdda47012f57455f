/* checkpoint — the NSGA-II state to and from a libconfig file (checkpoint.h);
 * the text's writers, its reading and its checksums in checkpoint_text.c
 * (which knows no libconfig: this file is its only user in opt/). */
#define _GNU_SOURCE /* fopencookie */
#include "checkpoint.h"

#include <errno.h>
#include <libconfig.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "checkpoint_text.h"
#include "infile.h"
#include "nsga2_impl.h"

/* 3: the checksums group (checkpoint_text.h) */
#define CKPT_VERSION 3
/* A regular file and at most 2 GB: a directory or a device would make
 * libconfig's scanner exit or never end (a memo row is ~0.4 kB, so millions
 * of designs fit). */
#define CKPT_MAX_BYTES (2LL << 30)

static void put_memo(const nsga2_t *s, FILE *f)
{
    int n = opt_memo_count(s->memo), w = s->nv + s->m + s->nc;
    fprintf(f, "  memo = (");
    for (int i = 0; i < n; i++) {
        fputs(i ? ",\n    [" : "\n    [", f);
        double row[OPT_MAX_VARS + OPT_MAX_OBJ + OPT_MAX_CON];
        memcpy(row, opt_memo_x(s->memo, i), sizeof(double) * s->nv);
        memcpy(row + s->nv, opt_memo_f(s->memo, i), sizeof(double) * s->m);
        if (s->nc)
            memcpy(row + s->nv + s->m, opt_memo_g(s->memo, i), sizeof(double) * s->nc);
        for (int j = 0; j < w; j++) {
            if (j)
                fputs(", ", f);
            ckpt_put_num(f, row[j]);
        }
        fputc(']', f);
    }
    fputs(" );\n  memo_status = [", f);
    for (int i = 0; i < n; i++)
        fprintf(f, "%s%d", i ? ", " : "", opt_memo_status(s->memo, i));
    fputs("];\n", f);
}

static int save_state(const nsga2_t *s, FILE *f, err_t *e)
{
    fprintf(f,
            "# shockopt NSGA-II checkpoint (libconfig syntax): resume with --resume\n"
            "nsga2 = {\n  version = %d;\n  nvar = %d;\n  nobj = %d;\n  ncon = %d;\n"
            "  population = %d;\n  seed = %lluL;\n  levels = [",
            CKPT_VERSION, s->nv, s->m, s->nc, s->N, (unsigned long long)s->o.seed);
    for (int j = 0; j < s->nv; j++)
        fprintf(f, "%s%d", j ? ", " : "", s->p.levels[j]);
    fputs("];\n", f);
    ckpt_put_vec(f, "lower", s->p.lower, s->nv);
    ckpt_put_vec(f, "upper", s->p.upper, s->nv);
    fprintf(f,
            "  generation = %d;\n  evaluations = %ldL;\n  unique = %ldL;\n  elapsed_s = ", s->gen,
            s->evaluations, s->unique);
    ckpt_put_num(f, s->prog.elapsed);
    fprintf(f, ";\n  have_ref = %s;\n", s->have_ref ? "true" : "false");
    ckpt_put_vec(f, "ref", s->ref, s->m);
    ckpt_put_vec(f, "ideal", s->ideal, s->m);
    fprintf(f, "  box_generation = %d;\n", s->box_gen);
    ckpt_put_ints(f, "box_free", s->box_free, s->m);
    ckpt_put_vec(f, "hv", s->hv, s->gen >= 0 ? s->gen + 1 : 0);
    int np = s->gen >= 0 ? s->N : 0;
    ckpt_put_rows(f, "pop_x", s->x, np, s->nv);
    ckpt_put_rows(f, "pop_f", s->f, np, s->m);
    if (s->nc)
        ckpt_put_rows(f, "pop_g", s->g, np, s->nc);
    ckpt_put_ints(f, "pop_status", s->st, np);
    const double *ax, *af, *ag;
    /* the archive is filtered on reading; nsga2_step leaves it filtered */
    int na = opt_archive_get(s->archive, &ax, &af, &ag, e);
    if (na < 0)
        return SO_ERR_RUN;
    ckpt_put_rows(f, "archive_x", ax, na, s->nv);
    ckpt_put_rows(f, "archive_f", af, na, s->m);
    if (s->nc)
        ckpt_put_rows(f, "archive_g", ag, na, s->nc);
    if (s->memo)
        put_memo(s, f);
    fputs("};\n", f);
    return ferror(f) ? err_set(e, SO_ERR_RUN, "checkpoint: write error") : SO_OK;
}

/* The state's text goes to the file and through the checksums' scanner. */
typedef struct {
    FILE *out;
    ckpt_sums_t sums;
} tee_t;

static ssize_t tee_write(void *cookie, const char *data, size_t n)
{
    tee_t *t = cookie;
    ckpt_sums_feed(&t->sums, data, n);
    return fwrite(data, 1, n, t->out) == n ? (ssize_t)n : -1;
}

int nsga2_save(const nsga2_t *s, FILE *f, err_t *e)
{
    tee_t t = {.out = f};
    ckpt_sums_init(&t.sums);
    FILE *h = fopencookie(&t, "w", (cookie_io_functions_t){.write = tee_write});
    if (!h)
        return err_set(e, SO_ERR_RUN, "checkpoint: out of memory");
    int rc = save_state(s, h, e);
    if (fclose(h) != 0 && !rc)
        rc = err_set(e, SO_ERR_RUN, "checkpoint: write error");
    if (!rc)
        ckpt_sums_put(f, &t.sums);
    return rc || !ferror(f) ? rc : err_set(e, SO_ERR_RUN, "checkpoint: write error");
}

/* ------------------------------------------------------------------ load */

/* Read path (ckpt_read_text: its refusals) and parse it into cfg, the sums of
 * its text into sums (may be NULL): SO_OK, or SO_ERR_INPUT (unreadable,
 * syntax) / SO_ERR_RUN (out of memory) with e set.  libconfig does not check
 * every allocation of its parser (a failed one loses a name or a value
 * silently): errno ENOMEM after the parse is a file not read, whatever it
 * returned. */
static int read_config(config_t *cfg, const char *path, ckpt_sums_t *sums, err_t *e)
{
    char *text = NULL;
    int rc = ckpt_read_text(path, CKPT_MAX_BYTES, &text, e);
    if (rc)
        return rc;
    errno = 0;
    int ok = config_read_string(cfg, text) == CONFIG_TRUE;
    if (errno == ENOMEM)
        rc = err_set(e, SO_ERR_RUN, "%s: out of memory reading the checkpoint", path);
    else if (!ok)
        rc = err_set(e, SO_ERR_INPUT, "%s:%d: %s", path, config_error_line(cfg),
                     config_error_text(cfg));
    else if (sums) {
        ckpt_sums_init(sums);
        ckpt_sums_feed(sums, text, strlen(text));
    }
    free(text);
    return rc;
}

/* The file's checksums group against the sums of its text. */
static int check_sums(const config_setting_t *g, const ckpt_sums_t *have, const char *path,
                      err_t *e)
{
    if (!g || !config_setting_is_group(g))
        return err_set(e, SO_ERR_INPUT,
                       "%s: no checksums group (cut short, or edited: the solver state is "
                       "checked item by item)",
                       path);
    ckpt_sums_t *want = malloc(sizeof *want);
    if (!want)
        return err_set(e, SO_ERR_RUN, "%s: out of memory", path);
    ckpt_sums_init(want);
    int rc = SO_OK;
    for (int k = 0, n = config_setting_length(g); k < n && !rc; k++) {
        const config_setting_t *m = config_setting_get_elem(g, (unsigned)k);
        const char *nm = config_setting_name(m), *hex = config_setting_get_string(m);
        rc = ckpt_sums_add(want, nm ? nm : "", hex ? hex : "", path, e);
    }
    if (!rc)
        rc = ckpt_sums_check(have, want, path, e);
    free(want);
    return rc;
}

typedef struct {
    const char *path;
    const config_setting_t *grp;
    err_t *e;
} rd_t;

static int bad(const rd_t *r, const char *key, const char *what)
{
    return err_set(r->e, SO_ERR_INPUT, "%s: checkpoint key %s: %s", r->path, key, what);
}

static int get_int(const rd_t *r, const char *key, long long lo, long long hi, long long *v)
{
    const config_setting_t *s = config_setting_get_member(r->grp, key);
    int t = s ? config_setting_type(s) : 0;
    if (t != CONFIG_TYPE_INT && t != CONFIG_TYPE_INT64)
        return bad(r, key, "missing or not an integer");
    *v = config_setting_get_int64(s);
    if (*v < lo || *v > hi) {
        char m[96];
        snprintf(m, sizeof m, "%lld outside %lld..%lld", *v, lo, hi);
        return bad(r, key, m);
    }
    return SO_OK;
}

/* Check a value against the run's: a checkpoint of another run is refused. */
static int same(const rd_t *r, const char *key, long long want)
{
    long long v = 0;
    int rc = get_int(r, key, LLONG_MIN, LLONG_MAX, &v);
    if (rc)
        return rc;
    if (v != want) {
        char m[128];
        snprintf(m, sizeof m, "%lld, but this run has %lld: a checkpoint of another run", v, want);
        return bad(r, key, m);
    }
    return SO_OK;
}

/* n numbers (n < 0: any count, returned), each finite. */
static int get_vec(const rd_t *r, const char *key, double *a, int n, int *count)
{
    const config_setting_t *l = config_setting_get_member(r->grp, key);
    if (!l || !config_setting_is_array(l))
        return bad(r, key, "missing or not an array");
    int len = config_setting_length(l);
    if (n >= 0 && len != n) {
        char m[64];
        snprintf(m, sizeof m, "%d values, %d expected", len, n);
        return bad(r, key, m);
    }
    for (int j = 0; j < len; j++) {
        const config_setting_t *v = config_setting_get_elem(l, (unsigned)j);
        if (config_setting_type(v) != CONFIG_TYPE_FLOAT ||
            !isfinite(a[j] = config_setting_get_float(v)))
            return bad(r, key, "a value is not a finite number");
    }
    if (count)
        *count = len;
    return SO_OK;
}

/* n rows of w finite numbers (n < 0: the list's length, returned in *count). */
static int get_rows(const rd_t *r, const char *key, double **a, int n, int w, int *count)
{
    const config_setting_t *l = config_setting_get_member(r->grp, key);
    if (!l || !config_setting_is_list(l))
        return bad(r, key, "missing or not a list");
    int len = config_setting_length(l);
    if (n >= 0 && len != n) {
        char m[64];
        snprintf(m, sizeof m, "%d rows, %d expected", len, n);
        return bad(r, key, m);
    }
    if (!*a && !(*a = malloc(sizeof(double) * (size_t)(len ? len : 1) * w)))
        return err_set(r->e, SO_ERR_RUN, "%s: out of memory reading %s", r->path, key);
    for (int i = 0; i < len; i++) {
        const config_setting_t *row = config_setting_get_elem(l, (unsigned)i);
        if (!row || !config_setting_is_array(row) || config_setting_length(row) != w)
            return bad(r, key, "a row of the wrong length");
        for (int j = 0; j < w; j++) {
            const config_setting_t *v = config_setting_get_elem(row, (unsigned)j);
            double x;
            if (config_setting_type(v) != CONFIG_TYPE_FLOAT ||
                !isfinite(x = config_setting_get_float(v)))
                return bad(r, key, "a value is not a finite number");
            (*a)[(size_t)i * w + j] = x;
        }
    }
    if (count)
        *count = len;
    return SO_OK;
}

/* n integers of [lo, hi]. */
static int get_ints(const rd_t *r, const char *key, int *a, int n, int lo, int hi)
{
    const config_setting_t *l = config_setting_get_member(r->grp, key);
    if (!l || !config_setting_is_array(l) || config_setting_length(l) != n)
        return bad(r, key, "missing or of the wrong length");
    for (int i = 0; i < n; i++) {
        const config_setting_t *v = config_setting_get_elem(l, (unsigned)i);
        if (config_setting_type(v) != CONFIG_TYPE_INT || (a[i] = config_setting_get_int(v)) < lo ||
            a[i] > hi) {
            char m[64];
            snprintf(m, sizeof m, "a value not an integer of %d..%d", lo, hi);
            return bad(r, key, m);
        }
    }
    return SO_OK;
}

static int get_status(const rd_t *r, const char *key, int *a, int n)
{
    const config_setting_t *l = config_setting_get_member(r->grp, key);
    if (!l || !config_setting_is_array(l) || config_setting_length(l) != n)
        return bad(r, key, "missing or of the wrong length");
    for (int i = 0; i < n; i++) {
        const config_setting_t *v = config_setting_get_elem(l, (unsigned)i);
        if (config_setting_type(v) != CONFIG_TYPE_INT)
            return bad(r, key, "a status is not an integer");
        a[i] = config_setting_get_int(v);
        if (a[i] == OPT_CANCELLED)
            return bad(r, key, "a cancelled design (not a complete generation)");
        if (a[i] == OPT_EVAL_NOMEM)
            return bad(r, key, "a design not evaluated (not a complete generation)");
    }
    return SO_OK;
}

/* Each design inside the design space: levels integral and in range. */
static int check_designs(const rd_t *r, const nsga2_t *s, const char *key, const double *x, int n,
                         int stride)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < s->nv; j++) {
            double v = x[(size_t)i * stride + j];
            int ok = s->p.levels[j] > 0 ? v == floor(v) && v >= 0 && v < s->p.levels[j]
                                        : v >= s->p.lower[j] && v <= s->p.upper[j];
            if (!ok)
                return bad(r, key, "a design outside the design space");
        }
    return SO_OK;
}

static int check_identity(const rd_t *r, const nsga2_t *s)
{
    int rc;
    if ((rc = same(r, "version", CKPT_VERSION)) || (rc = same(r, "nvar", s->nv)) ||
        (rc = same(r, "nobj", s->m)) || (rc = same(r, "ncon", s->nc)) ||
        (rc = same(r, "population", s->N)))
        return rc;
    const config_setting_t *sd = config_setting_get_member(r->grp, "seed");
    if (!sd || (config_setting_type(sd) != CONFIG_TYPE_INT64 &&
                config_setting_type(sd) != CONFIG_TYPE_INT))
        return bad(r, "seed", "missing or not an integer");
    if ((uint64_t)config_setting_get_int64(sd) != s->o.seed) {
        char m[128];
        snprintf(m, sizeof m, "%llu, but this run has %llu: a checkpoint of another run",
                 (unsigned long long)config_setting_get_int64(sd), (unsigned long long)s->o.seed);
        return bad(r, "seed", m);
    }
    const config_setting_t *lv = config_setting_get_member(r->grp, "levels");
    if (!lv || config_setting_length(lv) != s->nv)
        return bad(r, "levels", "missing or of the wrong length");
    for (int j = 0; j < s->nv; j++)
        if (config_setting_get_int_elem(lv, j) != s->p.levels[j])
            return bad(r, "levels", "another design space: a checkpoint of another run");
    double lo[OPT_MAX_VARS], hi[OPT_MAX_VARS];
    if ((rc = get_vec(r, "lower", lo, s->nv, NULL)) || (rc = get_vec(r, "upper", hi, s->nv, NULL)))
        return rc;
    for (int j = 0; j < s->nv; j++)
        if (!s->p.levels[j] && (lo[j] != s->p.lower[j] || hi[j] != s->p.upper[j]))
            return bad(r, "lower", "other bounds: a checkpoint of another run");
    return SO_OK;
}

/* The population (generation >= 0). */
static int load_population(const rd_t *r, nsga2_t *s)
{
    int rc;
    if ((rc = get_rows(r, "pop_x", &s->x, s->N, s->nv, NULL)) ||
        (rc = get_rows(r, "pop_f", &s->f, s->N, s->m, NULL)) ||
        (s->nc && (rc = get_rows(r, "pop_g", &s->g, s->N, s->nc, NULL))) ||
        (rc = get_status(r, "pop_status", s->st, s->N)) ||
        (rc = check_designs(r, s, "pop_x", s->x, s->N, s->nv)))
        return rc;
    for (int i = 0; i < s->N; i++) {
        if (s->st[i] != 0)
            for (int j = 0; j < s->m; j++)
                s->f[(size_t)i * s->m + j] = INFINITY;
        s->cv[i] = nsga2_violation(s, s->g + (size_t)i * s->nc, s->st[i]);
    }
    return SO_OK;
}

static int load_archive(const rd_t *r, nsga2_t *s)
{
    double *tx = NULL, *tf = NULL, *tg = NULL;
    int na = 0, rc;
    if (!(rc = get_rows(r, "archive_x", &tx, -1, s->nv, &na)) &&
        !(rc = get_rows(r, "archive_f", &tf, na, s->m, NULL)) &&
        !(rc = s->nc ? get_rows(r, "archive_g", &tg, na, s->nc, NULL) : SO_OK) &&
        !(rc = check_designs(r, s, "archive_x", tx, na, s->nv))) {
        for (int i = 0; i < na && !rc; i++) {
            const double *g = s->nc ? tg + (size_t)i * s->nc : NULL;
            if (g && nsga2_violation(s, g, 0) > 0)
                rc = bad(r, "archive_g", "an infeasible design in the archive");
            else if ((rc = opt_archive_add(s->archive, tx + (size_t)i * s->nv,
                                           tf + (size_t)i * s->m, g, r->e)))
                err_prefix(r->e, "%s", r->path); /* out of memory */
        }
        const double *ax, *af;
        int kept = rc ? 0 : opt_archive_get(s->archive, &ax, &af, NULL, r->e);
        if (kept < 0)
            rc = err_prefix(r->e, "%s", r->path); /* out of memory filtering it */
        else if (!rc && kept != na)
            rc = bad(r, "archive_f", "members dominate one another");
    }
    free(tx);
    free(tf);
    free(tg);
    return rc;
}

static int load_memo(const rd_t *r, nsga2_t *s, long long unique)
{
    int w = s->nv + s->m + s->nc, n = 0, rc;
    double *row = NULL;
    int *ms = NULL;
    if (!(rc = get_rows(r, "memo", &row, -1, w, &n))) {
        if (n != unique)
            rc = bad(r, "memo", "not as many designs as unique evaluations");
        else if (!(ms = malloc(sizeof(int) * (size_t)(n ? n : 1))))
            rc = err_set(r->e, SO_ERR_RUN, "%s: out of memory", r->path);
        else if (!(rc = get_status(r, "memo_status", ms, n)))
            rc = check_designs(r, s, "memo", row, n, w);
    }
    for (int i = 0; !rc && i < n; i++) {
        double *d = row + (size_t)i * w;
        if (opt_memo_find(s->memo, d) >= 0)
            rc = bad(r, "memo", "a design twice");
        else if ((rc = opt_memo_add(s->memo, d, d + s->nv, d + s->nv + s->m, ms[i], r->e)))
            err_prefix(r->e, "%s", r->path);
    }
    free(row);
    free(ms);
    return rc;
}

static int load_group(const rd_t *r, nsga2_t *s)
{
    int rc = check_identity(r, s);
    long long gen = 0, ev = 0, un = 0;
    double el;
    int have_ref = 0, nhv = 0;
    if (rc || (rc = get_int(r, "generation", 0, s->o.generations, &gen)) ||
        (rc = get_int(r, "evaluations", 0, LONG_MAX / 2, &ev)) ||
        (rc = get_int(r, "unique", 0, ev, &un)))
        return rc;
    if (!config_setting_lookup_float(r->grp, "elapsed_s", &el) || !(el >= 0) || !isfinite(el))
        return bad(r, "elapsed_s", "missing or not a non-negative number");
    if (!config_setting_lookup_bool(r->grp, "have_ref", &have_ref))
        return bad(r, "have_ref", "missing or not a boolean");
    if ((rc = get_vec(r, "ref", s->ref, s->m, NULL)) ||
        (rc = get_vec(r, "ideal", s->ideal, s->m, NULL)))
        return rc;
    for (int j = 0; have_ref && j < s->m; j++)
        if (!(s->ideal[j] < s->ref[j]))
            return bad(r, "ideal", "not below ref in every objective");
    /* the stall window's start and the box's ends that may widen
     * (nsga2_progress.c); a checkpoint of an older shockopt has neither: its
     * box was fixed at the start, for good */
    long long box_gen = 0;
    if (config_setting_get_member(r->grp, "box_generation") &&
        (rc = get_int(r, "box_generation", 0, gen, &box_gen)))
        return rc;
    int box_free[OPT_MAX_OBJ] = {0};
    if (config_setting_get_member(r->grp, "box_free") &&
        (rc =
             get_ints(r, "box_free", box_free, s->m, 0, NSGA2_BOX_REF_FREE | NSGA2_BOX_IDEAL_FREE)))
        return rc;
    if ((rc = get_vec(r, "hv", s->hv, (int)gen + 1, &nhv)))
        return rc;
    for (int k = 0; k <= gen; k++)
        if (!(s->hv[k] >= 0 && s->hv[k] <= 1))
            return bad(r, "hv", "a value outside [0, 1]");
    if ((rc = load_population(r, s)) || (rc = load_archive(r, s)) ||
        (s->memo && (rc = load_memo(r, s, un))))
        return rc;
    s->gen = (int)gen;
    s->evaluations = (long)ev;
    s->unique = (long)un;
    s->have_ref = have_ref;
    s->box_gen = (int)box_gen;
    memcpy(s->box_free, box_free, sizeof box_free);
    s->elapsed_before = el;
    return SO_OK;
}

int nsga2_verify(const char *path, err_t *e)
{
    int rc = infile_check(path, CKPT_MAX_BYTES, "a checkpoint", NULL, e);
    if (rc)
        return rc;
    config_t cfg;
    config_init(&cfg);
    ckpt_sums_t sums;
    if ((rc = read_config(&cfg, path, &sums, e)) == SO_OK)
        rc = config_lookup(&cfg, "nsga2")
                 ? check_sums(config_lookup(&cfg, "checksums"), &sums, path, e)
                 : err_set(e, SO_ERR_INPUT, "%s: not an NSGA-II checkpoint (no nsga2 group)", path);
    config_destroy(&cfg);
    return rc;
}

int nsga2_load(nsga2_t *s, const char *path, err_t *e)
{
    if (s->gen >= 0 || (s->memo && opt_memo_count(s->memo) > 0))
        return err_set(e, SO_ERR_INPUT, "%s: load into a fresh solver (no warm start)", path);
    int rc = infile_check(path, CKPT_MAX_BYTES, "a checkpoint", NULL, e);
    if (rc)
        return rc;
    config_t cfg;
    config_init(&cfg);
    ckpt_sums_t sums;
    if ((rc = read_config(&cfg, path, &sums, e)) == SO_OK) {
        rd_t r = {path, config_lookup(&cfg, "nsga2"), e};
        rc = r.grp
                 ? load_group(&r, s)
                 : err_set(e, SO_ERR_INPUT, "%s: not an NSGA-II checkpoint (no nsga2 group)", path);
        /* last: a value wrong by the rules above is named by them */
        if (!rc)
            rc = check_sums(config_lookup(&cfg, "checksums"), &sums, path, e);
    }
    config_destroy(&cfg);
    if (rc) {
        /* leave the solver as created */
        opt_archive_clear(s->archive);
        s->gen = -1;
        s->have_ref = 0;
        return rc;
    }
    if (nsga2_resumed(s, s->elapsed_before) == NSGA2_FAILED) {
        rc = nsga2_error(s, e);
        err_prefix(e, "%s: resuming", path);
        return rc;
    }
    return SO_OK;
}

/* ------------------------------------------------------------ run record */

int nsga2_run_add(nsga2_run_t *r, const char *key, err_t *e, const char *fmt, ...)
{
    if (r->n >= NSGA2_RUN_MAX_ITEMS)
        return err_set(e, SO_ERR_INPUT, "run record: more than %d items", NSGA2_RUN_MAX_ITEMS);
    if (!*key || strchr(key, '='))
        return err_set(e, SO_ERR_INPUT, "run record: key '%s' is empty or holds '='", key);
    char *d = r->item[r->n];
    int k = snprintf(d, NSGA2_RUN_TEXT, "%s=", key);
    va_list ap;
    va_start(ap, fmt);
    int v =
        k > 0 && k < NSGA2_RUN_TEXT ? vsnprintf(d + k, NSGA2_RUN_TEXT - (size_t)k, fmt, ap) : -1;
    va_end(ap);
    if (v < 0 || k + v >= NSGA2_RUN_TEXT)
        return err_set(e, SO_ERR_INPUT, "run record: %s: longer than %d characters", key,
                       NSGA2_RUN_TEXT - 1);
    r->n++;
    return SO_OK;
}

const char *nsga2_run_get(const nsga2_run_t *r, const char *key, int k)
{
    size_t n = strlen(key);
    for (int i = 0; i < r->n; i++)
        if (!strncmp(r->item[i], key, n) && r->item[i][n] == '=' && k-- == 0)
            return r->item[i] + n + 1;
    return NULL;
}

/* A libconfig string: quotes, backslashes and control bytes escaped. */
static void put_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(f, "\\x%02x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

int nsga2_save_run(const nsga2_t *s, const nsga2_run_t *run, FILE *f, err_t *e)
{
    int rc = nsga2_save(s, f, e);
    if (rc || !run)
        return rc;
    fputs("run = {\n  digest = ", f);
    put_str(f, run->digest);
    fputs(";\n  options = [", f);
    for (int i = 0; i < run->n; i++) {
        fputs(i ? ",\n    " : "\n    ", f);
        put_str(f, run->item[i]);
    }
    fputs(" ];\n};\n", f);
    return ferror(f) ? err_set(e, SO_ERR_RUN, "checkpoint: write error") : SO_OK;
}

/* One string of the record into dst (NSGA2_RUN_TEXT bytes). */
static int run_string(const char *path, const char *key, const config_setting_t *v, char *dst,
                      err_t *e)
{
    const char *t =
        v && config_setting_type(v) == CONFIG_TYPE_STRING ? config_setting_get_string(v) : NULL;
    if (!t)
        return err_set(e, SO_ERR_INPUT, "%s: checkpoint key run.%s: missing or not a string", path,
                       key);
    if (strlen(t) >= NSGA2_RUN_TEXT)
        return err_set(e, SO_ERR_INPUT, "%s: checkpoint key run.%s: longer than %d characters",
                       path, key, NSGA2_RUN_TEXT - 1);
    strcpy(dst, t);
    return SO_OK;
}

static int read_run_group(const char *path, const config_setting_t *g, nsga2_run_t *run, err_t *e)
{
    if (!g)
        return err_set(e, SO_ERR_INPUT,
                       "%s: no run record (group run: digest and options; a checkpoint of an "
                       "older version)",
                       path);
    int rc = run_string(path, "digest", config_setting_get_member(g, "digest"), run->digest, e);
    const config_setting_t *l = config_setting_get_member(g, "options");
    if (rc)
        return rc;
    if (!l || !config_setting_is_array(l) || config_setting_length(l) > NSGA2_RUN_MAX_ITEMS)
        return err_set(e, SO_ERR_INPUT,
                       "%s: checkpoint key run.options: missing, not an array or over %d items",
                       path, NSGA2_RUN_MAX_ITEMS);
    run->n = config_setting_length(l);
    for (int i = 0; i < run->n; i++) {
        char *it = run->item[i];
        if ((rc = run_string(path, "options", config_setting_get_elem(l, (unsigned)i), it, e)))
            return rc;
        if (it[0] == '=' || !strchr(it, '='))
            return err_set(e, SO_ERR_INPUT, "%s: checkpoint key run.options: '%s' is not key=value",
                           path, it);
    }
    return SO_OK;
}

int nsga2_read_run(const char *path, nsga2_run_t *run, err_t *e)
{
    memset(run, 0, sizeof *run);
    int rc = infile_check(path, CKPT_MAX_BYTES, "a checkpoint", NULL, e);
    if (rc)
        return rc;
    config_t cfg;
    config_init(&cfg);
    if ((rc = read_config(&cfg, path, NULL, e)) == SO_OK)
        rc = read_run_group(path, config_lookup(&cfg, "run"), run, e);
    config_destroy(&cfg);
    if (rc)
        memset(run, 0, sizeof *run);
    return rc;
}
