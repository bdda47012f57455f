#!/usr/bin/env python3
"""fault_sweep.py -- run a shockopt command with the N-th call of one --kind
failing (tests/fault/fault_shim.c, LD_PRELOAD: malloc, write, fsync, rename,
pthread_create), for N over the command's calls of that kind, and check how
every run ends (TAP on stdout):

  - exit 0: the output files are byte-identical to the fault-free run's
    (run.log, checkpoint.cfg's elapsed_s and progress.cfg's pid and times
    left out);
  - exit 1 or 2: stderr names what failed (out of memory, no space left on
    device, an I/O error, a thread that could not start); no temporary file
    is left; with --seed, a file the run was to replace is either as it was
    or the fault-free run's (never a part); with --rerun, a run without
    faults in the same directory afterwards gives the fault-free files;
  - every input file named in ARGS is unchanged;
  - no sanitizer report in the output;
  - a signal: only inside a dependency (libconfig, GSL, ...): listed with its
    frame (issue 24), never in shockopt's own code;
  - a fault whose stack holds a --focus FUNC=TEXT function (e.g.
    damper_problem_setup): exit 1 with a message that holds TEXT.

A fault-free run with SHOCKOPT_FAULT_TRACE=1 first maps every allocation to
its stack (resolved with nm), so the runs can be chosen: --all tries every N;
by default every allocation under a --focus or --cover function, every one
outside an --outside function (the whole command but the case's parse) and
every --stride-th of the others (0: none; the suite's bounded share).

usage: fault_sweep.py --bin SHOCKOPT --shim LIB --work DIR [--kind K] [--all |
                      --stride K | --only N,...] [--focus FUNC=TEXT]...
                      [--cover FUNC]... [--outside FUNC]... [--jobs J]
                      [--seed SRC:NAME]... [--rerun [ARGS]] [--preload LIB]
                      [--mkdir] [--stdin FILE] [--verbose] -- ARGS...  (ARGS hold
                      {out} for the output directory; --mkdir makes it first, for
                      ARGS that write a file in it: case save IN {out}/case.cfg)
"""
import argparse
import bisect
import concurrent.futures
import os
import re
import shutil
import signal
import subprocess
import sys

# what a message says of each kind's failure (the shim's errno, or its
# names): for an allocation ours, strerror(ENOMEM), and flex's YY_FATAL_ERROR
# in libconfig's scanner (which exits 2 by itself)
NAMED = {
    # (pthread_create allocates its thread's stack and TLS: EAGAIN when that fails)
    "malloc": re.compile(r"out of memory|Cannot allocate memory|out of dynamic memory|"
                         r"could not start: Resource temporarily unavailable", re.I),
    "write": re.compile(r"No space left on device"),
    "fsync": re.compile(r"fsync.*Input/output error|Input/output error"),
    "rename": re.compile(r"Input/output error"),
    "pthread_create": re.compile(r"Resource temporarily unavailable"),
}
OOM = NAMED["malloc"]
SANITIZER = re.compile(r"ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|"
                       r"WARNING: ThreadSanitizer")
FRAME = re.compile(r"^(?P<obj>[^(\[]+)\((?P<sym>[^)+]*)(?:\+(?P<off>0x[0-9a-f]+))?\)\s*\[(?P<addr>0x[0-9a-f]+)\]")


class Symbols:
    """The executable's functions by address (PIE: offsets from its base)."""

    def __init__(self, exe):
        out = subprocess.run(["nm", "-n", "--defined-only", exe], capture_output=True,
                             text=True, check=True).stdout
        self.addr, self.name = [], []
        for line in out.splitlines():
            p = line.split()
            if len(p) == 3 and p[1] in "tTwW":
                self.addr.append(int(p[0], 16))
                self.name.append(p[2])

    def lookup(self, off):
        i = bisect.bisect_right(self.addr, off - 1) - 1  # a return address: the call is before it
        return self.name[i] if i >= 0 else "?"


