#pragma once
// Time synchronisation of images with pose and head angle (paper Sec. IV-B).

#include <cstddef>
#include <deque>

#include "core/messages.hpp"
#include "core/serialize.hpp"

namespace asaa::core {

struct TimeSyncParams {
  bool interpolate = true;        // true: interpolate the two samples around T'; false: nearest
  double window_s = 3.0;          // history kept behind the newest sample (s)
  int max_samples = 1024;          // per queue (-)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("interpolate", &interpolate);
    a->Visit("window_s", &window_s, Check().Positive());
    a->Visit("max_samples", &max_samples, Check().AtLeast(2));
  }
};

enum class SyncStatus { kOk, kEmpty, kTooOld, kNotYetArrived };
const char* ToString(SyncStatus s);

struct SyncedState {
  SyncStatus status = SyncStatus::kEmpty;
  double t_corrected_s = 0.0;  // T' = T - T_delay (s)
  PoseStamped pose;            // body pose at T' (stamp_s = T')
  double head_angle_rad = 0.0; // hinge angle at T' (rad)
};

/// Two queues (poses, head angles), trimmed by time window and count; queries
/// do not pop, so late detections can still ask for old times in the window.
class TimeSync {
 public:
  /// image_delay_s: T_delay, subtracted from an image stamp (s), from the robot's calibration.
  explicit TimeSync(const TimeSyncParams& params, double image_delay_s = 0.0);
  void AddPose(const PoseStamped& pose);
  void AddHeadAngle(const HeadAngleStamped& angle);
  /// State at T' = image_stamp_s - image_delay_s.
  [[nodiscard]] SyncedState Query(double image_stamp_s) const;
  /// State at T' given directly. kNotYetArrived if T' is newer than the newest
  /// sample of either queue, kTooOld if older than the oldest, kEmpty if a queue is empty.
  [[nodiscard]] SyncedState QueryCorrected(double t_corrected_s) const;
  [[nodiscard]] std::size_t NumPoses() const { return poses_.size(); }
  [[nodiscard]] std::size_t NumHeadAngles() const { return angles_.size(); }
  [[nodiscard]] const TimeSyncParams& params() const { return params_; }

 private:
  TimeSyncParams params_;
  double image_delay_s_;  // T_delay (s)
  std::deque<PoseStamped> poses_;        // ascending stamps
  std::deque<HeadAngleStamped> angles_;  // ascending stamps
};

}  // namespace asaa::core
