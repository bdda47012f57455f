/* shockopt optimize: the case as an NSGA-II problem. */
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
#include "checkpoint.h"
#include "nsga2.h"
#include "opt_limits.h"
#include "pareto.h"
#include "rank.h"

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
               "  run.log          settings, seed, version, cli_run_progress, timings\n"
               "  --no-psd         eps_DF and eps_S only (quasi-static: fast)\n");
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
            if ((rc = cli_parse_count("pop", optarg, &pop)))
                return rc;
            break;
        case 'g':
            if ((rc = cli_parse_count("gens", optarg, &gens)))
                return rc;
            break;
        case 's':
            if ((rc = cli_parse_count("seed", optarg, &seed)))
                return rc;
            break;
        case 't':
            if ((rc = cli_parse_count("threads", optarg, &threads)))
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
    if (pop >= 0 && (pop < OPT_MIN_POPULATION || pop > OPT_MAX_POPULATION)) {
        fprintf(stderr, "shockopt optimize: --pop must be in %d..%d\n", OPT_MIN_POPULATION,
                OPT_MAX_POPULATION);
        return EXIT_USAGE;
    }
    if (resume)
        out = resume;
    run_setup_t rs;
    nsga2_t *s = NULL;
    opt_memo_t *warm = NULL;
    dp_refined_t *refined = NULL;
    atomic_int cancel = 0;
    if ((rc = cli_run_setup(case_path, out, no_psd, resume != NULL, &rs)))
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
        cli_run_catch_signals(&cancel);
        dp_initial_population(c, &rs.prob, &o, initial, &warm, &seeded);
        cli_run_catch_signals(NULL);
        if (warm) {
            char line[160];
            snprintf(line, sizeof line, "weighted-sum seeding: %d designs from %d evaluations",
                     seeded, opt_memo_count(warm));
            cli_run_say(&pc, line);
            if (pc.tty)
                fputc('\n', stderr);
        }
    }
    o.progress = cli_run_progress;
    o.progress_arg = &pc;
    err_t e = {0};
    if (nsga2_create(&rs.prob, &o, &s, &e)) {
        fprintf(stderr, "shockopt optimize: %s\n", e.msg);
        rc = e.code;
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
        char path[1024];
        snprintf(path, sizeof path, "%s/checkpoint.cfg", resume);
        if (nsga2_load(s, path, &e)) {
            fprintf(stderr, "shockopt optimize: %s\n", e.msg);
            rc = EXIT_USAGE;
            goto cleanup;
        }
    }
    dp_results_t res;
    if (dp_results_init(&res, c, rs.vib, rs.prob.nobj, &e)) {
        fprintf(stderr, "shockopt optimize: %s\n", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    res.memo = nsga2_memo(s);
    char note[128];
    snprintf(note, sizeof note, "top-ranked design of optimize, seed %llu",
             (unsigned long long)o.seed);
    cli_run_catch_signals(&cancel);
    nsga2_stop_t stop;
    do {
        stop = nsga2_step(s);
        /* everything is written after each generation (a kill loses at most one),
         * and also when a cancel came before the first population was complete:
         * what seeding evaluated is kept */
        res.n = nsga2_front(s, &res.x, &res.f, &res.g);
        err_t we = {0};
        if (nsga2_generation(s) >= 0 &&
            dp_write_atomic(out, "checkpoint.cfg", cli_run_write_checkpoint, s, &we)) {
            fprintf(stderr, "shockopt optimize: %s\n", we.msg);
            rc = EXIT_RUN;
            break;
        }
        if (cli_run_write_results(out, &res, note)) {
            rc = EXIT_RUN;
            break;
        }
    } while (stop == NSGA2_RUNNING);
    if (pc.tty)
        fputc('\n', stderr);
    /* the multi-fidelity front: only after a run that ended by its own rules
     * (a cancelled run keeps its short-record files for --resume) */
    if (!rc && stop != NSGA2_CANCELLED && stop != NSGA2_FAILED) {
        rc = cli_run_refine(&rs, res.memo, o.threads, &cancel, &pc, &res, &refined);
        if (res.refined && cli_run_write_results(out, &res, note))
            rc = EXIT_RUN;
    }
    cli_run_catch_signals(NULL);
    const opt_progress_t *p = nsga2_progress(s);
    fprintf(stderr,
            "shockopt optimize: %s after generation %d: %ld unique evaluations, %d on the "
            "front, results in %s/\n",
            nsga2_stop_name(stop), nsga2_generation(s), p->unique, res.n, out);
    double box_ref[OPT_MAX_OBJ], box_ideal[OPT_MAX_OBJ];
    if (rs.log && nsga2_hv_box(s, box_ref, box_ideal)) {
        fprintf(rs.log, "progress hypervolume box (normalized to [0, 1]): ideal");
        for (int j = 0; j < rs.prob.nobj; j++)
            fprintf(rs.log, " %.6g", box_ideal[j]);
        fprintf(rs.log, ", reference");
        for (int j = 0; j < rs.prob.nobj; j++)
            fprintf(rs.log, " %.6g", box_ref[j]);
        fputc('\n', rs.log);
    }
    if (rs.log)
        fprintf(rs.log, "stopped: %s at generation %d, %ld unique evaluations, %.2f s\n",
                nsga2_stop_name(stop), nsga2_generation(s), p->unique, p->elapsed);
cleanup:
    dp_refined_free(refined);
    nsga2_free(s);
    opt_memo_free(warm);
    cli_run_free(&rs);
    return rc;
}
