/* pins — the designs pinned over the plots (pins.h). */
#include "pins.h"

#include <stdio.h>
#include <string.h>

const char *pins_case_name(const case_t *c, const int level[CASE_NVARS])
{
    for (int i = 0; i < c->n_designs; i++)
        if (!memcmp(c->design[i].level, level, sizeof c->design[i].level))
            return c->design[i].name;
    return NULL;
}

int pins_find(const app_t *a, const int level[CASE_NVARS])
{
    for (int i = 0; i < a->npin; i++)
        if (!memcmp(a->pin_level[i], level, sizeof a->pin_level[i]))
            return i;
    return -1;
}

reaction_t pins_toggle(app_t *a, const int level[CASE_NVARS])
{
    int k = pins_find(a, level);
    if (k >= 0) { /* unpinned: the later pins move up (and take the earlier glyphs) */
        app_say(a, false, "unpinned %s", a->pin_name[k]);
        memmove(a->pin_name[k], a->pin_name[k + 1],
                sizeof a->pin_name[0] * (size_t)(a->npin - k - 1));
        memmove(a->pin_level[k], a->pin_level[k + 1],
                sizeof a->pin_level[0] * (size_t)(a->npin - k - 1));
        a->npin--;
        return REACT_DRAW | REACT_PLOT;
    }
    if (a->npin >= PLOTS_MAX_OVERLAY) {
        app_say(a, true, "%d designs are pinned already (p on one unpins it, x unpins all)",
                PLOTS_MAX_OVERLAY);
        return REACT_DRAW;
    }
    const char *name = pins_case_name(a->c, level);
    char *to = a->pin_name[a->npin];
    if (name)
        snprintf(to, CASE_NAME_LEN, "%s", name);
    else
        snprintf(to, CASE_NAME_LEN, "[%d %d %d %d %d %d]", level[0], level[1], level[2], level[3],
                 level[4], level[5]);
    memcpy(a->pin_level[a->npin], level, sizeof a->pin_level[0]);
    app_say(a, false, "pinned %s (%c on the plots; for this session)", to,
            plots_overlay_glyph(a->npin));
    a->npin++;
    return REACT_DRAW | REACT_PLOT;
}

static reaction_t typed_pin(app_t *a, void *ctx, const char *t)
{
    (void)ctx;
    if (!strcmp(t, "."))
        return pins_toggle(a, a->level);
    int k = case_find_design(a->c, t);
    for (int i = 0; k < 0 && i < a->npin; i++) /* a pin's own name unpins it */
        if (!strcmp(t, a->pin_name[i]))
            return pins_toggle(a, a->pin_level[i]);
    if (k < 0) {
        app_say(a, true, "'%s' is not a design of the case (. = the design on screen)", t);
        return REACT_DRAW;
    }
    return pins_toggle(a, a->c->design[k].level);
}

reaction_t pins_pick(app_t *a)
{
    char hint[256];
    size_t used = (size_t)snprintf(hint, sizeof hint, "a design of the case:");
    for (int i = 0; i < a->c->n_designs && used < sizeof hint; i++)
        used += (size_t)snprintf(hint + used, sizeof hint - used, " %s", a->c->design[i].name);
    if (used < sizeof hint)
        snprintf(hint + used, sizeof hint - used, "; . = the design on screen; a pin unpins");
    app_prompt(a, "pin (or unpin) design", "", typed_pin, NULL);
    app_prompt_hint(a, hint);
    return REACT_DRAW;
}

reaction_t pins_clear(app_t *a)
{
    if (a->npin == 0) {
        app_say(a, false, "no design is pinned (p pins one)");
        return REACT_DRAW;
    }
    app_say(a, false, "%d pinned designs unpinned", a->npin);
    a->npin = 0;
    return REACT_DRAW | REACT_PLOT;
}

void pins_describe(const app_t *a, char *buf, size_t n)
{
    if (a->npin == 0) {
        snprintf(buf, n, "pinned: none (p pins a design, on Pareto the selected row)");
        return;
    }
    size_t used = (size_t)snprintf(buf, n, "pinned:");
    for (int i = 0; i < a->npin && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "  %c %s", plots_overlay_glyph(i),
                                 a->pin_name[i]);
}
