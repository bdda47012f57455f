/* Plots screen (F7, L): force-velocity (with the band and, on e, the P5-P95
 * scatter envelope), PSD, stress, s-N; the plot fills the terminal.  Every
 * plot draws the design on screen, the design compared with (C) and the
 * pinned designs (pins.h, the list on the screen's first line), each with
 * its own glyph; the PSD plot their spectra, computed by the PSD worker
 * after the design's (jobs_psd_extra).  d: the difference to the reference
 * (force, PSD); b: the force plot zoomed to the band velocities.  The plot
 * is built once and kept: it is built again only when what it shows changes
 * (REACT_PLOT: the design, the case, the pins, a background result, the
 * grid), when the terminal's size or the plot shown changes. */
#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pins.h"
#include "plots.h"
#include "screen.h"

typedef struct {
    screen_t base;
    int kind;           /* the plot shown: a row of kinds[] */
    bool envelope;      /* e: the P5-P95 envelope on the force plot */
    bool difference;    /* d: the force plot as F - F_ref, the PSD plot as L - L_ref */
    bool zoom;          /* b: the force plot at the band velocities */
    plot_t *plot;       /* the last plot built, rendered, and what it was built for: */
    int w, h, for_kind; /* its size and kind, */
    long version;       /* and the app's plot_version */
    /* the pins and the reference as the plots take them, and their spectra
     * (the PSD plot: [0] the reference's, [1 + i] pin i's) */
    design_t pin[PLOTS_MAX_OVERLAY];
    psd_result_t spectrum[1 + PLOTS_MAX_OVERLAY];
    int waiting; /* spectra still computing at the last build */
} plots_screen_t;

/* The spectrum of (d, level) when the worker has it (queued otherwise). */
static const psd_levels_t *spectrum(plots_screen_t *ps, const app_t *a, int k, const design_t *d,
                                    const int level[CASE_NVARS])
{
    /* the design on screen's is the one jobs_psd_request computes */
    bool own = !memcmp(level, a->level, sizeof a->level);
    if (own ? !a->psd_current : !jobs_psd_extra(a->jobs, a->c, d, level, &ps->spectrum[k])) {
        ps->waiting++;
        return NULL;
    }
    const psd_result_t *r = own ? &a->psd : &ps->spectrum[k];
    return r->ok && r->levels.n > 0 ? &r->levels : NULL;
}

/* The pins as overlays; on the PSD plot with their spectra. */
static void pins_input(plots_screen_t *ps, const app_t *a, plots_input_t *in, bool psd)
{
    for (int i = 0; i < a->npin && i < PLOTS_MAX_OVERLAY; i++) {
        if (case_design_from_levels(a->c, a->pin_level[i], &ps->pin[in->n_overlay], NULL))
            continue; /* a pin the case no longer has levels for */
        in->overlay[in->n_overlay] = &ps->pin[in->n_overlay];
        in->overlay_name[in->n_overlay] = a->pin_name[i];
        if (psd)
            in->overlay_levels[in->n_overlay] =
                spectrum(ps, a, 1 + in->n_overlay, &ps->pin[in->n_overlay], a->pin_level[i]);
        in->n_overlay++;
    }
}

/* What the plots show of the app's state (ref: storage for the reference);
 * the PSD plot's (psd) asks for the reference's and the pins' spectra. */
static void plots_input(plots_screen_t *ps, const app_t *a, plots_input_t *in, design_t *ref,
                        bool psd)
{
    memset(in, 0, sizeof *in);
    in->c = a->c;
    in->d = &a->d;
    in->qs = a->qs_ok ? &a->qs : NULL;
    ps->waiting = 0;
    int level[CASE_NVARS];
    const char *name;
    if (app_compared(a, level, &name) && !case_design_from_levels(a->c, level, ref, NULL)) {
        in->ref = ref;
        in->ref_name = name;
        if (psd)
            in->ref_levels = spectrum(ps, a, 0, ref, level);
    }
    pins_input(ps, a, in, psd);
    if (in->n_overlay || in->ref) /* several designs: each named */
        in->d_name = "on screen";
    if (a->psd.ok && a->psd.levels.n > 0) {
        in->levels = &a->psd.levels;
        in->target = &a->psd.target;
    }
    in->psd_stale = !a->psd_current && a->qs_ok;
    in->psd_failed = a->psd_current && !a->psd.ok;
    in->robust = ps->envelope ? app_robust_current(a) : NULL;
    in->difference = ps->difference;
    in->zoom = ps->zoom;
    in->grid = a->grid;
}

/* The force plot, with the envelope's state when it is asked for but not
 * there yet. */
