#include "scenarios/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "core/hash.hpp"
#include "core/units.hpp"
#include "sim/meters/encounter_meter.hpp"
#include "sim/meters/map_quality.hpp"
#include "sim/meters/episode_meter.hpp"
#include "sim/meters/invariant_meter.hpp"
#include "sim/config/yaml_config.hpp"
#include "scenarios/revision.hpp"


namespace asaa::scenarios {
namespace {

using core::YawOf;

using ::asaa::core::kPi;


// horizontal clearance from a point to the footprint of a static object (m)
double FootprintDistance(const sim::ObjectConfig& o, const Eigen::Vector2d& p) {
  const Eigen::Vector2d c = o.position.head<2>();
  if (o.type == sim::ObjectType::kCylinder) return (p - c).norm() - o.radius;
  const double yaw = core::DegToRad(o.yaw_deg);
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-yaw) * (p - c);
  const Eigen::Vector2d q = d.cwiseAbs() - 0.5 * o.size.head<2>();
  const Eigen::Vector2d outside = q.cwiseMax(0.0);
  return outside.norm() + std::min(std::max(q.x(), q.y()), 0.0);
}

// a crash reset puts the robot at least this far from every pedestrian's
// body axis, beyond their radius: the rotor tips (0.3 m) and a margin (m)
constexpr double kResetClearanceM = 0.6;
// safe states to reset to are sampled at this rate, on the loop's schedule (Hz)
constexpr double kSafeStateHz = 4.0;

// between the scenario and the world in a resolved configuration
const std::string kWorldSeparator = "\n---\n";

// the resolved configuration: the scenario, a "---" line, the world
// the policy file's content is part of the configuration: a changed policy
// is a different one (config.yaml and config_hash record it)
std::string PolicyFileLine(const core::PolicyParams& policy) {
  if (!IsPythonPolicy(policy.name)) return "";
  const std::string file = policy.name.substr(0, policy.name.rfind(':'));
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";  // CheckCrossFields names the file
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return "# policy file: " + file + " fnv1a64 " + HashText(text) + "\n";
}

std::string ResolvedYaml(const ScenarioConfig& config, const sim::WorldConfig& world) {
  return config::DumpYaml(config) + PolicyFileLine(config.robot.policy) + kWorldSeparator.substr(1) +
         config::DumpYaml(world);
}

struct SafeState {
  double t_s;
  Eigen::Vector3d p_W;
  double yaw_rad;
};

// where a crash reset puts the robot: the newest safe state recorded before
// t_latest_s that is clear of the pedestrians where they are now (else the
// clearest one, stepped away from its nearest person: a reset inside a body
// would be thrown out by the contact spring)
SafeState ResetState(const std::deque<SafeState>& safe, double t_latest_s,
                     const std::vector<sim::PedestrianState>& peds) {
  SafeState best = safe.front();
  double best_clear = -1.0;
  const sim::PedestrianState* best_nearest = nullptr;
  for (auto it = safe.rbegin(); it != safe.rend(); ++it) {
    if (it->t_s > t_latest_s && it != safe.rend() - 1) continue;
    double clear = std::numeric_limits<double>::infinity();
    const sim::PedestrianState* nearest = nullptr;
    for (const sim::PedestrianState& p : peds) {
      const double d = (p.p_W - it->p_W.head<2>()).norm();
      clear = std::min(clear, d - p.radius_m);
      if (nearest == nullptr || d < (nearest->p_W - it->p_W.head<2>()).norm()) nearest = &p;
    }
    if (clear > best_clear) {
      best_clear = clear;
      best = *it;
      best_nearest = nearest;
    }
    if (clear > kResetClearanceM) break;
  }
  if (best_clear < kResetClearanceM && best_nearest != nullptr) {
    Eigen::Vector2d away = best.p_W.head<2>() - best_nearest->p_W;
    away = away.norm() > 1e-6 ? away.normalized() : Eigen::Vector2d::UnitX();
    best.p_W.head<2>() += (kResetClearanceM - best_clear) * away;
  }
  return best;
}

}  // namespace

bool IsPythonPolicy(const std::string& name) {
  const size_t colon = name.rfind(':');
  if (colon == std::string::npos || colon + 1 >= name.size()) return false;
  const std::string file = name.substr(0, colon);
  return file.size() > 3 && file.compare(file.size() - 3, 3, ".py") == 0;
}

