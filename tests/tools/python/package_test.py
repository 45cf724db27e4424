"""The Python package asaa (python/asaa, built into build/python): an episode
stepped from Python is the run `asaa run` flies, and the Gymnasium-style
environment keeps its contract. Run from the repository's root:
    /usr/bin/python3 tests/tools/python/package_test.py BUILD_DIR [TestCase.test_name]
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

BUILD = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.abspath("build")
sys.path.insert(0, os.path.join(BUILD, "python"))

import numpy as np  # noqa: E402

import asaa  # noqa: E402
from asaa import env as asaa_env  # noqa: E402

ASAA = os.path.join(BUILD, "asaa")
TIMING = ("wall_time_s", "real_time_factor", "timings_us", "version")


def without_timing(m):
    return {k: v for k, v in m.items() if k not in TIMING}


class EpisodeTest(unittest.TestCase):
    def test_a_stepped_episode_is_the_run_asaa_flies(self):
        ep = asaa.Episode("scenarios/street.yaml", "yaw_velocity", seed=4, duration_s=4.0)
        steps = 0
        while not ep.step(0.3):
            steps += 1
        self.assertGreater(steps, 10)
        with tempfile.TemporaryDirectory() as d:
            ep.write(os.path.join(d, "py"))
            subprocess.run([ASAA, "run", "scenarios/street.yaml", "--paradigm", "yaw_velocity", "--seed", "4",
                            "--duration", "4", "--quiet", "--out", os.path.join(d, "cli")], check=True)
            py = json.load(open(os.path.join(d, "py", "metrics.json")))
            cli = json.load(open(os.path.join(d, "cli", "metrics.json")))
            self.assertEqual(without_timing(py), without_timing(cli))
            self.assertEqual(open(os.path.join(d, "py", "config.yaml")).read(),
                             open(os.path.join(d, "cli", "config.yaml")).read())

    def test_a_python_policy_episode_is_its_cli_run(self):
        policy = "examples/policies/look_behind.py:LookBehind"
        ep = asaa.Episode("scenarios/street.yaml", policy, seed=2, actuator="servo", name="look_behind",
                          duration_s=3.0)
        while not ep.step(1.0):
            pass
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([ASAA, "run", "scenarios/street.yaml", "--paradigm", "look_behind", "--gaze-policy",
                            policy, "--actuator", "servo", "--seed", "2", "--duration", "3", "--quiet", "--out", d],
                           check=True)
            cli = json.load(open(os.path.join(d, "metrics.json")))
        self.assertEqual(without_timing(ep.metrics()), without_timing(cli))

    def test_the_observation_has_its_documented_names_shapes_and_dtypes(self):
        ep = asaa.Episode("scenarios/street.yaml", "asaa", seed=1, duration_s=3.0)
        ep.step(3.0)
        o = ep.observation()
        for name in ("p_W", "v_W", "goal_W", "v_planned_W"):
            self.assertEqual(o[name].shape, (3,), name)
            self.assertEqual(o[name].dtype, np.float64, name)
        self.assertEqual(o["sud_values"].shape, o["sud_dirs_W"].shape)
        k = len(o["tracks"]["id"])
        self.assertEqual(o["tracks"]["p_W"].shape, (k, 3))
        self.assertEqual(o["tracks"]["P_W"].shape, (k, 3, 3))
        self.assertAlmostEqual(o["camera_yaw_W"],
                               math.remainder(o["body_yaw_W"] + o["hinge_rad"], 2 * math.pi), places=9)
        self.assertEqual(o["actuator"], "servo")
        self.assertLessEqual(o["t_s"], ep.time)

    def test_a_commanded_gaze_turns_the_camera_under_the_rate_limit(self):
        ep = asaa.Episode("scenarios/street.yaml", "asaa", seed=1, duration_s=6.0)
        ep.step(1.0)
        ep.set_gaze(2.5)
        ep.step(3.0)
        o = ep.observation()
        self.assertAlmostEqual(o["last_target_yaw_W"], 2.5, places=12)
        self.assertLess(abs(math.remainder(o["camera_yaw_W"] - 2.5, 2 * math.pi)), 0.05)

    def test_a_bad_paradigm_names_the_valid_ones(self):
        with self.assertRaises(Exception) as c:
            asaa.Episode("scenarios/street.yaml", "spiral", seed=1, actuator="servo")
        self.assertIn("unknown gaze policy \"spiral\"", str(c.exception))
        with self.assertRaises(ValueError):
            asaa.Episode("scenarios/street.yaml", "spiral", seed=1)


class GazeEnvTest(unittest.TestCase):
    def test_spaces_shapes_and_dtypes(self):
        env = asaa.GazeEnv(max_episode_s=0.5)
        obs, info = env.reset(seed=2)
        self.assertEqual(obs.shape, env.observation_space.shape)
        self.assertEqual(obs.shape, (asaa_env.OBS_SIZE,))
        self.assertEqual(obs.dtype, np.float32)
        self.assertEqual(env.action_space.shape, (1,))
        a = env.action_space.sample()
        self.assertTrue(env.action_space.contains(a))
        obs, reward, terminated, truncated, info = env.step(a)
        self.assertEqual(obs.dtype, np.float32)
        self.assertIsInstance(reward, float)
        self.assertIsInstance(terminated, bool)
        self.assertIsInstance(truncated, bool)

    def test_reset_with_a_seed_repeats_the_episode(self):
        env = asaa.GazeEnv(max_episode_s=2.0)

        def rollout(seed):
            obs, _ = env.reset(seed=seed)
            out = [obs]
            for k in range(12):
                obs, r, term, trunc, _ = env.step(np.array([0.3 * k - 1.5], dtype=np.float32))
                out.append(np.append(obs, r))
            return np.concatenate(out)

        a, b, c = rollout(5), rollout(5), rollout(6)
        self.assertTrue(np.array_equal(a, b))  # bit for bit
        self.assertFalse(np.array_equal(a, c))

    def test_terminated_at_the_goal(self):
        env = asaa.GazeEnv(sets=["world.pedestrian_groups=[]", "task.goal_W=[4, 0, 1.5]"], control_period_s=0.5)
        env.reset(seed=1)
        rewards = []
        for _ in range(120):
            _, r, terminated, truncated, info = env.step(np.array([0.0], dtype=np.float32))
            rewards.append(r)
            if terminated or truncated:
                break
        self.assertTrue(terminated)
        self.assertFalse(truncated)
        self.assertEqual(info["goals_reached"], 1)
        self.assertEqual(info["metrics"]["status"], "ok")
        self.assertGreater(rewards[-1], 9.9)  # the goal's reward of 10 on the step that reaches it
        self.assertGreater(sum(rewards[:-1]), 0.0)  # progress outweighs the time cost on the way

    def test_truncated_at_the_timeout(self):
        env = asaa.GazeEnv(sets=["task.timeout_s=1.0"], control_period_s=0.25)
        env.reset(seed=1)
        steps = 0
        while True:
            _, _, terminated, truncated, info = env.step(np.array([0.0], dtype=np.float32))
            steps += 1
            if terminated or truncated:
                break
        self.assertEqual(steps, 4)
        self.assertTrue(truncated)
        self.assertFalse(terminated)
        self.assertEqual(info["metrics"]["status"], "timeout")


if __name__ == "__main__":
    unittest.main()
