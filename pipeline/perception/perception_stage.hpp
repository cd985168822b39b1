#pragma once

/// @file
/// Stages 1 and 2 of the pipeline (DESIGN.md §3; paper §III-A) wired together: the occupancy
/// voxel map, the detectors (U-depth, DBSCAN, YOLO-Fusion), the ensemble, tracking, dynamic
/// classification, and the removal of dynamic obstacles from the static map.
///
/// The stage owns the map, the tracks and, when detector.person_source is `fastestdet`, the
/// network. Time is passed in with the frames; the clock is read only to report how long the
/// parts took (DetectionSummary). The replay may call the
/// two halves at their own timer periods (upstream: map 0.05 s, detection 0.033 s) or Step()
/// once per depth frame.
///
/// Usage:
///   PerceptionStage perception(configs);
///   PerceptionOutput out = perception.Step({depth, camera, odom, &people, nullptr});

#include <memory>
#include <vector>

#include "pipeline/camera_config.hpp"
#include "pipeline/classifier_config.hpp"
#include "pipeline/depth_projection_config.hpp"
#include "pipeline/detector_config.hpp"
#include "pipeline/inputs.hpp"
#include "pipeline/occupancy_map_config.hpp"
#include "pipeline/perception/obstacle_tracker.hpp"
#include "pipeline/perception/occupancy_map.hpp"
#include "pipeline/perception/perception_types.hpp"
#include "pipeline/tracker_config.hpp"

namespace pccbf::pipeline {

/// The config sections the perception stages read.
struct PerceptionConfigs {
  CameraConfig camera;
  DepthProjectionConfig depth;
  OccupancyMapConfig map;
  DetectorConfig detector;
  TrackerConfig tracker;
  ClassifierConfig classifier;
};

/// One tick's inputs. References are borrowed for the call only.
struct PerceptionInputs {
  const DepthFrame& depth;
  const CameraModel& camera;       ///< Intrinsics must match the depth frame's size.
  const OdometrySample& odometry;  ///< Robot pose X_WB at (or nearest before) the depth stamp.
  /// The latest recorded person boxes (person_source bag); null when none arrived yet.
  const Detections2D* people = nullptr;
  /// The colour frame (person_source fastestdet); null when none.
  const ColorFrame* color = nullptr;
  /// Whether `people` arrived since the last tick; older boxes serve a tick only while
  /// detector.person_boxes_reuse_s allows.
  bool people_are_new = true;
};

/// What the detection half found in one frame, for diagnostics and the bench.
struct DetectionSummary {
  int num_projected = 0;   ///< Detector depth points.
  int num_filtered = 0;    ///< Points after the voxel filter.
  int num_u_depth = 0;     ///< U-depth boxes.
  int num_dbscan = 0;      ///< DBSCAN boxes.
  int num_yolo = 0;        ///< YOLO-Fusion boxes.
  int num_people_2d = 0;   ///< 2-D person boxes used.
  int num_fused = 0;       ///< Boxes after the ensemble.
  int num_tracks = 0;
  /// Wall times of this frame's parts, s, for reports only (they change no result): FastestDet
  /// (0 unless person_source is fastestdet); projection, voxel filter, the three detectors and
  /// the ensemble; tracking; classification with the removal of dynamic regions from the map.
  double person_detector_cost_s = 0.0;
  double detection_cost_s = 0.0;
  double tracking_cost_s = 0.0;
  double classification_cost_s = 0.0;
};

class PerceptionStage {
 public:
  /// @throws pccbf::Error (kInput) when person_source is fastestdet and the model cannot be
  /// loaded. The configs must have passed their Validate().
  explicit PerceptionStage(const PerceptionConfigs& configs);
  ~PerceptionStage();
  PerceptionStage(PerceptionStage&&) noexcept;
  PerceptionStage& operator=(PerceptionStage&&) noexcept;

  /// Stage 1: integrates the depth frame into the occupancy map.
  IntegrateSummary UpdateMap(const PerceptionInputs& inputs);

  /// Stage 2: detects, tracks and classifies; removes dynamic obstacles from the map. Returns
  /// the dynamic obstacles and P_dyn,0 (static_occupied_W is left empty).
  PerceptionOutput DetectAndTrack(const PerceptionInputs& inputs);

  /// Both stages, then the static occupied voxel centres.
  PerceptionOutput Step(const PerceptionInputs& inputs);

  const OccupancyMap& map() const;
  const ObstacleTracker& tracker() const;
  const DetectionSummary& last_detection() const;
  /// The detector's fused boxes of the last DetectAndTrack(), in W.
  const std::vector<DetectedBox>& last_fused_boxes() const;
  /// The 2-D person boxes the last DetectAndTrack() used, in the colour frame's pixels (the
  /// bag's or FastestDet's, per detector.person_source).
  const Detections2D& last_people() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
