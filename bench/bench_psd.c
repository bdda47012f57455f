/* bench_psd — cost of one eps_PSD evaluation of #19 (one rig simulation,
 * Welch, eq. 13; the target spectrum is cached per case and not timed),
 * median CPU time of runs, per evaluation and per simulated second, at
 * several fidelities, against a reference at the long record with rtol 1e-7;
 * with the standard error of eps_PSD from the record (vibration_evaluate:
 * Welch-segment jackknife), timed with it.
 * Not a test: run on demand, build/bench/bench_psd [runs] [long record, s]. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "case_io.h"
#include "units.h"
#include "vibration.h"

/* CPU time of the process: the runs are single-threaded, and on a shared
 * machine wall time mostly measures the other processes. */
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct {
    char name[64];
    double record, rtol, atol_p;
} fidelity_t;

typedef struct {
    double eps, eps_se, median, simulated; /* -, -, s, s */
    sim_stats_t stats;
} measure_t;

static int run(const case_t *base, const fidelity_t *f, const design_t *d, int runs, measure_t *m)
{
    case_t *c = malloc(sizeof *c);
    double *t = malloc(sizeof(double) * (size_t)runs);
    vibration_t *v = NULL;
    err_t e = {0};
    int rc = 1;
    if (!c || !t)
        goto done;
    *c = *base;
    c->excitation.record = f->record;
    c->solver.rtol = f->rtol;
    c->solver.atol_pressure = f->atol_p;
    if (vibration_create(c, true, &v, &e) != SO_OK)
        goto done;
    for (int i = 0; i < runs; i++) {
        vib_result_t r;
        double t0 = now();
        int bad = vibration_evaluate(v, c, d, &r, &e) != SO_OK;
        t[i] = now() - t0;
        m->eps = r.eps;
        m->eps_se = r.eps_se;
        m->stats = r.stats;
        vib_result_free(&r);
        if (bad)
            goto done;
    }
    qsort(t, (size_t)runs, sizeof(double), cmp);
    m->median = t[runs / 2];
    m->simulated = m->stats.simulated;
    rc = 0;
done:
    if (rc)
        fprintf(stderr, "%s: %s\n", f->name, e.msg[0] ? e.msg : "out of memory");
    vibration_free(v);
    free(t);
    free(c);
    return rc;
}

static void print_row(const char *name, const measure_t *m, double eps_ref)
{
    const sim_stats_t *s = &m->stats;
    printf("  %-30s eps %.4f +- %.4f (se)  |d| %.4f  %8.1f ms  %6.2f ms per simulated s  "
           "%6.0f steps/s  %6.0f rhs/s\n",
           name, m->eps, m->eps_se, m->eps > eps_ref ? m->eps - eps_ref : eps_ref - m->eps,
           m->median / MS, m->median / MS / m->simulated, s->steps / m->simulated,
           (s->rhs_evals + s->lin_rhs_evals) / m->simulated);
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 5;
    double long_record = argc > 2 ? atof(argv[2]) : 32.0;
    if (runs < 3)
        runs = 3;
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (!c || case_io_load_default(c, &e) != SO_OK) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    const int level[6] = {3, 7, 3, 4, 1, 8};
    design_t d;
    case_design_from_levels(c, level, &d, NULL);
    const solver_params_t *sp = &c->solver;
    /* reference: the long record at rtol 1e-7 (atol scaled with it) */
    fidelity_t ref = {"", long_record, 1e-7, sp->atol_pressure * 1e-7 / sp->rtol};
    snprintf(ref.name, sizeof ref.name, "reference: %g s, rtol 1e-7", long_record);
    fidelity_t fid[] = {
        {"", long_record, sp->rtol, sp->atol_pressure},
        {"shipped case (default)", c->excitation.record, sp->rtol, sp->atol_pressure},
        {"8 s, rtol 1e-5", 8.0, 1e-5, 10.0},
        {"8 s, rtol 1e-4", 8.0, 1e-4, 100.0},
        {"2 s, rtol 1e-3", 2.0, 1e-3, 1000.0},
    };
    snprintf(fid[0].name, sizeof fid[0].name, "long record: %g s, shipped rtol", long_record);
    measure_t mr;
    if (run(c, &ref, &d, 1, &mr))
        return 1;
    printf("eps_PSD of #19 per fidelity (median of %d runs, CPU time; target cached)\n", runs);
    print_row(ref.name, &mr, mr.eps);
    for (size_t i = 0; i < sizeof fid / sizeof fid[0]; i++) {
        measure_t m;
        if (run(c, &fid[i], &d, runs, &m))
            return 1;
        print_row(fid[i].name, &m, mr.eps);
    }
    free(c);
    return 0;
}
