/* cvp — a dyno's raw record (time, position, force samples) reduced to its
 * peak-velocity points, as dyno software reports a CVP ("constant velocity
 * peak") test: the velocity by central differences of the position, every
 * stroke (a half-cycle between two reversals of the velocity) one point, the
 * stroke's peak velocity and the force at it.  The strokes cut by the
 * record's start or end are left out: their peak may lie outside it. */
#ifndef SHOCKOPT_CVP_H
#define SHOCKOPT_CVP_H

#include "err.h"

/* A velocity below this share of the record's fastest |v| is taken as a
 * reversal, not a stroke: the noise of a stroke's turning point (and a
 * dwell between tests) does not split a stroke in two. */
#define CVP_REVERSAL_SHARE 0.02

typedef struct {
    double velocity; /* m/s, signed: rebound (extension) > 0 */
    double force;    /* N, at the peak velocity sample */
    int sample;      /* its index in the record */
    int start, end;  /* the stroke: samples start .. end - 1 */
} cvp_point_t;

/* dx/dt at sample i of the record: central differences inside, one-sided
 * at the ends (the velocity every point and cycle is found with). */
double cvp_velocity_at(const double *t, const double *x, int n, int i);

/* The points of the record t (s, strictly increasing), x (m), f (N), n
 * samples, into *out (malloc'd, *npts entries).  SO_OK; SO_ERR_INPUT when
 * time does not increase (naming the sample) or no whole stroke is in the
 * record; SO_ERR_RUN out of memory. */
int cvp_points(const double *t, const double *x, const double *f, int n, cvp_point_t **out,
               int *npts, err_t *e);

/* Two strokes in a row whose peak speeds agree within this share are one
 * sine cycle of a test point; a pair that differs more is the change from
 * one test point to the next (its strokes belong to two tests). */
#define CVP_CYCLE_SPEED_SHARE 0.05

/* One test point of the record: the last whole cycle of a run of cycles of
 * one peak speed and stroke (the settled one, as a dyno reports it). */
typedef struct {
    int start, end;   /* its samples: start .. end - 1 */
    double velocity;  /* m/s, the mean of its two strokes' peak speeds */
    double amplitude; /* m, half its position's range */
    double centre;    /* m, the middle of that range */
    int cycles;       /* whole cycles of the test point in the record */
} cvp_cycle_t;

/* The test points of a record from its strokes (cvp_points) and its n
 * positions x (m), into *out (malloc'd, *ncyc entries): each cycle runs from
 * the turning point before its first stroke to the one after its second.  SO_OK;
 * SO_ERR_INPUT when no two strokes make a cycle; SO_ERR_RUN out of memory. */
int cvp_cycles(const double *x, int n, const cvp_point_t *pts, int npts, cvp_cycle_t **out,
               int *ncyc, err_t *e);

#endif
