#!/usr/bin/env python3
"""Measured data as dynos write it (issue 23 item 3; TAP): units in the header
(m/s, mm/s, in/s; N, kN, kgf, lbf) or --units, a text column, the range
error and the unit-mistake error; raw records to CVP points and to loops
against the model's dyno loops.  Each file is the model's own curve of #19
(shockopt curves) written in that unit: compare must find fit >= 99 %.
Usage: units_test.py SHOCKOPT"""
import os
import re
import subprocess
import sys
import tempfile

BIN = sys.argv[1]
n = fails = 0
# the factors to SI, as base/units.h defines them (exact)
V = {"m/s": 1.0, "mm/s": 1e-3, "in/s": 0.0254, "ft/s": 0.3048}
F = {"N": 1.0, "kN": 1e3, "kgf": 9.80665, "lbf": 0.45359237 * 9.80665, "daN": 10.0}


def ok(cond, name, *info):
    global n, fails
    n += 1
    print(("ok" if cond else "not ok") + f" {n} - {name}")
    if not cond:
        fails += 1
        for line in info:
            print("# " + str(line).replace("\n", "\n# "))


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=120)


curve = [l for l in run("curves", "--design", "19").stdout.split("\n") if l and not l.startswith("#")]
rows = [tuple(float(x) for x in l.split(",")[:2]) for l in curve[1:]]
# the band's range (|v| <= 1.6 m/s), both directions, no rest point
rows = [(v, f) for v, f in rows if 0 < abs(v) <= 1.6][::4]
ok(len(rows) > 20, f"the model's curve of #19: {len(rows)} points")


def fit_of(stderr):
    m = re.search(r"fit (-?[0-9.]+|-inf) %", stderr)
    return float(m.group(1)) if m else None


def write(path, header, vunit, funit, extra=None):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for i, (v, F_) in enumerate(rows):
            cells = [repr(v / V[vunit]), repr(F_ / F[funit])]
            if extra is not None:
                cells.insert(1, extra(i))
            f.write(",".join(cells) + "\n")


