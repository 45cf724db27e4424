// look_behind: a gaze policy of the user's, in C++ (docs/POLICIES.md). It
// looks at the nearest confirmed track that is closing in (negative range
// rate: a pedestrian coming at the robot, from behind as well), else along
// the planned velocity, else towards the goal, else holds the camera's yaw.
// Run it: asaa run scenarios/street.yaml --paradigm look_behind_cpp
//           --gaze-policy look_behind --actuator servo

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/gaze/gaze_policy.hpp"

namespace asaa::examples {

class LookBehind final : public core::GazePolicy {
 public:
  explicit LookBehind(const core::GazePolicyContext& /*context*/) {}

  core::GazeTarget Plan(const core::GazeObservation& obs) override {
    // the nearest track whose range shrinks
    double nearest_m = std::numeric_limits<double>::infinity();
    Eigen::Vector2d look = Eigen::Vector2d::Zero();
    for (const core::GazeTrack& t : obs.tracks) {
      const Eigen::Vector2d d = (t.p_W - obs.p_W).head<2>();
      const double range_rate = d.dot((t.v_W - obs.v_W).head<2>());  // (m^2/s), its sign is the range rate's
      if (range_rate < 0.0 && d.norm() < nearest_m) {
        nearest_m = d.norm();
        look = d;
      }
    }
    // none: the planned velocity, the goal, or where the camera looks now
    if (look.isZero() && obs.v_planned_W.head<2>().norm() > 0.1) look = obs.v_planned_W.head<2>();
    if (look.isZero() && obs.has_goal) look = (obs.goal_W - obs.p_W).head<2>();
    if (look.isZero()) return core::GazeTarget{obs.camera_yaw_W, std::nullopt};
    return core::GazeTarget{std::atan2(look.y(), look.x()), std::nullopt};
  }
  [[nodiscard]] std::string Name() const override { return "look_behind"; }
};

ASAA_REGISTER_GAZE_POLICY(look_behind, LookBehind);

}  // namespace asaa::examples
