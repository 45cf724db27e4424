"""A policy that checks the observation's names, types and shapes at every
call (docs/POLICIES.md), then looks along the camera's yaw."""
import numpy as np

FLOATS = ("t_s", "body_yaw_W", "hinge_rad", "camera_yaw_W", "chosen_dir_W", "sud_l_min", "sud_l_max",
          "hfov_rad", "rate_max_rad_s", "last_target_yaw_W")
VECTORS = ("p_W", "v_W", "goal_W", "v_planned_W")


class ChecksObservation:
    def plan(self, obs):
        for k in FLOATS:
            assert isinstance(obs[k], float), k
        for k in ("has_goal", "has_path"):
            assert isinstance(obs[k], bool), k
        for k in VECTORS:
            assert obs[k].shape == (3,) and obs[k].dtype == np.float64, k
        n = len(obs["sud_values"])
        assert n > 0 and obs["sud_dirs_W"].shape == (n,)
        assert obs["actuator"] in ("servo", "body_yaw")
        t = obs["tracks"]
        k = len(t["id"])
        assert t["p_W"].shape == (k, 3) and t["v_W"].shape == (k, 3) and t["P_W"].shape == (k, 3, 3)
        for key in ("radius_m", "height_m", "last_seen_s"):
            assert t[key].shape == (k,), key
        return obs["camera_yaw_W"]
