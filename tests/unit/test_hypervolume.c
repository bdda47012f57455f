/* opt/pareto_hv: the hypervolume of 4, 5 and 6 objectives (WFG) against
 * three brute forces that share nothing with it: cell counting on integer
 * points (exact), inclusion-exclusion over every subset of a small set, and
 * the grid of all coordinates on random fronts; closed forms, a slice of a
 * 3-objective set, objective order, and what adds nothing.  The 2- and
 * 3-objective results are test_opt's (hypervolume_closed_forms,
 * hypervolume_random_vs_brute), unchanged, as is its NSGA-II run of four
 * objectives (four_objective_progress_hv). */
#include "test_util.h"

#include <string.h>

#include "pareto.h"
#include "rng.h"

enum { MMAX = 6, NMAX = 40 };

/* the number of unit cells [c, c + 1) of [0, K)^m that some point weakly
 * dominates (p <= c): the exact volume of integer points, ref = K */
static long cells_covered(const double *f, int n, int m, int K)
{
    long count = 0, total = 1;
    for (int j = 0; j < m; j++)
        total *= K;
    for (long id = 0; id < total; id++) {
        int c[MMAX];
        long r = id;
        for (int j = 0; j < m; j++, r /= K)
            c[j] = (int)(r % K);
        for (int i = 0; i < n; i++) {
            int in = 1;
            for (int j = 0; j < m && in; j++)
                in = f[i * m + j] <= c[j];
            if (in) {
                count++;
                break;
            }
        }
    }
    return count;
}

/* Inclusion-exclusion: the union of the boxes [p_i, ref] is the signed sum
 * over every non-empty subset of the volume of their intersection, the box
 * [max of the subset, ref]. */
static double inclusion_exclusion(const double *f, int n, int m, const double *ref)
{
    double sum = 0;
    for (unsigned s = 1; s < 1u << n; s++) {
        double v = 1;
        int bits = 0;
        for (int j = 0; j < m; j++) {
            double hi = -INFINITY;
            for (int i = 0; i < n; i++)
                if (s >> i & 1)
                    hi = fmax(hi, f[i * m + j]);
            v *= fmax(ref[j] - hi, 0);
        }
        for (unsigned t = s; t; t >>= 1)
            bits += (int)(t & 1);
        sum += bits % 2 ? v : -v;
    }
    return sum;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The grid of all coordinates: each cell between consecutive coordinates of
 * every objective is covered or not as a whole; summed exactly so. */
static double grid_of_coordinates(const double *f, int n, int m, const double *ref)
{
    double c[MMAX][NMAX + 1];
    int nc[MMAX];
    for (int j = 0; j < m; j++) {
        nc[j] = 0;
        for (int i = 0; i < n; i++)
            if (f[i * m + j] < ref[j])
                c[j][nc[j]++] = f[i * m + j];
        c[j][nc[j]++] = ref[j];
        qsort(c[j], (size_t)nc[j], sizeof(double), cmp_double);
    }
    long total = 1;
    for (int j = 0; j < m; j++)
        total *= nc[j] - 1;
    double vol = 0;
    for (long id = 0; id < total; id++) {
        int a[MMAX];
        long r = id;
        for (int j = 0; j < m; j++) {
            a[j] = (int)(r % (nc[j] - 1));
            r /= nc[j] - 1;
        }
        int covered = 0;
        for (int i = 0; i < n && !covered; i++) {
            int in = 1;
            for (int j = 0; j < m && in; j++)
                in = f[i * m + j] <= c[j][a[j]] && f[i * m + j] < ref[j];
            covered = in;
        }
        if (covered) {
            double v = 1;
            for (int j = 0; j < m; j++)
                v *= c[j][a[j] + 1] - c[j][a[j]];
            vol += v;
        }
    }
    return vol;
}

static void integer_points_vs_cell_count(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 7, 0, 0);
    for (int trial = 0; trial < 60; trial++) {
        int m = 4 + trial % 3, K = m == 4 ? 7 : m == 5 ? 5 : 4, n = 1 + opt_rng_int(&r, 30);
        double f[NMAX * MMAX], ref[MMAX];
        for (int j = 0; j < m; j++)
            ref[j] = K;
        for (int i = 0; i < n * m; i++) /* K and K + 1: on and beyond the reference */
            f[i] = opt_rng_int(&r, K + 2);
        long want = cells_covered(f, n, m, K);
        double got = pareto_hypervolume(f, n, m, ref);
        if (got != (double)want)
            fail_msg("m = %d, n = %d, K = %d: %.17g, cells %ld", m, n, K, got, want);
    }
}

