#include "pipeline/tracker_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void TrackerConfig::Validate() const {
  params::CheckOrder(params::Key(kSection, "averaging_frames"), averaging_frames,
                     params::Order::kLessOrEqual, params::Key(kSection, "history_size"), history_size,
                     "the history must hold the averaging window");
}

}  // namespace pccbf::pipeline
