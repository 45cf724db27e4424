// One definition per parameter: the robot's calibration follows the truth
// unless set, one key limits the gaze rate, and a dump names each parameter once.

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"
#include "sim/config/yaml_config.hpp"
#include "tests/testing/schema_layout.hpp"

namespace asaa::scenarios {
namespace {

using ::testing::HasSubstr;

TEST(ScenarioConfig, TheCalibrationEqualsTheTruthAndFollowsItUnderSet) {
  const LoadedScenario plain = LoadScenario("scenarios/street.yaml");
  const core::RobotCalibration c0 = RobotCalibrationOf(plain.config);
  EXPECT_EQ(c0.image_delay_s, plain.config.rates.image_delay_s);
  EXPECT_EQ(c0.encoder_step_deg, plain.config.sensors.encoder.resolution_deg);
  EXPECT_EQ(c0.gravity_mps2, plain.config.physics.gravity_mps2);
  EXPECT_EQ(c0.depth_range_m, plain.config.sensors.stereo.max_depth_m);

  const LoadedScenario moved = LoadScenario(
      "scenarios/street.yaml", {"rates.image_delay_s=0.05", "encoder.resolution_deg=0.5", "physics.gravity_mps2=3.7",
                                "stereo.max_depth_m=6"});
  const core::RobotCalibration c1 = RobotCalibrationOf(moved.config);
  EXPECT_EQ(c1.image_delay_s, 0.05);
  EXPECT_EQ(c1.encoder_step_deg, 0.5);
  EXPECT_EQ(c1.gravity_mps2, 3.7);
  EXPECT_EQ(c1.depth_range_m, 6.0);
  // the intrinsics the driver reports follow the camera unless calibrated
  EXPECT_EQ(CameraInfoFovDeg(plain.config), plain.config.sensors.camera.fov_deg);
}

TEST(ScenarioConfig, AMiscalibratedFovReachesTheRobotWithTheImages) {
  const LoadedScenario sc = LoadScenario("scenarios/street.yaml", {"calibration.fov_deg=70", "camera.fov_deg=80"});
  EXPECT_EQ(LoopSetupOf(sc, 1).camera_info_fov_deg, 70.0);
  EXPECT_EQ(sc.config.sensors.camera.fov_deg, 80.0);  // the truth renders at 80 deg
}

TEST(ScenarioConfig, ARateAboveThePhysicsRateIsRefusedAtItsKey) {
  try {
    LoadScenario("scenarios/street.yaml", {"rates.control_hz=2000"});
    FAIL() << "a control rate above the physics rate was taken";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set rates.control_hz=2000: rates.control_hz: expected at most physics_hz (1000.0), got 2000.0"));
  }
}

TEST(ScenarioConfig, TheMapsFreeSpaceRuleIsOneOfItsNames) {
  EXPECT_EQ(LoadScenario("scenarios/street.yaml").config.robot.map.free_space, core::FreeSpace::kRays);
  EXPECT_EQ(LoadScenario("scenarios/street.yaml", {"map.free_space=projective"}).config.robot.map.free_space,
            core::FreeSpace::kProjective);
  try {
    LoadScenario("scenarios/street.yaml", {"map.free_space=cones"});
    FAIL() << "an unknown free-space rule was taken";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set map.free_space=cones: map.free_space: expected one of \"rays\", "
                                    "\"projective\", got \"cones\""));
  }
}

