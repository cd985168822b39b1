#include "pipeline/detector_config.hpp"

#include <string>

#include "common/params/check.hpp"

namespace pccbf::pipeline {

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
