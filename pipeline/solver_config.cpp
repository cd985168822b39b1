#include "pipeline/solver_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void SolverConfig::Validate() const {
  params::CheckOrder(params::Key(kSection, "tol"), tol, params::Order::kLessOrEqual,
                     params::Key(kSection, "acceptable_tol"), acceptable_tol,
                     "the acceptable level cannot be stricter than tol");
}

}  // namespace pccbf::pipeline