TEST(ScenarioConfig, ASetCalibrationIsAnErrorAgainstTheTruth) {
  const LoadedScenario sc = LoadScenario(
      "scenarios/street.yaml", {"calibration.image_delay_s=0.02", "rates.image_delay_s=0.05",
                                "calibration.gravity_mps2=9.7"});
  EXPECT_EQ(RobotCalibrationOf(sc.config).image_delay_s, 0.02);
  EXPECT_EQ(LoopSetupOf(sc, 1).rates.image_delay_s, 0.05);  // the driver stamps with the truth
  EXPECT_EQ(RobotCalibrationOf(sc.config).gravity_mps2, 9.7);
  EXPECT_EQ(sc.config.physics.gravity_mps2, 9.81);
  // what was set is dumped, the rest stays null and loads back the same
  EXPECT_THAT(sc.resolved_yaml, HasSubstr("calibration:\n  image_delay_s: 0.02\n  encoder_step_deg: ~\n  gravity_mps2: 9.7\n  depth_range_m: ~\n"));
  const ScenarioConfig back = config::LoadYamlString<ScenarioConfig>(config::DumpYaml(sc.config), "dump");
  EXPECT_EQ(config::DumpYaml(back), config::DumpYaml(sc.config));
}

TEST(ScenarioConfig, TheCalibrationIsCheckedLikeAnyNumber) {
  try {
    LoadScenario("scenarios/street.yaml", {"calibration.image_delay_s=-1"});
    FAIL() << "a negative delay was taken";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set calibration.image_delay_s=-1: calibration.image_delay_s: expected null or a number in [0, 1], got \"-1\""));
  }
}

TEST(ScenarioConfig, OneKeyLimitsTheGazeRateTheServoKeyIsGone) {
  const LoadedScenario sc = LoadScenario("scenarios/street.yaml", {"gaze_rate_max_rad_s=0.4"});
  EXPECT_EQ(sc.config.robot.gaze_rate_max_rad_s, 0.4);
  try {
    LoadScenario("scenarios/street.yaml", {"servo.rate_max_rad_s=2"});
    FAIL() << "the old servo key was taken";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("servo.rate_max_rad_s"));
  }
}

// the servo, driven by the pipeline, never turns faster than the one limit
TEST(ScenarioConfig, TheServoHonoursTheGazeRateLimit) {
  for (double limit : {0.3, 1.2}) {
    core::PipelineParams p;
    p.gaze_rate_max_rad_s = limit;
    core::Pipeline robot(p, core::VehicleParams{});
    core::PoseStamped pose;
    robot.OnPose(pose);
    robot.OnAutopilotState(pose);
    robot.SetGazeOverride(2.5);  // far from the head's angle 0
    core::DepthImage img;
    img.K = core::CameraIntrinsics::FromFov(32, 24, 1.4);
    img.depth_m.assign(32 * 24, 5.0f);
    double max_rate = 0.0;
    for (int k = 0; k < 200; ++k) {
      const double t = 0.01 * k;
      pose.stamp_s = t;
      robot.OnPose(pose);
      robot.OnAutopilotState(pose);
      core::HeadAngleStamped a;
      a.stamp_s = t;
      robot.OnHeadAngle(a);
      img.stamp_s = t;
      if (k % 3 == 0) robot.OnDepth(img);
      max_rate = std::max(max_rate, std::abs(robot.StepServo(t, 0.01).rate_rad_s));
    }
    EXPECT_DOUBLE_EQ(max_rate, limit);
  }
}

// the key paths of a block-style dump ("servo.kp", ...)
std::set<std::string> KeyPaths(const std::string& dump) {
  std::set<std::string> out;
  std::vector<std::string> stack;
  size_t pos = 0;
  while (pos < dump.size()) {
    const size_t end = dump.find('\n', pos);
    const std::string line = dump.substr(pos, end - pos);
    pos = end == std::string::npos ? dump.size() : end + 1;
    const size_t indent = line.find_first_not_of(' ');
    const size_t colon = line.find(':');
    if (indent == std::string::npos || colon == std::string::npos || line[indent] == '-') continue;
    stack.resize(indent / 2);
    stack.push_back(line.substr(indent, colon - indent));
    std::string path;
    for (const std::string& k : stack) path += (path.empty() ? "" : ".") + k;
    out.insert(path);
  }
  return out;
}

