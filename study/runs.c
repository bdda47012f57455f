/* runs — the runs folder, the progress file and a run seen from outside
 * (runs.h). */
#include "runs.h"

#include <dirent.h>
#include <errno.h>
#include <libconfig.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "csv.h"
#include "infile.h"
#include "nsga2.h"
#include "run_dir.h"

/* progress.cfg is a few hundred bytes; the cap only keeps a reader from a
 * file that is not one */
#define RUNS_PROGRESS_MAX_BYTES (1 << 20)

const char *runs_state_name(runs_state_t s)
{
    static const char *const names[] = {"running", "finished", "stopped",
                                        "failed",  "stale",    "unknown"};
    return s >= RUNS_RUNNING && s <= RUNS_UNKNOWN ? names[s] : "unknown";
}

/* ------------------------------------------------------------ progress.cfg */

/* A libconfig string: quotes, backslashes and control characters escaped. */
static void put_string(FILE *f, const char *key, const char *v)
{
    fprintf(f, "%s = \"", key);
    for (const unsigned char *c = (const unsigned char *)v; *c; c++) {
        if (*c == '"' || *c == '\\')
            fprintf(f, "\\%c", *c);
        else if (*c < 0x20)
            fprintf(f, "\\x%02x", *c);
        else
            fputc(*c, f);
    }
    fputs("\";\n", f);
}

/* A libconfig float (always with a point or an exponent); not finite: -1. */
/* The shortest text that reads back to v (csv_format_double: the one number
 * format), a float to libconfig ("2.0"); not finite: -1. */
static void put_float(FILE *f, double v)
{
    char buf[CSV_NUM_LEN];
    csv_format_double(buf, isfinite(v) ? v : -1.0);
    fprintf(f, "%s%s", buf, strpbrk(buf, ".en") ? "" : ".0");
}

int runs_progress_write(FILE *f, const runs_progress_t *s)
{
    const run_progress_t *p = &s->p;
    fputs("# shockopt: the run's progress, replaced as it goes (shockopt runs show reads it)\n", f);
    put_string(f, "kind", p->kind == RUN_ENUMERATE ? "enumerate" : "optimize");
    put_string(f, "state", run_state_name(p->state));
    put_string(f, "stop", nsga2_stop_name(p->stop));
    put_string(f, "case", s->case_path);
    put_string(f, "host", s->host);
    fprintf(f, "pid = %ld;\nstarted = %lldL;\nupdated = %lldL;\n", s->pid, s->started, s->updated);
    fprintf(f, "generation = %d;\ngenerations = %d;\nevaluations = %ldL;\nunique = %ldL;\n",
            p->generation, p->generations, p->evaluations, p->unique);
    fputs("designs = ", f);
    put_float(f, p->designs);
    fprintf(f, ";\nobjectives = %d;\nfront = %d;\nhv = ", p->m, p->front_size);
    put_float(f, p->hv);
    fputs(";\nbest = [", f);
    for (int j = 0; j < p->m && j < OPT_MAX_OBJ; j++) {
        fputs(j ? ", " : "", f);
        put_float(f, p->best[j]);
    }
    const char *keys[] = {"rate", "elapsed", "eta", "psd_record_s"};
    const double vals[] = {p->rate, p->elapsed, p->eta, s->psd_record_s};
    fputs("];\n", f);
    for (int k = 0; k < 4; k++) {
        fprintf(f, "%s = ", keys[k]);
        put_float(f, vals[k]);
        fputs(";\n", f);
    }
    fprintf(f,
            "refine_done = %d;\nrefine_total = %d;\nrefined = %s;\nrefine_screened = %ldL;\n"
            "refine_n = %d;\npopulation = %d;\nseed = %lldL;\ncheckpoint_generation = %d;\n",
            p->refine_done, p->refine_total, s->refined ? "true" : "false", s->refine_screened,
            s->refine_n, s->population, s->seed, s->checkpoint_generation);
    put_string(f, "note", s->note);
    return ferror(f) ? -1 : 0;
}

/* A number of any libconfig type (int, int64, float). */
static bool get_num(const config_t *c, const char *key, double *v)
{
    const config_setting_t *s = config_lookup(c, key);
    int t = s ? config_setting_type(s) : CONFIG_TYPE_NONE;
    if (t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64)
        *v = (double)config_setting_get_int64(s);
    else if (t == CONFIG_TYPE_FLOAT)
        *v = config_setting_get_float(s);
    else
        return false;
    return true;
}

