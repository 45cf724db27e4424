"""Python gaze policies through the asaa command line (tools/python): a run
of one completes and records the policy file's hash; the hash follows the
file's content; the Python examples fly as their C++ counterparts; each way
a policy can fail ends the run with a non-zero exit and the reason. Run from the source folder:
  python3 tests/tools/python/python_policy_test.py ASAA_BINARY [unittest args]
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

ASAA = None  # the asaa binary (argv[1])
FAILING = "tests/data/policies/failing.py"


def run(out, policy, *extra, duration="1.5", actuator="servo"):
    """One short street run of `policy`; (exit code, stderr + failure_reason)."""
    cmd = [ASAA, "run", "scenarios/street.yaml", "--seed", "1", "--quiet", "--duration", duration,
           "--out", out, "--set", "paradigm=py_policy", "--set", "policy.name=" + policy,
           "--set", "policy.actuator=" + actuator, *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    text = p.stderr
    metrics = os.path.join(out, "metrics.json")
    if os.path.exists(metrics):
        with open(metrics) as f:
            m = json.load(f)
        text += "\n" + str(m.get("status")) + ": " + str(m.get("failure_reason"))
    return p.returncode, text


def fnv1a64(data):
    h = 14695981039346656037  # core/hash.hpp
    for c in data:
        h = ((h ^ c) * 1099511628211) % (1 << 64)
    return f"{h:016x}"


class PythonPolicyTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="python_policy_")
        self.addCleanup(shutil.rmtree, self.tmp)

    def out(self, name):
        return os.path.join(self.tmp, name)

    def assertFails(self, policy, *reasons, rc=1):
        """A run of `policy` exits with rc (1: failed in the episode, 2: refused
        before it) and says every one of `reasons`."""
        got, text = run(self.out("run"), policy)
        self.assertEqual(got, rc, text)
        if rc == 1:
            self.assertIn("failed: gaze policy \"" + policy + "\" failed at t = ", text)
        for r in reasons:
            self.assertIn(r, text)
        return text

    def test_run_completes_and_records_the_policy_file(self):
        for policy, actuator in (("examples/policies/look_behind.py:LookBehind", "servo"),
                                 ("examples/policies/asaa_cost.py:AsaaCost", "body_yaw"),
                                 ("tests/data/policies/checks_observation.py:ChecksObservation", "servo")):
            out = self.out(policy.split(":")[1])
            rc, text = run(out, policy, actuator=actuator)
            self.assertEqual(rc, 0, text)
            with open(os.path.join(out, "metrics.json")) as f:
                self.assertEqual(json.load(f)["status"], "ok")
            with open(os.path.join(out, "config.yaml")) as f:
                config = f.read()
            with open(policy.split(":")[0], "rb") as f:
                digest = fnv1a64(f.read())
            line = f"# policy file: {policy.split(':')[0]} fnv1a64 {digest}\n"
            self.assertTrue(line in config, re.findall(r"# policy file: .*", config))

    def test_the_recorded_hash_follows_the_file(self):
        file = os.path.join(self.tmp, "mine.py")
        shutil.copy("examples/policies/look_behind.py", file)
        hashes = []
        for edit in ("", "\n# a comment changes the policy file\n"):
            with open(file, "a") as f:
                f.write(edit)
            out = self.out("run")
            rc, text = run(out, file + ":LookBehind", duration="0.2")
            self.assertEqual(rc, 0, text)
            with open(os.path.join(out, "config.yaml")) as f:
                found = re.findall(r"# policy file: (.*) fnv1a64 ([0-9a-f]{16})\n", f.read())
            self.assertEqual(len(found), 1)
            self.assertEqual(found[0][0], file)
            with open(file, "rb") as f:
                self.assertEqual(found[0][1], fnv1a64(f.read()))
            hashes.append(found[0][1])
        self.assertNotEqual(hashes[0], hashes[1])

    def assertSameFlight(self, policy, actuator, *paradigm_args, duration="10"):
        """A run of `policy` flies the trace of the run given by paradigm_args, byte for byte."""
        traces = []
        for name, args in (("policy", ["--set", "paradigm=py_policy", "--set", "policy.name=" + policy,
                                       "--set", "policy.actuator=" + actuator]), ("reference", list(paradigm_args))):
            out = self.out(name)
            cmd = [ASAA, "run", "scenarios/street.yaml", "--seed", "1", "--quiet", "--duration", duration,
                   "--out", out, "--trace", os.path.join(out, "trace.csv"), *args]
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr)
            with open(os.path.join(out, "trace.csv")) as f:
                traces.append(f.read())
        self.assertGreater(traces[0].count("\n"), 90)
        self.assertEqual(traces[0], traces[1])

    def test_look_behind_in_python_flies_as_in_cpp(self):
        self.assertSameFlight("examples/policies/look_behind.py:LookBehind", "servo",
                              "--set", "paradigm=cpp_policy", "--set", "policy.name=look_behind",
                              "--set", "policy.actuator=servo")

    def test_asaa_cost_in_python_flies_as_asaa_on_the_servo(self):
        self.assertSameFlight("examples/policies/asaa_cost.py:AsaaCost", "servo", "--paradigm", "asaa")

    def test_asaa_cost_in_python_flies_as_yaw_planned_on_the_body(self):
        self.assertSameFlight("examples/policies/asaa_cost.py:AsaaCost", "body_yaw", "--paradigm", "yaw_planned")

    def test_a_raise_fails_the_run_with_its_traceback(self):
        self.assertFails(FAILING + ":Raises", "plan() raised", "Traceback (most recent call last)",
                         "in _deep_helper", "ValueError: policy gave up at t = ", "(on purpose)")

    def test_a_raise_in_the_constructor_fails_with_its_traceback(self):
        self.assertFails(FAILING + ":RaisesInInit", "building RaisesInInit() raised", "Traceback",
                         "RuntimeError: cannot build this policy (on purpose)", rc=2)

    def test_nan_fails_the_run(self):
        self.assertFails(FAILING + ":ReturnsNan", "plan() returned nan; expected a finite world yaw (rad)")

    def test_a_string_fails_the_run(self):
        self.assertFails(FAILING + ":ReturnsString", "plan() returned 'north' of type str; expected a real number")

    def test_a_slow_call_fails_the_run(self):
        rc, text = run(self.out("run"), FAILING + ":Slow", "--set", "policy.budget_s=0.001")
        self.assertEqual(rc, 1, text)
        self.assertRegex(text, r"plan\(\) took 0\.0[5-9][0-9]* s of CPU time, over policy\.budget_s = 0\.001 s")

    def test_a_wait_is_not_over_the_budget(self):
        rc, text = run(self.out("run"), FAILING + ":Sleeps", "--set", "policy.budget_s=0.005", duration="0.5")
        self.assertEqual(rc, 0, text)

    def test_a_missing_class_is_named_with_the_classes_there(self):
        self.assertFails(FAILING + ":NoSuchClass", f'"{FAILING}" defines no class "NoSuchClass" (its classes: ',
                         "Raises", "ReturnsNan", rc=2)

    def test_a_class_without_plan_is_refused(self):
        self.assertFails(FAILING + ":NoPlan", 'class "NoPlan" has no method plan(observation)', rc=2)

    def test_a_missing_file_is_refused_at_its_key(self):
        self.assertFails("tests/data/policies/no_such_file.py:Policy",
                         'policy.name: cannot open the Python file "tests/data/policies/no_such_file.py"', rc=2)

    def test_a_sweep_goes_on_past_a_failing_policy_and_exits_1(self):
        experiment = os.path.join(self.tmp, "policies.yaml")
        with open(experiment, "w") as f:
            f.write(f"""name: python_policies
