"""look_behind: the nearest confirmed track that is closing in, else the
planned velocity, else the goal (as examples/policies/look_behind.cpp).
Names, frames and units of the observation: docs/POLICIES.md."""
import math

import numpy as np


class LookBehind:
    def plan(self, obs):
        tracks = obs["tracks"]
        d = tracks["p_W"][:, :2] - obs["p_W"][:2]                 # to each track (m)
        closing = np.sum(d * (tracks["v_W"][:, :2] - obs["v_W"][:2]), axis=1) < 0
        look = d[closing][np.argmin(np.linalg.norm(d[closing], axis=1))] if closing.any() else None
        if look is None and np.linalg.norm(obs["v_planned_W"][:2]) > 0.1:
            look = obs["v_planned_W"][:2]
        if look is None and obs["has_goal"]:
            look = obs["goal_W"][:2] - obs["p_W"][:2]
        return obs["camera_yaw_W"] if look is None else math.atan2(look[1], look[0])
