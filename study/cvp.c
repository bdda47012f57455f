/* cvp — peak-velocity points of a raw dyno record (cvp.h). */
#include "cvp.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

/* dx/dt at sample i: central differences inside, one-sided at the ends
 * (second order on uneven steps is not needed: dynos sample at a fixed
 * rate, and the peak of a stroke is never at the record's edge). */
double cvp_velocity_at(const double *t, const double *x, int n, int i)
{
    int a = i > 0 ? i - 1 : 0, b = i < n - 1 ? i + 1 : n - 1;
    return (x[b] - x[a]) / (t[b] - t[a]);
}

int cvp_points(const double *t, const double *x, const double *f, int n, cvp_point_t **out,
               int *npts, err_t *e)
{
    *out = NULL;
    *npts = 0;
    if (n < 3)
        return err_set(e, SO_ERR_INPUT, "a record of %d samples: no stroke in it", n);
    for (int i = 1; i < n; i++)
        if (!(t[i] > t[i - 1]))
            return err_set(e, SO_ERR_INPUT, "sample %d: time %.9g s does not follow %.9g s", i + 1,
                           t[i], t[i - 1]);
    double *v = malloc(sizeof *v * (size_t)n);
    /* a stroke may be one sample long (the velocity's sign alternating):
     * at most n strokes */
    cvp_point_t *p = malloc(sizeof *p * (size_t)n);
    if (!v || !p) {
        free(v);
        free(p);
        return err_set(e, SO_ERR_RUN, "out of memory for a record of %d samples", n);
    }
    double top = 0;
    for (int i = 0; i < n; i++) {
        v[i] = cvp_velocity_at(t, x, n, i);
        top = fmax(top, fabs(v[i]));
    }
    double slow = CVP_REVERSAL_SHARE * top;
    /* strokes: maximal runs of samples with |v| > slow and one sign; a run
     * touching the record's first or last sample is cut by it */
    int k = 0;
    for (int i = 0; i < n;) {
        if (!(fabs(v[i]) > slow)) {
            i++;
            continue;
        }
        int s = v[i] > 0 ? 1 : -1, start = i, peak = i;
        while (i < n && fabs(v[i]) > slow && (v[i] > 0 ? 1 : -1) == s) {
            if (fabs(v[i]) > fabs(v[peak]))
                peak = i;
            i++;
        }
        if (start > 0 && i < n)
            p[k++] = (cvp_point_t){v[peak], f[peak], peak, start, i};
    }
    free(v);
    if (k == 0) {
        free(p);
        return err_set(e, SO_ERR_INPUT,
                       "no whole stroke in the record (%d samples): a stroke runs from one "
                       "reversal of the velocity to the next",
                       n);
    }
    *out = p;
    *npts = k;
    return SO_OK;
}

/* The sample in [lo, hi] where x is lowest (dir < 0) or highest: the
 * reversal between two strokes. */
static int reversal(const double *x, int lo, int hi, int dir)
{
    int r = lo;
    for (int i = lo + 1; i <= hi; i++)
        if (dir > 0 ? x[i] > x[r] : x[i] < x[r])
            r = i;
    return r;
}

/* The cycle of strokes pts[i] and pts[i + 1] (opposite signs): from the
 * reversal before the first to the one after the second (the samples
 * between two strokes, slower than the reversal share, belong to the
 * cycle: its stroke reaches them). */
static cvp_cycle_t cycle_of(const double *x, int n, const cvp_point_t *pts, int npts, int i)
{
    const cvp_point_t *a = &pts[i], *b = &pts[i + 1];
    int before = i > 0 ? pts[i - 1].end : 0, after = i + 2 < npts ? pts[i + 2].start : n - 1;
    int dir = a->velocity > 0 ? 1 : -1; /* a rises from a low turning point, or falls */
    int start = reversal(x, before < a->start ? before : a->start, a->start, -dir);
    int end = reversal(x, b->end - 1, after > b->end - 1 ? after : b->end - 1, -dir) + 1;
    double lo = x[start], hi = lo;
    for (int k = start; k < end; k++) {
        lo = fmin(lo, x[k]);
        hi = fmax(hi, x[k]);
    }
    return (cvp_cycle_t){
        start,           end, 0.5 * (fabs(a->velocity) + fabs(b->velocity)), 0.5 * (hi - lo),
        0.5 * (hi + lo), 1};
}

static bool same_test(const cvp_cycle_t *p, const cvp_cycle_t *q)
{
    return fabs(p->velocity - q->velocity) <= CVP_CYCLE_SPEED_SHARE * p->velocity &&
           fabs(p->amplitude - q->amplitude) <= CVP_CYCLE_SPEED_SHARE * p->amplitude;
}

int cvp_cycles(const double *x, int n, const cvp_point_t *pts, int npts, cvp_cycle_t **out,
               int *ncyc, err_t *e)
{
    *out = NULL;
    *ncyc = 0;
    cvp_cycle_t *c = malloc(sizeof *c * (size_t)(npts / 2 + 1));
    if (!c)
        return err_set(e, SO_ERR_RUN, "out of memory for %d strokes", npts);
    int k = 0;
    for (int i = 0; i + 1 < npts;) {
        const cvp_point_t *a = &pts[i], *b = &pts[i + 1];
        double va = fabs(a->velocity), vb = fabs(b->velocity);
        /* a cycle: two strokes of opposite sign, of one peak speed */
        if ((a->velocity > 0) == (b->velocity > 0) ||
            fabs(va - vb) > CVP_CYCLE_SPEED_SHARE * fmax(va, vb)) {
            i++;
            continue;
        }
        cvp_cycle_t y = cycle_of(x, n, pts, npts, i);
        if (k > 0 && same_test(&c[k - 1], &y)) { /* the test's later cycle replaces it */
            y.cycles = c[k - 1].cycles + 1;
            c[k - 1] = y;
        } else {
            c[k++] = y;
        }
        i += 2;
    }
    if (k == 0) {
        free(c);
        return err_set(e, SO_ERR_INPUT,
                       "no whole cycle in the record (%d strokes): a cycle is two strokes of "
                       "opposite direction and one peak speed",
                       npts);
    }
    *out = c;
    *ncyc = k;
    return SO_OK;
}
