#pragma once

/// @file
/// Configuration of the DCBF-NMPC baseline (pipeline/baselines/dcbf_nmpc.hpp; Zeng, Zhang,
/// Sreenath, "Safety-critical model predictive control with discrete-time control barrier
/// function", ACC 2021): how the static map is clustered into ellipses. The NMPC itself (cost,
/// horizon, Ipopt) is section `mpc` and `solver`, its barrier form and gamma section `cbf`,
/// the inflation of static and dynamic ellipses cbf.delta_s_m and cbf.delta_d_m, exactly as
/// for the paper's method, so that the two differ only in how obstacles are represented.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// Section `dcbf_nmpc`.
struct DcbfNmpcConfig {
  static constexpr const char* kSection = "dcbf_nmpc";

  /// DBSCAN radius on the static map's points in the height band (projected), m, (0, 5].
  double cluster_radius_m = 0.3;
  /// DBSCAN core-point count (itself included), [1, 1000]. 1 keeps every voxel: a thin leg is
  /// one or two voxels.
  int cluster_min_points = 1;
  /// Static points farther than this from the robot are not clustered, m, (0, 100]: beyond the
  /// horizon's reach (mpc.horizon * mpc.dt_s * robot.max_linear_mps) plus a margin.
  double max_range_m = 5.0;
  /// Smallest semi-axis of a fitted ellipse before inflation, m, (0, 10]: half a voxel.
  double min_semi_axis_m = 0.05;
  /// At most this many static ellipses, the nearest (by centre) first, [1, 1000].
  int max_ellipses = 16;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("cluster_radius_m", &cluster_radius_m, Unit::kMeters, Range::AboveTo(0, 5),
             "DBSCAN radius on the static map in the height band");
    a->Visit("cluster_min_points", &cluster_min_points, Unit::kCount, Range(1, 1000), "DBSCAN core-point count");
    a->Visit("max_range_m", &max_range_m, Unit::kMeters, Range::AboveTo(0, 100),
             "Static points beyond this range are not clustered");
    a->Visit("min_semi_axis_m", &min_semi_axis_m, Unit::kMeters, Range::AboveTo(0, 10),
             "Smallest ellipse semi-axis before inflation");
    a->Visit("max_ellipses", &max_ellipses, Unit::kCount, Range(1, 1000),
             "Most static ellipses constrained, nearest first");
  }

  /// No cross-field rule.
  void Validate() const {}
};

}  // namespace pccbf::pipeline
