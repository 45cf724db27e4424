"""A Gymnasium-style environment: the agent chooses where the camera looks.

The robot stack flies as in any run (tracker, map, path planner, controller);
the action replaces the gaze planner's target: the camera axis' world yaw
(rad), realised by the actuator under the gaze rate limit. It subclasses
gymnasium.Env when gymnasium is importable and works without it (gymnasium is
not in Debian 12).

Observation: a float32 vector of OBS_SIZE entries, all from what the robot
knows (never simulator truth), world frame W (x forward, y left, z up):
  [0:3]   p_W, estimated position (m)
  [3:6]   v_W, estimated velocity (m/s)
  [6]     body_yaw_W (rad)
  [7]     camera_yaw_W (rad)
  [8:11]  goal_W - p_W (m)
  [11:27] U per SUD direction, (L - l_min) / (l_max - l_min), 16 directions
          from yaw 0 in steps of pi/8 (-)
  [27:43] the 4 nearest confirmed tracks: (x, y) relative to the robot (m)
          and (vx, vy) relative velocity (m/s) each; zeros where none
Action: a float32 vector of 1, the target world yaw in [-pi, pi] (rad).
Reward per step (weights are constructor arguments):
  progress_weight x (metres closer to the goal, by the estimate)
  + collision_reward x (new collision encounters)
  + goal_reward x (goals reached or captured)
  + time_reward x (seconds of the step)
terminated: the task is done (the street's goal reached, the arena's goal
changes captured); truncated: the episode's time ran out (task.timeout_s or
max_episode_s) without that.
"""

import math

import numpy as np

from . import _asaa

try:  # optional: the real base class and spaces when installed
    import gymnasium
    from gymnasium import spaces as _spaces
    _Base = gymnasium.Env
except ImportError:  # pragma: no cover - Debian 12 has no gymnasium
    gymnasium = None
    _spaces = None
    _Base = object

OBS_SIZE = 43
N_SUD = 16
N_TRACKS = 4


class Box:
    """The part of gymnasium.spaces.Box this environment needs, without gymnasium."""

    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng(seed)

    def sample(self):
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))


def _box(low, high, shape):
    if _spaces is not None:
        return _spaces.Box(low=low, high=high, shape=shape, dtype=np.float32)
    return Box(low, high, shape)


def observation_vector(obs):
    """The documented float32 vector of an observation dict (zeros before the first update)."""
    v = np.zeros(OBS_SIZE, dtype=np.float32)
    if not obs:
        return v
    p = np.asarray(obs["p_W"], dtype=np.float64)
    vel = np.asarray(obs["v_W"], dtype=np.float64)
    v[0:3] = p
    v[3:6] = vel
    v[6] = obs["body_yaw_W"]
    v[7] = obs["camera_yaw_W"]
    v[8:11] = np.asarray(obs["goal_W"]) - p
    vals = np.asarray(obs["sud_values"], dtype=np.float64)
    span = max(obs["sud_l_max"] - obs["sud_l_min"], 1e-12)
    u = (vals - obs["sud_l_min"]) / span
    v[11:11 + min(N_SUD, len(u))] = u[:N_SUD]
    tracks = obs["tracks"]
    if len(tracks["id"]) > 0:
        rel = np.asarray(tracks["p_W"])[:, :2] - p[:2]
        rv = np.asarray(tracks["v_W"])[:, :2] - vel[:2]
        order = np.argsort(np.hypot(rel[:, 0], rel[:, 1]), kind="stable")[:N_TRACKS]
        for k, j in enumerate(order):
            v[27 + 4 * k:31 + 4 * k] = (rel[j, 0], rel[j, 1], rv[j, 0], rv[j, 1])
    return v


class GazeEnv(_Base):
    """The camera's target yaw as the action, on a scenario's crowds.

    scenario: a scenario file; paradigm: whose actuator turns the camera
    ("asaa" or "rotating_velocity": the servo; "yaw_planned" or
    "yaw_velocity": the body yaw); control_period_s: sim seconds per step;
    max_episode_s: truncate earlier than the task's timeout (None: the task's);
    sets: ["key.path=value", ...] for every episode.
    """

    metadata = {"render_modes": []}

    def __init__(self, scenario="scenarios/street.yaml", paradigm="asaa", control_period_s=0.1,
                 max_episode_s=None, sets=(), progress_weight=1.0, collision_reward=-10.0,
                 goal_reward=10.0, time_reward=-0.01):
        self.scenario = str(scenario)
        self.paradigm = paradigm
        self.control_period_s = float(control_period_s)
        self.max_episode_s = max_episode_s
        self.sets = list(sets)
        self.weights = dict(progress=progress_weight, collision=collision_reward, goal=goal_reward,
                            time=time_reward)
        self.observation_space = _box(-np.inf, np.inf, (OBS_SIZE,))
        self.action_space = _box(-math.pi, math.pi, (1,))
        self._episode = None

    def _distance_to_goal(self, obs):
        if not obs:
            return None
        return float(np.linalg.norm(np.asarray(obs["goal_W"]) - np.asarray(obs["p_W"])))

    def reset(self, seed=None, options=None):
        """A new episode of crowd `seed` (default 1): the same seed gives the same episode."""
        if gymnasium is not None:
            super().reset(seed=seed)
        self._seed = 1 if seed is None else int(seed)
        duration = 0.0 if self.max_episode_s is None else float(self.max_episode_s)
        self._episode = _asaa.Episode(self.scenario, self.paradigm, self._seed, self.sets, duration)
        self._last = self._episode.task()
        obs = self._episode.observation()
        self._last_distance = self._distance_to_goal(obs)
        return observation_vector(obs), {"t_s": self._episode.time}

    def step(self, action):
        if self._episode is None:
            raise RuntimeError("call reset() before step()")
        yaw = float(np.asarray(action, dtype=np.float64).reshape(-1)[0])
        if not math.isfinite(yaw):
            raise ValueError("the action must be a finite yaw (rad), got %r" % (action,))
        self._episode.set_gaze(yaw)
        t0 = self._episode.time
        done = self._episode.step(self.control_period_s)
        task = self._episode.task()
        obs = self._episode.observation()
        distance = self._distance_to_goal(obs)
        progress = 0.0
        if distance is not None and self._last_distance is not None and \
                task["goal_changes"] == self._last["goal_changes"]:
            progress = self._last_distance - distance
        new_collisions = task["collisions"] - self._last["collisions"]
        new_goals = task["goals_reached"] - self._last["goals_reached"]
        w = self.weights
        reward = (w["progress"] * progress + w["collision"] * new_collisions + w["goal"] * new_goals
                  + w["time"] * (self._episode.time - t0))
        terminated = bool(task["done"])
        truncated = bool(done and not terminated)
        self._last, self._last_distance = task, distance
        info = {"t_s": self._episode.time, "collisions": task["collisions"],
                "goals_reached": task["goals_reached"]}
        if done:
            info["metrics"] = self._episode.metrics()
        return observation_vector(obs), float(reward), terminated, truncated, info

    def close(self):
        self._episode = None
