/* shockopt — design a monotube shock absorber by simulation and
 * multi-objective optimization.  This file only dispatches subcommands. */
#include <errno.h>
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
    {"sweep", cli_sweep, "one design over a grid of case values (--set KEY=A:B:N), tidy CSV"},
    {"plot", cli_plot, "the TUI's text plots (curves, psd, front, stress, s-N) on stdout"},
    {"case", cli_case, "check, show, write the default, or save a case file"},
};

static void usage(FILE *f)
{
    fprintf(f, "usage: shockopt COMMAND [OPTIONS]   (shockopt COMMAND --help for details)\n\n"
               "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\nWithout -c CASE every command uses the built-in case (the paper's,\n"
               "share/cases/paper.cfg). Exit status: 0 ok, 1 run failed, 2 bad usage or input,\n"
               "130 / 143 optimize or enumerate stopped by SIGINT (Ctrl-C) / SIGTERM after\n"
               "writing its results.\n");
}

static const command_t *find_command(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(name, commands[i].name))
            return &commands[i];
    return NULL;
}

static int is_version(const char *a)
{
    return !strcmp(a, "--version") || !strcmp(a, "-V");
}

/* The TUI needs a terminal on stdin and stdout: without one it could never
 * read a key. */
static int run_tui(int argc, char **argv)
{
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fprintf(stderr, "shockopt tui: standard input and output must be a terminal (the "
                        "terminal UI); for scripts use a command, e.g. shockopt eval\n"
                        "Try 'shockopt --help'\n");
        return EXIT_USAGE;
    }
    return tui_main(argc, argv);
}

/* Every output is checked: a write error on stdout (a full disk, /dev/full)
 * fails the command, naming it. */
static int finish(const char *sub, int rc)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "shockopt%s%s: standard output: write error: %s\n", sub ? " " : "",
                sub ? sub : "", strerror(errno ? errno : EIO));
        return rc == EXIT_OK ? EXIT_RUN : rc;
    }
    return rc;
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
        return finish(NULL, EXIT_OK);
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        (!strcmp(argv[1], "help") && argc == 2)) {
        usage(stdout);
        return finish(NULL, EXIT_OK);
    }
    if (is_version(argv[1])) {
        printf("shockopt %s\n", SHOCKOPT_VERSION);
        return finish(NULL, EXIT_OK);
    }
    if (!strcmp(argv[1], "help")) { /* shockopt help SUB = shockopt SUB --help */
        const command_t *c = find_command(argv[2]);
        if (!c) {
            fprintf(stderr, "shockopt: unknown command '%s'\nTry 'shockopt --help'\n", argv[2]);
            return EXIT_USAGE;
        }
        if (!c->run) {
            printf("usage: shockopt tui [-c CASE] [--ascii] [--mono] [--no-mouse]\n\n%s\n",
                   c->summary);
            return finish(NULL, EXIT_OK);
        }
        char name[64], help[] = "--help";
        snprintf(name, sizeof name, "shockopt %s", c->name);
        char *sub_argv[] = {name, help, NULL};
        return finish(c->name, c->run(2, sub_argv));
    }
    if (argv[1][0] == '-') {
        /* shockopt --ascii, shockopt -c CASE: the TUI; an option before a
         * command (shockopt -c x.cfg eval) is refused, not run as the TUI */
        for (int i = 2; i < argc; i++)
            if (find_command(argv[i]) && strcmp(argv[i - 1], "-c") &&
                strcmp(argv[i - 1], "--case")) {
                fprintf(stderr,
                        "shockopt: options go after the command: shockopt %s %s ...\n"
                        "Try 'shockopt %s --help'\n",
                        argv[i], argv[1], argv[i]);
                return EXIT_USAGE;
            }
        return run_tui(argc, argv);
    }
    if (!strcmp(argv[1], "tui"))
        return run_tui(argc - 1, argv + 1);
    const command_t *c = find_command(argv[1]);
    if (!c) {
        fprintf(stderr, "shockopt: unknown command '%s'\nTry 'shockopt --help'\n", argv[1]);
        return EXIT_USAGE;
    }
    /* SUB --version / -V, for every command */
    for (int i = 2; i < argc && strcmp(argv[i], "--"); i++)
        if (is_version(argv[i])) {
            printf("shockopt %s\n", SHOCKOPT_VERSION);
            return finish(c->name, EXIT_OK);
        }
    /* getopt's own messages then read "shockopt SUB: ..." */
    char name[64];
    snprintf(name, sizeof name, "shockopt %s", c->name);
    argv[1] = name;
    return finish(c->name, c->run(argc - 1, argv + 1));
}
