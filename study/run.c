/* run — one optimization or enumeration of a case (run.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "build_id.h"
#include "case_io.h"
#include "dp_race.h"
#include "enumerate.h"
#include "hash.h"
#include "pool.h"
#include "records.h"
#include "refine_long.h"
#include "run_impl.h"
#include "runs.h"

/* e->code set to code (the step's meaning, whatever the callee said). */
static int fail_as(err_t *e, int code)
{
    if (e)
        e->code = code;
    return code;
}

void run_options_init(run_options_t *o, run_kind_t kind)
{
    memset(o, 0, sizeof *o);
    o->kind = kind;
    o->population = o->generations = o->seed = o->threads = -1;
}

/* ---------------------------------------------------------------- set-up */

/* The PSD target (unless no_psd or the case's optimizer.no_psd, the TUI's
 * saved choice) and the problem. */
static int make_problem(run_t *r, err_t *e)
{
    if (!r->o.no_psd && !r->c->optimizer.no_psd && vibration_create(r->c, true, &r->vib, e)) {
        err_prefix(e, "PSD target");
        return fail_as(e, SO_ERR_RUN);
    }
    if (damper_problem_setup(&r->dp, r->c, r->vib, &r->prob, e))
        return fail_as(e, SO_ERR_RUN);
    r->p.m = r->prob.nobj;
    return SO_OK;
}

/* NSGA-II options: the case's optimizer group, then the run's options. */
static void solver_options(run_t *r)
{
    nsga2_options_t *o = &r->so;
    dp_nsga2_options(r->c, o);
    if (r->o.population >= 0)
        o->population = (int)r->o.population;
    if (r->o.generations >= 0)
        o->generations = (int)r->o.generations;
    if (r->o.seed >= 0)
        o->seed = (uint64_t)r->o.seed;
    if (r->o.threads >= 0)
        o->threads = (int)r->o.threads;
    o->cancel = r->o.cancel;
    r->p.generations = o->generations;
}

/* What every rank must compute alike to share the evaluations
 * (opt_mpi_set_signature): the case's content as this rank read it (its file
 * and --set list), the build's commit (build_id.h), whether the rig runs and, when it
 * does, the PSD target's levels as this rank has them — a target file is
 * named in the case, not copied into it, and the baseline target is this
 * rank's own simulation, so a build whose numbers differ shows there too.  A
 * rank that read another copy of the case or target file (a node's own, a
 * relative path from another directory) would otherwise mix another
 * problem's results into the front unseen. */
static int mpi_signature(const run_t *r, err_t *e)
{
    char digest[CASE_DIGEST_LEN + 1];
    if (case_io_digest(r->c, digest, e))
        return fail_as(e, SO_ERR_RUN);
    const unsigned char rig = r->vib != NULL;
    uint64_t h = hash_fnv1a(HASH_FNV1A_INIT, digest, strlen(digest));
    h = hash_fnv1a(h, SHOCKOPT_BUILD_ID, strlen(SHOCKOPT_BUILD_ID));
    h = hash_fnv1a(h, &rig, 1);
    const psd_levels_t *t = r->vib ? vibration_target(r->vib) : NULL;
    if (t) {
        h = hash_fnv1a(h, &t->n, sizeof t->n);
        h = hash_fnv1a(h, t->freq, sizeof *t->freq * (size_t)t->n);
        h = hash_fnv1a(h, t->db, sizeof *t->db * (size_t)t->n);
    }
    opt_mpi_set_signature(r->o.mpi, h);
    return SO_OK;
}

/* Rank 0 of several: a pool whose batches of the problem go across the
 * ranks; the ranks that could not set up are left out; a rank that computes
 * another problem stops the run before anything is evaluated. */
