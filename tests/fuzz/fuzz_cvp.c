/* libFuzzer target: a dyno's raw record reduced to its strokes and test
 * points (study/cvp.c: cvp_points, cvp_cycles; issue 24 item 4's "raw
 * records" reader past the CSV, which fuzz_csv_table covers) and the loop
 * arithmetic on them (study/dyno_loop.c: dyno_loop_force_at, _energy).  The
 * input is the record itself, 6 bytes a sample: a time step (1..256 units
 * of 1 ms, so time increases), a position and a force (signed 16 bits), so
 * that every input is a record and the fuzzer works on its shape.  Checked:
 * every stroke and cycle lies inside the record, in order, with finite
 * numbers; the loop functions never read outside the samples. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cvp.h"
#include "dyno_loop.h"

static int16_t s16(const uint8_t *p)
{
    return (int16_t)((uint16_t)p[0] << 8 | p[1]);
}

static void check_points(const cvp_point_t *p, int k, int n)
{
    for (int i = 0; i < k; i++) {
        /* a whole stroke: not cut by the record's ends, its peak inside it */
        if (!(p[i].start > 0 && p[i].start < p[i].end && p[i].end < n &&
              p[i].sample >= p[i].start && p[i].sample < p[i].end && isfinite(p[i].velocity) &&
              isfinite(p[i].force) && p[i].velocity != 0))
            abort();
        if (i && p[i].start < p[i - 1].end)
            abort(); /* in order, not overlapping */
    }
}

static void check_cycles(const cvp_cycle_t *c, int m, int n, int npts)
{
    if (m < 1 || m > npts / 2 + 1)
        abort();
    for (int i = 0; i < m; i++)
        if (!(c[i].start >= 0 && c[i].start < c[i].end && c[i].end <= n &&
              c[i].velocity > 0 && isfinite(c[i].velocity) && c[i].amplitude >= 0 &&
              isfinite(c[i].amplitude) && isfinite(c[i].centre) && c[i].cycles >= 1))
            abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int n = (int)(size / 6);
    if (n > 20000)
        n = 20000;
    double *t = malloc(sizeof *t * (size_t)(n + 1)), *x = malloc(sizeof *x * (size_t)(n + 1)),
           *f = malloc(sizeof *f * (size_t)(n + 1));
    if (!t || !x || !f)
        abort();
    double now = 0;
    for (int i = 0; i < n; i++) {
        const uint8_t *p = data + 6 * (size_t)i;
        now += (1 + p[0]) * 1e-3;
        t[i] = now;
        x[i] = s16(p + 1) * 1e-5; /* +-0.33 m */
        f[i] = s16(p + 3) * 0.1 + p[5];
    }
    cvp_point_t *pts = NULL;
    int k = 0;
    err_t e = {0};
    if (cvp_points(t, x, f, n, &pts, &k, &e) == SO_OK) {
        if (k < 1 || k > n)
            abort();
        check_points(pts, k, n);
        cvp_cycle_t *cyc = NULL;
        int m = 0;
        err_t ce = {0};
        if (cvp_cycles(x, n, pts, k, &cyc, &m, &ce) == SO_OK) {
            check_cycles(cyc, m, n, k);
            for (int i = 0; i < m; i++) { /* the loop arithmetic on the record's own samples */
                const cvp_cycle_t *y = &cyc[i];
                int len = y->end - y->start;
                double *v = malloc(sizeof *v * (size_t)len);
                if (!v)
                    abort();
                for (int j = 0; j < len; j++)
                    v[j] = cvp_velocity_at(t, x, n, y->start + j);
                (void)dyno_loop_energy(x + y->start, f + y->start, len);
                (void)dyno_loop_force_at(x + y->start, v, f + y->start, len, y->centre, 1);
                (void)dyno_loop_force_at(x + y->start, v, f + y->start, len,
                                         y->centre + y->amplitude, -1);
                free(v);
            }
            free(cyc);
        } else if (!ce.msg[0]) {
            abort();
        }
        free(pts);
    } else if (!e.msg[0] || pts) {
        abort();
    }
    free(t);
    free(x);
    free(f);
    return 0;
}
