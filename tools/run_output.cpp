#include "tools/run_output.hpp"

#include <filesystem>

namespace asaa::tools {

void WriteRunOutput(const std::string& dir, const scenarios::LoadedScenario& sc,
                    const sim::RunMetrics& m) {
  std::filesystem::create_directories(dir);
  sim::WriteFileAtomic(dir + "/config.yaml", sc.resolved_yaml);
  sim::WriteFileAtomic(dir + "/collisions.csv", sim::CollisionsCsv(m.collision_records));
  sim::WriteFileAtomic(dir + "/metrics.json", m.ToJson());
}

}  // namespace asaa::tools
