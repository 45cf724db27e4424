#include "sim/io/file.hpp"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace asaa::sim {
namespace fs = std::filesystem;
namespace {

std::error_code LastError() { return std::error_code(errno, std::generic_category()); }

// flushes the file or folder at `path` to disk
std::error_code Fsync(const std::string& path, bool folder) {
  const int fd = ::open(path.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_WRONLY) | O_CLOEXEC);
  if (fd < 0) return LastError();
  std::error_code ec;
  if (::fsync(fd) != 0) ec = LastError();
  ::close(fd);
  return ec;
}

// flushes a file, or a folder with every file and folder in it
std::error_code FsyncTree(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return ec ? ec : Fsync(path, false);
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(path, ec)) {
    if (e.is_regular_file(ec) || e.is_directory(ec)) ec = Fsync(e.path().string(), e.is_directory(ec));
    if (ec) return ec;
  }
  return ec ? ec : Fsync(path, true);
}

// the folder that holds `path` ("." for a bare name)
std::string FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// writes all of content to a new file at path and flushes it to disk; false on failure
bool WriteAndSync(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const char* p = content.data();
  std::size_t left = content.size();
  bool ok = true;
  while (ok && left > 0) {
    const ssize_t k = ::write(fd, p, left);
    if (k < 0 && errno == EINTR) continue;
    ok = k > 0;
    if (ok) {
      p += k;
      left -= static_cast<std::size_t>(k);
    }
  }
  ok = ok && ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

}  // namespace

std::string TempPathFor(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = TempPathFor(path);
  if (!WriteAndSync(tmp, content)) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write file");
  }
  std::error_code ec;
  MoveIntoPlace(tmp, path, &ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

void MoveIntoPlace(const std::string& tmp, const std::string& path, std::error_code* ec) {
  *ec = FsyncTree(tmp);
  if (!*ec && fs::is_directory(tmp) && fs::is_directory(path)) fs::remove_all(path, *ec);
  if (!*ec) fs::rename(tmp, path, *ec);
  // the new entry to disk too; best effort (not every file system syncs a folder)
  if (!*ec) (void)Fsync(FolderOf(path), true);
}

void MoveIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  MoveIntoPlace(tmp, path, &ec);
  if (ec) throw fs::filesystem_error("cannot move into place", tmp, path, ec);
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace asaa::sim
