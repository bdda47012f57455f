/* screen — one screen of the TUI, on htop's Panel model (Panel.h,
 * ScreenManager.c): a const table of operations (screen_ops_t, htop's
 * PanelClass) and an object (screen_t: the ops and the screen's list; a
 * screen's file extends it with its own state, screen_t first).
 *
 * Each screen is one file, screen_NAME.c, that owns its layout: what it
 * draws, where its rows and columns are, and how a click or the wheel on
 * them is read (the same geometry), its keys with their Help lines and
 * key-bar labels.  screens.c lists them (one row a screen); the key map
 * (keymap.c) and the loop (tui.c) reach a screen only through its ops.
 * Handlers change the application (app.h) and return what they changed
 * (reaction.h); the loop applies it.
 *
 * Adding a screen: screen_NAME.c with its `const screen_ops_t screen_NAME`,
 * one row in screens.c, the file in meson.build's ui/ list. */
#ifndef SHOCKOPT_SCREEN_H
#define SHOCKOPT_SCREEN_H

#include <stddef.h>

#include "app.h"
#include "err.h"
#include "list_view.h"
#include "reaction.h"

typedef struct screen screen_t;
typedef struct screen_set screen_set_t;

/* A key: of one screen (its ops' table) or of every screen (keymap.c).
 * Help and the key bar are generated from these tables. */
typedef struct {
    int key;          /* ncurses code; SCREEN_KEY_DOC: a Help line only */
    const char *name; /* as Help shows it ("Left h"); NULL: an alias of an entry above */
    const char *what; /* its Help line */
    const char *bar;  /* its key-bar label, or NULL */
    /* s: the screen shown; key: the key typed (aliases share a handler) */
    reaction_t (*fn)(screen_t *s, app_t *a, int key);
} screen_key_t;

#define SCREEN_KEY_DOC (-2) /* never arrives */
/* `.keys = SCREEN_KEYS(table)` fills keys and nkeys */
#define SCREEN_KEYS(t) (t), (int)(sizeof(t) / sizeof((t)[0]))

typedef struct screen_ops {
    const char *name; /* in the header and in Help */
    int fkey;         /* shown by F1..F12 (n, not KEY_F(n)); 0: none */
    int letter;       /* and by this key (a vt100 has no F5..F10), or by it alone */
    const char *what; /* Help's line for those keys */
    const char *bar;  /* key-bar label; NULL: not in the bar */
    size_t size;      /* bytes of the object: sizeof a struct with screen_t first */
    /* optional: once, after the object is made; set: every screen, every key */
    int (*init)(screen_t *s, const screen_set_t *set, err_t *e);
    void (*fini)(screen_t *s); /* optional: frees what init or draw kept */
    /* optional: its key was typed (also when it is shown already) */
    reaction_t (*show)(screen_t *s, app_t *a);
    void (*draw)(screen_t *s, app_t *a); /* lines 1 .. LINES-3 (the loop draws the rest) */
    /* optional: what it shows changes by itself (files of other processes):
     * seconds between redraws while it is shown; 0 or absent: on events */
    double (*redraw_s)(const screen_t *s, const app_t *a);
    /* optional (no list): rows of its list, and what `/` searches in row i */
    int (*rows)(const screen_t *s, const app_t *a);
    void (*row_text)(const screen_t *s, const app_t *a, int i, char *buf, size_t n);
    /* optional: a press at (y, x) or the wheel (wheel rows, < 0 up) over
     * the screen; without it the list takes it (screen_list_mouse) */
    reaction_t (*mouse)(screen_t *s, app_t *a, int y, int x, int wheel);
    /* optional: the plots it shows, left to right (at most
     * SCREEN_MAX_PLOTS; as its next frame draws them, built by the same
     * calls; kept by the screen until then), for I's picture of them
     * (files_picture), and that picture's file name without its extension
     * ("curves") into name, what the titles go on with in the picture
     * ("design 19 [3 7 3 4 1 8]": the screen's header says it) into caption
     * (n bytes each); returns how many, 0 when it shows none */
    int (*plots)(screen_t *s, app_t *a, const plot_t **p, char *name, char *caption, size_t n);
    const screen_key_t *keys; /* its own keys (before every screen's) */
    int nkeys;
} screen_ops_t;

#define SCREEN_MAX_PLOTS 3 /* Pareto's three projections */

struct screen {
    const screen_ops_t *ops;
    list_view_t list; /* its list (Up/Down/PgUp/PgDn/Home/End, /, clicks) */
};

/* The screens of a running TUI, made from a table like screens.c's, and the
 * keys every screen has (Help lists: the screens' keys, nav, each screen's
 * own, global). */
struct screen_set {
    screen_t **screen; /* in the table's order */
    int n, cur;        /* how many; the one shown */
    const screen_key_t *nav, *global;
    int nnav, nglobal;
};

/* The Design screen's letter: the screen shown at the start, and where
 * Pareto's Enter goes with the design it loads. */
#define SCREEN_START_KEY 'D'

/* The table of screens.c, in the order of Help and the key bar. */
extern const screen_ops_t *const screens[];
extern const int screens_count;

/* Make one object per ops of table; the first is shown.  On failure
 * nothing is left allocated. */
int screen_set_create(screen_set_t *set, const screen_ops_t *const *table, int n,
                      const screen_key_t *nav, int nnav, const screen_key_t *global, int nglobal,
                      err_t *e);
void screen_set_free(screen_set_t *set);
screen_t *screen_set_current(const screen_set_t *set);
/* The screen shown by key (its F-key or letter): index, or -1. */
int screen_set_find(const screen_set_t *set, int key);
/* Show screen i: its show op's reaction, drawn. */
reaction_t screen_set_show(screen_set_t *set, app_t *a, int i);
/* Clamp every screen's list to its rows (REACT_CLAMP). */
void screen_set_clamp(screen_set_t *set, const app_t *a);

/* "F2 D", "?" or "z": the keys that show a screen, as Help writes them. */
void screen_keys_name(const screen_ops_t *o, char *buf, size_t n);
int screen_rows(const screen_t *s, const app_t *a);
/* The entry of key in table t (n entries), or NULL. */
const screen_key_t *screen_key_find(const screen_key_t *t, int n, int key);

/* A list's keys (Up/Down/k/j, PgUp/PgDn, Home/End/g/G) and the mouse on a
 * list of n rows: REACT_DRAW when the selection or the view moved, else
 * REACT_NONE.  *hit (may be NULL): a press landed on a row. */
reaction_t screen_list_key(list_view_t *lv, int n, int key);
reaction_t screen_list_mouse(list_view_t *lv, int n, int y, int wheel, bool *hit);

#endif
