#include "pipeline/classifier_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void ClassifierConfig::Validate() const {
  using params::Key;
  params::CheckOrder(Key(kSection, "force_dynamic_frames"), force_dynamic_frames,
                     params::Order::kLessOrEqual, Key(kSection, "force_dynamic_range"),
                     force_dynamic_range, "the count cannot exceed its window");
  params::CheckRule(dynamic_from_yolo || dynamic_from_voting || dynamic_from_free_space,
                    Key(kSection, "dynamic_from_voting"), "false",
                    "with classifier.dynamic_from_yolo and dynamic_from_free_space also false nothing can be dynamic");
}

}  // namespace pccbf::pipeline
