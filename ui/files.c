/* files — save, open and export from the TUI (files.h). */
#include "files.h"

#include <ctype.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "atomic_file.h"
#include "case_io.h"
#include "curves.h"
#include "damper_problem.h"
#include "fv_curve.h"
#include "picture.h"
#include "run_dir.h"
#include "screen.h"

static bool exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The case as S saves it: the design on screen kept as the case's design
 * "edited" (the one the TUI opens on); the case's reference_design, the
 * design compared with, changes only when C is asked to (compare.h).  With
 * the most named designs a case may hold and none "edited" there is no room
 * for it: an error (saving without it would drop the design on screen). */
static int case_to_save(const app_t *a, case_t *c, err_t *e)
{
    *c = *a->c;
    int k = case_find_design(c, APP_SAVED_DESIGN);
    if (k < 0 && c->n_designs >= CASE_MAX_DESIGNS)
        return err_set(e, SO_ERR_INPUT,
                       "the case has %d named designs, the most it may hold: no room to keep the "
                       "design on screen as \"%s\" (delete one in the file, or name this one "
                       "instead of another); not saved",
                       c->n_designs, APP_SAVED_DESIGN);
    if (k < 0)
        k = c->n_designs++;
    snprintf(c->design[k].name, sizeof c->design[k].name, APP_SAVED_DESIGN);
    snprintf(c->design[k].note, sizeof c->design[k].note, "saved from the TUI");
    memcpy(c->design[k].level, a->level, sizeof a->level);
    return SO_OK;
}

/* Save to t (case_to_save). */
static reaction_t write_case(app_t *a, void *ctx, const char *t)
{
    (void)ctx;
    bool quit = a->quit_after_save;
    a->quit_after_save = false;
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    if (!c) {
        err_set(&e, SO_ERR_RUN, "out of memory: %s not saved", t);
        return app_fail(a, &e);
    }
    reaction_t r = REACT_DRAW;
    bool over = exists(t); /* its own comments go: said once a session, as case save says */
    if (case_to_save(a, c, &e) || case_io_save(t, c, &e)) {
        app_fail(a, &e);
    } else {
        *a->c = *c;
        snprintf(a->path, sizeof a->path, "%.511s", t);
        app_mark_saved(a);
        if (over && !a->comments_said) {
            a->comments_said = true;
            app_say(a, true, "saved %s: its own comments replaced by the program's", t);
        } else {
            app_say(a, false, "saved %s", t);
        }
        if (quit)
            r |= REACT_QUIT;
    }
    free(c);
    return r;
}

/* Whether path is a file of a run's directory (one with the run's
 * progress.cfg): a case attached from a run (tui --run, Enter on Runs) is
 * read from there, and its result.cfg or CASE.cfg are the run's own (found
 * by review: ^S wrote the edits over the run's result.cfg, and over its case
 * a resume then refused). */
static bool in_run_dir(const char *path)
{
    char dir[600], progress[700];
    const char *slash = strrchr(path, '/');
    int n = slash ? snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path)
                  : snprintf(dir, sizeof dir, ".");
    return n > 0 && (size_t)n < sizeof dir &&
           run_dir_path(dir, RUN_FILE_PROGRESS, progress, sizeof progress, NULL) == SO_OK &&
           exists(progress);
}

/* The case's own file changed on disk since this session read or wrote it:
 * written over only after a y. */
static reaction_t ask_changed(app_t *a, void *ctx, const char *t)
{
    char q[LINE_EDIT_MAX + 120];
    snprintf(q, sizeof q,
             "%s changed on disk since it was opened or saved here (another TUI, an editor?): "
             "overwrite it?",
             t);
    app_confirm(a, q, write_case, ctx, t);
    return REACT_DRAW;
}

/* Another file of that name is overwritten only after a y; the case's own
 * file is saved over without asking (that is what Save means), unless it is
 * a run's. */
