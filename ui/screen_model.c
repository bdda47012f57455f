/* Model screen: every case parameter with unit and range. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "case_io.h"

void screen_model_draw(app_t *a)
{
    int n = case_io_field_count(), h = LINES - 5;
    int *top = &a->top[SCR_MODEL], sel = a->sel[SCR_MODEL];
    if (sel < *top)
        *top = sel;
    if (sel >= *top + h)
        *top = sel - h + 1;
    const char *group = "";
    for (int i = *top, y = 2; i < n && y < LINES - 3; i++, y++) {
        case_field_info_t info;
        char val[64];
        case_io_field_info(i, &info);
        case_io_field_format(a->c, i, val, sizeof val);
        if (strcmp(group, info.group) || i == *top)
            mvprintw(y, 1, "%-12.12s", info.group);
        group = info.group;
        if (i == sel)
            attron(A_REVERSE);
        mvprintw(y, 14, "%-34.34s %12.12s %-8.8s", info.key, val, info.unit);
        if (i == sel)
            attroff(A_REVERSE);
        if (i == sel)
            mvprintw(LINES - 3, 1, "%.*s  allowed %s", COLS - 14, info.doc, info.range);
    }
}

void screen_model_done(app_t *a, const char *t)
{
    app_edit_field(a, a->sel[SCR_MODEL], t);
}
