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
    list_view_t *lv = &a->list[SCR_MODEL];
    list_view_frame_t f = list_view_draw(lv, case_io_field_count(), 2, LINES - 5, 1);
    /* the group column as wide as the longest group (up to a quarter of the
     * width), the key column what the value and unit leave */
    int gw = 1;
    for (int i = 0; i < case_io_field_count(); i++) {
        case_field_info_t info;
        case_io_field_info(i, &info);
        gw = (int)strlen(info.group) > gw ? (int)strlen(info.group) : gw;
    }
    if (gw > COLS / 4)
        gw = COLS / 4;
    int kx = 1 + gw + 1, kw = COLS - 1 - kx - 1 - 12 - 1 - 8;
    const char *group = "";
    for (int r = 0; r < f.count; r++) {
        int i = lv->top + r, y = f.y + r;
        case_field_info_t info;
        char val[64];
        case_io_field_info(i, &info);
        case_io_field_format(a->c, i, val, sizeof val);
        if (strcmp(group, info.group) || r == 0)
            app_print(y, 1, "%-*.*s", gw, gw, info.group);
        group = info.group;
        if (i == lv->sel)
            attron(A_REVERSE);
        app_print(y, kx, "%-*.*s %12.12s %-8.8s", kw, kw, info.key, val, info.unit);
        if (i == lv->sel)
            attroff(A_REVERSE);
        if (i == lv->sel)
            app_print(LINES - 3, 1, "%s  allowed %s", info.doc, info.range);
    }
}

void screen_model_done(app_t *a, const char *t)
{
    app_edit_field(a, a->list[SCR_MODEL].sel, t);
}
