/* shockopt optimize, enumerate, rank: the case as an opt/ problem. */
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
#include "damper_problem.h"
#include "enumerate.h"
#include "nsga2.h"
#include "pareto.h"
#include "rank.h"

/* A signal handler can only reach static storage: the lock-free atomic it sets
 * is the run's cancel flag, read between designs and generations. */
static atomic_int *cancel_flag;

static void on_signal(int sig)
{
    (void)sig;
    if (cancel_flag)
        atomic_store(cancel_flag, 1);
}

static void catch_signals(atomic_int *flag)
{
    cancel_flag = flag;
    struct sigaction sa = {0};
    sa.sa_handler = flag ? on_signal : SIG_DFL;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

typedef struct {
    FILE *log;
    int tty;
} progress_ctx_t;

static void say(progress_ctx_t *pc, const char *line)
{
    if (pc->tty)
        fprintf(stderr, "\r\033[K%s", line);
    else
        fprintf(stderr, "%s\n", line);
    if (pc->log)
        fprintf(pc->log, "%s\n", line);
}

static void progress(const opt_progress_t *p, void *arg)
{
    char line[256];
    snprintf(line, sizeof line,
             "gen %d: %ld evaluations (%ld unique), front %d, HV %.5g, best %.4g %.4g %.4g, "
             "%.1f s, ETA %.0f s",
             p->generation, p->evaluations, p->unique, p->front_size, p->hv, p->best[0], p->best[1],
             p->best[2], p->elapsed, p->eta);
    say(arg, line);
}

/* Shared set-up of optimize and enumerate: case, output directory, rig target. */
typedef struct {
    case_t *c;
    vibration_t *vib;
    damper_problem_t dp;
    opt_problem_t prob;
    FILE *log;
} run_setup_t;

static int setup_run(const char *case_path, const char *dir, int no_psd, int append, run_setup_t *s)
{
    memset(s, 0, sizeof *s);
    err_t e = {0};
    s->c = malloc(sizeof *s->c);
    if (!s->c)
        return EXIT_RUN;
    int rc = cli_load_case(case_path, s->c);
    if (rc)
        return rc;
    if (mkdir(dir, 0755) && errno != EEXIST) {
        fprintf(stderr, "shockopt: %s: %s\n", dir, strerror(errno));
        return EXIT_USAGE;
    }
    if (!no_psd && vibration_create(s->c, true, &s->vib, &e)) {
        fprintf(stderr, "shockopt: PSD target: %s\n", e.msg);
        return EXIT_RUN;
    }
    damper_problem_setup(&s->dp, s->c, s->vib, &s->prob);
    char path[1024];
    snprintf(path, sizeof path, "%s/run.log", dir);
    s->log = fopen(path, append ? "a" : "w");
    return EXIT_OK;
}

static void free_run(run_setup_t *s)
{
    if (s->log)
        fclose(s->log);
    damper_problem_free(&s->dp);
    vibration_free(s->vib);
    free(s->c);
}

static int write_results(const char *dir, dp_results_t *r, const char *note)
{
    err_t e = {0};
    if (dp_write_atomic(dir, "pareto.csv", dp_write_pareto, r) ||
        (r->memo && dp_write_atomic(dir, "evaluations.csv", dp_write_evaluations, r))) {
        fprintf(stderr, "shockopt: cannot write to %s: %s\n", dir, strerror(errno));
        return EXIT_RUN;
    }
    if (r->n > 0 && dp_write_result_case(dir, r, note, &e)) {
        fprintf(stderr, "shockopt: %s\n", e.msg);
        return EXIT_RUN;
    }
    return EXIT_OK;
}

static int write_checkpoint(FILE *fp, const void *arg)
{
    return nsga2_save(arg, fp);
}

/* ---------------------------------------------------------------- optimize */

static void optimize_usage(FILE *f)
{
    fprintf(f, "usage: shockopt optimize [-c CASE] [--pop N] [--gens N] [--seed S] [--threads N]\n"
               "                         [--no-psd] [--out DIR] [--resume DIR]\n\n"
               "Find the Pareto front of eps_DF, eps_PSD and eps_S (eq. 11-14) over the case's\n"
               "design space with NSGA-II (constraints: forces in band, critical stress, optional\n"
               "PSD limit).  Settings default to the case's optimizer group; the first\n"
               "population holds the case's named designs when seed_weighted_sum is on.\n"
               "Progress goes to stderr; Ctrl-C or SIGTERM stops cleanly and keeps everything\n"
               "found.  DIR (default shockopt-run) gets, after every generation:\n"
               "  pareto.csv       the feasible front, ranked (eq. 10 + preferences)\n"
               "  evaluations.csv  every unique design evaluated\n"
               "  result.cfg       the case with the top-ranked design as reference_design\n"
               "  checkpoint.cfg   resume with --resume DIR and the same settings\n"
               "  run.log          settings, seed, version, progress, timings\n"
               "  --no-psd         eps_DF and eps_S only (quasi-static: fast)\n");
}

static int parse_count(const char *opt, const char *arg, long *out)
{
    char *end;
    *out = strtol(arg, &end, 10);
    if (*end || *out < 0 || *out > 1000000000) {
        fprintf(stderr, "shockopt: --%s '%s' must be a non-negative integer\n", opt, arg);
        return EXIT_USAGE;
    }
    return EXIT_OK;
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
    int no_psd = 0, ch, rc;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:o:h", opts, NULL)) != -1) {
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
            if ((rc = parse_count("pop", optarg, &pop)))
                return rc;
            break;
        case 'g':
            if ((rc = parse_count("gens", optarg, &gens)))
                return rc;
            break;
        case 's':
            if ((rc = parse_count("seed", optarg, &seed)))
                return rc;
            break;
        case 't':
            if ((rc = parse_count("threads", optarg, &threads)))
                return rc;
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
    if (pop >= 0 && (pop < 4 || pop > 5000)) {
        /* non-dominated sorting keeps a 2N x 2N dominance table */
        fprintf(stderr, "shockopt optimize: --pop must be in 4..5000\n");
        return EXIT_USAGE;
    }
    if (resume)
        out = resume;
    run_setup_t rs;
    nsga2_t *s = NULL;
    opt_memo_t *warm = NULL;
    atomic_int cancel = 0;
    if ((rc = setup_run(case_path, out, no_psd, resume != NULL, &rs)))
        goto cleanup;
    const case_t *c = rs.c;
    nsga2_options_t o;
    dp_nsga2_options(c, &o);
    if (pop >= 0)
        o.population = (int)pop;
    if (gens >= 0)
        o.generations = (int)gens;
    if (seed >= 0)
        o.seed = (uint64_t)seed;
    if (threads >= 0)
        o.threads = (int)threads;
    o.cancel = &cancel;
    double initial[DP_MAX_INITIAL * CASE_NVARS];
    progress_ctx_t pc = {rs.log, isatty(STDERR_FILENO)};
    if (!resume) { /* a resumed run has its population in the checkpoint */
        int seeded;
        catch_signals(&cancel);
        dp_initial_population(c, &rs.prob, &o, initial, &warm, &seeded);
        catch_signals(NULL);
        if (warm) {
            char line[160];
            snprintf(line, sizeof line, "weighted-sum seeding: %d designs from %d evaluations",
                     seeded, opt_memo_count(warm));
            say(&pc, line);
            if (pc.tty)
                fputc('\n', stderr);
        }
    }
    o.progress = progress;
    o.progress_arg = &pc;
    if (nsga2_create(&rs.prob, &o, &s)) {
        fprintf(stderr, "shockopt optimize: cannot set up the optimizer\n");
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (rs.log)
        fprintf(rs.log,
                "shockopt %s optimize: case %s, population %d, generations %d, seed %llu, "
                "threads %d, objectives %d, design space %.0f designs%s\n",
                SHOCKOPT_VERSION, case_path ? case_path : "built-in", o.population, o.generations,
                (unsigned long long)o.seed, o.threads, rs.prob.nobj,
                opt_problem_space_size(&rs.prob), resume ? " (resumed)" : "");
    if (resume) {
        char err[512], path[1024];
        snprintf(path, sizeof path, "%s/checkpoint.cfg", resume);
        if (nsga2_load(s, path, err, sizeof err)) {
            fprintf(stderr, "shockopt optimize: %s\n", err);
            rc = EXIT_USAGE;
            goto cleanup;
        }
    }
    dp_results_t res;
    err_t e = {0};
    if (dp_results_init(&res, c, rs.vib, rs.prob.nobj, &e)) {
        fprintf(stderr, "shockopt optimize: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    res.memo = nsga2_memo(s);
    char note[128];
    snprintf(note, sizeof note, "top-ranked design of optimize, seed %llu",
             (unsigned long long)o.seed);
    catch_signals(&cancel);
    nsga2_stop_t stop;
    do {
        stop = nsga2_step(s);
        /* everything is written after each generation (a kill loses at most one),
         * and also when a cancel came before the first population was complete:
         * what seeding evaluated is kept */
        res.n = nsga2_front(s, &res.x, &res.f, &res.g);
        if ((nsga2_generation(s) >= 0 &&
             dp_write_atomic(out, "checkpoint.cfg", write_checkpoint, s)) ||
            write_results(out, &res, note)) {
            fprintf(stderr, "shockopt optimize: cannot write to %s\n", out);
            rc = EXIT_RUN;
            break;
        }
    } while (stop == NSGA2_RUNNING);
    catch_signals(NULL);
    if (pc.tty)
        fputc('\n', stderr);
    const opt_progress_t *p = nsga2_progress(s);
    fprintf(stderr,
            "shockopt optimize: %s after generation %d: %ld unique evaluations, %d on the "
            "front, results in %s/\n",
            nsga2_stop_name(stop), nsga2_generation(s), p->unique, res.n, out);
    if (rs.log)
        fprintf(rs.log, "stopped: %s at generation %d, %ld unique evaluations, %.2f s\n",
                nsga2_stop_name(stop), nsga2_generation(s), p->unique, p->elapsed);
cleanup:
    nsga2_free(s);
    opt_memo_free(warm);
    free_run(&rs);
    return rc;
}

/* --------------------------------------------------------------- enumerate */

static void enumerate_usage(FILE *f)
{
    fprintf(f, "usage: shockopt enumerate [-c CASE] [--threads N] [--no-psd] [--out DIR]\n\n"
               "Evaluate every design of the case's design space (in batches, on all\n"
               "threads) and write the exact Pareto front as optimize does: DIR/pareto.csv,\n"
               "evaluations.csv, result.cfg, run.log.  The rig simulation is skipped for\n"
               "designs outside the force band or over the stress limit (no spectrum can\n"
               "make them feasible).  Ctrl-C stops and writes what was evaluated.\n");
}

static void enum_progress(long done, double total, void *arg)
{
    char line[160];
    snprintf(line, sizeof line, "enumerate: %ld of %.0f designs", done, total);
    say(arg, line);
}

int cli_enumerate(int argc, char **argv)
{
    static const struct option opts[] = {
        {"case", required_argument, NULL, 'c'}, {"threads", required_argument, NULL, 't'},
        {"out", required_argument, NULL, 'o'},  {"no-psd", no_argument, NULL, 'P'},
        {"help", no_argument, NULL, 'h'},       {NULL, 0, NULL, 0}};
    const char *case_path = NULL, *out = "shockopt-enumerate";
    long threads = -1;
    int no_psd = 0, ch, rc;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:o:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'o':
            out = optarg;
            break;
        case 'P':
            no_psd = 1;
            break;
        case 't':
            if ((rc = parse_count("threads", optarg, &threads)))
                return rc;
            break;
        case 'h':
            enumerate_usage(stdout);
            return EXIT_OK;
        default:
            enumerate_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "shockopt enumerate: unexpected argument '%s'\n", argv[optind]);
        return EXIT_USAGE;
    }
    run_setup_t rs;
    opt_pool_t *pool = NULL;
    opt_memo_t *memo = NULL;
    double *fx = NULL, *ff = NULL, *fg = NULL;
    int *idx = NULL;
    atomic_int cancel = 0;
    if ((rc = setup_run(case_path, out, no_psd, 0, &rs)))
        goto cleanup;
    int m = rs.prob.nobj;
    memo = opt_memo_create(CASE_NVARS, m, DP_NCON);
    if (!memo || opt_pool_create(threads >= 0 ? (int)threads : rs.c->optimizer.threads, &pool)) {
        rc = EXIT_RUN;
        goto cleanup;
    }
    progress_ctx_t pc = {rs.log, isatty(STDERR_FILENO)};
    if (rs.log)
        fprintf(rs.log, "shockopt %s enumerate: case %s, %.0f designs, %d threads, objectives %d\n",
                SHOCKOPT_VERSION, case_path ? case_path : "built-in",
                opt_problem_space_size(&rs.prob), opt_pool_threads(pool), m);
    catch_signals(&cancel);
    long done = opt_enumerate(&rs.prob, pool, 512, memo, &cancel, enum_progress, &pc);
    catch_signals(NULL);
    if (pc.tty)
        fputc('\n', stderr);
    /* the exact front: feasible, non-dominated */
    int n = opt_memo_count(memo);
    double *f = malloc(sizeof(double) * (size_t)(n ? n : 1) * m);
    double *cv = malloc(sizeof(double) * (size_t)(n ? n : 1));
    idx = malloc(sizeof(int) * (size_t)(n ? n : 1));
    for (int i = 0; i < n; i++) {
        memcpy(f + (size_t)i * m, opt_memo_f(memo, i), sizeof(double) * m);
        double v = opt_memo_status(memo, i) ? INFINITY : 0;
        for (int j = 0; j < DP_NCON; j++)
            v += fmax(0.0, opt_memo_g(memo, i)[j]);
        cv[i] = v;
    }
    int nf = pareto_filter(f, cv, n, m, idx);
    fx = malloc(sizeof(double) * (size_t)(nf ? nf : 1) * CASE_NVARS);
    ff = malloc(sizeof(double) * (size_t)(nf ? nf : 1) * m);
    fg = malloc(sizeof(double) * (size_t)(nf ? nf : 1) * DP_NCON);
    for (int a = 0; a < nf; a++) {
        memcpy(fx + (size_t)a * CASE_NVARS, opt_memo_x(memo, idx[a]), sizeof(double) * CASE_NVARS);
        memcpy(ff + (size_t)a * m, opt_memo_f(memo, idx[a]), sizeof(double) * m);
        memcpy(fg + (size_t)a * DP_NCON, opt_memo_g(memo, idx[a]), sizeof(double) * DP_NCON);
    }
    free(f);
    free(cv);
    dp_results_t res;
    err_t e = {0};
    if (dp_results_init(&res, rs.c, rs.vib, m, &e)) {
        fprintf(stderr, "shockopt enumerate: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    res.memo = memo;
    res.n = nf;
    res.x = fx;
    res.f = ff;
    res.g = fg;
    rc = write_results(out, &res, "top-ranked design of the exact front (enumerate)");
    fprintf(stderr,
            "shockopt enumerate: %ld designs evaluated%s, %d on the exact front, results "
            "in %s/\n",
            done, atomic_load(&cancel) ? " (cancelled)" : "", nf, out);
    if (rs.log)
        fprintf(rs.log, "done: %ld designs, %d on the front%s\n", done, nf,
                atomic_load(&cancel) ? ", cancelled" : "");
cleanup:
    free(fx);
    free(ff);
    free(fg);
    free(idx);
    opt_memo_free(memo);
    opt_pool_free(pool);
    free_run(&rs);
    return rc;
}

/* -------------------------------------------------------------------- rank */

static void rank_usage(FILE *f)
{
    fprintf(
        f, "usage: shockopt rank PARETO.csv [-c CASE] [--c C] [--ref REF] [--no-normalize]\n"
           "                     [--weights DISCS,THICKNESSES,LIFE] [--weighted-sum W1,W2[,W3]]\n\n"
           "Re-rank a front written by optimize or enumerate without re-running: Minkowski\n"
           "distance (eq. 10) with exponent C (1, 2, ... or inf) from REF (utopia, the name\n"
           "of a design in the case, or objective values v1,v2[,v3]), optionally normalized\n"
           "by the front's ideal-nadir range, plus the weighted customer preferences.\n"
           "Defaults come from the case's preferences group.  --weighted-sum ranks by the\n"
           "weighted sum of the (normalized) objectives instead (eq. 2), the single-\n"
           "objective scan the paper compares with.  Writes the ranked CSV to stdout.\n");
}

int cli_rank(int argc, char **argv)
{
    static const struct option opts[] = {
        {"case", required_argument, NULL, 'c'},    {"c", required_argument, NULL, 'C'},
        {"ref", required_argument, NULL, 'r'},     {"no-normalize", no_argument, NULL, 'N'},
        {"weights", required_argument, NULL, 'w'}, {"weighted-sum", required_argument, NULL, 'W'},
        {"help", no_argument, NULL, 'h'},          {NULL, 0, NULL, 0}};
    const char *case_path = NULL, *cexp = NULL, *ref = NULL, *weights = NULL, *wsum = NULL;
    int no_norm = 0, ch, rc;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            case_path = optarg;
            break;
        case 'C':
            cexp = optarg;
            break;
        case 'r':
            ref = optarg;
            break;
        case 'N':
            no_norm = 1;
            break;
        case 'w':
            weights = optarg;
            break;
        case 'W':
            wsum = optarg;
            break;
        case 'h':
            rank_usage(stdout);
            return EXIT_OK;
        default:
            rank_usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (optind != argc - 1) {
        rank_usage(stderr);
        return EXIT_USAGE;
    }
    case_t *c = malloc(sizeof *c);
    vibration_t *vib = NULL;
    double *x = NULL, *f = NULL, *g = NULL;
    err_t e = {0};
    if (!c)
        return EXIT_RUN;
    if ((rc = cli_load_case(case_path, c)))
        goto cleanup;
    int m;
    int n = dp_read_pareto(argv[optind], c, &x, &f, &g, &m, &e);
    if (n < 0) {
        fprintf(stderr, "shockopt rank: %s\n", e.msg);
        rc = EXIT_USAGE;
        goto cleanup;
    }
    dp_results_t r;
    /* a named reference with eps_PSD needs the rig */
    int named = ref && case_find_design(c, ref) >= 0;
    if (named)
        snprintf(c->preferences.reference, sizeof c->preferences.reference, "%s", ref);
    if (m == 3 && case_find_design(c, c->preferences.reference) >= 0 &&
        vibration_create(c, true, &vib, &e)) {
        fprintf(stderr, "shockopt rank: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (dp_results_init(&r, c, vib, m, &e)) {
        fprintf(stderr, "shockopt rank: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    if (ref && !named && strcmp(ref, "utopia")) {
        int k = 0;
        for (char *s = (char *)ref, *end; k < m; s = end + 1) {
            r.p0[k++] = strtod(s, &end);
            if (end == s || (*end != ',' && k < m) || (*end && k == m)) {
                fprintf(stderr,
                        "shockopt rank: --ref '%s': utopia, a design name or %d "
                        "comma-separated objective values\n",
                        ref, m);
                rc = EXIT_USAGE;
                goto cleanup;
            }
        }
    } else if (ref && !strcmp(ref, "utopia")) {
        memset(r.p0, 0, sizeof r.p0);
    }
    if (cexp) {
        char *end = (char *)cexp; /* set by strtod unless "inf" */
        r.minkowski_c = !strcmp(cexp, "inf") ? INFINITY : strtod(cexp, &end);
        if (strcmp(cexp, "inf") && (*end || !(r.minkowski_c > 0))) {
            fprintf(stderr, "shockopt rank: --c must be > 0 or inf\n");
            rc = EXIT_USAGE;
            goto cleanup;
        }
    }
    if (no_norm)
        r.normalize = 0;
    if (weights && sscanf(weights, "%lf,%lf,%lf", &r.weight[0], &r.weight[1], &r.weight[2]) != 3) {
        fprintf(stderr, "shockopt rank: --weights needs three numbers, e.g. 1,1,1\n");
        rc = EXIT_USAGE;
        goto cleanup;
    }
    r.n = n;
    r.x = x;
    r.f = f;
    r.g = g;
    if (wsum) {
        /* eq. 2: the weighted sum replaces the distance; no preference terms */
        double w[3] = {0, 0, 0};
        int k = sscanf(wsum, "%lf,%lf,%lf", &w[0], &w[1], &w[2]);
        if (k != m || w[0] < 0 || w[1] < 0 || w[2] < 0) {
            fprintf(stderr, "shockopt rank: --weighted-sum needs %d weights >= 0\n", m);
            rc = EXIT_USAGE;
            goto cleanup;
        }
        double *s = malloc(sizeof(double) * (size_t)(n ? n : 1));
        rank_weighted_sum(f, n, m, w, r.normalize, s);
        /* reuse the writer: the score is the weighted sum, P0 at the origin, c = 1 on
         * weight-scaled objectives gives the same order, so write it directly */
        int *order = malloc(sizeof(int) * (size_t)(n ? n : 1));
        rank_order(s, n, order);
        printf("rank,weighted_sum,x1,x2,x3,x4,x5,x6,%s\n",
               m == 3 ? "eps_df,eps_psd,eps_s" : "eps_df,eps_s");
        for (int a = 0; a < n; a++) {
            int i = order[a];
            printf("%d,%.10g", a + 1, s[i]);
            for (int j = 0; j < CASE_NVARS; j++)
                printf(",%d", (int)x[(size_t)i * CASE_NVARS + j] + 1);
            for (int j = 0; j < m; j++)
                printf(",%.17g", f[(size_t)i * m + j]);
            putchar('\n');
        }
        free(s);
        free(order);
    } else {
        dp_write_pareto(stdout, &r);
    }
cleanup:
    free(x);
    free(f);
    free(g);
    vibration_free(vib);
    free(c);
    return rc;
}
