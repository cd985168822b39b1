#include "pipeline/depth_projection_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void DepthProjectionConfig::Validate() const {
  params::CheckRule(no_return != DepthPixelRule::kClamp, params::Key(kSection, "no_return"), "clamp",
                    "a pixel without a return has no depth to clamp; use skip or free_ray");
}

}  // namespace pccbf::pipeline
