/* bench_eval — time one design's quasi-static evaluation (12 band forces, 6
 * stresses, fatigue life, eps_DF, eps_S, constraints), median over runs.
 * Baseline in the same run: the evaluation with the damper (valve network,
 * GSL workspaces) built once and reused, so the ratio shows the set-up cost;
 * then through the per-direction cache, on a miss (a fresh cache) and on a
 * hit.  Not a test: run on demand, e.g. build/bench/bench_eval [runs]. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "case_io.h"
#include "evaluate.h"
#include "units.h"
#include "valve_net.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The per-direction cache: a miss (a fresh cache, both directions computed)
 * and a hit; returns a checksum. */
static double time_cache(const case_t *c, const design_t *d, int runs)
{
    double *t_miss = malloc(sizeof(double) * (size_t)runs);
    double *t_hit = malloc(sizeof(double) * (size_t)runs);
    qs_cache_t *warm = NULL;
    eval_qs_t r;
    double sink = 0;
    qs_cache_create(&warm, NULL);
    evaluate_quasi_static_cached(c, d, warm, &r, NULL);
    for (int i = 0; i < runs; i++) {
        qs_cache_t *cold = NULL;
        qs_cache_create(&cold, NULL);
        double t0 = now();
        evaluate_quasi_static_cached(c, d, cold, &r, NULL);
        double t1 = now();
        evaluate_quasi_static_cached(c, d, warm, &r, NULL);
        double t2 = now();
        qs_cache_free(cold);
        t_miss[i] = t1 - t0;
        t_hit[i] = t2 - t1;
        sink += r.eps_df;
    }
    qs_cache_free(warm);
    qsort(t_miss, (size_t)runs, sizeof(double), cmp);
    qsort(t_hit, (size_t)runs, sizeof(double), cmp);
    printf("  cached, miss:       median %8.1f us\n", t_miss[runs / 2] / US);
    printf("  cached, hit:        median %8.2f us  (miss / hit %.0f)\n", t_hit[runs / 2] / US,
           t_miss[runs / 2] / t_hit[runs / 2]);
    free(t_miss);
    free(t_hit);
    return sink;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 2000;
    if (runs < 10)
        runs = 10;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (case_io_load_default(c, &e) != SO_OK) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    const int level[6] = {3, 7, 3, 4, 1, 8};
    design_t d;
    case_design_from_levels(c, level, &d, NULL);
    double *t_full = malloc(sizeof(double) * (size_t)runs);
    double *t_reuse = malloc(sizeof(double) * (size_t)runs);
    damper_t *dm = NULL;
    damper_create(c, &d, &dm, NULL);
    eval_qs_t r;
    double sink = 0;
    for (int i = 0; i < runs; i++) {
        double t0 = now();
        evaluate_quasi_static(c, &d, &r, NULL);
        double t1 = now();
        evaluate_quasi_static_with(c, &d, dm, &r, NULL);
        double t2 = now();
        t_full[i] = t1 - t0;
        t_reuse[i] = t2 - t1;
        sink += r.eps_df;
    }
    qsort(t_full, (size_t)runs, sizeof(double), cmp);
    qsort(t_reuse, (size_t)runs, sizeof(double), cmp);
    double mf = t_full[runs / 2], mr = t_reuse[runs / 2];
    printf("quasi-static evaluation of #19 (18 operating points), %d runs, one core\n", runs);
    printf("  create + evaluate:  median %8.1f us  (p10 %.1f, p90 %.1f)\n", mf / US,
           t_full[runs / 10] / US, t_full[runs * 9 / 10] / US);
    printf("  evaluate (reused):  median %8.1f us  (baseline)\n", mr / US);
    printf("  ratio create+evaluate / baseline: %.3f\n", mf / mr);
    sink += time_cache(c, &d, runs);
    /* the valve look-up table each rig simulation builds (MODEL.md §4) */
    valve_net_t *net = NULL;
    valve_net_create(c, &d, &net, NULL);
    double *t_lut = malloc(sizeof(double) * 50);
    for (int i = 0; i < 50; i++) {
        valve_lut_t *l = NULL;
        double t0 = now();
        valve_lut_create(net, c->solver.lut_points, VALVE_LUT_DP_MAX, &l, NULL);
        t_lut[i] = now() - t0;
        valve_lut_free(l);
    }
    qsort(t_lut, 50, sizeof(double), cmp);
    printf("  valve look-up table (%d points x 2 directions): median %.2f ms\n",
           c->solver.lut_points, t_lut[25] / MS);
    free(t_lut);
    valve_net_free(net);
    printf("  (checksum %.6g)\n", sink / runs);
    damper_free(dm);
    free(t_full);
    free(t_reuse);
    free(c);
    return 0;
}
