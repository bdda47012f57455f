/* screens — the table of the TUI's screens: Help and the key bar list them
 * in this order; the program starts on Design (SCREEN_START_KEY).
 * A new screen is its own file (screen.h) and one row here. */
#include "screen.h"

extern const screen_ops_t screen_help, screen_design, screen_bands, screen_model, screen_opt,
    screen_pareto, screen_plots, screen_runs, screen_stacks, screen_log, screen_sens;

const screen_ops_t *const screens[] = {
    &screen_help,   /* F1 ?  the key table */
    &screen_design, /* F2 D  the six variables, the verdict, the force table */
    &screen_bands,  /* F3 B  the tolerance bands */
    &screen_model,  /* F4 M  the case's parameters */
    &screen_opt,    /* F5 O  the optimizer's settings, the run */
    &screen_pareto, /* F6 P  the front, ranked */
    &screen_plots,  /* F7 L  force, PSD, stress, s-N */
    &screen_runs,   /* F8 J  the runs in the background */
    &screen_stacks, /* F9 K  the valves' disc stacks */
    &screen_log,    /* m     the last messages */
    &screen_sens,   /* z     Sobol indices and elasticities */
};
const int screens_count = (int)(sizeof screens / sizeof screens[0]);
