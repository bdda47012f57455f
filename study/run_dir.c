/* run_dir — a run directory's files and how a run takes it (run_dir.h). */
#include "run_dir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdbool.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"

static const char *const file_names[RUN_NFILES] = {
    "pareto.csv", "evaluations.csv", "result.cfg", "checkpoint.cfg", "run.log", "progress.cfg"};

const char *run_file_name(run_file_t f)
{
    return f >= RUN_FILE_PARETO && f < RUN_NFILES ? file_names[f] : "?";
}

int run_dir_path(const char *dir, run_file_t f, char *buf, size_t len, err_t *e)
{
    int n = snprintf(buf, len, "%s/%s", dir, run_file_name(f));
    if (n < 0 || (size_t)n >= len)
        return err_set(e, SO_ERR_INPUT, "%.200s...: the run directory's path is too long", dir);
    return SO_OK;
}

/* Whether dir/name is the file path names (both exist). */
static bool same_file(const char *dir, const char *name, const char *path)
{
    char a[PATH_MAX + 256];
    struct stat x, y;
    snprintf(a, sizeof a, "%s/%s", dir, name);
    return path && stat(a, &x) == 0 && stat(path, &y) == 0 && x.st_ino == y.st_ino &&
           x.st_dev == y.st_dev;
}

/* A directory that already holds files is an earlier run's (*used): a new
 * run into it is refused unless forced.  Neither the run's own lock nor the
 * case it reads (keep) counts.  Nothing is removed here: a forced run removes
 * the earlier files once its set-up has succeeded (run_dir_clear), so a run
 * that cannot start leaves them as they were. */
static int check_reuse(const char *dir, int force, const char *keep, bool *used, err_t *e)
{
    DIR *d = opendir(dir);
    const struct dirent *de;
    *used = false;
    while (d && !*used && (de = readdir(d)))
        *used = strcmp(de->d_name, ".") && strcmp(de->d_name, "..") &&
                strcmp(de->d_name, RUN_LOCK_FILE) && !same_file(dir, de->d_name, keep);
    if (d)
        closedir(d);
    if (*used && !force)
        return err_set(e, SO_ERR_INPUT,
                       "%s is not empty (an earlier run's results?): choose another --out, "
                       "continue that run with --resume %s, or replace its results with --force",
                       dir, dir);
    return SO_OK;
}

int run_dir_clear(const char *dir, err_t *e)
{
    for (int f = 0; f < RUN_NFILES; f++) {
        char path[1024];
        int rc = run_dir_path(dir, (run_file_t)f, path, sizeof path, e);
        if (rc)
            return rc;
        if (unlink(path) && errno != ENOENT)
            return err_set(e, SO_ERR_INPUT, "--force: cannot remove %s: %s", path, strerror(errno));
    }
    return SO_OK;
}

/* The directory made (or, to resume, found) and proved writable. */
static int make_dir(const char *dir, run_dir_mode_t mode, err_t *e)
{
    struct stat st;
    if (!dir[0]) /* it said ": cannot create the output directory" (eval's -o '': an empty name) */
        return err_set(e, SO_ERR_INPUT, "--out '': an empty directory name");
    if (mode == RUN_DIR_RESUME) {
        if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
            return err_set(e, SO_ERR_INPUT, "--resume %s: %s (nothing to resume)", dir,
                           stat(dir, &st) != 0 ? strerror(errno) : "not a directory");
    } else if (mkdir(dir, 0755) && errno != EEXIST) {
        return err_set(e, SO_ERR_INPUT, "%s: cannot create the output directory: %s", dir,
                       strerror(errno));
    }
    err_t w = {0};
    if (atomic_file_check_dir(dir, &w))
        return err_set(e, SO_ERR_INPUT, "cannot write %s/%s: %s", dir,
                       run_file_name(RUN_FILE_PARETO), w.msg);
    return SO_OK;
}

