/* run_progress — what a run (study/run.h) reports while it goes: a plain
 * value (state, generation of total, evaluations, the front's best values,
 * rate and ETA, the MPI ranks' load), with no pointer in it, that a front end
 * renders and a reader of a run directory can be given as it is; and its one
 * text form, the progress line of run.log, of a pipe and (its leading fields,
 * cut to the width) of a terminal. */
#ifndef SHOCKOPT_RUN_PROGRESS_H
#define SHOCKOPT_RUN_PROGRESS_H

#include <stdbool.h>
#include <stddef.h>

#include "nsga2.h"

typedef enum { RUN_OPTIMIZE = 0, RUN_ENUMERATE = 1 } run_kind_t;

typedef enum {
    RUN_CREATED = 0, /* set up, nothing evaluated yet */
    RUN_SEEDING,     /* optimize: the weighted-sum runs of the first population */
    RUN_RUNNING,     /* the generations, or the enumeration */
    RUN_REFINING,    /* the front's contenders at the long record (study/refine.h) */
    RUN_FINISHED,    /* ended by its own rules, its files written */
    RUN_STOPPED,     /* cancelled: the files hold what was complete */
    RUN_FAILED       /* a generation, a file or the refine failed */
} run_state_t;

/* "created", "seeding", ..., "failed". */
const char *run_state_name(run_state_t s);

#define RUN_SHOW_RANKS 8 /* ranks listed one by one; with more, the lowest and the mean */

typedef struct {
    run_kind_t kind;
    run_state_t state;
    nsga2_stop_t stop; /* optimize: why the generations ended (NSGA2_RUNNING while they go) */
    int generation;    /* optimize: the last complete generation (-1: none yet) */
    int generations;   /* ... of the run's total */
    long evaluations;  /* requested, memo hits included (enumerate: designs evaluated) */
    long unique;       /* evaluated */
    double designs;    /* enumerate: designs in the space */
    int m;             /* objectives */
    int front_size;    /* feasible non-dominated designs found (after a refine: its front) */
    double hv;         /* optimize: the front's normalized hypervolume, in [0, 1] */
    double best[OPT_MAX_OBJ];
    double rate;         /* evaluations per second of this process */
    double elapsed, eta; /* s; eta not finite or < 0: not known */
    int refine_done, refine_total;
    int ranks, ranks_up;         /* MPI ranks and those taking part (1, 1: one process) */
    double busy[RUN_SHOW_RANKS]; /* % of the wall time each rank evaluated (a dropped one 0) */
    double busy_min, busy_mean;  /* % over all ranks */
} run_progress_t;

/* The progress line as fields in priority order (a terminal keeps the leading
 * ones that fit). */
#define RUN_LINE_FIELDS 12
typedef struct {
    char text[RUN_LINE_FIELDS][96];
    int n;
} run_line_t;

/* optimize: "gen 3", "front 12", "HV 0.61", "850 ev/s", "ETA 42 s", "best
 * ...", "... evaluations (... unique)", "... elapsed"; enumerate: "enumerate
 * 40 %", rate, ETA, "... of ... designs", elapsed; both then the ranks'
 * load with several ranks. */
void run_progress_line(const run_progress_t *p, run_line_t *line);
/* Whether p's hv is a measure: an optimization's, in its box; an enumeration
 * has none (its front is exact and no box is made: runs show said 0). */
bool run_progress_has_hv(const run_progress_t *p);
/* The leading fields of line whose join by ", " fits in width characters,
 * into out (size bytes; every field: width >= size). */
void run_line_join(const run_line_t *line, size_t width, char *out, size_t size);

#endif
