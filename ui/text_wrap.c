/* text_wrap — lines of at most a width, broken at spaces (text_wrap.h). */
#include "text_wrap.h"

#include <string.h>

#include "utf8.h"

int text_wrap_cols(const char *s, size_t n)
{
    int cols = 0;
    for (size_t at = 0; at < n && s[at]; at += utf8_len(s + at))
        cols++;
    return cols;
}

size_t text_wrap_bytes(const char *s, int cols)
{
    size_t at = 0;
    for (int c = 0; c < cols && s[at]; c++)
        at += utf8_len(s + at);
    return at;
}

/* The line starting at s: its length in bytes (no trailing spaces) and the
 * start of the next one (*next; spaces at a break are skipped). */
static size_t one_line(const char *s, int width, const char **next)
{
    size_t at = 0, brk = 0;
    int cols = 0;
    while (s[at] && s[at] != '\n' && cols < width) {
        if (s[at] == ' ')
            brk = at; /* the last space that fits */
        at += utf8_len(s + at);
        cols++;
    }
    size_t len = at;
    if (s[at] == '\n') {
        *next = s + at + 1;
    } else if (!s[at] || s[at] == ' ' || brk == 0) {
        *next = s + at; /* the end, a break at a space, or a word too long: cut inside it */
    } else {
        len = brk;
        *next = s + brk;
    }
    while (len > 0 && s[len - 1] == ' ')
        len--;
    while (**next == ' ')
        (*next)++;
    return len;
}

bool text_wrap_line(const char *s, int width, int k, size_t *off, size_t *len)
{
    if (width < 1)
        width = 1;
    const char *p = s, *next;
    for (int i = 0;; i++) {
        size_t n = one_line(p, width, &next);
        if (i == k) {
            *off = (size_t)(p - s);
            *len = n;
            return true;
        }
        if (!*next)
            return false;
        p = next;
    }
}

int text_wrap_count(const char *s, int width)
{
    int n = 1;
    size_t off, len;
    while (text_wrap_line(s, width, n, &off, &len))
        n++;
    return n;
}

int text_wrap_rows(int n, text_wrap_item_fn text, const void *ctx, int width)
{
    int rows = 0;
    for (int i = 0; i < n; i++) {
        int w = width;
        const char *t = text(ctx, i, &w);
        rows += text_wrap_count(t, w);
    }
    return rows;
}

bool text_wrap_row(int n, text_wrap_item_fn text, const void *ctx, int width, int r, int *item,
                   int *line)
{
    for (int i = 0; i < n && r >= 0; i++) {
        int w = width;
        const char *t = text(ctx, i, &w);
        int k = text_wrap_count(t, w);
        if (r < k) {
            *item = i;
            *line = r;
            return true;
        }
        r -= k;
    }
    return false;
}