static void force(plot_t *p, const plots_input_t *in, const plots_screen_t *ps, const app_t *a)
{
    plots_force(p, in);
    if (ps->envelope && !in->robust)
        plot_set_note(p,
                      jobs_robust_busy(a->jobs) ? "P5-P95: computing..." : "P5-P95: e computes it");
}

static void psd(plot_t *p, const plots_input_t *in, const plots_screen_t *ps, const app_t *a)
{
    (void)a;
    plots_psd(p, in);
    if (ps->waiting && !plot_note(p)[0])
        plot_set_note(p, plot_mode(p) == PLOT_ASCII ? "the other designs' spectra: computing..."
                                                    : "the other designs' spectra: computing…");
}

static void stress(plot_t *p, const plots_input_t *in, const plots_screen_t *ps, const app_t *a)
{
    (void)ps;
    (void)a;
    plots_stress(p, in);
}

static void sn(plot_t *p, const plots_input_t *in, const plots_screen_t *ps, const app_t *a)
{
    (void)ps;
    (void)a;
    plots_sn(p, in);
}

/* The plots, in the order Left/Right/Tab go through them: a new one is a
 * builder (in plots.c, shared with `shockopt plot`) and a row here. */
static const struct {
    const char *name, *file; /* file: I's picture (`shockopt plot`'s name for it) */
    void (*build)(plot_t *p, const plots_input_t *in, const plots_screen_t *ps, const app_t *a);
} kinds[] = {{"force", "curves", force},
             {"PSD", "psd", psd},
             {"stress", "stress", stress},
             {"s-N", "sn", sn}};
enum { NKINDS = (int)(sizeof kinds / sizeof kinds[0]), KIND_FORCE = 0, KIND_PSD = 1 };

/* A w x h plot of the kind shown, rendered; NULL with e set. */
static plot_t *build(plots_screen_t *ps, app_t *a, int w, int h, err_t *e)
{
    plot_t *p = app_new_plot(a, w, h, e);
    if (!p)
        return NULL;
    plots_input_t in;
    design_t ref;
    plots_input(ps, a, &in, &ref, kinds[ps->kind].build == psd);
    kinds[ps->kind].build(p, &in, ps, a);
    plot_render(p);
    app_trace(a, "plot %s %dx%d", kinds[ps->kind].name, w, h);
    return p;
}

/* The plot of the kind shown at the terminal's size, rendered: the one
 * kept, or built again when what it shows, the size or the kind changed;
 * NULL with e set.  Draw blits it, I draws it as a picture (keys typed
 * ahead, Right then I, change the kind before a frame is drawn). */
static const plot_t *current(plots_screen_t *ps, app_t *a, err_t *e)
{
    int w = COLS - 2, h = LINES - 5;
    if (ps->plot && ps->w == w && ps->h == h && ps->for_kind == ps->kind &&
        ps->version == a->plot_version)
        return ps->plot;
    plot_free(ps->plot);
    ps->plot = build(ps, a, w, h, e);
    ps->w = w;
    ps->h = h;
    ps->for_kind = ps->kind;
    ps->version = a->plot_version;
    return ps->plot;
}

static void draw(screen_t *s, app_t *a)
{
    plots_screen_t *ps = (plots_screen_t *)s;
    char pins[400];
    pins_describe(a, pins, sizeof pins);
    app_print(1, 1, "%s", pins);
    err_t e = {0};
    if (current(ps, a, &e))
        app_blit(a, ps->plot, 2, 1);
    else
        app_print(2, 1, "%s", e.msg);
}

/* I: the plot shown, as its picture curves.png (-diff: F - F_ref, -zoom:
 * the band velocities), psd.png (-diff), stress.png or sn.png. */
static int plots(screen_t *s, app_t *a, const plot_t **p, char *name, char *caption, size_t n)
{
    plots_screen_t *ps = (plots_screen_t *)s;
    err_t e = {0};
    if (!current(ps, a, &e))
        return 0;
    bool diff = ps->difference && (ps->kind == KIND_FORCE || ps->kind == KIND_PSD);
    snprintf(name, n, "%s%s%s", kinds[ps->kind].file, diff ? "-diff" : "",
             ps->zoom && ps->kind == KIND_FORCE ? "-zoom" : "");
    /* the design (named when the case names its levels: dp_design_label)
     * and, on the PSD plot, its eps_PSD, as `shockopt plot -o` titles it:
     * the header that says it on the screen is not in the picture */
    char dl[300];
    dp_design_label(pins_case_name(a->c, a->level), a->level, dl, sizeof dl);
    int len = snprintf(caption, n, "design %s", dl);
    if (ps->kind == KIND_PSD && a->psd_current && a->psd.ok && len > 0 && (size_t)len < n)
        snprintf(caption + len, n - (size_t)len, ", eps_PSD %.4f", a->psd.eps);
    p[0] = ps->plot;
    return 1;
}

