/* Sensitivity screen (z): Sobol first-order and total indices with their
 * bootstrap intervals and the elasticities of one output of the design to
 * every scatter parameter, computed in the background (issue 14). */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "robust.h"
#include "screen.h"

typedef struct {
    screen_t base; /* the scatter parameters */
    int out;       /* the output shown (Left/Right) */
} sens_screen_t;

/* Output o of robust_damper_model: eps_DF, the critical stress, then the
 * band forces (rebound rows, then compression rows). */
static const char *output_name(const case_t *c, int o, char *buf, size_t n)
{
    if (o == 0)
        return "eps_DF";
    if (o == 1)
        return "critical disc stress";
    int b = o - 2, k = b < c->band[DIR_REBOUND].n ? DIR_REBOUND : DIR_COMPRESSION;
    if (k == DIR_COMPRESSION)
        b -= c->band[DIR_REBOUND].n;
    snprintf(buf, n, "%s force at %.3g m/s", direction_name((direction_t)k),
             c->band[k].row[b].velocity);
    return buf;
}

static bool current(const app_t *a)
{
    return a->sens_have && a->sens->ok && a->sens_for == a->psd_seq;
}

static int rows(const screen_t *s, const app_t *a)
{
    (void)s;
    return a->sens_have && a->sens->ok ? a->sens->k : 0;
}

static void row_text(const screen_t *s, const app_t *a, int i, char *buf, size_t n)
{
    (void)s;
    (void)a;
    snprintf(buf, n, "%s", robust_param_name(i));
}

static void draw(screen_t *scr, app_t *a)
{
    const sens_job_t *s = a->sens;
    if (jobs_sens_busy(a->jobs)) {
        app_print(2, 1, "sensitivity %c computing: %d base samples x %d model runs each",
                  app_spinner(a), JOBS_SENS_SAMPLES, robust_param_count() + 2);
        return;
    }
    if (!a->sens_have) {
        app_print(2, 1, "No sensitivity yet: z (on Design or here) computes it for the design.");
        return;
    }
    if (!s->ok) {
        app_print(2, 1, "sensitivity failed: %s", s->error);
        return;
    }
    char nb[96], head[256], note[160];
    int o = ((sens_screen_t *)scr)->out % s->ny;
    snprintf(head, sizeof head, "%s of design [%d %d %d %d %d %d]%s  (Left/Right: output %d of %d)",
             output_name(a->c, o, nb, sizeof nb), a->sens_level[0], a->sens_level[1],
             a->sens_level[2], a->sens_level[3], a->sens_level[4], a->sens_level[5],
             current(a) ? "" : ", stale: z recomputes", o + 1, s->ny);
    /* a heading wider than the line (a band force's, stale) takes the empty
     * line above it too */
    app_print_wrap(app_wrap_count(1, head) > 1 ? 1 : 2, 1, 2, head);
    app_print(3, 1, "%-26s %-22s %-19s %8s", "scatter parameter", "S1 [95% CI]", "ST [95% CI]",
              "elast."); /* 8 columns: the note below says what it is */
    snprintf(note, sizeof note,
             "S1 Saltelli, ST Jansen, %d base samples, seed 1; elast. d ln y/d ln p at nominal",
             JOBS_SENS_SAMPLES);
    /* the note under the table, wrapped (two lines at 80 columns): the
     * table gives it the lines */
    int nl = app_wrap_count(1, note);
    list_view_t *lv = &scr->list;
    list_view_frame_t f = list_view_draw(lv, s->k, 4, LINES - 6 - nl, 1);
    for (int r = 0; r < f.count; r++) {
        int j = lv->top + r, i = j * s->ny + o;
        if (j == lv->sel)
            attron(A_REVERSE);
        char el[16]; /* the last column at 80: 8 wide, a number never cut (-3.4e-10) */
        app_fmt_fit(el, sizeof el, s->el[i], 8);
        app_print(f.y + r, 1, "%-26.26s %6.3f [%6.3f %6.3f] %5.3f [%5.3f %5.3f] %8s",
                  robust_param_name(j), s->s1[i], s->s1_lo[i], s->s1_hi[i], s->st[i], s->st_lo[i],
                  s->st_hi[i], el);
        if (j == lv->sel)
            attroff(A_REVERSE);
    }
    app_print_wrap(LINES - 2 - nl, 1, nl, note);
}

/* z: the sensitivity of the design on screen, in the background. */
static reaction_t show(screen_t *s, app_t *a)
{
    (void)s;
    if (!a->qs_ok) {
        app_say(a, true, "sensitivity: the design does not evaluate");
        return REACT_DRAW;
    }
    int rc = jobs_sens_request(a->jobs, a->c, &a->d, a->sens_req + 1);
    if (rc) {
        if (rc < 0)
            app_say(a, true, "sensitivity: one is still running");
        else
            app_say(a, true, "sensitivity: its thread could not start: %s", strerror(rc));
        return REACT_DRAW;
    }
    a->sens_req++;
    a->sens_for = a->psd_seq;
    memcpy(a->sens_level, a->level, sizeof a->sens_level);
    app_say(a, false, "sensitivity of the design: %d base samples in the background",
            JOBS_SENS_SAMPLES);
    return REACT_DRAW;
}

/* Left/Right/h/l: the previous or next output. */
static reaction_t k_output(screen_t *s, app_t *a, int key)
{
    if (!a->sens_have || !a->sens->ok)
        return REACT_NONE;
    int ny = a->sens->ny, d = key == KEY_LEFT || key == 'h' ? -1 : 1;
    sens_screen_t *ss = (sens_screen_t *)s;
    ss->out = ((ss->out + d) % ny + ny) % ny;
    return REACT_DRAW;
}

static const screen_key_t keys[] = {
    {KEY_RIGHT, "Right Left", "the next / previous output (l h too)", NULL, k_output},
    {'l', NULL, NULL, NULL, k_output},
    {KEY_LEFT, NULL, NULL, NULL, k_output},
    {'h', NULL, NULL, NULL, k_output},
};

const screen_ops_t screen_sens = {
    .name = "Sensitivity",
    .letter = 'z',
    .what = "sensitivity: Sobol indices, elasticities (background)",
    .size = sizeof(sens_screen_t),
    .show = show,
    .draw = draw,
    .rows = rows,
    .row_text = row_text,
    .keys = SCREEN_KEYS(keys),
};
