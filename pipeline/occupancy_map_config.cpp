#include "pipeline/occupancy_map_config.hpp"

#include <algorithm>

#include "common/params/check.hpp"
#include "common/params/param_table.hpp"

namespace pccbf::pipeline {

void OccupancyMapConfig::Validate() const {
  using params::CheckOrder;
  using params::CheckRule;
  using params::Key;
  using params::Order;
  CheckOrder(Key(kSection, "p_min"), p_min, Order::kLess, Key(kSection, "p_occ"), p_occ,
             "a free voxel must be able to become occupied");
  CheckOrder(Key(kSection, "p_occ"), p_occ, Order::kLessOrEqual, Key(kSection, "p_max"), p_max,
             "the upper clamp must reach the occupied level");
  if (follow_robot) {
    const double narrowest_m = std::min(size_x_m, size_y_m);
    CheckRule(2.0 * recentre_distance_m < narrowest_m, Key(kSection, "recentre_distance_m"),
              params::NumberText(recentre_distance_m),
              "with map.follow_robot the window must keep the camera inside: twice this must be "
              "less than map.size_x_m and map.size_y_m (narrowest " + params::NumberText(narrowest_m) + " m)");
  }
}

}  // namespace pccbf::pipeline
