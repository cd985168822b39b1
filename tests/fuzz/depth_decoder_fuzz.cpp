// libFuzzer target: the depth decoders (replay/decode_depth.hpp) on the bytes of a
// sensor_msgs/Image (32FC1, 16UC1, any encoding) or, when the first byte is odd, a
// sensor_msgs/CompressedImage (compressedDepth), both decoded and only checked.

#include <cmath>

#include "replay/decode_depth.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const pccbf::replay::RawMessage message = pccbf::fuzz::ImageMessageOf(data, size);
  const auto decoded = pccbf::replay::DecodeDepth(message);
  if (decoded.ok()) {
    const pccbf::DepthFrame& frame = decoded.value();
    // The frame is as large as it says, and every value is metres ahead, +inf (beyond range),
    // -inf (nearer than the minimum range) or NaN (no return), as pipeline/inputs.hpp promises.
    if (frame.depth_m.size() != static_cast<std::size_t>(frame.width_px) * frame.height_px) __builtin_trap();
    for (const float z_m : frame.depth_m) {
      if (!(z_m > 0.0f) && !std::isnan(z_m) && !std::isinf(z_m)) __builtin_trap();
    }
  }
  static_cast<void>(pccbf::replay::CheckDepth(message));
  return 0;
}
