#include "infile.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>

int infile_check(const char *path, long long max_bytes, const char *what, long long *size, err_t *e)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return err_set(e, SO_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    if (!S_ISREG(st.st_mode))
        return err_set(e, SO_ERR_INPUT, "%s: not a regular file", path);
    if ((long long)st.st_size > max_bytes)
        return err_set(e, SO_ERR_INPUT, "%s: %lld bytes; %s may have at most %lld", path,
                       (long long)st.st_size, what, max_bytes);
    if (size)
        *size = (long long)st.st_size;
    return SO_OK;
}
