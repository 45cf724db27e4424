"""ASAA-Sim from Python: episodes stepped from a script, and a
Gymnasium-style environment whose action is the camera's target yaw.

    import asaa
    ep = asaa.Episode("scenarios/street.yaml", "asaa", seed=1)
    while not ep.done:
        ep.step(0.5)
        obs = ep.observation()      # what the robot knows (docs/POLICIES.md)
    print(ep.metrics()["collisions"])
    ep.write("results/my_run")      # metrics.json and config.yaml, as `asaa run --out`

Paths are taken from the working directory, as `tools/asaa run` takes them;
run from the repository's root. Built by `tools/build` into build/python
(export PYTHONPATH=$PWD/build/python).
"""

from . import _asaa
from .env import GazeEnv

__all__ = ["Episode", "GazeEnv", "paradigms"]


def paradigms():
    """The four built-in paradigms."""
    return list(_asaa.paradigms())


class Episode:
    """One episode of a scenario.

    paradigm_or_policy: a built-in paradigm ("asaa", "rotating_velocity",
    "yaw_planned", "yaw_velocity"), or a gaze policy of your own, a
    registered name or "path/to/file.py:Class", with `actuator` ("servo" or
    "body_yaw") and `name` for its runs (default "policy").
    sets: ["key.path=value", ...] as `asaa run --set`.
    duration_s: stop after this much sim time (0: the task's end).
    """

    def __init__(self, scenario, paradigm_or_policy="asaa", seed=1, sets=(), actuator=None,
                 name="policy", duration_s=0.0):
        sets = list(sets)
        paradigm = paradigm_or_policy
        if paradigm_or_policy not in _asaa.paradigms():
            if actuator is None:
                raise ValueError("a gaze policy of your own needs actuator='servo' or 'body_yaw'")
            sets += ["policy.name=" + paradigm_or_policy, "policy.actuator=" + actuator]
            paradigm = name
        self._e = _asaa.Episode(str(scenario), paradigm, int(seed), sets, float(duration_s))

    def step(self, seconds):
        """Flies up to `seconds` more of sim time; returns `done`."""
        return self._e.step(float(seconds))

    @property
    def done(self):
        """True once the episode is over (goal, goal changes, timeout, failure)."""
        return self._e.done

    @property
    def time(self):
        """Sim time (s)."""
        return self._e.time

    def observation(self):
        """What the gaze policy was given at the last gaze update: a dict of
        floats and float64 numpy arrays (names, frames, units: docs/POLICIES.md);
        empty before the first update."""
        return self._e.observation()

    def set_gaze(self, yaw_W):
        """Look along world yaw yaw_W (rad) from the next depth frame on,
        realised by the paradigm's actuator under its rate limit; None hands
        the gaze back to the paradigm's planner."""
        self._e.set_gaze(None if yaw_W is None else float(yaw_W))

    def task(self):
        """The task so far: goal_W, goal_changes, collisions (encounters), done."""
        return self._e.task()

    def metrics(self):
        """The totals, as metrics.json holds them; the episode is over after it."""
        return self._e.metrics()

    def write(self, out_dir):
        """Writes out_dir/metrics.json and out_dir/config.yaml, as a run does."""
        self._e.write(str(out_dir))
