/* case_schema — the case file's schema, private to study/: every key of
 * every group with its C member, unit conversion, allowed range and meaning.
 * The loader, the writer, the listing and the field editor all read this one
 * table, so a key, a range or a unit is written once. */
#ifndef SHOCKOPT_CASE_SCHEMA_H
#define SHOCKOPT_CASE_SCHEMA_H

#include <stddef.h>
#include <stdio.h>

#include "case.h"

enum { FT_DOUBLE, FT_INT, FT_BOOL, FT_STRING, FT_ENUM, FT_DARRAY, FT_NUM_OR_INF };
/* F_OPTIONAL: a key added after case files were in use; absent, it keeps
 * its zero value (which is then the documented default). */
enum { F_LO_OPEN = 1, F_HI_OPEN = 2, F_OPTIONAL = 4 };

typedef struct {
    const char *key;
    int type;
    size_t off;    /* offset inside the group's struct */
    double scale;  /* file unit -> SI */
    double lo, hi; /* allowed range in file units */
    int flags;
    const char *unit;         /* shown in messages */
    const char *const *names; /* FT_ENUM */
    size_t len;               /* FT_STRING buffer size, FT_DARRAY capacity */
    size_t count_off;         /* FT_DARRAY: offset of its int count */
    const char *doc;
} field_t;

typedef struct {
    const char *path; /* libconfig path, e.g. "valves.rebound" */
    size_t base;      /* offset of the group's struct inside case_t */
    const field_t *f;
    int n;
    const char *extra; /* a key handled by special code, or NULL */
    const char *doc;
    int optional; /* absent: every field 0 (the group is written all the same) */
} group_t;

#define LEN(a) ((int)(sizeof(a) / sizeof((a)[0])))

extern const group_t case_schema_groups[];
extern const int case_schema_ngroups;
/* The scalar top-level keys (reference_design) as a group with path "". */
extern const group_t case_schema_root;
/* The keys of one entry of valves.*.stack (model.md §5.2). */
extern const field_t case_schema_shim_fields[];
extern const int case_schema_n_shim_fields;
/* The ranges model_uncertainty shares with the keys it varies (one rule:
 * a low or high value is a value of that key). */
#define CASE_BULK_MODULUS_MIN 1e7 /* Pa */
#define CASE_BULK_MODULUS_MAX 1e11
/* The gas holds the cavitation floor (MODEL.md §2: K_eff falls as p nears
 * p_cav); with none nothing does, and a chamber's pressure state runs off to
 * -inf (CVODE fails: found by review, dyno at 5 bar gas pressure).  A trace
 * stands for degassed oil: 1e-16 still solves there (measured). */
#define CASE_GAS_MASS_RATIO_MIN 1e-15
#define CASE_GAS_MASS_RATIO_MAX 1e-2
#define CASE_FRICTION_MAX_N     1000.0
#define CASE_SMOOTHING_MIN      1e-6 /* m/s */
#define CASE_SMOOTHING_MAX      1.0
#define CASE_CHECK_MAX_BAR      50.0
#define CASE_CHECK_FULL_MIN_BAR 1e-3
#define CASE_MOUNT_DAMPING_MAX  1e6 /* N s/m */
/* The keys of model_uncertainty (case_uncertainty.c). */
#define CASE_SCHEMA_N_UNCERTAINTY 14
extern const field_t case_schema_uncertainty_fields[CASE_SCHEMA_N_UNCERTAINTY];
/* The keys of valve_dynamics (case_valve_dynamics.c). */
#define CASE_SCHEMA_N_VALVE_DYNAMICS 10
extern const field_t case_schema_valve_dynamics_fields[CASE_SCHEMA_N_VALVE_DYNAMICS];
/* Top-level keys of a case file. */
extern const char *const case_schema_root_keys[];
/* Keys of x1..x6 in design_space (eq. 15). */
extern const char *const case_schema_var_keys[CASE_NVARS];

/* "[lo, hi] unit" with open ends as ( ). */
void case_schema_range_text(const field_t *f, char *buf, size_t n);
/* 1 when v (file units) is finite and inside f's range. */
int case_schema_in_range(const field_t *f, double v);
/* The rule of an integer field (FT_INT), for the loader and for editors and
 * --set alike: 1 when v is inside [lo, hi]; its range as "lo..hi". */
int case_schema_int_in_range(const field_t *f, long long v);
void case_schema_int_range_text(const field_t *f, char *buf, size_t n);
/* The shortest decimal that reads back to si after the unit conversion. */
void case_schema_fmt_num(char *buf, size_t n, double si, double scale);
/* The same for a field: the shortest decimal that reads back AND is in its
 * range (1000 um, not 1000.0000000000001 um, at the top of [0, 1000]). */
void case_schema_fmt_field(char *buf, size_t n, double si, const field_t *f);
void case_schema_put_string(FILE *f, const char *s);
/* One value: libconfig syntax (human = 0) or for people (human = 1). */
void case_schema_put_value(FILE *f, const field_t *fd, const char *base, int human);
/* The unit for display ("" for dimensionless). */
const char *case_schema_unit_of(const field_t *fd);

/* case_fluid.c: the data's temperatures a file leaves out (have_*: the key
 * was in the file) are temperature_K's, as before those keys existed. */
void case_fluid_resolve(case_t *c, int have_viscosity_ref, int have_density_ref, int have_gas_t);
/* The temperature rules that involve several keys (viscosity data, the laws
 * at the operating and bands' temperatures, the gas charge against the
 * floor); SO_ERR_INPUT with *key the offending key's path. */
int case_fluid_check(const case_t *c, const char **key, err_t *why);

#endif
