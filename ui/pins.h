/* pins — designs pinned over the Plots screen's plots (app_t.pin_*), up to
 * PLOTS_MAX_OVERLAY, each drawn as an overlay with its own glyph and named
 * in the legend: from Pareto (p pins the selected row) or by name (p on
 * Plots: a design of the case, "." the design on screen).  Pins are the
 * session's: they are not saved with the case (C with y makes one design
 * the case's reference; S saves the design on screen). */
#ifndef SHOCKOPT_PINS_H
#define SHOCKOPT_PINS_H

#include <stddef.h>

#include "app.h"

/* The pin of level (1-based levels), or -1. */
int pins_find(const app_t *a, const int level[CASE_NVARS]);
/* Pin level (named as the case's design with those levels, else
 * "[3 7 3 4 1 8]"), or unpin it when it is pinned; says which. */
reaction_t pins_toggle(app_t *a, const int level[CASE_NVARS]);
/* p on Plots: the prompt for a design to pin or unpin. */
reaction_t pins_pick(app_t *a);
/* x: every pin removed. */
reaction_t pins_clear(app_t *a);
/* The visible list: "pinned: ^ 14  v [3 7 3 4 1 8]" (or how to pin). */
void pins_describe(const app_t *a, char *buf, size_t n);
/* The name of the case's design with these levels, or NULL. */
const char *pins_case_name(const case_t *c, const int level[CASE_NVARS]);

#endif