def parse_report(path, exe, syms, kind="malloc"):
    """The report's blocks of one fault kind: [(what, n, [frame names])], and
    the kind's exit line (calls, fired)."""
    blocks, calls, fired = [], None, None
    cur = None
    exe_base = os.path.basename(exe)
    try:
        lines = open(path, errors="replace").read().splitlines()
    except FileNotFoundError:
        lines = []
    for line in lines:
        m = re.match(r"^(call|fired) %s (\d+)$" % kind, line)
        s = re.match(r"^signal (\d+)$", line)
        c = re.match(r"^calls %s (\d+) fired (\d+)$" % kind, line)
        if m or s:
            cur = [m.group(1) if m else "signal", int(m.group(2) if m else s.group(1)), []]
            blocks.append(cur)
        elif c:
            calls, fired = int(c.group(1)), int(c.group(2))
            cur = None
        elif cur is not None:
            f = FRAME.match(line)
            if not f:
                continue
            obj = os.path.basename(f.group("obj"))
            if obj == exe_base:
                name = f.group("sym") or syms.lookup(int(f.group("off") or "0", 16))
                cur[2].append(("shockopt", name))
            else:
                cur[2].append((obj, f.group("sym") or "+" + (f.group("off") or "?")))
    return blocks, calls, fired


def own_frames(frames):
    """The stack without the shim's own frames."""
    return [f for f in frames if not f[0].startswith("libfault_shim") and
            not f[0].startswith("fault_shim")]


def crash_frame(frames):
    """The frame a fatal signal came from: the first after the signal
    trampoline, skipping libc when a caller follows."""
    fr = own_frames(frames)
    for i, f in enumerate(fr):  # the handler's frames, then libc's trampoline
        if f[0].startswith("libc.so") and i + 1 < len(fr):
            fr = fr[i + 1:]
            break
    top = fr[0] if fr else ("?", "?")
    if top[0].startswith("libc.so") and len(fr) > 1:
        return top, fr[1]
    return top, top


def snapshot(d, rerun=False):
    """The run's files, as compared: run.log, checkpoint.cfg's elapsed_s and
    progress.cfg's process and times left out; for a rerun (a resume) also
    progress.cfg's note, the last line the process said."""
    files = {}
    if not os.path.isdir(d):
        return files
    for name in sorted(os.listdir(d)):
        if name == "run.log" or ".tmp." in name:
            continue
        data = open(os.path.join(d, name), "rb").read()
        if name == "checkpoint.cfg":
            data = re.sub(rb"elapsed_s = [^;]*;", b"elapsed_s = T;", data)
        if name == "progress.cfg":  # the process and the clock
            data = re.sub(rb"(?m)^(pid|started|updated|rate|elapsed|eta) = [^;]*;", rb"\1 = T;",
                          data)
            if rerun:
                data = re.sub(rb'(?m)^note = "(?:[^"\\]|\\.)*";', b'note = N;', data)
        files[name] = data
    return files


def run(args, work, n, trace=False, again=None):
    """One run with the n-th call failing (0: none); again: a run without
    faults in the directory the run n left (these ARGS)."""
    out = os.path.join(work, "run%d" % n)
    if again is None:
        shutil.rmtree(out, ignore_errors=True)
        if args.mkdir or args.seed:
            os.makedirs(out)
        for src, name in args.seed:
            shutil.copyfile(src, os.path.join(out, name))
    rep = out + (".again" if again else ".report")
    if os.path.exists(rep):
        os.unlink(rep)
    env = dict(os.environ, LD_PRELOAD=":".join(args.preload + [args.shim]),
               SHOCKOPT_FAULT_REPORT=rep)
    for k in NAMED:
        env.pop("SHOCKOPT_FAULT_" + k.upper(), None)
    env["SHOCKOPT_FAULT_" + args.kind.upper()] = "0" if again else str(n)
    env.pop("SHOCKOPT_FAULT_KILL", None)
    if args.kill and not again:
        env["SHOCKOPT_FAULT_KILL"] = "1"
    if trace:
        env["SHOCKOPT_FAULT_TRACE"] = args.kind
    cmd = again or args.cmd
    argv = [args.bin] + [a.replace("{out}", out) for a in cmd]
    stdin = open(args.stdin, "rb") if args.stdin else subprocess.DEVNULL
    try:
        p = subprocess.run(argv, env=env, capture_output=True, text=True, errors="replace",
                           timeout=args.timeout, stdin=stdin)
    except subprocess.TimeoutExpired:
        return None, "still running after %g s" % args.timeout, out, rep
    finally:
        if args.stdin:
            stdin.close()
    return p.returncode, p.stdout + p.stderr, out, rep


