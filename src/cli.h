/* cli — the subcommands of the shockopt command line.
 * Each returns the process exit status: 0 ok, 1 run failed, 2 bad usage/input.
 * Data goes to stdout, messages to stderr. */
#ifndef SHOCKOPT_CLI_H
#define SHOCKOPT_CLI_H

#include "case.h"

enum { EXIT_OK = 0, EXIT_RUN = 1, EXIT_USAGE = 2 };

int cli_case(int argc, char **argv);
int cli_eval(int argc, char **argv);
int cli_curves(int argc, char **argv);
int cli_fit(int argc, char **argv);
int cli_simulate(int argc, char **argv);
int cli_psd(int argc, char **argv);
int cli_dyno(int argc, char **argv);
int cli_compare(int argc, char **argv);
int cli_optimize(int argc, char **argv);
int cli_enumerate(int argc, char **argv);
int cli_rank(int argc, char **argv);
int cli_robust(int argc, char **argv);
int cli_sensitivity(int argc, char **argv);

/* Shared helpers (cli_eval.c). */
/* Load the case (NULL = built-in); prints the error; returns an exit status. */
int cli_load_case(const char *path, case_t *c);
/* Design from --design levels, --values (on top of the reference design) or,
 * with neither, the case's reference design.  label gets a printable name. */
int cli_pick_design(const case_t *c, const char *levels_opt, const char *values_opt, design_t *d,
                    int level[CASE_NVARS], bool *have_levels, char *label, size_t label_len);

#endif