with tempfile.TemporaryDirectory() as d:
    forms = [("Velocity [{}]", "Force [{}]"), ("Velocity ({})", "Force ({})"), ("v [{}]", "F ({})")]
    for k, (vu, fu) in enumerate([("m/s", "N"), ("mm/s", "kN"), ("in/s", "lbf"), ("m/s", "kgf"),
                                  ("in/s", "N"), ("mm/s", "lbf")]):
        hv, hf = forms[k % len(forms)]
        p = os.path.join(d, f"u{k}.csv")
        write(p, [hv.format(vu), hf.format(fu)], vu, fu)
        r = run("compare", "--design", "19", "--measured", p, "-o", os.devnull)
        fit = fit_of(r.stderr)
        ok(r.returncode == 0 and fit is not None and fit >= 99.0,
           f"header '{hv.format(vu)}', '{hf.format(fu)}': fit {fit} % >= 99", r.stderr[-400:])
    # the program's own header style with another unit: velocity_mm_per_s, force_kN
    for vu, fu, hv, hf in [("mm/s", "kN", "velocity_mm_per_s", "force_kN"),
                           ("in/s", "lbf", "v_in_per_s", "F_lbf")]:
        p = os.path.join(d, f"suffix_{fu}.csv")
        write(p, [hv, hf], vu, fu)
        r = run("compare", "--design", "19", "--measured", p, "-o", os.devnull)
        fit = fit_of(r.stderr)
        ok(r.returncode == 0 and fit is not None and fit >= 99.0,
           f"header '{hv}', '{hf}': fit {fit} % >= 99", r.stderr[-400:])
    p = os.path.join(d, "suffix_bad.csv")
    write(p, ["velocity_mm_per_s", "force_kN"], "mm/s", "kN")
    r = run("compare", "--design", "19", "--measured", p, "--units", "v=m/s")
    ok(r.returncode == 2 and "is in mm/s, --units says v=m/s" in r.stderr,
       "a unit suffix and --units that disagree: exit 2", r.stderr[-300:])
    # no unit in the header: --units; a text column in between (a run id)
    p = os.path.join(d, "bare.csv")
    write(p, ["velocity", "run", "force"], "in/s", "lbf", extra=lambda i: f"run-{i % 3}")
    r = run("compare", "--design", "19", "--measured", p, "--units", "v=in/s,F=lbf", "-o", os.devnull)
    fit = fit_of(r.stderr)
    ok(r.returncode == 0 and fit is not None and fit >= 99.0,
       f"--units v=in/s,F=lbf with a text column: fit {fit} %", r.stderr[-400:])
    r = run("fit", "--design", "19", "--target", p, "--units", "v=in/s,F=lbf", "--direction", "rebound",
            "-o", os.path.join(d, "fit.cfg"))
    ok(r.returncode == 0 and re.search(r"rms 0\.0[0-9]{2} %", r.stdout),
       "fit reads the same file with --units (the text column unused): the model's own curve, rms < 0.1 %",
       r.returncode, r.stdout[-600:], r.stderr[-400:])
    # the same file without --units: in/s read as m/s, beyond any dyno
    r = run("compare", "--design", "19", "--measured", p, "-o", os.devnull)
    ok(r.returncode == 2 and "beyond any damper dyno" in r.stderr and "in/s" in r.stderr,
       "in/s read as m/s: exit 2, the likely unit named", r.returncode, r.stderr[-400:])
    r = run("fit", "--design", "19", "--target", p, "--direction", "rebound", "-o", os.path.join(d, "f2.cfg"))
    ok(r.returncode == 2 and "beyond any damper dyno" in r.stderr, "fit: the same refusal", r.returncode,
       r.stderr[-300:])
    # velocities right, forces in lbf read as N: the model is 4.45 x the data
    p2 = os.path.join(d, "lbf_as_n.csv")
    write(p2, ["velocity_m_per_s", "force_N"], "m/s", "lbf")
    r = run("compare", "--design", "19", "--measured", p2, "-o", os.devnull)
    ok(r.returncode == 2 and "forces in lbf read as N" in r.stderr, "lbf read as N: exit 2 naming it",
       r.returncode, r.stderr[-400:])
    write(p2, ["velocity_m_per_s", "force [kN]"], "m/s", "N")
    r = run("compare", "--design", "19", "--measured", p2, "-o", os.devnull)
    ok(r.returncode == 2 and "forces in N read as kN" in r.stderr, "N labelled kN: exit 2 naming it",
       r.returncode, r.stderr[-400:])
    # m/s labelled mm/s: no point above a crawl
    write(p2, ["Velocity [mm/s]", "Force [N]"], "m/s", "N")
    r = run("compare", "--design", "19", "--measured", p2, "-o", os.devnull)
    ok(r.returncode == 2 and "no velocity above" in r.stderr, "m/s labelled mm/s: exit 2", r.stderr[-300:])
    # an unknown unit, a header and --units that disagree, text in a used column
    write(p2, ["Velocity [furlong/s]", "Force [N]"], "m/s", "N")
    r = run("compare", "--design", "19", "--measured", p2)
    ok(r.returncode == 2 and "furlong/s" in r.stderr and "in/s" in r.stderr,
       "an unknown unit: exit 2 listing the known ones", r.stderr[-300:])
    write(p2, ["Velocity [in/s]", "Force [N]"], "in/s", "N")
    r = run("compare", "--design", "19", "--measured", p2, "--units", "v=mm/s")
    ok(r.returncode == 2 and "--units says v=mm/s" in r.stderr, "header and --units disagree: exit 2",
       r.stderr[-300:])
    r = run("compare", "--design", "19", "--measured", p2, "--units", "v=in/s", "-o", os.devnull)
    ok(r.returncode == 0, "header and --units agree: accepted", r.stderr[-300:])
    p3 = os.path.join(d, "textforce.csv")
    with open(p3, "w") as f:
        f.write("velocity_m_per_s,force_N\n0.1,150\n0.5,n/a\n1.0,800\n")
    r = run("compare", "--design", "19", "--measured", p3)
    ok(r.returncode == 2 and ":3: force_N: 'n/a' is not a number" in r.stderr,
       "text in a used column: exit 2 naming line and column", r.stderr[-300:])