std::string HashText(const std::string& text) {
  const std::uint64_t h = core::Fnv1a64(text);
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {
// "FILE:LINE:COL: " of the top-level `world:` value in a scenario file
// ("FILE: " when it is not written there, e.g. set by --set)
std::string WorldKeyPrefix(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind("world:", 0) != 0) continue;
    const size_t col = line.find_first_not_of(' ', 6);
    return path + ":" + std::to_string(n) + ":" + std::to_string(col == std::string::npos ? 7 : col + 1) + ": ";
  }
  return path + ": ";
}
}  // namespace

namespace {
// a start or first goal the robot cannot hover at: inside (or touching, within
// planner.robot_radius_m) a static object, outside the world's bounds, or at
// or below the ground; refused at its key
void CheckTaskPlaces(const ScenarioConfig& c, const sim::WorldConfig& world, const config::YamlTree& tree) {
  const double reach = c.robot.planner.robot_radius_m;
  const std::pair<std::string, Eigen::Vector3d> places[] = {{"task.start_W", c.task.start_W},
                                                            {"task.goal_W", c.task.goal_W}};
  for (const auto& place : places) {
    const std::string& key = place.first;
    const Eigen::Vector3d& p_W = place.second;
    auto fail = [&](const std::string& why) {
      char at[96];
      std::snprintf(at, sizeof(at), "[%g, %g, %g]", p_W.x(), p_W.y(), p_W.z());
      throw config::ConfigError(config::KeyLocation(tree, key) + key + ": " + at + " " + why);
    };
    if (p_W.x() < world.bounds.min.x() || p_W.x() > world.bounds.max.x() || p_W.y() < world.bounds.min.y() ||
        p_W.y() > world.bounds.max.y()) {
      char b[128];
      std::snprintf(b, sizeof(b), "is outside the world's bounds [%g, %g] x [%g, %g] (world \"%s\")",
                    world.bounds.min.x(), world.bounds.max.x(), world.bounds.min.y(), world.bounds.max.y(),
                    world.name.c_str());
      fail(b);
    }
    if (p_W.z() <= reach) fail("is within planner.robot_radius_m of the ground; expected a height above it");
    const double d = sim::StaticSignedDistance(world, p_W, false);
    if (d < reach) {
      // name the object it is in or touches
      std::string name = "an object";
      for (const sim::ObjectConfig& o : world.objects) {
        sim::WorldConfig one;
        one.objects = {o};
        if (sim::StaticSignedDistance(one, p_W, false) < reach) {
          name = "\"" + o.name + "\"";
          break;
        }
      }
      char why[160];
      std::snprintf(why, sizeof(why), "is %s %s (%.2f m from its surface; the robot's radius, planner.robot_radius_m, is %.2f m)",
                    d < 0.0 ? "inside" : "touching", name.c_str(), std::abs(d), reach);
      fail(why);
    }
  }
}

// rules that span sections of the scenario: each a combination that switches
// a module off (found by the property sweep, tests/integration/property_sweep_test.cpp)
// the paradigm, or a run of a policy of the user's with a name of its own
template <typename Fail>
void CheckGazePolicy(const core::PipelineParams& r, const Fail& fail) {
  const std::vector<std::string>& builtin = core::ParadigmNames();
  const bool is_builtin = std::find(builtin.begin(), builtin.end(), r.paradigm) != builtin.end();
  std::string valid;
  for (const std::string& n : builtin) valid += (valid.empty() ? "" : ", ") + n;
  if (r.policy.name.empty()) {
    if (!is_builtin)
      fail("paradigm", "expected one of " + valid + ", got \"" + r.paradigm +
                           "\" (a run of a gaze policy of your own sets policy.name and policy.actuator)");
    if (!r.policy.actuator.empty()) fail("policy.actuator", "set without policy.name: it names the policy's actuator");
    return;
  }
  if (is_builtin)
    fail("paradigm", "\"" + r.paradigm + "\" is a built-in paradigm; a run of policy.name \"" + r.policy.name +
                         "\" needs a name of its own");
  const bool name_ok = !r.paradigm.empty() && std::all_of(r.paradigm.begin(), r.paradigm.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
  });
  if (!name_ok)
    fail("paradigm", "expected a name of letters, digits, '_' and '-' for the run of policy.name, got \"" +
                         r.paradigm + "\"");
  if (r.policy.actuator.empty()) fail("policy.actuator", "expected servo or body_yaw: the actuator the policy turns");
  if (IsPythonPolicy(r.policy.name)) {
    const std::string file = r.policy.name.substr(0, r.policy.name.rfind(':'));
    if (!std::filesystem::is_regular_file(file))
      fail("policy.name", "cannot open the Python file \"" + file +
                              "\" (a relative path is taken from the working directory, " +
                              std::filesystem::current_path().string() + ")");
  } else if (!core::IsGazePolicy(r.policy.name)) {
    std::string names;
    for (const std::string& n : core::GazePolicyNames()) names += (names.empty() ? "" : ", ") + n;
    fail("policy.name", "unknown gaze policy \"" + r.policy.name + "\" (registered: " + names +
                            "; or a Python file as path/to/file.py:Class)");
  }
}

