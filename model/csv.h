/* csv — small CSV reader/writer helpers for tables of numbers. */
#ifndef SHOCKOPT_CSV_H
#define SHOCKOPT_CSV_H

#include <stdio.h>

#include "err.h"

/* Read a numeric CSV table: '#' comments and blank lines are skipped, a
 * first non-numeric line is taken as a header.  Each row must have at least
 * ncols numeric fields; the first ncols are stored column-wise in
 * cols[c][row] (arrays of capacity max_rows).  *rows gets the row count. */
int csv_read_table(const char *path, int ncols, double **cols, int max_rows, int *rows, err_t *e);

/* Write a double so that it reads back exactly (shortest %.17g). */
void csv_put_double(FILE *f, double v);

#endif
