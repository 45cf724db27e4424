#include "tools/experiment/run_output.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include <unistd.h>

#include "sim/io/file.hpp"

namespace asaa::tools {

void ProveWritable(const std::string& file, const std::string& option) {
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  std::error_code ec;
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(option + ": cannot create the folder " + dir.string() + " (" + ec.message() + ")");
  const std::string probe = file + ".probe." + std::to_string(::getpid());
  {
    std::ofstream f(probe, std::ios::binary | std::ios::trunc);
    if (!f || !(f << "probe") || !f.flush())
      throw std::runtime_error(option + ": cannot write " + file + " (" + std::strerror(errno) + ")");
  }
  std::filesystem::remove(probe, ec);
}

void WriteRunOutput(const std::string& dir, const scenarios::LoadedScenario& sc,
                    const sim::RunMetrics& m) {
  std::filesystem::create_directories(dir);
  sim::WriteFileAtomic(dir + "/config.yaml", sc.resolved_yaml);
  sim::WriteFileAtomic(dir + "/collisions.csv", sim::CollisionsCsv(m.collision_records));
  sim::WriteFileAtomic(dir + "/metrics.json", m.ToJson());
}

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

}  // namespace asaa::tools