static void get_str(const config_t *c, const char *key, char *buf, size_t n)
{
    const char *v = NULL;
    buf[0] = '\0';
    if (config_lookup_string(c, key, &v) == CONFIG_TRUE)
        snprintf(buf, n, "%s", v);
}

/* The state's and the stop's values from their names. */
static void get_names(const config_t *c, run_progress_t *p)
{
    char kind[32], state[32], stop[64];
    get_str(c, "kind", kind, sizeof kind);
    get_str(c, "state", state, sizeof state);
    get_str(c, "stop", stop, sizeof stop);
    p->kind = !strcmp(kind, "enumerate") ? RUN_ENUMERATE : RUN_OPTIMIZE;
    p->state = RUN_FAILED;
    for (int k = RUN_CREATED; k <= RUN_FAILED; k++)
        if (!strcmp(state, run_state_name((run_state_t)k)))
            p->state = (run_state_t)k;
    p->stop = NSGA2_RUNNING;
    for (int k = NSGA2_RUNNING; k <= NSGA2_FAILED; k++)
        if (!strcmp(stop, nsga2_stop_name((nsga2_stop_t)k)))
            p->stop = (nsga2_stop_t)k;
}

/* A number of the file as an integer of [lo, hi]: NaN 0, beyond the range
 * its end (a converted double outside the type is undefined behaviour; a
 * damaged or hand-edited progress.cfg may hold 1e300 or inf). */
static long long in_range(double x, long long lo, long long hi)
{
    if (isnan(x))
        return 0;
    if (x <= (double)lo)
        return lo;
    if (x >= (double)hi)
        return hi;
    return (long long)x;
}

static void get_values(const config_t *c, runs_progress_t *s)
{
    run_progress_t *p = &s->p;
    double v[24] = {0};
    v[21] = -1; /* no checkpoint_generation: a file of an older shockopt */
    const char *keys[] = {"pid",          "started",
                          "updated",      "generation",
                          "generations",  "evaluations",
                          "unique",       "designs",
                          "objectives",   "front",
                          "hv",           "rate",
                          "elapsed",      "eta",
                          "psd_record_s", "refine_done",
                          "refine_total", "refine_screened",
                          "refine_n",     "population",
                          "seed",         "checkpoint_generation"};
    for (int k = 0; k < (int)(sizeof keys / sizeof keys[0]); k++)
        get_num(c, keys[k], &v[k]);
    const long long I = INT_MAX, L = LONG_MAX;
    s->pid = (long)in_range(v[0], -L, L);
    s->started = in_range(v[1], -LLONG_MAX, LLONG_MAX);
    s->updated = in_range(v[2], -LLONG_MAX, LLONG_MAX);
    p->generation = (int)in_range(v[3], -I, I);
    p->generations = (int)in_range(v[4], -I, I);
    p->evaluations = (long)in_range(v[5], -L, L);
    p->unique = (long)in_range(v[6], -L, L);
    p->designs = v[7];
    p->m = v[8] >= 0 && v[8] <= OPT_MAX_OBJ ? (int)v[8] : 0;
    p->front_size = (int)in_range(v[9], -I, I);
    p->hv = v[10];
    p->rate = v[11];
    p->elapsed = v[12];
    p->eta = v[13] >= 0 ? v[13] : NAN;
    s->psd_record_s = v[14];
    p->refine_done = (int)in_range(v[15], -I, I);
    p->refine_total = (int)in_range(v[16], -I, I);
    s->refine_screened = (long)in_range(v[17], -L, L);
    s->refine_n = (int)in_range(v[18], -I, I);
    s->population = (int)in_range(v[19], -I, I);
    s->checkpoint_generation = (int)in_range(v[21], -1, I);
    long long seed = -1; /* beyond a double's 53 bits */
    s->seed = config_lookup_int64(c, "seed", &seed) == CONFIG_TRUE
                  ? seed
                  : in_range(v[20], -LLONG_MAX, LLONG_MAX);
    const config_setting_t *b = config_lookup(c, "best");
    for (int j = 0; b && j < p->m && j < config_setting_length(b); j++)
        p->best[j] = config_setting_get_float_elem(b, j);
    int refined = 0;
    s->refined = config_lookup_bool(c, "refined", &refined) == CONFIG_TRUE && refined;
}

