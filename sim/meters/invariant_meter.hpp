#pragma once
// Run-time invariants: what must hold in a run whose modules all work. A
// configuration can load cleanly and still switch part of the robot off (a
// detector that answers before its image, a map that never inserts); each
// check here turns such a run into a warning in metrics.json that names the
// module, the first time it held and the keys most likely responsible
// (results/README.md, "Metrics": `warnings`). A measurement: it reads the world's truth
// and the robot's published counters, and changes neither.

#include <map>
#include <string>

#include "sim/loop.hpp"
#include "sim/meters/metrics.hpp"

namespace asaa::sim {

class InvariantMeter {
 public:
  static constexpr double kSampleHz = 10.0;        // the checks' rate
  static constexpr double kInViewS = 1.0;          // a person in view this long must give a track (s)
  static constexpr double kNoCandidateS = 5.0;     // the planner checked no candidate this long, with a goal (s)
  static constexpr int kStoppedPeriods = 10;       // a stream silent this many of its periods has stopped

  /// hfov_rad, view_range_m: a person inside this FOV and range is in view.
  InvariantMeter(const LoopRates& rates, double hfov_rad, double view_range_m);

  /// After every loop step, with the robot's true state q.
  void Sample(const ClosedLoop& loop, const QuadState& q);
  /// Adds a warning per invariant that did not hold.
  void Finish(const ClosedLoop& loop, RunMetrics* m) const;

 private:
  // a stream's last count and when it last changed
  struct Stream {
    int count = -1;
    double changed_s = 0.0;
    double period_s = 0.0;
    double stopped_at_s = -1.0;  // first time it was silent kStoppedPeriods periods
  };
  void CheckStream(Stream* s, int count, double t_s) const;

  LoopRates rates_;
  double hfov_rad_, view_range_m_;
  Ticker tick_;
  std::map<int, double> in_view_s_;  // pedestrian id -> time in view (s)
  double person_in_view_at_s_ = -1.0;  // first time a person had been in view kInViewS
  long candidates_checked_ = -1;        // the planner's count at the last change
  double no_candidate_since_s_ = 0.0;   // start of the current stretch without a checked candidate
  double no_candidate_at_s_ = -1.0;     // first time such a stretch reached kNoCandidateS
  double first_depth_s_ = -1.0;
  Stream depth_, pose_, encoder_;
};

}  // namespace asaa::sim
