/* run_record — what determines a run, kept in its checkpoint (opt/checkpoint.h
 * "run record"): the case's content digest and where it came from, the
 * --set list and the solver options; a resume takes its options from it and
 * is refused when the case or an option differs.  The messages name the
 * options as `shockopt optimize` spells them: a run is resumed through it
 * (run.h). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case_io.h"
#include "pool.h"
#include "run_impl.h"
#include "runs.h"

/* A count option not given (< 0): the record's. */
static int recorded_count(const nsga2_run_t *rec, const char *key, const char *path, long *v,
                          err_t *e)
{
    const char *t = nsga2_run_get(rec, key, 0);
    char *end = NULL;
    if (*v >= 0)
        return SO_OK;
    errno = 0;
    long x = t ? strtol(t, &end, 10) : -1;
    if (!t || end == t || *end || errno || x < 0 || x > INT_MAX) /* counts go into ints */
        return err_set(e, SO_ERR_INPUT, "%s: run record: %s missing or not a count (allowed 0..%d)",
                       path, key, INT_MAX);
    *v = x;
    return SO_OK;
}

/* The run's case path as it was given when it still names the same file from
 * here (so what the run writes of its case reads the same), else the
 * absolute one recorded. */
static const char *case_as_given(const nsga2_run_t *rec, const char *abs_path)
{
    const char *given = nsga2_run_get(rec, "case_given", 0);
    char here[PATH_MAX];
    return given && realpath(given, here) && !strcmp(here, abs_path) ? given : abs_path;
}

int run_record_read(const char *dir, nsga2_run_t *rec, err_t *e)
{
    char path[1024];
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return err_set(e, SO_ERR_INPUT, "--resume %s: %s (nothing to resume)", dir,
                       stat(dir, &st) != 0 ? strerror(errno) : "not a directory");
    int rc = run_dir_path(dir, RUN_FILE_CHECKPOINT, path, sizeof path, e);
    if (rc)
        return rc;
    if (access(path, F_OK) != 0 && errno == ENOENT) {
        /* no checkpoint: which directory is it?  An enumeration's (its
         * progress.cfg says so), one of no run's files at all, or a run
         * stopped before its first checkpoint (below) */
        bool any = false;
        for (int f = 0; f < RUN_NFILES && !any; f++) {
            char other[1024];
            any = !run_dir_path(dir, (run_file_t)f, other, sizeof other, NULL) &&
                  access(other, F_OK) == 0;
        }
        runs_progress_t *pr = malloc(sizeof *pr);
        bool enumeration =
            pr && runs_progress_read(dir, pr, NULL) == SO_OK && pr->p.kind == RUN_ENUMERATE;
        free(pr);
        if (enumeration)
            return err_set(e, SO_ERR_INPUT,
                           "--resume %s: an enumeration's directory (an enumerate keeps no "
                           "checkpoint: nothing to resume; run it again with --force)",
                           dir);
        if (!any)
            return err_set(e, SO_ERR_INPUT,
                           "--resume %s: not a run directory (none of a run's files: give the "
                           "directory an optimize --out wrote)",
                           dir);
    }
    if (access(path, F_OK) != 0 && errno == ENOENT)
        return err_set(e, SO_ERR_INPUT,
                       "--resume %s: no %s (nothing to resume: a run stopped before its first "
                       "generation was complete has none; start it again with --force)",
                       dir, run_file_name(RUN_FILE_CHECKPOINT));
    if (nsga2_read_run(path, rec, e)) {
        err_prefix(e, "--resume %s", dir);
        if (e)
            e->code = SO_ERR_INPUT;
        return SO_ERR_INPUT;
    }
    return SO_OK;
}

int run_resume_options(const char *dir, run_options_t *o, nsga2_run_t *rec, err_t *e)
{
    char path[1024];
    err_t local = {0};
    e = e ? e : &local;
    int rc = run_record_read(dir, rec, e);
    if (!rc)
        rc = run_dir_path(dir, RUN_FILE_CHECKPOINT, path, sizeof path, e);
    if (rc)
        return rc;
    const char *cp = nsga2_run_get(rec, "case", 0), *psd = nsga2_run_get(rec, "psd", 0);
    if (!cp || !psd)
        return err_set(e, SO_ERR_INPUT, "%s: run record: case or psd missing", path);
    if (!o->case_path && !strcmp(cp, "-"))
        return err_set(e, SO_ERR_INPUT,
                       "--resume %s: the run read its case from standard input: give it again "
                       "with -c",
                       dir);
    if (!o->case_path && *cp)
        o->case_path = case_as_given(rec, cp);
    /* a given --set list replaces the run's (the case digest then decides) */
    if (!o->nsets)
        for (const char *v; o->nsets < RUN_MAX_SETS && (v = nsga2_run_get(rec, "set", o->nsets));)
            o->sets[o->nsets++] = v;
    if (o->no_psd && !strcmp(psd, "on"))
        return err_set(e, SO_ERR_INPUT,
                       "--resume %s: --no-psd conflicts with the checkpoint's run, which "
                       "computes eps_PSD (psd=on)",
                       dir);
    o->no_psd = o->no_psd || !strcmp(psd, "off");
    if ((rc = recorded_count(rec, "population", path, &o->population, e)) ||
        (rc = recorded_count(rec, "generations", path, &o->generations, e)) ||
        (rc = recorded_count(rec, "seed", path, &o->seed, e)))
        return rc;
    if (o->threads < 0 && nsga2_run_get(rec, "threads", 0)) {
        if ((rc = recorded_count(rec, "threads", path, &o->threads, e)))
            return rc;
        err_t te = {0};
        if (opt_pool_check_threads(o->threads, &te)) /* the rule of every --threads */
            return err_set(e, SO_ERR_INPUT, "%s: run record: %s", path, te.msg);
    }
    o->dir = dir;
    o->mode = RUN_DIR_RESUME;
    o->record = rec;
    return SO_OK;
}

