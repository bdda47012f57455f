/* run_report — what a run tells: its progress value and line, its story,
 * to run.log and to the front end's events (run.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dp_race.h"
#include "run_impl.h"
#include "runs.h"

double run_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void run_log(run_t *r, const char *fmt, ...)
{
    if (!r->log)
        return;
    va_list ap;
    va_start(ap, fmt);
    int saved = errno;
    vfprintf(r->log, fmt, ap);
    va_end(ap);
    if (ferror(r->log) && !r->log_errno) /* the reason, for run_finish's message */
        r->log_errno = errno ? errno : EIO;
    errno = saved;
}

void run_say(run_t *r, bool keep, const char *fmt, ...)
{
    char line[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (r->o.events.say)
        r->o.events.say(line, keep, r->o.events.arg);
    run_log(r, "%s\n", line);
    if (keep)
        snprintf(r->said, sizeof r->said, "%s", line);
}

void run_warn(run_t *r, const char *msg)
{
    if (r->o.events.warn)
        r->o.events.warn(msg, r->o.events.arg);
}

void run_note_warning(run_t *r, const char *msg)
{
    run_warn(r, msg);
    run_log(r, "warning: %s\n", msg);
}

/* A rank dropped since the last report: said once, on its own line. */
static void say_lost(run_t *r)
{
    int k = opt_mpi_lost(r->o.mpi);
    if (k >= 0)
        run_say(r, true,
                "MPI rank %d stopped answering: its designs were handed to the other ranks", k);
}

/* The ranks' load into the progress value. */
static void ranks_of(run_t *r)
{
    const opt_mpi_t *mpi = r->o.mpi;
    int size = opt_mpi_size(mpi);
    r->p.ranks = size;
    r->p.ranks_up = size < 2 ? size : opt_mpi_alive(mpi);
    if (size < 2)
        return;
    double lo = 1e9, sum = 0;
    for (int k = 0; k < size; k++) {
        double u = 100 * opt_mpi_busy(mpi, k);
        lo = u < lo ? u : lo;
        sum += u;
        if (k < RUN_SHOW_RANKS)
            r->p.busy[k] = opt_mpi_rank_alive(mpi, k) ? u : 0.0;
    }
    r->p.busy_min = lo;
    r->p.busy_mean = sum / size;
}

/* The report: run.log gets the line (step), the front end the value. */
static void report(run_t *r, bool step)
{
    char full[1400];
    run_line_t l;
    ranks_of(r);
    run_progress_line(&r->p, &l);
    run_line_join(&l, sizeof full, full, sizeof full);
    if (step)
        run_log(r, "%s\n", full);
    run_write_progress(r, false, NULL);
    if (r->o.events.progress)
        r->o.events.progress(&r->p, step ? full : NULL, r->o.events.arg);
}

/* Evaluations per second of this process: from its start (seeding counts),
 * or for a resumed run from its first report (the checkpoint's count is not
 * this process's work). */
static double eval_rate(run_t *r, const opt_progress_t *p)
{
    double t = run_now();
    if (!r->rate_started) {
        r->rate_started = true;
        r->base = p->generation > 0 ? p->unique : 0;
        r->tbase = p->generation > 0 ? t : r->t0;
    }
    return t > r->tbase ? (double)(p->unique - r->base) / (t - r->tbase) : 0.0;
}

/* nsga2's progress callback. */
void run_on_generation(const opt_progress_t *op, void *arg)
{
    run_t *r = arg;
    say_lost(r);
    r->p.generation = op->generation;
    r->p.evaluations = op->evaluations;
    r->p.unique = op->unique;
    r->p.front_size = op->front_size;
    r->p.hv = op->hv;
    memcpy(r->p.best, op->best, sizeof r->p.best);
    r->p.elapsed = op->elapsed;
    r->elapsed_at = run_now();
    r->p.eta = op->eta;
    r->p.rate = eval_rate(r, op);
    report(r, true);
}

/* opt_enumerate's: a terminal may show every batch, run.log one line per
 * percent (at most 101). */
void run_on_batch(long done, double total, void *arg)
{
    run_t *r = arg;
    double pct = total > 0 ? 100.0 * (double)done / total : 100.0;
    bool step = pct >= r->next_pct || (double)done >= total;
    if (step)
        r->next_pct = floor(pct) + 1.0;
    r->elapsed_at = run_now();
    double t = r->elapsed_at - r->t0, rate = t > 0 ? (double)done / t : 0.0;
    say_lost(r);
    r->p.evaluations = r->p.unique = done;
    r->p.designs = total;
    r->p.rate = rate;
    r->p.elapsed = t;
    r->p.eta = rate > 0 ? (total - (double)done) / rate : NAN;
    report(r, step);
}

/* dp_refine_progress's, from the pool's threads. */
void run_on_refine(void *arg, int done, int total)
{
    run_t *r = arg;
    pthread_mutex_lock(&r->lock);
    if (done > r->p.refine_done || done == 0)
        r->p.refine_done = done; /* threads may report out of order */
    r->p.refine_total = total;
    /* the run's time goes on through the refine (found by review: the TUI's
     * elapsed stood still at the last generation's while it refined) */
    double t = run_now();
    r->p.elapsed += t - r->elapsed_at;
    r->elapsed_at = t;
    /* ETA of the refine's pass (a race's rung) from its own pace: its runs
     * are of one record, alike in cost (it said the last generation's 0) */
    /* a pass starts at its done 0, or where its total changes (a race's
     * rung 0 reports its first batch first: the clock had stayed at 0 and the
     * ETA been the machine's uptime over done, found by review) */
    if (done == 0 || total != r->refine_pass_total || r->refine_t0 <= 0) {
        r->refine_t0 = t;
        r->refine_pass_total = total;
        r->refine_pass_done0 = done;
    }
    int did = r->p.refine_done - r->refine_pass_done0; /* in this pass, since its clock */
    r->p.eta =
        did > 0 && t > r->refine_t0 ? (t - r->refine_t0) / did * (total - r->p.refine_done) : NAN;
    run_write_progress(r, done == 0, NULL);
    if (r->o.events.progress)
        r->o.events.progress(&r->p, NULL, r->o.events.arg);
    pthread_mutex_unlock(&r->lock);
}

/* The ranks' load balance at the end (nothing without MPI). */
void run_log_ranks(run_t *r)
{
    const opt_mpi_t *mpi = r->o.mpi;
    int size = opt_mpi_size(mpi);
    if (size < 2)
        return;
    long total = 0;
    for (int k = 0; k < size; k++)
        total += opt_mpi_designs(mpi, k);
    run_log(r, "MPI: %d ranks, %d taking part at the end, %ld designs evaluated across them\n",
            size, opt_mpi_alive(mpi), total);
    if (opt_mpi_retried(mpi) > 0)
        run_log(r, "MPI: %ld designs a serving rank had no memory for ran on rank 0\n",
                opt_mpi_retried(mpi));
    for (int k = 0; k < size; k++)
        run_log(r, "MPI rank %d: %ld designs, busy %.1f %% of the run%s\n", k,
                opt_mpi_designs(mpi, k), 100 * opt_mpi_busy(mpi, k),
                opt_mpi_rank_alive(mpi, k) ? "" : " (dropped)");
}

static int write_progress(FILE *f, const void *arg)
{
    return runs_progress_write(f, arg);
}

int run_write_progress(run_t *r, bool force, err_t *e)
{
    double t = run_now();
    if (!r->o.dir || r->serving ||
        (!force && r->progress_at >= 0 && t - r->progress_at < 1.0 / RUNS_PROGRESS_HZ))
        return SO_OK;
    r->progress_at = t;
    runs_progress_t s = {.p = r->p,
                         .pid = (long)getpid(),
                         .started = r->started,
                         .updated = (long long)time(NULL),
                         .refined = r->refined != NULL,
                         .refine_screened = r->refined ? r->refined->screened : 0,
                         .refine_n = r->refined ? r->refined->n : 0,
                         .population = r->o.kind == RUN_OPTIMIZE ? r->so.population : 0,
                         .seed = r->o.kind == RUN_OPTIMIZE ? (long long)r->so.seed : -1,
                         .checkpoint_generation = r->files_generation};
    if (r->p.m == 3)
        s.psd_record_s = r->refined ? r->refined->record_s : r->c->excitation.record;
    snprintf(s.case_path, sizeof s.case_path, "%s", r->case_abs);
    if (gethostname(s.host, sizeof s.host) != 0)
        snprintf(s.host, sizeof s.host, "?");
    s.host[sizeof s.host - 1] = '\0';
    snprintf(s.note, sizeof s.note, "%s", r->said);
    err_t we = {0};
    int rc = dp_write_atomic(r->o.dir, run_file_name(RUN_FILE_PROGRESS), write_progress, &s, &we);
    if (rc && !r->progress_failed) {
        r->progress_failed = true;
        run_log(r, "progress: %s (the run goes on)\n", we.msg);
        run_warn(r, we.msg);
    }
    if (rc && e)
        *e = we;
    return rc;
}

/* A race's margins into run.log: "margin 15.8 (2 s) 5.62 (8 s) paired SE
 * (alpha 0.05, Bonferroni; Student's t, 6 30 df), 3895 comparisons" (the
 * paper case) — each rung that drops, its record and its SEs' degrees of
 * freedom; the comparisons made (the margin's count is all that can be). */
static void log_margins(run_t *r, const struct dp_race_stats *st)
{
    run_log(r, "margin");
    for (int i = 0; i + 1 < st->rungs; i++)
        run_log(r, " %.3g (%g s)", st->k[i], st->record_s[i]);
    run_log(r, " paired SE (alpha %g, Bonferroni; Student's t,", DP_RACE_ALPHA);
    for (int i = 0; i + 1 < st->rungs; i++)
        run_log(r, " %g", st->df[i]);
    run_log(r, " df), %ld comparisons\n", st->comparisons);
}

/* The separable enumeration (dp_race.h): its cost into run.log. */
void run_log_race(run_t *r, const struct dp_race_stats *st)
{
    run_log(r, "separable enumerate: %ld stack combinations, %ld feasible; rig runs", st->stacks,
            st->feasible);
    for (int i = 0; i < st->rungs; i++)
        run_log(r, "%s %ld at %g s", i ? "," : "", st->rig_runs[i], st->record_s[i]);
    run_log(r, "; %.0f simulated s; ", st->simulated_s);
    log_margins(r, st);
}

/* The rig's cost of a screen and its refine into run.log (the separable
 * enumeration's log_race says the same of its rungs); race: a refinement
 * that raced (dp_race_refine), or NULL. */
void run_log_cost(run_t *r, const opt_memo_t *memo, const dp_refined_t *d,
                  const struct dp_race_stats *race)
{
    long screen = 0;
    for (int i = 0; i < opt_memo_count(memo); i++)
        screen += opt_memo_f(memo, i)[1] != DP_PSD_SKIPPED && opt_memo_status(memo, i) != 1;
    const case_t *c = r->c;
    double sim = screen * dp_rig_seconds(c, c->excitation.record);
    run_log(r, "rig runs %ld at %g s", screen, c->excitation.record);
    if (race) {
        for (int i = 1; i < race->rungs; i++)
            run_log(r, ", %ld at %g s", race->rig_runs[i], race->record_s[i]);
        sim += race->simulated_s;
    } else {
        run_log(r, ", %d at %g s", d->n, d->record_s);
        sim += d->n * dp_rig_seconds(c, d->record_s);
    }
    run_log(r, "; %.0f simulated s\n", sim);
    if (race && race->stacks == 0)
        run_log(r, "refine raced nothing: no feasible design was screened\n");
    else if (race) {
        run_log(r, "refine raced %ld feasible designs of %ld stack pairs: ", race->stacks,
                race->feasible);
        log_margins(r, race);
    }
}