// every parameter has one writer, the loader: no struct of the schema holds
// a field that is not a key (tests/testing/schema_layout.hpp)
TEST(ScenarioConfig, NoParameterStructHoldsAFieldOutsideTheSchema) {
  ScenarioConfig scenario;
  EXPECT_THAT(asaa::testing::SchemaHoles(&scenario), ::testing::IsEmpty());
  sim::WorldConfig world;
  EXPECT_THAT(asaa::testing::SchemaHoles(&world), ::testing::IsEmpty());
}

struct HiddenMiddle {
  double a = 0.0;
  double resolved = 0.0;  // not a key
  int b = 0;
  template <class A>
  void Serialize(A* ar) {
    ar->Visit("a", &a);
    ar->Visit("b", &b);
  }
};
struct HiddenTail {
  HiddenMiddle inner;
  std::string name;
  std::optional<double> resolved;  // not a key
  template <class A>
  void Serialize(A* ar) {
    ar->Visit("inner", &inner);
    ar->Visit("name", &name);
  }
};

TEST(ScenarioConfig, TheSchemaCheckFindsAFieldThatIsNotAKey) {
  HiddenTail probe;
  EXPECT_THAT(asaa::testing::SchemaHoles(&probe),
              ::testing::ElementsAre("inner: 8 bytes between inner.a and inner.b belong to no key",
                                     "(top level): 16 bytes after name belong to no key"));
}

// the parameters that had two keys have one: the retired keys are gone
TEST(ScenarioConfig, ADumpNamesEachParameterOnce) {
  const std::set<std::string> keys = KeyPaths(LoadScenario("scenarios/street.yaml").resolved_yaml);
  for (const char* gone : {"servo.rate_max_rad_s", "servo.encoder_resolution_deg", "time_sync.image_delay_s",
                           "control.gravity_mps2", "sud.depth_range_m", "lifting.max_depth_m",
                           "physics.ped_update_every"}) {
    EXPECT_EQ(keys.count(gone), 0u) << gone;
  }
  for (const char* kept : {"gaze_rate_max_rad_s", "calibration.image_delay_s", "calibration.encoder_step_deg",
                           "calibration.gravity_mps2", "calibration.depth_range_m", "rates.image_delay_s", "encoder.resolution_deg",
                           "physics.gravity_mps2", "servo.kp", "time_sync.interpolate", "rates.pedestrian_hz",
                           "calibration.fov_deg"}) {
    EXPECT_EQ(keys.count(kept), 1u) << kept;
  }
}

// the lines of b that differ from a's at the same position (equal line counts)
std::vector<std::string> ChangedLines(const std::string& a, const std::string& b) {
  auto lines = [](const std::string& t) {
    std::vector<std::string> out;
    std::string line;
    for (char c : t) {
      if (c == '\n') {
        out.push_back(line);
        line.clear();
      } else {
        line += c;
      }
    }
    return out;
  };
  const std::vector<std::string> la = lines(a), lb = lines(b);
  EXPECT_EQ(la.size(), lb.size());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < std::min(la.size(), lb.size()); ++i) {
    if (la[i] != lb[i]) out.push_back(lb[i]);
  }
  return out;
}

