#!/usr/bin/env python3
"""`asaa bench --scaling` in a tiny configuration: the JSON has every
requested point, in order, flown as asked (pedestrian count, image size, map
size), every module's CPU per sim second is finite and >= 0 and the modules
sum to the total; the table has a row per point; the PNG is a PNG; a map size that is no power
of two is refused. Asserts no time.

Usage: bench_scaling_test.py ASAA_BINARY (run from the source folder)
"""

import json
import math
import os
import subprocess
import sys
import tempfile

MODULES = ["map", "render", "noise", "tracker", "sud", "gaze", "planner", "control", "physics",
           "collisions", "pedestrians", "other"]
REQUEST = {"pedestrians": ["0", "10"], "image": ["160x120", "96x72"], "map": ["32"]}


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    binary = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        out_json = os.path.join(tmp, "scaling.json")
        out_png = os.path.join(tmp, "scaling.png")
        cmd = [binary, "bench", "--scaling", "--scaling-seconds", "0.2", "--reps", "1",
               "--pedestrians", ",".join(REQUEST["pedestrians"]), "--images", ",".join(REQUEST["image"]),
               "--maps", ",".join(REQUEST["map"]), "--json", out_json, "--plot", out_png]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"exit {r.returncode}: {r.stderr}")
        with open(out_json) as f:
            data = json.load(f)
        if data.get("modules") != MODULES:
            fail(f"modules {data.get('modules')}")
        for key in ["scenario", "paradigm", "seed", "sim_seconds", "reps", "load_average", "unit", "points"]:
            if key not in data:
                fail(f"no key {key}")
        wanted = [(axis, v) for axis, values in REQUEST.items() for v in values]
        got = [(p["axis"], p["value"]) for p in data["points"]]
        if got != wanted:
            fail(f"points {got}, asked for {wanted}")
        for p in data["points"]:
            name = f"{p['axis']} {p['value']}"
            if p["axis"] == "pedestrians" and p["pedestrians"] != int(p["value"]):
                fail(f"{name}: flew {p['pedestrians']} pedestrians")
            if p["axis"] == "image" and f"{p['width']}x{p['height']}" != p["value"]:
                fail(f"{name}: flew {p['width']}x{p['height']}")
            if p["axis"] == "map" and p["map_voxels_per_axis"] != int(p["value"]):
                fail(f"{name}: flew a map of {p['map_voxels_per_axis']}")
            if abs(p["sim_s"] - 0.2) > 1e-6:
                fail(f"{name}: sim_s {p['sim_s']}")
            cpu = p["cpu_ms_per_s"]
            if sorted(cpu) != sorted(MODULES + ["total"]):
                fail(f"{name}: cpu keys {sorted(cpu)}")
            for k, v in cpu.items():
                if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0.0):
                    fail(f"{name}: {k} = {v}")
            parts = sum(cpu[m] for m in MODULES)
            if not math.isclose(parts, cpu["total"], rel_tol=1e-9, abs_tol=1e-9):
                fail(f"{name}: modules sum to {parts}, total {cpu['total']}")
            if not cpu["total"] > 0.0:
                fail(f"{name}: no CPU time")
        rows = [l for l in r.stdout.splitlines() if l.split()[:1] and l.split()[0] in REQUEST]
        if len(rows) != len(wanted):
            fail(f"{len(rows)} table rows for {len(wanted)} points:\n{r.stdout}")
        if os.path.exists("/usr/lib/python3/dist-packages/matplotlib"):
            with open(out_png, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    fail("the plot is not a PNG")
    # a bad axis value is refused before anything runs
    r = subprocess.run([binary, "bench", "--scaling", "--maps", "48"], capture_output=True, text=True)
    if r.returncode == 0 or "powers of two" not in r.stdout + r.stderr:
        fail(f"--maps 48: exit {r.returncode}, {r.stdout + r.stderr}")
    print("ok")


if __name__ == "__main__":
    main()
