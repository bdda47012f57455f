/* cli_compare_loops — `compare --loops FILE` of a raw record: each test
 * point's last whole cycle beside the model's dyno loop at the same stroke
 * and peak velocity (dyno_loop), sample by sample, and per test point the
 * energy a cycle dissipates in each and their rms difference. */
#ifndef SHOCKOPT_CLI_COMPARE_LOOPS_H
#define SHOCKOPT_CLI_COMPARE_LOOPS_H

#include <stdio.h>

#include "case.h"
#include "cvp.h"

/* A raw record in SI, its strokes (cvp_points). */
typedef struct {
    int n;
    const double *t, *x, *f;
    const cvp_point_t *pts;
    int npts;
} cli_record_t;

/* The loops of the record r (from file measured) against design d: the
 * CSV rows to loops (its header written by the caller), a line per test
 * point to summary.  EXIT_OK, or an exit status after the message. */
int cli_compare_loops(const char *measured, const case_t *c, const design_t *d, const char *label,
                      const cli_record_t *r, FILE *loops, FILE *summary);

#endif
