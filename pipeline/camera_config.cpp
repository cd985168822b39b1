#include "pipeline/camera_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void CameraConfig::Validate() const {
  using params::CheckOrder;
  using params::Key;
  using params::Order;
  CheckOrder(Key(kSection, "min_depth_m"), min_depth_m, Order::kLess, Key(kSection, "max_depth_m"),
             max_depth_m, "the valid depth range must not be empty");
  CheckOrder(Key(kSection, "cx_px"), cx_px, Order::kLessOrEqual, Key(kSection, "width_px"), width_px,
             "the principal point lies inside the image");
  CheckOrder(Key(kSection, "cy_px"), cy_px, Order::kLessOrEqual, Key(kSection, "height_px"), height_px,
             "the principal point lies inside the image");
}

}  // namespace pccbf::pipeline
