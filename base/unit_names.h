/* unit_names — the units a measured file (a dyno's export) may state in its
 * header, and their factors to SI: "Velocity [in/s]", "Force (lbf)".  The one
 * table of them (the factors are units.h's); the readers of measured data (compare, fit) convert
 * with it and name its units in their messages. */
#ifndef SHOCKOPT_UNIT_NAMES_H
#define SHOCKOPT_UNIT_NAMES_H

#include <stddef.h>

#include "err.h"

typedef enum {
    UNIT_VELOCITY,
    UNIT_FORCE,
    UNIT_TIME,
    UNIT_POSITION,
    UNIT_FREQUENCY,
    UNIT_LEVEL,
} unit_quantity_t;

/* "velocity", "force", ... */
const char *units_quantity_name(unit_quantity_t q);
/* The SI unit of q ("m/s", "N", "s", "m", "Hz", "dB"). */
const char *units_si_name(unit_quantity_t q);
/* The factor to SI of the unit text names for q (case ignored: "KN" is kN):
 * SO_OK, or SO_ERR_INPUT naming the units known for q. */
int units_to_si(unit_quantity_t q, const char *text, double *factor, err_t *e);
/* The units known for q, "m/s, mm/s, cm/s, in/s, ft/s". */
void units_list(unit_quantity_t q, char *buf, size_t n);
/* A header "Velocity [in/s]" or "Velocity (in/s)": its name ("Velocity") and
 * unit ("in/s") without the blanks around them; 1 when it has a unit in
 * brackets, 0 (name = the header, unit "") when not. */
int units_split_header(const char *header, char *name, size_t name_len, char *unit,
                       size_t unit_len);

/* A header in the program's own style with another unit, "velocity_mm_per_s",
 * "force_kN", "position_mm": the name before the first '_' whose rest (each
 * "_per_" read as "/") is a unit of q, and that unit ("mm/s"); 1 when there
 * is one, 0 when not. */
int units_split_suffix(unit_quantity_t q, const char *header, char *name, size_t name_len,
                       char *unit, size_t unit_len);

#endif
