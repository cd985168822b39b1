// libFuzzer target: the colour decoders (replay/decode_color.hpp) on the bytes of a
// sensor_msgs/Image (any encoding) or, when the first byte is odd, a
// sensor_msgs/CompressedImage (jpeg, png), both decoded and only checked.

#include "replay/decode_color.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const pccbf::replay::RawMessage message = pccbf::fuzz::ImageMessageOf(data, size);
  const auto decoded = pccbf::replay::DecodeColor(message);
  if (decoded.ok()) {
    // The frame is as large as it says: 3 bytes (B, G, R) per pixel.
    const pccbf::ColorFrame& frame = decoded.value();
    if (frame.bgr.size() != static_cast<std::size_t>(frame.width_px) * frame.height_px * 3) __builtin_trap();
  }
  static_cast<void>(pccbf::replay::CheckColor(message));
  return 0;
}
