#include "rank.h"

#include <math.h>
#include <stdlib.h>

static void ranges(const double *f, int n, int m, double *lo, double *span)
{
    for (int j = 0; j < m; j++) {
        double a = INFINITY, b = -INFINITY;
        for (int i = 0; i < n; i++) {
            a = fmin(a, f[(size_t)i * m + j]);
            b = fmax(b, f[(size_t)i * m + j]);
        }
        lo[j] = a;
        span[j] = b > a ? b - a : 1.0;
    }
}

void rank_minkowski(const double *f, int n, int m, const double *p0, double c, int normalize,
                    double *d)
{
    double lo[16], span[16];
    ranges(f, n, m, lo, span);
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < m; j++) {
            double a = f[(size_t)i * m + j], b = p0[j];
            if (normalize) {
                a = (a - lo[j]) / span[j];
                b = (b - lo[j]) / span[j];
            }
            double t = fabs(a - b);
            acc = isinf(c) ? fmax(acc, t) : acc + pow(t, c); /* eq. 10, per solution */
        }
        d[i] = isinf(c) ? acc : pow(acc, 1.0 / c);
    }
}

void rank_minkowski_normalized(const double *f, int n, int m, const double *p0, double c, double *d)
{
    double span[16];
    for (int j = 0; j < m; j++) {
        span[j] = 0;
        for (int i = 0; i < n; i++)
            span[j] = fmax(span[j], fabs(f[(size_t)i * m + j] - p0[j]));
    }
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < m; j++) {
            double t = span[j] > 0 ? fabs(f[(size_t)i * m + j] - p0[j]) / span[j] : 0.0;
            acc = isinf(c) ? fmax(acc, t) : acc + pow(t, c); /* eq. 10, normalized */
        }
        d[i] = isinf(c) ? acc : pow(acc, 1.0 / c);
    }
}

void rank_order(const double *score, int n, int *order)
{
    for (int i = 0; i < n; i++)
        order[i] = i;
    for (int a = 1; a < n; a++) {
        int v = order[a], b = a - 1;
        while (b >= 0 && score[order[b]] > score[v]) {
            order[b + 1] = order[b];
            b--;
        }
        order[b + 1] = v;
    }
}

void rank_weighted_sum(const double *f, int n, int m, const double *w, int normalize, double *s)
{
    double lo[16], span[16];
    ranges(f, n, m, lo, span);
    for (int i = 0; i < n; i++) {
        s[i] = 0;
        for (int j = 0; j < m; j++) {
            double a = f[(size_t)i * m + j];
            s[i] += w[j] * (normalize ? (a - lo[j]) / span[j] : a); /* eq. 2 */
        }
    }
}
