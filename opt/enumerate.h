/* enumerate — every design of a discrete space, evaluated in batches through
 * the pool: the exact Pareto set, for verification and for small spaces. */
#ifndef OPT_ENUMERATE_H
#define OPT_ENUMERATE_H

#include <stdatomic.h>

#include "err.h"
#include "memo.h"
#include "pool.h"
#include "problem.h"

/* Evaluate all designs (batch designs at a time) into memo (created by the
 * caller with the problem's sizes); *done gets the number evaluated.  Stops
 * early when *cancel is set.  SO_OK, or SO_ERR_INPUT (not all-discrete) /
 * SO_ERR_RUN (out of memory) with e set. */
int opt_enumerate(const opt_problem_t *p, opt_pool_t *pool, int batch, opt_memo_t *memo,
                  atomic_int *cancel, void (*progress)(long done, double total, void *arg),
                  void *arg, long *done, err_t *e);

#endif
