/* case_io — the case file: libconfig in, validated case_t out, and back.
 *
 * Keys name their units (rod_area_m2, thickness_mm, pressure_bar, ...); the
 * loader converts to SI.  Every key's type and range is checked; missing and
 * unknown keys are errors; cross-field rules (radii order, band rows, design
 * levels, ...) too.  Any error leaves *out untouched and gives SO_ERR_INPUT
 * with one message "FILE:LINE: KEY: problem (allowed ...)".  Nothing is
 * half-loaded. */
#ifndef SHOCKOPT_CASE_IO_H
#define SHOCKOPT_CASE_IO_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "case.h"

/* Case files are a few kB: anything larger is refused before parsing. */
#define CASE_MAX_FILE_BYTES (1024 * 1024)

/* The built-in case (share/cases/paper.cfg compiled into the binary). */
const char *case_io_default_text(void);
int case_io_load_default(case_t *out, err_t *e);

int case_io_load_file(const char *path, case_t *out, err_t *e);
/* name is used in messages in place of a file name. */
int case_io_load_string(const char *text, const char *name, case_t *out, err_t *e);

/* Load FILE, or the built-in case when path is NULL. */
int case_io_load(const char *path, case_t *out, err_t *e);

/* Write the case as a libconfig file (every value, with units in comments).
 * Numbers are written with the fewest digits that read back to the same
 * double after the unit conversion, so load -> save -> load is exact. */
int case_io_write(FILE *f, const case_t *c, err_t *e);

/* Atomic save: write PATH.tmp.XXXXXX in the same directory, fsync, rename.
 * before_rename (may be NULL; a test seam) runs on the complete temp file;
 * a non-zero return aborts the save, removes the temp file and leaves PATH
 * as it was. */
int case_io_save_ex(const char *path, const case_t *c,
                    int (*before_rename)(const char *tmp_path, void *arg), void *arg, err_t *e);
int case_io_save(const char *path, const case_t *c, err_t *e);

/* Human-readable listing: every value with its unit and meaning, band
 * tables, design space and named designs with physical values.  SO_OK, or
 * SO_ERR_RUN (out of memory formatting a value) with e set; write errors
 * show in ferror(f). */
int case_io_show(FILE *f, const case_t *c, err_t *e);

/* ---- field access for editors (the TUI's Model screen) ----
 * The scalar fields of the schema in file order, shown and parsed in the
 * file's units with the same type and range checks as the loader. */
typedef struct {
    const char *group, *key, *unit, *doc;
    char range[160];
    /* numbers and integers: the allowed range in file units (open ends are
     * excluded: the smallest value is then the next double above lo) */
    int numeric;
    double lo, hi;
    int lo_open, hi_open;
} case_field_info_t;

int case_io_field_count(void);
/* Index of group.key ("optimizer", "population"), or -1. */
int case_io_field_find(const char *group, const char *key);
/* What a path names when it is a list or table of the case file (bands, the
 * design space, the designs, the s-N points, a stack's entries, an array
 * key such as objectives.stress_velocities_m_per_s), which the editing
 * calls do not change one value at a time; NULL for anything else. */
const char *case_io_list_key(const char *path);
int case_io_field_info(int i, case_field_info_t *out);
int case_io_field_format(const case_t *c, int i, char *buf, size_t n);
int case_io_field_parse(case_t *c, int i, const char *text, err_t *e);
/* Every rule of the loader, cross-field ones included (write + reload). */
int case_io_validate(const case_t *c, err_t *e);

/* ---- the valves' disc stacks (valves.*.stack, model.md §5.2), for editors
 * (the TUI's Stacks screen) and `case show` ---- */
typedef struct {
    double diameter, thickness; /* m (the design entry's thickness the design's) */
    int count;                  /* discs (the design entry's: the design's) */
    bool design;                /* thickness and count are the design's (x1 x2 / x3 x4) */
    bool crossover;             /* narrower than a disc on each side: its thickness a gap */
    double sigma;               /* Pa, its disc stress at the top stress velocity (NAN: none) */
} case_stack_row_t;

typedef struct {
    int n;
    case_stack_row_t row[CASE_MAX_SHIMS];
    bool listed;        /* the case lists the stack (else the design's discs at the seat) */
    int critical;       /* the row of the critical disc, -1 without stresses */
    double velocity;    /* m/s, the stresses' (the highest stress velocity) */
    double junction;    /* Pa, the junction pressure there */
    double gap_closing; /* Pa, where a crossover gap closes (INFINITY: none) */
    char why[256];      /* without stresses: the reason */
} case_stack_view_t;

/* Valve k's stack for design d (its entries, their stresses).  SO_OK, or
 * the error that keeps the stack from being built (the stresses' failure is
 * not one: why says it). */
int case_stack_view(const case_t *c, const design_t *d, direction_t k, case_stack_view_t *out,
                    err_t *e);

/* Valve k's stack in a line for design d, from the seat outwards:
 * "4x0.2 @26.66, 1x0.1 @14 ring, 2x0.2 @24" (count x thickness mm @ outer
 * diameter mm; ring: a crossover shim, narrower than a disc on each side). */
void case_stack_summary(const case_t *c, const design_t *d, direction_t k, char *buf, size_t n);

/* Edits of valve k's list; a case that lists none gets { design = true; }
 * (the paper's stack) first.  Values in SI; the loader's rules apply when
 * the edited case is validated (case_io_validate). */
typedef enum { CASE_STACK_DIAMETER, CASE_STACK_THICKNESS, CASE_STACK_COUNT } case_stack_field_t;
int case_stack_edit(case_t *c, direction_t k, int i, case_stack_field_t f, double x, err_t *e);
/* A disc entry after entry i: 2 mm narrower (at least 1 mm over the clamp),
 * as thick as entry i (0.2 mm after the design entry), one disc. */
int case_stack_insert(case_t *c, direction_t k, int i, err_t *e);
/* Entry i removed (not the design entry: the design sets it). */
int case_stack_remove(case_t *c, direction_t k, int i, err_t *e);

/* Content digest of the case: 16 hex digits of a 64-bit hash of its
 * canonical text (case_io_write), so two files that load to the same case
 * (comments, spacing, key order, number spelling aside) share a digest.
 * Checkpoints and the header comments of output files record it. */
#define CASE_DIGEST_LEN 16
int case_io_digest(const case_t *c, char out[CASE_DIGEST_LEN + 1], err_t *e);
/* The hash of case text as case_io_digest takes it: its comments (from a '#'
 * outside a string to the line's end, and the blanks before it) left out,
 * so the writer's documentation of a key is no part of the case (found by
 * review: a help text changed in a new build refused the resume of a run
 * started by the one before). */
uint64_t case_io_text_hash(const char *text);

#endif
