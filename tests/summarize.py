#!/usr/bin/env python3
"""Sum the individual test cases of meson test logs and print 'N passed, N failed'.

A cmocka executable counts its cases ("[  PASSED  ] n test(s)." and
"[  FAILED  ] n test(s)"), a TAP script its "ok" / "not ok" lines; any other
meson test counts as one case.
A build whose log is missing counts as one failure."""
import json, re, sys

passed = failed = 0
for path in sys.argv[1:]:
    try:
        lines = open(path, encoding="utf-8", errors="replace").read().splitlines()
    except OSError:
        print(f"summarize: no test log {path}", file=sys.stderr)
        failed += 1
        continue
    for line in lines:
        if not line.strip():
            continue
        t = json.loads(line)
        out = (t.get("stdout", "") or "") + (t.get("stderr", "") or "")
        ok = t.get("result") in ("OK", "EXPECTEDFAIL")
        tap_ok = len(re.findall(r"^ok \d+", out, re.M))
        tap_bad = len(re.findall(r"^not ok \d+", out, re.M))
        if tap_ok or tap_bad:  # a TAP script: count its cases
            if not ok and tap_bad == 0:
                tap_bad = 1
            passed += tap_ok
            failed += tap_bad
            continue
        p = re.search(r"\[  PASSED  \] (\d+) test", out)
        f = re.search(r"\[  FAILED  \] (\d+) test", out)
        if p or f:
            np = int(p.group(1)) if p else 0
            nf = int(f.group(1)) if f else 0
            if not ok and nf == 0:
                nf = 1  # crashed or leaked after its cases passed
            passed += np
            failed += nf
        elif ok:
            passed += 1
        else:
            failed += 1
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
