/* tui — the ncurses front end: Design, Bands, Model, Optimize, Pareto, Plots
 * and Help screens over the same model/ and opt/ APIs as the command line.
 * The UI thread alone touches ncurses; evaluations and optimizations run in
 * ui/jobs threads.  Entry point for `shockopt` and `shockopt tui`. */
#ifndef SHOCKOPT_TUI_H
#define SHOCKOPT_TUI_H

int tui_main(int argc, char **argv);

#endif
