#include "render/render_config.hpp"

#include <string>
#include <utility>

#include "common/params/check.hpp"

namespace pccbf::render {

void RenderConfig::Validate() const {
  using params::Key;
  params::CheckRule(width_px % 2 == 0, Key(kSection, "width_px"), std::to_string(width_px),
                    "must be even (yuv420p video)");
  params::CheckRule(height_px % 2 == 0, Key(kSection, "height_px"), std::to_string(height_px),
                    "must be even (yuv420p video)");
  params::CheckRule(height_px - text_strip_height_px >= 64, Key(kSection, "text_strip_height_px"),
                    std::to_string(text_strip_height_px),
                    "must leave at least 64 px of render.height_px = " + std::to_string(height_px) +
                        " for the views");
  const std::pair<const char*, const std::string*> colors[] = {
      {"background_color", &background_color},
      {"grid_color", &grid_color},
      {"static_risk_color", &static_risk_color},
      {"dynamic_risk_color", &dynamic_risk_color},
      {"trajectory_color", &trajectory_color},
      {"previous_trajectory_color", &previous_trajectory_color},
      {"dynamic_point_color", &dynamic_point_color},
      {"box_color", &box_color},
      {"robot_color", &robot_color},
      {"goal_color", &goal_color}};
  for (const auto& [field, value] : colors) {
    params::CheckRule(params::IsHexColor(*value), Key(kSection, field), "\"" + *value + "\"",
                      "a colour is written #rrggbb");
  }
  params::CheckOrder(Key(kSection, "map_min_z_m"), map_min_z_m, params::Order::kLess,
                     Key(kSection, "map_max_z_m"), map_max_z_m, "the colour scale needs a height range");
}

}  // namespace pccbf::render
