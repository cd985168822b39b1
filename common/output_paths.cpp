#include "common/output_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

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

void PrepareOutputFolder(const std::string& option, const std::string& dir, const std::vector<std::string>& outputs) {
  const std::string what = option + " " + dir;
  std::error_code error;
  PCCBF_THROW_UNLESS(!fs::exists(dir, error) || fs::is_directory(dir, error), kConfig,
                     what + ": is a file, not a folder");
  fs::create_directories(dir, error);
  PCCBF_THROW_UNLESS(fs::is_directory(dir), kConfig,
                     what + ": cannot create the folder" + (error ? " (" + error.message() + ")" : std::string()));
  std::vector<fs::path> stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    bool own = IsTemporaryOf(name, outputs);
    for (const std::string& output : outputs) own = own || name == output;
    if (own) stale.push_back(entry.path());
  }
  for (const fs::path& path : stale) {
    fs::remove_all(path, error);
    PCCBF_THROW_UNLESS(!error, kInput,
                       path.string() + ": cannot remove the output of an earlier run (" + error.message() + ")");
  }
}

}  // namespace pccbf