# A raw record (time, position, force) as a dyno writes one: the model's own
# dyno loops of #19 (shockopt dyno --loops), two cycles of each velocity
# point in a row, time from the loop's phase (401 samples a cycle, uniform).
# Its peak-velocity points must be the dyno's force at peak velocity.
with tempfile.TemporaryDirectory() as d:
    loops, dyno = os.path.join(d, "loops.csv"), os.path.join(d, "dyno.csv")
    r = run("dyno", "--design", "19", "--loops", loops, "-o", dyno)
    ok(r.returncode == 0, "dyno's loops of #19", r.stderr[-300:])
    peak = {}
    for l in open(dyno):
        if l[0].isdigit():
            c = [float(x) for x in l.strip().split(",")]
            peak[c[0]] = (c[1], c[3])  # rebound, compression force at peak velocity
    per = {}
    for l in open(loops):
        if l[0].isdigit():
            c = l.strip().split(",")
            per.setdefault(c[0], []).append(c)

    def record(path, tunit, xunit, funit, header):
        t0 = 0.0
        with open(path, "w") as f:
            f.write(header + "\n")
            for vp, rs in per.items():
                fr, N = float(rs[0][1]), len(rs) - 1
                for cyc in range(2):
                    for k in range(N):
                        t = t0 + (cyc * N + k) / (N * fr)
                        x_m = float(rs[k][2]) * 1e-3
                        f.write(",".join([repr(t / tunit), repr(x_m / xunit), repr(float(rs[k][4]) / funit),
                                          f"point {vp}"]) + "\n")
                t0 += 2 / fr

    p = os.path.join(d, "rec.csv")
    record(p, 1e-3, 1e-3, 1.0, "Time [ms],Position [mm],Force [N],note")
    r = run("compare", "--design", "19", "--measured", p, "-o", os.path.join(d, "cvp.csv"))
    pts = [[float(x) for x in l.split(",")[:2]] for l in open(os.path.join(d, "cvp.csv")) if l[0] in "-0123456789"]
    # the interior strokes of the second cycle: their peak is a sample of the loop
    matched = {}
    for v, F_ in pts:
        for vp, (fr, fc) in peak.items():
            if abs(abs(v) - vp) < 1e-3 * vp:
                want = fr if v > 0 else fc
                if abs(F_ - want) <= 1e-9 * abs(want):
                    matched.setdefault((vp, v > 0), 0)
                    matched[(vp, v > 0)] += 1
    ok(r.returncode == 0 and "peak-velocity points of the record" in r.stderr and len(matched) == 2 * len(peak),
       f"a record in ms, mm, N with a text column: {len(pts)} strokes, the dyno's force at peak velocity "
       f"for all {len(peak)} velocities in both directions", r.stderr[-300:], sorted(matched))
    fit = fit_of(r.stderr)
    ok(fit is not None and fit >= 99.0, f"the record's points against the quasi-static model: fit {fit} % >= 99")
    # its loops (--loops): each test point's last whole cycle against the
    # model's dyno loop at the same stroke and peak velocity; the record is
    # that loop, so the energies agree and the forces nearly do
    lp = os.path.join(d, "lp.csv")
    r = run("compare", "--design", "19", "--measured", p, "--loops", lp, "-o", os.devnull)
    lines = [l for l in r.stderr.split("\n") if l.startswith("loop ")]
    got = []
    for l in lines:
        m = re.search(r"at ([0-9.]+) m/s \(stroke \+-([0-9.]+) mm.*record ([0-9.e+-]+) J, model ([0-9.e+-]+) J"
                      r".*rms difference ([0-9.e+-]+) N \(([0-9.]+) % of", l)
        if m:
            got.append([float(x) for x in m.groups()])
    ok(r.returncode == 0 and len(got) == len(peak) and
       sorted(round(g[0], 2) for g in got) == sorted(round(v, 2) for v in peak) and
       all(abs(g[1] - 25.0) < 0.05 for g in got) and
       all(abs(g[3] - g[2]) <= 1e-3 * g[2] and g[5] < 0.5 for g in got),
       f"--loops: {len(got)} test points of {len(peak)}, stroke 25 mm, energy per cycle and force within "
       f"0.1 % / 0.5 % of the dyno's own loops", r.returncode, r.stderr[-900:])
    cols = [l.strip().split(",") for l in open(lp) if l[0].isdigit()] if r.returncode == 0 else []
    ok(len(cols) > 6 * 400 and all(len(c) == 8 and c[7] != "" for c in cols),
       f"--loops CSV: {len(cols)} samples, the model's force at each", cols[:2])
    # against another design the loops differ: the comparison can fail
    r = run("compare", "--design", "14", "--measured", p, "--loops", os.devnull, "-o", os.devnull)
    rel = [abs(float(m.group(2)) - float(m.group(1))) / float(m.group(1)) for m in
           re.finditer(r"record ([0-9.e+-]+) J, model ([0-9.e+-]+) J", r.stderr)]
    ok(r.returncode == 0 and len(rel) == len(peak) and max(rel) > 0.05,
       f"#14's loops against #19's record: energies differ by up to {100 * max(rel or [0]):.1f} %", r.stderr[-600:])
    with open(os.path.join(d, "fv.csv"), "w") as f:
        f.write("velocity_m_per_s,force_N\n0.1,150\n0.5,400\n1.0,800\n")
    r = run("compare", "--design", "19", "--measured", os.path.join(d, "fv.csv"), "--loops", lp)
    ok(r.returncode == 2 and "is not a raw record" in r.stderr, "--loops of an F-v table: exit 2",
       r.stderr[-300:])
    record(p, 1.0, INCH := 0.0254, F["lbf"], "time,displacement,force,note")
    r = run("compare", "--design", "19", "--measured", p, "--units", "x=in,F=lbf", "-o", os.devnull)
    fit = fit_of(r.stderr)
    ok(r.returncode == 0 and fit is not None and fit >= 99.0, f"the record in s, in, lbf (--units): fit {fit} %",
       r.stderr[-300:])
    r = run("compare", "--design", "19", "--measured", p, "-o", os.devnull)
    ok(r.returncode == 2 and ("beyond any damper dyno" in r.stderr or "lbf read as N" in r.stderr),
       "the same record without --units: exit 2 naming the unit", r.stderr[-300:])
    with open(p, "w") as f:
        f.write("time_s,position_m,force_N\n0,0,0\n0.01,0.001,100\n0.005,0.002,150\n0.03,0.003,200\n")
    r = run("compare", "--design", "19", "--measured", p)
    ok(r.returncode == 2 and "sample 3: time" in r.stderr, "time that goes back: exit 2 naming the sample",
       r.stderr[-300:])
    with open(p, "w") as f:
        f.write("time_s,position_m,force_N\n" + "".join(f"{i * 1e-3},{i * 1e-4},{i}\n" for i in range(50)))
    r = run("compare", "--design", "19", "--measured", p)
    ok(r.returncode == 2 and "no whole stroke" in r.stderr, "one stroke cut by both ends: exit 2", r.stderr[-300:])