void CheckCrossFields(const ScenarioConfig& c, const config::YamlTree& tree) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw config::ConfigError(config::KeyLocation(tree, key) + key + ": " + why);
  };
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%g", v);
    return std::string(b);
  };
  const core::PipelineParams& r = c.robot;
  const core::RobotCalibration calibration = RobotCalibrationOf(c);
  CheckGazePolicy(r, fail);
  const double range = calibration.depth_range_m;
  if (r.lifting.min_depth_m >= range)
    fail("lifting.min_depth_m", "expected below the robot's depth range (" + num(range) +
                                    " m: calibration.depth_range_m, null: stereo.max_depth_m), got " +
                                    num(r.lifting.min_depth_m) + ": no detection could be lifted");
  // (a robot that plans unseen space as free may fly blind: an ablation, tests/integration/honesty_test.cpp)
  if (r.planner.unknown_space == core::UnknownSpace::kReject && c.sensors.stereo.max_depth_m < r.planner.l_vis_m)
    fail("stereo.max_depth_m", "expected at least planner.l_vis_m (" + num(r.planner.l_vis_m) + " m), got " +
                                   num(c.sensors.stereo.max_depth_m) +
                                   ": the robot could not see the end points of its own candidates (it plans "
                                   "never-seen space as occupied: planner.unknown_space)");
  if (c.calibration.depth_range_m && range < r.planner.l_vis_m)
    fail("calibration.depth_range_m", "expected at least planner.l_vis_m (" + num(r.planner.l_vis_m) + " m), got " +
                                          num(range) + ": the robot would lift no detection beyond it");
  if (r.map.resolution_m > r.planner.d_min_static_m)
    fail("map.resolution_m", "expected at most planner.d_min_static_m (" + num(r.planner.d_min_static_m) +
                                 " m), got " + num(r.map.resolution_m) + ": the static check could not resolve D_min");
  // the tracker: a tentative track must live to its next detection, and
  // confirm before the tracker would drop a track it stopped seeing
  const double period = 1.0 / c.rates.detector_hz;
  if (r.tracker.confirm_hits >= 2 && period > r.tracker.tentative_timeout_s)
    fail("rates.detector_hz", "expected a detector period (1 / " + num(c.rates.detector_hz) + " = " + num(period) +
                                  " s) at most tracker.tentative_timeout_s (" + num(r.tracker.tentative_timeout_s) +
                                  " s): no tentative track would live to its second detection");
  if ((r.tracker.confirm_hits - 1) * period > r.tracker.predict_timeout_s)
    fail("tracker.confirm_hits", "expected at most " +
                                     std::to_string(1 + static_cast<int>(r.tracker.predict_timeout_s / period)) +
                                     " (confirming at the detector's rate, " + num(c.rates.detector_hz) +
                                     " Hz, within tracker.predict_timeout_s, " + num(r.tracker.predict_timeout_s) +
                                     " s), got " + std::to_string(r.tracker.confirm_hits));
  // the robot keeps its last 32 depth images for late detections
  const double kept_s = 32.0 / c.rates.camera_hz;
  if (c.rates.detector_latency_s > kept_s)
    fail("rates.detector_latency_s", "expected at most " + num(kept_s) +
                                         " s (the robot keeps the last 32 depth images for late detections, 32 / "
                                         "rates.camera_hz), got " + num(c.rates.detector_latency_s));
  if (c.sensors.detector.min_visible_px > c.sensors.camera.width * c.sensors.camera.height)
    fail("detector.min_visible_px", "expected at most the image's " +
                                        std::to_string(c.sensors.camera.width * c.sensors.camera.height) +
                                        " pixels (camera.width x camera.height), got " +
                                        std::to_string(c.sensors.detector.min_visible_px));
  // the time sync must reach back to the capture time of an image
  const double reach = calibration.image_delay_s + 2.0 / c.rates.pose_hz + c.sensors.pose.delay_s;
  if (r.use_time_sync && r.time_sync.window_s < reach)
    fail("time_sync.window_s", "expected at least " + num(reach) +
                                   " s (calibration.image_delay_s + pose.delay_s + two pose periods), got " +
                                   num(r.time_sync.window_s) + ": no image could be synced");
  const int samples = static_cast<int>(std::ceil(reach * std::max(c.rates.pose_hz, c.rates.encoder_hz))) + 2;
  if (r.use_time_sync && r.time_sync.max_samples < samples)
    fail("time_sync.max_samples", "expected at least " + std::to_string(samples) +
                                      " (the samples of the sync reach, " + num(reach) + " s, at the pose or "
                                      "encoder rate), got " + std::to_string(r.time_sync.max_samples) +
                                      ": no image could be synced");
  // the robot must be able to hover: thrust_max_fraction of the four rotors' thrust above its weight
  const double thrust_max_N = 4.0 * c.vehicle.k_thrust * c.vehicle.omega_max_rad_s * c.vehicle.omega_max_rad_s;
  const double weight_N = c.vehicle.mass_kg * c.physics.gravity_mps2;
  if (r.control.thrust_max_fraction * thrust_max_N <= 1.1 * weight_N)
    fail("control.thrust_max_fraction",
         "expected above " + num(1.1 * weight_N / thrust_max_N) + " (1.1 x the weight, " + num(weight_N) +
             " N, over the rotors' " + num(thrust_max_N) + " N at vehicle.omega_max_rad_s), got " +
             num(r.control.thrust_max_fraction) + ": the robot could not hover");
  // ... nor be a vehicle the motor model and the controller cannot fly (k_thrust 30 flew 22,000 km in 3 s)
  if (thrust_max_N > 10.0 * weight_N)
    fail("vehicle.k_thrust", "expected a thrust to weight at vehicle.omega_max_rad_s of at most 10 (the iris: 1.6), got " +
                                 num(thrust_max_N / weight_N));
}

