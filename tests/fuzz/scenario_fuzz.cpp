// libFuzzer target: the scenario loader (samples/scenario.hpp) on YAML text.

#include <string>

#include "common/error.hpp"
#include "samples/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    static_cast<void>(
        pccbf::samples::ParseScenario(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml"));
  } catch (const pccbf::Error&) {
    // A scenario with a mistake: the expected answer, one line naming the key.
  }
  return 0;
}
