#pragma once

/// @file
/// The detour (config section `detour`, detour_config.hpp): when the robot has stood still
/// short of the goal, a path is searched on the static map and the NMPC is given sub-goals
/// along it until the straight line to the goal is clear.
///
/// The search: an 8-connected A* (octile distance) on a grid of detour.cell_m over the robot
/// and the goal plus detour.search_margin_m, where cells within detour.clearance_m of a static
/// point (projected to the ground) are blocked and cells outside the grid are not entered. A
/// start or goal in a blocked cell moves to the nearest free one. Unknown space counts as free.
///
/// Each tick of a detour the sub-goal is the farthest path point, up to detour.lookahead_m of
/// path beyond the point nearest the robot, that the robot reaches in a straight line without
/// coming closer to a static point than delta_s (or than it is), with the heading from the
/// robot to it: the NMPC then has no obstacle between the robot and its goal. The detour ends when the
/// grid's straight line from the robot to the goal is clear, when the sub-goal reaches the
/// path's end, or after detour.max_time_s; the robot must then stall again for a new one.
///
/// Deterministic: the result depends on the inputs only (ties of A* break on the cell index).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "pipeline/detour_config.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/planning/planning_types.hpp"

namespace pccbf::pipeline {

/// The grid of blocked cells a detour is searched on.
struct DetourGrid {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  ///< Corner of cell (0, 0).
  double cell_m = 0.05;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> blocked;  ///< width * height, row-major in y.

  /// The cell of `p`, or -1 outside the grid.
  int CellOf(const Eigen::Vector2d& p) const;
  Eigen::Vector2d CentreOf(int cell) const;
  /// True when every cell the segment crosses (sampled at half a cell) is inside and free.
  bool LineIsFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
};

/// The grid around `from` and `to` with the cells near `obstacles_W` blocked.
DetourGrid MakeDetourGrid(const std::vector<Eigen::Vector3d>& obstacles_W, const Eigen::Vector2d& from,
                          const Eigen::Vector2d& to, const DetourConfig& config);

/// Cell centres from (the free cell nearest) `from` to `to`; empty when no path exists.
std::vector<Eigen::Vector2d> FindDetourPath(const DetourGrid& grid, const Eigen::Vector2d& from,
                                            const Eigen::Vector2d& to);

/// The stall watch and the detour state of one planner.
class Detour {
 public:
  /// `barrier_radius_m`: the CBF's static radius delta_s.
  Detour(const DetourConfig& config, double barrier_radius_m);

  /// The goal for this tick's NMPC: `goal`, or a sub-goal while a detour runs. `static_W` is
  /// the FTD map's static cloud.
  UnicycleState GoalFor(TimeNs now_ns, const UnicycleState& x0, const UnicycleState& goal,
                        const std::vector<Eigen::Vector3d>& static_W);

  bool active() const { return active_; }
  /// Starts the stall watch again: a tick the fallback drove (the NMPC found no plan, so the
  /// robot brakes) is not a stall of the fixed-goal cost.
  void RestartStallWatch() { history_.clear(); }

 private:
  struct Sample {
    TimeNs t_ns;
    Eigen::Vector2d position_m;
  };

  bool Stalled(TimeNs now_ns, const Eigen::Vector2d& p, const Eigen::Vector2d& goal) const;
  bool StraightMoveIsClear(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                           const std::vector<Eigen::Vector2d>& points) const;

  DetourConfig config_;
  double barrier_radius_m_;
  std::deque<Sample> history_;
  bool active_ = false;
  TimeNs started_ns_ = 0;
  DetourGrid grid_;
  std::vector<Eigen::Vector2d> path_;
};

}  // namespace pccbf::pipeline
