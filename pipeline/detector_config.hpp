#pragma once

/// @file
/// Configuration of dynamic obstacle detection (paper §III-A, upstream-algorithms.md §3.1-§3.6):
/// the detector's own depth sampling, the voxel filter, the DBSCAN, U-depth and YOLO-Fusion
/// detectors, their ensemble, and the 2-D person detector (recorded boxes or FastestDet).

#include <string>

#include "common/params/param_spec.hpp"
#include "pipeline/camera_config.hpp"
#include "pipeline/depth_projection_config.hpp"

namespace pccbf::pipeline {

/// How DBSCAN compares a neighbour distance with its epsilon.
enum class DbscanMetric {
  kEuclidean,  ///< neighbour iff distance <= epsilon (epsilon in m; paper).
  kSquared,    ///< neighbour iff squared distance <= epsilon (epsilon in m^2; upstream quirk §7.2.11).
};

/// Which point stands for a kept voxel of the detector's voxel filter.
enum class VoxelRepresentative {
  /// The point that brings the count to voxel_min_points, on a grid centred on the camera
  /// (upstream). It lies anywhere in its voxel and the grid moves with the camera, so a static
  /// surface's points jump by up to a voxel between frames and point voting sees motion.
  kFillingPoint,
  /// The mean of the voxel's points, on a grid fixed in W: a static surface's points stay
  /// within millimetres from frame to frame.
  kCentroid,
};

/// Where the 2-D person boxes come from.
enum class PersonSource {
  /// The bag's boxes when it has them, else FastestDet. The replay run resolves it with
  /// ResolvePersonSource before building PerceptionStage, which takes a resolved source.
  kAuto,
  kBag,         ///< Boxes recorded in the bag (vision_msgs/Detection2DArray).
  kFastestDet,  ///< FastestDet through OpenCV DNN on the colour frames (model_path).
  kNone,        ///< No person boxes: YOLO-Fusion is off.
};

/// "auto", "bag", "fastestdet" or "none", as the key spells it.
const char* PersonSourceName(PersonSource source);

/// The person source a run uses, and why.
struct PersonSourceChoice {
  PersonSource source = PersonSource::kNone;  ///< Never kAuto.
  std::string reason;  ///< e.g. "detector.person_source auto: the bag has recorded boxes".
};

/// Resolves detector.person_source for a bag: kAuto takes the bag's boxes when it has a
/// detections topic, else FastestDet when it has colour images and model_path is set, else
/// none. An explicit bag, fastestdet or none is kept as it is (bag on a bag without boxes, or
/// fastestdet without colour, then finds nothing to use; the reason says so).
PersonSourceChoice ResolvePersonSource(PersonSource configured, const std::string& model_path,
                                       bool bag_has_detections, bool bag_has_color);

/// Section `detector`.
struct DetectorConfig {
  static constexpr const char* kSection = "detector";

