/* shockopt optimize: the case as an opt/ problem, NSGA-II in threads, results
 * to a directory.  The damper problem lives here (src/), so opt/ never sees a
 * damper. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case_io.h"
#include "cli.h"
#include "evaluate.h"
#include "nsga2.h"
#include "rank.h"
#include "vibration.h"

/* ---- the damper as an optimization problem ---- */

typedef struct {
    const case_t *c;
    vibration_t *vib; /* shared read-only; NULL without eps_PSD */
} damper_problem_t;

enum { OBJ_DF = 0, OBJ_PSD = 1 }; /* eps_S is the last objective */

static int damper_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)worker;
    const damper_problem_t *dp = ctx;
    int level[CASE_NVARS];
    for (int j = 0; j < CASE_NVARS; j++)
        level[j] = (int)x[j] + 1; /* opt/ counts levels from 0, eq. 15 from 1 */
    design_t d;
    eval_qs_t r;
    if (case_design_from_levels(dp->c, level, &d, NULL) ||
        evaluate_quasi_static(dp->c, &d, &r, NULL))
        return 1;
    int m = dp->vib ? 3 : 2;
    f[OBJ_DF] = r.eps_df;
    f[m - 1] = r.eps_s;
    g[0] = dp->c->constraints.force_in_band ? r.band_violation : 0.0;
    g[1] = r.stress_excess;
    g[2] = 0.0;
    if (dp->vib) {
        double eps;
        if (vibration_eps_psd(dp->vib, dp->c, &d, &eps, NULL, NULL, NULL))
            return 2; /* a failed solve marks the design failed, the run goes on */
        f[OBJ_PSD] = eps;
        if (dp->c->constraints.max_psd_error > 0)
            g[2] = eps - dp->c->constraints.max_psd_error;
    }
    return 0;
}

static void damper_problem(const case_t *c, damper_problem_t *dp, opt_problem_t *p)
{
    memset(p, 0, sizeof *p);
    p->nvar = CASE_NVARS;
    p->nobj = dp->vib ? 3 : 2;
    p->ncon = 3;
    for (int j = 0; j < CASE_NVARS; j++)
        p->levels[j] = c->levels[j].n;
    p->eval = damper_eval;
    p->ctx = dp;
    dp->c = c;
}

/* ---- signals: the one place a static is unavoidable ---- */

/* A signal handler can only reach static storage; the lock-free atomic it sets
 * is the run's cancel flag, read between designs and generations. */
static atomic_int *cancel_flag;

static void on_signal(int sig)
{
    (void)sig;
    if (cancel_flag)
        atomic_store(cancel_flag, 1);
}

/* ---- output ---- */

typedef struct {
    FILE *log;
    int tty;
} progress_ctx_t;

static void progress(const opt_progress_t *p, void *arg)
{
    progress_ctx_t *pc = arg;
    char line[256];
    snprintf(line, sizeof line,
             "gen %d: %ld evaluations (%ld unique), front %d, HV %.5g, best %.4g %.4g %.4g, "
             "%.1f s, ETA %.0f s",
             p->generation, p->evaluations, p->unique, p->front_size, p->hv, p->best[0], p->best[1],
             p->best[2], p->elapsed, p->eta);
    if (pc->tty)
        fprintf(stderr, "\r\033[K%s", line);
    else
        fprintf(stderr, "%s\n", line);
    if (pc->log)
        fprintf(pc->log, "%s\n", line);
}

static int write_atomic(const char *dir, const char *name, int (*writer)(FILE *f, const void *arg),
                        const void *arg)
{
    char path[1024], tmp[1100];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return -1;
    fchmod(fd, 0644);
    FILE *f = fdopen(fd, "w");
    int rc = f ? writer(f, arg) : -1;
    if (f && (fflush(f) || fsync(fileno(f))))
        rc = -1;
    if (f && fclose(f))
        rc = -1;
    if (!rc && rename(tmp, path))
        rc = -1;
    if (rc)
        unlink(tmp);
    return rc;
}

typedef struct {
    const case_t *c;
    const nsga2_t *s;
    int m;
} out_ctx_t;

