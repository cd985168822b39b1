#pragma once

/// @file
/// Output files that appear whole or not at all.
///
/// Every output is written under a hidden temporary name beside its target,
/// ".NAME.partial-PID", and renamed onto the target once complete. If the writer is destroyed
/// first (an exception, a full disk, a cancelled run) the temporary file is removed and the
/// target is left as it was, so a half-written output is never taken for a whole one. The
/// temporary file is registered with temporary_files.hpp, so SIGINT and SIGTERM remove it too.
///
/// - PartialFile is the temporary name and its rename, for writers that open the file
///   themselves (rosbag, ffmpeg).
/// - AtomicFile is a PartialFile with a stream to write into, for everything else.
///
/// Trouble writing, a full disk or a file over `ulimit -f` included, throws Error (kOutput)
/// naming the target and the system's reason, e.g.
/// "out/report.json: cannot write the file (No space left on device)".

#include <memory>
#include <ostream>
#include <string>

#include "common/temporary_files.hpp"

namespace pccbf {

/// The hidden temporary path of an output being written, removed unless committed.
class PartialFile {
 public:
  /// Reserves the temporary path beside `target_path`; creates nothing.
  /// @throws pccbf::Error (kOutput) when the path is too long to register.
  explicit PartialFile(std::string target_path);
  /// Removes the temporary file unless Commit() renamed it.
  ~PartialFile();
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;

  /// Where the writer writes: ".NAME.partial-PID" in the target's folder.
  const std::string& path() const { return path_; }
  /// The file the user asked for.
  const std::string& target() const { return target_; }

  /// Renames the finished temporary file onto the target.
  /// @throws pccbf::Error (kOutput) naming the target when the rename fails.
  void Commit();

 private:
  std::string target_;
  std::string path_;
  RegisteredTemporary registration_;
  bool committed_ = false;
};

class AtomicFile {
 public:
  /// Creates the temporary file beside `path` for binary writing.
  /// @throws pccbf::Error (kOutput) naming the path if the folder is not writable.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream to write to; valid until Commit() or destruction.
  std::ostream& stream();

  /// Flushes and closes the temporary file and renames it onto the target path.
  /// @throws pccbf::Error (kOutput) naming the path and the reason if a write or the rename
  ///   failed (a full disk: "No space left on device").
  void Commit();

  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes `contents` to `path` through an AtomicFile.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace pccbf