// gaze.cost_form sets exactly its five forms (and nothing else); a per-term
// key set beside it wins; the dump names the forms in effect
TEST(ScenarioConfig, TheCostFormSetsExactlyItsFiveKeys) {
  const std::string paper = LoadScenario("scenarios/street.yaml").resolved_yaml;
  const std::string authors = LoadScenario("scenarios/street.yaml", {"gaze.cost_form=authors"}).resolved_yaml;
  EXPECT_EQ(ChangedLines(paper, authors),
            (std::vector<std::string>{"  hit_rule: \"authors\"", "  miss_form: \"authors\"", "  cost_form: \"authors\"",
                                      "  f1_target: \"chosen_primitive\"", "  f2_form: \"authors\"", "  f3_form: \"authors\""}));
  const std::string mixed =
      LoadScenario("scenarios/street.yaml", {"gaze.cost_form=authors", "gaze.f2_form=paper", "sud.hit_rule=half_fov"})
          .resolved_yaml;
  EXPECT_EQ(ChangedLines(paper, mixed),
            (std::vector<std::string>{"  hit_rule: \"half_fov\"", "  miss_form: \"authors\"", "  cost_form: \"authors\"",
                                      "  f1_target: \"chosen_primitive\"", "  f3_form: \"authors\""}));
  // the paper form names its forms as printed (with our nearest hit rule, FIDELITY row 14)
  for (const char* line : {"  hit_rule: \"nearest\"", "  miss_form: \"paper\"", "  cost_form: \"paper\"", "  f1_target: \"goal\"",
                           "  f2_form: \"paper\"", "  f3_form: \"paper\""}) {
    EXPECT_THAT(paper, HasSubstr(std::string("\n") + line + "\n")) << line;
  }
  // a dump read back flies the same forms
  const LoadedScenario back = LoadScenario("scenarios/street.yaml", {"gaze.cost_form=authors"});
  EXPECT_EQ(core::EffectiveGazeForms(back.config.robot.gaze).f3_authors, true);
  EXPECT_EQ(core::EffectiveHitRule(back.config.robot.sud, back.config.robot.gaze.cost_form),
            core::SudHitRule::kAuthors);
}

