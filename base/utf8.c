/* utf8 — UTF-8 characters (utf8.h). */
#include "utf8.h"

size_t utf8_valid(const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    size_t n = u[0] < 0x80   ? 1
               : u[0] < 0xC2 ? 0
               : u[0] < 0xE0 ? 2
               : u[0] < 0xF0 ? 3
               : u[0] < 0xF5 ? 4
                             : 0;
    /* the second byte's range (Unicode's table 3-7) rules out the overlong
     * forms, the surrogates and what lies past U+10FFFF; a NUL (or any byte
     * outside 80..BF) ends a sequence cut short, so nothing past it is read */
    unsigned lo = u[0] == 0xE0 ? 0xA0 : u[0] == 0xF0 ? 0x90 : 0x80;
    unsigned hi = u[0] == 0xED ? 0x9F : u[0] == 0xF4 ? 0x8F : 0xBF;
    for (size_t i = 1; i < n; i++)
        if (u[i] < (i == 1 ? lo : 0x80) || u[i] > (i == 1 ? hi : 0xBF))
            return 0;
    return n;
}

size_t utf8_len(const char *s)
{
    size_t n = utf8_valid(s);
    return n ? n : 1;
}
