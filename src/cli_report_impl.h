/* cli_report_impl — what the report's page (cli_report.c: PDF, SVG, PNG
 * drawn with cairo) and its web page (cli_report_html.c) share: the
 * designs and what was computed for them, and the texts both print.
 * Private to src/cli_report*.c. */
#ifndef SHOCKOPT_CLI_REPORT_IMPL_H
#define SHOCKOPT_CLI_REPORT_IMPL_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h"
#include "cli_eval.h"
#include "cli_options.h"
#include "err.h"
#include "plot.h"
#include "plots.h"
#include "vibration.h"

enum { REPORT_MAX = 1 + PLOTS_MAX_OVERLAY };

typedef struct {
    const char *case_path, *values, *front, *out;
    cli_list_t levels; /* --design, repeated: the designs of the page */
    cli_sets_t sets;
    bool no_psd;
    int format;
} report_args_t;

/* The designs of the page and what was computed for them. */
typedef struct {
    int n;
    design_t d[REPORT_MAX];
    eval_one_t one[REPORT_MAX];
    vib_result_t vr[REPORT_MAX];
    psd_levels_t target;
    bool have_target;
    sim_tracking_t target_tracking; /* the target's rig run (zeros: a file, or --no-psd) */
    design_t ref;
    const char *ref_name;
    int ref_is;          /* the design of the page the reference is, -1: none */
    vib_result_t ref_vr; /* the reference's rig run when it is none of them */
} report_set_t;

/* The designs picked, evaluated quasi-statically and, unless --no-psd, on
 * the rig.  An exit status, the message printed. */
int report_evaluate(const report_args_t *a, const case_t *c, report_set_t *s);
void report_set_free(report_set_t *s);

/* The plots' input: the first design, the others over it, the reference. */
void report_plot_input(const case_t *c, const report_set_t *s, plots_input_t *in);
/* The front of --front with the designs marked (without it the designs
 * alone): an exit status, the message printed. */
int report_front_plot(const report_args_t *a, const case_t *c, const report_set_t *s, plot_t *p);
typedef void (*report_builder_t)(plot_t *p, const plots_input_t *in);

/* The four plots of the designs, in the order both reports show them: the
 * builder, the web page's caption; and the one plot both build from it
 * (plot_create, the builder, the PSD's "not computed" note under --no-psd):
 * NULL out of memory. */
enum { REPORT_PANELS = 4 };
typedef struct {
    report_builder_t build;
    const char *caption;
} report_panel_t;
extern const report_panel_t report_panels[REPORT_PANELS];
plot_t *report_panel_plot(const report_args_t *a, int k, const plots_input_t *in);

/* The objectives and constraints table: rows of quantity, unit and a
 * column per design (the first row the heads).  Returns the rows, -1 out of
 * memory. */
enum { REPORT_ROWS = 14, REPORT_CELL = 64, REPORT_COLS = 2 + REPORT_MAX };
/* the page's table: a design's name in its column head, at most (characters) */
enum { REPORT_HEAD_COLS = 16 };
typedef char report_cells_t[REPORT_ROWS + 1][REPORT_COLS][REPORT_CELL];
int report_table_cells(const case_t *c, const report_set_t *s, report_cells_t *txt);

/* "shockopt report: design 19 and 14" */
void report_title(const report_set_t *s, char *t, size_t n);
/* The case's digest: every CSV's '#' lines (version, case and its content
 * digest, designs, settings), one a line.  0, or -1 when they do not fit. */
int report_digest(const report_args_t *a, const case_t *c, const report_set_t *s, int argc,
                  char **argv, char *about, size_t n);
/* The case's key settings in a sentence (reference, bands, stress, PSD). */
void report_settings(const report_args_t *a, const case_t *c, char *t, size_t n);

/* The rig's test as carried out where it was not as asked (sim_tracking_warning):
 * "WARNING: PSD target (baseline design 14): the rig did not ...; design 19:
 * ..." for the page; "" and 0 when every run was the test asked for, else the
 * count of runs. */
int report_rig_warnings(const case_t *c, const report_set_t *s, char *t, size_t n);

/* The web page (a self-contained HTML file, its plots inline SVG) written
 * atomically to a->out: SO_OK, or an error with e set. */
int report_html(const report_args_t *a, const case_t *c, const report_set_t *s, int argc,
                char **argv, err_t *e);

#endif