int runs_progress_read(const char *dir, runs_progress_t *s, err_t *e)
{
    char path[RUNS_PATH_MAX];
    memset(s, 0, sizeof *s);
    int rc = run_dir_path(dir, RUN_FILE_PROGRESS, path, sizeof path, e);
    if (rc)
        return rc;
    if (access(path, F_OK) != 0)
        return err_set(e, SO_ERR_INPUT, "%s: no %s", dir, run_file_name(RUN_FILE_PROGRESS));
    /* the readers' checks (found by review: a FIFO made runs show hang, a
     * directory read as "state: unknown") */
    if ((rc = infile_check(path, RUNS_PROGRESS_MAX_BYTES, "a progress.cfg", NULL, e)))
        return rc;
    config_t c;
    config_init(&c);
    if (config_read_file(&c, path) != CONFIG_TRUE) {
        rc = err_set(e, SO_ERR_INPUT, "%s:%d: %s", path, config_error_line(&c),
                     config_error_text(&c));
    } else {
        get_names(&c, &s->p);
        get_values(&c, s);
        get_str(&c, "case", s->case_path, sizeof s->case_path);
        get_str(&c, "host", s->host, sizeof s->host);
        get_str(&c, "note", s->note, sizeof s->note);
    }
    config_destroy(&c);
    return rc;
}

/* ------------------------------------------------------------ one run */

static bool has_file(const char *dir, const char *name)
{
    char path[RUNS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, F_OK) == 0;
}

int runs_read(const char *dir, runs_status_t *st, err_t *e)
{
    struct stat sb;
    memset(st, 0, sizeof *st);
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return err_set(e, SO_ERR_INPUT, "%s: no such run directory", dir);
    snprintf(st->dir, sizeof st->dir, "%s", dir);
    const char *slash = strrchr(dir, '/');
    snprintf(st->name, sizeof st->name, "%s", slash && slash[1] ? slash + 1 : dir);
    /* the lock first, then progress.cfg: a run writes its last progress.cfg
     * and then releases the lock, so a lock seen free means the progress read
     * after it is the run's last word (read the other way round, a run that
     * ended between the two reads looked stale: "running" and no lock) */
    int rc = run_lock_probe(dir, &st->lock, &st->lock_state, e);
    if (rc)
        return rc;
    err_t pe = {0};
    st->have_progress = runs_progress_read(dir, &st->s, &pe) == SO_OK;
    if (!st->have_progress && has_file(dir, run_file_name(RUN_FILE_PROGRESS)))
        snprintf(st->s.note, sizeof st->s.note, "%.*s", (int)sizeof st->s.note - 1,
                 pe.msg); /* why a progress.cfg there says nothing */
    st->have_checkpoint = has_file(dir, run_file_name(RUN_FILE_CHECKPOINT));
    run_state_t s = st->s.p.state;
    if (st->lock_state == RUN_LOCK_HELD || st->lock_state == RUN_LOCK_ELSEWHERE)
        st->state = RUNS_RUNNING;
    else if (st->lock_state != RUN_LOCK_FREE)
        st->state = RUNS_STALE;
    else if (!st->have_progress)
        st->state = RUNS_UNKNOWN;
    else /* no lock: the run ended; without its last word it was killed */
        st->state = s == RUN_FINISHED  ? RUNS_FINISHED
                    : s == RUN_STOPPED ? RUNS_STOPPED
                    : s == RUN_FAILED  ? RUNS_FAILED
                                       : RUNS_STALE;
    if (!st->have_progress && st->lock.started > 0)
        st->s.started = st->lock.started;
    else if (!st->have_progress)
        st->s.started = (long long)sb.st_mtime;
    return SO_OK;
}

/* ------------------------------------------------------------ the folder */

/* mkdir -p of path (0700 for what it makes). */
static int make_path(char *path, err_t *e)
{
    for (char *p = path + 1;; p++) {
        if (*p != '/' && *p)
            continue;
        char c = *p;
        *p = '\0';
        int bad = mkdir(path, 0700) != 0 && errno != EEXIST;
        int err = errno;
        *p = c;
        if (bad)
            return err_set(e, SO_ERR_INPUT, "the runs folder %s: %s", path, strerror(err));
        if (!c)
            return SO_OK;
    }
}

int runs_folder(const char *override, bool create, char *buf, size_t n, err_t *e)
{
    const char *env = getenv("SHOCKOPT_RUNS_DIR"), *xdg = getenv("XDG_STATE_HOME");
    const char *home = getenv("HOME");
    int k;
    if (override && override[0])
        k = snprintf(buf, n, "%s", override);
    else if (env && env[0])
        k = snprintf(buf, n, "%s", env);
    else if (xdg && xdg[0] == '/') /* the specification ignores a relative one */
        k = snprintf(buf, n, "%s/shockopt/runs", xdg);
    else if (home && home[0])
        k = snprintf(buf, n, "%s/.local/state/shockopt/runs", home);
    else
        return err_set(e, SO_ERR_INPUT, "no runs folder: HOME is not set (give --runs-dir DIR)");
    if (k < 0 || (size_t)k >= n)
        return err_set(e, SO_ERR_INPUT, "the runs folder's path is too long");
    return create ? make_path(buf, e) : SO_OK;
}

