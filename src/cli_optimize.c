/* shockopt optimize: the case as an NSGA-II problem. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_run.h"
#include "opt_limits.h"
#include "run.h"
#include "runs.h"

/* ---------------------------------------------------------------- optimize */

/* The command line of optimize; -1 means "the case's value". */
typedef struct {
    const char *case_path, *out, *resume, *out_opt, *runs_dir;
    long pop, gens, seed, threads;
    int no_psd, force, detach, race;
    cli_sets_t sets;
    cli_detach_t det;
} optimize_args_t;

/* The optimizer's limits (opt_limits.h), as the case's optimizer group has them. */
static const cli_option_t opt_pop = {.type = CLI_INT,
                                     .name = "pop",
                                     .argh = "N",
                                     .help =
                                         "population (default: the case's optimizer.population)",
                                     .flags = CLI_F_TWO_STEP,
                                     .i = {OPT_MIN_POPULATION, OPT_MAX_POPULATION}};
static const cli_option_t opt_gens = {.type = CLI_INT,
                                      .name = "gens",
                                      .argh = "N",
                                      .help = "generation limit (default: the case's "
                                              "optimizer.generations)",
                                      .flags = CLI_F_TWO_STEP,
                                      .i = {0, OPT_MAX_GENERATIONS}};
static const cli_option_t opt_resume = {
    .type = CLI_STRING,
    .name = "resume",
    .argh = "DIR",
    .help =
        "continue the run in DIR with its options (case file, --set, --pop, --gens, --seed, "
        "--no-psd) from the checkpoint: the files come out as without the stop; an option given "
        "again must agree (a case that changed is refused, exit 2)",
    .flags = CLI_F_NO_SETTING};

/* --race is a setting of the case, so the checkpoint's --set list records it
 * and a resumed run refines as it would have. */
#define OPTIMIZE_RACE_SET "optimizer.refine_race=true"

static const cli_use_t optimize_options[] = {
    {&cli_opt_case, CLI_AT(optimize_args_t, case_path)},
    {&opt_pop, CLI_AT(optimize_args_t, pop)},
    {&opt_gens, CLI_AT(optimize_args_t, gens)},
    {&cli_opt_seed, CLI_AT(optimize_args_t, seed),
     .help = "random seed (default: the case's optimizer.seed)"},
    {&cli_opt_threads, CLI_AT(optimize_args_t, threads),
     .help = "worker threads (0: all cores; default: the case's optimizer.threads); the same "
             "seed gives the same files for any N"},
    {&cli_opt_no_psd, CLI_AT(optimize_args_t, no_psd),
     .help = "eps_DF and eps_S only (quasi-static: fast); the default is the case's "
             "optimizer.no_psd"},
    {&cli_opt_out, CLI_AT(optimize_args_t, out_opt), .argh = "DIR",
     .help = "the results directory (default shockopt-run; an existing one must be empty)"},
    {&cli_opt_force, CLI_AT(optimize_args_t, force)},
    {&cli_opt_race, CLI_AT(optimize_args_t, race),
     .help =
         "refine by racing: the screened feasible designs, grouped by valve stacks, raced "
         "on the rig from record_s over records 4 times longer to long_record_s (paired "
         "SEs, family-wise chance 0.05 of dropping a front design), as --set " OPTIMIZE_RACE_SET},
    {&cli_opt_set, CLI_AT(optimize_args_t, sets)},
    {&opt_resume, CLI_AT(optimize_args_t, resume)},
    {&cli_opt_detach, CLI_AT(optimize_args_t, detach)},
    {&cli_opt_runs_dir, CLI_AT(optimize_args_t, runs_dir)},
    {.opt = NULL}};

static int parse_args(int argc, char **argv, optimize_args_t *a)
{
    *a = (optimize_args_t){.out = "shockopt-run", .pop = -1, .gens = -1, .seed = -1, .threads = -1};
    int rc = cli_parse(&cli_cmd_optimize, argc, argv, a, NULL);
    if (rc)
        return rc;
    if (a->out_opt)
        a->out = a->out_opt;
    if (a->resume && a->out_opt && strcmp(a->out_opt, a->resume))
        return cli_usage_error("optimize",
                               "--out %s conflicts with --resume %s (a resumed run "
                               "writes into its own directory)",
                               a->out_opt, a->resume);
    if (a->resume && a->force)
        return cli_usage_error("optimize", "--force conflicts with --resume (which keeps the "
                                           "run's files)");
    if (a->resume && a->race)
        return cli_usage_error("optimize", "--race conflicts with --resume (a resumed run refines "
                                           "as its checkpoint's --set list says)");
    if (a->race && a->sets.n >= RUN_MAX_SETS)
        return cli_usage_error("optimize", "--race and %d --set: at most %d settings", a->sets.n,
                               RUN_MAX_SETS);
    if (a->resume)
        a->out = a->resume;
    return EXIT_OK;
}

/* ------------------------------------------------------------ the run */

/* The run's options from the command line (strings: argv's). */
static void run_options_of(const optimize_args_t *a, atomic_int *cancel, opt_mpi_t *mpi,
                           run_options_t *o)
{
    run_options_init(o, RUN_OPTIMIZE);
    o->case_path = a->case_path;
    for (int i = 0; i < a->sets.n && o->nsets < RUN_MAX_SETS; i++)
        o->sets[o->nsets++] = a->sets.item[i];
    if (a->race) /* room checked by parse_args */
        o->sets[o->nsets++] = OPTIMIZE_RACE_SET;
    o->population = a->pop;
    o->generations = a->gens;
    o->seed = a->seed;
    o->threads = a->threads;
    o->no_psd = a->no_psd;
    o->dir = a->out;
    o->mode = a->force ? RUN_DIR_FORCE : RUN_DIR_NEW;
    o->mpi = mpi;
    o->cancel = cancel;
}

