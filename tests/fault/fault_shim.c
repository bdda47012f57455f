/* fault_shim — an LD_PRELOAD library for the tests (never installed): the
 * N-th call of one kind (an allocation, a write, an fsync, a rename, a
 * thread start) of a whole command fails, once, as the real failure would.
 * tests/fault/fault_sweep.py runs a command with N = 1, 2, 3, ... and checks
 * how each run ends.
 *
 * Environment (each kind counted on its own; several may be armed):
 *   SHOCKOPT_FAULT_MALLOC=N    the N-th call (from 1, counted from the
 *                              library's start) of malloc, calloc, realloc,
 *                              strdup and strndup together: NULL, ENOMEM
 *   SHOCKOPT_FAULT_WRITE=N     of write(2) to any descriptor but 2, fflush and
 *                              fclose of a stream with output buffered for
 *                              a file but stderr (fflush(NULL) too): -1 / EOF,
 *                              ENOSPC, and that descriptor stays full (its
 *                              later writes fail, its stream's buffer is lost
 *                              at fclose, which still closes).  stdio's own writes from
 *                              fprintf call glibc's internal write, past the
 *                              PLT: a stream's write is seen at its flush
 *   SHOCKOPT_FAULT_FSYNC=N     of fsync and fdatasync: -1, EIO
 *   SHOCKOPT_FAULT_RENAME=N    of rename, renameat, renameat2: -1, EIO
 *   SHOCKOPT_FAULT_PTHREAD_CREATE=N  of pthread_create: EAGAIN
 *   0 or unset: count only
 *   SHOCKOPT_FAULT_PERSIST=1   every call from the N-th on fails
 *   SHOCKOPT_FAULT_KILL=1      the N-th call is not made: the process dies of
 *                              SIGKILL there (what kill -9 or a power cut at
 *                              that point leaves: fault_sweep.py --kill)
 *   SHOCKOPT_FAULT_REPORT=PATH append to PATH: "fired KIND N" and the stack of
 *                              the failed call; "signal S" and the stack on a
 *                              fatal signal; "calls KIND C fired F" at exit
 *   SHOCKOPT_FAULT_TRACE=1     also "call KIND N" and the stack of every call
 *                              (a map of the fault points: where each N lands);
 *                              =KIND: of that kind alone
 *
 * posix_memalign, aligned_alloc and reallocarray are not counted (FFTW
 * allocates its buffers with the first): a row more when a test needs them.
 * The real allocators are glibc's __libc_malloc family (no dlsym, which
 * allocates itself); write, fsync and rename are made as system calls;
 * fflush, fclose and pthread_create are found with dlsym(RTLD_NEXT) in the
 * constructor (its allocations not counted).  Calls made by the shim while
 * it reports (the first backtrace loads libgcc_s) are not counted.  The
 * counting is that of fault.c, which the link-time wrapper of the unit tests
 * shares; a new kind is a row there and an interposer here that calls
 * fail_call(). */
#define _GNU_SOURCE
#include <errno.h>
#include <dlfcn.h>
#include <execinfo.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "fault.h"

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t n);

/* initial-exec: a preloaded library's TLS is static, and no __tls_get_addr
 * (which may allocate) runs inside malloc */
static __thread int busy __attribute__((tls_model("initial-exec")));
static volatile sig_atomic_t ready; /* the constructor ran: count from here */
static char report[4096];           /* SHOCKOPT_FAULT_REPORT, or "" */
static int trace[FAULT_KINDS];      /* SHOCKOPT_FAULT_TRACE */
static int kill_at_fault;           /* SHOCKOPT_FAULT_KILL */

static void put(int fd, const char *s)
{
    size_t n = strlen(s);
    while (n > 0) {
        ssize_t w = syscall(SYS_write, fd, s, n); /* not counted */
        if (w <= 0)
            return;
        s += w;
        n -= (size_t)w;
    }
}

/* A line and the current stack to the report (async-signal-safe but for
 * backtrace's first call, made in the constructor). */
