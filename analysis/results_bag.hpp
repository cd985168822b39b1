#pragma once

/// @file
/// `results.bag` of a replay (DESIGN.md §5, `--results-bag`): what the replayed planner saw
/// and decided, as standard ROS 1 messages at the ticks' bag times (header stamp and receive
/// time), in the odometry frame `odom`, to open in RViz or Foxglove beside the field bag:
/// - `/pccbf/path_predict` (nav_msgs/Path): the optimised trajectory x_0..x_N;
/// - `/pccbf/markers` (visualization_msgs/MarkerArray): static risk points (blue cubes, ns
///   `static_risk`), dynamic risk points (purple cubes, ns `dynamic_risk`) and the tracked
///   boxes (red, ns `tracks`, id = track id); each tick's array starts with a DELETEALL;
/// - `/pccbf/ftd_clouds` (sensor_msgs/PointCloud2): the predicted dynamic clouds P_dyn,k, fields
///   x, y, z (float32) and step k (int32).
/// One message per topic per planned tick. The bag appears whole or not at all: it is written
/// under a hidden temporary name (removed on SIGINT/SIGTERM) and renamed by Close().

#include <memory>
#include <string>

#include "analysis/planner_tick.hpp"

namespace pccbf::analysis {

class ResultsBagWriter {
 public:
  /// @throws pccbf::Error (kOutput) when the bag cannot be created.
  explicit ResultsBagWriter(std::string path);
  ~ResultsBagWriter();
  ResultsBagWriter(const ResultsBagWriter&) = delete;
  ResultsBagWriter& operator=(const ResultsBagWriter&) = delete;

  /// Writes the tick's messages (nothing for a tick that did not plan).
  void Write(const PlannerTick& tick);

  /// Closes the bag and moves it into place.
  /// @throws pccbf::Error (kOutput) when it cannot be written (a full disk) or moved.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::analysis
