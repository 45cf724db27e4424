#pragma once
// A folder for one test's files, removed with everything in it when the
// ScratchDir goes out of scope; kept when ASAA_KEEP_TEST_FILES is set, to
// look at after a failure. Under $TMPDIR, which CTest points into the build
// tree (test-tmp/, checked empty after the suite).

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace asaa::test {

class ScratchDir {
 public:
  /// A fresh, empty folder named asaa_<name>_<pid>.
  explicit ScratchDir(const std::string& name)
      : path_((std::filesystem::temp_directory_path() / ("asaa_" + name + "_" + std::to_string(::getpid())))
                  .string()) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    if (std::getenv("ASAA_KEEP_TEST_FILES") != nullptr) return;
    std::error_code ec;  // never throw from a destructor
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  /// path()/name
  [[nodiscard]] std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace asaa::test
