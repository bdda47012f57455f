#include "err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static void clear_location(err_t *e)
{
    e->file[0] = e->key[0] = '\0';
    e->line = 0;
}

int err_set(err_t *e, int code, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
        clear_location(e);
    }
    return code;
}

int err_set_at(err_t *e, int code, const char *file, int line, const char *key, const char *fmt,
               ...)
{
    if (!e)
        return code;
    char text[768], where[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    size_t n = (size_t)snprintf(where, sizeof where, "%s", file ? file : "");
    if (line > 0 && n < sizeof where)
        n += (size_t)snprintf(where + n, sizeof where - n, ":%d", line);
    if (key && key[0] && n < sizeof where)
        snprintf(where + n, sizeof where - n, ": %s", key);
    snprintf(e->msg, sizeof e->msg, "%.400s: %.600s", where, text);
    e->code = code;
    snprintf(e->file, sizeof e->file, "%s", file ? file : "");
    e->line = line > 0 ? line : 0;
    snprintf(e->key, sizeof e->key, "%s", key ? key : "");
    return code;
}

int err_prefix(err_t *e, const char *fmt, ...)
{
    if (!e)
        return SO_ERR_RUN;
    char head[256], old[sizeof e->msg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    memcpy(old, e->msg, sizeof old);
    snprintf(e->msg, sizeof e->msg, "%s: %.*s", head, (int)(sizeof e->msg - strlen(head) - 3), old);
    return e->code;
}

void err_clear(err_t *e)
{
    if (e) {
        e->code = SO_OK;
        e->msg[0] = '\0';
        clear_location(e);
    }
}
