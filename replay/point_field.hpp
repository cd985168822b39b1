#pragma once

/// @file
/// One field of a sensor_msgs/PointCloud2 layout, for the bags pccbf writes (samples' field
/// runs, a replay's results.bag).

#include <sensor_msgs/PointField.h>

#include <cstdint>

namespace pccbf::replay {

/// A field of one element named `name` at byte `offset`, of `datatype` (PointField::FLOAT32, ...).
inline sensor_msgs::PointField PointFieldOf(const char* name, std::uint32_t offset, std::uint8_t datatype) {
  sensor_msgs::PointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = datatype;
  field.count = 1;
  return field;
}

}  // namespace pccbf::replay
