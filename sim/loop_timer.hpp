#pragma once
// sim::LoopTimer: the closed loop's CPU split per module, from its own
// timers (`asaa bench`). Marks at the boundaries between pieces of work give
// the steady-clock time since the previous mark to one module, so the
// modules partition the timed span exactly. The thread's CPU time (a system
// call, ~1 us) is read only at the coarse boundaries (MarkCpu: around
// rendering, noise, map, tracker and planner calls, ~200 per sim second):
// each stretch between two CPU reads gets its CPU time shared among the
// modules marked in it in proportion to their steady-clock time. So a coarse
// module gets exactly its CPU time, preemption on a shared machine included
// not, and only the per-step modules (physics, collisions, pedestrians,
// other) share a stretch's CPU time by their wall time.
// Reads clocks only: no simulated number depends on it. Off (every call
// returns at once) until Start().

#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>

namespace asaa::sim {

enum class LoopModule {
  kMap,          // robot: recentre, insert the depth image, distance field
  kRender,       // OSMesa depth (and instance id) pass and its read-back
  kNoise,        // the stereo depth model (or the ideal/sgbm modes)
  kTracker,      // robot: lifting detections and the tracker update
  kGaze,         // robot: SUD update and gaze planning
  kPlanner,      // robot: motion primitives and their checks
  kPhysics,      // ODE: rotor lag and forces, integration
  kCollisions,   // Bullet: poses, contacts, clearances; the encounter meter
  kPedestrians,  // the social-force crowd
  kOther,        // everything else: control, servo, other sensors, the task, the detector
};
inline constexpr int kLoopModules = 10;

/// The module's name in `asaa bench` tables and JSON.
inline const char* LoopModuleName(LoopModule m) {
  static const char* const kNames[kLoopModules] = {"map",     "render",  "noise",      "tracker",
                                                   "gaze",    "planner", "physics",    "collisions",
                                                   "pedestrians", "other"};
  return kNames[static_cast<int>(m)];
}

/// The split of one timed span.
struct LoopCpu {
  double cpu_s = 0.0;   // the thread's CPU time over the span (s)
  double wall_s = 0.0;  // the span's steady-clock time (s)
  std::array<double, kLoopModules> module_cpu_s{};  // each module's share of cpu_s (s); sums to cpu_s
};

class LoopTimer {
 public:
  using Clock = std::chrono::steady_clock;

  /// Begins (or restarts) the span.
  void Start() {
    on_ = true;
    cpu_s_.fill(0.0);
    stretch_ns_.fill(0);
    cpu0_s_ = cpu_last_s_ = ThreadCpuSeconds();
    last_ = t0_ = Clock::now();
  }
  /// The time since the last mark (or Start) was m's work.
  void Mark(LoopModule m) {
    if (!on_) return;
    const Clock::time_point now = Clock::now();
    stretch_ns_[static_cast<size_t>(m)] += std::chrono::duration_cast<std::chrono::nanoseconds>(now - last_).count();
    last_ = now;
  }
  /// The same, and the CPU time since the last CPU read is shared out over
  /// the stretch's marks (call it at the ends of coarse work).
  void MarkCpu(LoopModule m) {
    if (!on_) return;
    Mark(m);
    const double cpu = ThreadCpuSeconds();
    std::int64_t total = 0;
    for (std::int64_t ns : stretch_ns_) total += ns;
    const double d = cpu - cpu_last_s_;
    for (size_t i = 0; i < stretch_ns_.size(); ++i) {
      if (total > 0) cpu_s_[i] += d * static_cast<double>(stretch_ns_[i]) / static_cast<double>(total);
      stretch_ns_[i] = 0;
    }
    if (total == 0) cpu_s_[static_cast<size_t>(m)] += d;
    cpu_last_s_ = cpu;
  }
  /// Moves `us` of the open stretch's time marked as `from` to `to` (a
  /// nested steady-clock timer's reading, e.g. core::ModuleTimings), at most
  /// all of it; call it before MarkCpu closes the stretch.
  void Move(LoopModule from, LoopModule to, double us) {
    if (!on_ || !(us > 0.0)) return;
    std::int64_t& a = stretch_ns_[static_cast<size_t>(from)];
    const std::int64_t ns = std::min<std::int64_t>(a, static_cast<std::int64_t>(us * 1e3));
    a -= ns;
    stretch_ns_[static_cast<size_t>(to)] += ns;
  }
  /// Ends the span (the time since the last mark goes to other).
  LoopCpu Stop() {
    LoopCpu r;
    if (!on_) return r;
    MarkCpu(LoopModule::kOther);
    on_ = false;
    r.cpu_s = cpu_last_s_ - cpu0_s_;
    r.wall_s = std::chrono::duration<double>(last_ - t0_).count();
    r.module_cpu_s = cpu_s_;
    return r;
  }
  [[nodiscard]] bool On() const { return on_; }

 private:
  static double ThreadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }

  bool on_ = false;
  std::array<double, kLoopModules> cpu_s_{};             // per module, stretches closed so far (s)
  std::array<std::int64_t, kLoopModules> stretch_ns_{};  // per module, the open stretch (steady-clock ns)
  Clock::time_point t0_, last_;
  double cpu0_s_ = 0.0, cpu_last_s_ = 0.0;
};

}  // namespace asaa::sim
