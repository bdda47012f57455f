/* libFuzzer target: the case's stack list (valves.*.stack, study/case_tables.c's
 * loader, case_stack.c's writer and show).  The input is the body of the
 * rebound valve's list in the paper case (the bytes between "stack = (" and
 * ");"; a first byte with its low bit set puts it in the compression valve's
 * instead).
 *
 * Two depths.  Every input is read as the list alone: the body in a list
 * valves.NAME.stack of a text of its own, through the loader's scanner,
 * libconfig and case_load_stacks onto the paper case (loaded once): refused
 * with a message, or read.  An input read so, and one in 16 of the others
 * (chosen by a hash of the input, so that an input always takes the same
 * way), then goes the whole way: the paper case with the body in place
 * through case_io_load_string is refused with a message, or loads; a loaded
 * case saves and reloads to the same case, its stacks show, and its
 * reference design's quasi-static objectives are finite or refused with a
 * message (the last two once per distinct case: seen_before).  Why: the whole
 * way reads the paper case's 19 KB around the body, and only the body varies;
 * every input the whole way ran 135 executions a second, this 1 228 (60 s
 * each, side by side, on the shared 2-core machine, from these seeds). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "case_load.h" /* the loader's parts: the list read alone */
#include "case_stack.h"
#include "default_case.h"
#include "evaluate.h"

static const char *const valve_name[2] = {"rebound", "compression"};

/* The paper case, loaded once, and where its k-th "stack = (...);" list's
 * body starts and ends in its text. */
static case_t *paper;
static size_t body_at[2], body_end[2];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    const char *text = shockopt_default_case, *open = text;
    for (int k = 0; k < 2; k++) {
        if ((open = strstr(open, "stack = (")))
            open += strlen("stack = (");
        const char *close = open ? strstr(open, "\n    );") : NULL;
        if (!close)
            abort(); /* the paper case has both lists */
        body_at[k] = (size_t)(open - text);
        body_end[k] = (size_t)(close - text);
    }
    err_t e = {0};
    paper = calloc(1, sizeof *paper);
    if (!paper || case_io_load_default(paper, &e) != SO_OK)
        abort();
    return 0;
}

/* The paper case with the k-th list's body replaced by body, or NULL. */
static char *with_stack(int k, const char *body, size_t n)
{
    const char *text = shockopt_default_case, *close = text + body_end[k];
    size_t head = body_at[k], tail = strlen(close);
    char *out = malloc(head + n + tail + 2);
    if (!out)
        return NULL;
    memcpy(out, text, head);
    memcpy(out + head, body, n);
    out[head + n] = '\n';
    memcpy(out + head + n + 1, close, tail + 1);
    return out;
}

/* The body as valve k's list alone, read onto the paper case: SO_OK, or
 * refused with a message (the scanner's, libconfig's, the list's); -1: out
 * of memory (nothing known). */
static int read_alone(int k, const char *body, size_t n, err_t *e)
{
    static const char pre[] = "valves = {\n  %s = {\n    stack = (",
                      post[] = "\n    );\n  };\n};\n";
    size_t head = sizeof pre + strlen(valve_name[k]);
    char *text = malloc(head + n + sizeof post);
    case_t *c = malloc(sizeof *c);
    if (!text || !c) {
        free(text);
        free(c);
        return -1;
    }
    head = (size_t)snprintf(text, head, pre, valve_name[k]);
    memcpy(text + head, body, n);
    memcpy(text + head + n, post, sizeof post);
    case_load_ctx_t x = {"stack.cfg", e};
    case_text_scan_t scan;
    config_t cfg;
    config_init(&cfg);
    config_set_auto_convert(&cfg, CONFIG_TRUE);
    int rc = case_text_scan(&x, text, &scan);
    if (!rc && config_read_string(&cfg, text) != CONFIG_TRUE)
        rc = err_set(e, SO_ERR_INPUT, "stack.cfg:%d: %s", config_error_line(&cfg),
                     config_error_text(&cfg) ? config_error_text(&cfg) : "syntax error");
    if (!rc)
        rc = case_text_check_ints(&x, &cfg, &scan);
    if (!rc) { /* as the whole load has it then: the lists not read yet */
        *c = *paper;
        for (int j = 0; j < DIR_COUNT; j++)
            memset(&c->valve[j].stack, 0, sizeof c->valve[j].stack);
        rc = case_load_stacks(&x, &cfg, c);
    }
    config_destroy(&cfg);
    free(text);
    free(c);
    return rc;
}