// the gaze cost form's choices written into its null per-term keys
void ResolveForms(const std::string& path, ScenarioConfig* c) {
  try {
    core::ResolveCostForm(&c->robot.gaze, &c->robot.sud);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(path + ": " + e.what());
  }
}
}  // namespace

sim::LoopSetup LoopSetupOf(const LoadedScenario& scenario, std::uint64_t seed) {
  const ScenarioConfig& cfg = scenario.config;
  sim::LoopSetup setup;
  setup.world = scenario.world;
  setup.rates = cfg.rates;
  setup.physics = cfg.physics;
  setup.sensors = cfg.sensors;
  setup.vehicle = cfg.vehicle;
  setup.robot = cfg.robot;
  setup.calibration = RobotCalibrationOf(cfg);
  setup.camera_info_fov_deg = CameraInfoFovDeg(cfg);
  setup.seed = seed;
  return setup;
}

LoadedScenario LoadScenario(const std::string& path, const std::vector<std::string>& sets) {
  std::vector<std::string> scenario_sets, world_sets;
  for (const std::string& s : sets) {
    if (s.rfind("world.", 0) == 0) {
      world_sets.push_back(s);
    } else {
      scenario_sets.push_back(s);
    }
  }
  LoadedScenario out;
  out.path = path;
  // a run's config.yaml holds the scenario, a "---" line and the world it flew
  const std::string text = config::ReadConfigFile(path);
  const size_t sep = text.rfind(kWorldSeparator + "name:");
  if (sep != std::string::npos) {
    const std::string head = text.substr(0, sep + 1);
    // the world document keeps its line numbers in messages
    const std::string world_text =
        std::string(static_cast<size_t>(std::count(head.begin(), head.end(), '\n')) + 1, '\n') +
        text.substr(sep + kWorldSeparator.size());
    out.config = config::LoadYamlString<ScenarioConfig>(head, path, scenario_sets);
    ResolveForms(path, &out.config);
    out.world = config::LoadYamlString<sim::WorldConfig>(world_text, path, world_sets, "world.");
    {
      config::YamlTree tree = config::YamlTree::FromString(head, path);
      tree.ApplySets(scenario_sets);
      CheckTaskPlaces(out.config, out.world, tree);
      CheckCrossFields(out.config, tree);
    }
    out.resolved_yaml = ResolvedYaml(out.config, out.world);
    return out;
  }
  out.config = config::LoadYamlFile<ScenarioConfig>(path, scenario_sets);
  ResolveForms(path, &out.config);
  if (!std::filesystem::exists(out.config.world))
    throw config::ConfigError(WorldKeyPrefix(path) + "world: cannot open file \"" + out.config.world +
                              "\" (a relative path is taken from the working directory, " +
                              std::filesystem::current_path().string() + ")");
  out.world = config::LoadYamlFile<sim::WorldConfig>(out.config.world, world_sets, "world.");
  {
    config::YamlTree tree = config::YamlTree::FromFile(path);
    tree.ApplySets(scenario_sets);
    CheckTaskPlaces(out.config, out.world, tree);
    CheckCrossFields(out.config, tree);
  }
  out.resolved_yaml = ResolvedYaml(out.config, out.world);
  return out;
}

