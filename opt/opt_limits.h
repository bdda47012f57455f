/* opt_limits — the optimizer's limits, named once: the case schema, the
 * command line and the TUI all check against these. */
#ifndef OPT_LIMITS_H
#define OPT_LIMITS_H

#define OPT_MIN_POPULATION  4       /* binary tournaments need a few designs */
#define OPT_MAX_POPULATION  5000    /* non-dominated sorting's dominance table is 2N x 2N */
#define OPT_MAX_GENERATIONS 1000000 /* a week of generations at 0.5 s each */
#define OPT_MAX_THREADS     1024    /* worker threads (0 = all cores) */

#endif
