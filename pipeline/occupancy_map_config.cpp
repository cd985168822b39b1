#include "pipeline/occupancy_map_config.hpp"

#include "common/params/check.hpp"

namespace pccbf::pipeline {

void OccupancyMapConfig::Validate() const {
  using params::CheckOrder;
  using params::Key;
  using params::Order;
  CheckOrder(Key(kSection, "p_min"), p_min, Order::kLess, Key(kSection, "p_occ"), p_occ,
             "a free voxel must be able to become occupied");
  CheckOrder(Key(kSection, "p_occ"), p_occ, Order::kLessOrEqual, Key(kSection, "p_max"), p_max,
             "the upper clamp must reach the occupied level");
}

}  // namespace pccbf::pipeline
