/* dyno_loop — the model on a sinusoidal damper dyno, one force-displacement
 * loop: what `shockopt dyno` reports at each band velocity and what a raw
 * record's loops are compared with (`compare --loops`), one simulation for
 * both. */
#ifndef SHOCKOPT_DYNO_LOOP_H
#define SHOCKOPT_DYNO_LOOP_H

#include "case.h"
#include "err.h"

/* Samples per cycle of a loop (the last cycle: DYNO_LOOP_SAMPLES + 1 with
 * both ends). */
#define DYNO_LOOP_SAMPLES 400

typedef struct {
    int n;             /* samples: the last cycle from the rebound x = 0 crossing */
    double *x, *v, *f; /* extension m, its rate m/s, force N (less the static gas
                          force where the case compensates it, as dynos report) */
    double frequency;  /* Hz */
    double amplitude;  /* m */
} dyno_loop_t;

/* The last of cycles (2..100) sine cycles x = A sin(2 pi f t) on the dyno.
 * SO_OK, or the solver's error with e set (out freed). */
int dyno_loop_run(const case_t *c, const design_t *d, double amplitude, double frequency,
                  int cycles, dyno_loop_t *out, err_t *e);
void dyno_loop_free(dyno_loop_t *l);

/* How far past a branch's end (a share of its stroke) dyno_loop_force_at
 * takes the force at the end: a sample of a record's turning point lies up
 * to a sampling step beyond the model's. */
#define DYNO_LOOP_REACH 0.01

/* The force at extension x on the branch moving with the sign of dir (> 0:
 * extending), linear between the samples around it; the branch's end value
 * up to DYNO_LOOP_REACH past its end; NAN farther out. */
double dyno_loop_force_at(const double *x, const double *v, const double *f, int n, double at,
                          int dir);

/* The loop's dissipated energy, J: the closed path integral of F dx over
 * the samples (trapezoids, the last joined to the first); > 0 for a damper
 * (force and velocity of one sign). */
double dyno_loop_energy(const double *x, const double *f, int n);

#endif
