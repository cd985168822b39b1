#include "pipeline/cbf_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void CbfConfig::Validate() const {
  params::CheckOrder(params::Key(kSection, "delta_s_m"), delta_s_m, params::Order::kLessOrEqual,
                     params::Key(kSection, "delta_d_m"), delta_d_m, "delta_d >= delta_s, eq. (12)");
}

}  // namespace pccbf::pipeline
