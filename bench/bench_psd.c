/* bench_psd — time per eps_PSD evaluation of #19 (one rig simulation, Welch,
 * eq. 13; the target spectrum is cached per case and not timed), median of
 * runs on one core, at several fidelities, against a reference run with a 4x
 * longer record and 10x tighter tolerances.  Not a test: run on demand,
 * build/bench/bench_psd [runs]. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "case_io.h"
#include "vibration.h"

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

typedef struct {
    const char *name;
    double record, rtol, atol_p;
} fidelity_t;

static int run(const case_t *base, const fidelity_t *f, const design_t *d, int runs, double *eps,
               double *median, double *rhs_per_s, double *steps_per_s)
{
    case_t *c = malloc(sizeof *c);
    *c = *base;
    c->excitation.record = f->record;
    c->solver.rtol = f->rtol;
    c->solver.atol_pressure = f->atol_p;
    vibration_t *v = NULL;
    err_t e = {0};
    if (vibration_create(c, true, &v, &e) != SO_OK) {
        fprintf(stderr, "%s: %s\n", f->name, e.msg);
        free(c);
        return 1;
    }
    double *t = malloc(sizeof(double) * (size_t)runs);
    sim_stats_t st = {0};
    for (int i = 0; i < runs; i++) {
        double t0 = now();
        if (vibration_eps_psd(v, c, d, eps, NULL, &st, &e) != SO_OK) {
            fprintf(stderr, "%s: %s\n", f->name, e.msg);
            return 1;
        }
        t[i] = now() - t0;
    }
    qsort(t, (size_t)runs, sizeof(double), cmp);
    *median = t[runs / 2];
    *rhs_per_s = (st.rhs_evals + st.lin_rhs_evals) / st.simulated;
    *steps_per_s = st.steps / st.simulated;
    free(t);
    vibration_free(v);
    free(c);
    return 0;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    if (runs < 5)
        runs = 5;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (case_io_load_default(c, &e) != SO_OK) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    const int level[6] = {3, 7, 3, 4, 1, 8};
    design_t d;
    case_design_from_levels(c, level, &d, NULL);
    /* reference: 4x the shipped record, 10x tighter tolerances */
    const fidelity_t ref = {"reference: 4x record, rtol/10", 4 * c->excitation.record,
                            c->solver.rtol / 10, c->solver.atol_pressure / 10};
    const fidelity_t fid[] = {
        {"shipped case (default)", c->excitation.record, c->solver.rtol, c->solver.atol_pressure},
        {"MODEL.md: 8 s, rtol 1e-5", 8.0, 1e-5, 10.0},
        {"8 s, rtol 1e-4", 8.0, 1e-4, 100.0},
        {"4 s, rtol 1e-4", 4.0, 1e-4, 100.0},
        {"3 s, rtol 1e-4", 3.0, 1e-4, 100.0},
        {"2 s, rtol 1e-4", 2.0, 1e-4, 100.0},
        {"2 s, rtol 1e-3", 2.0, 1e-3, 1000.0},
    };
    double eps_ref, t_ref, rhs_ref, steps_ref;
    if (run(c, &ref, &d, 1, &eps_ref, &t_ref, &rhs_ref, &steps_ref))
        return 1;
    printf("eps_PSD of #19 per fidelity (median of %d runs, one core; target cached)\n", runs);
    printf("  %-28s eps %.4f  %8.1f ms  %7.0f rhs/s  %6.0f steps/s\n", ref.name, eps_ref,
           t_ref * 1e3, rhs_ref, steps_ref);
    double base_t = 0;
    for (size_t i = 0; i < sizeof fid / sizeof fid[0]; i++) {
        double eps, t, rhs, steps;
        if (run(c, &fid[i], &d, runs, &eps, &t, &rhs, &steps))
            return 1;
        if (i == 0)
            base_t = t;
        printf("  %-28s eps %.4f  %8.1f ms  %7.0f rhs/s  %6.0f steps/s  |d eps| %.4f  time "
               "ratio %.2f\n",
               fid[i].name, eps, t * 1e3, rhs, steps,
               eps - eps_ref < 0 ? eps_ref - eps : eps - eps_ref, t / base_t);
    }
    free(c);
    return 0;
}