  int margin_px = 2;    ///< Image border skipped, px (upstream depth_filter_margin 2).
  int skip_px = 2;      ///< Sample every n-th row and column (upstream depth_skip_pixel 2).
  /// Pixels beyond camera.max_depth_m: skipped (paper); upstream clamps them to the maximum,
  /// where they still count. Clamped returns of a wall at 8 m pile up at 5 m, and the
  /// range-normalised voxel filter (voxel_range_fraction) lets them through as a phantom box.
  DepthPixelRule too_far = DepthPixelRule::kSkip;
  double range_half_m = 5.0;      ///< Half-size of the sensing cube around the camera, m (±5 m).
  /// Points below this height are dropped as floor, m. Upstream 0.0 with a too-low extrinsic;
  /// with the true camera height the floor needs 0.1 (upstream §7.3).
  double ground_height_m = 0.1;
  double voxel_size_m = 0.1;      ///< Voxel filter cell, m (upstream 0.1).
  int voxel_min_points = 15;      ///< A voxel is kept at this count (voxel_occupied_thresh 15).
  /// The point that stands for a kept voxel: its centroid (paper profile) or the point that
  /// filled it (upstream).
  VoxelRepresentative voxel_representative = VoxelRepresentative::kCentroid;
  /// Range-normalised voxel count, [0, 1]: far voxels need this fraction of what a face
  /// squarely in view gives when that is under voxel_min_points; 0 = fixed count (upstream).
  double voxel_range_fraction = 0.3;
  DbscanMetric dbscan_metric = DbscanMetric::kEuclidean;
  int dbscan_min_points = 10;     ///< minPts including the point itself (upstream 10).
  /// Neighbour radius, m (euclidean) or squared radius, m^2 (squared). Paper profile: the
  /// upstream effective radius sqrt(0.1) = 0.316 m; upstream: 0.1 squared.
  double dbscan_epsilon = 0.31622776601683794;
  int yolo_dbscan_min_points = 10;   ///< YOLO-Fusion point filter minPts (upstream 10).
  /// YOLO-Fusion filter radius, as dbscan_epsilon: sqrt(0.05) = 0.224 m; upstream 0.05 squared.
  double yolo_dbscan_epsilon = 0.22360679774997896;
  /// YOLO-Fusion's person among the clusters in a box. 0: the largest cluster (paper §III-A,
  /// upstream). > 0: the nearest cluster whose top pixel row lies within this share of the
  /// (shrunk) box's height of its top edge, as a person's head does; the largest if none does.
  /// The largest is often what stands in front of a distant walker (a cylinder) or behind a
  /// near one (a wall), and the walker's velocity then goes to a static solid.
  double yolo_cluster_top_ratio = 0.15;
  /// With yolo_cluster_top_ratio: a cluster at whose depth the box would be shorter than this is
  /// not the person (it stands in front of a farther one, beyond the depth's reach), m; boxes
  /// cut by the image's top or bottom edge are exempt. 0 = no such test. 1.2 m: a standing
  /// adult or older child; FastestDet boxes 0.9-1.0 m cylinders as people, which 1.0 let pass.
  double yolo_person_min_height_m = 1.2;
  /// With yolo_cluster_top_ratio: a cluster whose highest point lies lower than this above the
  /// world's z = 0 (the floor) is not a person, m; boxes cut by the image's top edge are exempt.
  /// 0 = no such test. FastestDet's loose box around a 0.9 m cylinder 4.5 m ahead spans 1.20 m
  /// at the cylinder's depth, and passes the test above; its points reach 0.86 m. 1.0 m stays
  /// below a 1.2 m child's head.
  double yolo_person_min_top_m = 1.0;
  /// YOLO-Fusion: a person cluster with more than this share of its points in voxels the static
  /// map holds occupied is mapped structure (a wall, a table) under a false box, not a person,
  /// and gives no person box. A walker's points land in space the map saw free or never saw,
  /// since person boxes keep their points out of the map (their share is 0 as measured on the
  /// built-in worlds; a cylinder under a FastestDet box had 0.47). 1 = no such test (upstream).
  double yolo_static_map_max_ratio = 0.3;
  double min_box_width_m = 0.1;   ///< x and y box widths are floored at this, m.
  double iou_threshold = 0.05;    ///< Ensemble match needs a 3-D IoU above this (upstream 0.05).
  /// A YOLO box matching nothing is kept as a new obstacle only this far or farther, m (upstream 3).
  double yolo_overwrite_distance_m = 3.0;
  double yolo_max_distance_m = 5.0;  ///< YOLO boxes centred farther than this are ignored, m.
  int yolo_box_shrink_px = 0;        ///< A point belongs to a box shrunk by this on every side, px (upstream 10).
  /// ... or by this share of the box's width and height, if more: a fixed 10 px keeps only the
  /// middle half of a person 2.5 m away (47 px wide), too few points to cluster in one piece.
  double yolo_box_shrink_ratio = 0.05;
  /// Two person boxes lifted onto one body (some point of one within the YOLO DBSCAN radius of
  /// some point of the other) are one person: the box with more points stays. A walker seen
  /// through a farther person's box is split between both boxes' pixels; upstream (false) lifts
  /// him twice, and the smaller copy became a dynamic track of its own.
  bool yolo_merge_duplicate_people = true;
  /// A person that the depth detectors found too takes YOLO-Fusion's box and points (paper:
  /// the precise person box); upstream unites both boxes, which takes in whatever the depth
  /// clusters merged with the person (a table leg beside them).
  bool person_box_from_yolo = true;
  /// A YOLO box nearer than yolo_overwrite_distance_m that overlaps no U-depth/DBSCAN pair is
  /// still a person when it mutually matches (IoU > iou_threshold) a U-depth or a DBSCAN box
  /// left unpaired: a person the two depth detectors see differently, as one cut off by the
  /// edge of the view at arm's length. Upstream drops it (§3.6: "within 3 m a person is dynamic
  /// only if UV and DBSCAN also found it"), and the robot goes blind to a person it is about to
  /// touch.
  bool yolo_confirms_single_depth_box = true;
  /// A DBSCAN box left unpaired still continues a dynamic track when it mutually matches the
  /// track's box moved on to this frame and wholly in view (IoU > iou_threshold; a track cut by
  /// the image's edge coasts instead) and its footprint is no larger
  /// than that box's plus mover_box_margin_m along x and y (heights differ: a YOLO-Fusion box
  /// may hold only the upper body). The U-depth map loses a lone walker from about 4 m
  /// on (his blurred cells stay short of uv_min_line_length), so without it a person walking
  /// ahead of the robot drops out of tracking while DBSCAN still sees him whole. Upstream drops
  /// every unpaired depth box.
  bool movers_confirm_single_depth_box = true;
  /// How much larger along x and y than the mover's box a DBSCAN box may be to continue it, m:
  /// a cluster that took in the wall he walks beside is not him.
  double mover_box_margin_m = 0.3;
  /// A dynamic track that no person box ever named is continued so only while its filter speed
  /// is at least this, m/s: a box beside a wall that a passing walker's occlusion made look like
  /// a mover stands still once he has passed, and is not carried on as one.
  double mover_min_speed_mps = 0.3;
  /// Upstream quirk (§3.1): YOLO rectangles are drawn into the depth image as zero depth with
  /// this thickness before detection, px; 0 = off (paper).
  int yolo_border_erase_px = 0;
  /// Upstream quirk (§3.5): through an empty YOLO message the previous YOLO-Fusion boxes stay,
  /// as they were lifted (in W, with their points), until a message with boxes.
  bool keep_stale_yolo_boxes = false;
  /// Upstream (§3.6): a person box the fusion makes from a YOLO box carries no points and a zero
  /// point spread, which the association's features (0.5 #points, 0.5 spread) and later point
  /// voting see; ours keeps the YOLO-Fusion or depth box's points.
  bool person_boxes_without_points = false;
  /// Recorded person boxes also serve the ticks after the one they arrived for while they are
  /// at most this old (depth stamp - their stamp), s; 0 = only the tick after they arrive.
  /// Upstream uses the latest message whatever its age (1e9). 0.2 s bridges a tick without a
  /// message (transport jitter, or a detector slower than the depth camera): measured on
  /// comparison, crossing and a hallway world at 15 and 7.5 Hz detections, it kept tracks
  /// alive (hallway, 7.5 Hz: false dynamic tracks 13 -> 6, first seen to dynamic p95
  /// 2.06 -> 0.57 s), while a 0.2 s old box moves a walker by at most a box's width.
  double person_boxes_reuse_s = 0.2;
  /// Where person boxes come from; auto: the bag's when it has them, else FastestDet.
  PersonSource person_source = PersonSource::kAuto;
  /// Upstream quirk (§1.3): recorded Detection2D `bbox.center` holds the top-left corner.
  bool bag_center_is_top_left = false;
  std::string model_path;            ///< FastestDet ONNX file (person_source fastestdet).
  int model_input_px = 352;          ///< FastestDet square input size, px (upstream §9: 352).
  double score_threshold = 0.65;     ///< Keep boxes scoring above this (upstream node 0.65).
  double nms_iou = 0.45;             ///< Class-wise NMS IoU (upstream 0.45).
  int person_class_id = 0;           ///< COCO class that counts as a person.
  /// Upstream quirk (§3, §7.2.15): the detector uses its own extrinsic, not camera.extrinsic.
  bool use_own_extrinsic = false;
  /// The detector's extrinsic when use_own_extrinsic (upstream body_to_camera (0.065, 0.01, 0.12)).
  CameraExtrinsicConfig extrinsic{0.065, 0.01, 0.12, -1.5707963267948966, 0.0, -1.5707963267948966};
  double uv_min_depth_m = 0.01;      ///< U-depth: nearest depth counted, m (10 mm).
  double uv_max_depth_m = 5.0;       ///< U-depth: farthest depth counted, m (raycast length).
  int uv_row_downsample = 3;         ///< U-map rows = image rows / this (upstream 3).
  double uv_col_scale = 0.5;         ///< The depth image is resized to this width ratio first.
  int uv_threshold_point = 3;        ///< A U-map cell is interesting at >= 3x3 = 9 counts.
  int uv_threshold_line = 5;         ///< A run is a line if its sum > this x its max.
  int uv_min_line_length = 10;       ///< A run is a line if longer than this, cells.
  int uv_min_box_area = 25;          ///< Merged U-boxes smaller than this are dropped, cells.
  double uv_occlusion_factor = 1.3;  ///< far = near + factor x depth extent.
  int uv_vertical_run_px = 15;       ///< Rows below a pixel that must stay in [near, far], px.
  int uv_blur_rows = 5;              ///< Gaussian blur kernel rows of the U-map (upstream 9).
  int uv_blur_cols = 9;              ///< Gaussian blur kernel columns of the U-map (upstream 5).
  double uv_blur_sigma = 10.0;       ///< Gaussian blur sigma, cells.
  /// The width resize: nearest neighbour (ours), or upstream's OpenCV linear on its uint16
  /// image (§3.4), which averages column pairs with a pixel without a return counted as 0, so
  /// a return beside a hole reads half its depth.
  bool uv_resize_linear = false;
  /// A merged U-box's area: its cells, columns x rows (ours), or upstream's cv::Rect of its
  /// corner cells (§3.4), (columns - 1) x (rows - 1), in which a one-row box has area 0.
  bool uv_area_from_edges = false;
  /// The box's bottom row: the last row of the bottommost run of uv_vertical_run_px rows in
  /// range (ours: the run shows the obstacle down to there), or its first row (upstream §3.4).
  bool uv_bottom_below_run = true;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    const Range kLength = Range::AboveTo(0, 100);
    const Range kPoints = Range(1, 100000);
    const params::Choices<DbscanMetric> metrics = {{"euclidean", DbscanMetric::kEuclidean},
                                                   {"squared", DbscanMetric::kSquared}};
    a->Visit("margin_px", &margin_px, Unit::kPixels, Range(0, 1000), "Image border skipped by the detector");
    a->Visit("skip_px", &skip_px, Unit::kPixels, Range(1, 100), "Detector samples every n-th row and column");
    a->Visit("too_far", &too_far, {{"skip", DepthPixelRule::kSkip}, {"clamp", DepthPixelRule::kClamp}},
             "Pixels beyond camera.max_depth_m: skip|clamp (upstream clamp)");
    a->Visit("range_half_m", &range_half_m, Unit::kMeters, kLength, "Half-size of the sensing cube around the camera");
    a->Visit("ground_height_m", &ground_height_m, Unit::kMeters, Range(-10, 10), "Points below this height are floor");
    a->Visit("voxel_size_m", &voxel_size_m, Unit::kMeters, Range::AboveTo(0, 2), "Voxel filter cell size");
    a->Visit("voxel_min_points", &voxel_min_points, Unit::kCount, kPoints, "Voxel filter: points per cell to keep it");
    a->Visit("voxel_representative", &voxel_representative,
             {{"centroid", VoxelRepresentative::kCentroid}, {"filling_point", VoxelRepresentative::kFillingPoint}},
             "A kept voxel's point: centroid|filling_point (upstream: the point reaching the count)");
    a->Visit("voxel_range_fraction", &voxel_range_fraction, Unit::kRatio, Range(0, 1),
             "Far voxels need this fraction of a square-on face's points instead; 0 = fixed count");
    a->Visit("dbscan_metric", &dbscan_metric, metrics, "DBSCAN epsilon is a distance (euclidean) or squared distance");
    a->Visit("dbscan_min_points", &dbscan_min_points, Unit::kCount, kPoints, "DBSCAN minPts, the point itself included");
    a->Visit("dbscan_epsilon", &dbscan_epsilon, Unit::kNone, Range::AboveTo(0, 10), "DBSCAN epsilon (m, or m^2 when squared)");
    a->Visit("yolo_dbscan_min_points", &yolo_dbscan_min_points, Unit::kCount, kPoints, "YOLO-Fusion DBSCAN minPts");
    a->Visit("yolo_dbscan_epsilon", &yolo_dbscan_epsilon, Unit::kNone, Range::AboveTo(0, 10), "YOLO-Fusion DBSCAN epsilon (as dbscan_epsilon)");
    a->Visit("min_box_width_m", &min_box_width_m, Unit::kMeters, Range(0, 10), "Box x and y widths are floored at this");
    a->Visit("iou_threshold", &iou_threshold, Unit::kRatio, Range(0, 1), "Ensemble match needs a 3-D IoU above this");
    a->Visit("yolo_overwrite_distance_m", &yolo_overwrite_distance_m, Unit::kMeters, Range(0, 100), "Unmatched YOLO boxes kept from this distance on");
    a->Visit("yolo_max_distance_m", &yolo_max_distance_m, Unit::kMeters, kLength, "YOLO boxes centred farther are ignored");
    a->Visit("yolo_cluster_top_ratio", &yolo_cluster_top_ratio, Unit::kRatio, Range(0, 1),
             "YOLO-Fusion keeps the nearest cluster reaching this near the box top; 0 = the largest (paper, upstream)");
    a->Visit("yolo_person_min_height_m", &yolo_person_min_height_m, Unit::kMeters, Range(0, 5),
             "YOLO-Fusion: a cluster where the box spans less than this height is not the person");
    a->Visit("yolo_person_min_top_m", &yolo_person_min_top_m, Unit::kMeters, Range(0, 5),
             "YOLO-Fusion: a cluster whose highest point is lower than this above the floor is not a person");
    a->Visit("yolo_static_map_max_ratio", &yolo_static_map_max_ratio, Unit::kRatio, Range(0, 1),
             "YOLO-Fusion: a cluster with more of its points in occupied static-map voxels is structure; 1 = off");
    a->Visit("yolo_box_shrink_px", &yolo_box_shrink_px, Unit::kPixels, Range(0, 1000), "Point-in-box test shrinks the box by this");
    a->Visit("yolo_box_shrink_ratio", &yolo_box_shrink_ratio, Unit::kRatio, Range(0, 0.45), "... or by this share of its width and height, if more");
    a->Visit("yolo_merge_duplicate_people", &yolo_merge_duplicate_people,
             "Person boxes lifted onto the same person are one, the one with more points (upstream: both)");
    a->Visit("person_box_from_yolo", &person_box_from_yolo, "A matched person takes YOLO-Fusion's box (upstream: the union with the depth box)");
    a->Visit("yolo_confirms_single_depth_box", &yolo_confirms_single_depth_box,
             "A near YOLO box matching one unpaired U-depth or DBSCAN box is a person (upstream: dropped)");
    a->Visit("movers_confirm_single_depth_box", &movers_confirm_single_depth_box,
             "An unpaired DBSCAN box matching a dynamic track's moved-on box continues it (upstream: dropped)");
    a->Visit("mover_box_margin_m", &mover_box_margin_m, Unit::kMeters, Range(0, 10),
             "... when its footprint is at most this much larger along x and y than the track's box");
    a->Visit("mover_min_speed_mps", &mover_min_speed_mps, Unit::kMps, Range(0, 10),
             "... and, for a track no person box named, while it moves at least this fast");
    a->Visit("yolo_border_erase_px", &yolo_border_erase_px, Unit::kPixels, Range(0, 100), "Upstream quirk: zero-depth box borders; 0 = off");
    a->Visit("keep_stale_yolo_boxes", &keep_stale_yolo_boxes, "Upstream quirk: an empty YOLO message keeps the old 3-D boxes");
    a->Visit("person_boxes_without_points", &person_boxes_without_points, "Upstream: a fused person box carries no points");
    a->Visit("person_boxes_reuse_s", &person_boxes_reuse_s, Unit::kSeconds, Range(0, 1e9),
             "Recorded person boxes serve later ticks up to this age; 0 = only the tick after they arrive");
    a->Visit("person_source", &person_source,
             {{"auto", PersonSource::kAuto}, {"bag", PersonSource::kBag},
              {"fastestdet", PersonSource::kFastestDet}, {"none", PersonSource::kNone}},
             "2-D person boxes: auto (the bag's if any, else FastestDet), bag, fastestdet or none");
    a->Visit("bag_center_is_top_left", &bag_center_is_top_left, "Upstream quirk: recorded bbox.center is the top-left corner");
    a->Visit("model_path", &model_path, "FastestDet ONNX model file (person_source fastestdet)");
    a->Visit("model_input_px", &model_input_px, Unit::kPixels, Range(32, 4096), "FastestDet square input size");
    a->Visit("score_threshold", &score_threshold, Unit::kRatio, Range(0, 1), "FastestDet keeps boxes scoring above this");
    a->Visit("nms_iou", &nms_iou, Unit::kRatio, Range(0, 1), "FastestDet class-wise NMS IoU");
    a->Visit("person_class_id", &person_class_id, Unit::kCount, Range(0, 79), "COCO class index that counts as a person");
    a->Visit("use_own_extrinsic", &use_own_extrinsic, "Upstream quirk: detector uses detector.extrinsic, not camera's");
    a->Section("extrinsic", &extrinsic);
    a->Visit("uv_min_depth_m", &uv_min_depth_m, Unit::kMeters, Range(0, 100), "U-depth: nearest depth counted");
    a->Visit("uv_max_depth_m", &uv_max_depth_m, Unit::kMeters, kLength, "U-depth: farthest depth counted");
    a->Visit("uv_row_downsample", &uv_row_downsample, Unit::kCount, Range(1, 100), "U-map depth bins = image rows / this");
    a->Visit("uv_col_scale", &uv_col_scale, Unit::kRatio, Range::AboveTo(0, 1), "Depth image width ratio before the U-map");
    a->Visit("uv_threshold_point", &uv_threshold_point, Unit::kCount, Range(1, 100), "U-map cell is interesting at this squared count");
    a->Visit("uv_threshold_line", &uv_threshold_line, Unit::kCount, Range(1, 1000), "Line if run sum > this times run max");
    a->Visit("uv_min_line_length", &uv_min_line_length, Unit::kCount, Range(1, 10000), "Line if the run is longer than this");
    a->Visit("uv_min_box_area", &uv_min_box_area, Unit::kCount, Range(1, 1000000), "Merged U-boxes need this area, cells");
    a->Visit("uv_occlusion_factor", &uv_occlusion_factor, Unit::kNone, Range(1, 10), "far = near + factor x depth extent");
    a->Visit("uv_vertical_run_px", &uv_vertical_run_px, Unit::kPixels, Range(1, 1000), "Rows that must stay inside [near, far]");
    a->Visit("uv_blur_rows", &uv_blur_rows, Unit::kCount, Range(1, 99), "U-map Gaussian kernel rows (odd)");
    a->Visit("uv_blur_cols", &uv_blur_cols, Unit::kCount, Range(1, 99), "U-map Gaussian kernel columns (odd)");
    a->Visit("uv_blur_sigma", &uv_blur_sigma, Unit::kNone, Range::AboveTo(0, 1000), "U-map Gaussian sigma, cells");
    a->Visit("uv_resize_linear", &uv_resize_linear,
             "U-depth width resize: linear with holes as 0 (upstream), else nearest neighbour");
    a->Visit("uv_area_from_edges", &uv_area_from_edges,
             "U-box area as (columns - 1) x (rows - 1) (upstream's cv::Rect), else columns x rows");
    a->Visit("uv_bottom_below_run", &uv_bottom_below_run,
             "U-depth box bottom: the end of the bottommost in-range run, else its start (upstream)");
  }

  /// Rules: person_source fastestdet needs model_path; uv_min_depth_m < uv_max_depth_m; the
  /// U-map blur kernel sizes are odd.
  /// @throws pccbf::Error (kConfig) naming the key, the value and the rule.
  void Validate() const;
};

}  // namespace pccbf::pipeline