static int mpi_pool(run_t *r, err_t *e)
{
    opt_mpi_t *mpi = r->o.mpi;
    if (opt_mpi_size(mpi) < 2)
        return SO_OK;
    if (opt_pool_create(r->so.threads, &r->pool, e) || mpi_signature(r, e))
        return fail_as(e, SO_ERR_RUN);
    if (opt_mpi_attach(mpi, r->pool, &r->prob, e)) {
        int k = 1;
        while (k < opt_mpi_size(mpi) && !opt_mpi_differs(mpi, k))
            k++;
        if (k == opt_mpi_size(mpi))
            return fail_as(e, SO_ERR_RUN);
        err_set(e, SO_ERR_INPUT,
                "MPI rank %d reads another case or runs another shockopt than rank 0 (the "
                "case's content digest, the PSD target's levels, the build (shockopt "
                "--version) or --no-psd differ): every rank must read the same case and "
                "target files, with the same --set list, and run the same build; nothing "
                "was evaluated",
                k);
        return SO_ERR_INPUT; /* run.log says it too (open_log) */
    }
    r->dp.mpi = mpi; /* refine's long-record runs go across the ranks too */
    run_log(r, "MPI: %d ranks, %d serving (rank 0 evaluates too), %d threads on rank 0\n",
            opt_mpi_size(mpi), opt_mpi_alive(mpi) - 1, opt_pool_threads(r->pool));
    const char *fault = opt_mpi_fault_mode(); /* Open MPI 5: ULFM on or off */
    if (fault)
        run_log(r, "MPI: %s\n", fault);
    for (int k = 1; k < opt_mpi_size(mpi); k++)
        if (!opt_mpi_rank_alive(mpi, k)) {
            char msg[160];
            snprintf(msg, sizeof msg,
                     "MPI rank %d could not set up the case or did not answer; it is left out", k);
            run_warn(r, msg);
            run_log(r, "MPI rank %d could not set up the case or did not answer; left out\n", k);
        }
    return SO_OK;
}

/* A resume continues the recorded run: the record of this one, checked
 * against the checkpoint's. */
static int make_record(run_t *r, err_t *e)
{
    nsga2_run_t *read = NULL;
    const nsga2_run_t *rec = r->o.record;
    int rc = (r->record = calloc(1, sizeof *r->record)) ? SO_OK
                                                        : err_set(e, SO_ERR_RUN, "out of memory");
    if (!rc)
        rc = run_record_make(r, e);
    if (!rc && r->o.mode == RUN_DIR_RESUME && !rec) {
        read = calloc(1, sizeof *read);
        rc = read ? run_record_read(r->o.dir, read, e) : err_set(e, SO_ERR_RUN, "out of memory");
        rec = read;
    }
    if (!rc && rec)
        rc = run_record_check(r, rec, e);
    /* a finished run has nothing to resume (`runs show`: resumable no); run
     * again, it re-ran its refine's long records for the same files (found
     * by review).  After the checks above: a resume with another seed or
     * case is told that first. */
    char path[1024];
    if (!rc && r->o.mode == RUN_DIR_RESUME && r->resumes_finished &&
        !(rc = run_dir_path(r->o.dir, RUN_FILE_CHECKPOINT, path, sizeof path, e)) &&
        !(rc = nsga2_verify(path, e))) /* an edited checkpoint is named as a resume names it */
        rc = err_set(e, SO_ERR_INPUT,
                     "--resume %s: the run finished (%s at generation %d): nothing to resume; its "
                     "results are as they were, run.log notes the refusal (a new run: another "
                     "--out, or --force to replace it)",
                     r->o.dir, nsga2_stop_name(r->finished_stop), r->finished_generation);
    free(read);
    return rc;
}

/* The directory and its lock (a stale one replaced is said); run.log's
 * lines are held in memory until the set-up has succeeded (open_log), so
 * that a run which cannot start (a case whose baseline fails, a refused MPI
 * rank) leaves an earlier run's files, run.log included, as they were. */
static int take_dir(run_t *r, err_t *e)
{
    run_lock_info_t stale;
    run_lock_state_t was;
    const char *cmd = r->o.kind == RUN_OPTIMIZE ? "optimize" : "enumerate";
    int rc = run_dir_take(r->o.dir, r->o.mode, r->o.case_path, cmd, &r->dir_lock, &stale, &was,
                          &r->replaces, e);
    if (!rc && !(r->log = open_memstream(&r->held, &r->held_len)))
        rc = err_set(e, SO_ERR_RUN, "out of memory for run.log's first lines");
    runs_progress_t before; /* a resume keeps its run's first start */
    bool read =
        !rc && r->o.mode == RUN_DIR_RESUME && runs_progress_read(r->o.dir, &before, NULL) == SO_OK;
    if (read && before.started > 0)
        r->started = before.started;
    if (read && before.p.state == RUN_FINISHED) { /* make_record refuses it */
        r->resumes_finished = true;
        r->finished_stop = before.p.stop;
        r->finished_generation = before.p.generation;
    }
    if (!rc && was != RUN_LOCK_FREE) {
        char who[512], msg[800];
        run_lock_describe(&stale, was, who, sizeof who);
        snprintf(msg, sizeof msg, "%s/%s was stale (%s): replaced", r->o.dir, RUN_LOCK_FILE, who);
        run_warn(r, msg);
        run_log(r, "%s\n", msg);
    }
    return rc;
}

