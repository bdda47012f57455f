/* shockopt — design a monotube shock absorber by simulation and
 * multi-objective optimization.  This file dispatches the subcommands and
 * is the TUI's command-line front end. */
#include <errno.h>
#include <stdbool.h>
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_complete.h"
#include "tui.h"

/* ---------------------------------------------------------------- tui */

typedef struct {
    const char *case_path, *runs_dir;
    bool ascii, mono, no_mouse;
    cli_list_t runs;
} tui_args_t;

static const cli_option_t opt_mono = {
    .type = CLI_FLAG,
    .name = "mono",
    .help = "no colours (the default on a terminal without them, or with NO_COLOR set)"};
static const cli_option_t opt_no_mouse = {
    .type = CLI_FLAG,
    .name = "no-mouse",
    .help = "leave the mouse to the terminal (its own selection)"};

static const cli_option_t opt_run = {
    .type = CLI_STRING,
    .name = "run",
    .argh = "DIR",
    .help = "a run directory (optimize --out DIR, a detached run, one of the runs folder): "
            "followed, its front on Optimize and Pareto, listed on the Runs screen; without "
            "-c its case (DIR/result.cfg) is the TUI's (repeatable: all listed, the first "
            "followed)",
    .flags = CLI_F_NO_SETTING,
    .max = 16};

static const cli_use_t tui_options[] = {
    {&cli_opt_case, CLI_AT(tui_args_t, case_path),
     .help = "case file (default: the built-in paper case)"},
    {&cli_opt_ascii, CLI_AT(tui_args_t, ascii),
     .help = "plots and marks in 7-bit characters (the default in a non-UTF-8 locale)"},
    {&opt_mono, CLI_AT(tui_args_t, mono)},
    {&opt_no_mouse, CLI_AT(tui_args_t, no_mouse)},
    {&opt_run, CLI_AT(tui_args_t, runs)},
    {&cli_opt_runs_dir, CLI_AT(tui_args_t, runs_dir)},
    {.opt = NULL}};

/* The TUI needs a terminal on stdin and stdout: without one it could never
 * read a key (--help needs none). */
static int run_tui(int argc, char **argv)
{
    tui_args_t t = {0};
    int rc = cli_parse(&cli_cmd_tui, argc, argv, &t, NULL);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fprintf(stderr, "shockopt tui: standard input and output must be a terminal (the "
                        "terminal UI); for scripts use a command, e.g. shockopt eval\n"
                        "Try 'shockopt --help'\n");
        return EXIT_USAGE;
    }
    return tui_main(&(tui_options_t){t.case_path, t.ascii, t.mono, !t.no_mouse, t.runs_dir,
                                     t.runs.n, t.runs.item});
}

const cli_command_t cli_cmd_tui = {
    .name = "tui",
    .summary = "the terminal front end (also: shockopt with no arguments)",
    .run = run_tui,
    .about = "The terminal front end (also `shockopt` alone): Design, Bands, Model, Optimize,\n"
             "Pareto, Plots, Runs and Sensitivity screens; F1 or ? lists every key.  An\n"
             "optimization started here is a process of its own in the runs folder: closing\n"
             "the TUI, q or a dropped connection leave it going (the Runs screen, F8 or J,\n"
             "lists the runs).  A finished optimization's front is also saved in\n"
             "shockopt-tui-DATE-TIME/.  ESCDELAY is 25 ms unless the environment sets it.\n",
    .options = tui_options};

/* ---------------------------------------------------------------- dispatch */

/* Every command, in the order of `shockopt --help` (cli_options.h). */
const cli_command_t *const cli_commands[] = {
    &cli_cmd_tui,     &cli_cmd_eval,   &cli_cmd_curves, &cli_cmd_optimize,    &cli_cmd_enumerate,
    &cli_cmd_runs,    &cli_cmd_rank,   &cli_cmd_psd,    &cli_cmd_simulate,    &cli_cmd_dyno,
    &cli_cmd_compare, &cli_cmd_fit,    &cli_cmd_robust, &cli_cmd_sensitivity, &cli_cmd_sweep,
    &cli_cmd_plot,    &cli_cmd_report, &cli_cmd_case,   &cli_cmd_doubt,       NULL,
};

static void usage(FILE *f)
{
    fprintf(f, "usage: shockopt COMMAND [OPTIONS]   (shockopt COMMAND --help for details)\n\n"
               "commands:\n");
    for (const cli_command_t *const *c = cli_commands; *c; c++)
        fprintf(f, "  %-8s %s\n", (*c)->name, (*c)->summary);
    fprintf(f, "\nWithout -c CASE every command uses the built-in case (the paper's,\n"
               "share/cases/paper.cfg). Exit status: 0 ok, 1 run failed, 2 bad usage or input,\n"
               "130 / 143 optimize or enumerate stopped by SIGINT (Ctrl-C) / SIGTERM after\n"
               "writing its results.\n");
}

static int is_version(const char *a)
{
    return !strcmp(a, "--version") || !strcmp(a, "-V");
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
            return tui_main(&(tui_options_t){NULL, false, false, true, NULL, 0, NULL});
        usage(stdout);
        return finish(NULL, EXIT_OK);
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") ||
        (!strcmp(argv[1], "help") && argc == 2)) {
        usage(stdout);
        return finish(NULL, EXIT_OK);
    }
    if (!strcmp(argv[1], CLI_COMPLETE_COMMAND)) /* the shell's completion asks */
        return finish(NULL, cli_complete(stdout, argc - 2, argv + 2));
    if (is_version(argv[1])) {
        cli_version(stdout);
        return finish(NULL, EXIT_OK);
    }
    if (!strcmp(argv[1], "help")) { /* shockopt help SUB = shockopt SUB --help */
        const cli_command_t *c = cli_command_named(argv[2]);
        if (!c) {
            fprintf(stderr, "shockopt: unknown command '%s'\nTry 'shockopt --help'\n", argv[2]);
            return EXIT_USAGE;
        }
        cli_help(stdout, c);
        return finish(c->name, EXIT_OK);
    }
    char name[64] = "shockopt tui";
    if (argv[1][0] == '-') {
        /* shockopt --ascii, shockopt -c CASE: the TUI; an option before a
         * command (shockopt -c x.cfg eval) is refused, not run as the TUI */
        for (int i = 2; i < argc; i++)
            if (cli_command_named(argv[i]) && strcmp(argv[i - 1], "-c") &&
                strcmp(argv[i - 1], "--case")) {
                fprintf(stderr,
                        "shockopt: options go after the command: shockopt %s %s ...\n"
                        "Try 'shockopt %s --help'\n",
                        argv[i], argv[1], argv[i]);
                return EXIT_USAGE;
            }
        argv[0] = name; /* the messages read "shockopt tui: ..." */
        return finish("tui", run_tui(argc, argv));
    }
    const cli_command_t *c = cli_command_named(argv[1]);
    if (!c) {
        fprintf(stderr, "shockopt: unknown command '%s'\nTry 'shockopt --help'\n", argv[1]);
        return EXIT_USAGE;
    }
    /* getopt's own messages then read "shockopt SUB: ..." */
    snprintf(name, sizeof name, "shockopt %s", c->name);
    argv[1] = name;
    return finish(c->name, c->run(argc - 1, argv + 1));
}