LoadedScenario LoadScenarioAs(const std::string& path, const std::string& paradigm,
                              const std::vector<std::string>& sets) {
  std::vector<std::string> all = sets;
  const bool policy_set = std::any_of(all.begin(), all.end(),
                                      [](const std::string& kv) { return kv.rfind("policy.", 0) == 0; });
  if (policy_set && !paradigm.empty()) all.insert(all.begin(), "paradigm=" + paradigm);
  LoadedScenario sc = LoadScenario(path, all);
  if (!paradigm.empty()) SetParadigm(&sc, paradigm);
  return sc;
}

void SetParadigm(LoadedScenario* scenario, const std::string& paradigm, const core::PolicyParams* policy) {
  core::PipelineParams r = scenario->config.robot;
  r.paradigm = paradigm;
  if (policy != nullptr) r.policy = *policy;
  CheckGazePolicy(r, [](const std::string& key, const std::string& why) {
    throw std::invalid_argument(key + ": " + why);
  });
  scenario->config.robot = r;
  scenario->resolved_yaml = ResolvedYaml(scenario->config, scenario->world);
}

Eigen::Vector3d SampleEscapeGoal(const TaskConfig& task, const sim::WorldConfig& world,
                                 const Eigen::Vector3d& p_W, std::mt19937_64* rng) {
  const Eigen::Vector2d c = task.arena_centre_W;
  const Eigen::Vector2d away = p_W.head<2>() - c;
  const double half = task.arena_half_size_m - task.goal_margin_m;
  std::uniform_real_distribution<double> coord(-half, half);
  for (int attempt = 0; attempt < 2000; ++attempt) {
    // drawn in a fixed order (y, then x: what GCC's right-to-left argument
    // order gave), so every compiler flies the same goals
    const double dy = coord(*rng);
    const double dx = coord(*rng);
    const Eigen::Vector2d g = c + Eigen::Vector2d(dx, dy);
    if ((g - c).norm() < task.goal_min_radius_m) continue;
    if ((g - c).dot(away) >= 0.0) continue;  // the other side of the arena
    bool clear = true;
    for (const sim::ObjectConfig& o : world.objects) {
      if (FootprintDistance(o, g) < task.goal_margin_m) { clear = false; break; }
    }
    if (clear) return {g.x(), g.y(), task.goal_W.z()};
  }
  // no free sample (a crowded arena): mirror through the centre
  const Eigen::Vector2d g = c - away;
  return {g.x(), g.y(), task.goal_W.z()};
}

// One episode's state between steps: the loop, the meters, the task.
struct Episode::State {
  State(const LoadedScenario& sc, const EpisodeOptions& o)
      : scenario(sc),
        options(o),
        wall0(std::chrono::steady_clock::now()),
        loop(Setup(sc, o)),
        safe_tick(kSafeStateHz, sc.config.rates.physics_hz, "safe-state sampling"),
        hfov(loop.sensors().Intrinsics().HorizontalFov()),
        encounters(sc.world, hfov, sc.config.sensors.stereo.max_depth_m),
        meter(sc.config.rates, hfov, sc.config.sensors.stereo.max_depth_m, sc.config.task.start_W),
        invariants(sc.config.rates, hfov, sc.config.sensors.detector.max_range_m),
        goal_rng(o.seed * 0xD1B54A32D192ED03ULL + 7) {}

