/* app — the TUI's application state (one struct, no globals) and the
 * services every screen uses: the status line and message log, undo/redo,
 * evaluation of the design, prompts and questions, drawing helpers, the
 * ranking of the front, the background requests.  It knows no screen: the
 * screens (screen.h, one file each) use it, the key map and the loop
 * (keymap.c, tui.c) drive them. */
#ifndef SHOCKOPT_APP_H
#define SHOCKOPT_APP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "case.h"
#include "damper_problem.h"
#include "err.h"
#include "evaluate.h"
#include "follow.h"
#include "jobs.h"
#include "line_edit.h"
#include "plot.h"
#include "plots.h"
#include "reaction.h"

enum { C_HEAD = 1, C_BAD, C_GOOD, C_BAR, C_SERIES }; /* colour pairs; series from C_SERIES */
#define MAX_UNDO   64
#define APP_LOG_N  50 /* messages kept for the log screen */
#define APP_HIST_N 32 /* prompts with a history; then the oldest slot is reused */
#define MIN_W      80
#define MIN_H      24
/* the name S gives the design on screen in the case */
#define APP_SAVED_DESIGN "edited"

/* An undo step: the case and the design on screen, and, for a step that
 * changed the case's file (R opening one, a run attached: app_push_undo_file),
 * the file it replaced: an undo gives it back, so ^S writes there, not to the
 * file opened after.  Other steps leave the file as it is now (an edit undone
 * after a save-as stays with the file saved to).  The session's choice of the
 * design compared with (C, n) is no case edit and not undone. */
/* What the case's file was when this session last read or wrote it: ^S
 * asks before writing over a file changed since (app_file_changed). */
typedef struct {
    bool known;
    unsigned long long dev, ino, size;
    long long mtime_s, mtime_ns;
} app_file_stamp_t;

typedef struct {
    case_t c;
    int level[CASE_NVARS];
    char path[512];
    app_file_stamp_t stamp;
    bool file_step;
} snap_t;

struct app;
/* The answer to a prompt (the text typed) or to a question (its argument);
 * ctx is what the asker passed (its screen, say). */
typedef reaction_t (*app_answer_fn)(struct app *a, void *ctx, const char *text);