static void report_stack(const char *line)
{
    if (!report[0])
        return;
    int fd = open(report, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        return;
    void *frame[64];
    int n = backtrace(frame, 64);
    put(fd, line);
    backtrace_symbols_fd(frame, n, fd);
    close(fd);
}

/* Count a call of kind k; 1 (errno err) when it is to fail. */
static int fail_call(fault_kind_t k, int err)
{
    if (!ready || busy)
        return 0;
    int fail = fault_fail(k);
    if (!fail && !trace[k])
        return 0;
    busy = 1;
    char line[64];
    snprintf(line, sizeof line, "%s %s %ld\n", fail ? "fired" : "call", fault_kind_name(k),
             fault_calls(k));
    report_stack(line);
    if (fail && kill_at_fault) /* the report is written: its stack names the point */
        syscall(SYS_kill, getpid(), SIGKILL);
    busy = 0;
    if (fail)
        errno = err;
    return fail;
}

static int fail_alloc(void)
{
    return fail_call(FAULT_MALLOC, ENOMEM);
}

void *malloc(size_t n)
{
    return fail_alloc() ? NULL : __libc_malloc(n);
}

void *calloc(size_t n, size_t size)
{
    return fail_alloc() ? NULL : __libc_calloc(n, size);
}

void *realloc(void *p, size_t n)
{
    return fail_alloc() ? NULL : __libc_realloc(p, n);
}

char *strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = fail_alloc() ? NULL : __libc_malloc(n);
    return d ? memcpy(d, s, n) : NULL;
}

char *strndup(const char *s, size_t max)
{
    size_t n = strnlen(s, max);
    char *d = fail_alloc() ? NULL : __libc_malloc(n + 1);
    if (!d)
        return NULL;
    memcpy(d, s, n);
    d[n] = '\0';
    return d;
}

/* ---- writes, fsync, rename, thread starts */

static int (*real_fflush)(FILE *);
static int (*real_fclose)(FILE *);
static int (*real_pthread_create)(pthread_t *, const pthread_attr_t *, void *(*)(void *), void *);

/* The definition a call would reach without the shim: the first in the
 * global scope unless that is the shim's own (then the next), so a
 * sanitizer's interceptor loaded before the shim stays in the chain. */
static void *real(const char *name, void *own)
{
    void *f = dlsym(RTLD_DEFAULT, name);
    return f && f != own ? f : dlsym(RTLD_NEXT, name);
}

static void find_real(void)
{
    int was = busy;
    busy = 1; /* dlsym may allocate */
    if (!real_fflush)
        *(void **)&real_fflush = real("fflush", __extension__(void *) fflush);
    if (!real_fclose)
        *(void **)&real_fclose = real("fclose", __extension__(void *) fclose);
    if (!real_pthread_create)
        *(void **)&real_pthread_create =
            real("pthread_create", __extension__(void *) pthread_create);
    busy = was;
}

/* A descriptor a write fault fired on stays full, as a full disk does: its
 * later writes and flushes fail too, and what its stream still buffers is
 * lost at the close (the file keeps what reached it before).  Up to 64 at a
 * time; the close of the descriptor's stream forgets it. */
static _Atomic int full[64];

static int is_full(int fd)
{
    for (int i = 0; fd >= 0 && i < 64; i++)
        if (full[i] == fd + 1)
            return 1;
    return 0;
}

static void set_full(int fd, int on)
{
    for (int i = 0; fd >= 0 && i < 64; i++) {
        int want = on ? 0 : fd + 1;
        if (atomic_compare_exchange_strong(&full[i], &want, on ? fd + 1 : 0))
            return;
    }
}

ssize_t write(int fd, const void *buf, size_t n)
{
    if (fd != STDERR_FILENO && (is_full(fd) || fail_call(FAULT_WRITE, ENOSPC))) {
        set_full(fd, 1);
        errno = ENOSPC;
        return -1;
    }
    return syscall(SYS_write, fd, buf, n);
}

/* A stream with bytes on their way to a file: not stderr, not one in memory
 * (fmemopen, fopencookie: no descriptor, and no ENOSPC), not a read-only
 * one, not one with nothing buffered (its flush writes nothing, and cannot
 * fail so).  fflush(NULL) counts. */
static int to_file(FILE *f)
{
    return !f || (f != stderr && fileno(f) >= 0 && __fwritable(f) && __fpending(f) > 0);
}

int fflush(FILE *f)
{
    if (!real_fflush)
        find_real();
    if (f && f != stderr && is_full(fileno(f))) {
        errno = ENOSPC;
        return EOF;
    }
    if (to_file(f) && fail_call(FAULT_WRITE, ENOSPC)) {
        if (f)
            set_full(fileno(f), 1);
        return EOF;
    }
    return real_fflush(f);
}