/* DIR/run.log in place of the held lines, which go into it first; forced,
 * the earlier run's files removed before.  failed: the set-up's error (NULL:
 * none), said in run.log, so that a new or resumed run's directory tells why
 * it stays as it is; a forced run that failed writes nothing: the earlier
 * run's files stay whole.  SO_OK, or the error of run.log's opening. */
static int open_log(run_t *r, const err_t *failed, err_t *e)
{
    FILE *held = r->log, *log = NULL;
    r->log = NULL;
    if (failed)
        fprintf(held, "set-up failed: %s\n", failed->msg);
    int ok = fclose(held) == 0, rc = SO_OK;
    if (!(failed && r->replaces)) {
        if (!failed && r->replaces)
            rc = run_dir_clear(r->o.dir, e);
        if (!rc)
            rc = run_dir_open_log(r->o.dir, r->o.mode, &log, e);
        /* the held lines lost (the memory stream failed) or not written:
         * run_finish says run.log is incomplete */
        if (!rc && (!ok || (r->held_len && fwrite(r->held, 1, r->held_len, log) != r->held_len)))
            r->log_errno = ok && errno ? errno : EIO;
    }
    free(r->held);
    r->held = NULL;
    r->log = log;
    return rc;
}

static int setup_run(run_t *r, err_t *e)
{
    int rc;
    if (r->o.dir && (rc = take_dir(r, e)))
        return rc;
    err_t se = {0}; /* the set-up's error, for run.log before the caller */
    if (!(rc = make_problem(r, &se))) {
        solver_options(r);
        if (r->o.kind == RUN_OPTIMIZE && r->o.dir)
            rc = make_record(r, &se);
    }
    if (!rc)
        rc = mpi_pool(r, &se);
    int lrc = r->o.dir ? open_log(r, rc ? &se : NULL, e) : SO_OK;
    if (rc) {
        size_t n = strlen(se.msg);
        if (r->o.dir && r->replaces && n + 1 < sizeof se.msg)
            snprintf(se.msg + n, sizeof se.msg - n,
                     " (--force: the earlier run's files in %s are as they were)", r->o.dir);
        if (e)
            *e = se;
        return rc;
    }
    if (lrc)
        return lrc;
    char msg[900];
    /* every eps_PSD is against this run: a user should know before a night's run */
    if (r->vib &&
        vibration_target_warning(r->c, vibration_target_tracking(r->vib), msg, sizeof msg)) {
        run_warn(r, msg);
        run_log(r, "warning: %s\n", msg);
    }
    if (r->o.kind == RUN_ENUMERATE &&
        (opt_memo_create(CASE_NVARS, r->prob.nobj, DP_NCON, &r->memo, e) ||
         (!r->pool && opt_pool_create(r->so.threads, &r->pool, e))))
        return fail_as(e, SO_ERR_RUN);
    return SO_OK;
}

/* A serving rank: the problem and a pool of its threads. */
static int setup_server(run_t *r, err_t *e)
{
    int rc = make_problem(r, e);
    if (!rc)
        rc = mpi_signature(r, e);
    if (rc)
        return rc;
    solver_options(r);
    bool refines = r->vib && dp_refine_enabled(r->c);
    rc = opt_pool_create(r->so.threads, &r->pool, e) ||
         (refines && dp_long_serve_create(&r->dp, &r->long_serve, &r->long_prob, e));
    /* a race's rungs between (records made at their first run: most runs
     * never race) */
    double record[OPT_RACE_MAX_RUNGS];
    int rungs = refines ? dp_race_ladder(r->c, record) : 0;
    for (int k = 1; !rc && k < rungs; k++) {
        int id = dp_race_rung_mpi_id(r->c, k);
        if (id > 0)
            rc = dp_long_serve_create_at(&r->dp, record[k], &r->rung_serve[id], &r->rung_prob[id],
                                         e);
    }
    if (rc) {
        err_prefix(e, "MPI rank %d", opt_mpi_rank(r->o.mpi));
        return fail_as(e, SO_ERR_RUN);
    }
    r->serving = true;
    return SO_OK;
}