static void small_sets_vs_inclusion_exclusion(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 11, 0, 0);
    for (int trial = 0; trial < 60; trial++) {
        int m = 4 + trial % 2, n = 1 + opt_rng_int(&r, 12);
        double f[12 * MMAX], ref[MMAX];
        for (int j = 0; j < m; j++)
            ref[j] = 1 + 0.1 * j;
        for (int i = 0; i < n * m; i++)
            f[i] = opt_rng_uniform(&r) * 1.05;
        assert_close(pareto_hypervolume(f, n, m, ref), inclusion_exclusion(f, n, m, ref), 1e-12,
                     1e-15);
    }
}

/* points on the unit sphere's positive part: all mutually non-dominated */
static void sphere_front(opt_rng_t *r, double *f, int n, int m)
{
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int j = 0; j < m; j++) {
            double g = opt_rng_uniform(r) + 1e-3;
            f[i * m + j] = g;
            s += g * g;
        }
        for (int j = 0; j < m; j++)
            f[i * m + j] /= sqrt(s);
    }
}

static void random_fronts_vs_grid(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 3, 0, 0);
    const int sizes[][2] = {{4, 20}, {4, 25}, {5, 12}, {5, 14}, {6, 8}, {6, 9}};
    for (size_t t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        int m = sizes[t][0], n = sizes[t][1];
        double f[NMAX * MMAX], ref[MMAX];
        sphere_front(&r, f, n, m);
        if (t % 2) /* some of them beyond the reference, and a dominated copy */
            for (int j = 0; j < m; j++) {
                f[j] = 1.2;
                f[m + j] = f[2 * m + j] + 0.01;
            }
        for (int j = 0; j < m; j++)
            ref[j] = 1.1;
        double want = grid_of_coordinates(f, n, m, ref);
        assert_true(want > 0.1);
        assert_close(pareto_hypervolume(f, n, m, ref), want, 1e-12, 0);
    }
}

static void closed_forms_and_invariances(void **state)
{
    (void)state;
    const double r4[] = {1, 1, 1, 1}, r5[] = {1, 1, 1, 1, 1};
    assert_close(pareto_hypervolume((double[]){0.5, 0.5, 0.5, 0.5}, 1, 4, r4), 0.0625, 1e-15, 0);
    /* m axis points p_k = 0.5 but 0 at k: (m + 1) / 2^m (m = 3: test_opt's 0.5) */
    for (int m = 4; m <= 6; m++) {
        double f[MMAX * MMAX], ref[MMAX];
        for (int k = 0; k < m; k++) {
            ref[k] = 1;
            for (int j = 0; j < m; j++)
                f[k * m + j] = j == k ? 0 : 0.5;
        }
        assert_close(pareto_hypervolume(f, m, m, ref), (m + 1) / pow(2, m), 1e-14, 0);
    }
    /* nothing: no point, a point on or beyond the reference, and the same
     * volume with dominated points and copies added */
    assert_true(pareto_hypervolume(NULL, 0, 4, r4) == 0);
    assert_true(pareto_hypervolume((double[]){0.5, 0.5, 1, 0.5}, 1, 4, r4) == 0);
    const double two[] = {0.2, 0.6, 0.4, 0.3, 0.6, 0.2, 0.3, 0.4, 0.1, 0.9, 0.1, 0.9, 0.5, 0.5};
    const double more[] = {0.2, 0.6, 0.4, 0.3, 0.6, 0.2, 0.3, 0.4, 0.1, 0.9, 0.1, 0.9,
                           0.5, 0.5, 0.2, 0.6, 0.4, 0.3, 0.7, 0.7, 0.5, 0.5, 0.2, 0.9,
                           0.1, 0.9, 0.6, 0.5, 0.2, 0.6, 0.4, 0.3, 0.6, 0.2, 0.3};
    assert_close(pareto_hypervolume(more, 5, 7, (double[]){1, 1, 1, 1, 1, 1, 1}),
                 pareto_hypervolume(two, 2, 7, (double[]){1, 1, 1, 1, 1, 1, 1}), 1e-14, 0);
    /* a slice: a constant fourth objective c gives (1 - c) times the 3-objective volume */
    opt_rng_t r;
    opt_rng_seed(&r, 5, 0, 0);
    double f3[30 * 3], f4[30 * 4], f5[30 * 5], g5[30 * 5];
    sphere_front(&r, f3, 30, 3);
    for (int i = 0; i < 30; i++) {
        memcpy(f4 + 4 * i, f3 + 3 * i, sizeof(double) * 3);
        f4[4 * i + 3] = 0.25;
    }
    assert_close(pareto_hypervolume(f4, 30, 4, r4),
                 0.75 * pareto_hypervolume(f3, 30, 3, (double[]){1, 1, 1}), 1e-13, 0);
    /* the order of the objectives does not matter */
    sphere_front(&r, f5, 30, 5);
    for (int i = 0; i < 30; i++)
        for (int j = 0; j < 5; j++)
            g5[i * 5 + j] = f5[i * 5 + (j + 2) % 5];
    assert_close(pareto_hypervolume(f5, 30, 5, r5), pareto_hypervolume(g5, 30, 5, r5), 1e-13, 0);
    assert_true(pareto_hypervolume(f5, 30, 0, r5) < 0);
}

