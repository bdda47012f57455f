/* shockopt — design a monotube shock absorber by simulation and
 * multi-objective optimization.  This file only dispatches subcommands. */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "tui.h"

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command_t;

static const command_t commands[] = {
    {"tui", NULL, "the terminal front end (also: shockopt with no arguments)"},
    {"eval", cli_eval, "evaluate one design: band forces, stresses, life, objectives"},
    {"curves", cli_curves, "force-velocity curve of a design on a fine grid (CSV)"},
    {"optimize", cli_optimize,
     "NSGA-II over the design space: Pareto front, ranked, to a directory"},
    {"enumerate", cli_enumerate, "every design of the space: the exact Pareto front"},
    {"rank", cli_rank, "re-rank a pareto.csv (Minkowski c, reference, preferences)"},
    {"psd", cli_psd, "rod-acceleration spectrum on the rig against the target (CSV)"},
    {"simulate", cli_simulate, "time series of one rig simulation (CSV)"},
    {"dyno", cli_dyno, "sinusoidal dyno: force at peak velocity and force-displacement loops"},
    {"compare", cli_compare, "model against a measured force-velocity table or spectrum"},
    {"fit", cli_fit, "calibrate one direction's valve geometry to target forces"},
    {"robust", cli_robust, "yield and force percentiles under manufacturing scatter"},
    {"sensitivity", cli_sensitivity, "Sobol indices and elasticities w.r.t. the scatter"},
    {"case", cli_case, "check, show, write the default, or save a case file"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: shockopt COMMAND [OPTIONS]   (shockopt COMMAND --help for details)\n\n"
               "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\nWithout -c CASE every command uses the built-in case (the paper's,\n"
               "share/cases/paper.cfg). Exit status: 0 ok, 1 run failed, 2 bad usage or input.\n");
}

int main(int argc, char **argv)
{
    /* GSL's default error handler aborts the process; every GSL call here checks
     * its status instead, so a failed solve fails one design, never the run.
     * (A process-wide GSL setting, made once before any thread starts.) */
    gsl_set_error_handler_off();
    if (argc < 2) {
        /* `shockopt` alone: the TUI on the built-in case, when there is a terminal */
        if (isatty(STDIN_FILENO) && isatty(STDOUT_FILENO))
            return tui_main(0, argv);
        usage(stdout);
        return EXIT_OK;
    }
    if (!strcmp(argv[1], "tui"))
        return tui_main(argc - 1, argv + 1);
    if (argv[1][0] == '-' && strcmp(argv[1], "--help") && strcmp(argv[1], "-h") &&
        strcmp(argv[1], "--version"))
        return tui_main(argc, argv); /* shockopt --ascii, shockopt -c CASE, ... */
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("shockopt %s\n", SHOCKOPT_VERSION);
        return EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (commands[i].run && !strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "shockopt: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return EXIT_USAGE;
}
