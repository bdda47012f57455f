/* records — each simulated design's per-segment vibration record (the
 * short-record screening run), kept by design so that two designs can later
 * be paired segment by segment (vibration_paired_diff) without simulating
 * them again.  Thread-safe: the optimizer's workers add records while others
 * read.  About 2 kB a design at the shipped 2 s record. */
#ifndef SHOCKOPT_RECORDS_H
#define SHOCKOPT_RECORDS_H

#include <stdbool.h>
#include <stdio.h>

#include "case.h"
#include "vibration.h"

typedef struct dp_records dp_records_t;

int dp_records_create(dp_records_t **out, err_t *e);
void dp_records_free(dp_records_t *r);
/* Keep a copy of rec for design x (0-based levels); the first one stays. */
int dp_records_put(dp_records_t *r, const double *x, const vib_record_t *rec, err_t *e);
/* Copy design x's record into out (free with vib_record_free); SO_ERR_INPUT
 * when there is none. */
int dp_records_get(dp_records_t *r, const double *x, vib_record_t *out, err_t *e);
/* Move design x's record out of r into out (no copy: the caller frees it);
 * SO_ERR_INPUT when there is none. */
int dp_records_take(dp_records_t *r, const double *x, vib_record_t *out);
long dp_records_count(dp_records_t *r);
/* A record as doubles, for a message (problem.h's side result of a design
 * evaluated on another MPI rank): [segments, points, var_factor, then the
 * segments x points band densities].  pack: the length of design x's
 * (0: there is none, -1: too long), written to aux when it is at most cap,
 * and with hand_over then removed from r (a serving MPI rank keeps nothing
 * it has sent: rank 0 pairs the records, and an overnight run's would
 * otherwise stay twice on a host).  put_packed: keep design x's from its n
 * doubles (n 0: nothing to keep); non-zero for one that does not add up or
 * out of memory. */
#define DP_RECORD_PACK_HEAD 3
int dp_records_pack(dp_records_t *r, const double *x, double *aux, int cap, bool hand_over);
int dp_records_put_packed(dp_records_t *r, const double *x, const double *aux, int n);

/* ---- what made an output file: its '#' header lines ----
 * Every CSV the program writes (CLI and TUI) starts with them: program
 * version and command, case (path and content digest), design, seed and
 * settings.  No time, thread count or host: two runs of the same study give
 * the same bytes.  The readers (base/csv, pandas comment='#', gnuplot) skip
 * them.  Control characters of a path or option are shown as '?', so a
 * newline cannot end the comment block. */
typedef struct {
    const char *sub;       /* "eval", "tui export" */
    const char *case_path; /* NULL or "": built-in, "-": stdin */
    const case_t *c;       /* for the digest (case_io_digest) */
    const char *design;    /* NULL: no design line */
    long long seed;        /* < 0: no seed line */
    const char *settings;  /* the options, or NULL */
    /* the --set overrides applied to the case (the digest is of the case
     * with them), nsets of them: a "# set:" line when there are any */
    const char *const *sets;
    int nsets;
} dp_records_about_t;
/* SO_OK, or SO_ERR_RUN (the case's digest: out of memory) with e set and
 * nothing written: lines with an unknown digest would not say what made the
 * file.  Write errors show in ferror(f). */
int dp_records_about_write(FILE *f, const dp_records_about_t *a, err_t *e);
/* A design as the '# design:' lines, plot titles and the TUI's pictures name
 * it: "19 [3 7 3 4 1 8]", "[3 7 3 4 1 8]" unnamed (level NULL: the name
 * alone, e.g. a --values design's) into buf (len bytes). */
void dp_design_label(const char *name, const int level[CASE_NVARS], char *buf, size_t len);
/* The same into buf (len bytes); SO_ERR_RUN also when it does not fit. */
int dp_records_about_text(const dp_records_about_t *a, char *buf, size_t len, err_t *e);

#endif
