/* cli_options — the command line's one option table, in the manner of git's
 * parse-options (parse-options.h): every option is declared once, with its
 * letter, long name, type, range and help text; each command lists the
 * declarations it takes (its own beside the common ones) and where each value
 * goes in its argument struct.  The parser (cli_parse.h, the program's
 * one getopt caller), the --help text and the '# settings:' line
 * of the output files are made from these lists, so they cannot disagree.
 * A letter has one meaning in every command: a table where it has two is
 * refused (cli_options_check). */
#ifndef SHOCKOPT_CLI_OPTIONS_H
#define SHOCKOPT_CLI_OPTIONS_H

#include <limits.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef enum {
    CLI_END = 0, /* ends a command's list */
    CLI_FLAG,    /* no argument: the bool or int becomes 1 */
    CLI_STRING,  /* const char *: the argument as given (the last one given) */
    CLI_INT,     /* int or long within .i */
    CLI_NUMBER,  /* double within .d, stored times .d.scale */
    CLI_CHOICE,  /* int: the index of the argument among .words */
    CLI_ALIAS,   /* another long name of the option .alias_of (no value of its own) */
} cli_type_t;

enum {
    CLI_F_NO_SETTING = 1 << 0, /* never changes an output's content (an output, the case, the
                                * threads): left out of the '# settings:' line */
    CLI_F_OPEN_LO = 1 << 1,    /* NUMBER: the range excludes its lower end, (lo, hi] */
    CLI_F_REQUIRED = 1 << 2,   /* the command refuses to run without it */
    CLI_F_TWO_STEP = 1 << 3,   /* INT: a non-number reads "must be a non-negative integer", a value
                                * out of range "must be in LO..HI" (the words of optimize and
                                * curves, which scripts match); else one message names both */
    CLI_F_FILE_IN = 1 << 4,    /* STRING: a file the command reads, which standard input cannot
                                * stand for: '-' is refused with a message (cli_file_in_dash) */
};

/* The refusal of '-' for a file read (an option's CLI_F_FILE_IN or an
 * operand): what names it ("--designs", "PARETO.csv"); returns EXIT_USAGE. */
int cli_file_in_dash(const char *sub, const char *what);

/* INT without an upper end (a seed). */
#define CLI_NO_LIMIT LONG_MAX

/* A check of one STRING argument (--set's syntax): 0, or -1 with the message. */
typedef int (*cli_check_fn)(const char *arg, char *msg, size_t len);

/* One option's declaration. */
typedef struct cli_option {
    cli_type_t type;
    int letter;       /* the short name, 0: none */
    const char *name; /* the long name */
    const char *argh; /* the argument in help and usage (FILE, N, K=V); NULL for FLAG and
                       * CHOICE (whose words are shown) */
    const char *help; /* one line of help; ranges and choices are added from the fields */
    unsigned flags;   /* CLI_F_ */
    struct {
        long lo, hi;
    } i; /* INT */
    struct {
        double lo, hi;
        const char *unit;     /* after the range in help and messages ("m/s") */
        double scale;         /* the value stored is the one given times scale (0: 1) */
    } d;                      /* NUMBER */
    const char *const *words; /* CHOICE, NULL-terminated */
    int max;                  /* how often it may be given: 0 or 1 once (the last one counts),
                               * more: the arguments go into a cli_list_t */
    cli_check_fn check;       /* STRING: each argument (may be NULL) */
    const char *alias_of;     /* ALIAS: the long name it stands for */
} cli_option_t;

/* Repeated STRING arguments in the order given (--set, eval's --design). */
enum { CLI_MAX_LIST = 64 };
typedef struct {
    int n;
    const char *item[CLI_MAX_LIST];
} cli_list_t;

/* One option of a command: the declaration, where its value goes in the
 * command's argument struct (CLI_AT), and what the command words
 * differently or narrows. */
typedef struct {
    const cli_option_t *opt;
    size_t offset, size;
    const char *argh, *help; /* NULL: the declaration's */
    long lo, hi;             /* INT: a narrower range this command's code takes (0, 0: none) */
    int max;                 /* 0: the declaration's */
    unsigned flags;          /* added to the declaration's (CLI_F_REQUIRED) */
    /* CHOICE: the words this command takes, the first ones of the
     * declaration's (so that an index means one word everywhere); NULL: all */
    const char *const *words;
} cli_use_t;

