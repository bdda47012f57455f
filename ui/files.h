/* files — the TUI's file actions, each a prompt and its answer: save the
 * case (S, Ctrl-S; atomic, asking before it overwrites another file), open
 * one (R), export curves.csv and pareto.csv (E), the plot shown as a
 * picture (I); the recovery file of a hang-up.  Every failure is said with
 * its err_t message; nothing changes then. */
#ifndef SHOCKOPT_FILES_H
#define SHOCKOPT_FILES_H

#include "app.h"

reaction_t files_save(app_t *a);     /* S: the Save prompt */
reaction_t files_save_now(app_t *a); /* Ctrl-S: the case's own file at once, else S */
reaction_t files_open(app_t *a);     /* R */
reaction_t files_export(app_t *a);   /* E */
/* I: the plots screen s shows (screen_ops_t.plots) as a PNG, SVG or PDF
 * picture (by the extension of the name typed; ui/picture, the step of
 * `shockopt plot -o`), PICTURE_PLOT_W x PICTURE_PLOT_H each, written
 * atomically, asking before it overwrites a file; the status says the file,
 * its format, size and bytes.  The default name: the plot's
 * (curves.png), in the directory and format of the last picture written. */
struct screen;
reaction_t files_picture(app_t *a, struct screen *s);

/* Nothing lost on hang-up (SIGHUP, SIGTERM), as nano's FILE.save and vim's
 * swap file: the unsaved case, saved as S saves it (the design on screen its
 * reference design), to CASE.save beside the case file, or when that cannot
 * be written (or for the built-in case) to RUNS/NAME.save in the runs
 * folder.  Where it went into path (n bytes).  Async-signal safety is not
 * needed: the loop calls it after the signal. */
int files_recovery_write(app_t *a, char *path, size_t n, err_t *e);
/* On opening a case: a recovery file of it, when there is one, is offered
 * (a question: y restores the edits, undoable, and removes the file; n
 * keeps it).  REACT_DRAW when it asked, else REACT_NONE. */
reaction_t files_recovery_offer(app_t *a);

#endif