int run_create(const case_t *c, const run_options_t *o, run_t **out, err_t *e)
{
    *out = NULL;
    if (o->mode == RUN_DIR_RESUME && (!o->dir || o->kind != RUN_OPTIMIZE))
        return err_set(e, SO_ERR_INPUT, "a resume needs an optimization's run directory");
    run_t *r = calloc(1, sizeof *r);
    if (!r || !(r->c = malloc(sizeof *r->c)) || pthread_mutex_init(&r->lock, NULL)) {
        if (r)
            free(r->c);
        free(r);
        return err_set(e, SO_ERR_RUN, "out of memory");
    }
    *r->c = *c;
    r->o = *o;
    run_case_absolute(o->case_path, r->case_abs, sizeof r->case_abs);
    if (!r->o.cancel)
        r->o.cancel = &r->own_cancel;
    r->p = (run_progress_t){.kind = o->kind,
                            .generation = -1,
                            .stop = NSGA2_RUNNING,
                            .ranks = 1,
                            .ranks_up = 1,
                            .eta = NAN};
    r->started = (long long)time(NULL);
    r->progress_at = -1;
    r->files_generation = -1;
    int rc = opt_mpi_rank(o->mpi) > 0 ? setup_server(r, e) : setup_run(r, e);
    if (rc) {
        run_free(r);
        return rc;
    }
    run_write_progress(r, true, NULL); /* a resume refused above leaves its run's as it was */
    *out = r;
    return SO_OK;
}

void run_free(run_t *r)
{
    if (!r)
        return;
    if (r->log)
        fclose(r->log);
    free(r->held);
    run_lock_release(r->dir_lock); /* the last: the files are complete */
    dp_refined_free(r->refined);
    nsga2_free(r->s);
    opt_pool_free(r->pool);
    dp_long_serve_free(r->long_serve);
    for (int k = 0; k < OPT_MPI_MAX_PROBLEMS; k++)
        dp_long_serve_free(r->rung_serve[k]);
    opt_memo_free(r->warm);
    opt_memo_free(r->memo);
    damper_problem_free(&r->dp);
    vibration_free(r->vib);
    free(r->fx);
    free(r->ff);
    free(r->fg);
    free(r->record);
    pthread_mutex_destroy(&r->lock);
    free(r->c);
    free(r);
}

/* ------------------------------------------------------------ the files */

/* The ranking and the files' '#' lines: the effective settings, never the
 * threads (two runs of the same study give the same bytes). */
int run_results_init(run_t *r, err_t *e)
{
    bool opt = r->o.kind == RUN_OPTIMIZE;
    if (dp_results_init(&r->res, r->c, r->vib, r->prob.nobj, e))
        return fail_as(e, SO_ERR_RUN);
    r->res.memo = opt ? nsga2_memo(r->s) : r->memo;
    r->res.pair_records = r->dp.records; /* pareto.csv's paired columns */
    char settings[160];
    if (opt)
        snprintf(settings, sizeof settings, "population %d, generations %d, objectives %d",
                 r->so.population, r->so.generations, r->prob.nobj);
    else
        snprintf(settings, sizeof settings, "objectives %d", r->prob.nobj);
    dp_records_about_t ab = {.sub = opt ? "optimize" : "enumerate",
                             .case_path = r->o.case_path,
                             .c = r->c,
                             .seed = opt ? (long long)r->so.seed : -1,
                             .settings = settings,
                             /* the digest is of the case with them: without
                              * them no file said how (found by review) */
                             .sets = r->o.sets,
                             .nsets = r->o.nsets};
    if (dp_records_about_text(&ab, r->comment, sizeof r->comment, e))
        return fail_as(e, SO_ERR_RUN);
    r->res.comment = r->comment;
    if (opt)
        snprintf(r->note, sizeof r->note, "top-ranked design of optimize, seed %llu",
                 (unsigned long long)r->so.seed);
    return SO_OK;
}

