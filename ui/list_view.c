#include "list_view.h"

#include <curses.h>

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
