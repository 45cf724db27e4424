// `asaa run SCENARIO.yaml --paradigm P --seed N --out DIR [--set k=v ...]`:
// one episode, a one-screen summary, DIR/metrics.json.

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/video/video.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/run_output.hpp"

namespace asaa::tools {

void PrintRunSummary(const sim::RunMetrics& m, std::ostream& os) {
  char line[4096];
  os << "scenario " << m.scenario << "  paradigm " << m.paradigm << "  seed " << m.seed
     << "  status " << m.status << (m.failure_reason.empty() ? "" : " (" + m.failure_reason + ")")
     << "\n";
  std::snprintf(line, sizeof(line),
                "sim time %.1f s  wall %.1f s  real-time factor %.1fx\n"
                "collisions %d (moving %d; static %d, pedestrian %d; %d contact episodes)  crashes %d\n"
                "causes: hover %d, unseen static %d, mapped static %d, untracked pedestrian %d, tracked pedestrian %d\n"
                "distance %.1f m  mean speed %.2f m/s  goals reached %d  hovering %.0f%%\n"
                "min clearance: static %.2f m, pedestrian %.2f m  in FOV: pedestrians %.0f%%, flight direction %.0f%%\n"
                "map: precision %.3f, recall %.3f\n",
                m.sim_time_s, m.wall_time_s, m.real_time_factor, m.collisions, m.collisions_moving,
                m.collisions_static, m.collisions_pedestrian, m.contact_episodes, m.crashes,
                m.CollisionsByCause("hover"), m.CollisionsByCause("unseen_static"), m.CollisionsByCause("mapped_static"),
                m.CollisionsByCause("untracked_pedestrian"), m.CollisionsByCause("tracked_pedestrian"), m.distance_m,
                m.mean_speed_mps, m.goals_reached, 100.0 * m.hover_fraction,
                m.min_clearance_static_m, m.min_clearance_pedestrian_m,
                100.0 * m.pedestrian_fov_fraction, 100.0 * m.flight_dir_fov_fraction,
                m.map_precision, m.map_recall);
  os << line;
  os << "compute (mean per call):";
  for (const auto& [k, v] : m.timings_us) {
    std::snprintf(line, sizeof(line), " %s %.0f us", k.c_str(), v);
    os << line;
  }
  os << "\n";
  if (m.warnings > 0) {
    os << "warnings " << m.warnings << ":";
    for (const auto& w : m.warning_messages) os << " [" << w << "]";
    os << "\n";
  }
}

std::uint64_t ParseSeed(const std::string& text) {
  // digits only, within the range experiment files take too
  const bool digits = !text.empty() && text.size() <= 10 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoull(text) > static_cast<unsigned long long>(scenarios::kMaxSeed))
    throw CLI::ValidationError("--seed", "expected an integer in [0, " + std::to_string(scenarios::kMaxSeed) + "], got \"" + text + "\"");
  return std::stoull(text);
}

