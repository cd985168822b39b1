#include "render/render_config.hpp"

#include <string>
#include <utility>

#include "common/params/check.hpp"

namespace pccbf::render {

void RenderConfig::Validate() const {
  using params::Key;
  const std::pair<const char*, const std::string*> colors[] = {
      {"background_color", &background_color},
      {"static_risk_color", &static_risk_color},
      {"dynamic_risk_color", &dynamic_risk_color},
      {"trajectory_color", &trajectory_color}};
  for (const auto& [field, value] : colors) {
    params::CheckRule(params::IsHexColor(*value), Key(kSection, field), "\"" + *value + "\"",
                      "a colour is written #rrggbb");
  }
  params::CheckOrder(Key(kSection, "map_min_z_m"), map_min_z_m, params::Order::kLess,
                     Key(kSection, "map_max_z_m"), map_max_z_m, "the colour scale needs a height range");
}

}  // namespace pccbf::render