/* dp_write_atomic writer of the solver's checkpoint and the run record. */
static int write_checkpoint(FILE *fp, const void *arg)
{
    const run_t *r = arg;
    return nsga2_save_run(r->s, r->record, fp, NULL);
}

static int write_files(run_t *r, err_t *e)
{
    if (!r->o.dir)
        return SO_OK;
    if (r->s && nsga2_generation(r->s) >= 0) {
        if (dp_write_atomic(r->o.dir, run_file_name(RUN_FILE_CHECKPOINT), write_checkpoint, r, e))
            return fail_as(e, SO_ERR_RUN);
        /* in place: a resume starts there even when a result file fails
         * next, and progress.cfg says so before the results' fsyncs (found by
         * review: it named the one before, through a kill in between) */
        r->files_generation = nsga2_generation(r->s);
        run_write_progress(r, true, NULL);
    }
    return run_dir_write_results(r->o.dir, &r->res, r->note, e);
}

/* ---------------------------------------------------------------- start */

/* The first population (a resumed run has its population in the checkpoint). */
static int first_population(run_t *r, err_t *e)
{
    int seeded;
    r->p.state = RUN_SEEDING;
    /* out of memory here would be another run for the same seed: an error */
    if (dp_initial_population(r->c, &r->prob, &r->so, r->initial, &r->warm, &seeded, e))
        return fail_as(e, SO_ERR_RUN);
    if (r->warm)
        run_say(r, true, "weighted-sum seeding: %d designs from %d evaluations", seeded,
                opt_memo_count(r->warm));
    return SO_OK;
}

static int start_optimize(run_t *r, err_t *e)
{
    const nsga2_options_t *o = &r->so;
    bool resume = r->o.mode == RUN_DIR_RESUME;
    r->so.pool = r->pool;
    int rc = resume ? SO_OK : first_population(r, e);
    if (rc)
        return rc;
    r->so.progress = run_on_generation; /* not the seeding runs' */
    r->so.progress_arg = r;
    if ((rc = nsga2_create(&r->prob, &r->so, &r->s, e)))
        return rc;
    run_log(r,
            "shockopt %s optimize: case %s, population %d, generations %d, seed %llu, threads %d, "
            "objectives %d, design space %.0f designs%s\n",
            SHOCKOPT_VERSION, r->o.case_path ? r->o.case_path : "built-in", o->population,
            o->generations, (unsigned long long)o->seed, o->threads, r->prob.nobj,
            opt_problem_space_size(&r->prob), resume ? " (resumed)" : "");
    if (resume) {
        char path[1024];
        if ((rc = run_dir_path(r->o.dir, RUN_FILE_CHECKPOINT, path, sizeof path, e)))
            return rc;
        if (nsga2_load(r->s, path, e))
            return fail_as(e, SO_ERR_INPUT);
        r->files_generation = nsga2_generation(r->s);
    }
    return r->o.dir ? run_results_init(r, e) : SO_OK;
}

/* progress.cfg's note of a failed run: the reason (runs show, the TUI's
 * Runs screen), not the last thing it said. */
static void failed_because(run_t *r, const err_t *e)
{
    if (e && e->msg[0])
        snprintf(r->said, sizeof r->said, "failed: %.*s", (int)sizeof r->said - 9, e->msg);
}

