/* run_lock — one writer per run directory (run_lock.h). */
#include "run_lock.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

struct run_lock {
    int fd;
    char path[1024];
};

/* ------------------------------------------------------------ this process */

/* The first line of path (without its newline) into buf, or "". */
static void read_line(const char *path, char *buf, size_t n)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    if (!fgets(buf, (int)n, f))
        buf[0] = '\0';
    fclose(f);
    buf[strcspn(buf, "\n")] = '\0';
}

/* /proc/PID/stat's starttime (field 22: clock ticks after boot), 0 when
 * there is no such process, it is a zombie, or there is no /proc.  The fields after the command
 * name, which may hold blanks and parentheses, start after its last ')'. */
static unsigned long long proc_start(long pid)
{
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    read_line(path, buf, sizeof buf);
    const char *s = strrchr(buf, ')');
    if (!s)
        return 0;
    /* after ") ": state (field 3) ... starttime (field 22): skip 19 fields.
     * A zombie (Z, or X: dead) has ended, whatever its parent did not reap
     * (a detached run's parent may be a container's init that reaps none). */
    const char *p = s + 1;
    p += strspn(p, " ");
    if (*p == 'Z' || *p == 'X')
        return 0;
    for (int field = 3; field < 22 && *p; field++) {
        p += strspn(p, " ");
        p += strcspn(p, " ");
    }
    char *end;
    unsigned long long t = strtoull(p, &end, 10);
    return end > p ? t : 0;
}

static void this_host(char *buf, size_t n)
{
    if (gethostname(buf, n) != 0)
        snprintf(buf, n, "?");
    buf[n - 1] = '\0';
}

static void this_boot(char *buf, size_t n)
{
    read_line("/proc/sys/kernel/random/boot_id", buf, n);
}

/* ------------------------------------------------------------ the file */

static int lock_path(const char *dir, char *buf, size_t n, err_t *e)
{
    int k = snprintf(buf, n, "%s/%s", dir, RUN_LOCK_FILE);
    if (k < 0 || (size_t)k >= n)
        return err_set(e, SO_ERR_INPUT, "%.200s...: the run directory's path is too long", dir);
    return SO_OK;
}

/* The content of an open lock file into *i: 1 when it names a holder. */
static int parse(int fd, run_lock_info_t *i)
{
    char buf[1024];
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    memset(i, 0, sizeof *i);
    if (n <= 0)
        return 0;
    buf[n] = '\0';
    for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
        char key[32], val[256];
        if (sscanf(line, "%31s %255[^\n]", key, val) != 2)
            continue;
        if (!strcmp(key, "pid"))
            i->pid = strtol(val, NULL, 10);
        else if (!strcmp(key, "host"))
            snprintf(i->host, sizeof i->host, "%s", val);
        else if (!strcmp(key, "boot") && strcmp(val, "-"))
            snprintf(i->boot, sizeof i->boot, "%.63s", val);
        else if (!strcmp(key, "started"))
            i->started = strtoll(val, NULL, 10);
        else if (!strcmp(key, "proc_start"))
            i->proc_start = strtoull(val, NULL, 10);
        else if (!strcmp(key, "command"))
            snprintf(i->command, sizeof i->command, "%.31s", val);
    }
    return i->pid > 0 && i->host[0];
}

/* Whether the holder i runs, as seen from here. */
static run_lock_state_t judge(const run_lock_info_t *i)
{
    char host[256], boot[64];
    this_host(host, sizeof host);
    this_boot(boot, sizeof boot);
    if (strcmp(host, i->host))
        return RUN_LOCK_ELSEWHERE;
    if (boot[0] && i->boot[0] && strcmp(boot, i->boot))
        return RUN_LOCK_STALE_BOOT;
    unsigned long long t = proc_start(i->pid);
    if (t == 0 && proc_start((long)getpid()) == 0) /* no /proc: the pid alone */
        return kill((pid_t)i->pid, 0) == 0 || errno == EPERM ? RUN_LOCK_HELD : RUN_LOCK_STALE_GONE;
    return t != 0 && (i->proc_start == 0 || t == i->proc_start) ? RUN_LOCK_HELD
                                                                : RUN_LOCK_STALE_GONE;
}

