/* excitation — the seeded band-limited random position command (MODEL.md §7).
 *
 * Gaussian white noise (splitmix64 + polar Box-Muller: the same numbers on every
 * platform) through an even-order Butterworth low-pass (bilinear transform with
 * prewarping, cascaded biquads) after a pre-roll, scaled by the filter's
 * theoretical noise gain to the case's standard deviation (never per record,
 * D10), faded in with a raised cosine and interpolated by a C2 cubic spline
 * (GSL) for the integrator.  Same seed, same signal: every design of a run sees
 * the same command (common random numbers).  Read-only after creation, so one
 * excitation may be shared by threads.
 *
 * kind = multisine (issue 9): a random-phase multisine instead, flat amplitude
 * at the lines k / T up to the cutoff, the same rms (sigma), T = the analysed
 * record so the record holds one whole period (leakage-free spectrum of the
 * command); the amplitude scatter of Gaussian noise is absent.  Unlike the
 * Butterworth noise it has no content above the cutoff. */
#ifndef SHOCKOPT_EXCITATION_H
#define SHOCKOPT_EXCITATION_H

#include <stdint.h>

#include "case.h"

typedef struct excitation excitation_t;

/* A command of the given duration (s) from t = 0. */
int excitation_create(const excitation_params_t *p, double duration, excitation_t **out, err_t *e);
void excitation_free(excitation_t *x);

/* The Butterworth noise filter's slowest decay rate, 1/s: the real part of
 * its least damped pole, 2 pi cutoff sin(pi / (2 order)) (analog poles; the
 * prewarped bilinear transform keeps them for cutoff << sample rate).  Its
 * impulse response, and the start from rest the pre-roll discards, fall off
 * as exp(-rate t). */
double excitation_filter_decay(const excitation_params_t *p);
/* The pre-roll the Gaussian command needs: the start from rest down to
 * EXCITATION_SETTLED of the response (the case check refuses less). */
#define EXCITATION_SETTLED 1e-3
double excitation_preroll_needed(const excitation_params_t *p);

/* The Butterworth filter's noise gain, sqrt(sum h^2) of its impulse
 * response (the Gaussian command is scaled by sigma / gain, D10). */
int excitation_noise_gain(const excitation_params_t *p, double *gain, err_t *e);

/* The multisine period (s) for these parameters (the record), or SO_ERR_INPUT
 * if the record is not a whole number of samples or holds no line. */
int excitation_multisine_period(const excitation_params_t *p, double *out, err_t *e);

/* Command position r(t) (m) and velocity (m/s) at time t (clamped to the record). */
void excitation_eval(const excitation_t *x, double t, double *r, double *rdot);

/* The sampled command (n samples at the case's sample rate, fade-in applied). */
const double *excitation_samples(const excitation_t *x, int *n);

/* splitmix64 step, exposed for tests. */
uint64_t excitation_splitmix64(uint64_t *state);

/* Standard normal deviates from the seeded generator (polar Box-Muller). */
void excitation_gaussian(uint64_t seed, double *out, int n);

/* Butterworth low-pass as cascaded biquads: fills order/2 sections of
 * (b0, b1, b2, a1, a2) for the cutoff and sample rate. */
int excitation_butterworth(int order, double cutoff, double fs, double (*sos)[5], err_t *e);

/* Filter x in place with the cascade (direct form II transposed). */
void excitation_filter(const double (*sos)[5], int nsec, double *x, int n);

#endif
