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

typedef struct vibration vibration_t;

/* with_target false skips the target (simulate/psd of a design only). */
int vibration_create(const case_t *c, bool with_target, vibration_t **out, err_t *e);
void vibration_free(vibration_t *v);

const excitation_t *vibration_excitation(const vibration_t *v);
/* NULL when created without a target. */
const psd_levels_t *vibration_target(const vibration_t *v);
/* Solver statistics of the baseline run (zero when the target is a file). */
const sim_stats_t *vibration_target_stats(const vibration_t *v);

/* Levels A_f of a design; full (may be NULL) receives the whole Welch spectrum
 * (free with spectrum_free), stats (may be NULL) the solver statistics. */
int vibration_levels(const vibration_t *v, const case_t *c, const design_t *d, psd_levels_t *out,
                     spectrum_t *full, sim_stats_t *stats, err_t *e);

/* eq. 13 between levels and target (same frequencies). */
double vibration_objective(const case_t *c, const psd_levels_t *a, const psd_levels_t *target);

/* Levels + objective in one call. */
int vibration_eps_psd(const vibration_t *v, const case_t *c, const design_t *d, double *eps,
                      psd_levels_t *levels, sim_stats_t *stats, err_t *e);

/* Read a (Hz, dB) CSV and interpolate it linearly at the case's eq. 13 frequencies. */
int vibration_read_target(const case_t *c, const char *path, psd_levels_t *out, err_t *e);

#endif
