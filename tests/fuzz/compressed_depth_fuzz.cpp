// libFuzzer target: the compressedDepth payload (replay/compressed_depth.hpp): the input is
// the format string, a newline, then the payload (12-byte header and PNG), decoded and checked.

#include <cmath>
#include <string>
#include <vector>

#include "replay/compressed_depth.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [format, payload] =
      pccbf::fuzz::SplitAt(std::string_view(reinterpret_cast<const char*>(data), size), "\n");
  const std::vector<std::uint8_t> bytes(payload.begin(), payload.end());
  const auto decoded = pccbf::replay::DecodeCompressedDepthPayload(std::string(format), bytes);
  if (decoded.ok()) {
    // As large as it says; metres ahead, ±inf (out of range) or NaN (no return).
    const pccbf::DepthFrame& frame = decoded.value();
    if (frame.depth_m.size() != static_cast<std::size_t>(frame.width_px) * frame.height_px) __builtin_trap();
    for (const float z_m : frame.depth_m) {
      if (!(z_m > 0.0f) && !std::isnan(z_m) && !std::isinf(z_m)) __builtin_trap();
    }
  }
  static_cast<void>(pccbf::replay::CheckCompressedDepthPayload(std::string(format), bytes));
  return 0;
}
