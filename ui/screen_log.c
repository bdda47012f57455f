/* Messages screen (m): the last APP_LOG_N messages of the status line,
 * refusals and errors marked '!', newest last, each whole: a message wider
 * than the screen wraps onto the rows under it (text_wrap). */
#include <curses.h>
#include <stdio.h>

#include "screen.h"
#include "text_wrap.h"

/* The layout: "NNN ! " before the text, the rows from LOG_Y. */
enum { LOG_X = 1, MARK_W = 6, LOG_Y = 3 };

static int text_width(void)
{
    return COLS - 1 - LOG_X - MARK_W;
}

static const char *message(const void *ctx, int i, int *width)
{
    (void)width;
    return ((const app_t *)ctx)->log[i] + 2; /* after the mark */
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    return text_wrap_rows(a->nlog, message, a, text_width());
}

static reaction_t show(screen_t *s, app_t *a)
{
    s->list.sel = rows(s, a) - 1; /* the newest, its last line in view */
    return REACT_CLAMP;
}

/* `/` finds a message by its first row, which stands for all of it. */
static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    int m, line;
    buf[0] = '\0';
    if (text_wrap_row(a->nlog, message, a, text_width(), i, &m, &line) && line == 0)
        snprintf(buf, n, "%s", a->log[m]);
}

static void draw(screen_t *s, app_t *a)
{
    app_print(2, 1, "The last %d messages (! marks a refusal or an error), newest last", APP_LOG_N);
    list_view_t *lv = &s->list;
    int w = text_width(), n = rows(s, a), sel_m = -1, m, line;
    if (text_wrap_row(a->nlog, message, a, w, lv->sel, &m, &line))
        sel_m = m;      /* the selected message: every row of it reversed */
    int keep = lv->sel; /* the view takes the selected message's last row too */
    if (sel_m >= 0)
        lv->sel += text_wrap_count(a->log[sel_m] + 2, w) - 1 - line;
    /* the status line wraps up over the screen's last lines (tui.c's
     * draw_status, at most 3): the log ends above it, or its newest message
     * (the status itself, said "(m: whole)") was cut there (found in CI) */
    int st = a->status[0] ? text_wrap_count(a->status, COLS - 1) : 1;
    int h = LINES - 6 - ((st < 3 ? st : 3) - 1);
    list_view_frame_t f = list_view_draw(lv, n, LOG_Y, h, 1);
    lv->sel = keep;
    for (int r = 0; r < f.count; r++) {
        size_t off, len;
        if (!text_wrap_row(a->nlog, message, a, w, lv->top + r, &m, &line) ||
            !text_wrap_line(a->log[m] + 2, w, line, &off, &len))
            break;
        if (m == sel_m)
            attron(A_REVERSE);
        if (line == 0)
            app_print(f.y + r, LOG_X, "%3d %c %.*s", m + 1, a->log[m][0], (int)len,
                      a->log[m] + 2 + off);
        else
            app_print(f.y + r, LOG_X + MARK_W, "%.*s", (int)len, a->log[m] + 2 + off);
        if (m == sel_m)
            attroff(A_REVERSE);
    }
}

const screen_ops_t screen_log = {
    .name = "Messages",
    .letter = 'm',
    .what = "messages: the last 50 (refusals marked !), each whole (long ones wrap)",
    .size = sizeof(screen_t),
    .show = show,
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
};