def classify(args, syms, ref, n):
    rc, text, out, rep = run(args, args.work, n)
    blocks, calls, fired = parse_report(rep, args.bin, syms, args.kind)
    fire = next((b for b in blocks if b[0] == "fired"), None)
    sig = next((b for b in blocks if b[0] == "signal"), None)
    stack = [f[1] for f in own_frames(fire[2])] if fire else []
    focus = [f for f in args.focus if f in stack]
    cover = [f for f in args.cover if f in stack]
    r = {"n": n, "rc": rc, "fired": bool(fire), "focus": focus, "cover": cover, "site": None,
         "msg": "", "verdict": None, "frame": None, "stack": stack}
    sites = [f for f in own_frames(fire[2]) if f[0] == "shockopt"] if fire else []
    if fire:
        r["site"] = " < ".join(x[1] for x in sites[:3]) or "(a library)"
        lib = own_frames(fire[2])
        if lib and lib[0][0] != "shockopt":
            r["site"] = lib[0][0].split(".so")[0] + ":" + lib[0][1] + " < " + r["site"]
    named_re = NAMED[args.kind]
    lines = [l for l in text.splitlines() if l.startswith("shockopt")]
    named = [l for l in lines if named_re.search(l)]
    r["msg"] = (named or lines or text.strip().splitlines() or [""])[0]
    got = snapshot(out)
    if rc is None:
        r["rc"], r["verdict"] = -1, "hang"
    elif SANITIZER.search(text):
        r["verdict"], r["msg"] = "sanitizer", SANITIZER.search(text).group(0)
    elif args.kill and fire and rc == -signal.SIGKILL:
        r["verdict"], r["msg"] = "killed", "killed at the fault"
    elif rc < 0:
        top, blame = crash_frame(sig[2]) if sig else (("?", "?"), ("?", "?"))
        r["frame"] = "%s %s" % top + ("" if blame == top else " called from %s %s" % blame)
        r["verdict"] = "crash-own" if blame[0] == "shockopt" else "crash-dependency"
    elif rc == 0:
        r["verdict"] = "same" if got == ref else "DIFFERENT"
        if got != ref:  # which files: missing, extra or changed
            r["msg"] = "files differ: " + ", ".join(
                sorted(n for n in set(got) | set(ref) if got.get(n) != ref.get(n)))
    elif rc in (1, 2):
        r["verdict"] = "error" if named_re.search(text) else "error-without-message"
    else:
        r["verdict"] = "exit-%d" % rc
    if focus and r["verdict"] == "error":
        if rc != 1 or not all(args.focus_text[f] in text for f in focus):
            r["verdict"] = "focus-error-unnamed"
    if r["verdict"] in ("error", "same", "DIFFERENT", "error-without-message", "killed"):
        after_checks(args, ref, out, got, r)
    shutil.rmtree(out, ignore_errors=True)
    for f in (rep, out + ".again"):
        os.unlink(f) if os.path.exists(f) else None
    return r


