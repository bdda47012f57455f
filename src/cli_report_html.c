/* cli_report_html — `shockopt report -o FILE.html`: the report as one
 * self-contained web page, to mail or to put on a wiki: the same plots as
 * the PDF (ui/plots builds them, ui/picture draws them as SVG, inlined with
 * their ids made unique), the objectives and constraints as an HTML table
 * and the case's digest as text, so that a reader can search and copy
 * every number.  No script, no external file: one page opens anywhere. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "cli_report_impl.h"
#include "picture.h"
#include "utf8.h"

/* A figure's size in points; the page's style scales it to the column. */
enum { FIG_W = 560, FIG_H = 350 };

typedef struct {
    const report_args_t *a;
    const case_t *c;
    const report_set_t *s;
    int argc;
    char **argv;
} html_ctx_t;

/* HTML text of s: the five characters HTML gives a meaning escaped, and a
 * byte that begins no UTF-8 character U+FFFD (the page says it is UTF-8;
 * a Latin-1 directory in the case's path is not). */
static void html_text(FILE *f, const char *s)
{
    for (size_t k; *s; s += k ? k : 1) {
        k = utf8_valid(s);
        if (!k) {
            fputs(UTF8_REPLACEMENT, f);
            continue;
        }
        switch (*s) {
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '&':
            fputs("&amp;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        case '\'':
            fputs("&#39;", f);
            break;
        default:
            fwrite(s, 1, k, f);
        }
    }
}

static const char style[] =
    "body{font-family:'DejaVu Sans',sans-serif;max-width:75em;margin:1.5em auto;padding:0 1em;"
    "color:#111}h1{font-size:1.4em}h2{font-size:1.1em;margin-top:1.6em}"
    ".plots{display:grid;grid-template-columns:repeat(auto-fit,minmax(26em,1fr));gap:1em}"
    "figure{margin:0}figure svg{width:100%;height:auto}figcaption{font-size:.85em;color:#444}"
    "table{border-collapse:collapse;font-size:.9em}th,td{padding:.15em .8em;text-align:right}"
    "th:first-child,td:first-child{text-align:left}thead th{border-bottom:1px solid #333}"
    "tbody tr:nth-child(even){background:#eef0f4}.bad{color:#b00;font-weight:bold}"
    ".digest{font-family:monospace;font-size:.85em;white-space:pre-wrap}";

/* One plot as a figure: the SVG inline (ids begun with "fK-") and its caption. */
static int figure(FILE *f, int k, const plot_t *p, const char *caption, err_t *e)
{
    picture_t *pic = NULL;
    if (picture_create(PICTURE_SVG, FIG_W, FIG_H, 1, &pic, e))
        return e->code;
    picture_plot(pic, p, 0, 0, FIG_W, FIG_H);
    char prefix[16];
    snprintf(prefix, sizeof prefix, "f%d-", k);
    fputs("<figure>\n", f);
    int rc = picture_svg_inline(pic, f, prefix, e);
    picture_free(pic);
    fputs("\n<figcaption>", f);
    html_text(f, caption);
    fputs("</figcaption>\n</figure>\n", f);
    return rc;
}

/* The four plots of the designs and the front, each a figure. */
static int figures(FILE *f, const html_ctx_t *x, err_t *e)
{
    plots_input_t in;
    report_plot_input(x->c, x->s, &in);
    int rc = SO_OK, k = 0;
    fputs("<div class=\"plots\">\n", f);
    for (; k < REPORT_PANELS && !rc; k++) {
        plot_t *p = report_panel_plot(x->a, k, &in);
        if (!p)
            return err_set(e, SO_ERR_RUN, "report: out of memory");
        rc = figure(f, k, p, report_panels[k].caption, e);
        plot_free(p);
    }
    plot_t *p = rc ? NULL : plot_create(80, 24, PLOT_BRAILLE);
    if (!rc && !p)
        rc = err_set(e, SO_ERR_RUN, "report: out of memory");
    if (!rc && report_front_plot(x->a, x->c, x->s, p))
        rc = err_set(e, SO_ERR_INPUT, "report: the front of %s cannot be read", x->a->front);
    if (!rc)
        rc = figure(f, k, p, plot_title(p), e);
    plot_free(p);
    fputs("</div>\n", f);
    return rc;
}

/* The objectives and constraints as a table; VIOLATED cells marked. */
static int table(FILE *f, const html_ctx_t *x, err_t *e)
{
    report_cells_t *t = malloc(sizeof *t);
    int rows = t ? report_table_cells(x->c, x->s, t) : -1, cols = 2 + x->s->n;
    if (rows < 0) {
        free(t);
        return err_set(e, SO_ERR_RUN, "report: out of memory");
    }
    fputs("<h2>Objectives and constraints</h2>\n<table>\n<thead><tr>", f);
    for (int j = 0; j < cols; j++) {
        fputs("<th>", f);
        html_text(f, (*t)[0][j]);
        fputs("</th>", f);
    }
    fputs("</tr></thead>\n<tbody>\n", f);
    for (int i = 1; i < rows; i++) {
        fputs("<tr>", f);
        for (int j = 0; j < cols; j++) {
            fputs(strcmp((*t)[i][j], "VIOLATED") ? "<td>" : "<td class=\"bad\">", f);
            html_text(f, (*t)[i][j]);
            fputs("</td>", f);
        }
        fputs("</tr>\n", f);
    }
    fputs("</tbody>\n</table>\n", f);
    free(t);
    return SO_OK;
}

/* The head: the title, the case's digest and its key settings. */
static int head(FILE *f, const html_ctx_t *x, err_t *e)
{
    char t[1600], about[4096];
    report_title(x->s, t, sizeof t);
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"generator\" content=\"shockopt " SHOCKOPT_VERSION "\">\n<title>",
          f);
    html_text(f, t);
    fprintf(f, "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>", style);
    html_text(f, t);
    fputs("</h1>\n<h2>Case</h2>\n<div class=\"digest\">", f);
    if (report_digest(x->a, x->c, x->s, x->argc, x->argv, about, sizeof about))
        return err_set(e, SO_ERR_RUN, "report: the case's digest does not fit");
    for (char *l = about, *nl; *l; l = nl + 1) {
        if (!(nl = strchr(l, '\n')))
            nl = l + strlen(l) - 1;
        else
            *nl = '\0';
        html_text(f, l[0] == '#' ? l + 2 : l);
        fputc('\n', f);
    }
    fputs("</div>\n<p>", f);
    report_settings(x->a, x->c, t, sizeof t);
    html_text(f, t);
    fputs("</p>\n", f);
    char w[4096]; /* the rig's test not as asked: the spectra are of another test */
    if (report_rig_warnings(x->c, x->s, w, sizeof w)) {
        fputs("<p class=\"warning\"><strong>", f);
        html_text(f, w);
        fputs("</strong></p>\n", f);
    }
    return SO_OK;
}

static int write_page(FILE *f, const void *arg, err_t *e)
{
    const html_ctx_t *x = arg;
    int rc = head(f, x, e);
    if (!rc)
        rc = table(f, x, e);
    if (!rc) {
        fputs("<h2>Plots</h2>\n", f);
        rc = figures(f, x, e);
    }
    fputs("</body>\n</html>\n", f);
    if (!rc && ferror(f))
        rc = err_set(e, SO_ERR_RUN, "report: write failed");
    return rc;
}

int report_html(const report_args_t *a, const case_t *c, const report_set_t *s, int argc,
                char **argv, err_t *e)
{
    html_ctx_t x = {a, c, s, argc, argv};
    return atomic_file_write(a->out, write_page, &x, NULL, e);
}