/* The 3-objective sweep orders its points totally (z, then y, then x), so
 * the same front in any order gives the same bits: ties in z were left to
 * the C library's qsort, whose order of equal keys is its own (found by
 * review). */
static void ties_give_the_same_bits_in_any_order(void **state)
{
    (void)state;
    enum { N = 300 };
    double f[3 * N], g[3 * N];
    opt_rng_t r;
    opt_rng_seed(&r, 7, 1, 1);
    for (int i = 0; i < N; i++) {
        f[3 * i] = opt_rng_uniform(&r);
        f[3 * i + 1] = opt_rng_uniform(&r);
        f[3 * i + 2] = 0.1 * (1 + i % 3); /* three z values: ties everywhere */
    }
    const double ref[3] = {1.1, 1.1, 1.1};
    double hv = pareto_hypervolume(f, N, 3, ref);
    assert_true(hv > 0);
    for (int t = 0; t < 5; t++) {
        memcpy(g, f, sizeof f);
        for (int i = N - 1; i > 0; i--) { /* Fisher-Yates */
            int j = opt_rng_int(&r, i + 1);
            for (int k = 0; k < 3; k++) {
                double tmp = g[3 * i + k];
                g[3 * i + k] = g[3 * j + k];
                g[3 * j + k] = tmp;
            }
        }
        double h = pareto_hypervolume(g, N, 3, ref);
        assert_memory_equal(&h, &hv, sizeof h);
    }
    /* and WFG's sort of 4 objectives: ties in its first column (found by
     * review: left to qsort) */
    enum { M = 60 };
    double f4[4 * M], g4[4 * M];
    for (int i = 0; i < M; i++) {
        f4[4 * i] = 0.1 * (1 + i % 4); /* four values: ties everywhere */
        double a = opt_rng_uniform(&r), b = opt_rng_uniform(&r), s = a + b + 0.5;
        f4[4 * i + 1] = a / s;
        f4[4 * i + 2] = b / s;
        f4[4 * i + 3] = 0.5 / s - 0.1 * (i % 4); /* a trade-off with the first column */
    }
    const double ref4[4] = {1.1, 1.1, 1.1, 1.1};
    double hv4 = pareto_hypervolume(f4, M, 4, ref4);
    assert_true(hv4 > 0);
    for (int t = 0; t < 20; t++) {
        memcpy(g4, f4, sizeof f4);
        for (int i = M - 1; i > 0; i--) {
            int j = opt_rng_int(&r, i + 1);
            for (int k = 0; k < 4; k++) {
                double tmp = g4[4 * i + k];
                g4[4 * i + k] = g4[4 * j + k];
                g4[4 * j + k] = tmp;
            }
        }
        double h = pareto_hypervolume(g4, M, 4, ref4);
        assert_memory_equal(&h, &hv4, sizeof h);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(integer_points_vs_cell_count),
        cmocka_unit_test(small_sets_vs_inclusion_exclusion),
        cmocka_unit_test(random_fronts_vs_grid),
        cmocka_unit_test(ties_give_the_same_bits_in_any_order),
        cmocka_unit_test(closed_forms_and_invariances),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