  static sim::LoopSetup Setup(const LoadedScenario& scenario, const EpisodeOptions& options) {
    sim::LoopSetup setup = LoopSetupOf(scenario, options.seed);
    if (!options.paradigm.empty()) setup.robot.paradigm = options.paradigm;
    CheckGazePolicy(setup.robot, [](const std::string& key, const std::string& why) {
      throw std::invalid_argument(key + ": " + why);
    });
    return setup;
  }

  const LoadedScenario& scenario;
  EpisodeOptions options;
  std::chrono::steady_clock::time_point wall0;
  sim::ClosedLoop loop;
  sim::Ticker safe_tick;
  double hfov;
  sim::EncounterMeter encounters;
  sim::EpisodeMeter meter;
  sim::InvariantMeter invariants;
  std::mt19937_64 goal_rng;
  sim::RunMetrics m;
  TaskState ts;
  std::deque<SafeState> safe;
  bool reached = false;
  bool stopped = false;   // the loop ended: done, failed, or past its end time
  bool finished = false;  // Finish has written the totals
  double end_s = 0.0;
};

Episode::Episode(const LoadedScenario& scenario, const EpisodeOptions& options)
    : s_(std::make_unique<State>(scenario, options)) {
  State& e = *s_;
  const ScenarioConfig& cfg = scenario.config;
  const TaskConfig& task = cfg.task;
  e.m.scenario = NameOf(task.type);
  e.m.paradigm = e.loop.setup().robot.paradigm;
  e.m.seed = options.seed;
  e.m.version = GitRevision();
  e.m.config_hash = HashText(scenario.resolved_yaml);

  const double start_yaw = core::DegToRad(task.start_yaw_deg);
  e.loop.ResetRobot(task.start_W, start_yaw);
  e.ts.goal_W = task.goal_W;
  e.loop.robot().SetGoal(e.ts.goal_W);
  e.end_s = options.duration_s > 0.0 ? std::min(options.duration_s, task.timeout_s) : task.timeout_s;
  e.safe.push_back({0.0, task.start_W, start_yaw});
  e.loop.timer().Start();  // the bench's split and the metrics' timings_us
}

Episode::~Episode() = default;

bool Episode::Done() const { return s_->stopped; }
double Episode::Time() const { return s_->loop.Time(); }
const sim::ClosedLoop& Episode::loop() const { return s_->loop; }
core::Pipeline& Episode::robot() { return s_->loop.robot(); }
const TaskState& Episode::task() const { return s_->ts; }

