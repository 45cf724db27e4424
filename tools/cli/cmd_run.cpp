// `asaa run SCENARIO.yaml --paradigm P --seed N --out DIR [--set k=v ...]`:
// one episode, a one-screen summary, DIR/metrics.json (RunOne in
// tools/experiment/run.hpp).

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "sim/meters/metrics.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/option_errors.hpp"
#include "tools/experiment/run.hpp"

namespace asaa::tools {

void AddRunCommand(CLI::App& app) {
  auto opt = std::make_shared<RunRequest>();
  CLI::App* cmd = app.add_subcommand("run", "Run one episode of a scenario and write DIR/metrics.json");
  cmd->add_option("scenario", opt->scenario, "Scenario file (scenarios/*.yaml), or a run's DIR/config.yaml to fly that run again")->required();
  cmd->add_option("--paradigm", opt->paradigm, "asaa, rotating_velocity, yaw_planned or yaw_velocity (default: the file's)");
  cmd->add_option("--seed", opt->seed,
                  "Seed: the crowd, the sensors' noise and the goals; an integer in [0, 2147483647]")
      ->default_val("1");
  cmd->add_option("--out", opt->out, "Output folder (metrics.json)");
  cmd->add_option("--set", opt->sets, "Override a parameter: key.path=value (repeatable)");
  auto policy = std::make_shared<std::string>();
  auto actuator = std::make_shared<std::string>();
  cmd->add_option("--gaze-policy", *policy,
                  "A gaze policy of your own instead of the paradigm's planner: a registered name or "
                  "path/to/file.py:Class (the same as --set policy.name=...; name the run with --paradigm)");
  cmd->add_option("--actuator", *actuator, "What turns the camera for --gaze-policy: servo or body_yaw")
      ->check(CLI::IsMember({"servo", "body_yaw"}));
  cmd->add_option("--duration", opt->duration_s, "Stop after this much sim time (s); 0: the task's end")
      ->check(CLI::Validator(
          [](std::string& text) {
            double v = 0.0;
            try {
              v = std::stod(text);
            } catch (const std::exception&) {
              v = std::nan("");
            }
            return std::isfinite(v) && v >= 0.0 ? std::string() : "expected a finite number >= 0, got \"" + text + "\"";
          },
          "NONNEGATIVE"));
  cmd->add_option("--trace", opt->trace, "Write a CSV of the flight (10 Hz: time, position, velocity, yaw, head, goal, path flag, rejections, map and true clearances) to this file");
  cmd->add_flag("--quiet", opt->quiet, "Print nothing but errors");
  cmd->add_flag("--strict", opt->strict,
                "Fail the run (status failed, exit 1) when it has a warning: a module switched off, a stream stopped");
  cmd->add_flag("--video", opt->video, "Write DIR/video.mp4 (H.264, 30 frames per second of sim time)");
  cmd->add_option("--video-size", opt->video_size, "Video frame size WxH")->default_val("1280x720");
  cmd->add_option("--video-view", opt->video_view, "Video view: chase or birdseye")
      ->default_val("chase")
      ->check(CLI::IsMember({"chase", "birdseye"}));
  cmd->add_option("--still-at", opt->still_at, "Write DIR/still_<T>.png at sim time T (s; repeatable)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--clips", opt->clips,
                  "Write DIR/clips/collision_<n>_t<T>.mp4 for the first N collision encounters, 3 s "
                  "before to 1 s after each first contact (size and view of --video-size, --video-view)")
      ->check(CLI::Range(0, 100000));
  cmd->callback([opt, policy, actuator] {
    if (!policy->empty()) opt->sets.push_back("policy.name=" + *policy);
    if (!actuator->empty()) opt->sets.push_back("policy.actuator=" + *actuator);
    sim::RunMetrics m;
    WithOptionErrors([&] { m = RunOne(*opt, std::cout); });
    // a gaze policy that failed fails the run (exit 1), as --strict does for a warning
    const bool policy_failed = m.status == "failed" && m.failure_reason.rfind("gaze policy", 0) == 0;
    if ((opt->strict || policy_failed) && m.status == "failed") {
      std::cerr << "run: " << m.failure_reason << "\n";
      std::cout.flush();
      std::cerr.flush();
      std::exit(1);  // 1: the run failed (main maps errors to 2)
    }
  });
}

}  // namespace asaa::tools