int runs_new_dir(const char *folder, const char *case_path, char *buf, size_t n, err_t *e)
{
    char base[128], stamp[32];
    const char *name = !case_path ? "built-in" : !strcmp(case_path, "-") ? "stdin" : case_path;
    const char *slash = strrchr(name, '/');
    snprintf(base, sizeof base, "%s", slash ? slash + 1 : name);
    size_t len = strlen(base);
    if (len > 4 && !strcmp(base + len - 4, ".cfg"))
        base[len - 4] = '\0';
    time_t now = time(NULL);
    struct tm tm;
    localtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
    for (int k = 1; k < 100; k++) {
        int w = k == 1 ? snprintf(buf, n, "%s/%s-%s", folder, base, stamp)
                       : snprintf(buf, n, "%s/%s-%s-%d", folder, base, stamp, k);
        if (w < 0 || (size_t)w >= n)
            return err_set(e, SO_ERR_INPUT, "%s: the run directory's path is too long", folder);
        if (mkdir(buf, 0755) == 0)
            return SO_OK;
        if (errno != EEXIST)
            return err_set(e, SO_ERR_INPUT, "%s: %s", buf, strerror(errno));
    }
    return err_set(e, SO_ERR_INPUT, "%s/%s-%s: 99 runs in one second", folder, base, stamp);
}

static bool same_dir(const char *a, const char *b)
{
    struct stat x, y;
    return stat(a, &x) == 0 && stat(b, &y) == 0 && x.st_ino == y.st_ino && x.st_dev == y.st_dev;
}

/* Whether folder holds dir (itself, or a link to it). */
static bool in_folder(const char *folder, const char *dir)
{
    char parent[RUNS_PATH_MAX], real[PATH_MAX];
    if (!realpath(dir, real))
        return false;
    char *slash = strrchr(real, '/');
    snprintf(parent, sizeof parent, "%.*s", slash ? (int)(slash - real) : 0, real);
    if (same_dir(parent, folder))
        return true;
    DIR *d = opendir(folder);
    const struct dirent *de;
    bool found = false;
    while (d && !found && (de = readdir(d))) {
        char path[RUNS_PATH_MAX + 256];
        snprintf(path, sizeof path, "%s/%s", folder, de->d_name);
        found = de->d_name[0] != '.' && same_dir(path, real);
    }
    if (d)
        closedir(d);
    return found;
}

int runs_register(const char *folder, const char *dir, err_t *e)
{
    char real[PATH_MAX], link[RUNS_PATH_MAX + 300];
    if (strlen(folder) >= RUNS_PATH_MAX)
        return err_set(e, SO_ERR_INPUT, "%.200s...: the path is too long", folder);
    if (!realpath(dir, real))
        return err_set(e, SO_ERR_INPUT, "%s: %s", dir, strerror(errno));
    if (in_folder(folder, real))
        return SO_OK;
    const char *slash = strrchr(real, '/');
    for (int k = 1; k < 100; k++) {
        if (k == 1)
            snprintf(link, sizeof link, "%.1023s/%.255s", folder, slash ? slash + 1 : real);
        else
            snprintf(link, sizeof link, "%.1023s/%.255s-%d", folder, slash ? slash + 1 : real, k);
        if (symlink(real, link) == 0)
            return SO_OK;
        if (errno != EEXIST)
            return err_set(e, SO_ERR_INPUT, "%s: %s", link, strerror(errno));
    }
    return err_set(e, SO_ERR_INPUT, "%s: too many runs of that name", link);
}