/* How the run ended, on stderr; failed: an error stopped it (said above). */
static void say_end(const run_t *r, const char *out, int failed)
{
    run_progress_t p;
    const double *x, *f, *g;
    int n = run_front(r, &x, &f, &g);
    run_get_progress(r, &p);
    char where[400];
    cli_run_where(out, failed, where, sizeof where);
    const char *why = failed ? "stopped by the error above" : nsga2_stop_name(p.stop);
    if (p.generation < 0) /* stopped in seeding or the first population */
        fprintf(stderr,
                "shockopt optimize: %s before the first generation was complete: %d designs "
                "on the front so far, %s (no checkpoint: to run it, start again "
                "with --force)\n",
                why, n, where);
    else
        fprintf(stderr,
                "shockopt optimize: %s after generation %d: %ld unique evaluations, %d on the "
                "front, %s\n",
                why, p.generation, p.unique, n, where);
}

/* Rank 0: the run, its generations (everything written after each), the
 * multi-fidelity front when it ended by its own rules (a cancelled run keeps
 * its short-record files for --resume), the end; with --detach all that in
 * the run's own process, this one returning once it started. */
static int optimize(run_options_t *o, const char *out, cli_detach_t *d)
{
    cli_front_t f;
    case_t *c = NULL;
    run_t *r = NULL;
    err_t e = {0};
    int rc = d->on ? cli_run_detach("optimize", out, d) : EXIT_OK;
    if (d->on && !d->child)
        return rc;
    cli_run_front("optimize", &f, &o->events);
    f.detached = d->child;
    if (d->child) /* runs stop or the TUI's x during the set-up: stop after it, cleanly */
        cli_run_catch_signals(o->cancel);
    rc = cli_run_detached(d, "optimize", out, cli_run_create("optimize", o, &c, &r));
    if (rc)
        goto cleanup;
    cli_run_catch_signals(o->cancel);
    if (run_start(r, &e)) {
        cli_run_catch_signals(NULL);
        cli_error("optimize", "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
        goto cleanup;
    }
    cli_run_warn_unjudged(o, c, r);
    rc = cli_run_steps(&f, r);
    if (!rc)
        rc = cli_run_refine(&f, r);
    cli_run_catch_signals(NULL);
    int finish = run_finish(r, &e);
    if (finish) {
        cli_error("optimize", "%s", e.msg);
        rc = EXIT_RUN;
    }
    say_end(r, out, finish || (rc && !run_cancelled(r)));
cleanup:
    cli_run_catch_signals(NULL);
    run_free(r);
    free(c);
    return rc;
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
    if (a.detach && (rc = cli_detach_prepare("optimize", a.runs_dir, a.case_path,
                                             !a.out_opt && !a.resume, mpi, &a.det, &a.out))) {
        opt_mpi_free(mpi);
        return rc;
    }
    atomic_int cancel = 0;
    run_options_t o;
    run_options_of(&a, &cancel, mpi, &o);
    /* --resume: the run's options from its checkpoint, on every rank */
    nsga2_run_t *rec = a.resume ? calloc(1, sizeof *rec) : NULL;
    err_t e = {0};
    if (a.resume && !rec) {
        cli_error("optimize", "out of memory");
        rc = EXIT_RUN;
    } else if (a.resume && run_resume_options(a.resume, &o, rec, &e)) {
        cli_error("optimize", "%s", e.msg);
        rc = e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
    } else {
        rc = opt_mpi_rank(mpi) > 0 ? cli_run_serve("optimize", &o, mpi)
                                   : optimize(&o, a.out, &a.det);
    }
    free(rec);
    return cli_run_mpi_end("optimize", mpi, cli_run_exit_status(rc));
}

static const char *const optimize_forms[] = {"--resume DIR [-j N]", NULL};

const cli_command_t cli_cmd_optimize = {
    .name = "optimize",
    .summary = "NSGA-II over the design space: Pareto front, ranked, to a directory",
    .run = cli_optimize,
    .forms = optimize_forms,
    .about = "Find the Pareto front of eps_DF, eps_PSD and eps_S (eq. 11-14) over the case's\n"
             "design space with NSGA-II (constraints: forces in band, critical stress, optional\n"
             "PSD limit).  Settings default to the case's optimizer group; the first\n"
             "population holds the case's named designs when seed_weighted_sum is on.\n"
             "Progress goes to stderr; Ctrl-C or SIGTERM stops after writing everything\n"
             "found (exit 130 or 143).  DIR gets, after every generation (in a long run, as\n"
             "often as a tenth of its time allows):\n"
             "  pareto.csv       the feasible front, ranked (eq. 10 + preferences)\n"
             "  evaluations.csv  every unique design evaluated\n"
             "  result.cfg       the case with the top-ranked design as reference_design\n"
             "  checkpoint.cfg   the last generation written, the case's digest, the options\n"
             "  run.log          settings, seed, version, progress, timings\n"
             "  run.lock         while it runs: its process; a second writer is refused\n",
    .options = optimize_options,
    .notes = "With excitation.long_record_s the front's contenders are re-run at the long\n"
             "record when the run ends (multi-fidelity front).\n"
             "Under mpirun / srun the ranks share the evaluations (the same files; README\n"
             "\"Running on several machines\"): mpirun -n 4 shockopt optimize --threads 1\n"};