typedef struct app {
    case_t *c;
    char path[512];
    app_file_stamp_t stamp; /* path's file as last read or written here */
    bool comments_said;     /* a save over an existing file said its comments go (once) */
    bool dirty; /* changed since saved or loaded; app_modified says if it still differs */
    int level[CASE_NVARS];
    design_t d;
    eval_qs_t qs;
    bool qs_ok;
    eval_qs_t ref_qs; /* the design compared with (Design: the force difference to it) */
    bool ref_ok;
    /* the design compared with (Design's Δ ref, the Plots' reference curve):
     * the case's reference_design, unless C picked another for the session
     * (cmp_own: its name or "[levels]" and levels; not saved) */
    bool cmp_own;
    char cmp_name[CASE_NAME_LEN];
    int cmp_level[CASE_NVARS];
    /* designs pinned over the plots (pins.h), each an overlay with its own
     * glyph (plots_overlay_glyph): session state, not saved with the case */
    int npin;
    char pin_name[PLOTS_MAX_OVERLAY][CASE_NAME_LEN];
    int pin_level[PLOTS_MAX_OVERLAY][CASE_NVARS];
    char qs_err[512];
    /* background */
    int wake[2];
    jobs_t *jobs;
    long psd_seq, psd_seen;
    psd_result_t psd;
    bool psd_current;
    long psd_extra_seen; /* jobs_psd_extra_version at the last look */
    /* robust yield (y on Design): request number, the design (psd_seq) it was for */
    long robust_req, robust_seen, robust_for;
    robust_job_t robust;
    bool robust_have;
    /* eps_PSD at the case's long record (r on Design): request number, the
     * design (psd_seq) it was for */
    long long_req, long_seen, long_for;
    long_job_t longrec;
    bool long_have;
    /* sensitivity (z): request number, the design (psd_seq) and levels it was for */
    long sens_req, sens_seen, sens_for;
    int sens_level[CASE_NVARS];
    sens_job_t *sens;
    bool sens_have;
    /* the run followed (follow.h: started by s, attached on the Runs screen
     * or by --run), its status as the screens read it */
    follow_t *follow;
    opt_status_t *opt;
    long opt_seen;
    char runs_folder[1024];    /* where runs live (study/runs.h) */
    int runs_going;            /* runs running there, for the header */
    double runs_checked;       /* monotonic s of that count */
    char extra_runs[16][1024]; /* directories given by --run, listed on the Runs screen */
    int nextra;
    char head_shown[64]; /* the header's run part drawn last, when (monotonic s), live */
    double head_at;
    bool head_live;
    /* Pareto ranking: the case's preferences group (c, reference, weights,
     * normalize; edited by the Pareto keys, saved with the case) as the CLI's
     * rank reads it (dp_results_init); rank_vs_design ranks from the Design
     * screen's design instead (not saved) */
    int nrank;
    int order[JOBS_MAX_FRONT];
    double dist[JOBS_MAX_FRONT], score[JOBS_MAX_FRONT];
    bool rank_vs_design;
    case_t *rank_case; /* the case the reference point was computed for */
    bool rank_design;  /* ... from the Design screen's design (rank_level) */
    int rank_level[CASE_NVARS];
    int rank_m;
    double rank_record; /* the front's eps_PSD record it was computed at (0: the case's) */
    double rank_p0[4];
    bool rank_ok;
    char autosave[600]; /* where the last finished run's front was saved */
    /* view settings shared by the screens */
    bool grid;         /* # on every plot */
    long plot_version; /* bumps when what the plots show changes (REACT_PLOT) */
    /* the prompt (the status line edits a text) */
    bool editing;
    line_edit_t edit;
    char edit_label[200], edit_hint[256]; /* hint: the allowed range, above the prompt */
    app_answer_fn edit_done;
    void *edit_ctx;
    bool edit_paths; /* Tab completes a path (Open, Save, Export) */
    /* Up/Down history of each prompt, by its label, for the session */
    struct {
        char label[200];
        line_edit_history_t h;
    } hist[APP_HIST_N];
    int nhist;
    bool asking_quit, quit_after_save;
    app_answer_fn confirm_fn; /* a pending yes/no question: y calls confirm_fn(ctx, arg) */
    void *confirm_ctx;
    char confirm_arg[LINE_EDIT_MAX];
    char confirm_no[300];     /* said on any answer but y ("" = "not done") */
    char log[APP_LOG_N][520]; /* the last messages, oldest first */
    int nlog;
    long said;                   /* bumps with every message (the loop draws it) */
    char search[LINE_EDIT_MAX];  /* the last / text */
    char picture[LINE_EDIT_MAX]; /* the last picture I wrote: the next one's directory, format */
    char status[512];
    bool status_bad;
    bool ascii, mono, mouse;
    int spin;
    FILE *trace; /* SHOCKOPT_TUI_TRACE: one line per frame and plot built, or NULL */
    snap_t *undo[MAX_UNDO], *redo[MAX_UNDO];
    int nundo, nredo;
    snap_t *saved; /* the state as last saved or loaded (app_mark_saved), NULL not known */
} app_t;

