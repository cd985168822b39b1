#pragma once

/// @file
/// Configuration of risk-point identification (paper §III-E, eqs. 9-12;
/// upstream-algorithms.md §4.2, §5, §6.2-§6.3): the ground-plane height band, static
/// forward/inverse detection, the historical set and its removal rule, and dynamic risk points.
///
/// Robot and obstacles meet in the ground plane: map points inside [band_min_z_m, band_max_z_m]
/// are projected onto it. The band runs from just above the floor to the robot's height plus a
/// margin, so overhanging parts (a table top) do not block the robot while their legs do.

#include "common/params/param_spec.hpp"

namespace pccbf::pipeline {

/// How a static collision along the previous prediction is detected.
enum class StaticDetection {
  kBarrier,     ///< Paper eq. (9): the first (forward) / last (inverse) step with h <= 0, delta_s.
  kThresholds,  ///< Upstream §5: forward within forward_threshold_m, inverse within inverse_threshold_m.
};

/// When a historical static risk point is dropped.
enum class HistoryRemoval {
  /// Direction-independent: behind the robot (along its heading) by more than
  /// history_margin_m, or farther than history_max_range_m.
  kBehindRobot,
  /// Upstream §6.2: when o.x < x_robot + history_margin_m (assumes motion along +x).
  kXAhead,
};

/// What the dynamic risk points are.
enum class DynamicRiskSource {
  kPointCloud,  ///< Paper eq. (11): per step k the nearest point of P_dyn,k violating delta_d.
  kKfCentre,    ///< Upstream §6.3: the KF-predicted obstacle centres, always constrained.
};

/// Which steps a dynamic obstacle near the previous prediction constrains.
enum class DynamicRows {
  kPerStep,  ///< Paper eq. (11): only the steps k where it is nearer than delta_d.
  /// Ours: every step 0..N-1 of a track nearer than delta_d at some step, and of one that was
  /// within the last dynamic_hold_s. Per-step rows move the conflict to the steps they leave
  /// free, and rows that vanish once a plan yields let the next plan drive into the walker
  /// (hallway closed loop).
  kWholeTrack,
};

/// Section `risk`.
struct RiskPointsConfig {
  static constexpr const char* kSection = "risk";

  double band_min_z_m = 0.05;  ///< Lowest map point that counts, m: just above the floor.
  /// Highest map point that counts, m: robot height plus a margin (Jackal 0.25 + 0.1).
  double band_max_z_m = 0.35;
  StaticDetection static_detection = StaticDetection::kBarrier;
  double forward_threshold_m = 0.533;  ///< Upstream forward detection distance, m.
  double inverse_threshold_m = 0.311;  ///< Upstream inverse detection distance, m.
  /// Upstream §5: inverse detection searches only the second half of the horizon (j > i).
  bool inverse_second_half_only = false;
  /// Upstream §5: slot 1 always holds the static point nearest to predicted step 1.
  bool use_nearest_step1_point = false;
  /// Upstream §5: a predicted state inside an occupied voxel becomes a risk point itself.
  bool use_occupied_state_point = false;
  /// Upstream §6.2 ignores the last slot (the inverse hit at the horizon end); the paper uses it.
  bool use_last_step = true;
  bool history_dedup = true;          ///< De-duplicate the historical set (upstream appends repeats).
  double history_dedup_cell_m = 0.1;  ///< Points in one cell of this size are one point, m.
  HistoryRemoval history_removal = HistoryRemoval::kBehindRobot;
  double history_margin_m = 0.3;      ///< Margin of the removal rule, m (upstream 0.3).
  double history_max_range_m = 5.0;   ///< kBehindRobot also drops points farther than this, m.
  DynamicRiskSource dynamic_source = DynamicRiskSource::kPointCloud;
  /// With dynamic_source point_cloud: per-step rows (the paper) or whole-track rows (ours).
  DynamicRows dynamic_rows = DynamicRows::kWholeTrack;
  /// With whole-track rows: a track stays constrained this long after it last came nearer than
  /// delta_d to a prediction, s.
  double dynamic_hold_s = 2.0;
  /// Ours: a solved plan is checked against the FTD map as the previous prediction is; when it
  /// meets a static or dynamic risk point its rows lack, that point is added and the NMPC solved
  /// again, at most this many times per tick. 0: the paper, which checks the previous prediction
  /// only, so a plan that swerves may run into what it was not constrained by.
  int plan_rechecks = 3;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("band_min_z_m", &band_min_z_m, Unit::kMeters, Range(-10, 10), "Height band bottom: just above the floor");
    a->Visit("band_max_z_m", &band_max_z_m, Unit::kMeters, Range(-10, 10), "Height band top: robot height + margin");
    a->Visit("static_detection", &static_detection, {{"barrier", StaticDetection::kBarrier}, {"thresholds", StaticDetection::kThresholds}},
             "Static collision test: eq. (9) barrier or upstream distance thresholds");
    a->Visit("forward_threshold_m", &forward_threshold_m, Unit::kMeters, Range::AboveTo(0, 10), "Upstream forward detection distance");
    a->Visit("inverse_threshold_m", &inverse_threshold_m, Unit::kMeters, Range::AboveTo(0, 10), "Upstream inverse detection distance");
    a->Visit("inverse_second_half_only", &inverse_second_half_only, "Upstream: inverse detection only in the horizon's second half");
    a->Visit("use_nearest_step1_point", &use_nearest_step1_point, "Upstream: nearest static point to step 1 is always a risk point");
    a->Visit("use_occupied_state_point", &use_occupied_state_point, "Upstream: a predicted state inside an occupied voxel is a risk point");
    a->Visit("use_last_step", &use_last_step, "Use the risk point of the horizon's last step (upstream ignores it)");
    a->Visit("history_dedup", &history_dedup, "De-duplicate the historical risk-point set");
    a->Visit("history_dedup_cell_m", &history_dedup_cell_m, Unit::kMeters, Range::AboveTo(0, 10), "De-duplication cell size");
    a->Visit("history_removal", &history_removal, {{"behind_robot", HistoryRemoval::kBehindRobot}, {"x_ahead", HistoryRemoval::kXAhead}},
             "Historical point removal: behind the robot (paper) or upstream x-based");
    a->Visit("history_margin_m", &history_margin_m, Unit::kMeters, Range(0, 10), "Margin of the history removal rule");
    a->Visit("history_max_range_m", &history_max_range_m, Unit::kMeters, Range::AboveTo(0, 1000), "behind_robot also drops points this far");
    a->Visit("dynamic_source", &dynamic_source, {{"point_cloud", DynamicRiskSource::kPointCloud}, {"kf_centre", DynamicRiskSource::kKfCentre}},
             "Dynamic risk points: eq. (11) point cloud or upstream KF centres");
    a->Visit("dynamic_rows", &dynamic_rows, {{"per_step", DynamicRows::kPerStep}, {"whole_track", DynamicRows::kWholeTrack}},
             "point_cloud rows: per_step (eq. 11) or every step of a conflicting track (ours)");
    a->Visit("dynamic_hold_s", &dynamic_hold_s, Unit::kSeconds, Range(0, 1000), "whole_track: a conflicting track stays constrained this long");
    a->Visit("plan_rechecks", &plan_rechecks, Unit::kCount, Range(0, 20), "Re-solves per tick when the plan meets a risk point its rows lack (0: paper)");
  }

  /// Rule: band_min_z_m < band_max_z_m.
  /// @throws pccbf::Error (kConfig).
  void Validate() const;
};

}  // namespace pccbf::pipeline