static void put_design(FILE *f, const case_t *c, const double *x)
{
    int level[CASE_NVARS];
    for (int j = 0; j < CASE_NVARS; j++)
        level[j] = (int)x[j] + 1;
    design_t d;
    case_design_from_levels(c, level, &d, NULL);
    fprintf(f, "%d,%d,%d,%d,%d,%d,%.6g,%d,%.6g,%d,%.6g,%.6g", level[0], level[1], level[2],
            level[3], level[4], level[5], d.thickness[DIR_COMPRESSION] * 1e3,
            d.discs[DIR_COMPRESSION], d.thickness[DIR_REBOUND] * 1e3, d.discs[DIR_REBOUND],
            d.force_factor, d.displacement_factor);
}

static const char *obj_header(int m)
{
    return m == 3 ? "eps_df,eps_psd,eps_s" : "eps_df,eps_s";
}

static const char *design_header =
    "x1,x2,x3,x4,x5,x6,compression_thickness_mm,compression_discs,rebound_thickness_mm,"
    "rebound_discs,top_mount_force_factor,top_mount_displacement_factor";

/* the front ranked by Minkowski distance (eq. 10, case preferences) */
static int ranked_front(const out_ctx_t *o, int **order, double **dist)
{
    const double *x, *f;
    int n = nsga2_front(o->s, &x, &f, NULL);
    *order = malloc(sizeof(int) * (size_t)(n ? n : 1));
    *dist = malloc(sizeof(double) * (size_t)(n ? n : 1));
    double p0[OPT_MAX_OBJ] = {0};
    const preference_params_t *pr = &o->c->preferences;
    int k = case_find_design(o->c, pr->reference);
    if (k >= 0) {
        /* the reference design's own objectives as P0 (eq. 9) */
        design_t d;
        eval_qs_t r;
        if (!case_design_from_levels(o->c, o->c->design[k].level, &d, NULL) &&
            !evaluate_quasi_static(o->c, &d, &r, NULL)) {
            p0[0] = r.eps_df;
            p0[o->m - 1] = r.eps_s;
        }
    }
    rank_minkowski(f, n, o->m, p0, pr->minkowski_c, pr->normalize, *dist);
    rank_order(*dist, n, *order);
    return n;
}

static int write_pareto(FILE *fp, const void *arg)
{
    const out_ctx_t *o = arg;
    const double *x, *f, *g;
    nsga2_front(o->s, &x, &f, &g);
    int *order;
    double *dist;
    int n = ranked_front(o, &order, &dist);
    fprintf(fp, "rank,minkowski,%s,%s,band_violation,stress_excess,psd_excess\n", design_header,
            obj_header(o->m));
    for (int a = 0; a < n; a++) {
        int i = order[a];
        fprintf(fp, "%d,%.10g,", a + 1, dist[i]);
        put_design(fp, o->c, x + (size_t)i * CASE_NVARS);
        for (int j = 0; j < o->m; j++)
            fprintf(fp, ",%.10g", f[(size_t)i * o->m + j]);
        for (int j = 0; j < 3; j++)
            fprintf(fp, ",%.10g", g[(size_t)i * 3 + j]);
        fputc('\n', fp);
    }
    free(order);
    free(dist);
    return ferror(fp) ? -1 : 0;
}

static int write_evaluations(FILE *fp, const void *arg)
{
    const out_ctx_t *o = arg;
    const opt_memo_t *m = nsga2_memo(o->s);
    fprintf(fp, "order,%s,%s,band_violation,stress_excess,psd_excess,status\n", design_header,
            obj_header(o->m));
    for (int i = 0; i < opt_memo_count(m); i++) {
        fprintf(fp, "%d,", i + 1);
        put_design(fp, o->c, opt_memo_x(m, i));
        int st = opt_memo_status(m, i);
        for (int j = 0; j < o->m; j++) {
            if (st)
                fputs(",", fp);
            else
                fprintf(fp, ",%.10g", opt_memo_f(m, i)[j]);
        }
        for (int j = 0; j < 3; j++)
            fprintf(fp, ",%.10g", opt_memo_g(m, i)[j]);
        fprintf(fp, ",%s\n", st ? "failed" : "ok");
    }
    return ferror(fp) ? -1 : 0;
}

static int write_checkpoint(FILE *fp, const void *arg)
{
    return nsga2_save(((const out_ctx_t *)arg)->s, fp);
}