int runs_resolve(const char *folder, const char *name, char *buf, size_t n, err_t *e)
{
    struct stat sb;
    int k = stat(name, &sb) == 0 && S_ISDIR(sb.st_mode) ? snprintf(buf, n, "%s", name)
                                                        : snprintf(buf, n, "%s/%s", folder, name);
    if (k < 0 || (size_t)k >= n)
        return err_set(e, SO_ERR_INPUT, "%s: the path is too long", name);
    if (stat(buf, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return err_set(e, SO_ERR_INPUT, "%s: no such run directory (nor in %s)", name, folder);
    return SO_OK;
}

static int newest_first(const void *a, const void *b)
{
    const runs_status_t *x = a, *y = b;
    if (x->s.started != y->s.started)
        return x->s.started < y->s.started ? 1 : -1;
    return strcmp(y->name, x->name);
}

int runs_list(const char *folder, runs_status_t **out, int *n, err_t *e)
{
    *out = NULL;
    *n = 0;
    DIR *d = opendir(folder);
    if (!d)
        return errno == ENOENT ? SO_OK
                               : err_set(e, SO_ERR_INPUT, "%s: %s", folder, strerror(errno));
    const struct dirent *de;
    int cap = 0, rc = SO_OK;
    while (!rc && (de = readdir(d))) {
        char path[RUNS_PATH_MAX];
        if (de->d_name[0] == '.' ||
            snprintf(path, sizeof path, "%s/%s", folder, de->d_name) >= (int)sizeof path)
            continue;
        if (!has_file(path, run_file_name(RUN_FILE_PROGRESS)) && !has_file(path, RUN_LOCK_FILE) &&
            !has_file(path, run_file_name(RUN_FILE_LOG)))
            continue;
        if (*n == cap) {
            runs_status_t *g = realloc(*out, sizeof **out * (size_t)(cap = cap ? 2 * cap : 16));
            if (!g) {
                rc = err_set(e, SO_ERR_RUN, "out of memory listing %s", folder);
                break;
            }
            *out = g;
        }
        if (runs_read(path, &(*out)[*n], NULL) == SO_OK)
            ++*n;
    }
    closedir(d);
    if (rc) {
        free(*out);
        *out = NULL;
        *n = 0;
        return rc;
    }
    if (*n > 1) /* (qsort of NULL, 0 is undefined) */
        qsort(*out, (size_t)*n, sizeof **out, newest_first);
    return SO_OK;
}

int runs_count_running(const char *folder)
{
    runs_status_t *l;
    int n, k = 0;
    if (runs_list(folder, &l, &n, NULL))
        return 0;
    for (int i = 0; i < n; i++)
        k += l[i].state == RUNS_RUNNING;
    free(l);
    return k;
}

/* ------------------------------------------------------------ removal */

/* Whether name is one of the run's files (or a temporary one of them). */
static bool run_file(const char *dir, const char *name, const runs_status_t *st)
{
    for (int f = 0; f < RUN_NFILES; f++) {
        const char *r = run_file_name((run_file_t)f);
        size_t k = strlen(r);
        if (!strcmp(name, r) || (!strncmp(name, r, k) && !strncmp(name + k, ".tmp.", 5)))
            return true;
    }
    char path[PATH_MAX + 256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    /* the run's lock (stale), and the case it read when it keeps it (the TUI's) */
    return !strcmp(name, RUN_LOCK_FILE) || (st->s.case_path[0] && same_dir(path, st->s.case_path));
}

/* The folder's links to real (a run directory elsewhere) removed. */
static void unregister(const char *folder, const char *real)
{
    DIR *d = opendir(folder);
    const struct dirent *de;
    while (d && (de = readdir(d))) {
        char path[RUNS_PATH_MAX + 256];
        struct stat sb;
        snprintf(path, sizeof path, "%s/%s", folder, de->d_name);
        if (de->d_name[0] != '.' && lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode) &&
            (access(path, F_OK) != 0 || same_dir(path, real)))
            unlink(path);
    }
    if (d)
        closedir(d);
}

int runs_delete(const char *folder, const char *dir, int *kept, err_t *e)
{
    runs_status_t st;
    char real[PATH_MAX];
    *kept = 0;
    int rc = runs_read(dir, &st, e);
    if (rc)
        return rc;
    if (st.state == RUNS_RUNNING)
        return err_set(e, SO_ERR_INPUT, "%s is running: stop it first", dir);
    if (!realpath(dir, real))
        return err_set(e, SO_ERR_INPUT, "%s: %s", dir, strerror(errno));
    DIR *d = opendir(real);
    const struct dirent *de;
    while (d && !rc && (de = readdir(d))) {
        char path[PATH_MAX + 256];
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
            continue;
        snprintf(path, sizeof path, "%s/%s", real, de->d_name);
        if (!run_file(real, de->d_name, &st))
            ++*kept;
        else if (unlink(path) != 0)
            rc = err_set(e, SO_ERR_RUN, "%s: %s", path, strerror(errno));
    }
    if (d)
        closedir(d);
    if (!rc && !*kept && rmdir(real) != 0)
        rc = err_set(e, SO_ERR_RUN, "%s: %s", real, strerror(errno));
    if (!rc && !*kept && folder)
        unregister(folder, real);
    return rc;
}
