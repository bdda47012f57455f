/* Shared by the cmocka suites that run the shockopt binary (cli, cli2,
 * cli_plot): a scratch directory, "shockopt ARGS" through the shell with its
 * status, stdout and stderr captured.  Header-only for the test executables;
 * each includer gets its own dir/bin. */
#ifndef SHOCKOPT_CLI_HARNESS_H
#define SHOCKOPT_CLI_HARNESS_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[256];   /* the test directory, every command's cwd */
static const char *bin; /* SHOCKOPT_BIN */

typedef struct {
    int status;
    char *out, *err;
} run_t;

/* The whole file ("" when it cannot be read), malloc'd. */
static inline char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return strdup("");
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    size_t got = fread(s, 1, (size_t)n, f);
    s[got] = '\0';
    fclose(f);
    return s;
}

/* "shockopt ARGS" through the shell in the test directory (ARGS may go on
 * with pipes and redirections; stdin is /dev/null unless ARGS redirect it). */
static inline run_t run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline run_t run(const char *fmt, ...)
{
    char args[4096], cmd[8192], o[512], e[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(o, sizeof o, "%s/stdout", dir);
    snprintf(e, sizeof e, "%s/stderr", dir);
    snprintf(cmd, sizeof cmd, "cd %s && { %s %s ; } >%s 2>%s </dev/null", dir, bin, args, o, e);
    int st = system(cmd);
    run_t r = {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
    return r;
}

static inline void done(run_t *r)
{
    free(r->out);
    free(r->err);
}

/* A CSV after its '#' header lines (what made it: version, case, settings). */
static inline const char *body(const char *s)
{
    while (*s == '#') {
        const char *nl = strchr(s, '\n');
        s = nl ? nl + 1 : s + strlen(s);
    }
    return s;
}

/* bin from SHOCKOPT_BIN and a fresh /tmp/shockopt_NAME_XXXXXX; 0 or -1. */
static inline int harness_open(const char *name)
{
    bin = getenv("SHOCKOPT_BIN");
    if (!bin) {
        fprintf(stderr, "SHOCKOPT_BIN not set\n");
        return -1;
    }
    snprintf(dir, sizeof dir, "/tmp/shockopt_%s_XXXXXX", name);
    return mkdtemp(dir) ? 0 : -1;
}

static inline int harness_close(void)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

#endif
