/* run_progress — the progress value's names and its line (run_progress.h). */
#include "run_progress.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *run_state_name(run_state_t s)
{
    static const char *const names[] = {"created",  "seeding", "running", "refining",
                                        "finished", "stopped", "failed"};
    return s >= RUN_CREATED && s <= RUN_FAILED ? names[s] : "unknown";
}

static void field(run_line_t *l, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void field(run_line_t *l, const char *fmt, ...)
{
    if (l->n >= RUN_LINE_FIELDS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(l->text[l->n++], sizeof l->text[0], fmt, ap);
    va_end(ap);
}

void run_line_join(const run_line_t *l, size_t width, char *out, size_t size)
{
    size_t len = 0;
    out[0] = 0;
    for (int i = 0; i < l->n; i++) {
        size_t add = strlen(l->text[i]) + (i ? 2 : 0);
        if (len + add > width || len + add >= size)
            break;
        len += (size_t)snprintf(out + len, size - len, "%s%s", i ? ", " : "", l->text[i]);
    }
}

/* A duration as people read it: 42 s, 12 min, 3.2 h. */
static void duration(double s, char *out, size_t size)
{
    if (!isfinite(s) || s < 0)
        snprintf(out, size, "?");
    else if (s < 100)
        snprintf(out, size, "%.0f s", s);
    else if (s < 6000)
        snprintf(out, size, "%.0f min", s / 60);
    else
        snprintf(out, size, "%.1f h", s / 3600);
}

/* "3 ranks (3 up), busy 97 95 96 %" (many ranks: the lowest and the mean). */
static void rank_field(run_line_t *l, const run_progress_t *p)
{
    if (p->ranks < 2)
        return;
    if (p->ranks > RUN_SHOW_RANKS) {
        field(l, "%d ranks (%d up), busy min %.0f %% mean %.0f %%", p->ranks, p->ranks_up,
              p->busy_min, p->busy_mean);
        return;
    }
    char b[80];
    size_t len = 0;
    b[0] = 0;
    for (int r = 0; r < p->ranks && len < sizeof b; r++)
        len += (size_t)snprintf(b + len, sizeof b - len, "%s%.0f", r ? " " : "", p->busy[r]);
    field(l, "%d ranks (%d up), busy %s %%", p->ranks, p->ranks_up, b);
}

static void optimize_line(const run_progress_t *p, run_line_t *l)
{
    int m = p->m > 0 && p->m <= OPT_MAX_OBJ ? p->m : 3;
    char eta[32], el[32], best[96];
    size_t len = 0;
    for (int j = 0; j < m && len < sizeof best; j++)
        len += (size_t)snprintf(best + len, sizeof best - len, "%s%.4g", j ? " " : "", p->best[j]);
    duration(p->eta, eta, sizeof eta);
    duration(p->elapsed, el, sizeof el);
    field(l, "gen %d", p->generation);
    field(l, "front %d", p->front_size);
    field(l, "HV %.5g", p->hv);
    field(l, "%.3g ev/s", p->rate);
    field(l, "ETA %s", eta);
    field(l, "best %s", best);
    field(l, "%ld evaluations (%ld unique)", p->evaluations, p->unique);
    field(l, "%s elapsed", el);
}

static void enumerate_line(const run_progress_t *p, run_line_t *l)
{
    double done = (double)p->evaluations;
    double pct = p->designs > 0 ? 100.0 * done / p->designs : 100.0;
    char eta[32], el[32];
    duration(p->eta, eta, sizeof eta);
    duration(p->elapsed, el, sizeof el);
    field(l, "enumerate %.0f %%", floor(pct));
    field(l, "%.3g ev/s", p->rate);
    field(l, "ETA %s", eta);
    field(l, "%ld of %.0f designs", p->evaluations, p->designs);
    field(l, "%s elapsed", el);
}

void run_progress_line(const run_progress_t *p, run_line_t *l)
{
    l->n = 0;
    if (p->kind == RUN_ENUMERATE)
        enumerate_line(p, l);
    else
        optimize_line(p, l);
    rank_field(l, p);
}

bool run_progress_has_hv(const run_progress_t *p)
{
    return p->kind == RUN_OPTIMIZE;
}