int run_dir_prepare(const char *dir, run_dir_mode_t mode, err_t *e)
{
    bool used;
    int rc = make_dir(dir, mode, e);
    if (rc || mode == RUN_DIR_RESUME)
        return rc;
    rc = check_reuse(dir, mode == RUN_DIR_FORCE, NULL, &used, e);
    return !rc && used ? run_dir_clear(dir, e) : rc;
}

int run_dir_take(const char *dir, run_dir_mode_t mode, const char *case_path, const char *command,
                 run_lock_t **lock, run_lock_info_t *stale, run_lock_state_t *stale_state,
                 bool *replaces, err_t *e)
{
    *lock = NULL;
    *replaces = false;
    int rc = make_dir(dir, mode, e);
    if (!rc)
        rc = run_lock_take(dir, command, lock, stale, stale_state, e);
    if (!rc && mode != RUN_DIR_RESUME)
        rc = check_reuse(dir, mode == RUN_DIR_FORCE, case_path, replaces, e);
    if (rc) {
        run_lock_release(*lock);
        *lock = NULL;
    }
    return rc;
}

int run_dir_open_log(const char *dir, run_dir_mode_t mode, FILE **log, err_t *e)
{
    char path[1024];
    int rc = run_dir_path(dir, RUN_FILE_LOG, path, sizeof path, e);
    if (rc)
        return rc;
    int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (mode == RUN_DIR_RESUME ? 0 : O_TRUNC);
    int fd = open(path, flags, 0644);
    *log = fd >= 0 ? fdopen(fd, "a") : NULL;
    if (!*log) {
        int err = errno;
        if (fd >= 0)
            close(fd);
        return err_set(e, SO_ERR_INPUT, "%s: %s", path, strerror(err));
    }
    setvbuf(*log, NULL, _IOLBF, 0);
    return SO_OK;
}

int run_dir_write_results(const char *dir, const dp_results_t *r, const char *note, err_t *e)
{
    /* no front, no result.cfg: an earlier front's (a short-record front the
     * long-record refine left empty) would pass for this one's.  Removed
     * first, so that pareto.csv's directory fsync makes it lasting. */
    char path[1024];
    if (r->n == 0) {
        if (run_dir_path(dir, RUN_FILE_RESULT, path, sizeof path, e))
            return SO_ERR_RUN;
        if (unlink(path) && errno != ENOENT)
            return err_set(e, SO_ERR_RUN, "%s: cannot remove the earlier front's case: %s", path,
                           strerror(errno));
    }
    if (dp_write_atomic(dir, run_file_name(RUN_FILE_PARETO), dp_write_pareto, r, e) ||
        (r->memo &&
         dp_write_atomic(dir, run_file_name(RUN_FILE_EVALUATIONS), dp_write_evaluations, r, e)))
        return SO_ERR_RUN;
    if (r->n > 0 && dp_write_result_case(dir, r, note, e))
        return SO_ERR_RUN;
    return SO_OK;
}

int run_dir_save_front(const char *prefix, const dp_results_t *r, const char *note, char *dir,
                       size_t len, err_t *e)
{
    char stamp[32];
    time_t now = time(NULL);
    struct tm tm;
    localtime_r(&now, &tm);
    strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
    int n = snprintf(dir, len, "%s-%s", prefix, stamp);
    for (int k = 2; n >= 0 && (size_t)n + 4 <= len && mkdir(dir, 0777) != 0; k++) {
        if (errno != EEXIST || k > 99)
            return err_set(e, SO_ERR_RUN, "%s: %s", dir, strerror(errno));
        snprintf(dir, len, "%s-%s-%d", prefix, stamp, k);
    }
    if (n < 0 || (size_t)n + 4 > len)
        return err_set(e, SO_ERR_INPUT, "%.200s...: the directory's name is too long", prefix);
    if (dp_write_atomic(dir, run_file_name(RUN_FILE_PARETO), dp_write_pareto, r, e) ||
        (r->n > 0 && dp_write_result_case(dir, r, note, e)))
        return SO_ERR_RUN;
    return SO_OK;
}
