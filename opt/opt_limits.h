/* opt_limits — the optimizer's limits, named once: the case schema, the
 * command line and the TUI all check against these. */
#ifndef OPT_LIMITS_H
#define OPT_LIMITS_H

#define OPT_MIN_POPULATION  4       /* binary tournaments need a few designs */
/* Memory is O(N), but sorting 2N points with 3 or more objectives costs up
 * to m (2N)^2 / 2 comparisons a generation when most points share a front:
 * at 50 000 that is ~10^10 (tens of seconds a generation), beyond which a
 * run is better split; indices stay far from INT_MAX. */
#define OPT_MAX_POPULATION  50000
#define OPT_MAX_GENERATIONS 1000000 /* a week of generations at 0.5 s each */
#define OPT_MAX_THREADS     1024    /* worker threads (0 = all cores) */

#endif
