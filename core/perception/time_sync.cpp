#include "core/perception/time_sync.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asaa::core {

const char* ToString(SyncStatus s) {
  switch (s) {
    case SyncStatus::kOk: return "ok";
    case SyncStatus::kEmpty: return "empty";
    case SyncStatus::kTooOld: return "too_old";
    case SyncStatus::kNotYetArrived: return "not_yet_arrived";
  }
  return "unknown";
}

TimeSync::TimeSync(const TimeSyncParams& params, double image_delay_s)
    : params_(params), image_delay_s_(image_delay_s) {
  if (!(params_.window_s > 0.0)) throw std::invalid_argument("time_sync.window_s must be > 0");
  if (params_.max_samples < 2) throw std::invalid_argument("time_sync.max_samples must be >= 2");
}

namespace {

// insert keeping ascending stamps (out-of-order arrivals are rare), then trim
template <typename T>
void Push(std::deque<T>* q, const T& s, const TimeSyncParams& p) {
  if (q->empty() || s.stamp_s >= q->back().stamp_s) {
    q->push_back(s);
  } else {
    auto it = std::upper_bound(q->begin(), q->end(), s.stamp_s,
                               [](double t, const T& e) { return t < e.stamp_s; });
    q->insert(it, s);
  }
  const double oldest_kept = q->back().stamp_s - p.window_s;
  while (q->size() > 1 && (q->front().stamp_s < oldest_kept || q->size() > static_cast<std::size_t>(p.max_samples)))
    q->pop_front();
}

// locate t in q: *lo, *hi are the samples around it (equal when t hits one exactly)
template <typename T>
SyncStatus Bracket(const std::deque<T>& q, double t, std::size_t* lo, std::size_t* hi) {
  if (q.empty()) return SyncStatus::kEmpty;
  if (t > q.back().stamp_s) return SyncStatus::kNotYetArrived;
  if (t < q.front().stamp_s) return SyncStatus::kTooOld;
  // first element with stamp >= t (the paper's "red element")
  auto it = std::lower_bound(q.begin(), q.end(), t,
                             [](const T& e, double v) { return e.stamp_s < v; });
  *hi = static_cast<std::size_t>(it - q.begin());
  *lo = (it->stamp_s == t || *hi == 0) ? *hi : *hi - 1;
  return SyncStatus::kOk;
}

// weight of hi in [0, 1], or the nearest as 0/1 when not interpolating
double Weight(double t0, double t1, double t, bool interpolate) {
  if (t1 <= t0) return 0.0;
  const double w = (t - t0) / (t1 - t0);
  if (interpolate) return w;
  return w > 0.5 ? 1.0 : 0.0;  // ties go to the older sample
}

}  // namespace

void TimeSync::AddPose(const PoseStamped& pose) { Push(&poses_, pose, params_); }
void TimeSync::AddHeadAngle(const HeadAngleStamped& angle) { Push(&angles_, angle, params_); }

SyncedState TimeSync::Query(double image_stamp_s) const {
  return QueryCorrected(image_stamp_s - image_delay_s_);
}

SyncedState TimeSync::QueryCorrected(double t) const {
  SyncedState out;
  out.t_corrected_s = t;
  std::size_t p0 = 0, p1 = 0, a0 = 0, a1 = 0;
  const SyncStatus sp = Bracket(poses_, t, &p0, &p1);
  const SyncStatus sa = Bracket(angles_, t, &a0, &a1);
  // report the first problem: empty, then not yet arrived, then too old
  for (SyncStatus s : {SyncStatus::kEmpty, SyncStatus::kNotYetArrived, SyncStatus::kTooOld}) {
    if (sp == s || sa == s) {
      out.status = s;
      return out;
    }
  }
  out.status = SyncStatus::kOk;

  // pose: linear for position, velocity and rates, slerp for orientation
  const PoseStamped& A = poses_[p0];
  const PoseStamped& B = poses_[p1];
  const double w = Weight(A.stamp_s, B.stamp_s, t, params_.interpolate);
  out.pose.stamp_s = t;
  out.pose.p_WB = (1.0 - w) * A.p_WB + w * B.p_WB;
  out.pose.v_WB = (1.0 - w) * A.v_WB + w * B.v_WB;
  out.pose.w_B = (1.0 - w) * A.w_B + w * B.w_B;
  out.pose.q_WB = A.q_WB.slerp(w, B.q_WB).normalized();

  // head angle: linear (hinge angles are not wrapped, so no wrap handling)
  const HeadAngleStamped& H0 = angles_[a0];
  const HeadAngleStamped& H1 = angles_[a1];
  const double wa = Weight(H0.stamp_s, H1.stamp_s, t, params_.interpolate);
  out.head_angle_rad = (1.0 - wa) * H0.angle_rad + wa * H1.angle_rad;
  return out;
}

}  // namespace asaa::core