int fclose(FILE *f)
{
    if (!real_fclose)
        find_real();
    int fd = fileno(f);
    int fail = f != stderr && (is_full(fd) || (to_file(f) && fail_call(FAULT_WRITE, ENOSPC)));
    if (fail) {
        __fpurge(f); /* the buffered bytes never reach the file */
        set_full(fd, 0);
    }
    int rc = real_fclose(f);
    if (fail)
        errno = ENOSPC;
    return fail ? EOF : rc;
}

int close(int fd) /* a descriptor number used again is another file */
{
    if (is_full(fd))
        set_full(fd, 0);
    return (int)syscall(SYS_close, fd);
}

int fsync(int fd)
{
    return fail_call(FAULT_FSYNC, EIO) ? -1 : (int)syscall(SYS_fsync, fd);
}

int fdatasync(int fd)
{
    return fail_call(FAULT_FSYNC, EIO) ? -1 : (int)syscall(SYS_fdatasync, fd);
}

int rename(const char *from, const char *to)
{
    return fail_call(FAULT_RENAME, EIO) ? -1 : (int)syscall(SYS_rename, from, to);
}

int renameat(int fd1, const char *from, int fd2, const char *to)
{
    return fail_call(FAULT_RENAME, EIO) ? -1 : (int)syscall(SYS_renameat, fd1, from, fd2, to);
}

int renameat2(int fd1, const char *from, int fd2, const char *to, unsigned flags)
{
    return fail_call(FAULT_RENAME, EIO) ? -1
                                        : (int)syscall(SYS_renameat2, fd1, from, fd2, to, flags);
}

int pthread_create(pthread_t *t, const pthread_attr_t *a, void *(*fn)(void *), void *arg)
{
    if (!real_pthread_create)
        find_real();
    int saved = errno;
    if (fail_call(FAULT_THREAD, EAGAIN)) {
        errno = saved;
        return EAGAIN;
    }
    return real_pthread_create(t, a, fn, arg);
}

static void on_fatal(int sig)
{
    char line[32];
    snprintf(line, sizeof line, "signal %d\n", sig);
    busy = 1;
    report_stack(line);
    signal(sig, SIG_DFL);
    raise(sig);
}

__attribute__((constructor)) static void fault_shim_start(void)
{
    find_real();
    const char *r = getenv("SHOCKOPT_FAULT_REPORT");
    if (r && strlen(r) < sizeof report)
        strcpy(report, r);
    const char *t = getenv("SHOCKOPT_FAULT_TRACE");
    for (int k = 0; t && k < FAULT_KINDS; k++) /* "1": every kind, or one kind's name */
        trace[k] = !strcmp(t, "1") || !strcmp(t, fault_kind_name((fault_kind_t)k));
    if (report[0]) {
        void *frame[4];
        busy = 1;
        backtrace(frame, 4); /* loads libgcc_s now, not inside a failing malloc */
        busy = 0;
        static const int fatal[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
        for (size_t i = 0; i < sizeof fatal / sizeof fatal[0]; i++)
            signal(fatal[i], on_fatal);
    }
    for (int k = 0; k < FAULT_KINDS; k++) {
        const char *v = getenv(fault_kind_env((fault_kind_t)k));
        fault_arm((fault_kind_t)k, v ? atol(v) : 0, 0);
    }
    const char *kl = getenv("SHOCKOPT_FAULT_KILL");
    kill_at_fault = kl && atoi(kl) > 0;
    const char *p = getenv("SHOCKOPT_FAULT_PERSIST");
    if (p && atoi(p) > 0)
        for (int k = 0; k < FAULT_KINDS; k++) {
            const char *v = getenv(fault_kind_env((fault_kind_t)k));
            fault_arm((fault_kind_t)k, v ? atol(v) : 0, 1);
        }
    ready = 1;
}

__attribute__((destructor)) static void fault_shim_end(void)
{
    if (!report[0])
        return;
    int fd = open(report, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        return;
    for (int k = 0; k < FAULT_KINDS; k++) {
        char line[96];
        snprintf(line, sizeof line, "calls %s %ld fired %ld\n", fault_kind_name((fault_kind_t)k),
                 fault_calls((fault_kind_t)k), fault_fired((fault_kind_t)k));
        put(fd, line);
    }
    close(fd);
}
