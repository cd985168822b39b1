// libFuzzer target: the YAML parameter loader (common/params/yaml_layer.hpp) on pccbf's whole
// parameter tree (analysis/parameters.hpp), as `--config FILE` applies it: over the paper
// profile, then the range checks and every stage's validity check.

#include <string>

#include "analysis/parameters.hpp"
#include "common/error.hpp"
#include "common/params/yaml_layer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    pccbf::analysis::ResolvedParameters resolved({"paper"});
    pccbf::params::ParamTable& table = resolved.mutable_table();
    pccbf::params::ApplyYamlText(std::string(reinterpret_cast<const char*>(data), size),
                                 pccbf::params::LayerOrigin{"fuzz.yaml", "file:fuzz.yaml", true}, &table);
    table.CheckRanges();
    resolved.values().Validate();
  } catch (const pccbf::Error&) {
    // A config with a mistake: the expected answer, one line naming the key.
  }
  return 0;
}
