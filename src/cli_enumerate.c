/* shockopt enumerate: every design of the space, the exact front. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "cli_run.h"
#include "run.h"

/* --------------------------------------------------------------- enumerate */

typedef struct {
    const char *case_path, *out, *out_opt, *runs_dir;
    long threads;
    int no_psd, force, detach, race;
    cli_sets_t sets;
    cli_detach_t det;
} enumerate_args_t;

static const cli_use_t enumerate_options[] = {
    {&cli_opt_case, CLI_AT(enumerate_args_t, case_path)},
    {&cli_opt_threads, CLI_AT(enumerate_args_t, threads),
     .help = "worker threads (0: all cores; default: the case's optimizer.threads)"},
    {&cli_opt_no_psd, CLI_AT(enumerate_args_t, no_psd),
     .help = "eps_DF and eps_S only (quasi-static: fast); the default is the case's "
             "optimizer.no_psd"},
    {&cli_opt_out, CLI_AT(enumerate_args_t, out_opt), .argh = "DIR",
     .help = "the results directory (default shockopt-enumerate; an existing one must be "
             "empty)"},
    {&cli_opt_force, CLI_AT(enumerate_args_t, force)},
    {&cli_opt_race, CLI_AT(enumerate_args_t, race),
     .help = "the separable enumeration: the valve stacks quasi-static, each feasible pair's top "
             "mounts raced on the rig from record_s to long_record_s (paired SEs, family-wise "
             "chance 0.05 of dropping a front design); without it every feasible design runs at "
             "record_s, then the refine"},
    {&cli_opt_set, CLI_AT(enumerate_args_t, sets)},
    {&cli_opt_detach, CLI_AT(enumerate_args_t, detach)},
    {&cli_opt_runs_dir, CLI_AT(enumerate_args_t, runs_dir)},
    {.opt = NULL}};

static int parse_args(int argc, char **argv, enumerate_args_t *a)
{
    *a = (enumerate_args_t){.out = "shockopt-enumerate", .threads = -1};
    int rc = cli_parse(&cli_cmd_enumerate, argc, argv, a, NULL);
    if (!rc && a->out_opt)
        a->out = a->out_opt;
    return rc;
}

/* How the enumeration ended, on stderr; failed: a write failed (said above). */
static void say_end(const run_t *r, const char *out, int failed)
{
    run_progress_t p;
    const double *x, *f, *g;
    int n = run_front(r, &x, &f, &g);
    run_get_progress(r, &p);
    int cancelled = p.stop == NSGA2_CANCELLED;
    char where[400];
    cli_run_where(out, failed, where, sizeof where);
    fprintf(stderr, "shockopt enumerate: %ld designs evaluated%s, %d on the %s, %s\n",
            p.evaluations, cancelled ? " (cancelled)" : "", n,
            cancelled ? "partial front" : "exact front", where);
}

/* Rank 0: every design, the multi-fidelity front unless cancelled (then a
 * partial front), the files. */
static int enumerate(run_options_t *o, const char *out, cli_detach_t *d)
{
    cli_front_t f;
    case_t *c = NULL;
    run_t *r = NULL;
    err_t e = {0};
    int rc = d->on ? cli_run_detach("enumerate", out, d) : EXIT_OK;
    if (d->on && !d->child)
        return rc;
    cli_run_front("enumerate", &f, &o->events);
    f.detached = d->child;
    if (d->child) /* runs stop or the TUI's x during the set-up: stop after it, cleanly */
        cli_run_catch_signals(o->cancel);
    rc = cli_run_detached(d, "enumerate", out, cli_run_create("enumerate", o, &c, &r));
    if (!rc && run_start(r, &e)) {
        cli_error("enumerate", "%s", e.msg);
        rc = e.code == SO_ERR_INPUT ? EXIT_USAGE : EXIT_RUN;
    }
    if (rc)
        goto cleanup;
    cli_run_warn_unjudged(o, c, r);
    cli_run_catch_signals(o->cancel);
    if ((rc = cli_run_steps(&f, r))) {
        cli_run_catch_signals(NULL);
        goto cleanup;
    }
    rc = cli_run_refine(&f, r);
    cli_run_catch_signals(NULL);
    int finish = run_finish(r, &e);
    if (finish) {
        cli_error("enumerate", "%s", e.msg);
        rc = rc ? rc : EXIT_RUN;
    }
    say_end(r, out, finish);
cleanup:
    cli_run_catch_signals(NULL);
    run_free(r);
    free(c);
    return rc;
}

int cli_enumerate(int argc, char **argv)
{
    enumerate_args_t a;
    int rc = parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    opt_mpi_t *mpi = NULL; /* under mpirun: rank 0 enumerates, the others evaluate */
    if ((rc = cli_run_mpi_start("enumerate", &mpi)))
        return rc;
    if (a.detach && (rc = cli_detach_prepare("enumerate", a.runs_dir, a.case_path, !a.out_opt, mpi,
                                             &a.det, &a.out))) {
        opt_mpi_free(mpi);
        return rc;
    }
    atomic_int cancel = 0;
    run_options_t o;
    run_options_init(&o, RUN_ENUMERATE);
    o.case_path = a.case_path;
    for (int i = 0; i < a.sets.n && o.nsets < RUN_MAX_SETS; i++)
        o.sets[o.nsets++] = a.sets.item[i];
    o.threads = a.threads;
    o.no_psd = a.no_psd;
    o.race = a.race;
    o.dir = a.out;
    o.mode = a.force ? RUN_DIR_FORCE : RUN_DIR_NEW;
    o.mpi = mpi;
    o.cancel = &cancel;
    if (opt_mpi_rank(mpi) > 0) {
        rc = cli_run_serve("enumerate", &o, mpi);
        opt_mpi_free(mpi);
        return rc;
    }
    rc = enumerate(&o, a.out, &a.det);
    return cli_run_mpi_end("enumerate", mpi, cli_run_exit_status(rc));
}

const cli_command_t cli_cmd_enumerate = {
    .name = "enumerate",
    .summary = "every design of the space: the exact Pareto front",
    .run = cli_enumerate,
    .about = "Evaluate every design of the case's design space (in batches, on all\n"
             "threads) and write the exact Pareto front as optimize does: DIR/pareto.csv,\n"
             "evaluations.csv, result.cfg, run.log.  The rig simulation is skipped for\n"
             "designs outside the force band or over the stress limit (no spectrum can\n"
             "make them feasible).  Ctrl-C or SIGTERM stops and writes what was evaluated\n"
             "(a partial front; exit 130 or 143).  An existing DIR must be empty, or\n"
             "--force replaces an earlier run's results.  With excitation.long_record_s\n"
             "the front's contenders are re-run at the long record (multi-fidelity front).\n"
             "Under mpirun / srun the ranks share the evaluations (the same files; README\n"
             "\"Running on several machines\").\n",
    .options = enumerate_options};