/* The first --set of one list that the other lacks, or NULL. */
static const char *set_missing(const nsga2_run_t *from, const nsga2_run_t *in)
{
    for (int i = 0; nsga2_run_get(from, "set", i); i++) {
        const char *v = nsga2_run_get(from, "set", i), *w;
        int k = 0;
        while ((w = nsga2_run_get(in, "set", k)) && strcmp(v, w))
            k++;
        if (!w)
            return v;
    }
    return NULL;
}

/* The case's content differs from the run's: name what the user changed. */
static int case_differs(const nsga2_run_t *rec, const nsga2_run_t *now, const char *dir, err_t *e)
{
    char what[2200];
    const char *v, *rc = nsga2_run_get(rec, "case", 0), *nc = nsga2_run_get(now, "case", 0);
    if ((v = set_missing(now, rec)))
        snprintf(what, sizeof what, "--set %s is not the run's", v);
    else if ((v = set_missing(rec, now)))
        snprintf(what, sizeof what, "the run had --set %s", v);
    else if (strcmp(rc, nc))
        snprintf(what, sizeof what, "-c %s is not the run's case (%s)", *nc ? nc : "(built-in)",
                 *rc ? rc : "the built-in one");
    else
        snprintf(what, sizeof what, "the case file %s changed since the run",
                 *nc ? nc : "(built-in)");
    return err_set(e, SO_ERR_INPUT,
                   "--resume %s: %s: the case differs from the run's (content digest %s, "
                   "the checkpoint's %s)",
                   dir, what, now->digest, rec->digest);
}

int run_record_check(const run_t *r, const nsga2_run_t *rec, err_t *e)
{
    static const struct {
        const char *key, *opt;
    } items[] = {{"population", "--pop"}, {"generations", "--gens"}, {"seed", "--seed"},
                 {"psd", "--no-psd"},     {"objectives", NULL},      {"refine", NULL}};
    const nsga2_run_t *now = r->record;
    if (strcmp(rec->digest, now->digest))
        return case_differs(rec, now, r->o.dir, e);
    for (size_t i = 0; i < sizeof items / sizeof items[0]; i++) {
        const char *was = nsga2_run_get(rec, items[i].key, 0),
                   *is = nsga2_run_get(now, items[i].key, 0);
        if (!was || strcmp(was, is))
            return err_set(e, SO_ERR_INPUT,
                           "--resume %s: %s%s%s %s, but the checkpoint's run has %s %s", r->o.dir,
                           items[i].opt ? items[i].opt : "", items[i].opt ? ": " : "", items[i].key,
                           is, items[i].key, was ? was : "none");
    }
    return SO_OK;
}

/* The solver options and what the case makes of them. */
static int record_options(const run_t *r, nsga2_run_t *rec, err_t *e)
{
    const nsga2_options_t *o = &r->so;
    const case_t *c = r->c;
    int rc;
    if ((rc = nsga2_run_add(rec, "population", e, "%d", o->population)) ||
        (rc = nsga2_run_add(rec, "generations", e, "%d", o->generations)) ||
        (rc = nsga2_run_add(rec, "seed", e, "%llu", (unsigned long long)o->seed)) ||
        (rc = nsga2_run_add(rec, "psd", e, "%s", r->vib ? "on" : "off")) ||
        (rc = nsga2_run_add(rec, "objectives", e, "%d", r->prob.nobj)) ||
        (rc = nsga2_run_add(rec, "threads", e, "%d", o->threads)))
        return rc;
    return r->vib && dp_refine_enabled(c)
               ? nsga2_run_add(rec, "refine", e, "%.17g s", c->excitation.long_record_s)
               : nsga2_run_add(rec, "refine", e, "off");
}

void run_case_absolute(const char *given, char *out, size_t n)
{
    char abs[PATH_MAX];
    snprintf(out, n, "%s",
             !given                                                          ? ""
             : strcmp(given, "-") && realpath(given, abs) && strlen(abs) < n ? abs
                                                                             : given);
}

int run_record_make(run_t *r, err_t *e)
{
    nsga2_run_t *rec = r->record;
    const char *given = r->o.case_path, *cp = r->case_abs;
    memset(rec, 0, sizeof *rec);
    int rc = case_io_digest(r->c, rec->digest, e);
    if (!rc)
        rc = nsga2_run_add(rec, "case", e, "%s", cp);
    if (!rc && given && strcmp(cp, given))
        rc = nsga2_run_add(rec, "case_given", e, "%s", given);
    for (int i = 0; !rc && i < r->o.nsets; i++)
        rc = nsga2_run_add(rec, "set", e, "%s", r->o.sets[i]);
    return rc ? rc : record_options(r, rec, e);
}
