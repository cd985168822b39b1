// libFuzzer target: recorded person detections (replay/decode_detections.hpp) on bytes
// declared as vision_msgs/Detection2DArray with its real stored definition and MD5, so that
// the schema walker reads them field by field.

#include <cmath>

#include "replay/decode_detections.hpp"
#include "samples/internal/detection_array_message.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace detections = pccbf::samples::internal;
  static pccbf::replay::DetectionDecoder decoder;
  static const auto type = std::make_shared<const pccbf::replay::ConnectionType>(pccbf::replay::ConnectionType{
      detections::kDetection2DArrayType, detections::kDetection2DArrayMd5, detections::Detection2DArrayDefinition()});
  const auto decoded = decoder.Decode(pccbf::fuzz::MessageOf(data, size, type));
  if (!decoded.ok()) return 0;
  // What decodes is a usable box: finite, with a size >= 0.
  for (const pccbf::Detection2D& box : decoded.value().boxes) {
    if (!(std::isfinite(box.x_min_px) && std::isfinite(box.y_min_px) && box.width_px >= 0.0 && box.height_px >= 0.0 &&
          std::isfinite(box.width_px) && std::isfinite(box.height_px))) {
      __builtin_trap();
    }
  }
  return 0;
}
