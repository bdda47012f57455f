/* cli — the subcommands of the shockopt command line.
 * Each returns the process exit status: 0 ok, 1 run failed, 2 bad usage/input.
 * Data goes to stdout, messages to stderr. */
#ifndef SHOCKOPT_CLI_H
#define SHOCKOPT_CLI_H

#include <stdbool.h>
#include <stdio.h>

#include "atomic_file.h"
#include "case.h"
#include "cli_options.h"
#include "cli_parse.h"
#include "csv.h"
#include "records.h"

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
int cli_runs(int argc, char **argv);
int cli_robust(int argc, char **argv);
int cli_sensitivity(int argc, char **argv);
int cli_doubt(int argc, char **argv);

int cli_sweep(int argc, char **argv);
int cli_plot(int argc, char **argv);
int cli_report(int argc, char **argv);

/* The commands' option tables and help (cli_options.h), one per command
 * file; main.c lists them in cli_commands. */
extern const cli_command_t cli_cmd_tui, cli_cmd_eval, cli_cmd_curves, cli_cmd_optimize,
    cli_cmd_enumerate, cli_cmd_rank, cli_cmd_psd, cli_cmd_simulate, cli_cmd_dyno, cli_cmd_compare,
    cli_cmd_fit, cli_cmd_robust, cli_cmd_sensitivity, cli_cmd_sweep, cli_cmd_plot, cli_cmd_report,
    cli_cmd_case, cli_cmd_runs, cli_cmd_doubt;

/* ---- shared helpers (cli_util.c) ----
 * Messages: "shockopt SUB: text" on stderr (sub NULL: "shockopt: text"). */
void cli_error(const char *sub, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The message (fmt may be NULL: getopt printed it) and "Try 'shockopt SUB
 * --help'"; returns EXIT_USAGE. */
int cli_usage_error(const char *sub, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* An output given with -o: o->f writes a temporary file that
 * cli_out_close renames over PATH once complete (base/atomic_file: a reader,
 * or the user after a failure, sees the old file or the new, never a part);
 * NULL or "-" is stdout, a device or a pipe is written in place.
 * cli_out_open: EXIT_OK, or the error printed and EXIT_USAGE / EXIT_RUN. */
typedef struct {
    FILE *f;
    atomic_file_t *tmp; /* NULL: stdout, a device or a pipe */
    const char *path, *sub;
} cli_out_t;
/* Before the work: the directory of path takes a new file and a path that
 * is there is a regular file (picture, report, case save and fit -o; a
 * failure after the computing had exited 1 with the work lost): EXIT_OK, or
 * EXIT_USAGE said. */
int cli_out_check(const char *sub, const char *path);
/* The same, its message naming path after label ("-o ", "OUT "). */
int cli_out_check_as(const char *sub, const char *label, const char *path);
int cli_out_open(cli_out_t *o, const char *path, const char *sub);
/* EXIT_USAGE after the message for -o '' (an empty file name), else EXIT_OK. */
int cli_out_refuse_empty(const char *sub, const char *path);
/* complete: flush, sync and put the file in place (stdout: flush, check);
 * else the temporary file is removed and PATH stays as it was.  EXIT_OK or,
 * with a message naming the file and the step, EXIT_RUN.  A closed or never
 * opened o: EXIT_OK. */
int cli_out_close(cli_out_t *o, bool complete);

/* Shortest text that reads back to the same double; -0 prints as 0
 * (csv_format_double: the one number format). */
enum { CLI_NUM_LEN = CSV_NUM_LEN };
const char *cli_num(char buf[CLI_NUM_LEN], double v);
void cli_put_num(FILE *f, double v);

/* --set GROUP.KEY=VALUE overrides, in order (the strings are argv's; the
 * option table checks their syntax: cli_opt_set). */
enum { CLI_MAX_SETS = CLI_MAX_LIST };
typedef cli_list_t cli_sets_t;
/* Field index of "group.key", or -1 with the loader's unknown-key message. */
int cli_field_lookup(const char *path, err_t *e);
/* Apply one "group.key=value" in the file's units, checked as the loader does. */
int cli_apply_set(case_t *c, const char *item, err_t *e);
/* Load the case (NULL = built-in, "-" = stdin), apply sets (may be NULL) and
 * validate the result like a file; prints "shockopt SUB: ..." on error;
 * returns an exit status. */
int cli_load_case_set(const char *sub, const char *path, const cli_sets_t *sets, case_t *c);
/* The same without --set, messages prefixed "shockopt:". */
int cli_load_case(const char *path, case_t *c);

/* --design TEXT: a design name of the case or six level numbers separated by
 * commas or blanks ("3,7,3,4,1,8", "3 7 3 4 1 8", "[3 7 3 4 1 8]").  An
 * unknown name lists the case's names. */
int cli_parse_design(const case_t *c, const char *text, int level[CASE_NVARS], char *label,
                     size_t label_len, err_t *e);
/* Design from --design, --values (on top of the reference design) or, with
 * neither, the case's reference design.  label gets a printable name. */
int cli_pick_design_ex(const char *sub, const case_t *c, const char *levels_opt,
                       const char *values_opt, design_t *d, int level[CASE_NVARS],
                       bool *have_levels, char *label, size_t label_len);
int cli_pick_design(const case_t *c, const char *levels_opt, const char *values_opt, design_t *d,
                    int level[CASE_NVARS], bool *have_levels, char *label, size_t label_len);

/* A measured table (csv_table); decimal_comma: ';' separates fields and ','
 * is the decimal point. */
/* A --columns or --units map (ROLE=NAME,...) of command sub whose roles are
 * among roles ("v,F"): EXIT_OK, or EXIT_USAGE saying the entry (an unknown
 * role had been ignored silently). */
int cli_map_check(const char *sub, const char *opt, const char *map, const char *roles);
int cli_table_read(const char *path, int decimal_comma, csv_table_t **out, err_t *e);
/* The value role takes in a map "v=speed,F=load" (--columns, --units) into
 * buf, or NULL when the map does not name role. */
const char *cli_map_get(const char *map, const char *role, char *buf, size_t len);
/* Column of role: the header named by map ("v=speed,F=load", may be NULL),
 * else the first of aliases present; in a file without a header, position
 * (-1: refused).  -1 with a message when there is none. */
int cli_table_column(const csv_table_t *t, const char *map, const char *role,
                     const char *const *aliases, int position, err_t *e);

/* ---- what made an output file: its '#' header lines (study/records.h:
 * dp_records_about_write) ---- */
/* The header lines of a CSV from its command's parsed command line: the
 * settings line is cli_settings's (what never changes the content, as the
 * outputs, the case and the threads, is left out).  EXIT_OK, or EXIT_RUN
 * with the message printed (the case's digest ran out of memory: the file
 * is not the one asked for). */
int cli_csv_header(FILE *f, const cli_command_t *cmd, const char *case_path, const case_t *c,
                   const char *design, int argc, char **argv);
/* The same into buf (len bytes); EXIT_OK, or EXIT_RUN with the message
 * printed (out of memory, or longer than len). */
int cli_csv_header_text(char *buf, size_t len, const cli_command_t *cmd, const char *case_path,
                        const case_t *c, const char *design, int argc, char **argv);
/* JSON: a string quoted and escaped; a number, or null for NaN and
 * infinities (JSON has neither). */
void cli_json_str(FILE *f, const char *s);
void cli_json_num(FILE *f, double v);

#endif