/* The words a CHOICE of this command takes (u->words or the declaration's). */
const char *const *cli_use_words(const cli_use_t *u);

/* The destination of a cli_use_t: {&cli_opt_case, CLI_AT(args_t, case_path)}. */
#define CLI_AT(type, field) .offset = offsetof(type, field), .size = sizeof(((type *)0)->field)

/* A command: its name, its help prose and its options. */
typedef struct cli_command {
    const char *name;
    const char *summary; /* one line, for `shockopt --help` */
    int (*run)(int argc, char **argv);
    const char *operands;     /* after the name in the usage line ("PARETO.csv"); NULL:
                               * the command takes none and refuses them */
    const char *const *forms; /* further usage lines (NULL-terminated; may be NULL) */
    const char *about;        /* the prose between the usage and the options */
    const cli_use_t *options; /* ends with {NULL}; -h/--help and -V/--version are added */
    const char *notes;        /* the prose after the options (may be NULL) */
} cli_command_t;

/* Every command, NULL-terminated, in the order `shockopt --help` lists them
 * (main.c). */
extern const cli_command_t *const cli_commands[];

/* ---- reading a command's table (cli_parse.c, the help) ---- */
/* At most this many options a command; after them every command takes
 * CLI_NBUILTIN more: -h/--help (index n) and -V/--version (n + 1). */
enum { CLI_MAX_OPTIONS = 40, CLI_NBUILTIN = 2 };
/* n, the command's own options. */
int cli_option_count(const cli_command_t *cmd);
/* Option k < n + CLI_NBUILTIN. */
const cli_use_t *cli_option_at(const cli_command_t *cmd, int k);
/* The option of cmd with the long name name[0..len), or NULL. */
const cli_use_t *cli_option_named(const cli_command_t *cmd, const char *name, size_t len);
/* The option of cmd with the short name letter, or NULL. */
const cli_use_t *cli_option_lettered(const cli_command_t *cmd, int letter);
/* The command called name (cli_commands), or NULL. */
const cli_command_t *cli_command_named(const char *name);
/* Whether the option takes an argument (not FLAG, not ALIAS). */
bool cli_takes_arg(const cli_option_t *o);
/* How often it may be given; INT: the range this command takes. */
int cli_use_max(const cli_use_t *u);
void cli_use_limits(const cli_use_t *u, long *lo, long *hi);
/* The argument's name as help shows it ("FILE"; a CHOICE's words "force|psd"). */
const char *cli_use_argh(const cli_use_t *u, char *buf, size_t len);
/* The allowed range as help and messages show it ("3..100001", "(0, 20]
 * m/s"; "" without one). */
const char *cli_use_range(const cli_use_t *u, char *buf, size_t len);
/* "a, b or c" from a NULL-terminated list (sep ", ", last " or "). */
void cli_words(const char *const *w, const char *sep, const char *last, char *buf, size_t len);
/* git's parse_options_check: every field fits its type, an alias names an
 * option of the command, and a letter or a long name belongs to one
 * declaration in every command.  EXIT_OK, or EXIT_RUN after the message (a
 * programming error: every command refuses to run). */
int cli_options_check(const cli_command_t *cmd);

/* The help text of cmd: the usage line made from its options, its prose, one
 * line per option (its argument, help and range) and its notes. */
void cli_help(FILE *f, const cli_command_t *cmd);
/* The -V/--version line: "shockopt VERSION (build ID)", ID the source tree's
 * commit it was built from (build_id.h). */
void cli_version(FILE *f);

/* ---- the options several commands take, declared once (cli_options.c) ---- */
extern const cli_option_t cli_opt_case, cli_opt_design, cli_opt_values, cli_opt_set, cli_opt_out,
    cli_opt_threads, cli_opt_seed, cli_opt_no_psd, cli_opt_race, cli_opt_csv, cli_opt_samples,
    cli_opt_force, cli_opt_columns, cli_opt_units, cli_opt_decimal_comma, cli_opt_ascii,
    cli_opt_json, cli_opt_detach, cli_opt_runs_dir, cli_opt_quiet, cli_opt_front, cli_opt_loops;

#endif
