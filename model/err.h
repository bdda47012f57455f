/* err — a status code plus a human-readable message, filled by the callee.
 *
 * Every fallible function in model/ and src/ returns an int status (SO_OK on
 * success) and, when an err_t is given, writes one message that names what
 * went wrong (file, line, key, allowed range where that applies). */
#ifndef SHOCKOPT_ERR_H
#define SHOCKOPT_ERR_H

#include <stddef.h>

enum {
    SO_OK = 0,
    SO_ERR_INPUT = 2, /* bad usage or bad input: exit status 2 */
    SO_ERR_RUN = 1,   /* a computation failed: exit status 1 */
};

typedef struct err {
    int code;
    char msg[1024];
} err_t;

/* Set e (may be NULL) to code with a printf-style message; returns code. */
int err_set(err_t *e, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Prefix the existing message with a printf-style context; returns e->code. */
int err_prefix(err_t *e, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

void err_clear(err_t *e);

#endif
