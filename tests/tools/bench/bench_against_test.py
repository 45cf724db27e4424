#!/usr/bin/env python3
"""`asaa bench --against` with the built binary against itself, in a tiny
configuration: every pair's runs flew the same simulated seconds and agree
on every outcome (same seed, same binary: the same numbers), pairs.csv has a
row per pair, the JSON a summary per scenario and pooled whose intervals hold
their ratios; a build that fails is named with its run and stderr, and the
refusals name their option. Asserts no time.

Usage: bench_against_test.py ASAA_BINARY (run from the source folder)
"""

import csv
import json
import math
import os
import subprocess
import sys
import tempfile

PARADIGMS = ["asaa", "yaw_velocity"]
SEEDS = 2


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def refused(binary, args, message):
    r = subprocess.run([binary, "bench"] + args, capture_output=True, text=True)
    if r.returncode != 2 or message not in r.stderr:
        fail(f"{args}: exit {r.returncode}, wanted 2 and {message!r}; stderr: {r.stderr}")


def main():
    binary = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "pairs")
        out_json = os.path.join(tmp, "against.json")
        cmd = [binary, "bench", "--against", binary, "--loops", "scenarios/street.yaml",
               "--paradigms"] + PARADIGMS + ["--pair-seeds", str(SEEDS), "--pair-seconds", "1.5",
                                            "--out", out, "--json", out_json]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"exit {r.returncode}: {r.stderr}")
        with open(os.path.join(out, "pairs.csv")) as f:
            rows = list(csv.DictReader(f))
        if len(rows) != SEEDS * len(PARADIGMS):
            fail(f"{len(rows)} pairs in pairs.csv")
        for row in rows:
            name = f"{row['scenario']} {row['seed']} {row['paradigm']}"
            if row["other_sim_s"] != row["this_sim_s"] or not math.isclose(float(row["this_sim_s"]), 1.5, abs_tol=0.01):
                fail(f"{name}: sim seconds {row['other_sim_s']} and {row['this_sim_s']}")
            if row["differing_outcomes"] != "":
                fail(f"{name}: the same binary's outcomes differ in {row['differing_outcomes']}")
            for k in ["other_cpu_s", "this_cpu_s", "other_map_us", "this_map_us"]:
                if not float(row[k]) > 0.0:
                    fail(f"{name}: {k} = {row[k]}")
            for side in ["this", "other"]:
                run = os.path.join(out, side, f"street_{row['paradigm']}_s{row['seed']}", "metrics.json")
                if not os.path.exists(run):
                    fail(f"no {run}")
        with open(out_json) as f:
            data = json.load(f)
        got = [(s["scenario"], s["pairs"], s["same_outcomes"]) for s in data["summaries"]]
        n = SEEDS * len(PARADIGMS)
        if got != [("scenarios/street.yaml", n, n), ("all", n, n)]:
            fail(f"summaries {got}")
        for s in data["summaries"]:
            for key in ["cpu_per_sim_s", "map_per_frame"]:
                q = s[key]
                if not (q["lo"] <= q["ratio"] <= q["hi"] and 0.0 < q["lo"] and 0.0 < q["sign_flip_p"] <= 1.0):
                    fail(f"{s['scenario']} {key}: {q}")
        if "same out" not in r.stdout or "all" not in r.stdout:
            fail(f"no table:\n{r.stdout}")
        # a build that cannot fly: the run named, nothing measured lost
        bad = os.path.join(tmp, "bad")
        r = subprocess.run([binary, "bench", "--against", "/bin/false", "--loops", "scenarios/street.yaml",
                            "--paradigms", "asaa", "--pair-seeds", "1", "--pair-seconds", "0.5", "--out", bad],
                           capture_output=True, text=True)
        want = ("bench --against: /bin/false run scenarios/street.yaml --seed 1 --paradigm asaa failed (exit 1); "
                f"its stderr: {bad}/other/street_asaa_s1/stderr.txt")
        if r.returncode == 0 or want not in r.stderr:
            fail(f"a failing build: exit {r.returncode}, stderr {r.stderr!r}")
        with open(os.path.join(bad, "pairs.csv")) as f:
            if not f.read().startswith("scenario,seed,paradigm,"):
                fail("pairs.csv of the failed comparison has no header")
    refused(binary, ["--against", "/no/such/asaa"], "--against: not an executable file: /no/such/asaa")
    refused(binary, ["--against", binary, "--paradigms", "nope"], '--paradigms: unknown paradigm "nope"')
    refused(binary, ["--paradigms", "asaa"], "--paradigms requires --against")
    refused(binary, ["--against", binary, "--loops", "no_such.yaml"], "--loops: no such scenario file: no_such.yaml")
    refused(binary, ["--against", binary, "--scaling"], "--against: not with --scaling")
    print("ok")


if __name__ == "__main__":
    main()
