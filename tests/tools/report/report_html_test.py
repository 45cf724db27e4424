#!/usr/bin/env python3
"""report.html from the same sweep twice is byte-identical but for its
"generated" line; it still renders with a sweep that recorded no clips and
with one that has failed runs (tools/report/report_html.hpp).

Usage: report_html_test.py ASAA SWEEP_DIR WORK_DIR

SWEEP_DIR is the tiny sweep with clips (tests/data/report/tiny.yaml, the
report_sweep fixture); WORK_DIR is scratch space. Runs from the source root.
"""

import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import report_browser_test  # noqa: E402  (its blank-screenshot check)

SECTION_IDS = ["experiment", "headline", "claims", "figures", "collisions", "runs"]


def report(asaa, d):
    out = subprocess.run([asaa, "report", d], capture_output=True, text=True)
    if out.returncode != 0:
        raise AssertionError(f"asaa report {d}: exit {out.returncode}: {out.stderr}")
    lines = out.stdout.strip().splitlines()
    path = os.path.join(d, "report.html")
    if not lines or lines[-1] != path:
        raise AssertionError(f"asaa report {d} did not end by printing {path}: {out.stdout!r}")
    with open(path, encoding="utf-8") as f:
        return f.read()


def main(argv):
    asaa, sweep, work = argv[1], argv[2], argv[3]
    failures = []

    def check(ok, what):
        if not ok:
            failures.append(what)

    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)

    # twice from the same sweep: identical but for the generated line
    same = os.path.join(work, "same")
    shutil.copytree(sweep, same)
    a = report(asaa, same)
    b = report(asaa, same)
    la, lb = a.splitlines(), b.splitlines()
    diff = [i for i in range(max(len(la), len(lb))) if i >= len(la) or i >= len(lb) or la[i] != lb[i]]
    check(len(la) == len(lb), "the two reports differ in their number of lines")
    check(all('id="generated"' in la[i] for i in diff if i < len(la)),
          f"the two reports differ beyond the generated line: lines {diff[:5]}")
    strip = lambda t: re.sub(r'<p id="generated">[^\n]*</p>', "", t)
    check(strip(a) == strip(b), "the reports differ apart from the generated line")
    check(a.count('id="generated"') == 1, "not exactly one generated line")
    for s in SECTION_IDS:
        check(f'<section id="{s}">' in a, f"section {s} missing")
    check('class="clip"' in a, "the tiny sweep's report links no clip")
    check("http://" not in a and "https://" not in a, "the report refers to the network")

    # no clips: the clip column says none, nothing is linked
    noclips = os.path.join(work, "noclips")
    shutil.copytree(sweep, noclips)
    for run in os.listdir(os.path.join(noclips, "runs")):
        shutil.rmtree(os.path.join(noclips, "runs", run, "clips"), ignore_errors=True)
    c = report(asaa, noclips)
    check('class="clip"' not in c, "a clip is linked in a sweep without clips")
    check('class="noclip"' in c, "the collision rows do not say there is no clip")
    for s in SECTION_IDS:
        check(f'<section id="{s}">' in c, f"no-clips report: section {s} missing")

    # failed runs (and no clips configured): the sweep exits 1, the report renders
    failing = os.path.join(work, "failing")
    sw = subprocess.run([asaa, "sweep", "tests/data/report/failing.yaml", "--out", failing, "--jobs", "2"],
                        capture_output=True, text=True)
    check(sw.returncode == 1, f"the failing sweep exited {sw.returncode}, expected 1: {sw.stderr[-500:]}")
    d = report(asaa, failing)
    check('<tr class="failed">' in d, "no failed run row in the failing sweep's report")
    check("injected fault" in d, "the failure reason is not shown")
    for s in SECTION_IDS:
        check(f'<section id="{s}">' in d, f"failing report: section {s} missing")

    # both open in the browser without an error, and the blank check catches a blank page
    for name, folder in [("noclips", noclips), ("failing", failing)]:
        shot = os.path.join(work, name + ".png")
        rc = report_browser_test.main(["report_browser_test.py", folder, "--basic", "--screenshot", shot])
        check(rc == 0, f"{name}: the browser checks failed")
    from PIL import Image
    blank = os.path.join(work, "blank.png")
    Image.new("RGB", (400, 300), (255, 255, 255)).save(blank)
    check(report_browser_test.Blank(blank), "a white screenshot is not seen as blank")

    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