// what cannot work is refused at its key with the reason (issue: a bad_alloc,
// a start in a wall, a billion gaze directions had all passed config check)
TEST(ScenarioConfig, CombinationsThatCannotWorkAreRefusedAtTheirKey) {
  auto error = [](const std::string& file, const std::vector<std::string>& sets) {
    try {
      (void)LoadScenario(file, sets);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("scenarios/street.yaml", {"planner.check_dt_s=1e-9"}),
            "--set planner.check_dt_s=1e-9: planner.check_dt_s: expected at most 2000 samples per candidate (the "
            "longest primitive, max(l_vis_m / (speed_mps / 2), min_duration_s), over check_dt_s), got 2000000000");
  EXPECT_EQ(error("scenarios/street.yaml", {"gaze.resolution_rad=1e-9"}),
            "--set gaze.resolution_rad=1e-9: gaze.resolution_rad: expected at most 720 gaze directions (2 pi / "
            "resolution_rad; 0.5 deg at the finest), got 6283185307");
  EXPECT_THAT(error("scenarios/street.yaml", {"sud.resolution_rad=0.001"}),
              HasSubstr("sud.resolution_rad: expected at most 720 SUD directions"));
  EXPECT_THAT(error("scenarios/street.yaml", {"planner.feasibility_min_dt_s=1e-6"}),
              HasSubstr("planner.feasibility_min_dt_s: expected at most 2000 sections of the feasibility test"));
  EXPECT_EQ(error("scenarios/street.yaml", {"task.start_W=[0, 3.9, 1.5]"}),
            "--set task.start_W=[0, 3.9, 1.5]: task.start_W: [0, 3.9, 1.5] is touching \"shop_north_0\" (0.10 m "
            "from its surface; the robot's radius, planner.robot_radius_m, is 0.30 m)");
  EXPECT_EQ(error("scenarios/street.yaml", {"task.goal_W=[16, 0.4, 0.5]"}),
            "--set task.goal_W=[16, 0.4, 0.5]: task.goal_W: [16, 0.4, 0.5] is inside \"planter\" (0.30 m from its "
            "surface; the robot's radius, planner.robot_radius_m, is 0.30 m)");
  EXPECT_EQ(error("scenarios/street.yaml", {"task.start_W=[-9, 0, 1.5]"}),
            "--set task.start_W=[-9, 0, 1.5]: task.start_W: [-9, 0, 1.5] is outside the world's bounds [-5, 55] x "
            "[-7, 7] (world \"street\")");
  EXPECT_THAT(error("scenarios/arena.yaml", {"task.start_W=[-2, -2, 0.1]"}),
              HasSubstr("task.start_W: [-2, -2, 0.1] is within planner.robot_radius_m of the ground"));
  // combinations that switch a module off (found by the property sweep)
  const std::vector<std::pair<std::string, std::string>> off = {
      {"rates.detector_hz=1", "rates.detector_hz: expected a detector period (1 / 1 = 1 s) at most "
                              "tracker.tentative_timeout_s (0.5 s): no tentative track would live to its second detection"},
      {"tracker.confirm_hits=40", "tracker.confirm_hits: expected at most 31 (confirming at the detector's rate, 15 "
                                  "Hz, within tracker.predict_timeout_s, 2 s), got 40"},
      {"rates.detector_latency_s=2", "rates.detector_latency_s: expected at most 1.06667 s (the robot keeps the last "
                                     "32 depth images for late detections, 32 / rates.camera_hz), got 2"},
      {"detector.min_visible_px=100000", "detector.min_visible_px: expected at most the image's 76800 pixels "
                                         "(camera.width x camera.height), got 100000"},
      {"time_sync.window_s=0.01", "time_sync.window_s: expected at least 0.05 s (calibration.image_delay_s + "
                                  "pose.delay_s + two pose periods), got 0.01: no image could be synced"},
      {"control.thrust_max_fraction=0.2", "control.thrust_max_fraction: expected above 0.674079 (1.1 x the weight, "
                                          "14.715 N, over the rotors' 24.0128 N at vehicle.omega_max_rad_s), got 0.2: "
                                          "the robot could not hover"},
      {"stereo.max_depth_m=1", "stereo.max_depth_m: expected at least planner.l_vis_m (1.5 m), got 1: the robot "
                               "could not see the end points of its own candidates (it plans never-seen space as "
                               "occupied: planner.unknown_space)"},
      {"map.resolution_m=0.6", "map.resolution_m: expected at most planner.d_min_static_m (0.5 m), got 0.6: the "
                               "static check could not resolve D_min"},
      {"lifting.min_depth_m=11", "lifting.min_depth_m: expected below the robot's depth range (10 m: "
                                 "calibration.depth_range_m, null: stereo.max_depth_m), got 11: no detection could be lifted"},
      {"lifting.min_person_height_m=3", "lifting.min_person_height_m: expected below max_person_height_m (2.5), got 3.0"},
      {"control.thrust_min_fraction=0.95", "control.thrust_min_fraction: expected below thrust_max_fraction (0.9), got 0.95"},
      {"sud.l_min=2", "sud.l_min: expected at most l_max (1.0), got 2.0"},
      {"time_sync.max_samples=2", "time_sync.max_samples: expected at least 7 (the samples of the sync reach, 0.05 "
                                  "s, at the pose or encoder rate), got 2: no image could be synced"},
      {"calibration.depth_range_m=0.9", "calibration.depth_range_m: expected at least planner.l_vis_m (1.5 m), got "
                                        "0.9: the robot would lift no detection beyond it"},
      {"vehicle.k_thrust=30", "vehicle.k_thrust: expected a thrust to weight at vehicle.omega_max_rad_s of at most 10 "
                              "(the iris: 1.6), got 5.72676e+06"},
  };
  for (const auto& [set, message] : off) EXPECT_EQ(error("scenarios/street.yaml", {set}), "--set " + set + ": " + message);
  // a blind robot that plans unseen space as free is an ablation, not refused
  EXPECT_EQ(error("scenarios/arena.yaml", {"stereo.max_depth_m=0.4", "planner.unknown_space=free"}), "no error");
  // the shipped starts and goals pass
  EXPECT_EQ(error("scenarios/street.yaml", {}), "no error");
  EXPECT_EQ(error("scenarios/arena.yaml", {}), "no error");
}

}  // namespace
}  // namespace asaa::scenarios