scenarios:
  - file: scenarios/street.yaml
    seeds: [1]
    sets: ["task.timeout_s=2"]
paradigms:
  - {{name: raises, policy: {FAILING}:Raises, actuator: servo}}
  - {{name: look_behind, policy: examples/policies/look_behind.py:LookBehind, actuator: servo}}
  - yaw_velocity
jobs: 1
""")
        out = self.out("sweep")
        p = subprocess.run([ASAA, "sweep", experiment, "--out", out], capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        status = {}
        for run_id in os.listdir(os.path.join(out, "runs")):
            with open(os.path.join(out, "runs", run_id, "metrics.json")) as f:
                m = json.load(f)
            status[m["paradigm"]] = (m["status"], m["failure_reason"])
        self.assertEqual(sorted(status), ["look_behind", "raises", "yaw_velocity"])
        self.assertEqual(status["look_behind"][0], "timeout")  # task.timeout_s = 2 s: not failed
        self.assertEqual(status["yaw_velocity"][0], "timeout")
        self.assertEqual(status["raises"][0], "failed")
        # (the sweep keeps the last lines of the run's stderr: the traceback's end)
        for reason in ("in _deep_helper", "ValueError: policy gave up at t = "):
            self.assertIn(reason, status["raises"][1])


if __name__ == "__main__":
    ASAA = os.path.abspath(sys.argv.pop(1))
    unittest.main()