int run_start(run_t *r, err_t *e)
{
    if (r->serving || r->p.state != RUN_CREATED)
        return err_set(e, SO_ERR_INPUT, "run_start: the run is not a new one of rank 0");
    r->t0 = r->elapsed_at = run_now();
    int rc = SO_OK;
    /* a refinement that races is refused now, not after the optimization */
    bool race_refine = r->c->optimizer.refine_race && r->vib && dp_refine_enabled(r->c);
    const char *why = r->o.race || race_refine ? dp_race_refusal(&r->dp, &r->prob) : NULL;
    if (why && r->o.race)
        rc = err_set(e, SO_ERR_INPUT, "--race: %s: use the full enumerate", why);
    else if (why)
        rc = err_set(e, SO_ERR_INPUT,
                     "optimizer.refine_race: %s: set it false (the refine re-runs the "
                     "contenders at the long record)",
                     why);
    else if (r->c->optimizer.refine_race && !race_refine && r->o.kind == RUN_OPTIMIZE)
        /* optimize --race is that setting: say why it does nothing here */
        run_say(r, false, "optimizer.refine_race: this run has no refinement (%s): nothing to race",
                r->vib ? "no long record: excitation.long_record_s" : "no rig: --no-psd");
    if (!rc && !why && r->o.kind == RUN_OPTIMIZE)
        rc = start_optimize(r, e);
    else if (!why)
        run_log(r, "shockopt %s enumerate: case %s, %.0f designs, %d threads, objectives %d\n",
                SHOCKOPT_VERSION, r->o.case_path ? r->o.case_path : "built-in",
                opt_problem_space_size(&r->prob), opt_pool_threads(r->pool), r->prob.nobj);
    r->p.state = rc ? RUN_FAILED : RUN_RUNNING;
    if (rc)
        failed_because(r, e);
    run_write_progress(r, true, NULL);
    return rc;
}

/* What an optimization's per-generation files may cost (step_optimize): the
 * first RUN_FILES_FREE_S of writing in a process, then at most
 * RUN_FILES_SHARE of its time.  A budget, not a per-write limit: one slow
 * fsync spends it and is not a pause of its own, and a short run has its
 * files after every generation. */
#define RUN_FILES_SHARE  0.1
#define RUN_FILES_FREE_S 1.0

/* ---------------------------------------------------------------- steps */

static int step_optimize(run_t *r, bool *more, err_t *e)
{
    nsga2_stop_t stop = nsga2_step(r->s);
    if (nsga2_error(r->s, e)) { /* the files of the last generation written stay */
        r->p.stop = NSGA2_FAILED;
        *more = false;
        return fail_as(e, SO_ERR_RUN);
    }
    const opt_progress_t *op = nsga2_progress(r->s); /* a failed step reports none */
    r->p.stop = stop;
    r->p.generation = nsga2_generation(r->s);
    r->p.evaluations = op->evaluations;
    r->p.unique = op->unique;
    r->res.n = nsga2_front(r->s, &r->res.x, &r->res.f, &r->res.g);
    /* the files after each generation (a kill loses at most one), and also
     * when a cancel came before the first population was complete: what
     * seeding evaluated is kept.  They hold the whole memo, so their cost
     * grows with the run: once the last write's cost would overspend the
     * budget (RUN_FILES_SHARE), generations go by between writes (found by
     * review: a 3 000-generation run fell from 677 to 72 evaluations/s,
     * rewriting its memo each generation).  The stop's generation is always
     * written, so a cancel or a limit loses nothing. */
    double now = run_now();
    int rc = SO_OK;
    if (stop != NSGA2_RUNNING || r->files_writes == 0 ||
        r->files_spent + r->files_cost <= RUN_FILES_FREE_S + RUN_FILES_SHARE * (now - r->t0)) {
        rc = write_files(r, e);
        if (rc) /* how the run ended (found by review: "stopped: running") */
            r->p.stop = NSGA2_FAILED;
        r->files_cost = run_now() - now;
        r->files_spent += r->files_cost;
        r->files_writes++;
    }
    *more = !rc && stop == NSGA2_RUNNING;
    return rc;
}

/* The front of every evaluation: feasible, non-dominated (copies), *nf designs. */
int run_step(run_t *r, bool *more, err_t *e)
{
    *more = false;
    if (r->serving || r->p.state != RUN_RUNNING || r->p.stop != NSGA2_RUNNING)
        return err_set(e, SO_ERR_INPUT, "run_step: the run is not running");
    int rc = r->o.kind == RUN_OPTIMIZE ? step_optimize(r, more, e)
             : r->o.race               ? run_step_race(r, e)
                                       : run_step_enumerate(r, e);
    if (rc) { /* progress.cfg says so at once: a front end may never call run_finish */
        r->step_failed = true;
        r->p.state = RUN_FAILED;
        failed_because(r, e);
        run_write_progress(r, true, NULL);
    }
    return rc;
}

/* ------------------------------------------------------------ the end */