static reaction_t typed_save(app_t *a, void *ctx, const char *t)
{
    if (!t[0]) {
        a->quit_after_save = false;
        app_say(a, true, "no file name: not saved");
        return REACT_DRAW;
    }
    struct stat st; /* refused at once (it asked to overwrite a directory first) */
    if (stat(t, &st) == 0 && !S_ISREG(st.st_mode)) {
        a->quit_after_save = false;
        app_say(a, true, "%s: not a regular file: not saved", t);
        return REACT_DRAW;
    }
    if ((strcmp(t, a->path) || in_run_dir(t)) && exists(t)) {
        char q[LINE_EDIT_MAX + 40];
        snprintf(q, sizeof q, "%s exists: overwrite it?", t);
        app_confirm(a, q, write_case, ctx, t);
        return REACT_DRAW;
    }
    if (!strcmp(t, a->path) && app_file_changed(a))
        return ask_changed(a, ctx, t);
    return write_case(a, ctx, t);
}

reaction_t files_save(app_t *a)
{
    bool run = a->path[0] && in_run_dir(a->path);
    app_prompt(a, run ? "the case is a run's: save it as" : "save case as",
               a->path[0] && !run ? a->path : "shockopt-case.cfg", typed_save, NULL);
    app_prompt_paths(a);
    return REACT_DRAW;
}

reaction_t files_save_now(app_t *a)
{
    char path[sizeof a->path];
    memcpy(path, a->path, sizeof path); /* write_case sets a->path */
    if (path[0] && !in_run_dir(path) && app_file_changed(a))
        return ask_changed(a, NULL, path);
    return path[0] && !in_run_dir(path) ? write_case(a, NULL, path) : files_save(a);
}

static reaction_t typed_open(app_t *a, void *ctx, const char *t)
{
    (void)ctx;
    err_t e = {0};
    if (!t[0]) { /* it said ": cannot open: No such file or directory" */
        app_say(a, true, "no file name: nothing opened");
        return REACT_DRAW;
    }
    case_t *c = malloc(sizeof *c);
    if (!c) {
        err_set(&e, SO_ERR_RUN, "out of memory: %s not opened", t);
        return app_fail(a, &e);
    }
    reaction_t r = REACT_DRAW;
    if (case_io_load_file(t, c, &e) || app_push_undo_file(a, &e)) {
        app_fail(a, &e);
    } else {
        *a->c = *c;
        snprintf(a->path, sizeof a->path, "%.511s", t);
        app_load_design_of_case(a);
        a->cmp_own = false; /* compared with the new case's reference_design */
        app_mark_saved(a);
        app_say(a, false, "opened %s", t);
        r = REACT_EVAL | files_recovery_offer(a); /* the loop clamps: fewer band rows, say */
    }
    free(c);
    return r;
}

/* Unsaved edits are set aside only after a y (u undoes the open): Open had
 * replaced them without a word (found by a probe of the prompts). */
static reaction_t typed_open_ask(app_t *a, void *ctx, const char *t)
{
    if (t[0] && app_modified(a)) {
        char q[LINE_EDIT_MAX + 80];
        snprintf(q, sizeof q, "the case has unsaved changes: open %s instead (u brings them back)?",
                 t);
        app_confirm(a, q, typed_open, ctx, t);
        return REACT_DRAW;
    }
    return typed_open(a, ctx, t);
}

reaction_t files_open(app_t *a)
{
    app_prompt(a, "open case file", a->path, typed_open_ask, NULL);
    app_prompt_paths(a);
    return REACT_DRAW;
}

/* The table `shockopt curves` writes for the design (study/curves), below
 * the TUI's '#' lines; a point not found fails the export. */
static int write_curves(FILE *f, const void *arg, err_t *e)
{
    const app_t *a = arg;
    char about[4096];
    app_about(a, "tui export", false, about, sizeof about);
    damper_t *dm = NULL;
    int rc = damper_create(a->c, &a->d, &dm, e);
    if (!rc) {
        fputs(about, f);
        rc = curves_write(f, dm, FV_CURVE_VMAX, FV_CURVE_POINTS, e);
    }
    damper_free(dm);
    return rc;
}

static reaction_t write_export(app_t *a, void *ctx, const char *dir)
{
    (void)ctx;
    dp_results_t r;
    app_front_results(a, &r); /* the export ranks as the Pareto screen does */
    char comment[4096];
    app_about(a, "tui export", true, comment, sizeof comment);
    r.comment = comment;
    err_t e = {0};
    if (atomic_file_write_in(dir, "curves.csv", write_curves, a, &e) ||
        (r.n > 0 && dp_write_atomic(dir, "pareto.csv", dp_write_pareto, &r, &e)))
        return app_fail(a, &e);
    app_say(a, false, "wrote %s/curves.csv%s", dir, r.n > 0 ? " and pareto.csv" : "");
    return REACT_DRAW;
}