static void optimize_usage(FILE *f)
{
    fprintf(f, "usage: shockopt optimize [-c CASE] [--pop N] [--gens N] [--seed S] [--threads N]\n"
               "                         [--no-psd] [--out DIR] [--resume DIR]\n\n"
               "Find the Pareto front of eps_DF, eps_PSD and eps_S (eq. 11-14) over the case's\n"
               "design space with NSGA-II (constraints: forces in band, critical stress, optional\n"
               "PSD limit).  Settings default to the case's optimizer group.  Progress goes to\n"
               "stderr; Ctrl-C or SIGTERM stops cleanly and keeps everything found.  DIR gets\n"
               "pareto.csv (ranked by Minkowski distance, eq. 10), evaluations.csv (every unique\n"
               "design), result.cfg (the case with the top-ranked design as reference_design),\n"
               "run.log and checkpoint.cfg (resume with --resume DIR, same settings).\n"
               "  --no-psd   optimize eps_DF and eps_S only (quasi-static, fast)\n");
}

int cli_optimize(int argc, char **argv)
{
    static const struct option opts[] = {
        {"case", required_argument, NULL, 'c'},    {"pop", required_argument, NULL, 'p'},
        {"gens", required_argument, NULL, 'g'},    {"seed", required_argument, NULL, 's'},
        {"threads", required_argument, NULL, 't'}, {"out", required_argument, NULL, 'o'},
        {"resume", required_argument, NULL, 'r'},  {"no-psd", no_argument, NULL, 'P'},
        {"help", no_argument, NULL, 'h'},          {NULL, 0, NULL, 0}};
    const char *case_path = NULL, *out = "shockopt-run", *resume = NULL;
    long pop = -1, gens = -1, seed = -1, threads = -1;
    int no_psd = 0, ch;
    char *end;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:o:h", opts, NULL)) != -1) {
        long *dst = ch == 'p' ? &pop : ch == 'g' ? &gens : ch == 's' ? &seed : &threads;
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'o':
            out = optarg;
            break;
        case 'r':
            resume = optarg;
            break;
        case 'P':
            no_psd = 1;
            break;
        case 'p':
        case 'g':
        case 's':
        case 't':
            *dst = strtol(optarg, &end, 10);
            if (*end || *dst < 0 || *dst > 1000000000) {
                fprintf(stderr, "shockopt optimize: --%s '%s' must be a non-negative integer\n",
                        ch == 'p'   ? "pop"
                        : ch == 'g' ? "gens"
                        : ch == 's' ? "seed"
                                    : "threads",
                        optarg);
                return EXIT_USAGE;
            }
            break;
        case 'h':
            optimize_usage(stdout);
            return EXIT_OK;
        default:
            optimize_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "shockopt optimize: unexpected argument '%s'\n", argv[optind]);
        return EXIT_USAGE;
    }
    if (resume)
        out = resume;
    if (pop >= 0 && pop < 4) {
        fprintf(stderr, "shockopt optimize: --pop must be at least 4\n");
        return EXIT_USAGE;
    }
    int rc = EXIT_OK;
    case_t *c = malloc(sizeof *c);
    damper_problem_t dp = {0};
    nsga2_t *s = NULL;
    FILE *log = NULL;
    err_t e = {0};
    atomic_int cancel = 0;
    if (!c)
        return EXIT_RUN;
    if ((rc = cli_load_case(case_path, c)))
        goto cleanup;
    if (mkdir(out, 0755) && errno != EEXIST) {
        fprintf(stderr, "shockopt optimize: %s: %s\n", out, strerror(errno));
        rc = EXIT_USAGE;
        goto cleanup;
    }
    const optimizer_params_t *op = &c->optimizer;
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = pop >= 0 ? (int)pop : op->population;
    o.generations = gens >= 0 ? (int)gens : op->generations;
    o.seed = (uint64_t)(seed >= 0 ? seed : op->seed);
    o.threads = threads >= 0 ? (int)threads : op->threads;
    o.pareto_fraction = op->pareto_fraction;
    o.crossover_fraction = op->crossover_fraction;
    o.mutation_rate = op->mutation_rate;
    o.max_evaluations = op->max_evaluations;
    o.max_time = op->max_time;
    o.stall_generations = op->stall_generations;
    o.hv_tolerance = op->hv_tolerance;
    o.cancel = &cancel;
    /* seed the first population with the case's named designs (paper §4) */
    double initial[CASE_MAX_DESIGNS * CASE_NVARS];
    for (int i = 0; i < c->n_designs; i++)
        for (int j = 0; j < CASE_NVARS; j++)
            initial[i * CASE_NVARS + j] = c->design[i].level[j] - 1;
    if (op->seed_weighted_sum) {
        o.n_initial = c->n_designs;
        o.initial = initial;
    }
    if (!no_psd && vibration_create(c, true, &dp.vib, &e)) {
        fprintf(stderr, "shockopt optimize: PSD target: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    opt_problem_t prob;
    damper_problem(c, &dp, &prob);
    char path[1024];
    snprintf(path, sizeof path, "%s/run.log", out);
    log = fopen(path, resume ? "a" : "w");
    progress_ctx_t pc = {log, isatty(STDERR_FILENO)};
    o.progress = progress;
    o.progress_arg = &pc;
    if (nsga2_create(&prob, &o, &s)) {
        fprintf(stderr, "shockopt optimize: cannot set up the optimizer\n");
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (log)
        fprintf(log,
                "shockopt %s optimize: case %s, population %d, generations %d, seed %llu, "
                "threads %d, objectives %s, design space %.0f designs%s\n",
                SHOCKOPT_VERSION, case_path ? case_path : "built-in", o.population, o.generations,
                (unsigned long long)o.seed, o.threads, obj_header(prob.nobj),
                opt_problem_space_size(&prob), resume ? " (resumed)" : "");
    if (resume) {
        char err[512];
        snprintf(path, sizeof path, "%s/checkpoint.cfg", resume);
        if (nsga2_load(s, path, err, sizeof err)) {
            fprintf(stderr, "shockopt optimize: %s\n", err);
            rc = EXIT_USAGE;
            goto cleanup;
        }
    }
    cancel_flag = &cancel;
    struct sigaction sa = {0};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    out_ctx_t oc = {c, s, prob.nobj};
    nsga2_stop_t stop;
    while ((stop = nsga2_step(s)) == NSGA2_RUNNING || nsga2_generation(s) >= 0) {
        /* everything is written after each generation: a kill loses at most one */
        if (write_atomic(out, "checkpoint.cfg", write_checkpoint, &oc) ||
            write_atomic(out, "pareto.csv", write_pareto, &oc) ||
            write_atomic(out, "evaluations.csv", write_evaluations, &oc)) {
            fprintf(stderr, "shockopt optimize: cannot write to %s\n", out);
            rc = EXIT_RUN;
            break;
        }
        if (stop != NSGA2_RUNNING)
            break;
    }
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    cancel_flag = NULL;
    if (pc.tty)
        fputc('\n', stderr);
    int *order;
    double *dist;
    int n = ranked_front(&oc, &order, &dist);
    if (n > 0) {
        const double *x, *f;
        nsga2_front(s, &x, &f, NULL);
        case_t *res = malloc(sizeof *res);
        *res = *c;
        int k = res->n_designs < CASE_MAX_DESIGNS ? res->n_designs++ : CASE_MAX_DESIGNS - 1;
        named_design_t *nd = &res->design[k];
        snprintf(nd->name, sizeof nd->name, "optimum");
        snprintf(nd->note, sizeof nd->note, "top-ranked of %d on the front, seed %llu", n,
                 (unsigned long long)o.seed);
        for (int j = 0; j < CASE_NVARS; j++)
            nd->level[j] = (int)x[(size_t)order[0] * CASE_NVARS + j] + 1;
        snprintf(res->reference_design, sizeof res->reference_design, "optimum");
        snprintf(path, sizeof path, "%s/result.cfg", out);
        if (case_io_save(path, res, &e)) {
            fprintf(stderr, "shockopt optimize: %s\n", e.msg);
            rc = EXIT_RUN;
        }
        free(res);
    }
    free(order);
    free(dist);
    const opt_progress_t *p = nsga2_progress(s);
    fprintf(stderr,
            "shockopt optimize: %s after generation %d: %ld unique evaluations, %d on "
            "the front, results in %s/\n",
            nsga2_stop_name(stop), nsga2_generation(s), p->unique, n, out);
    if (log)
        fprintf(log, "stopped: %s at generation %d, %ld unique evaluations, %.2f s\n",
                nsga2_stop_name(stop), nsga2_generation(s), p->unique, p->elapsed);
cleanup:
    if (log)
        fclose(log);
    nsga2_free(s);
    vibration_free(dp.vib);
    free(c);
    return rc;
}
