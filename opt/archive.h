/* archive — every feasible non-dominated design found, exactly, at a cost
 * that does not grow with evaluations x archive size.
 *
 * Two objectives: the front kept sorted by f1 (f2 then strictly decreases),
 * so an insert is a binary search plus the removal of the run of members it
 * dominates (Jaszkiewicz & Lust 2018 call this the "sorted list" archive).
 * Three or more: lazy (as in their "lazy" variant): candidates are appended
 * and the non-dominated ones filtered out when read, and whenever the
 * candidates outgrow twice the last filtered front, with pareto_filter
 * (O(n log n) for three objectives by Kung's sweep) -- O(E log E) over a run
 * of E insertions, where an ND-tree would need far more code for the same
 * result: NSGA-II reads the archive at most once a generation.
 *
 * A design equal in objectives to a member is not added (the first is kept);
 * members come out in the order they were added. */
#ifndef OPT_ARCHIVE_H
#define OPT_ARCHIVE_H

#include "err.h"

typedef struct opt_archive opt_archive_t;

int opt_archive_create(int nvar, int nobj, int ncon, opt_archive_t **out, err_t *e);
void opt_archive_free(opt_archive_t *a);

/* Offer a feasible design (objectives with a NaN are refused).  SO_OK, or
 * SO_ERR_RUN when out of memory (the archive is then unchanged). */
int opt_archive_add(opt_archive_t *a, const double *x, const double *f, const double *g, err_t *e);

/* The members, contiguous n x nvar, n x nobj, n x ncon (g may be NULL), valid
 * until the next add.  Returns n, or -1 when out of memory (then e is set). */
int opt_archive_get(opt_archive_t *a, const double **x, const double **f, const double **g,
                    err_t *e);

/* Remove every member. */
void opt_archive_clear(opt_archive_t *a);

#endif
