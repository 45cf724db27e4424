#include "tools/experiment/run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/video/video.hpp"
#include "tools/experiment/option_error.hpp"
#include "tools/experiment/run_output.hpp"

namespace asaa::tools {

namespace {

using Observer = std::function<void(const sim::ClosedLoop&, const scenarios::TaskState&)>;

// the trace's columns, then one row per 100 steps and per step with a contact
constexpr const char* kTraceHeader =
    "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,yaw_rad,head_rad,goal_x_m,goal_y_m,has_path,collision,crash,rejected_static,rejected_dynamic,rejected_outside,rejected_infeasible,rejected_altitude,rejected_unseen,map_clearance_m,clearance_static_m,clearance_pedestrian_m\n";

// appends the flight's rows to *trace
Observer TraceObserver(std::string* trace) {
  return [trace](const sim::ClosedLoop& loop, const scenarios::TaskState& ts) {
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
    *trace += line;
  };
}

// `inner` (when set), then the recorder's step
Observer WithRecorder(Observer inner, sim::VideoRecorder* r) {
  return [inner = std::move(inner), r](const sim::ClosedLoop& loop, const scenarios::TaskState& ts) {
    if (inner) inner(loop, ts);
    r->OnStep(loop, ts);
  };
}

// the video and stills (one more observer, which only reads the loop: metrics unchanged); null when none asked
std::unique_ptr<sim::VideoRecorder> VideoAndStills(const RunRequest& r, const scenarios::LoadedScenario& sc) {
  if (!r.video && r.still_at.empty()) return nullptr;
  if (r.out.empty()) throw OptionError("--video/--still-at", "need --out DIR");
  sim::VideoOptions vo;
  sim::ParseVideoSize(r.video_size, &vo);
  vo.view = r.video_view;
  if (r.video) vo.path = (std::filesystem::path(r.out) / "video.mp4").string();
  vo.still_dir = r.out;
  vo.stills = r.still_at;
  return std::make_unique<sim::VideoRecorder>(sc.world, vo);
}

// collision clips: a recorder of their own, rendering only the encounters' windows; null when none asked
std::unique_ptr<sim::VideoRecorder> CollisionClips(const RunRequest& r, const scenarios::LoadedScenario& sc) {
  if (r.clips <= 0) return nullptr;
  if (r.out.empty()) throw OptionError("--clips", "need --out DIR");
  sim::VideoOptions co;
  sim::ParseVideoSize(r.video_size, &co);
  co.view = r.video_view;
  co.max_clips = r.clips;
  co.clip_dir = (std::filesystem::path(r.out) / "clips").string();
  return std::make_unique<sim::VideoRecorder>(sc.world, co);
}

// the outputs; a failure to write one keeps the others (the reasons, or empty)
std::string WriteOutputs(const RunRequest& r, const scenarios::LoadedScenario& sc, const sim::RunMetrics& m,
                         const std::string& trace) {
  std::string errors;
  try {
    if (!r.out.empty()) WriteRunOutput(r.out, sc, m);
  } catch (const std::exception& e) {
    errors += std::string(errors.empty() ? "" : "; ") + "--out: " + e.what();
  }
  try {
    if (!r.trace.empty()) sim::WriteFileAtomic(r.trace, trace);
  } catch (const std::exception& e) {
    errors += std::string(errors.empty() ? "" : "; ") + "--trace: " + e.what();
  }
  return errors;
}

}  // namespace

std::uint64_t ParseSeed(const std::string& text) {
  // digits only, within the range experiment files take too
  const bool digits = !text.empty() && text.size() <= 10 && text.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoull(text) > static_cast<unsigned long long>(scenarios::kMaxSeed))
    throw OptionError("--seed", "expected an integer in [0, " + std::to_string(scenarios::kMaxSeed) + "], got \"" + text + "\"");
  return std::stoull(text);
}

sim::RunMetrics RunOne(const RunRequest& r, std::ostream& os) {
  scenarios::LoadedScenario sc = scenarios::LoadScenarioAs(r.scenario, r.paradigm, r.sets);
  // every output place proven writable before the episode flies
  if (!r.out.empty()) ProveWritable((std::filesystem::path(r.out) / "metrics.json").string(), "--out");
  if (!r.trace.empty()) ProveWritable(r.trace, "--trace");
  scenarios::EpisodeOptions eo;
  eo.paradigm = r.paradigm;
  eo.seed = ParseSeed(r.seed);
  eo.duration_s = r.duration_s;

  // the observers: trace, video and stills, clips
  std::string trace = kTraceHeader;
  if (!r.trace.empty()) eo.observer = TraceObserver(&trace);
  std::unique_ptr<sim::VideoRecorder> rec = VideoAndStills(r, sc);
  if (rec) eo.observer = WithRecorder(eo.observer, rec.get());
  std::unique_ptr<sim::VideoRecorder> clips = CollisionClips(r, sc);
  if (clips) eo.observer = WithRecorder(eo.observer, clips.get());

  // the episode; the recorders' warnings are the run's
  sim::RunMetrics m = scenarios::RunEpisode(sc, eo);
  for (sim::VideoRecorder* v : {rec.get(), clips.get()}) {
    if (v == nullptr) continue;
    v->Finish();
    for (const std::string& w : v->Warnings()) m.Warn(w);
  }
  if (r.strict && m.warnings > 0 && m.status != "failed") {
    m.status = "failed";
    m.failure_reason = "--strict: " + std::to_string(m.warnings) + " warning" + (m.warnings > 1 ? "s" : "") +
                       ", the first: " + m.warning_messages.front();
  }

  // the outputs, the summary, then what could not be written
  const std::string errors = WriteOutputs(r, sc, m, trace);
  if (!r.quiet) PrintRunSummary(m, os);
  if (!errors.empty()) throw std::runtime_error(errors);
  return m;
}

}  // namespace asaa::tools
