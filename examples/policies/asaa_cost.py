"""asaa_cost: the multi-objective gaze cost of the paper (Sec. III-B), written
in Python from its equations:

  F(xi) = sum_i lambda_i f_i(xi)                                    eq:Fx
  f1 = G(xi - d_g) (1 - U(d_g))           d_g: the goal's direction  eq:f1
  f2 = v_h^2 G(xi - d_v) (1 - U(d_v))     d_v: the flight direction  eq:f2
  f3 = sum_j beta |v_o^j| / |p_o^j| G(xi - d_o^j)   tracked obstacles eq:f3
  f4 = U(xi)                                                         eq:f4
  f5 = (xi - xi_{t-1})^2                                             eq:f5
  G(t) = 0 inside [-theta_h/2, theta_h/2], t^2 - theta_h^2/4 outside eq:Gx

U(d) is the SUD value of the direction nearest d (observation "sud_values"),
scaled by (L - l_min) / (l_max - l_min) (the C++ planner uses L as is: the
same at the default bounds 0 and 1). The arguments of G are wrapped to
(-pi, pi]. The candidates S are enumerated at delta = pi/8 as in the paper:
on the servo, hinge angles -pi - delta .. pi + delta relative to the body
(the cable case), f5 on the hinge angle planned last; on the body yaw, world
yaws xi_0 - pi .. xi_0 + pi - delta around the body's yaw xi_0. The first
minimum wins. The lambdas and beta are core/gaze/gaze_planner.hpp's defaults
(gaze.cost_form "paper"); the scenario's gaze section is not read.

How close it is to the C++ planner ("multi_objective"): the same arithmetic
in the same order. On the street, seed 1, a run of this policy with
policy.actuator=body_yaw flies paradigm yaw_planned's whole episode, its
trace byte for byte; with servo it flies asaa's until t = 72 s of 75 (seed 2:
56 s of 65), with the same number of collisions (5, and 5). There it parts
where a policy cannot follow: the C++ planner hands the servo its hinge
angle, one of two beyond +-pi that point alike; a Python policy returns a
world yaw and the servo takes the nearest hinge angle for it. (The first
10 s of both: tests/tools/python/python_policy_test.py.)
"""
import math

import numpy as np

LAMBDA = (0.2, 0.9, 1.0, 0.1, 0.4)  # lambda1..lambda5 (gaze.lambda1..5)
BETA = 1.0                          # gaze.beta (s)
DELTA = math.pi / 8.0               # gaze.resolution_rad (rad)


def wrap(a):
    """Angles to (-pi, pi], as core/units.hpp WrapPi: exact inside, one turn off exact."""
    a = np.asarray(a, dtype=float)
    w = np.where(a > 0.0, a - 2.0 * math.pi, a + 2.0 * math.pi)
    r = np.remainder(a + math.pi, 2.0 * math.pi) - math.pi
    r = np.where(r <= -math.pi, r + 2.0 * math.pi, r)
    return np.where((a > -math.pi) & (a <= math.pi), a, np.where((w > -math.pi) & (w <= math.pi), w, r))


def penalty(theta, hfov):
    """G of eq:Gx, theta wrapped first."""
    t = wrap(theta)
    half = 0.5 * hfov
    return np.where(np.abs(t) <= half, 0.0, t * t - half * half)


class AsaaCost:
    def __init__(self):
        self.last_hinge = None  # xi_{t-1} on the servo: the hinge angle planned last (rad)

    def plan(self, obs):
        values = (obs["sud_values"] - obs["sud_l_min"]) / (obs["sud_l_max"] - obs["sud_l_min"])
        n = len(values)

        def U(yaw):  # the SUD direction nearest yaw (directions i 2 pi / n)
            a = yaw - 2.0 * math.pi * np.floor(yaw / (2.0 * math.pi))  # [0, 2 pi]
            i = np.floor(a / (2.0 * math.pi / n) + 0.5).astype(int) % n
            return values[i]

        # the candidates S in the actuator's coordinate, and xi_{t-1} there
        if obs["actuator"] == "servo":  # the cable case: hinge angles -pi - delta .. pi + delta
            xi = -math.pi - DELTA + DELTA * np.arange(int(round(2.0 * math.pi / DELTA)) + 3)
            yaw = obs["body_yaw_W"] + xi
            last = obs["hinge_rad"] if self.last_hinge is None else self.last_hinge
        else:  # free rotation: world yaws xi_0 - pi .. xi_0 + pi - delta, xi_0 the body's yaw
            xi0 = obs["body_yaw_W"]
            xi = xi0 - math.pi + DELTA * np.arange(int(round(2.0 * math.pi / DELTA)))
            yaw = xi
            last = xi0 + wrap(obs["last_target_yaw_W"] - xi0)  # unwrapped next to xi_0
        hfov = obs["hfov_rad"]
        cost = np.zeros(len(xi))  # the terms added in the C++ planner's order
        if obs["has_goal"]:
            to_goal = obs["goal_W"][:2] - obs["p_W"][:2]
            d_g = math.atan2(to_goal[1], to_goal[0])
            cost += LAMBDA[0] * (1.0 - U(d_g)) * penalty(yaw - d_g, hfov)         # eq:f1
        v_h = obs["v_W"][:2]
        if v_h @ v_h > 0.0:
            d_v = math.atan2(v_h[1], v_h[0])
            cost += LAMBDA[1] * (v_h @ v_h) * (1.0 - U(d_v)) * penalty(yaw - d_v, hfov)  # eq:f2
        tracks = obs["tracks"]
        p_o = tracks["p_W"][:, :2] - obs["p_W"][:2]
        v_o = tracks["v_W"][:, :2] - obs["v_W"][:2]
        for p, v in zip(p_o, v_o):
            w = LAMBDA[2] * BETA * np.linalg.norm(v) / max(np.linalg.norm(p), 1e-3)
            cost += w * penalty(yaw - math.atan2(p[1], p[0]), hfov)              # eq:f3
        cost += LAMBDA[3] * U(yaw)                                               # eq:f4
        cost += LAMBDA[4] * (xi - last) * (xi - last)                            # eq:f5
        best = int(np.argmin(cost))  # the first minimum
        self.last_hinge = xi[best]
        return float(wrap(yaw[best]))
