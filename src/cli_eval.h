/* cli_eval — the reports of shockopt eval (internal to src/): text, side by
 * side, CSV and JSON. */
#ifndef SHOCKOPT_CLI_EVAL_H
#define SHOCKOPT_CLI_EVAL_H

#include <stdio.h>

#include "case.h"
#include "cli.h"
#include "damper_problem.h"
#include "evaluate.h"
#include "simulate.h"

/* The vibration part of an evaluation (eq. 13). */
typedef struct {
    bool wanted, ok;
    double eps, eps_se; /* eq. 13 and its standard error from the record */
    /* against the first design of a side-by-side run (paired: a design after
     * the first): eps - eps(first) and its paired standard error from the
     * per-segment differences on the common excitation (vibration_paired_diff),
     * NAN where either design's eps_PSD or the pairing failed */
    bool paired;
    double delta, delta_se;
    double mount_peak;       /* the top mount's peak deflection on the rig, m */
    sim_tracking_t tracking; /* how well the rig carried out the design's test */
    /* ... and the target's (the baseline's run; zeros when the target is a
     * file or was not made) */
    sim_tracking_t target_tracking;
    sim_stats_t stats;
    char error[1024];
} psd_part_t;

/* One design of an eval run. */
typedef struct {
    char label[256];
    int level[CASE_NVARS];
    bool have_levels;
    bool qs_ok; /* the quasi-static part succeeded */
    eval_qs_t r;
    psd_part_t psd;
} eval_one_t;

/* The scalar results of a design, by row of the side-by-side table (and of
 * report's table). */
typedef struct {
    char name[64];
    char unit[16];
    double v;
    bool own_delta; /* the delta cell is delta, not v - the first design's v */
    double delta;
    char text[16]; /* non-empty: the cell's text in place of v (feasible: "not judged") */
} eval_item_t;

enum { EVAL_MAX_ITEMS = 2 * CASE_MAX_BAND_ROWS + 2 * CASE_MAX_STRESS_V + 16 };

/* The rows of one design into it (EVAL_MAX_ITEMS at most): the objectives,
 * eps_PSD's standard error, mount travel, critical stress, life, discs,
 * points in band and feasible, then the band forces and the stresses.
 * Returns the count. */
int eval_report_items(const case_t *c, const eval_one_t *one, eval_item_t *it);

/* The design's verdict on the case's constraints (dp_verdict): the rig's
 * from its psd part. */
dp_verdict_t eval_verdict(const case_t *c, const eval_one_t *one);

void eval_report_text(FILE *f, const case_t *c, const char *case_name, const eval_one_t *one);
/* The designs side by side: one row per quantity, delta = design - the first. */
void eval_report_side_by_side(FILE *f, const case_t *c, const char *case_name,
                              const eval_one_t *all, int n);
/* The CSV header line; with_design: a leading design column. */
void eval_report_csv_header(FILE *f, int with_design);
/* Tidy rows of one design; design (NULL: no design column) names it. */
void eval_report_csv(FILE *f, const case_t *c, const eval_one_t *one, const char *design);
/* The designs as one JSON object with the case's digest: SO_OK, or the
 * digest's error (out of memory) with e set and nothing written. */
int eval_report_json(FILE *f, const case_t *c, const char *case_name, const eval_one_t *all, int n,
                     err_t *e);

/* eval --designs FILE (cli_eval_batch.c): the command line eval parsed. */
typedef struct {
    const char *case_path, *designs, *out;
    const cli_sets_t *sets;
    int no_psd;
    long threads;
    /* for the header lines (cli_csv_header) */
    int argc;
    char **argv;
    const cli_command_t *cmd;
} eval_batch_args_t;
int eval_batch(const eval_batch_args_t *a);

#endif