/* ---- messages */
void app_say(app_t *a, bool bad, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* Say e's message as a refusal; returns REACT_DRAW. */
reaction_t app_fail(app_t *a, const err_t *e);
/* One line to the trace file, when there is one (SHOCKOPT_TUI_TRACE). */
void app_trace(const app_t *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- drawing helpers */
/* printf at (y, x), clipped before the last column (nothing wraps). */
void app_print(int y, int x, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* The lines text takes from column x with app_print's room, wrapped at
 * spaces (text_wrap: a word or a number is never cut). */
int app_wrap_count(int x, const char *text);
/* text from (y, x) wrapped so onto the lines below, at most max of them (a
 * longer one ends its last with " ..."); returns the lines drawn. */
int app_print_wrap(int y, int x, int max, const char *text);
int app_attr_series(const app_t *a, int s);
int app_attr_bad(const app_t *a);
char app_spinner(const app_t *a); /* | / - \ turning while work runs */
/* v in at most width columns: "%.3g", fewer digits when that is wider
 * (-3.43e-10 in 8 columns is -3.4e-10), never a number cut (a column of
 * width w shows what it holds). */
void app_fmt_fit(char *buf, size_t n, double v, int width);
void app_blit(app_t *a, plot_t *p, int y, int x);
void app_pad_range(double *lo, double *hi);
/* A w x h plot in the app's glyphs; NULL with e set when out of memory. */
plot_t *app_new_plot(const app_t *a, int w, int h, err_t *e);

/* ---- undo, redo, evaluation, edits */
void app_clear_stack(snap_t **s, int *n);
/* Before every change of the case or the levels: the state for undo (a
 * new change drops redo).  Fails (nothing may change) without memory. */
int app_push_undo(app_t *a, err_t *e);
/* The same for a step that is about to change the case's file (a->path). */
int app_push_undo_file(app_t *a, err_t *e);
/* a->path's file as it is now, read or written by this session (stamp). */
void app_file_stamp(app_t *a);
/* The case, the levels and a->path's file are what was just saved or loaded
 * (stamped, kept as a->saved, not modified). */
void app_mark_saved(app_t *a);
/* Whether there are unsaved edits: changes since then (dirty) that left the
 * case, the levels or the file other than a->saved, compared, not counted
 * (found by review: u back to the file's state, or U back to what ^S saved,
 * still said "(modified)"). */
bool app_modified(const app_t *a);
/* Whether a->path's file differs from its stamp: another program (another
 * TUI, an editor) wrote it since (found by review: ^S overwrote a case
 * another TUI had saved, its edits lost).  A file gone is no change. */
bool app_file_changed(const app_t *a);
/* u / U: back (forward) one change; REACT_EVAL, or a message why not. */
reaction_t app_undo(app_t *a);
reaction_t app_redo(app_t *a);
/* The verdict of the design now, eps_PSD requested from the worker: the
 * loop's answer to REACT_EVAL (handlers return that, they do not call it). */
void app_evaluate(app_t *a);
/* Parse text into case field `field` (case_io_field_*) with every rule of
 * the loader, on a copy; on success the edit is undoable (returns SO_OK, the
 * caller returns REACT_EVAL), otherwise the message says why.  Model and
 * Optimize screens edit this way. */
int app_edit_field(app_t *a, int field, const char *text);
/* The same for n fields at once: one undo step, one message. */
int app_edit_fields(app_t *a, int n, const int *field, const char *const *text);
/* The design a case opens on: the one the TUI saved ("edited", the design
 * that was on screen), else its reference_design. */
void app_load_design_of_case(app_t *a);
/* The design compared with: its levels and name (a->cmp_* or the case's
 * reference_design); false when there is none. */
bool app_compared(const app_t *a, int level[CASE_NVARS], const char **name);
/* ref_qs of the design compared with (app_evaluate does it too). */
void app_evaluate_reference(app_t *a);

/* ---- prompts and questions (answered through the key map) */
void app_prompt(app_t *a, const char *label, const char *initial, app_answer_fn done, void *ctx);
void app_prompt_hint(app_t *a, const char *hint); /* after app_prompt */
void app_prompt_paths(app_t *a);                  /* after app_prompt: Tab completes paths */
/* Ask question (y/n); on y, yes(a, ctx, arg) runs. */
void app_confirm(app_t *a, const char *question, app_answer_fn yes, void *ctx, const char *arg);
/* After app_confirm: what is said when the answer is not y. */
void app_confirm_no(app_t *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- background work */
/* y (Design), e (Plots): the robust yield of the design in the background. */
reaction_t app_robust_start(app_t *a);
/* The robust result when it belongs to the design on screen, else NULL. */
const robust_result_t *app_robust_current(const app_t *a);

/* ---- the front */
/* The front with the Pareto screen's ranking settings (c, reference, weights). */
void app_front_results(app_t *a, dp_results_t *r);
/* The loop's answer to REACT_RANK. */
void app_rank_front(app_t *a);
/* The '#' header lines of a file the TUI writes, the CLI's own
 * (dp_records_about_write): sub names the writer; front: the last run's
 * settings and seed, else the Design screen's design.  "" when too long. */
void app_about(const app_t *a, const char *sub, bool front, char *buf, size_t n);
/* Save the finished run's front in a new results directory (a->autosave). */
void app_autosave_front(app_t *a);
/* Follow the run in dir (Runs screen's Enter, l and r, --run), resumed
 * first when resume: its case (its result.cfg, else the case file it read)
 * is loaded first when take_case or when its design space is not this
 * case's (refused while edits are unsaved).  A directory without a readable
 * progress.cfg (no run, or its files gone) is refused, nothing changed.
 * REACT_RANK (REACT_EVAL too when the case changed) when it is followed,
 * else a message why not and REACT_DRAW. */
reaction_t app_attach_run(app_t *a, const char *dir, bool take_case, bool resume);

#endif
