"""Policies that fail on purpose, one way each (tests/tools/python/python_policy_test.py)."""
import math
import time


def _deep_helper(t_s):
    raise ValueError(f"policy gave up at t = {t_s:.3f} s (on purpose)")


class Raises:
    def plan(self, obs):
        return _deep_helper(obs["t_s"])


class ReturnsNan:
    def plan(self, obs):
        return math.nan


class ReturnsString:
    def plan(self, obs):
        return "north"


class Slow:
    def plan(self, obs):
        t0 = time.process_time()
        while time.process_time() - t0 < 0.05:  # CPU time, which the budget counts
            pass
        return obs["camera_yaw_W"]


class Sleeps:
    def plan(self, obs):
        time.sleep(0.02)  # waits count nothing against the budget
        return obs["camera_yaw_W"]


class NoPlan:
    def look(self, obs):
        return 0.0


class RaisesInInit:
    def __init__(self):
        raise RuntimeError("cannot build this policy (on purpose)")

    def plan(self, obs):
        return 0.0
