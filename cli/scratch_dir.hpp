#pragma once

// A scratch folder for a benchmark's replays (their timeline and ticks files), removed with
// its contents on destruction.

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "common/error.hpp"

namespace pccbf::cli {

class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "pccbf-bench-XXXXXX").string();
    PCCBF_THROW_UNLESS(mkdtemp(pattern.data()) != nullptr, kInput,
                       "bench: cannot create a temporary folder under " +
                           std::filesystem::temp_directory_path().string());
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace pccbf::cli
