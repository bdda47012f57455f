/* bench_robust — `shockopt robust`'s Monte Carlo (study/robust) on one core:
 * samples per second for one design (default #19, 10 000 samples, the case's
 * tolerances), CPU and wall time, median over runs; then the per-stack yield
 * of optimizer.min_yield for the same design from a fresh cache (both stacks
 * computed: what one new design costs) and from a warm one (a design whose
 * stacks were seen: the common case inside enumerate).  Not a test: run on
 * demand, e.g. build/bench/bench_robust [runs] [samples] [design]. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "case_io.h"
#include "robust.h"

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    long samples = argc > 2 ? atol(argv[2]) : 10000;
    const char *name = argc > 3 ? argv[3] : "19";
    if (runs < 1 || runs > 100 || samples < 16)
        return fprintf(stderr, "usage: bench_robust [runs 1..100] [samples >= 16] [design]\n"), 2;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    design_t d;
    int k;
    if (!c || case_io_load_default(c, &e) || (k = case_find_design(c, name)) < 0 ||
        case_design_from_levels(c, c->design[k].level, &d, &e))
        return fprintf(stderr, "bench_robust: %s\n", e.msg[0] ? e.msg : "no such design"), 1;
    double *cpu = malloc(sizeof(double) * (size_t)runs),
           *wall = malloc(sizeof(double) * (size_t)runs);
    robust_result_t r;
    robust_options_t o = {samples, 1, 1};
    for (int i = 0; i < runs; i++) {
        double c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID), w0 = clock_s(CLOCK_MONOTONIC);
        if (robust_run(c, &d, &o, &r, &e))
            return fprintf(stderr, "bench_robust: %s\n", e.msg), 1;
        cpu[i] = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        wall[i] = clock_s(CLOCK_MONOTONIC) - w0;
    }
    qsort(cpu, (size_t)runs, sizeof *cpu, cmp);
    qsort(wall, (size_t)runs, sizeof *wall, cmp);
    printf("robust_run #%s, %ld samples, 1 thread, %d runs: CPU median %.3f s (min %.3f, max "
           "%.3f), wall median %.3f s; %.0f samples/s of CPU; yield %.4f\n",
           name, samples, runs, cpu[runs / 2], cpu[0], cpu[runs - 1], wall[runs / 2],
           samples / cpu[runs / 2], r.yield);
    /* the per-stack yield: a fresh cache (two stacks computed), then warm */
    robust_yield_cache_t *y;
    double yc, c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    if (robust_yield_cache_create(c, samples, 1, &y, &e) || robust_yield_cached(y, &d, &yc, &e))
        return fprintf(stderr, "bench_robust: %s\n", e.msg), 1;
    double cold = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    int reps = 10000;
    c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (int i = 0; i < reps; i++)
        robust_yield_cached(y, &d, &yc, &e);
    double warm = (clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0) / reps;
    printf("per-stack yield, %ld samples: fresh cache %.3f s CPU (%.0f stack samples/s), warm "
           "%.2f us; yield %.4f (Monte Carlo %.4f)\n",
           samples, cold, 2 * samples / cold, warm * 1e6, yc, r.yield);
    robust_yield_cache_free(y);
    free(cpu);
    free(wall);
    free(c);
    return 0;
}
