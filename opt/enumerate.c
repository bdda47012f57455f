#include "enumerate.h"

#include <stdlib.h>
#include <string.h>

long opt_enumerate(const opt_problem_t *p, opt_pool_t *pool, int batch, opt_memo_t *memo,
                   atomic_int *cancel, void (*progress)(long done, double total, void *arg),
                   void *arg)
{
    if (!opt_problem_discrete(p))
        return -1;
    if (batch < 1)
        batch = 256;
    double total = opt_problem_space_size(p);
    double *x = malloc(sizeof(double) * (size_t)batch * p->nvar);
    double *f = malloc(sizeof(double) * (size_t)batch * p->nobj);
    double *g = malloc(sizeof(double) * (size_t)batch * (p->ncon ? p->ncon : 1));
    int *st = malloc(sizeof(int) * (size_t)batch);
    int level[OPT_MAX_VARS] = {0};
    long done = 0;
    int more = 1;
    while (more && !(cancel && atomic_load(cancel))) {
        int n = 0;
        while (more && n < batch) {
            for (int j = 0; j < p->nvar; j++)
                x[(size_t)n * p->nvar + j] = level[j];
            n++;
            /* odometer: the first variable changes fastest */
            int j = 0;
            while (j < p->nvar && ++level[j] == p->levels[j])
                level[j++] = 0;
            more = j < p->nvar;
        }
        opt_pool_evaluate(pool, p, n, x, f, g, st, cancel);
        for (int i = 0; i < n; i++) {
            if (st[i] == OPT_CANCELLED)
                continue;
            opt_memo_add(memo, x + (size_t)i * p->nvar, f + (size_t)i * p->nobj,
                         g + (size_t)i * p->ncon, st[i]);
            done++;
        }
        if (progress)
            progress(done, total, arg);
    }
    free(x);
    free(f);
    free(g);
    free(st);
    return done;
}