static reaction_t typed_export(app_t *a, void *ctx, const char *dir)
{
    if (!dir[0]) { /* "" + "/curves.csv" was the root's (found by a probe of the prompts) */
        app_say(a, true, "no directory name: not exported");
        return REACT_DRAW;
    }
    char p1[LINE_EDIT_MAX + 16], p2[LINE_EDIT_MAX + 16];
    snprintf(p1, sizeof p1, "%s/curves.csv", dir);
    snprintf(p2, sizeof p2, "%s/pareto.csv", dir);
    if (exists(p1) || (a->opt->n > 0 && exists(p2))) {
        char q[LINE_EDIT_MAX + 60];
        snprintf(q, sizeof q, "%s already has curves.csv or pareto.csv: overwrite?", dir);
        app_confirm(a, q, write_export, ctx, dir);
        return REACT_DRAW;
    }
    return write_export(a, ctx, dir);
}

reaction_t files_export(app_t *a)
{
    app_prompt(a, "export CSV to directory", ".", typed_export, NULL);
    app_prompt_paths(a);
    return REACT_DRAW;
}

/* ------------------------------------------------------------ picture */

/* y (or no file there): the plots s shows now, drawn into t. */
static reaction_t write_picture(app_t *a, void *ctx, const char *t)
{
    screen_t *s = ctx;
    const plot_t *p[SCREEN_MAX_PLOTS];
    char name[256], caption[256] = "";
    int n = s->ops->plots ? s->ops->plots(s, a, p, name, caption, sizeof name) : 0;
    err_t e = {0};
    int fmt = picture_format_require(t, &e);
    if (fmt < 0) {
        app_say(a, true, "%s; no picture written", e.msg);
        return REACT_DRAW;
    }
    if (n == 0) {
        app_say(a, true, "%s shows no plot now: no picture written", s->ops->name);
        return REACT_DRAW;
    }
    long long bytes = -1;
    int rc = picture_plots_write(p, n, (picture_format_t)fmt, PICTURE_PLOT_W, PICTURE_PLOT_H,
                                 caption, t, &bytes, &e);
    picture_release_fonts(); /* as a command that drew pictures does: nothing kept */
    if (rc) {
        app_say(a, true, "%s; no picture written", e.msg);
        return REACT_DRAW;
    }
    snprintf(a->picture, sizeof a->picture, "%s", t);
    char upper[8];
    snprintf(upper, sizeof upper, "%s", picture_format_names[fmt]);
    for (char *c = upper; *c; c++)
        *c = (char)toupper((unsigned char)*c);
    /* a plot drawn while its data is being computed says so on it, and here */
    const char *note = "";
    for (int i = 0; i < n && !note[0]; i++)
        note = plot_note(p[i]);
    app_say(a, false, "wrote %s: %s, %dx%d %s, %lld bytes%s%s", t, upper, n * PICTURE_PLOT_W,
            PICTURE_PLOT_H, fmt == PICTURE_PNG ? "px" : "pt", bytes,
            note[0] ? "; drawn with its note: " : "", note);
    return REACT_DRAW;
}

/* A name that is not a picture's is refused at once; a file there is
 * written over only after a y (anything else but a regular file is the
 * write's refusal). */
static reaction_t typed_picture(app_t *a, void *ctx, const char *t)
{
    err_t e = {0};
    if (picture_format_require(t, &e) < 0) {
        app_say(a, true, "%s; no picture written", e.msg);
        return REACT_DRAW;
    }
    struct stat st;
    if (stat(t, &st) == 0 && S_ISREG(st.st_mode)) {
        char q[LINE_EDIT_MAX + 40];
        snprintf(q, sizeof q, "%s exists: overwrite it?", t);
        app_confirm(a, q, write_picture, ctx, t);
        app_confirm_no(a, "not overwritten: no picture written");
        return REACT_DRAW;
    }
    return write_picture(a, ctx, t);
}

