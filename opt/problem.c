#include "problem.h"

int opt_problem_discrete(const opt_problem_t *p)
{
    for (int j = 0; j < p->nvar; j++)
        if (p->levels[j] <= 0)
            return 0;
    return 1;
}

double opt_problem_space_size(const opt_problem_t *p)
{
    double n = 1;
    for (int j = 0; j < p->nvar; j++)
        n *= p->levels[j] > 0 ? p->levels[j] : 1;
    return n;
}