void run_lock_describe(const run_lock_info_t *i, run_lock_state_t s, char *buf, size_t n)
{
    char when[64] = "?";
    time_t t = (time_t)i->started;
    struct tm tm;
    if (i->started > 0 && localtime_r(&t, &tm))
        strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", &tm);
    const char *why = s == RUN_LOCK_STALE_GONE   ? ": the process is gone"
                      : s == RUN_LOCK_STALE_BOOT ? ": before this host's last boot"
                      : s == RUN_LOCK_ELSEWHERE  ? " (another host)"
                                                 : "";
    if (i->pid > 0)
        snprintf(buf, n, "%s pid %ld on host %s, started %s%s", i->command[0] ? i->command : "run",
                 i->pid, i->host, when, why);
    else
        snprintf(buf, n, "a lock naming no process%s", why);
}

/* Our lock's content. */
static int write_info(int fd, const char *command)
{
    char host[256], boot[64], buf[1024];
    this_host(host, sizeof host);
    this_boot(boot, sizeof boot);
    long pid = (long)getpid();
    int n = snprintf(buf, sizeof buf,
                     "pid %ld\nhost %s\nboot %s\nstarted %lld\nproc_start %llu\ncommand %s\n", pid,
                     host, boot[0] ? boot : "-", (long long)time(NULL), proc_start(pid), command);
    if (n < 0 || (size_t)n >= sizeof buf || ftruncate(fd, 0) != 0 ||
        pwrite(fd, buf, (size_t)n, 0) != (ssize_t)n || fsync(fd) != 0)
        return -1;
    return 0;
}

/* The refusal of a directory whose lock another process holds. */
static int refuse(const char *dir, const run_lock_info_t *i, run_lock_state_t s, err_t *e)
{
    char who[512];
    run_lock_describe(i, s, who, sizeof who);
    if (s == RUN_LOCK_ELSEWHERE)
        return err_set(e, SO_ERR_INPUT,
                       "%s is taken by %s (%s/%s): this host cannot tell whether it still runs; "
                       "if it does not, remove %s/%s",
                       dir, who, dir, RUN_LOCK_FILE, dir, RUN_LOCK_FILE);
    return err_set(e, SO_ERR_INPUT,
                   "%s is in use by %s (%s/%s): one run writes there at a time; wait for it "
                   "(shockopt runs wait %s) or stop it (shockopt runs stop %s)",
                   dir, who, dir, RUN_LOCK_FILE, dir, dir);
}

