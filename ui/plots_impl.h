/* plots_impl — what the plots' files (plots.c, plots_more.c) share: ranges,
 * legend names and the overlays' series.  Not for other modules. */
#ifndef SHOCKOPT_PLOTS_IMPL_H
#define SHOCKOPT_PLOTS_IMPL_H

#include <stdbool.h>
#include <stddef.h>

#include "plots.h"

/* The reference design's series and glyph on every plot (its line marked
 * with the glyph, as the overlays'). */
#define PLOTS_REF_SERIES 3
#define PLOTS_REF_GLYPH  'o'

/* A range around [lo, hi] with a margin, never empty. */
void plots_pad(double *lo, double *hi);
/* [lo, hi] grown to hold the finite values of y[0..n). */
void plots_grow(double *lo, double *hi, const double *y, int n);
bool plots_ascii(const plot_t *p);
/* The legend name of the design, "design" or "design NAME", and suffix. */
void plots_design_name(const plots_input_t *in, const char *suffix, char *buf, size_t n);
/* "reference NAME" with a suffix (" (0)" on a difference view). */
void plots_ref_name(const plots_input_t *in, const char *suffix, char *buf, size_t n);
/* Declare the overlays' series (their lines marked with their glyph). */
void plots_overlay_declare(plot_t *p, const plots_input_t *in);
/* How many overlays in holds (at most PLOTS_MAX_OVERLAY). */
int plots_overlay_count(const plots_input_t *in);

#endif