def after_checks(args, ref, out, got, r):
    """What a run must leave: its inputs as they were, no temporary file, a
    seeded file whole (as it was or the fault-free one), and with --rerun a
    run without faults afterwards gives the fault-free files."""
    changed = [p for p, data in args.inputs.items() if read(p) != data]
    if changed:
        r["verdict"], r["msg"] = "input-changed", "changed: " + ", ".join(changed)
        return
    killed = r["verdict"] == "killed"  # (--kill) a temporary file and "running" are its due
    left = [n for n in os.listdir(out) if ".tmp." in n or ".shockopt-write-test" in n] \
        if os.path.isdir(out) and not killed else []
    if left:
        r["verdict"], r["msg"] = "temporary-left", "left: " + ", ".join(sorted(left))
        return
    # a run that failed says so in progress.cfg (issue 24: not "finished" or
    # "running" after a failed checkpoint write), unless its own write failed
    state = re.search(rb'(?m)^state = "([a-z]*)";', got.get("progress.cfg", b""))
    if r["rc"] != 0 and not killed and state and state.group(1) != b"failed" and \
            "run_write_progress" not in r["stack"]:
        r["verdict"] = "progress-not-failed"
        r["msg"] = "exit %d, progress.cfg says %s" % (r["rc"], state.group(1).decode())
        return
    # an optimization that failed mid-run names how it ended and where a
    # resume starts (found by review: stop "running" after a failed write;
    # the checkpoint before the one in place when a result file failed after
    # checkpoint.cfg was renamed)
    prog, ckpt = got.get("progress.cfg", b""), got.get("checkpoint.cfg", b"")
    stop = re.search(rb'(?m)^stop = "([a-z ]*)";', prog)
    at = re.search(rb'(?m)^checkpoint_generation = (-?[0-9]+);', prog)
    kept = re.search(rb'(?m)^  generation = (-?[0-9]+);', ckpt)
    # (killed: progress.cfg is rewritten just after each checkpoint, so it
    # names the checkpoint in place unless the kill fell in that rewrite)
    if r["rc"] != 0 and kept and "run_write_progress" not in r["stack"]:
        if not killed and state and state.group(1) == b"failed" and stop and \
                stop.group(1) == b"running":
            r["verdict"] = "progress-stop-running"
            r["msg"] = "exit %d, progress.cfg's stop is running" % r["rc"]
            return
        # (a directory fsync that failed after the rename: the new file is
        # in place but maybe not lasting, and progress.cfg may name the one
        # before, which a crash could bring back)
        unsynced = "fsync of the directory" in r["msg"]
        if at and int(at.group(1)) != int(kept.group(1)) and \
                not (unsynced and int(at.group(1)) < int(kept.group(1))):
            r["verdict"] = "progress-checkpoint"
            r["msg"] = "progress.cfg names generation %s, checkpoint.cfg holds %s" % (
                at.group(1).decode(), kept.group(1).decode())
            return
    for src, name in args.seed:
        # whole: as it was, the fault-free file, or (a failed row reported in
        # it: sweep, eval --designs) as many lines as that, the last ended
        data, want = got.get(name), ref.get(name)
        whole = data in (args.seeded[name], want) or (
            data is not None and want is not None and data.endswith(b"\n") and
            data.count(b"\n") == want.count(b"\n"))
        if not whole:
            r["verdict"] = "torn"
            r["msg"] = "%s: neither as it was nor the fault-free file (%s bytes)" % (
                name, len(got[name]) if name in got else "no")
            return
    if args.do_rerun and r["rc"] != 0:
        for cmd in args.rerun:
            rc, text, _, _ = run(args, args.work, r["n"], again=cmd)
            if rc != 2:
                break
        again, want = snapshot(out, rerun=True), args.ref_rerun
        if rc != 0 or again != want or SANITIZER.search(text or ""):
            r["verdict"] = "rerun-different"
            r["msg"] = "a run without faults afterwards: exit %s, %s" % (
                rc, "files differ: " + ", ".join(sorted(
                    n for n in set(again) | set(want) if again.get(n) != want.get(n))) or
                (text or "").strip().splitlines()[-1:])


def read(path):
    try:
        return open(path, "rb").read()
    except OSError:
        return None


