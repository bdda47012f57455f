#include "list_view.h"

#include <curses.h>
#include <strings.h>
#include <string.h>

void list_view_clamp(list_view_t *lv, int n)
{
    if (lv->sel >= n)
        lv->sel = n - 1;
    if (lv->sel < 0)
        lv->sel = 0;
    if (lv->top > lv->sel)
        lv->top = lv->sel;
    if (lv->top < 0)
        lv->top = 0;
}

bool list_view_key(list_view_t *lv, int n, int ch)
{
    int page = lv->page > 2 ? lv->page - 1 : lv->page > 0 ? lv->page : 10; /* 10 before a layout */
    switch (ch) {
    case KEY_UP:
    case 'k':
        lv->sel--;
        break;
    case KEY_DOWN:
    case 'j':
        lv->sel++;
        break;
    case KEY_PPAGE: /* the view moves by a page with the selection */
        lv->sel -= page;
        lv->top -= page;
        break;
    case KEY_NPAGE:
        lv->sel += page;
        lv->top += page;
        break;
    case KEY_HOME:
    case 'g':
        lv->sel = 0;
        break;
    case KEY_END:
    case 'G':
        lv->sel = n - 1;
        break;
    default:
        return false;
    }
    list_view_clamp(lv, n);
    return true;
}

list_view_frame_t list_view_draw(list_view_t *lv, int n, int y, int h, int x)
{
    list_view_clamp(lv, n);
    if (h < 1)
        h = 1;
    bool fits = n <= h || h < 3;
    int body = fits ? h : h - 2;
    if (lv->sel < lv->top)
        lv->top = lv->sel;
    if (lv->sel >= lv->top + body)
        lv->top = lv->sel - body + 1;
    if (lv->top > n - body)
        lv->top = n - body > 0 ? n - body : 0;
    lv->page = body;
    list_view_frame_t f = {fits ? y : y + 1, n - lv->top < body ? n - lv->top : body};
    lv->y = f.y;
    lv->count = f.count;
    if (!fits) {
        int below = n - lv->top - f.count;
        move(y, x);
        clrtoeol();
        if (lv->top > 0)
            mvprintw(y, x, "^ %d more above", lv->top);
        move(y + h - 1, x);
        clrtoeol();
        if (below > 0)
            mvprintw(y + h - 1, x, "v %d more below", below);
    }
    return f;
}

bool list_view_click(list_view_t *lv, int n, int y)
{
    if (y < lv->y || y >= lv->y + lv->count || lv->top + (y - lv->y) >= n)
        return false;
    lv->sel = lv->top + (y - lv->y);
    return true;
}

void list_view_wheel(list_view_t *lv, int n, int d)
{
    lv->sel += d;
    lv->top += d;
    list_view_clamp(lv, n);
}

/* strstr ignoring ASCII case */
static bool contains(const char *hay, const char *needle)
{
    size_t m = strlen(needle);
    for (; *hay; hay++)
        if (!strncasecmp(hay, needle, m))
            return true;
    return m == 0;
}

bool list_view_search(list_view_t *lv, int n, const char *needle, list_view_text_fn text, void *ctx)
{
    char buf[512];
    if (!needle[0])
        return false;
    for (int k = 1; k <= n; k++) {
        int i = (lv->sel + k) % n;
        if (contains(text(ctx, i, buf, (int)sizeof buf), needle)) {
            lv->sel = i;
            return true;
        }
    }
    return false;
}
