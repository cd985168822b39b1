// libFuzzer target: sensor_msgs/CameraInfo bytes (replay/decode_camera_info.hpp), decoded and,
// when they decode, checked for distortion.

#include <sensor_msgs/CameraInfo.h>

#include <cmath>

#include "replay/decode_camera_info.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto decoded = pccbf::replay::DecodeCameraInfo(
      pccbf::fuzz::MessageOf(data, size, pccbf::fuzz::TypeOf<sensor_msgs::CameraInfo>()));
  if (!decoded.ok()) return 0;
  // What decodes can serve a projection: finite, positive focal lengths.
  const pccbf::CameraIntrinsics& k = decoded.value().intrinsics;
  if (!(k.fx_px > 0.0 && k.fy_px > 0.0 && std::isfinite(k.fx_px) && std::isfinite(k.fy_px) && std::isfinite(k.cx_px) &&
        std::isfinite(k.cy_px))) {
    __builtin_trap();
  }
  static_cast<void>(pccbf::replay::DistortionProblem(decoded.value()));
  return 0;
}
