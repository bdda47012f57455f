/* line_edit — the one-line editor of every prompt: a cursor, Left/Right,
 * Home/End (Ctrl-A/E), Backspace/Delete (Ctrl-D), Ctrl-U/K (kill to the
 * start / end), Ctrl-W (the word before the cursor), horizontal scrolling
 * when the text is wider than the field; Enter accepts, Esc (Ctrl-G, Ctrl-C)
 * cancels.  Bytes 32..126 only (paths and numbers). */
#ifndef SHOCKOPT_LINE_EDIT_H
#define SHOCKOPT_LINE_EDIT_H

#define LINE_EDIT_MAX 512

typedef struct {
    char buf[LINE_EDIT_MAX]; /* NUL-terminated text */
    int len, cur;            /* length, cursor 0..len */
    int scroll;              /* first shown character */
} line_edit_t;

typedef enum { LINE_EDIT_MORE, LINE_EDIT_DONE, LINE_EDIT_CANCEL } line_edit_result_t;

/* Start editing text (truncated to LINE_EDIT_MAX - 1), the cursor at its end. */
void line_edit_set(line_edit_t *le, const char *text);
/* One key (ncurses codes); says whether the edit goes on, is accepted or
 * cancelled.  Unknown keys are ignored. */
line_edit_result_t line_edit_key(line_edit_t *le, int ch);
/* Draw the text into w columns from (y, x), scrolled so the cursor shows
 * ("<" / ">" mark text cut at either side), and put the terminal cursor on it. */
void line_edit_draw(line_edit_t *le, int y, int x, int w);

#endif
