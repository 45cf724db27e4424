#pragma once
// Whole files: read in one piece, and written so that nothing already
// written is lost when the process is killed: a temporary in the same
// folder, flushed to disk (fsync), renamed over the final name, the
// folder's entry flushed too. Readers see the old file or the new one.

#include <string>
#include <system_error>

namespace asaa::sim {

/// The temporary name beside `path` that this process writes first:
/// PATH.tmp.PID (a sweep's resume removes such names).
[[nodiscard]] std::string TempPathFor(const std::string& path);

/// Writes `content` to `path` through TempPathFor(path); throws
/// std::runtime_error naming `path`.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Moves a finished temporary file or folder `tmp` (in the folder of
/// `path`) into place: its data flushed to disk (a folder's files, at any
/// depth), an existing folder at `path` removed, renamed, the folder's entry
/// flushed. The error of the first step that failed in *ec (tmp stays).
void MoveIntoPlace(const std::string& tmp, const std::string& path, std::error_code* ec);
/// The same; throws std::filesystem::filesystem_error.
void MoveIntoPlace(const std::string& tmp, const std::string& path);

/// Reads a whole file; throws std::runtime_error naming it.
[[nodiscard]] std::string ReadTextFile(const std::string& path);

}  // namespace asaa::sim
