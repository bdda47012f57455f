/* libFuzzer target: the case loader.  Any input either is refused with a
 * message, or loads; a loaded case saves and reloads to the same bytes
 * (save -> load -> compare), and its reference design's quasi-static
 * objectives are finite. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "evaluate.h"

static void check_finite(const case_t *c)
{
    int ref = case_find_design(c, c->reference_design);
    if (ref < 0)
        abort(); /* the loader promised a reference design */
    design_t d;
    err_t e = {0};
    if (case_design_from_levels(c, c->design[ref].level, &d, &e) != SO_OK)
        return; /* refused with a message: fine */
    eval_qs_t *q = calloc(1, sizeof *q);
    if (!q)
        return;
    if (evaluate_quasi_static(c, &d, q, &e) == SO_OK &&
        (!isfinite(q->eps_df) || !isfinite(q->eps_s) || !isfinite(q->critical_stress) ||
         !isfinite(q->band_violation) || !isfinite(q->stress_excess))) {
        fprintf(stderr, "non-finite objective: eps_df %g eps_s %g sigma %g\n", q->eps_df, q->eps_s,
                q->critical_stress);
        abort();
    }
    free(q);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536)
        return 0;
    char *text = malloc(size + 1);
    case_t *c = calloc(1, sizeof *c), *back = calloc(1, sizeof *back);
    if (!text || !c || !back)
        goto out;
    memcpy(text, data, size);
    text[size] = '\0';
    err_t e = {0};
    if (case_io_load_string(text, "fuzz.cfg", c, &e) != SO_OK) {
        if (!e.msg[0])
            abort(); /* a refusal always says why */
        goto out;
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        goto out;
    int rc = case_io_write(m, c, &e);
    fclose(m);
    if (rc != SO_OK)
        abort();
    if (case_io_load_string(buf, "saved.cfg", back, &e) != SO_OK) {
        fprintf(stderr, "saved case does not load: %s\n%s\n", e.msg, buf);
        abort();
    }
    free(buf);
    if (memcmp(c, back, sizeof *c) != 0) {
        fprintf(stderr, "save -> load changed the case\n");
        abort();
    }
    check_finite(c);
out:
    free(text);
    free(c);
    free(back);
    return 0;
}
