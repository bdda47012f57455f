/* shockopt case check|show|default|save */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "case_io.h"
#include "cli.h"

typedef struct {
    cli_sets_t sets;
} case_args_t;

static const cli_use_t case_options[] = {
    {&cli_opt_set, CLI_AT(case_args_t, sets),
     .help = "change one case value (GROUP.KEY=VALUE) in the file's units before check, show "
             "or save, checked as the file is (repeatable)"},
    {.opt = NULL}};

/* The forms of `case`: the word, the operands it takes (min, max). */
static int form_ok(const char *sub, int n)
{
    if (!strcmp(sub, "default"))
        return n == 0;
    if (!strcmp(sub, "check"))
        return n == 1;
    if (!strcmp(sub, "show"))
        return n <= 1;
    if (!strcmp(sub, "save"))
        return n == 2;
    return 0;
}

/* OUT: a file written atomically, or "-": standard output. */
static int save(const char *out, const case_t *c)
{
    err_t e = {0};
    if (!strcmp(out, "-")) {
        if (case_io_write(stdout, c, &e) != SO_OK) {
            cli_error("case", "save: %s", e.msg);
            return EXIT_RUN;
        }
        return EXIT_OK;
    }
    if (case_io_save(out, c, &e) != SO_OK) {
        cli_error("case", "save: %s", e.msg);
        return EXIT_RUN;
    }
    return EXIT_OK;
}

int cli_case(int argc, char **argv)
{
    case_args_t a = {0};
    int first, rc = cli_parse(&cli_cmd_case, argc, argv, &a, &first);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    if (first >= argc)
        return cli_usage_error("case", "which? check, show, default or save");
    const char *sub = argv[first];
    char **arg = argv + first + 1;
    int n = argc - first - 1;
    static const char *const subs[] = {"check", "show", "default", "save"};
    bool known = false;
    for (size_t k = 0; k < sizeof subs / sizeof subs[0]; k++)
        known |= !strcmp(sub, subs[k]);
    if (!known) /* it said "'bogus' with 0 arguments is not one of its forms" */
        return cli_usage_error("case", "'%s' is not a case command: check, show, default or save",
                               sub);
    if (!form_ok(sub, n))
        return cli_usage_error("case", "'%s' with %d argument%s is not one of its forms", sub, n,
                               n == 1 ? "" : "s");
    if (!strcmp(sub, "default")) {
        if (a.sets.n)
            return cli_usage_error("case", "default writes the built-in case as it is: use "
                                           "case save - OUT --set ... to change it");
        fputs(case_io_default_text(), stdout);
        return EXIT_OK;
    }
    case_t *c = malloc(sizeof *c);
    if (!c) {
        cli_error("case", "out of memory");
        return EXIT_RUN;
    }
    const char *in = n ? arg[0] : NULL; /* show without FILE: the built-in case */
    /* save's OUT before the reading (its unwritable directory exited 1 after) */
    if (!strcmp(sub, "save") && strcmp(arg[1], "-") &&
        (rc = cli_out_check_as("case", "save OUT ", arg[1]))) {
        free(c);
        return rc;
    }
    rc = cli_load_case_set("case", in, &a.sets, c);
    if (rc == EXIT_OK && !strcmp(sub, "check"))
        printf("%s: ok (%d + %d band rows, %d designs)\n", strcmp(in, "-") ? in : "<stdin>",
               c->band[0].n, c->band[1].n, c->n_designs);
    else if (rc == EXIT_OK && !strcmp(sub, "show")) {
        err_t e = {0};
        if (case_io_show(stdout, c, &e)) {
            cli_error("case", "show: %s", e.msg);
            rc = EXIT_RUN;
        }
    } else if (rc == EXIT_OK) {
        struct stat si, so;
        /* the writer writes the case from its values with the program's own
         * comments: a file saved over itself loses what its author wrote in
         * it (found by review: a case's provenance notes gone unsaid) */
        if (strcmp(arg[0], "-") && strcmp(arg[1], "-") && stat(arg[0], &si) == 0 &&
            stat(arg[1], &so) == 0 && si.st_ino == so.st_ino && si.st_dev == so.st_dev)
            fprintf(stderr,
                    "shockopt case: save %s over itself: its own comments are replaced by the "
                    "program's (notes that must stay go in the designs' note fields)\n",
                    arg[1]);
        rc = save(arg[1], c);
    }
    free(c);
    return rc;
}

const cli_command_t cli_cmd_case = {
    .name = "case",
    .summary = "check, show, write the default, or save a case file",
    .run = cli_case,
    .operands = "check FILE | show [FILE] | default | save IN OUT",
    .about = "  check FILE   validate a case file (exit 0 or 2)\n"
             "  show [FILE]  print the case readably (default: the built-in one)\n"
             "  default      write the built-in case to stdout\n"
             "  save IN OUT  load IN, apply the --set values, validate, save to OUT atomically\n"
             "               (written from the values, with the program's comments: IN's\n"
             "               own comments are not carried over)\n\n"
             "FILE or IN '-' reads the case from standard input (as -c - does for every\n"
             "command); OUT '-' writes it to standard output, e.g.\n"
             "  shockopt case save paper.cfg gas25.cfg --set damper.gas_pressure_bar=25\n",
    .options = case_options};
