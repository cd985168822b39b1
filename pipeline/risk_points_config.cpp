#include "pipeline/risk_points_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void RiskPointsConfig::Validate() const {
  params::CheckOrder(params::Key(kSection, "band_min_z_m"), band_min_z_m, params::Order::kLess,
                     params::Key(kSection, "band_max_z_m"), band_max_z_m,
                     "the height band must not be empty");
}

}  // namespace pccbf::pipeline