reaction_t files_picture(app_t *a, screen_t *s)
{
    const plot_t *p[SCREEN_MAX_PLOTS];
    char name[256], caption[256], def[LINE_EDIT_MAX];
    if (!s->ops->plots || s->ops->plots(s, a, p, name, caption, sizeof name) == 0) {
        app_say(a, true, "%s shows no plot: nothing to write as a picture", s->ops->name);
        return REACT_DRAW;
    }
    /* the last picture's directory and format, else the current directory's PNG */
    const char *last = a->picture, *slash = strrchr(last, '/');
    int fmt = picture_format_of_path(last);
    snprintf(def, sizeof def, "%.*s%s.%s", slash ? (int)(slash + 1 - last) : 0, last, name,
             picture_format_names[fmt >= 0 ? fmt : PICTURE_PNG]);
    app_prompt(a, "write the plot as a picture", def, typed_picture, s);
    char hint[160];
    snprintf(hint, sizeof hint,
             "the extension picks the format: .png (%dx%d pixels a plot), .svg or .pdf (points)",
             PICTURE_PLOT_W, PICTURE_PLOT_H);
    app_prompt_hint(a, hint);
    app_prompt_paths(a);
    return REACT_DRAW;
}

/* ------------------------------------------------------------ recovery */

/* The recovery files of the case shown: beside it, and in the runs folder. */
static void recovery_paths(const app_t *a, char *beside, char *folder, size_t n)
{
    const char *slash = strrchr(a->path, '/');
    snprintf(beside, n, "%.900s.save", a->path);
    snprintf(folder, n, "%.900s/%.100s.save", a->runs_folder,
             a->path[0] ? (slash ? slash + 1 : a->path) : "built-in.cfg");
    if (!a->path[0])
        beside[0] = '\0';
}

int files_recovery_write(app_t *a, char *path, size_t n, err_t *e)
{
    char beside[1100], folder[1100];
    recovery_paths(a, beside, folder, sizeof beside);
    case_t *c = malloc(sizeof *c);
    if (!c)
        return err_set(e, SO_ERR_RUN, "out of memory: the edits are not saved");
    if (case_to_save(a, c, e)) /* no room for the design on screen: the case's edits at least */
        *c = *a->c;
    int rc = beside[0] ? case_io_save(beside, c, e) : SO_ERR_INPUT;
    snprintf(path, n, "%s", beside);
    if (rc) { /* a directory we cannot write, or the built-in case */
        rc = case_io_save(folder, c, e);
        snprintf(path, n, "%s", folder);
    }
    free(c);
    return rc;
}

/* y: the recovered edits become the case shown (undoable), still unsaved. */
static reaction_t restore_yes(app_t *a, void *ctx, const char *file)
{
    (void)ctx;
    err_t e = {0};
    case_t *c = malloc(sizeof *c);
    if (!c)
        return app_fail(a, &(err_t){.msg = "out of memory: not restored"});
    reaction_t r = REACT_DRAW;
    if (case_io_load_file(file, c, &e) || app_push_undo(a, &e)) {
        app_fail(a, &e);
    } else {
        *a->c = *c;
        app_load_design_of_case(a);
        a->dirty = true;
        remove(file);
        app_say(a, false, "restored the unsaved edits of %s (u undoes them; S or ^S saves)", file);
        r = REACT_EVAL;
    }
    free(c);
    return r;
}

reaction_t files_recovery_offer(app_t *a)
{
    char beside[1100], folder[1100];
    recovery_paths(a, beside, folder, sizeof beside);
    const char *file = beside[0] && exists(beside) ? beside : exists(folder) ? folder : NULL;
    if (!file)
        return REACT_NONE;
    struct stat st;
    char when[64] = "?", q[1400];
    struct tm tm;
    if (stat(file, &st) == 0 && localtime_r(&st.st_mtime, &tm))
        strftime(when, sizeof when, "%Y-%m-%d %H:%M", &tm);
    snprintf(q, sizeof q, "%s holds edits not saved when the TUI was hung up (%s): restore them?",
             file, when);
    app_confirm(a, q, restore_yes, NULL, file);
    return REACT_DRAW;
}
