#pragma once
// The task's view of an episode (goal, progress, the collisions of this
// step), which the episode runner updates every physics step and passes to
// its observers: the video, the trace, tests. Here in sim/ so that the
// observers need nothing from scenarios/.

#include <vector>

#include <Eigen/Core>

namespace asaa::sim {

struct TaskState {
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  int goal_changes = 0;
  bool done = false;
  bool collision_now = false;  // a collision began in this step
  bool crash_now = false;      // a crash began in this step
  // first contact of each collision encounter so far, in collisions.csv's
  // order (s); an encounter shows up here up to event_window_s after it began
  std::vector<double> encounter_t_s;
};

}  // namespace asaa::sim
