#include "common/output_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "common/error.hpp"

namespace pccbf {
namespace {

namespace fs = std::filesystem;

bool IsTemporaryOf(const std::string& name, const std::vector<std::string>& outputs) {
  for (const std::string& output : outputs) {
    const std::string prefix = "." + output + ".partial";
    if (name.compare(0, prefix.size(), prefix) == 0) return true;
  }
  return false;
}

}  // namespace

void CheckOutputFile(const std::string& option, const std::string& path) {
  const std::string what = option + " " + path;
  std::error_code error;
  PCCBF_THROW_UNLESS(!fs::is_directory(path, error), kConfig, what + ": is a folder; give the path of the file to write");
  const fs::path folder = fs::absolute(path, error).parent_path();
  PCCBF_THROW_UNLESS(fs::exists(folder, error), kConfig,
                     what + ": the folder " + folder.string() + " does not exist; create it first");
  PCCBF_THROW_UNLESS(fs::is_directory(folder, error), kConfig, what + ": " + folder.string() + " is not a folder");
  PCCBF_THROW_UNLESS(::access(folder.c_str(), W_OK) == 0, kConfig,
                     what + ": cannot write in " + folder.string() + " (" + std::strerror(errno) + ")");
}

void PrepareOutputFolder(const std::string& option, const std::string& dir, const std::vector<std::string>& outputs,
                         EarlierRun earlier_run) {
  const std::string what = option + " " + dir;
  std::error_code error;
  PCCBF_THROW_UNLESS(!fs::exists(dir, error) || fs::is_directory(dir, error), kConfig,
                     what + ": is a file, not a folder");
  fs::create_directories(dir, error);
  PCCBF_THROW_UNLESS(fs::is_directory(dir), kConfig,
                     what + ": cannot create the folder" + (error ? " (" + error.message() + ")" : std::string()));
  std::vector<fs::path> stale;
  std::vector<std::string> earlier;  // In the order of `outputs`, so that the message is stable.
  for (const std::string& output : outputs) {
    if (fs::symlink_status(fs::path(dir) / output, error).type() != fs::file_type::not_found) earlier.push_back(output);
  }
  if (!earlier.empty()) {
    PCCBF_THROW_UNLESS(earlier_run == EarlierRun::kReplace, kConfig,
                       what + ": holds the outputs of an earlier run (" + fmt::format("{}", fmt::join(earlier, ", ")) +
                           "); pass --force to replace them, or choose another folder");
    for (const std::string& output : earlier) stale.push_back(fs::path(dir) / output);
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (IsTemporaryOf(entry.path().filename().string(), outputs)) stale.push_back(entry.path());
  }
  for (const fs::path& path : stale) {
    fs::remove_all(path, error);
    PCCBF_THROW_UNLESS(!error, kOutput,
                       path.string() + ": cannot remove the output of an earlier run (" + error.message() + ")");
  }
}

}  // namespace pccbf
