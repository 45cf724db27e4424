#pragma once
// core::ModuleTimer: the one timer of the closed loop, its CPU split per
// module (`asaa bench`) and the mean CPU per call of the robot's modules
// (metrics.json timings_us), marked by the world, the sensors and the robot. Marks at the boundaries between pieces of work give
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

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>  // clock_gettime (POSIX, declared by the C library's time.h)
#include <cstdint>

namespace asaa::core {

/// The calling thread's CPU time (s): on a shared machine wall times grow
/// with the load, CPU times much less.
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

enum class Module {
  kMap,          // robot: recentre, insert the depth image (a call); the distance field
  kRender,       // OSMesa depth (and instance id) pass and its read-back
  kNoise,        // the stereo depth model (or the ideal/sgbm modes)
  kTracker,      // robot: lifting detections and the tracker update
  kSud,          // robot: the SUD update
  kGaze,         // robot: gaze planning (the policy) and its actuator target
  kPlanner,      // robot: motion primitives and their checks
  kControl,      // robot: the flight controller
  kPhysics,      // ODE: rotor lag and forces, integration
  kCollisions,   // Bullet: poses, contacts, clearances; the encounter meter
  kPedestrians,  // the social-force crowd
  kOther,        // everything else: servo, other sensors, the task, the detector
};
inline constexpr int kModules = 12;

/// The module's name in `asaa bench` tables and JSON and in timings_us.
inline const char* ModuleName(Module m) {
  static const char* const kNames[kModules] = {"map",     "render",  "noise",   "tracker",    "sud",         "gaze",
                                               "planner", "control", "physics", "collisions", "pedestrians", "other"};
  return kNames[static_cast<int>(m)];
}

/// The split of one timed span.
struct ModuleCpu {
  double cpu_s = 0.0;   // the thread's CPU time over the span (s)
  double wall_s = 0.0;  // the span's steady-clock time (s)
  std::array<double, kModules> module_cpu_s{};  // each module's share of cpu_s (s); sums to cpu_s
  std::array<std::int64_t, kModules> calls{};   // the marks that ended a piece of the module's work
  /// Mean CPU per call of m (us), 0 without a call.
  [[nodiscard]] double MeanUs(Module m) const {
    const auto i = static_cast<std::size_t>(m);
    return calls[i] > 0 ? 1e6 * module_cpu_s[i] / static_cast<double>(calls[i]) : 0.0;
  }
};

class ModuleTimer {
 public:
  using Clock = std::chrono::steady_clock;

  /// Begins (or restarts) the span.
  void Start() {
    on_ = true;
    cpu_s_.fill(0.0);
    calls_.fill(0);
    stretch_ns_.fill(0);
    cpu0_s_ = cpu_last_s_ = ThreadCpuSeconds();
    last_ = t0_ = Clock::now();
  }
  /// The time since the last mark (or Start) was m's work; `call`: it ended
  /// a call of m (false: it is counted with m's calls, not as one).
  void Mark(Module m, bool call = true) {
    if (!on_) return;
    if (call) ++calls_[static_cast<size_t>(m)];
    const Clock::time_point now = Clock::now();
    stretch_ns_[static_cast<size_t>(m)] += std::chrono::duration_cast<std::chrono::nanoseconds>(now - last_).count();
    last_ = now;
  }
  /// The same, and the CPU time since the last CPU read is shared out over
  /// the stretch's marks (call it at the ends of coarse work).
  void MarkCpu(Module m, bool call = true) {
    if (!on_) return;
    Mark(m, call);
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
  /// Ends the span (the time since the last mark goes to other).
  ModuleCpu Stop() {
    if (!on_) return ModuleCpu{};
    MarkCpu(Module::kOther);
    on_ = false;
    return Totals();
  }
  /// The split of the stretches closed so far (the span so far, to the last MarkCpu).
  [[nodiscard]] ModuleCpu Totals() const {
    ModuleCpu r;
    r.cpu_s = cpu_last_s_ - cpu0_s_;
    r.wall_s = std::chrono::duration<double>(last_ - t0_).count();
    r.module_cpu_s = cpu_s_;
    r.calls = calls_;
    return r;
  }
  [[nodiscard]] bool On() const { return on_; }

 private:
  bool on_ = false;
  std::array<double, kModules> cpu_s_{};             // per module, stretches closed so far (s)
  std::array<std::int64_t, kModules> stretch_ns_{};  // per module, the open stretch (steady-clock ns)
  std::array<std::int64_t, kModules> calls_{};       // per module, marks since Start
  Clock::time_point t0_, last_;
  double cpu0_s_ = 0.0, cpu_last_s_ = 0.0;
};

/// How a ModuleScope's work counts in its module's calls.
enum class ScopeCall { kCall, kPartOfCalls };

/// Marks the work before it as kOther and its own as `m` on a timer (none:
/// nothing): `cpu` reads the thread's CPU time at both ends (coarse work);
/// kPartOfCalls: the work is m's but not a call of its own (the map's distance
/// field, brought up to date for the planner, belongs to the frames' calls).
class ModuleScope {
 public:
  ModuleScope(ModuleTimer* timer, Module m, bool cpu = true, ScopeCall call = ScopeCall::kCall)
      : timer_(timer), m_(m), cpu_(cpu), call_(call == ScopeCall::kCall) {
    if (timer_ != nullptr) cpu_ ? timer_->MarkCpu(Module::kOther) : timer_->Mark(Module::kOther);
  }
  ~ModuleScope() {
    if (timer_ != nullptr) cpu_ ? timer_->MarkCpu(m_, call_) : timer_->Mark(m_, call_);
  }
  ModuleScope(const ModuleScope&) = delete;
  ModuleScope& operator=(const ModuleScope&) = delete;

 private:
  ModuleTimer* timer_;
  Module m_;
  bool cpu_;
  bool call_;
};

}  // namespace asaa::core
