/* units — named conversions to SI.  Everything inside the program is SI; a
 * quantity written in another unit is multiplied by its unit's name
 * (3 * BAR is 3e5 Pa) and divided by it on the way out (p / BAR is in bar).
 * (To be moved to base/units.h.) */
#ifndef SHOCKOPT_UNITS_H
#define SHOCKOPT_UNITS_H

#define MM  1e-3        /* millimetre, m */
#define MM2 1e-6        /* square millimetre, m^2 */
#define UM  1e-6        /* micrometre, m */
#define BAR 1e5         /* bar, Pa */
#define MPA 1e6         /* megapascal, Pa */
#define GPA 1e9         /* gigapascal, Pa */
#define CST 1e-6        /* centistokes, m^2/s */
#define LPM (1e-3 / 60) /* litre per minute, m^3/s */
#define MS  1e-3        /* millisecond, s */
#define US  1e-6        /* microsecond, s */

#endif
