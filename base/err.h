/* err — the one error type of every layer: a status code plus a message, and
 * where the error comes from a file, the file, line and key it points at.
 *
 * Every fallible function in base/, model/, opt/, study/ and src/ returns an
 * int status (SO_OK on success) and, when an err_t is given, writes one
 * message that names what went wrong (file, line, key, allowed range where
 * that applies). */
#ifndef SHOCKOPT_ERR_H
#define SHOCKOPT_ERR_H

#include <stddef.h>

enum {
    SO_OK = 0,
    SO_ERR_INPUT = 2, /* bad usage or bad input: exit status 2 */
    SO_ERR_RUN = 1,   /* a computation or a write failed: exit status 1 */
};

typedef struct err {
    int code;
    char msg[1024]; /* complete, printable: "FILE:LINE: KEY: problem (allowed ...)" */
    /* Location, filled by err_set_at (empty / 0 otherwise): for editors that
     * jump to the line, and for tests that check where an error points. */
    char file[256];
    int line;
    char key[128];
} err_t;

#if defined(__GNUC__)
#define ERR_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define ERR_PRINTF(f, a)
#endif

/* Set e (may be NULL) to code with a printf-style message; returns code. */
int err_set(err_t *e, int code, const char *fmt, ...) ERR_PRINTF(3, 4);

/* The same for an error at a place in a file: the message becomes
 * "FILE:LINE: KEY: text" (":LINE" left out when line <= 0, "KEY: " when key
 * is NULL or empty) and the location fields are filled. */
int err_set_at(err_t *e, int code, const char *file, int line, const char *key, const char *fmt,
               ...) ERR_PRINTF(6, 7);

/* Prefix the existing message with a printf-style context; returns e->code. */
int err_prefix(err_t *e, const char *fmt, ...) ERR_PRINTF(2, 3);

void err_clear(err_t *e);

#endif