/* FNV-1a: one in 16 of the inputs the list alone refuses goes the whole way */
static int sampled(const uint8_t *data, size_t size)
{
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < size; i++)
        h = (h ^ data[i]) * 16777619u;
    return (h & 15) == 0;
}

/* Has case c had its stacks shown and its objectives checked already?  (A
 * 64-bit hash of its bytes, 4096 of them kept.)  Both solve the stack law of
 * each valve, 40 ms an input for a tapered stack under the instrumentation,
 * and many mutations of a list that loads change no value (white space, a
 * comment, a digit back): the same case is not solved twice. */
static int seen_before(const case_t *c)
{
    enum { KEPT = 4096 };
    static uint64_t seen[KEPT];
    uint64_t h = 14695981039346656037u, w;
    for (size_t i = 0; i + sizeof w <= sizeof *c; i += sizeof w) {
        memcpy(&w, (const char *)c + i, sizeof w);
        h = (h ^ w) * 1099511628211u;
    }
    h |= 1; /* 0: an empty slot */
    if (seen[h % KEPT] == h)
        return 1;
    seen[h % KEPT] = h;
    return 0;
}

static void check_design(const case_t *c)
{
    int ref = case_find_design(c, c->reference_design);
    if (ref < 0)
        abort();
    design_t d;
    err_t e = {0};
    if (case_design_from_levels(c, c->design[ref].level, &d, &e) != SO_OK) {
        if (!e.msg[0])
            abort();
        return;
    }
    eval_qs_t *q = calloc(1, sizeof *q);
    if (!q)
        return;
    int rc = evaluate_quasi_static(c, &d, q, &e);
    if (rc == SO_OK &&
        (!isfinite(q->eps_df) || !isfinite(q->eps_s) || !isfinite(q->critical_stress))) {
        fprintf(stderr, "non-finite objective: eps_df %g eps_s %g sigma %g\n", q->eps_df, q->eps_s,
                q->critical_stress);
        abort();
    }
    if (rc != SO_OK && !e.msg[0])
        abort();
    free(q);
}

/* The whole way: the paper case with the body in place. */
static void whole_way(int k, const char *body, size_t n)
{
    char *text = with_stack(k, body, n);
    case_t *c = calloc(1, sizeof *c), *back = calloc(1, sizeof *back);
    char *buf = NULL;
    if (!text || !c || !back)
        goto out;
    err_t e = {0};
    if (case_io_load_string(text, "stack.cfg", c, &e) != SO_OK) {
        if (!e.msg[0])
            abort(); /* a refusal always says why */
        goto out;
    }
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
    if (memcmp(c, back, sizeof *c) != 0) {
        fprintf(stderr, "save -> load changed the case\n");
        abort();
    }
    if (!seen_before(c)) { /* a case met before was shown and checked then */
        FILE *null = fopen("/dev/null", "w");
        if (null) {
            case_stack_show(null, c, DIR_REBOUND);
            case_stack_show(null, c, DIR_COMPRESSION);
            fclose(null);
        }
        check_design(c);
    }
out:
    free(buf);
    free(text);
    free(c);
    free(back);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > 16384 || memchr(data, 0, size))
        return 0;
    int k = data[0] & 1;
    const char *body = (const char *)data + 1;
    err_t e = {0};
    int rc = read_alone(k, body, size - 1, &e);
    if (rc > 0 && !e.msg[0])
        abort(); /* a refusal always says why */
    if (rc == SO_OK || sampled(data, size))
        whole_way(k, body, size - 1);
    return 0;
}