static void fini(screen_t *s)
{
    plot_free(((plots_screen_t *)s)->plot);
}

/* Left/Right/h/l/Tab: the previous or next plot. */
static reaction_t k_next(screen_t *s, app_t *a, int key)
{
    (void)a;
    plots_screen_t *ps = (plots_screen_t *)s;
    int d = key == KEY_LEFT || key == 'h' ? NKINDS - 1 : 1;
    ps->kind = (ps->kind + d) % NKINDS;
    return REACT_DRAW;
}

/* e: the P5-P95 envelope of the band forces under the case's scatter (the
 * robust Monte Carlo in the background); e again hides it. */
static reaction_t k_envelope(screen_t *s, app_t *a, int key)
{
    (void)key;
    plots_screen_t *ps = (plots_screen_t *)s;
    ps->envelope = !ps->envelope;
    if (!ps->envelope) {
        app_say(a, false, "envelope hidden");
        return REACT_PLOT;
    }
    ps->kind = KIND_FORCE;
    if (app_robust_current(a) || jobs_robust_busy(a->jobs)) {
        app_say(a, false, "P5-P95 envelope of %d samples of the tolerances", JOBS_ROBUST_SAMPLES);
        return REACT_PLOT;
    }
    return REACT_PLOT | app_robust_start(a);
}

/* d: the force plot (or the PSD plot, when it is shown) as the difference
 * to the reference, or back. */
static reaction_t k_difference(screen_t *s, app_t *a, int key)
{
    (void)key;
    plots_screen_t *ps = (plots_screen_t *)s;
    if (!ps->difference && !a->ref_ok) {
        app_say(a, true, "no reference design to subtract (C picks one)");
        return REACT_DRAW;
    }
    ps->difference = !ps->difference;
    if (ps->kind != KIND_PSD)
        ps->kind = KIND_FORCE;
    if (ps->kind == KIND_PSD)
        app_say(a, false, "PSD plot: %s", ps->difference ? "L - L_ref in dB (d: the levels)" : "L");
    else
        app_say(a, false, "force plot: %s", ps->difference ? "F - F_ref (d: the forces)" : "F");
    return REACT_PLOT;
}

/* b: the force plot at the band velocities (+-1.1 x the fastest), or all. */
static reaction_t k_zoom(screen_t *s, app_t *a, int key)
{
    (void)key;
    plots_screen_t *ps = (plots_screen_t *)s;
    ps->zoom = !ps->zoom;
    ps->kind = KIND_FORCE;
    if (ps->zoom)
        app_say(a, false, "force plot zoomed to the band velocities: +-%.3g m/s (b: all of it)",
                plots_band_vmax(a->c));
    else
        app_say(a, false, "force plot: +-%.3g m/s (b zooms to the band)", plots_force_vmax(a->c));
    return REACT_PLOT;
}

static reaction_t k_pin(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return pins_pick(a);
}

static reaction_t k_unpin(screen_t *s, app_t *a, int key)
{
    (void)s;
    (void)key;
    return pins_clear(a);
}

static const screen_key_t keys[] = {
    {KEY_RIGHT, "Right Left", "the next / previous plot (l h too)", NULL, k_next},
    {'l', NULL, NULL, NULL, k_next},
    {KEY_LEFT, NULL, NULL, NULL, k_next},
    {'h', NULL, NULL, NULL, k_next},
    {'\t', "Tab", "next plot", NULL, k_next},
    {'e', "e", "force plot: P5-P95 band forces under the tolerances", "Envelope", k_envelope},
    {'d', "d", "force (PSD) plot: F - F_ref (dB - dB_ref), the difference to the reference (C)",
     "Diff", k_difference},
    {'b', "b", "force plot: zoom to the band velocities / all of it", "Zoom", k_zoom},
    {'p', "p", "pin (or unpin) a design of the case over the plots (Pareto: p on a row)", "Pin",
     k_pin},
    {'x', "x", "unpin every pinned design", NULL, k_unpin},
};

const screen_ops_t screen_plots = {
    .name = "Plots",
    .fkey = 7,
    .letter = 'L',
    .what = "Plots screen: force, PSD, stress, s-N",
    .bar = "Plots",
    .size = sizeof(plots_screen_t),
    .fini = fini,
    .draw = draw,
    .plots = plots,
    .keys = SCREEN_KEYS(keys),
};
