/* shockopt enumerate: every design of the space, the exact front. */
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
#include "cli_run.h"
#include "refine.h"
#include "damper_problem.h"
#include "enumerate.h"
#include "nsga2.h"
#include "pareto.h"
#include "rank.h"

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
    cli_run_say(arg, line);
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
            if ((rc = cli_parse_count("threads", optarg, &threads)))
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
    dp_refined_t *refined = NULL;
    atomic_int cancel = 0;
    if ((rc = cli_run_setup(case_path, out, no_psd, 0, &rs)))
        goto cleanup;
    int m = rs.prob.nobj;
    err_t e = {0};
    if (opt_memo_create(CASE_NVARS, m, DP_NCON, &memo, &e) ||
        opt_pool_create(threads >= 0 ? (int)threads : rs.c->optimizer.threads, &pool, &e)) {
        fprintf(stderr, "shockopt enumerate: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    progress_ctx_t pc = {rs.log, isatty(STDERR_FILENO)};
    if (rs.log)
        fprintf(rs.log, "shockopt %s enumerate: case %s, %.0f designs, %d threads, objectives %d\n",
                SHOCKOPT_VERSION, case_path ? case_path : "built-in",
                opt_problem_space_size(&rs.prob), opt_pool_threads(pool), m);
    cli_run_catch_signals(&cancel);
    long done = 0;
    if (opt_enumerate(&rs.prob, pool, 512, memo, &cancel, enum_progress, &pc, &done, &e)) {
        cli_run_catch_signals(NULL);
        fprintf(stderr, "shockopt enumerate: %s\n", e.msg);
        rc = e.code;
        goto cleanup;
    }
    cli_run_catch_signals(NULL);
    if (pc.tty)
        fputc('\n', stderr);
    /* the exact front: feasible, non-dominated */
    int n = opt_memo_count(memo);
    double *f = malloc(sizeof(double) * (size_t)(n ? n : 1) * m);
    double *cv = malloc(sizeof(double) * (size_t)(n ? n : 1));
    idx = malloc(sizeof(int) * (size_t)(n ? n : 1));
    for (int i = 0; f && cv && idx && i < n; i++) {
        memcpy(f + (size_t)i * m, opt_memo_f(memo, i), sizeof(double) * m);
        double v = opt_memo_status(memo, i) ? INFINITY : 0;
        for (int j = 0; j < DP_NCON; j++)
            v += fmax(0.0, opt_memo_g(memo, i)[j]);
        cv[i] = v;
    }
    int nf = f && cv && idx ? pareto_filter(f, cv, n, m, idx) : -1;
    if (nf < 0) {
        free(f);
        free(cv);
        fprintf(stderr, "shockopt enumerate: out of memory for %d designs\n", n);
        rc = EXIT_RUN;
        goto cleanup;
    }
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
    if (!atomic_load(&cancel))
        rc = cli_run_refine(&rs, memo, threads >= 0 ? (int)threads : rs.c->optimizer.threads,
                            &cancel, &pc, &res, &refined);
    nf = res.n;
    int wrc = cli_run_write_results(out, &res, "top-ranked design of the exact front (enumerate)");
    rc = rc ? rc : wrc;
    fprintf(stderr,
            "shockopt enumerate: %ld designs evaluated%s, %d on the exact front, results "
            "in %s/\n",
            done, atomic_load(&cancel) ? " (cancelled)" : "", nf, out);
    if (rs.log)
        fprintf(rs.log, "done: %ld designs, %d on the front%s\n", done, nf,
                atomic_load(&cancel) ? ", cancelled" : "");
cleanup:
    dp_refined_free(refined);
    free(fx);
    free(ff);
    free(fg);
    free(idx);
    opt_memo_free(memo);
    opt_pool_free(pool);
    cli_run_free(&rs);
    return rc;
}