bool Episode::Step(double seconds) {
  State& e = *s_;
  if (e.stopped) return true;
  const ScenarioConfig& cfg = e.scenario.config;
  const TaskConfig& task = cfg.task;
  sim::ClosedLoop& loop = e.loop;
  sim::RunMetrics& m = e.m;
  TaskState& ts = e.ts;
  const double dt = loop.schedule().dt_s;
  const double until_s = std::min(e.end_s, loop.Time() + seconds);
  core::ModuleTimer& timer = loop.timer();
  while (loop.Time() < until_s - 0.5 * dt) {
    // a stream cut from fault_at_s on: the messages of the step that begins there are lost too
    if (loop.Time() >= cfg.debug.fault_at_s - 0.5 * dt) {
      if (cfg.debug.fault == Fault::kCutDepth) loop.CutStream(sim::ClosedLoop::Stream::kDepth);
      if (cfg.debug.fault == Fault::kCutPose) loop.CutStream(sim::ClosedLoop::Stream::kPose);
      if (cfg.debug.fault == Fault::kCutEncoder) loop.CutStream(sim::ClosedLoop::Stream::kEncoder);
    }
    try {
      loop.Step();
    } catch (const core::GazePolicyError& err) {
      // a policy of the user's that failed ends the run, with its reason
      m.status = "failed";
      m.failure_reason = err.what();
      e.stopped = true;
      return true;
    }
    const double t = loop.Time();
    if (cfg.debug.fault != Fault::kNone && t >= cfg.debug.fault_at_s) {
      if (cfg.debug.fault == Fault::kAbort) std::abort();
      if (cfg.debug.fault == Fault::kThrow) throw std::runtime_error("injected fault (debug.fault=throw)");
    }
    sim::QuadState q = loop.world().Quad();
    if (cfg.debug.fault == Fault::kNan && t >= cfg.debug.fault_at_s) q.p_WB.x() = std::nan("");
    ts.collision_now = ts.crash_now = false;

    // guard the numbers
    if (!q.p_WB.allFinite() || !q.v_WB.allFinite() || !q.q_WB.coeffs().allFinite()) {
      m.status = "failed";
      char buf[96];
      std::snprintf(buf, sizeof(buf), "non-finite robot state at t = %.3f s", t);
      m.failure_reason = buf;
      e.stopped = true;
      return true;
    }

    e.meter.Progress(loop, q);

    // collision encounters and crashes, with their circumstances
    e.encounters.OnStep(loop, loop.StepEvents());
    ts.collision_now = e.encounters.CollisionNow();
    ts.crash_now = e.encounters.CrashNow();
    while (ts.encounter_t_s.size() < e.encounters.Records().size())
      ts.encounter_t_s.push_back(e.encounters.Records()[ts.encounter_t_s.size()].t_s);
    if (ts.crash_now) {
      const SafeState s = ResetState(e.safe, t - task.safe_state_age_s, loop.world().Pedestrians());
      loop.ResetRobot(s.p_W, s.yaw_rad);
      e.meter.OnReset(s.p_W);
    }
    e.meter.Sample(loop, q, &timer);
    e.invariants.Sample(loop, q);

    // safe states to reset to (Bullet distance queries, timed as collisions)
    if (e.safe_tick.At(loop.StepIndex())) {
      timer.Mark(core::Module::kOther);
      if (!loop.world().InContact() && loop.world().ClearanceStatic() > 0.3 &&
          loop.world().ClearancePedestrian() > 0.3) {
        e.safe.push_back({t, q.p_WB, YawOf(q.q_WB)});
        while (e.safe.size() > 64) e.safe.pop_front();
      }
      timer.Mark(core::Module::kCollisions);
    }

    // task logic
    const double to_goal = (q.p_WB - ts.goal_W).norm();
    if (task.type == TaskType::kStreet) {
      if (to_goal < task.goal_tolerance_m) {
        m.goals_reached = 1;
        e.reached = true;
        ts.done = true;
      }
    } else if (to_goal < task.capture_radius_m) {
      ++ts.goal_changes;
      ++m.goals_reached;
      ts.goal_W = SampleEscapeGoal(task, e.scenario.world, q.p_WB, &e.goal_rng);
      loop.robot().SetGoal(ts.goal_W);
      if (ts.goal_changes >= task.goal_changes) ts.done = true;
    }
    if (e.options.observer) e.options.observer(loop, ts);
    if (ts.done) {
      e.stopped = true;
      return true;
    }
  }
  if (loop.Time() >= e.end_s - 0.5 * dt) e.stopped = true;
  return e.stopped;
}

sim::RunMetrics Episode::Finish() {
  State& e = *s_;
  if (e.finished) return e.m;
  e.finished = true;
  e.stopped = true;
  const TaskConfig& task = e.scenario.config.task;
  sim::RunMetrics& m = e.m;
  sim::ClosedLoop& loop = e.loop;
  // totals
  const core::ModuleCpu cpu = loop.timer().Stop();
  if (e.options.loop_cpu != nullptr) *e.options.loop_cpu = cpu;
  e.encounters.Finish(&m);
  m.sim_time_s = loop.Time();
  m.goal_changes = e.ts.goal_changes;
  e.meter.Finish(loop, &m);
  e.invariants.Finish(loop, &m);
  if (m.status == "ok" && task.type == TaskType::kStreet && !e.reached && e.options.duration_s <= 0.0) {
    m.status = "timeout";
  }
  m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - e.wall0).count();
  m.real_time_factor = m.wall_time_s > 0.0 ? m.sim_time_s / m.wall_time_s : 0.0;
  return m;
}

sim::RunMetrics RunEpisode(const LoadedScenario& scenario, const EpisodeOptions& options) {
  Episode episode(scenario, options);
  while (!episode.Step(std::numeric_limits<double>::infinity())) {
  }
  return episode.Finish();
}

}  // namespace asaa::scenarios
