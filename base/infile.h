/* infile — the checks every reader makes before it opens a file: it exists,
 * it is a regular file (a directory or a device would make a reader exit or
 * never end), and it is not larger than the reader's cap. */
#ifndef SHOCKOPT_INFILE_H
#define SHOCKOPT_INFILE_H

#include "err.h"

/* SO_OK with *size (may be NULL) in bytes, or SO_ERR_INPUT naming path and
 * the problem; what names the kind of file in the size message ("a CSV"). */
int infile_check(const char *path, long long max_bytes, const char *what, long long *size,
                 err_t *e);

#endif
