/* bands — the rules of a tolerance band (Tables 4 and 5), written once: the
 * case loader and the TUI's band editor both check rows through here. */
#ifndef SHOCKOPT_BANDS_H
#define SHOCKOPT_BANDS_H

#include "case.h"

typedef enum {
    BAND_VELOCITY,
    BAND_MIN,
    BAND_NOMINAL,
    BAND_MAX,
    BAND_TOLERANCE,
    BAND_NFIELDS
} band_field_t;

/* The case-file key of a row field ("velocity_m_per_s", "min_N", ...). */
const char *bands_field_key(band_field_t f);

/* Row i of b against every rule (velocity in (0, CASE_MAX_VELOCITY] and
 * above the previous row's, 0 < min < max, min <= nominal <= max, tolerance
 * 0..100 %).  On a violation: SO_ERR_INPUT, the message (without a location)
 * in e and the field at fault in *at (may be NULL). */
int bands_check_row(const band_t *b, int i, band_field_t *at, err_t *e);

/* Every row of b, and its row count 1..CASE_MAX_BAND_ROWS; *row gets the
 * failing row. */
int bands_check(const band_t *b, int *row, band_field_t *at, err_t *e);

#endif
