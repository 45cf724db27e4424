#pragma once
// One episode of a scenario: load the files, fly the closed loop under the
// task's logic (street: reach the end; arena: the goal escapes when
// approached), and measure it.

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenarios/scenario_config.hpp"
#include "sim/loop.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/config/world_config.hpp"
#include "sim/meters/task_state.hpp"

namespace asaa::scenarios {

/// A scenario file with its world, both fully resolved.
struct LoadedScenario {
  std::string path;
  ScenarioConfig config;
  sim::WorldConfig world;
  std::string resolved_yaml;  // dump of both, for the config hash
};

/// Loads a scenario file and the world it names. `sets` are `key.path=value`
/// overrides; those starting with `world.` apply to the world file. A run's
/// config.yaml (the resolved scenario, a `---` line, the resolved world) loads
/// as well, world included, so it flies the same run again.
LoadedScenario LoadScenario(const std::string& path, const std::vector<std::string>& sets = {});
/// LoadScenario, then SetParadigm(paradigm) unless it is empty. A run of a
/// policy of the user's (a set of policy.*) is checked with its own paradigm
/// name from the start, so the file's built-in paradigm does not refuse it.
LoadedScenario LoadScenarioAs(const std::string& path, const std::string& paradigm,
                              const std::vector<std::string>& sets);

/// Flies `paradigm` instead of the file's; the resolved configuration (and so
/// config.yaml and config_hash) says so. Throws std::invalid_argument on a bad name.
/// Sets the paradigm (and, for a run of a policy of the user's, the policy);
/// throws std::invalid_argument naming the key for a bad combination.
void SetParadigm(LoadedScenario* scenario, const std::string& paradigm,
                 const core::PolicyParams* policy = nullptr);

/// The one resolve step: the loop's setup from a loaded scenario (the
/// robot's calibration from `calibration:`, each null value its truth; the
/// driver's intrinsics; the modules' keys as loaded).
sim::LoopSetup LoopSetupOf(const LoadedScenario& scenario, std::uint64_t seed);

/// The task's view of the episode, passed to observers (sim/meters/task_state.hpp).
using TaskState = sim::TaskState;

/// Seeds are integers in [0, kMaxSeed], in `run --seed` and in experiment files.
inline constexpr int kMaxSeed = 2147483647;

struct EpisodeOptions {
  std::string paradigm;         // empty: the scenario file's
  std::uint64_t seed = 1;
  double duration_s = 0.0;      // > 0: stop after this much sim time (smoke tests)
  /// Called after every physics step (videos); may be empty.
  std::function<void(const sim::ClosedLoop&, const TaskState&)> observer;
  /// When set, the loop's CPU split per module (core/module_timer.hpp) over the
  /// steps is measured and written here (`asaa bench`); timing changes no result.
  core::ModuleCpu* loop_cpu = nullptr;
};

/// One episode, stepped: the loop, its meters and the task. RunEpisode is
/// Step until done, then Finish; the Python package steps it.
class Episode {
 public:
  Episode(const LoadedScenario& scenario, const EpisodeOptions& options);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;
  /// Flies up to `seconds` more of sim time; true once the episode is over
  /// (goal, goal changes, timeout or duration, failure). A gaze policy that
  /// fails ends it with status "failed" and its reason.
  bool Step(double seconds);
  [[nodiscard]] bool Done() const;
  [[nodiscard]] double Time() const;
  /// The totals (status "timeout" for a street run that did not arrive); the
  /// episode is over after it. Calling it again returns the same.
  sim::RunMetrics Finish();
  [[nodiscard]] const sim::ClosedLoop& loop() const;
  /// The robot, for mission commands (Pipeline::SetGazeOverride).
  core::Pipeline& robot();
  [[nodiscard]] const TaskState& task() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Runs one episode and returns its metrics (status "failed" with a reason
/// when the state went non-finite; exceptions only for setup errors).
sim::RunMetrics RunEpisode(const LoadedScenario& scenario, const EpisodeOptions& options);

/// A new arena goal on the far side of the centre from p_W, clear of static
/// objects by goal_margin_m (the owl-and-rat escape rule).
Eigen::Vector3d SampleEscapeGoal(const TaskConfig& task, const sim::WorldConfig& world,
                                 const Eigen::Vector3d& p_W, std::mt19937_64* rng);

/// FNV-1a 64-bit hash of a text, as 16 hex digits.
std::string HashText(const std::string& text);

/// True for a policy name of the form path/to/file.py:Class.
bool IsPythonPolicy(const std::string& name);

}  // namespace asaa::scenarios
