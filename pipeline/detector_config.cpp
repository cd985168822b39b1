#include "pipeline/detector_config.hpp"

#include <string>

#include "common/params/check.hpp"

namespace pccbf::pipeline {

const char* PersonSourceName(PersonSource source) {
  switch (source) {
    case PersonSource::kAuto:
      return "auto";
    case PersonSource::kBag:
      return "bag";
    case PersonSource::kFastestDet:
      return "fastestdet";
    case PersonSource::kNone:
      return "none";
  }
  return "?";
}

PersonSourceChoice ResolvePersonSource(PersonSource configured, const std::string& model_path,
                                       bool bag_has_detections, bool bag_has_color) {
  const std::string key = std::string("detector.person_source ") + PersonSourceName(configured) + ": ";
  switch (configured) {
    case PersonSource::kAuto:
      if (bag_has_detections) return {PersonSource::kBag, key + "the bag's recorded person boxes"};
      if (!bag_has_color) return {PersonSource::kNone, key + "no recorded boxes and no colour image, so no person boxes"};
      if (model_path.empty()) {
        return {PersonSource::kNone, key + "no recorded boxes, and FastestDet has no detector.model_path, so no person boxes"};
      }
      return {PersonSource::kFastestDet, key + "no recorded boxes, so FastestDet on the colour images"};
    case PersonSource::kBag:
      return {PersonSource::kBag, key + (bag_has_detections ? "the bag's recorded person boxes"
                                                            : "the bag has no recorded boxes, so no person boxes")};
    case PersonSource::kFastestDet:
      return {PersonSource::kFastestDet, key + (bag_has_color ? "FastestDet on the colour images"
                                                              : "no colour image, so FastestDet sees nothing")};
    case PersonSource::kNone:
      return {PersonSource::kNone, key + "no person boxes"};
  }
  return {PersonSource::kNone, key};
}

void DetectorConfig::Validate() const {
  using params::Key;
  params::CheckRule(person_source != PersonSource::kFastestDet || !model_path.empty(),
                    Key(kSection, "model_path"), "\"\"",
                    "detector.person_source fastestdet needs an ONNX model file");
  params::CheckOrder(Key(kSection, "uv_min_depth_m"), uv_min_depth_m, params::Order::kLess,
                     Key(kSection, "uv_max_depth_m"), uv_max_depth_m, "the U-depth range must not be empty");
  params::CheckRule(uv_blur_rows % 2 == 1, Key(kSection, "uv_blur_rows"), std::to_string(uv_blur_rows),
                    "a Gaussian kernel size must be odd");
  params::CheckRule(uv_blur_cols % 2 == 1, Key(kSection, "uv_blur_cols"), std::to_string(uv_blur_cols),
                    "a Gaussian kernel size must be odd");
}

}  // namespace pccbf::pipeline