# An oracle that is not the model: a linear damper F = c v on x = A sin(2 pi f t),
# three cycles sampled at 1 kHz; a cycle dissipates pi c omega A^2 (the loop is
# an ellipse), which --loops reports as the record's energy.
with tempfile.TemporaryDirectory() as d:
    import math
    p = os.path.join(d, "visc.csv")
    A, fr, c = 0.02, 2.0, 1500.0
    with open(p, "w") as f:
        f.write("time_s,position_m,force_N\n")
        for i in range(int(3 / fr * 1000) + 1):
            t = i / 1000
            f.write(f"{t!r},{A * math.sin(2 * math.pi * fr * t)!r},"
                    f"{c * A * 2 * math.pi * fr * math.cos(2 * math.pi * fr * t)!r}\n")
    r = run("compare", "--design", "19", "--measured", p, "--loops", os.devnull, "-o", os.devnull)
    w = [float(m.group(1)) for m in re.finditer(r"record ([0-9.e+-]+) J", r.stderr)]
    want = math.pi * c * 2 * math.pi * fr * A * A
    ok(r.returncode == 0 and len(w) == 1 and abs(w[0] - want) <= 2e-3 * want,
       f"a linear damper's loop: {w} J per cycle against pi c omega A^2 = {want:.5g} J", r.stderr[-600:])

# a velocity (central differences) whose sign alternates every sample: x_i =
# 50 i um for even i, -50 i um for odd: every sample a stroke of its own, more than
# n/2 of them (the reader once allocated n/2 + 1 points)
with tempfile.TemporaryDirectory() as d:
    p = os.path.join(d, "zigzag.csv")
    with open(p, "w") as f:
        f.write("time_s,position_m,force_N\n")
        for i in range(400):
            # the first and last steps long: their one-sided velocities small
            t = i * 1e-3 + (1.0 if i > 0 else 0.0) + (1.0 if i == 399 else 0.0)
            f.write(f"{t!r},{(i if i % 2 == 0 else -i) * 5e-5!r},{100 + i}\n")
    r = run("compare", "--design", "19", "--measured", p, "-o", os.path.join(d, "z.csv"))
    rows = [l for l in open(os.path.join(d, "z.csv")) if l[0] in "-0123456789"] if r.returncode == 0 else []
    ok(r.returncode == 0 and len(rows) > 300 and "Sanitizer" not in r.stderr,
       f"a zigzag record: one point per sample inside it ({len(rows)} of 400)", r.returncode, r.stderr[-400:])

print(f"1..{n}")
sys.exit(1 if fails else 0)