def main():
    ap = argparse.ArgumentParser(usage=__doc__)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--shim", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--stride", type=int, default=10)
    ap.add_argument("--focus", action="append", default=[])
    ap.add_argument("--cover", action="append", default=[])
    ap.add_argument("--outside", action="append", default=[],
                    help="FUNC: also every allocation whose stack does not hold FUNC (e.g. all "
                    "but the case's parse)")
    ap.add_argument("--kind", default="malloc", help="the fault kind (fault.c's kinds[])")
    ap.add_argument("--kill", action="store_true",
                    help="the fault is the process's death by SIGKILL at that call (kill -9 or "
                    "a power cut there): with --rerun, what it leaves must resume to the "
                    "fault-free files")
    ap.add_argument("--ends", action="store_true",
                    help="with --stride: the last point too (the first is always in)")
    ap.add_argument("--only", default="", help="N,N,...: these fault points alone")
    ap.add_argument("--mkdir", action="store_true",
                    help="make the directory {out} before each run (for ARGS that write "
                    "files in it: case save - {out}/case.cfg)")
    ap.add_argument("--stdin", default="", help="FILE: each run's standard input (case save - ...)")
    ap.add_argument("--seed", action="append", default=[],
                    help="SRC:NAME: copy SRC to {out}/NAME before each run (the file the command "
                    "replaces: after a fault it is as it was or the fault-free one)")
    ap.add_argument("--rerun", nargs="?", const="", action="append", default=None,
                    help="after each failed run, run again without faults in its directory "
                    "(ARGS, one string split on blanks, {out} as in ARGS; empty: ARGS) and "
                    "compare with the fault-free files; given again: the next is tried when "
                    "one exits 2 (optimize --resume DIR of a run that wrote no checkpoint)")
    ap.add_argument("--preload", action="append", default=[],
                    help="LIB: preloaded before the shim (a sanitizer's runtime)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=120)
    ap.add_argument("--verbose", action="store_true")
    ap.add_argument("cmd", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    if args.cmd and args.cmd[0] == "--":
        args.cmd = args.cmd[1:]
    args.shim = os.path.abspath(args.shim)
    if args.kind not in NAMED:
        ap.error("--kind must be one of " + ", ".join(NAMED))
    args.seed = [tuple(x.split(":", 1)) for x in args.seed]
    args.seeded = {name: open(src, "rb").read() for src, name in args.seed}
    args.do_rerun = args.rerun is not None
    args.rerun = [r.split() or args.cmd for r in args.rerun or [""]]
    # the inputs: every existing file ARGS name outside {out}
    args.inputs = {a: read(a) for a in args.cmd if "{out}" not in a and os.path.isfile(a)}
    args.inputs.update({src: read(src) for src, _ in args.seed})
    args.focus_text = dict(f.split("=", 1) if "=" in f else (f, "") for f in args.focus)
    args.focus = list(args.focus_text)
    os.makedirs(args.work, exist_ok=True)
    syms = Symbols(args.bin)

    rc, text, out, rep = run(args, args.work, 0, trace=True)
    blocks, calls, _ = parse_report(rep, args.bin, syms, args.kind)
    ref = snapshot(out)
    args.ref_rerun = snapshot(out, rerun=True)
    traced = [b for b in blocks if b[0] == "call"]
    print("1..8" if args.kill else "1..7")
    ok = rc == 0 and calls is not None and ref
    print("%s 1 - fault-free run: exit %d, %s calls of %s, files %s" %
          ("ok" if ok else "not ok", rc, calls, args.kind, ", ".join(sorted(ref)) or "none"))
    if not ok:
        print("# " + "\n# ".join(text.splitlines()[-5:]))
        return 1
    under = {b[1] for b in traced if any(f in [x[1] for x in b[2]]
                                         for f in args.focus + args.cover)}
    under |= {b[1] for b in traced if args.outside and
              not any(f in [x[1] for x in b[2]] for f in args.outside)}
    todo = sorted(set(range(1, calls + 1)) if args.all else
                  under | (set(range(1, calls + 1, args.stride)) if args.stride > 0 else set()))
    if args.ends and calls and not args.all:
        todo = sorted(set(todo) | {calls})
    if args.only:
        todo = sorted({int(n) for n in args.only.split(",")})
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
        for r in ex.map(lambda n: classify(args, syms, ref, n), todo):
            results.append(r)
            if args.verbose:
                print("# N=%d rc=%d %s [%s] %s %s" % (r["n"], r["rc"], r["verdict"], r["site"],
                                                     r["msg"][:160], r["frame"] or ""))
    count = {}
    for r in results:
        count[r["verdict"]] = count.get(r["verdict"], 0) + 1
    print("# %d of %d fault points tried (%s): %s" %
          (len(results), calls, "all" if args.all else "those given" if args.only else
           "every %d-th, all under %s%s" % (args.stride, ", ".join(args.focus + args.cover) or
                                             "nothing", "".join(", all outside " + f for f in
                                                                args.outside)),
           ", ".join("%s %d" % kv for kv in sorted(count.items()))))
    for f in args.focus + args.cover:
        under_f = [r for r in results if f in r["focus"] + r["cover"]]
        c = {}
        for r in under_f:
            c[r["verdict"]] = c.get(r["verdict"], 0) + 1
        print("# under %s: %d points: %s" % (f, len(under_f),
                                           ", ".join("%s %d" % kv for kv in sorted(c.items()))))
        for msg in sorted({r["msg"] for r in under_f if r["rc"] != 0})[:8]:
            print("#   %s" % msg[:200])
    failed = 0

    def check(num, desc, bad):
        nonlocal failed
        failed += bool(bad)
        print("%s %d - %s" % ("not ok" if bad else "ok", num, desc))
        for r in bad[:20]:
            print("#   N=%d exit %d %s at %s: %s %s" % (r["n"], r["rc"], r["verdict"], r["site"],
                                                   r["msg"][:200], r["frame"] or ""))

    check(2, "no fault exits 0 with files different from the fault-free run",
          [r for r in results if r["verdict"] == "DIFFERENT"])
    check(3, "every run ends, and every exit 1 or 2 names what failed (%s)" %
          NAMED[args.kind].pattern,
          [r for r in results if r["verdict"] in ("error-without-message", "hang") or
           r["verdict"].startswith("exit-")])
    check(4, "no signal death in shockopt's own code",
          [r for r in results if r["verdict"] == "crash-own"])
    dep = [r for r in results if r["verdict"] == "crash-dependency"]
    for frame in sorted({r["frame"] for r in dep}):
        ns = [r["n"] for r in dep if r["frame"] == frame]
        print("# signal death inside a dependency (issue 24), %d point(s), e.g. N=%d: %s" %
              (len(ns), ns[0], frame))
    foc = [r for r in results if r["focus"]]
    check(5, "every fault under %s (%d points) exits 1 with '%s'" %
          (", ".join(args.focus) or "-", len(foc),
           "' / '".join(args.focus_text[f] for f in args.focus) or "-"),
          [r for r in foc if r["verdict"] not in ("error",)] +
          ([] if foc or not args.focus else [{"n": 0, "rc": 0, "verdict": "no point found",
                                             "site": "-", "msg": "", "frame": ""}]))
    unreached = [r for r in results if not r["fired"] and r["verdict"] != "same"]
    check(6, "every run whose fault was never reached gives the fault-free files", unreached)
    check(7, "no sanitizer report, inputs unchanged, no temporary file left, progress.cfg "
          "failed after a failure (its stop not running, its checkpoint generation the one in "
          "place), %s%s" %
          ("every seeded file whole (" + ", ".join(n for _, n in args.seed) + "), "
           if args.seed else "", "a rerun without faults gives the fault-free files"
           if args.do_rerun else "(no rerun)"),
          [r for r in results if r["verdict"] in ("sanitizer", "input-changed", "temporary-left",
                                                   "torn", "rerun-different",
                                                   "progress-not-failed", "progress-stop-running",
                                                   "progress-checkpoint")])
    if args.kill:
        check(8, "every fault reached killed the process there (SIGKILL, --kill)",
              [r for r in results if r["fired"] and r["verdict"] not in ("killed", "torn",
                                                                         "rerun-different",
                                                                         "progress-checkpoint")])
    shutil.rmtree(out, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