/* One attempt; *again: the file was replaced under us, try again. */
static int try_take(run_lock_t *l, const char *dir, const char *command, run_lock_info_t *stale,
                    run_lock_state_t *stale_state, bool *again, err_t *e)
{
    run_lock_info_t old;
    struct stat a, b;
    l->fd = open(l->path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (l->fd < 0)
        return err_set(e, SO_ERR_INPUT, "%s: %s", l->path, strerror(errno));
    if (flock(l->fd, LOCK_EX | LOCK_NB) != 0) {
        int err = errno;
        bool named = parse(l->fd, &old);
        close(l->fd);
        l->fd = -1;
        if (err != EWOULDBLOCK)
            return err_set(e, SO_ERR_INPUT, "%s: flock: %s", l->path, strerror(err));
        if (!named) /* the holder is writing its content */
            memset(&old, 0, sizeof old);
        return refuse(dir, &old, RUN_LOCK_HELD, e);
    }
    if (fstat(l->fd, &a) != 0 || stat(l->path, &b) != 0 || a.st_ino != b.st_ino ||
        a.st_dev != b.st_dev) { /* its holder removed it after our open */
        close(l->fd);
        l->fd = -1;
        *again = true;
        return SO_OK;
    }
    if (parse(l->fd, &old)) { /* no one holds it: the holder died */
        run_lock_state_t s = judge(&old);
        if (s == RUN_LOCK_ELSEWHERE) {
            close(l->fd);
            l->fd = -1;
            return refuse(dir, &old, s, e);
        }
        if (stale)
            *stale = old;
        if (stale_state)
            *stale_state = s == RUN_LOCK_STALE_BOOT ? s : RUN_LOCK_STALE_GONE;
    }
    if (write_info(l->fd, command)) {
        int err = errno;
        close(l->fd);
        l->fd = -1;
        unlink(l->path);
        return err_set(e, SO_ERR_INPUT, "%s: writing the lock: %s", l->path, strerror(err));
    }
    return SO_OK;
}

int run_lock_take(const char *dir, const char *command, run_lock_t **out, run_lock_info_t *stale,
                  run_lock_state_t *stale_state, err_t *e)
{
    *out = NULL;
    if (stale)
        memset(stale, 0, sizeof *stale);
    if (stale_state)
        *stale_state = RUN_LOCK_FREE;
    run_lock_t *l = calloc(1, sizeof *l);
    if (!l)
        return err_set(e, SO_ERR_RUN, "out of memory");
    l->fd = -1;
    int rc = lock_path(dir, l->path, sizeof l->path, e);
    bool again = true;
    for (int tries = 0; !rc && again; tries++) {
        again = false;
        rc = try_take(l, dir, command, stale, stale_state, &again, e);
        if (!rc && again && tries == 10)
            rc = err_set(e, SO_ERR_INPUT, "%s: replaced again and again while taking it", l->path);
    }
    if (rc) {
        free(l);
        return rc;
    }
    *out = l;
    return SO_OK;
}

void run_lock_release(run_lock_t *l)
{
    if (!l)
        return;
    struct stat a, b;
    /* ours still (a resume of another process never replaces a held lock) */
    if (fstat(l->fd, &a) == 0 && stat(l->path, &b) == 0 && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev)
        unlink(l->path);
    close(l->fd); /* the flock goes with the last descriptor */
    free(l);
}

int run_lock_probe(const char *dir, run_lock_info_t *info, run_lock_state_t *state, err_t *e)
{
    char path[1024];
    memset(info, 0, sizeof *info);
    *state = RUN_LOCK_FREE;
    int rc = lock_path(dir, path, sizeof path, e);
    if (rc)
        return rc;
    /* not blocking: a FIFO there would hold a reader (runs list, the TUI) */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return errno == ENOENT ? SO_OK : err_set(e, SO_ERR_INPUT, "%s: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        close(fd);
        return err_set(e, SO_ERR_INPUT, "%s: not a regular file", path);
    }
    if (parse(fd, info)) {
        *state = judge(info);
    } else if (flock(fd, LOCK_SH | LOCK_NB) == 0) { /* empty and no holder: a creator died */
        *state = RUN_LOCK_STALE_GONE;
    } else {
        *state = RUN_LOCK_HELD; /* its holder is writing it */
    }
    close(fd);
    return SO_OK;
}

int run_lock_signal(const char *dir, int sig, run_lock_info_t *info, err_t *e)
{
    run_lock_state_t st;
    int rc = run_lock_probe(dir, info, &st, e);
    if (rc)
        return rc;
    if (st == RUN_LOCK_ELSEWHERE)
        return err_set(e, SO_ERR_INPUT, "%s runs on host %s: stop it there", dir, info->host);
    if (st != RUN_LOCK_HELD || info->pid <= 0) {
        char who[512] = "no run.lock";
        if (st != RUN_LOCK_FREE)
            run_lock_describe(info, st, who, sizeof who);
        return err_set(e, SO_ERR_INPUT, "%s is not running (%s)", dir, who);
    }
    /* The file alone may name any process (a holder that died and whose pid
     * came back with the same start time is not the only way: a copied or
     * hand-made file); only the flock says that the run holds it.  A shared
     * try-lock that succeeds means no one holds the exclusive one. */
    char path[1024];
    if ((rc = lock_path(dir, path, sizeof path, e)))
        return rc;
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return err_set(e, SO_ERR_INPUT, "%s is not running (%s: %s)", dir, path, strerror(errno));
    run_lock_info_t again;
    bool held = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    bool same = parse(fd, &again) && again.pid == info->pid;
    close(fd); /* drops the shared lock taken when no one held it */
    if (!held)
        return err_set(e, SO_ERR_INPUT,
                       "%s is not running (%s names pid %ld, but no process holds its lock: "
                       "stale; nothing signalled)",
                       dir, path, info->pid);
    if (!same)
        return err_set(e, SO_ERR_INPUT, "%s: %s changed while it was read: try again", dir, path);
    if (kill((pid_t)info->pid, sig) != 0)
        return err_set(e, SO_ERR_RUN, "%s: pid %ld: %s", dir, info->pid, strerror(errno));
    return SO_OK;
}
