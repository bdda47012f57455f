/* spectrum — Welch power spectral density with FFTW3 (MODEL.md §8). */
#ifndef SHOCKOPT_SPECTRUM_H
#define SHOCKOPT_SPECTRUM_H

#include "err.h"

typedef struct {
    int nbins;    /* segment/2 + 1 */
    double df;    /* Hz */
    double *freq; /* Hz */
    double *psd;  /* one-sided density, units^2/Hz */
    int segments;
} spectrum_t;

/* Welch estimate of x (n samples at fs): segments of seg samples, Hann
 * window, overlap fraction, each segment's mean removed, one-sided density
 * (so sum psd * df = variance).  out owns its arrays: spectrum_free(). */
int spectrum_welch(const double *x, int n, double fs, int seg, double overlap, spectrum_t *out,
                   err_t *e);
void spectrum_free(spectrum_t *s);

/* A_f in dB (10 log10 of the mean density of the bins within +-halfwidth of
 * each f = f_lo, f_lo + step, ..., f_hi).  Returns the number of points
 * written (at most max). */
int spectrum_band_levels(const spectrum_t *s, double f_lo, double f_hi, double step,
                         double halfwidth, double *freq, double *db, int max);

/* Frequency of the highest density between f_lo and f_hi. */
double spectrum_peak(const spectrum_t *s, double f_lo, double f_hi);

#endif