bool run_refine_due(const run_t *r)
{
    const opt_memo_t *memo = r->o.kind == RUN_OPTIMIZE ? r->s ? nsga2_memo(r->s) : NULL : r->memo;
    return r->p.state == RUN_RUNNING && r->p.stop != NSGA2_RUNNING &&
           r->p.stop != NSGA2_CANCELLED && r->p.stop != NSGA2_FAILED && r->vib && memo &&
           dp_refine_enabled(r->c) && !r->refined; /* the race made its own */
}

/* Designs each rank has evaluated (rank 0 of several; NULL otherwise or
 * out of memory: the log line is left out). */
static long *rank_designs(const run_t *r)
{
    int n = opt_mpi_size(r->o.mpi);
    long *d = n > 1 ? malloc(sizeof *d * (size_t)n) : NULL;
    for (int k = 0; d && k < n; k++)
        d[k] = opt_mpi_designs(r->o.mpi, k);
    return d;
}

/* run.log: the ranks' shares of refine's rig runs (refine_long.h): the long
 * record's, and a race's rungs' between the screen and it. */
static void log_refine_ranks(run_t *r, long *before)
{
    long *after = before ? rank_designs(r) : NULL;
    if (after) {
        run_log(r, "MPI: refine's rig runs by rank:");
        for (int k = 0; k < opt_mpi_size(r->o.mpi); k++)
            run_log(r, " %ld", after[k] - before[k]);
        run_log(r, "\n");
    }
    free(before);
    free(after);
}

int run_refine(run_t *r, err_t *e)
{
    if (!run_refine_due(r))
        return SO_OK;
    const opt_memo_t *memo = r->o.kind == RUN_OPTIMIZE ? nsga2_memo(r->s) : r->memo;
    if (r->c->optimizer.refine_race)
        run_say(r, false, "refine: racing the screened designs by stack pair to a %g s record",
                r->c->excitation.long_record_s);
    else
        run_say(r, false, "refine: re-evaluating the front's contenders at a %g s record",
                r->c->excitation.long_record_s);
    r->p.state = RUN_REFINING;
    run_on_refine(r, 0, 0);
    long *before = rank_designs(r);
    dp_race_stats_t st, *race = r->c->optimizer.refine_race ? &st : NULL;
    int rc = race ? dp_race_refine(&r->dp, &r->prob, memo, r->so.threads, r->o.cancel,
                                   run_on_refine, r, &r->refined, race, e)
                  : dp_refine_progress(&r->dp, memo, r->so.threads, r->o.cancel, run_on_refine, r,
                                       &r->refined, e);
    log_refine_ranks(r, before);
    r->p.state = RUN_RUNNING;
    if (rc) {
        r->refine_failed = !run_cancelled(r);
        if (r->refine_failed)
            run_log(r, "refine failed: %s\n", e ? e->msg : "");
        else
            run_log(r, "refine cancelled\n");
        return rc;
    }
    const dp_refined_t *d = r->refined;
    if (race)
        run_say(r, true,
                "refine: %ld feasible designs of %ld stack pairs raced from %g s, %d at %g s, %d "
                "on the front",
                st.stacks, st.feasible, r->c->excitation.record, d->n, d->record_s, d->nf);
    else
        run_say(r, true,
                "refine: %ld feasible designs screened at %g s, %d re-evaluated at %g s, %d on "
                "the front",
                d->screened, r->c->excitation.record, d->n, d->record_s, d->nf);
    run_log_cost(r, memo, d, race);
    if ((rc = run_use_refined(r, e))) {
        r->refine_failed = true;
        run_log(r, "refine failed: %s\n", e ? e->msg : "");
        return rc;
    }
    return SO_OK;
}

/* run.log's end of an optimization: the progress HV's box and the stop. */
static void log_optimize_end(run_t *r)
{
    const opt_progress_t *p = nsga2_progress(r->s);
    int m = r->prob.nobj;
    double ref[OPT_MAX_OBJ], ideal[OPT_MAX_OBJ];
    int since;
    if (nsga2_hv_box(r->s, ref, ideal, &since)) {
        /* the objectives' own values: the box the HV scales to [0, 1] (the
         * label said "normalized" beside 12.5, found by review) */
        run_log(r, "progress hypervolume box (scaled to [0, 1] for the HV): ideal");
        for (int j = 0; j < m; j++)
            run_log(r, " %.6g", ideal[j]);
        run_log(r, ", reference");
        for (int j = 0; j < m; j++)
            run_log(r, " %.6g", ref[j]);
        run_log(r, " (from generation %d)\n", since);
    }
    run_log(r, "stopped: %s at generation %d, %ld unique evaluations, %.2f s\n",
            nsga2_stop_name(r->p.stop), nsga2_generation(r->s), p->unique, p->elapsed);
    if (r->o.dir) /* how often a kill's loss was bounded (step_optimize) */
        run_log(
            r, "files written after %ld generations of this run (%.3g s in all, the last %.3g s)\n",
            r->files_writes, r->files_spent, r->files_cost);
}

