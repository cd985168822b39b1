#include "common/data_dir.hpp"

#include <system_error>

namespace pccbf {
namespace fs = std::filesystem;

fs::path ShippedDataDir() {
  std::error_code error;
  const fs::path binary = fs::read_symlink("/proc/self/exe", error);
  const fs::path binary_dir = error ? fs::current_path() : binary.parent_path();
  const fs::path installed = (binary_dir / ".." / "share" / "pccbf").lexically_normal();
  const fs::path build_tree = binary_dir / "share" / "pccbf";
  for (const fs::path& candidate : {installed, build_tree}) {
    if (fs::is_directory(candidate, error)) return candidate;
  }
  return installed;
}

fs::path ShippedFastestDetModel() {
  return ShippedDataDir() / "models" / "fastestdet" / "FastestDet.onnx";
}

}  // namespace pccbf
