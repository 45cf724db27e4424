#pragma once
// The overlay state of one moment (sim/video/overlay.hpp) captured from the
// closed loop: the robot's truth pose and camera, the planner's candidates
// and chosen primitive, the tracker's predictions, the SUD, the depth inset
// and the event counters, with what the recorder keeps from step to step
// (OverlayHistory). Capturing only reads the loop's state.

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/messages.hpp"
#include "sim/meters/task_state.hpp"
#include "sim/video/overlay.hpp"

namespace asaa::sim {

class ClosedLoop;

/// What the overlays show beyond one step's state, kept from step to step.
struct OverlayHistory {
  int collisions = 0, crashes = 0;
  double last_collision_s = -1e9, last_crash_s = -1e9;  // sim times of the last ones (s)
  std::deque<std::pair<double, Eigen::Vector3d>> trail;  // (t (s), p_WB (m)), the last kTrailS
  std::vector<float> last_depth;                         // the newest depth image the robot got (m)
  int last_depth_w = 0, last_depth_h = 0;                // its size (px), 0: none yet
  std::vector<core::BoundingBox> last_boxes;             // the newest detections

  /// Per-step bookkeeping after a physics step: events, the newest depth
  /// image and boxes, and a trail point when the trail is empty or trail_due.
  void Update(const ClosedLoop& loop, const TaskState& task, bool trail_due);
};

/// The state the overlays draw at the loop's time.
[[nodiscard]] OverlayState CaptureOverlay(const ClosedLoop& loop, const TaskState& task,
                                          const OverlayHistory& history);

}  // namespace asaa::sim