void AddRunCommand(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::string paradigm;
    std::string seed = "1";
    std::string out;
    std::vector<std::string> sets;
    double duration_s = 0.0;
    std::string trace;
    bool quiet = false;
    bool video = false;
    std::string video_size = "1280x720";
    std::string video_view = "chase";
    std::vector<double> still_at;
    int clips = 0;
    bool strict = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Run one episode of a scenario and write DIR/metrics.json");
  cmd->add_option("scenario", opt->scenario, "Scenario file (scenarios/*.yaml), or a run's DIR/config.yaml to fly that run again")->required();
  cmd->add_option("--paradigm", opt->paradigm, "asaa, rotating_velocity, yaw_planned or yaw_velocity (default: the file's)");
  cmd->add_option("--seed", opt->seed,
                  "Seed: the crowd, the sensors' noise and the goals; an integer in [0, 2147483647]")
      ->default_val("1");
  cmd->add_option("--out", opt->out, "Output folder (metrics.json)");
  cmd->add_option("--set", opt->sets, "Override a parameter: key.path=value (repeatable)");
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
  cmd->callback([opt] {
    scenarios::LoadedScenario sc = scenarios::LoadScenario(opt->scenario, opt->sets);
    if (!opt->paradigm.empty()) scenarios::SetParadigm(&sc, opt->paradigm);
    // every output place proven writable before the episode flies
    if (!opt->out.empty()) ProveWritable((std::filesystem::path(opt->out) / "metrics.json").string(), "--out");
    if (!opt->trace.empty()) ProveWritable(opt->trace, "--trace");
    scenarios::EpisodeOptions eo;
    eo.paradigm = opt->paradigm;
    eo.seed = ParseSeed(opt->seed);
    eo.duration_s = opt->duration_s;
    std::string trace = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,yaw_rad,head_rad,goal_x_m,goal_y_m,has_path,collision,crash,rejected_static,rejected_dynamic,rejected_outside,rejected_infeasible,rejected_altitude,rejected_unseen,map_clearance_m,clearance_static_m,clearance_pedestrian_m\n";
    if (!opt->trace.empty()) {
      eo.observer = [&trace](const sim::ClosedLoop& loop, const scenarios::TaskState& ts) {
        if (loop.StepIndex() % 100 != 0 && !ts.collision_now && !ts.crash_now) return;
        const sim::QuadState& q = loop.world().Quad();
        const Eigen::Vector3d x = q.q_WB * Eigen::Vector3d::UnitX();
        const core::RobotSnapshot robot = loop.robot().Snapshot(loop.Time());
        const std::array<int, core::kNumPlanReasons> rejected = robot.status.last_plan.RejectedByReason();
        // what the robot's map says (truncated; -1 outside it) against the truth
        double map_d = -1.0;
        if (!loop.robot().map().Distance(q.p_WB, &map_d)) map_d = -1.0;
        char line[400];
        std::snprintf(line, sizeof(line), "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d,%d,%d,%d,%d,%d,%d,%d,%.3f,%s,%s\n",
                      loop.Time(), q.p_WB.x(), q.p_WB.y(), q.p_WB.z(), q.v_WB.x(), q.v_WB.y(),
                      q.v_WB.z(), std::atan2(x.y(), x.x()), q.head_angle_rad, ts.goal_W.x(),
                      ts.goal_W.y(), robot.status.has_path ? 1 : 0, ts.collision_now ? 1 : 0,
                      ts.crash_now ? 1 : 0, rejected[1], rejected[2], rejected[3], rejected[4],
                      rejected[5], rejected[6], map_d, sim::CsvFixed(loop.world().ClearanceStatic(), 3).c_str(),
                      sim::CsvFixed(loop.world().ClearancePedestrian(), 3).c_str());
        trace += line;
      };
    }
    // video and stills: one more observer, which only reads the loop (metrics unchanged)
    std::unique_ptr<sim::VideoRecorder> rec;
    if (opt->video || !opt->still_at.empty()) {
      if (opt->out.empty()) throw CLI::ValidationError("--video/--still-at", "need --out DIR");
      sim::VideoOptions vo;
      sim::ParseVideoSize(opt->video_size, &vo);
      vo.view = opt->video_view;
      if (opt->video) vo.path = (std::filesystem::path(opt->out) / "video.mp4").string();
      vo.still_dir = opt->out;
      vo.stills = opt->still_at;
      rec = std::make_unique<sim::VideoRecorder>(sc.world, vo);
      eo.observer = [inner = eo.observer, r = rec.get()](const sim::ClosedLoop& loop,
                                                          const scenarios::TaskState& ts) {
        if (inner) inner(loop, ts);
        r->OnStep(loop, ts);
      };
    }
    // collision clips: a recorder of their own, rendering only the encounters' windows
    std::unique_ptr<sim::VideoRecorder> clips;
    if (opt->clips > 0) {
      if (opt->out.empty()) throw CLI::ValidationError("--clips", "need --out DIR");
      sim::VideoOptions co;
      sim::ParseVideoSize(opt->video_size, &co);
      co.view = opt->video_view;
      co.max_clips = opt->clips;
      co.clip_dir = (std::filesystem::path(opt->out) / "clips").string();
      clips = std::make_unique<sim::VideoRecorder>(sc.world, co);
      eo.observer = [inner = eo.observer, r = clips.get()](const sim::ClosedLoop& loop,
                                                            const scenarios::TaskState& ts) {
        if (inner) inner(loop, ts);
        r->OnStep(loop, ts);
      };
    }
    sim::RunMetrics m = scenarios::RunEpisode(sc, eo);
    for (sim::VideoRecorder* r : {rec.get(), clips.get()}) {
      if (r == nullptr) continue;
      r->Finish();
      for (const std::string& w : r->Warnings()) m.Warn(w);
    }
    if (opt->strict && m.warnings > 0 && m.status != "failed") {
      m.status = "failed";
      m.failure_reason = "--strict: " + std::to_string(m.warnings) + " warning" + (m.warnings > 1 ? "s" : "") +
                         ", the first: " + m.warning_messages.front();
    }
    // a failure to write one output keeps the others
    std::string errors;
    try {
      if (!opt->out.empty()) WriteRunOutput(opt->out, sc, m);
    } catch (const std::exception& e) {
      errors += std::string(errors.empty() ? "" : "; ") + "--out: " + e.what();
    }
    try {
      if (!opt->trace.empty()) sim::WriteFileAtomic(opt->trace, trace);
    } catch (const std::exception& e) {
      errors += std::string(errors.empty() ? "" : "; ") + "--trace: " + e.what();
    }
    if (!opt->quiet) PrintRunSummary(m, std::cout);
    if (!errors.empty()) throw std::runtime_error(errors);
    if (opt->strict && m.status == "failed") {
      std::cerr << "run: " << m.failure_reason << "\n";
      std::cout.flush();
      std::cerr.flush();
      std::exit(1);  // 1: the run failed (main maps errors to 2)
    }
  });
}

}  // namespace asaa::tools