int run_finish(run_t *r, err_t *e)
{
    if (r->serving || (r->p.state != RUN_RUNNING && !r->step_failed))
        return err_set(e, SO_ERR_INPUT, "run_finish: the run is not running");
    /* enumerate's front, or the long-record front in place of the short
     * (none after a failed step: the files of the last good one stay) */
    bool write = r->o.dir && !r->step_failed && (r->o.kind == RUN_ENUMERATE || r->refined);
    int rc = write ? run_dir_write_results(r->o.dir, &r->res, r->note, e) : SO_OK;
    bool stopped = r->p.stop == NSGA2_CANCELLED;
    if (r->o.kind == RUN_OPTIMIZE && r->s)
        log_optimize_end(r);
    else
        run_log(r, "done: %ld designs, %d on the %s\n", r->done, r->res.n,
                stopped ? "partial front (cancelled)" : "exact front");
    run_log_ranks(r);
    /* run.log is complete: a write error of it is the run's, and so in its state */
    FILE *log = r->log;
    r->log = NULL;
    int bad = log && ferror(log);
    if (log && fclose(log) != 0 && !r->log_errno)
        r->log_errno = errno ? errno : EIO;
    if ((bad || r->log_errno) && !rc)
        rc = err_set(e, SO_ERR_RUN, "%s/%s: write error: %s", r->o.dir, run_file_name(RUN_FILE_LOG),
                     strerror(r->log_errno ? r->log_errno : EIO));
    r->p.state = rc || r->step_failed || r->refine_failed || r->p.stop == NSGA2_FAILED ? RUN_FAILED
                 : stopped || run_cancelled(r)                                         ? RUN_STOPPED
                                               : RUN_FINISHED;
    if (rc)
        failed_because(r, e);
    /* the end state not written: a reader would take the run for going */
    err_t pe = {0};
    if (run_write_progress(r, true, &pe) && !rc)
        rc = err_set(e, pe.code, "%s (it keeps the state before)", pe.msg);
    return rc;
}

void run_cancel(run_t *r)
{
    atomic_store(r->o.cancel, 1);
}

bool run_cancelled(const run_t *r)
{
    return atomic_load(r->o.cancel) != 0;
}

int run_serve(run_t *r, opt_mpi_t *mpi, atomic_int *cancel, err_t *e)
{
    if (r && !r->serving)
        return err_set(e, SO_ERR_INPUT, "run_serve: the run is rank 0's");
    if (!r)
        return opt_mpi_serve(mpi, NULL, NULL, cancel, e);
    opt_problem_t probs[OPT_MPI_MAX_PROBLEMS] = {r->prob}; /* by id (refine_long.h, dp_race.h) */
    int n = 1;
    if (r->long_serve)
        probs[n++] = r->long_prob; /* DP_LONG_MPI_ID */
    while (n < OPT_MPI_MAX_PROBLEMS && r->rung_serve[n]) {
        probs[n] = r->rung_prob[n];
        n++;
    }
    return opt_mpi_serve_all(mpi, r->pool, probs, n, cancel, e);
}

void run_get_progress(const run_t *r, run_progress_t *out)
{
    *out = r->p;
}

int run_front(const run_t *r, const double **x, const double **f, const double **g)
{
    *x = r->res.x;
    *f = r->res.f;
    *g = r->res.g;
    return r->res.n;
}

const opt_memo_t *run_memo(const run_t *r)
{
    return r->memo;
}

const dp_refined_t *run_refined(const run_t *r)
{
    return r->refined;
}

const case_t *run_case(const run_t *r)
{
    return r->c;
}
