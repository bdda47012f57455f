/* libFuzzer target: dp_read_pareto (pareto.csv as read by `rank`), against
 * the built-in case.  Rows it returns hold valid 0-based levels and finite
 * objectives and constraints; a refusal has a message. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "case_io.h"
#include "damper_problem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static case_t *c;
    if (!c) {
        c = calloc(1, sizeof *c);
        if (!c || case_io_load_default(c, NULL) != SO_OK)
            abort();
    }
    char path[] = "/tmp/fuzz_pareto_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0)
        return 0;
    if (write(fd, data, size) != (ssize_t)size) {
        close(fd);
        unlink(path);
        return 0;
    }
    close(fd);
    double *x, *f, *g;
    int m = 0;
    err_t e = {0};
    int n = dp_read_pareto(path, c, &x, &f, &g, &m, &e);
    unlink(path);
    if (n < 0) {
        if (!e.msg[0])
            abort();
        return 0;
    }
    if (m != 2 && m != 3)
        abort();
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < CASE_NVARS; j++) {
            double lv = x[(size_t)i * CASE_NVARS + j];
            if (!(lv >= 0 && lv < c->levels[j].n) || lv != floor(lv))
                abort();
        }
        for (int j = 0; j < m; j++)
            if (!isfinite(f[(size_t)i * m + j]))
                abort();
        for (int j = 0; j < DP_NCON; j++)
            if (!isfinite(g[(size_t)i * DP_NCON + j]))
                abort();
    }
    free(x);
    free(f);
    free(g);
    return 0;
}
