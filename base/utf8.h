/* utf8 — the one rule for UTF-8 characters in text the program draws,
 * counts or writes (text plots, wrapped lines, pictures, the HTML report). */
#ifndef SHOCKOPT_UTF8_H
#define SHOCKOPT_UTF8_H

#include <stddef.h>

/* U+FFFD, the replacement character: what a byte that begins no UTF-8
 * character becomes where the output must be valid UTF-8. */
#define UTF8_REPLACEMENT "\xEF\xBF\xBD"

/* The bytes (1-4) of the valid UTF-8 character s begins (RFC 3629: no
 * overlong form, no surrogate, nothing past U+10FFFF), 0 when it begins
 * none; *s is not NUL. */
size_t utf8_valid(const char *s);

/* The bytes of the character s begins, a byte that begins none standing
 * alone (1): the step through text that may hold stray bytes. */
size_t utf8_len(const char *s);

#endif
