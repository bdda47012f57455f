/* text_wrap — a text broken into lines of at most a given number of
 * columns, at spaces where it can (a word longer than a line is broken
 * inside it); every UTF-8 character counts one column, as the screens print
 * them (σ, ±, Δ).  Pure: the screens draw the lines (the m log, Help, the
 * status line, prompt labels), a number or a message is never cut. */
#ifndef SHOCKOPT_TEXT_WRAP_H
#define SHOCKOPT_TEXT_WRAP_H

#include <stdbool.h>
#include <stddef.h>

/* Line k (0-based) of s wrapped at width columns (width >= 1): its start
 * *off and length *len in bytes (no trailing space); false past the last
 * line.  An empty s has one empty line. */
bool text_wrap_line(const char *s, int width, int k, size_t *off, size_t *len);
/* How many lines s takes at width columns (at least 1). */
int text_wrap_count(const char *s, int width);
/* Columns of the first n bytes of s (UTF-8 characters). */
int text_wrap_cols(const char *s, size_t n);
/* Bytes of the first cols characters of s (all of s when shorter). */
size_t text_wrap_bytes(const char *s, int cols);

/* A list of n texts each wrapped at width (Help's descriptions, the
 * messages): text(ctx, i, &w) is entry i's, w its width (the list's, which
 * it may change: a wider key before it).  Rows of the list, and the entry
 * and its line at row r (false past the last). */
typedef const char *(*text_wrap_item_fn)(const void *ctx, int i, int *width);
int text_wrap_rows(int n, text_wrap_item_fn text, const void *ctx, int width);
bool text_wrap_row(int n, text_wrap_item_fn text, const void *ctx, int width, int r, int *item,
                   int *line);

#endif
