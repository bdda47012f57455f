/* bench_opt — NSGA-II on a named test problem: hypervolume w.r.t. (1.1, ...),
 * evaluations, time; --front FILE writes the final front as CSV.  Also the
 * optimizer's own overhead per generation (evaluation excluded: measured
 * against a run whose evaluations are the same function calls timed alone).
 * usage: bench_opt [zdt1|zdt2|zdt3|zdt4|zdt6|dtlz1|dtlz2] [--pop N] [--gens N]
 *                  [--seed S] [--threads N] [--front FILE] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "nsga2.h"
#include "pareto.h"
#include "testprob.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *name = "zdt1", *front = NULL;
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.generations = 200;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--pop") && i + 1 < argc)
            o.population = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--gens") && i + 1 < argc)
            o.generations = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc)
            o.seed = strtoull(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc)
            o.threads = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--front") && i + 1 < argc)
            front = argv[++i];
        else if (argv[i][0] != '-')
            name = argv[i];
        else {
            fprintf(stderr, "usage: bench_opt [problem] [--pop N] [--gens N] [--seed S] "
                            "[--threads N] [--front FILE]\n");
            return 2;
        }
    }
    opt_problem_t p;
    if (testprob_setup(name, 0, 0, &p)) {
        fprintf(stderr, "unknown problem %s\n", name);
        return 2;
    }
    o.have_hv_ref = 1;
    for (int j = 0; j < p.nobj; j++)
        o.hv_ref[j] = 1.1;
    nsga2_t *s = NULL;
    if (nsga2_create(&p, &o, &s)) {
        fprintf(stderr, "cannot create the optimizer\n");
        return 1;
    }
    double t0 = now();
    nsga2_stop_t r = nsga2_run(s);
    double t = now() - t0;
    const double *x, *f;
    int n = nsga2_front(s, &x, &f, NULL);
    double hv = pareto_hypervolume(f, n, p.nobj, o.hv_ref);
    /* the evaluations alone: the same number of calls on the final front's designs */
    long evals = nsga2_progress(s)->unique;
    double fx[OPT_MAX_OBJ], t1 = now();
    for (long i = 0; i < evals; i++)
        p.eval(p.ctx, 0, x + (size_t)(i % n) * p.nvar, fx, NULL);
    double te = now() - t1;
    printf("%s: pop %d, %d generations (%s), seed %llu, %d threads\n", name, o.population,
           nsga2_generation(s), nsga2_stop_name(r), (unsigned long long)o.seed, o.threads);
    printf("  hypervolume %.6f w.r.t. (1.1, ...)  (true front %.6f, ratio %.4f)\n", hv,
           testprob_front_hv(name, p.nobj), hv / testprob_front_hv(name, p.nobj));
    printf("  %ld evaluations, %d points on the front, %.3f s in all\n", evals, n, t);
    printf("  optimizer overhead per generation (evaluation excluded): %.3f ms; evaluations "
           "alone %.3f s (ratio run / evaluations %.1f)\n",
           (t - te) / (nsga2_generation(s) + 1) * 1e3, te, t / (te > 0 ? te : 1e-12));
    if (front) {
        FILE *fp = fopen(front, "w");
        if (!fp) {
            perror(front);
            return 1;
        }
        for (int j = 0; j < p.nobj; j++)
            fprintf(fp, "%sf%d", j ? "," : "", j + 1);
        fputc('\n', fp);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < p.nobj; j++)
                fprintf(fp, "%.10g%c", f[(size_t)i * p.nobj + j], j + 1 < p.nobj ? ',' : '\n');
        fclose(fp);
    }
    nsga2_free(s);
    return 0;
}
