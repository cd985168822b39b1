#include "pipeline/robot_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void RobotConfig::Validate() const {
  params::CheckOrder(params::Key(kSection, "min_linear_mps"), min_linear_mps, params::Order::kLess,
                     params::Key(kSection, "max_linear_mps"), max_linear_mps,
                     "the linear speed bounds must leave a range");
}

}  // namespace pccbf::pipeline
