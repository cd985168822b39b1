#pragma once

// Helpers shared by the tests: fixture paths, a temporary folder, and running a program as a
// separate process with its exit status and output captured.

#include <filesystem>
#include <string>
#include <vector>

namespace pccbf::testing {

/// Absolute path of a file in the source tree, e.g. "models/fastestdet/images/fastestdet-1.jpg".
std::filesystem::path SourcePath(const std::string& relative);

/// Absolute path of a vendored real ROS 1 bag under tests/fixtures/rosbag_js/ (Apache-2.0).
std::string FixtureBag(const std::string& name);

/// Absolute path of the built pccbf binary.
std::filesystem::path PccbfBinary();

/// A fresh folder under the system temporary folder, removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// How a child process ended.
struct ProcessResult {
  int exit_code = -1;       ///< Exit code when it exited normally, else -1.
  int signal = 0;           ///< The signal that ended it, 0 if it exited normally.
  bool timed_out = false;   ///< True if it was killed for running past the time limit.
  std::string out;          ///< Everything it wrote to stdout.
  std::string err;          ///< Everything it wrote to stderr.
};

/// Runs `argv[0]` with the arguments, no shell involved, stdin from /dev/null, and kills it
/// after `timeout_s` seconds.
ProcessResult RunProcess(const std::vector<std::string>& argv, double timeout_s = 120.0);

/// RunProcess in `working_dir` (the caller's when empty).
ProcessResult RunProcessIn(const std::filesystem::path& working_dir,
                           const std::vector<std::string>& argv, double timeout_s = 120.0);

/// Absolute path of the build folder (where `cmake --install` reads from).
std::filesystem::path BuildDir();

/// RunProcess with the pccbf binary prepended.
ProcessResult RunPccbf(const std::vector<std::string>& args, double timeout_s = 120.0);

/// Splits text into lines without their newline characters.
std::vector<std::string> SplitLines(const std::string& text);

}  // namespace pccbf::testing
