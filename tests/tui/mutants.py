#!/usr/bin/env python3
"""Every tmux script can fail (issue 24 item 3): one mutation of the code each
script guards, applied to a copy of the tree, built, and the script run on
the mutant, which it must fail (exit non-zero, a "not ok" line naming the
check).  On demand, not in the suite (a build per mutant):

    python3 tests/tui/mutants.py [SCRIPT ...]      # from the tree's top

The copy is a `git worktree` of HEAD in a temporary folder (the working tree's
uncommitted changes are not in it), built once with meson (release), each
mutation applied, built, run and reverted in turn.  A mutation whose text is
no longer in the file is reported ("does not apply"): the table follows the
code.  Exit status 0 when every script failed on its mutant."""
import os
import shutil
import subprocess
import sys
import tempfile

# script, file, the text, what replaces it, what the mutation breaks
MUTANTS = [
    ("tui_test.sh", "ui/app.c",
     "    a->nrank = a->opt->n;\n}",
     "    a->nrank = a->opt->n;\n    if (a->nrank > 1) {\n        int t_ = a->order[0];\n"
     "        a->order[0] = a->order[1];\n        a->order[1] = t_;\n    }\n}",
     "Pareto's ranking: the first two ranks swapped"),
    ("tui2_test.sh", "ui/files.c",
     "if (k < 0 && c->n_designs >= CASE_MAX_DESIGNS)",
     "if (k < 0 && c->n_designs > CASE_MAX_DESIGNS)",
     "Ctrl-S with the most named designs no longer refused"),
    ("compare_test.sh", "ui/line_edit.c",
     "if (le->selected && ch >= 32 && ch < 127) {",
     "if (0 && le->selected && ch >= 32 && ch < 127) {",
     "a prompt's first typed character appends to the value instead of replacing it"),
    ("screens_test.sh", "ui/tui.c",
     "return (REACT_FLAGS(r) & ~(reaction_t)REACT_QUIT) != 0 || a->said != t->said;",
     "return true;",
     "every key draws a frame (reactions ignored)"),
    ("export_test.sh", "ui/files.c",
     "curves_write(f, dm, FV_CURVE_VMAX, FV_CURVE_POINTS, e)",
     "curves_write(f, dm, FV_CURVE_VMAX, FV_CURVE_POINTS - 2, e)",
     "the TUI's curves.csv on another velocity grid than shockopt curves"),
    ("runs_test.sh", "study/runs.c",
     "    else if (st->lock_state != RUN_LOCK_FREE)\n        st->state = RUNS_STALE;",
     "    else if (st->lock_state != RUN_LOCK_FREE)\n        st->state = RUNS_UNKNOWN;",
     "a killed run's lock no longer reported stale"),
    ("doubt_test.sh", "ui/screen_pareto.c",
     "const char *v = doubt_verdict_of(&ps->doubt, x);",
     "const char *v = doubt_verdict_of(&ps->doubt, x + 1);",
     "each Pareto row shows another design's doubt verdict"),
    ("fault_start_test.sh", "ui/follow.c",
     "    int rc = jobs_thread_start(&f->thread, follow_main, f);\n    if (rc) {",
     "    int rc = jobs_thread_start(&f->thread, follow_main, f);\n    if (0 && rc) {",
     "a follower thread that did not start taken for one that did"),
    ("stacks_test.sh", "study/case_stack.c",
     "    if (f != CASE_STACK_DIAMETER && en->design)",
     "    if (f == CASE_STACK_COUNT && en->design)",
     "the design entry's thickness editable on the Stacks screen"),
    ("overlay_test.sh", "ui/screen_plots.c",
     "            in->ref_levels = spectrum(ps, a, 0, ref, level);",
     "            (void)spectrum;",
     "the reference's spectrum not drawn on the TUI's PSD plot"),
    ("wide_test.sh", "ui/screen_log.c",
     "    return COLS - 1 - LOG_X - MARK_W;",
     "    return 1000;",
     "the m log's messages not wrapped (cut at the screen's edge)"),
    ("monkey.sh", "ui/tui.c",
     '        mvprintw(0, 0, "terminal too small: %dx%d", COLS, LINES);',
     "        abort();",
     "a terminal below the smallest size kills the program"),
]

SCRIPT_ARGS = {  # beyond the binary: the source root where the script takes it
    "export_test.sh": [], "monkey.sh": [], "stacks_test.sh": [], "fault_start_test.sh": None,
}


def sh(cmd, cwd, timeout=None):
    return subprocess.run(cmd, cwd=cwd, shell=True, capture_output=True, text=True,
                          timeout=timeout)


def script_args(tree, build, name):
    if name == "fault_start_test.sh":  # as tests/meson.build runs it
        shim = os.path.join(build, "tests", "libfault_shim.so")
        return [os.path.join(build, "shockopt"), tree, shim]
    extra = SCRIPT_ARGS.get(name, [tree])
    return [os.path.join(build, "shockopt")] + extra


def main():
    top = os.getcwd()
    want = set(sys.argv[1:])
    tmp = tempfile.mkdtemp(prefix="shockopt-mutants-")
    tree = os.path.join(tmp, "tree")
    r = sh(f"git worktree add --detach {tree} HEAD", top)
    if r.returncode:
        sys.exit("git worktree add: " + r.stderr)
    build = os.path.join(tree, "build")
    failed_to_fail = 0
    try:
        r = sh("meson setup build --buildtype=release >/dev/null && ninja -C build >/dev/null", tree)
        if r.returncode:
            sys.exit("the unmutated tree does not build: " + r.stdout[-2000:] + r.stderr[-2000:])
        for script, path, old, new, what in MUTANTS:
            if want and script not in want:
                continue
            f = os.path.join(tree, path)
            text = open(f).read()
            if text.count(old) != 1:
                print(f"{script}: the mutation of {path} does not apply ({text.count(old)} matches)")
                failed_to_fail += 1
                continue
            open(f, "w").write(text.replace(old, new))
            try:
                r = sh("ninja -C build 2>&1 | tail -3", tree)
                cmd = ["bash", os.path.join(tree, "tests", "tui", script)] + \
                    script_args(tree, build, script)
                try:
                    run = subprocess.run(cmd, cwd=tree, capture_output=True, text=True, timeout=900)
                    out, rc = run.stdout, run.returncode
                except subprocess.TimeoutExpired as ex:
                    out, rc = (ex.stdout or b"").decode() if isinstance(ex.stdout, bytes) else \
                        (ex.stdout or ""), "timeout"
                bad = [l for l in out.split("\n") if l.startswith("not ok")]
                if rc != 0 and bad:
                    print(f"{script}: FAILS on the mutant ({what}; {path}): {bad[0]}"
                          f"{f' (+{len(bad) - 1} more)' if len(bad) > 1 else ''}")
                else:
                    print(f"{script}: PASSES on the mutant ({what}; {path}): exit {rc}")
                    failed_to_fail += 1
            finally:
                open(f, "w").write(text)
        sh("ninja -C build >/dev/null", tree)
    finally:
        sh(f"git worktree remove --force {tree}", top)
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{len([m for m in MUTANTS if not want or m[0] in want]) - failed_to_fail} of "
          f"{len([m for m in MUTANTS if not want or m[0] in want])} scripts fail on their mutant")
    sys.exit(1 if failed_to_fail else 0)


if __name__ == "__main__":
    main()
