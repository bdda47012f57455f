/* csv — the one reader of every CSV file the program reads (measured curves
 * and spectra, PSD targets, fit targets, pareto.csv), and the number printer
 * of the files it writes.
 *
 * Lines starting with '#' and blank lines are skipped; a UTF-8 byte-order
 * mark is ignored; fields are separated by ',' or, when the first line that is
 * not a comment has a ';' between fields (not in quotes), by ';' alone and a
 * ',' in a field that then reads as a number is its decimal point (a spreadsheet's export in a
 * decimal-comma locale: "v;F" then "0,13;205").  A field may be quoted (RFC 4180, as spreadsheets
 * and csv_put_text write): a '"' first opens it, the next lone '"' closes it, separators and line
 * breaks between are its text and "" is a quote; a row's line is where its record starts.  The
 * first line that is not a comment is the header when any of its fields is not a number, and
 * columns are then found by header name.  Every value must be a finite
 * number (an empty cell reads as missing); errors name the file, the line and
 * the column.  Lines have no length limit. */
#ifndef SHOCKOPT_CSV_H
#define SHOCKOPT_CSV_H

#include <stdbool.h>
#include <stdio.h>

#include "err.h"

/* Files larger than this are refused before reading (a CSV of a million
 * rows fits): a device or a runaway file never hangs the reader. */
#define CSV_MAX_BYTES (512L * 1024 * 1024)

typedef struct csv_table csv_table_t;

int csv_table_read(const char *path, csv_table_t **out, err_t *e);
void csv_table_free(csv_table_t *t);
/* The same for a file with text columns (shockopt's evaluations.csv and
 * doubt.csv): a cell that is not a number reads as NaN and keeps its text,
 * csv_table_text. */
int csv_table_read_text(const char *path, csv_table_t **out, err_t *e);
/* The text of cell (i, j) when it is not a number (csv_table_read_text),
 * else NULL.  csv_table_number refuses such a cell ("'x' is not a number"):
 * a measured file's comment or run-id column is refused only where used. */
const char *csv_table_text(const csv_table_t *t, int i, int j);
/* csv_table_read_text of a file that separates its fields with ';' and
 * writes its decimal point as ',' whatever its first line holds (the
 * --decimal-comma option; a first line with a ';' between fields says so by
 * itself): messages name the file and its own text. */
int csv_table_read_decimal_comma(const char *path, csv_table_t **out, err_t *e);

const char *csv_table_path(const csv_table_t *t);
int csv_table_rows(const csv_table_t *t);
int csv_table_cols(const csv_table_t *t);
int csv_table_has_header(const csv_table_t *t);
/* Header name of column j ("" without a header). */
const char *csv_table_name(const csv_table_t *t, int j);
/* The column whose header is one of names (NULL-terminated aliases, compared
 * without case), or -1 with a message listing the file's columns. */
int csv_table_find(const csv_table_t *t, const char *const *names, err_t *e);
/* Line number in the file of data row i (for messages). */
int csv_table_line(const csv_table_t *t, int i);
/* Value of row i, column j; NaN when the cell is empty or the row is short. */
double csv_table_value(const csv_table_t *t, int i, int j);
/* The same, with an error naming file:line:column when the cell is empty;
 * when integral is set, a value that is not a whole number is refused too. */
int csv_table_number(const csv_table_t *t, int i, int j, int integral, double *v, err_t *e);

/* Positional read of a numeric table (header optional): the first ncols
 * columns of every row into cols[c][row] (capacity max_rows); *rows gets the
 * count. */
int csv_read_table(const char *path, int ncols, double **cols, int max_rows, int *rows, err_t *e);

/* The shortest text that reads back to the same double (the one number
 * format of every file the program writes): numfmt_shortest's digits laid out
 * as printf's %g lays them out, -0 prints as 0, whole numbers below 1e15 as
 * digits (30, not 3e+01), NaN and infinities as nan, inf, -inf.  Returns buf. */
enum { CSV_NUM_LEN = 40 };
const char *csv_format_double(char buf[CSV_NUM_LEN], double v);
/* Write csv_format_double(v) to f. */
void csv_put_double(FILE *f, double v);
/* Write s as one CSV field (RFC 4180): in double quotes with its quotes
 * doubled when it holds a comma, a semicolon (this reader's other
 * separator), a quote, CR or LF, begins or ends with a blank (the reader
 * trims unquoted fields), or always is set; else as it is. */
void csv_put_text(FILE *f, const char *s, bool always);

#endif
