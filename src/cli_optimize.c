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
               "                         [--no-psd] [--out DIR] [--resume DIR] [--set K=V ...]\n\n"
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
               "  --no-psd         eps_DF and eps_S only (quasi-static: fast)\n"
               "  --set KEY=VALUE  override a case value (repeatable), checked as in a file\n"
               "With excitation.long_record_s the front's contenders are re-run at the long\n"
               "record when the run ends (multi-fidelity front).\n"
               "Under mpirun / srun the ranks share the evaluations (the same files; README\n"
               "\"Running on several machines\"): mpirun -n 4 shockopt optimize --threads 1\n");
}

/* The command line of optimize; -1 means "the case's value". */
typedef struct {
    const char *case_path, *out, *resume;
    long pop, gens, seed, threads;
    int no_psd;
    cli_sets_t sets;
} optimize_args_t;

static int parse_args(int argc, char **argv, optimize_args_t *a)
{
    static const struct option opts[] = {{"case", required_argument, NULL, 'c'},
                                         {"pop", required_argument, NULL, 'p'},
                                         {"gens", required_argument, NULL, 'g'},
                                         {"seed", required_argument, NULL, 's'},
                                         {"threads", required_argument, NULL, 't'},
                                         {"out", required_argument, NULL, 'o'},
                                         {"resume", required_argument, NULL, 'r'},
                                         {"no-psd", no_argument, NULL, 'P'},
                                         {"set", required_argument, NULL, 'S'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    *a = (optimize_args_t){.out = "shockopt-run", .pop = -1, .gens = -1, .seed = -1, .threads = -1};
    int ch, rc;
    optind = 1;
    while ((ch = getopt_long(argc, argv, "c:o:h", opts, NULL)) != -1) {
        switch (ch) {
        case 'c':
            a->case_path = optarg;
            break;
        case 'o':
            a->out = optarg;
            break;
        case 'r':
            a->resume = optarg;
            break;
        case 'P':
            a->no_psd = 1;
            break;
        case 'S':
            if ((rc = cli_sets_add(&a->sets, optarg, "optimize")))
                return rc;
            break;
        case 'p':
        case 'g':
        case 's':
        case 't': {
            static const char *const names[] = {"pop", "gens", "seed", "threads"};
            int k = ch == 'p' ? 0 : ch == 'g' ? 1 : ch == 's' ? 2 : 3;
            long *dst[] = {&a->pop, &a->gens, &a->seed, &a->threads};
            if ((rc = cli_parse_count(names[k], optarg, dst[k])))
                return rc;
            break;
        }
        case 'h':
            optimize_usage(stdout);
            return -1;
        default:
            return cli_usage_error("optimize", NULL);
        }
    }
    if (optind < argc)
        return cli_usage_error("optimize", "unexpected argument '%s'", argv[optind]);
    if (a->pop >= 0 && (a->pop < OPT_MIN_POPULATION || a->pop > OPT_MAX_POPULATION))
        return cli_usage_error("optimize", "--pop must be in %d..%d", OPT_MIN_POPULATION,
                               OPT_MAX_POPULATION);
    if (a->resume)
        a->out = a->resume;
    return EXIT_OK;
}

/* NSGA-II options: the case's optimizer group, then the command line. */
static void solver_options(const case_t *c, const optimize_args_t *a, atomic_int *cancel,
                           nsga2_options_t *o)
{
    dp_nsga2_options(c, o);
    if (a->pop >= 0)
        o->population = (int)a->pop;
    if (a->gens >= 0)
        o->generations = (int)a->gens;
    if (a->seed >= 0)
        o->seed = (uint64_t)a->seed;
    if (a->threads >= 0)
        o->threads = (int)a->threads;
    o->cancel = cancel;
}

/* The first population (a resumed run has its population in the checkpoint). */
static void first_population(run_setup_t *rs, nsga2_options_t *o, atomic_int *cancel,
                             progress_ctx_t *pc, double *initial, opt_memo_t **warm)
{
    int seeded;
    cli_run_catch_signals(cancel);
    dp_initial_population(rs->c, &rs->prob, o, initial, warm, &seeded);
    cli_run_catch_signals(NULL);
    if (*warm) {
        char line[160];
        snprintf(line, sizeof line, "weighted-sum seeding: %d designs from %d evaluations", seeded,
                 opt_memo_count(*warm));
        cli_run_say(pc, line);
        if (pc->tty)
            fputc('\n', stderr);
    }
}

/* Create the solver, log the settings, load the checkpoint when resuming. */
static int make_solver(run_setup_t *rs, const optimize_args_t *a, const nsga2_options_t *o,
                       nsga2_t **s)
{
    err_t e = {0};
    if (nsga2_create(&rs->prob, o, s, &e)) {
        cli_error("optimize", "%s", e.msg);
        return e.code;
    }
    if (rs->log)
        fprintf(rs->log,
                "shockopt %s optimize: case %s, population %d, generations %d, seed %llu, "
                "threads %d, objectives %d, design space %.0f designs%s\n",
                SHOCKOPT_VERSION, a->case_path ? a->case_path : "built-in", o->population,
                o->generations, (unsigned long long)o->seed, o->threads, rs->prob.nobj,
                opt_problem_space_size(&rs->prob), a->resume ? " (resumed)" : "");
    if (a->resume) {
        char path[1024];
        snprintf(path, sizeof path, "%s/checkpoint.cfg", a->resume);
        if (nsga2_load(*s, path, &e)) {
            cli_error("optimize", "%s", e.msg);
            return EXIT_USAGE;
        }
    }
    return EXIT_OK;
}

/* Generations until a stop rule; everything is written after each one (a
 * kill loses at most one), and also when a cancel came before the first
 * population was complete: what seeding evaluated is kept. */
static int run_generations(nsga2_t *s, const char *out, dp_results_t *res, const char *note,
                           nsga2_stop_t *stop)
{
    do {
        *stop = nsga2_step(s);
        res->n = nsga2_front(s, &res->x, &res->f, &res->g);
        err_t we = {0};
        if (nsga2_generation(s) >= 0 &&
            dp_write_atomic(out, "checkpoint.cfg", cli_run_write_checkpoint, s, &we)) {
            cli_error("optimize", "%s", we.msg);
            return EXIT_RUN;
        }
        if (cli_run_write_results(out, res, note))
            return EXIT_RUN;
    } while (*stop == NSGA2_RUNNING);
    return EXIT_OK;
}

static void log_end(FILE *log, nsga2_t *s, int m, nsga2_stop_t stop)
{
    const opt_progress_t *p = nsga2_progress(s);
    double ref[OPT_MAX_OBJ], ideal[OPT_MAX_OBJ];
    if (!log)
        return;
    if (nsga2_hv_box(s, ref, ideal)) {
        fprintf(log, "progress hypervolume box (normalized to [0, 1]): ideal");
        for (int j = 0; j < m; j++)
            fprintf(log, " %.6g", ideal[j]);
        fprintf(log, ", reference");
        for (int j = 0; j < m; j++)
            fprintf(log, " %.6g", ref[j]);
        fputc('\n', log);
    }
    fprintf(log, "stopped: %s at generation %d, %ld unique evaluations, %.2f s\n",
            nsga2_stop_name(stop), nsga2_generation(s), p->unique, p->elapsed);
}

int cli_optimize(int argc, char **argv)
{
    optimize_args_t a;
    int rc = parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    opt_mpi_t *mpi = NULL; /* under mpirun: rank 0 optimizes, the others evaluate */
    if ((rc = cli_run_mpi_start("optimize", &mpi)))
        return rc;
    if (opt_mpi_rank(mpi) > 0) {
        rc = cli_run_serve("optimize", a.case_path, &a.sets, a.no_psd, a.threads, mpi);
        opt_mpi_free(mpi);
        return rc;
    }
    run_setup_t rs;
    opt_pool_t *pool = NULL;
    nsga2_t *s = NULL;
    opt_memo_t *warm = NULL;
    dp_refined_t *refined = NULL;
    atomic_int cancel = 0;
    if ((rc = cli_run_setup("optimize", a.case_path, &a.sets, a.out, a.no_psd, a.resume != NULL,
                            &rs)))
        goto cleanup;
    nsga2_options_t o;
    solver_options(rs.c, &a, &cancel, &o);
    if ((rc = cli_run_mpi_pool("optimize", &rs, o.threads, mpi, &pool)))
        goto cleanup;
    o.pool = pool;
    double initial[DP_MAX_INITIAL * CASE_NVARS];
    progress_ctx_t pc;
    cli_run_progress_init(&pc, rs.log, rs.prob.nobj, mpi);
    if (!a.resume)
        first_population(&rs, &o, &cancel, &pc, initial, &warm);
    o.progress = cli_run_progress;
    o.progress_arg = &pc;
    if ((rc = make_solver(&rs, &a, &o, &s)))
        goto cleanup;
    dp_results_t res;
    err_t e = {0};
    if (dp_results_init(&res, rs.c, rs.vib, rs.prob.nobj, &e)) {
        cli_error("optimize", "%s", e.msg);
        rc = EXIT_RUN;
        goto cleanup;
    }
    res.memo = nsga2_memo(s);
    char note[128];
    snprintf(note, sizeof note, "top-ranked design of optimize, seed %llu",
             (unsigned long long)o.seed);
    cli_run_catch_signals(&cancel);
    nsga2_stop_t stop;
    rc = run_generations(s, a.out, &res, note, &stop);
    if (pc.tty)
        fputc('\n', stderr);
    /* the multi-fidelity front: only after a run that ended by its own rules
     * (a cancelled run keeps its short-record files for --resume) */
    if (!rc && stop != NSGA2_CANCELLED && stop != NSGA2_FAILED) {
        rc = cli_run_refine(&rs, res.memo, o.threads, &cancel, &pc, &res, &refined);
        if (res.refined && cli_run_write_results(a.out, &res, note))
            rc = EXIT_RUN;
    }
    cli_run_catch_signals(NULL);
    fprintf(stderr,
            "shockopt optimize: %s after generation %d: %ld unique evaluations, %d on the "
            "front, results in %s/\n",
            nsga2_stop_name(stop), nsga2_generation(s), nsga2_progress(s)->unique, res.n, a.out);
    log_end(rs.log, s, rs.prob.nobj, stop);
    cli_run_log_ranks(&pc);
cleanup:
    dp_refined_free(refined);
    nsga2_free(s);
    opt_pool_free(pool);
    opt_memo_free(warm);
    cli_run_free(&rs);
    opt_mpi_free(mpi);
    return rc;
}
