#include "line_edit.h"

#include <curses.h>
#include <stdio.h>
#include <string.h>

#define CTRL(c) ((c)&0x1f)

void line_edit_set(line_edit_t *le, const char *text)
{
    snprintf(le->buf, sizeof le->buf, "%s", text);
    le->len = (int)strlen(le->buf);
    le->cur = le->len;
    le->scroll = 0;
}

/* Remove characters [from, to) of the text. */
static void cut(line_edit_t *le, int from, int to)
{
    memmove(le->buf + from, le->buf + to, (size_t)(le->len - to + 1));
    le->len -= to - from;
    le->cur = from;
}

static void insert(line_edit_t *le, int ch)
{
    if (le->len >= LINE_EDIT_MAX - 1)
        return;
    memmove(le->buf + le->cur + 1, le->buf + le->cur, (size_t)(le->len - le->cur + 1));
    le->buf[le->cur++] = (char)ch;
    le->len++;
}

line_edit_result_t line_edit_key(line_edit_t *le, int ch)
{
    switch (ch) {
    case '\n':
    case '\r':
    case KEY_ENTER:
        return LINE_EDIT_DONE;
    case 27:
    case CTRL('G'):
    case CTRL('C'):
        return LINE_EDIT_CANCEL;
    case KEY_LEFT:
    case CTRL('B'):
        if (le->cur > 0)
            le->cur--;
        break;
    case KEY_RIGHT:
    case CTRL('F'):
        if (le->cur < le->len)
            le->cur++;
        break;
    case KEY_HOME:
    case CTRL('A'):
        le->cur = 0;
        break;
    case KEY_END:
    case CTRL('E'):
        le->cur = le->len;
        break;
    case KEY_BACKSPACE:
    case 127:
    case CTRL('H'):
        if (le->cur > 0)
            cut(le, le->cur - 1, le->cur);
        break;
    case KEY_DC:
    case CTRL('D'):
        if (le->cur < le->len)
            cut(le, le->cur, le->cur + 1);
        break;
    case CTRL('U'):
        cut(le, 0, le->cur);
        break;
    case CTRL('K'):
        le->buf[le->cur] = '\0';
        le->len = le->cur;
        break;
    case CTRL('W'): { /* the blanks before the cursor, then the word */
        int i = le->cur;
        while (i > 0 && le->buf[i - 1] == ' ')
            i--;
        while (i > 0 && le->buf[i - 1] != ' ' && le->buf[i - 1] != '/')
            i--;
        if (i == le->cur && i > 0) /* a '/' right before the cursor goes alone */
            i--;
        cut(le, i, le->cur);
        break;
    }
    default:
        if (ch >= 32 && ch < 127)
            insert(le, ch);
        break;
    }
    return LINE_EDIT_MORE;
}

void line_edit_draw(line_edit_t *le, int y, int x, int w)
{
    if (w < 4)
        w = 4;
    /* keep the cursor inside the field, one column spare at either end for
     * the cut marks */
    if (le->cur < le->scroll + 1)
        le->scroll = le->cur > 0 ? le->cur - 1 : 0;
    if (le->cur > le->scroll + w - 2)
        le->scroll = le->cur - (w - 2);
    if (le->scroll > 0 && le->len - le->scroll < w - 1)
        le->scroll = le->len - (w - 1) > 0 ? le->len - (w - 1) : 0;
    mvaddnstr(y, x, le->buf + le->scroll, w);
    if (le->scroll > 0)
        mvaddch(y, x, '<');
    if (le->len - le->scroll > w)
        mvaddch(y, x + w - 1, '>');
    move(y, x + le->cur - le->scroll);
}
