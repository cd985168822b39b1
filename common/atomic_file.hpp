#pragma once

/// @file
/// Output files that appear whole or not at all.
///
/// An AtomicFile writes into a hidden temporary file beside the target and renames it over
/// the target on Commit(). If the writer is destroyed without Commit() (an exception, a
/// crash, a cancelled run) the temporary file is removed and the target is left as it was,
/// so a half-written output is never taken for a whole one. The temporary file is registered
/// with temporary_files.hpp, so SIGINT and SIGTERM remove it too.

#include <fstream>
#include <string>

#include "common/temporary_files.hpp"

namespace pccbf {

class AtomicFile {
 public:
  /// Opens a temporary file beside `path` for binary writing.
  /// @throws pccbf::Error (kInput) naming the path if the folder is not writable.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream to write to; valid until Commit() or destruction.
  std::ofstream& stream() { return stream_; }

  /// Flushes, closes and renames the temporary file onto the target path.
  /// @throws pccbf::Error (kInput) naming the path if writing or renaming failed.
  void Commit();

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temporary_path_;
  RegisteredTemporary registration_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// Writes `contents` to `path` through an AtomicFile.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace pccbf
