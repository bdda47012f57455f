/* vibration — the paper's second objective, eps_PSD (eq. 13, MODEL.md §8-9):
 * simulate the design on the rig under the case's random command, take the
 * Welch PSD of the piston-rod acceleration, average it into A_f at
 * f = a, a + step, ..., b and compare with the target spectrum.
 *
 * A vibration_t belongs to one case: it holds the command signal (the same for
 * every design: common random numbers) and the target levels, computed once
 * at creation (the baseline design's spectrum + offset, or a CSV file).  Both
 * are read-only afterwards, so worker threads may share one vibration_t. */
#ifndef SHOCKOPT_VIBRATION_H
#define SHOCKOPT_VIBRATION_H

#include "case.h"
#include "excitation.h"
#include "simulate.h"
#include "spectrum.h"

#define VIB_MAX_POINTS 256

typedef struct {
    int n;
    double freq[VIB_MAX_POINTS]; /* Hz */
    double db[VIB_MAX_POINTS];   /* dB re 1 (m/s^2)^2/Hz */
} psd_levels_t;

/* The per-segment record of one run, kept so that standard errors can be
 * estimated from the record itself and two runs on the same excitation can be
 * paired segment by segment.  band[s * points + i] is Welch segment s's mean
 * density in the bins A_f averages at point i ((m/s^2)^2/Hz).  Heap-owned:
 * vib_record_free.  About 8 * points bytes per segment (1 KB per 4 s of record
 * at the paper's 34 points, 0.5 s segments, 50 % overlap). */
typedef struct {
    int segments, points;
    double *band;
    double var_factor; /* spectrum_overlap_factor of this record's Welch setup */
} vib_record_t;

void vib_record_free(vib_record_t *r);

/* One design's vibration result: levels, eq. 13 and its standard error. */
typedef struct {
    psd_levels_t levels;
    double eps;              /* eq. 13 against the case's target (NAN without a target) */
    double eps_se;           /* standard error of eps from the record (NAN without a target) */
    double mount_peak;       /* the top mount's peak deflection on the rig over the analysed
                                record (sim_result_t.mount_peak), m */
    sim_tracking_t tracking; /* the rig's tracking of its command (sim_result_t.tracking) */
    vib_record_t rec;
    sim_stats_t stats;
} vib_result_t;

void vib_result_free(vib_result_t *r);

typedef struct vibration vibration_t;

/* with_target false skips the target (simulate/psd of a design only). */
int vibration_create(const case_t *c, bool with_target, vibration_t **out, err_t *e);
void vibration_free(vibration_t *v);

const excitation_t *vibration_excitation(const vibration_t *v);
/* NULL when created without a target. */
const psd_levels_t *vibration_target(const vibration_t *v);
/* Solver statistics of the baseline run (zero when the target is a file). */
const sim_stats_t *vibration_target_stats(const vibration_t *v);
/* How well the rig carried out the baseline's run (zeros when the target is
 * a file): sim_tracking_warning tells whether the target is a test at all. */
const sim_tracking_t *vibration_target_tracking(const vibration_t *v);
/* 1 and "PSD target (baseline design NAME): <sim_tracking_warning>" in buf
 * (n bytes) when the target's run (tracking t, of case c's baseline) did not
 * carry out its test; else 0, buf "".  The one wording of every command's
 * and the run log's target warning. */
int vibration_target_warning(const case_t *c, const sim_tracking_t *t, char *buf, size_t n);

/* Levels A_f of a design; full (may be NULL) receives the whole Welch spectrum
 * (free with spectrum_free), stats (may be NULL) the solver statistics. */
int vibration_levels(const vibration_t *v, const case_t *c, const design_t *d, psd_levels_t *out,
                     spectrum_t *full, sim_stats_t *stats, err_t *e);

/* eq. 13 between levels and target (same frequencies). */
double vibration_objective(const case_t *c, const psd_levels_t *a, const psd_levels_t *target);

/* Levels + objective in one call. */
int vibration_eps_psd(const vibration_t *v, const case_t *c, const design_t *d, double *eps,
                      psd_levels_t *levels, sim_stats_t *stats, err_t *e);

/* Simulate a design and fill out (free with vib_result_free, also on error).
 * out->eps is bit-identical to vibration_eps_psd; without a target eps and
 * eps_se are NAN but levels and rec are filled; a record of one Welch
 * segment has no standard error (eps_se NAN). */
int vibration_evaluate(const vibration_t *v, const case_t *c, const design_t *d, vib_result_t *out,
                       err_t *e);

/* The Welch segments of the rig record eps_PSD is computed from (the
 * excitation's record at its sample rate, the spectrum's segment and
 * overlap): its standard error needs 2 or more. */
int vibration_record_segments(const case_t *c);
/* The same at a record of record_s instead of the case's. */
int vibration_record_segments_at(const case_t *c, double record_s);

/* Standard error of eps from a record (see vibration.c for the estimator).
 * With the baseline target the target's own record is paired with it (the
 * target is random too); a file target is exact. */
int vibration_eps_se(const vibration_t *v, const case_t *c, const vib_record_t *r, double *se,
                     err_t *e);

/* The difference eps(a) - eps(b) of two designs run on this vibration_t's
 * excitation and its standard error, paired segment by segment (common random
 * numbers: most of the sampling error is shared and cancels).  Use it, not the
 * absolute standard errors, to decide whether two designs are tied. */
int vibration_paired_diff(const vibration_t *v, const case_t *c, const vib_result_t *a,
                          const vib_result_t *b, double *diff, double *se, err_t *e);

/* Read a (Hz, dB) CSV and interpolate it linearly at the case's eq. 13 frequencies. */
int vibration_read_target(const case_t *c, const char *path, psd_levels_t *out, err_t *e);

#endif
