/* shockopt case check|show|default|save */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "cli.h"

static void case_usage(FILE *f)
{
    fprintf(f, "usage: shockopt case check FILE      validate a case file (exit 0 or 2)\n"
               "       shockopt case show [FILE]     print the case readably (default: built-in)\n"
               "       shockopt case default         write the built-in case to stdout\n"
               "       shockopt case save IN OUT     load IN (or - for the built-in case),\n"
               "                                     validate it and save it to OUT atomically\n");
}

int cli_case(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        if (argc < 2)
            return cli_usage_error("case", "which? check, show, default or save");
        case_usage(stdout);
        return EXIT_OK;
    }
    const char *sub = argv[1];
    int rc = EXIT_OK;
    case_t *c = malloc(sizeof *c);
    if (!c)
        return EXIT_RUN;
    if (!strcmp(sub, "default") && argc == 2) {
        fputs(case_io_default_text(), stdout);
    } else if (!strcmp(sub, "check") && argc == 3) {
        if ((rc = cli_load_case_set("case", argv[2], NULL, c)) == EXIT_OK)
            printf("%s: ok (%d + %d band rows, %d designs)\n", argv[2], c->band[0].n, c->band[1].n,
                   c->n_designs);
    } else if (!strcmp(sub, "show") && (argc == 2 || argc == 3)) {
        if ((rc = cli_load_case_set("case", argc == 3 ? argv[2] : NULL, NULL, c)) == EXIT_OK)
            case_io_show(stdout, c);
    } else if (!strcmp(sub, "save") && argc == 4) {
        const char *in = strcmp(argv[2], "-") ? argv[2] : NULL;
        if ((rc = cli_load_case_set("case", in, NULL, c)) == EXIT_OK) {
            err_t e = {0};
            if (case_io_save(argv[3], c, &e) != SO_OK) {
                cli_error("case", "save: %s", e.msg);
                rc = EXIT_RUN;
            }
        }
    } else {
        rc = cli_usage_error("case", "'%s' with %d argument%s is not one of its forms", sub,
                             argc - 2, argc == 3 ? "" : "s");
    }
    free(c);
    return rc;
}
