/* bench_psd_se — seed-to-seed spread of eps_PSD and of paired differences
 * against their standard errors estimated from each record (vibration.h),
 * for the Gaussian (D10) and multisine excitations at equal simulated time.
 * Not a test: run on demand,
 *   build/bench/bench_psd_se [record_s] [seeds] [first_seed] [kind]
 * (kind: gaussian | multisine | both, default both; record 2 s, 20 seeds from 1).
 * Designs: the issue 9 trio [3 7 3 4 1 10], [5 2 3 4 1 10], [3 7 2 10 1 10]. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "case_io.h"
#include "vibration.h"

#define NDES 3
static const char *const designs[NDES] = {"3,7,3,4,1,10", "5,2,3,4,1,10", "3,7,2,10,1,10"};

#define MAX_SEEDS 4000

typedef struct {
    double sum, sum2, se2;
    int n;
    double x[MAX_SEEDS], se[MAX_SEEDS]; /* each seed's, for the tail below */
} acc_t;

static void add(acc_t *a, double x, double se)
{
    a->sum += x;
    a->sum2 += x * x;
    a->se2 += se * se;
    if (a->n < MAX_SEEDS) {
        a->x[a->n] = x;
        a->se[a->n] = se;
    }
    a->n++;
}

/* The rms SE against the seed-to-seed spread says whether the SE is right on
 * average; a race's margin k needs its tail too: how often a seed's value is
 * more than k of its own SEs from the mean over the seeds (a normal with the
 * SE exact: 4.6 % at 2, 0.27 % at 3; Student's t with the jackknife's M - 1
 * degrees of freedom, M segments, is wider: with 3 segments 18 % and 9.5 %). */
static void print(const char *what, const acc_t *a)
{
    double m = a->sum / a->n, sd = sqrt(fmax(0, (a->sum2 - a->n * m * m) / (a->n - 1)));
    double rse = sqrt(a->se2 / a->n);
    int n = a->n < MAX_SEEDS ? a->n : MAX_SEEDS, over2 = 0, over3 = 0;
    for (int i = 0; i < n; i++) {
        double z = fabs(a->x[i] - m) / a->se[i];
        over2 += z > 2;
        over3 += z > 3;
    }
    printf("  %-22s mean %+.5f  seed sd %.5f  rms se %.5f  se/sd %.2f  beyond 2 se %.1f %%, "
           "3 se %.1f %%\n",
           what, m, sd, rse, rse / sd, 100.0 * over2 / n, 100.0 * over3 / n);
}

static int one_kind(const case_t *base, excitation_kind_t kind, int seeds, int first)
{
    case_t *c = malloc(sizeof *c);
    *c = *base;
    c->excitation.kind = kind;
    design_t d[NDES];
    err_t e = {0};
    for (int k = 0; k < NDES; k++) {
        int lv[CASE_NVARS];
        if (case_parse_levels(c, designs[k], lv, &e) || case_design_from_levels(c, lv, &d[k], &e)) {
            fprintf(stderr, "%s\n", e.msg);
            free(c);
            return 1;
        }
    }
    static acc_t eps[NDES], diff[2]; /* large: off the stack */
    memset(eps, 0, sizeof eps);
    memset(diff, 0, sizeof diff);
    clock_t t0 = clock();
    for (int s = first; s < first + seeds; s++) {
        c->excitation.seed = s;
        vibration_t *v = NULL;
        vib_result_t r[NDES];
        memset(r, 0, sizeof r);
        int rc = vibration_create(c, true, &v, &e);
        for (int k = 0; !rc && k < NDES; k++)
            rc = vibration_evaluate(v, c, &d[k], &r[k], &e);
        for (int k = 0; !rc && k < NDES; k++)
            add(&eps[k], r[k].eps, r[k].eps_se);
        for (int k = 1; !rc && k < NDES; k++) {
            double df, se;
            rc = vibration_paired_diff(v, c, &r[0], &r[k], &df, &se, &e);
            if (!rc)
                add(&diff[k - 1], df, se);
        }
        for (int k = 0; k < NDES; k++)
            vib_result_free(&r[k]);
        vibration_free(v);
        if (rc) {
            fprintf(stderr, "seed %d: %s\n", s, e.msg);
            free(c);
            return 1;
        }
    }
    printf("%s, record %g s, seeds %d..%d (%.1f s CPU)\n",
           kind == EXC_MULTISINE ? "multisine" : "gaussian", c->excitation.record, first,
           first + seeds - 1, (double)(clock() - t0) / CLOCKS_PER_SEC);
    char name[64];
    for (int k = 0; k < NDES; k++) {
        snprintf(name, sizeof name, "eps [%s]", designs[k]);
        print(name, &eps[k]);
    }
    for (int k = 1; k < NDES; k++) {
        snprintf(name, sizeof name, "eps A - [%s]", designs[k]);
        print(name, &diff[k - 1]);
    }
    free(c);
    return 0;
}

int main(int argc, char **argv)
{
    double record = argc > 1 ? atof(argv[1]) : 2.0;
    int seeds = argc > 2 ? atoi(argv[2]) : 20, first = argc > 3 ? atoi(argv[3]) : 1;
    const char *kind = argc > 4 ? argv[4] : "both";
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    if (!c || case_io_load_default(c, &e) != SO_OK || record <= 0 || seeds < 2) {
        fprintf(stderr, "usage: bench_psd_se [record_s] [seeds>=2] [first_seed] [kind] %s\n",
                e.msg);
        free(c);
        return 2;
    }
    c->excitation.record = record;
    int rc = 0;
    if (strcmp(kind, "multisine"))
        rc |= one_kind(c, EXC_GAUSSIAN, seeds, first);
    if (strcmp(kind, "gaussian"))
        rc |= one_kind(c, EXC_MULTISINE, seeds, first);
    free(c);
    return rc;
}
