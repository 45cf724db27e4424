#include "tools/cli/run_output.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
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

}  // namespace asaa::tools
