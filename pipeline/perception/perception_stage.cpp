#include "pipeline/perception/perception_stage.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "pipeline/perception/box_fusion.hpp"
#include "pipeline/perception/dbscan_detector.hpp"
#include "pipeline/perception/depth_projection.hpp"
#include "pipeline/perception/dynamic_classifier.hpp"
#include "pipeline/perception/fastestdet.hpp"
#include "pipeline/perception/u_depth_detector.hpp"
#include "pipeline/perception/voxel_filter.hpp"
#include "pipeline/perception/yolo_fusion.hpp"

namespace pccbf::pipeline {

struct PerceptionStage::Impl {
  explicit Impl(const PerceptionConfigs& c)
      : configs(c), map(c.map), tracker(c.tracker), depth_history(2 * c.classifier.frame_gap + 1) {
    if (c.detector.person_source == PersonSource::kFastestDet) {
      FastestDetOptions options;
      options.model_path = c.detector.model_path;
      options.input_size_px = c.detector.model_input_px;
      options.score_threshold = c.detector.score_threshold;
      options.nms_iou_threshold = c.detector.nms_iou;
      options.person_only = false;  // YOLO-Fusion keeps detector.person_class_id.
      fastestdet.emplace(options);
    }
  }

  PerceptionConfigs configs;
  OccupancyMap map;
  ObstacleTracker tracker;
  std::optional<FastestDet> fastestdet;
  Detections2D last_people;
  std::vector<DetectedBox> yolo;  // The latest YOLO-Fusion boxes.
  Detections2D mask_people;       // The latest person boxes received, in depth pixels.
  DetectionSummary summary;
  std::vector<DetectedBox> fused;
  // The dynamic obstacles coasting at coasting_stamp_ns (the latest tracking tick).
  std::vector<MovingBox> coasting_movers;
  TimeNs coasting_stamp_ns = 0;
  // The detector's depth of the newest frames, for voting's hidden points: twice the frame
  // gap, so that a track that missed a few ticks still finds its old entry's frame.
  DepthHistory depth_history;
};

PerceptionStage::PerceptionStage(const PerceptionConfigs& configs) : impl_(std::make_unique<Impl>(configs)) {}
PerceptionStage::~PerceptionStage() = default;
PerceptionStage::PerceptionStage(PerceptionStage&&) noexcept = default;
PerceptionStage& PerceptionStage::operator=(PerceptionStage&&) noexcept = default;

namespace {

// The person boxes in depth-image pixels drawn into a copy of the depth image as no-return
// borders of `thickness_px` (the upstream visualisation side effect, §3.1).
DepthFrame EraseBoxBorders(const DepthFrame& depth, const Detections2D& people, int thickness_px) {
  DepthFrame copy = depth;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int half = thickness_px / 2;
  for (const Detection2D& b : people.boxes) {
    const int u0 = static_cast<int>(b.x_min_px), v0 = static_cast<int>(b.y_min_px);
    const int u1 = static_cast<int>(b.x_min_px + b.width_px);
    const int v1 = static_cast<int>(b.y_min_px + b.height_px);
    for (int v = v0 - half; v <= v1 + half; ++v) {
      for (int u = u0 - half; u <= u1 + half; ++u) {
        if (u < 0 || v < 0 || u >= copy.width_px || v >= copy.height_px) continue;
        const bool on_border = std::abs(u - u0) <= half || std::abs(u - u1) <= half || std::abs(v - v0) <= half ||
                               std::abs(v - v1) <= half;
        if (on_border) copy.depth_m[static_cast<std::size_t>(v) * copy.width_px + u] = nan;
      }
    }
  }
  return copy;
}

// Wall time since construction, for DetectionSummary's costs only.
class SectionClock {
 public:
  double Seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Takes out the points for which is_held(i) is true; their returns are held.
template <typename IsHeld>
void HoldPoints(const IsHeld& is_held, DepthPoints* points) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points->size(); ++i) {
    if (is_held(i)) {
      if (points->is_hit[i] != 0) points->held_W.push_back(points->points_W[i]);
      continue;
    }
    points->points_W[kept] = points->points_W[i];
    points->is_hit[kept] = points->is_hit[i];
    if (!points->is_assumed_free.empty()) points->is_assumed_free[kept] = points->is_assumed_free[i];
    points->depth_m[kept] = points->depth_m[i];
    points->pixel_u[kept] = points->pixel_u[i];
    points->pixel_v[kept] = points->pixel_v[i];
    ++kept;
  }
  points->points_W.resize(kept);
  points->is_hit.resize(kept);
  if (!points->is_assumed_free.empty()) points->is_assumed_free.resize(kept);
  points->depth_m.resize(kept);
  points->pixel_u.resize(kept);
  points->pixel_v.resize(kept);
}

}  // namespace

IntegrateSummary PerceptionStage::UpdateMap(const PerceptionInputs& in) {
  const PerceptionConfigs& c = impl_->configs;
  const Eigen::Isometry3d X_WC = in.odometry.X_WB * in.camera.X_BC;
  DepthPoints points = ProjectDepth(in.depth, in.camera.intrinsics, X_WC, MapDepthSampling(c.depth, c.camera, c.map));
  const Detections2D& people = impl_->mask_people;
  const double age_s = 1e-9 * static_cast<double>(in.depth.stamp_ns - people.stamp_ns);
  const bool mask_people =
      c.map.people_mask_max_age_s > 0.0 && !people.boxes.empty() && std::abs(age_s) <= c.map.people_mask_max_age_s;
  // A coasting mover is partly out of view, not gone: what the view still holds of him (a
  // walker beside the robot, one the detectors lost at the image's edge) is held, neither
  // mapped nor cleared, in his free region moved on to this frame.
  std::vector<Box3> coasting_regions;
  const double coast_dt_s = 1e-9 * static_cast<double>(in.depth.stamp_ns - impl_->coasting_stamp_ns);
  for (MovingBox mover : impl_->coasting_movers) {
    mover.box.center_m.head<2>() += coast_dt_s * mover.velocity_mps;
    coasting_regions.push_back(FreeRegionOfBox(mover, c.map));
  }
  if (mask_people || !coasting_regions.empty()) {
    HoldPoints(
        [&](std::size_t i) {
          if (mask_people && PersonBoxAt(people.boxes, points.pixel_u[i], points.pixel_v[i], 0.0) >= 0) return true;
          for (const Box3& region : coasting_regions) {
            if (region.Contains(points.points_W[i])) return true;
          }
          return false;
        },
        &points);
  }
  return impl_->map.Integrate(points);
}

PerceptionOutput PerceptionStage::DetectAndTrack(const PerceptionInputs& in) {
  const PerceptionConfigs& c = impl_->configs;
  DetectionSummary& summary = impl_->summary;
  summary = DetectionSummary{};
  const Eigen::Isometry3d X_BC =
      c.detector.use_own_extrinsic ? ExtrinsicToIsometry(c.detector.extrinsic) : in.camera.X_BC;
  const Eigen::Isometry3d X_WC = in.odometry.X_WB * X_BC;

  // The 2-D person boxes of this tick.
  Detections2D people;
  people.stamp_ns = in.depth.stamp_ns;
  int color_w = 0, color_h = 0;
  bool fresh = false;  // Boxes of this tick, not an absence of them.
  const bool boxes_serve = in.people != nullptr &&
                           (in.people_are_new || 1e-9 * static_cast<double>(in.depth.stamp_ns - in.people->stamp_ns) <=
                                                     c.detector.person_boxes_reuse_s);
  if (c.detector.person_source == PersonSource::kBag && boxes_serve) {
    people = *in.people;
    fresh = true;
  } else if (c.detector.person_source == PersonSource::kFastestDet && in.color != nullptr) {
    fresh = true;
    const SectionClock clock;
    people = impl_->fastestdet->Detect(*in.color);
    summary.person_detector_cost_s = clock.Seconds();
    color_w = in.color->width_px;
    color_h = in.color->height_px;
  }
  // Upstream (§3.5) keeps the last YOLO-Fusion boxes, in W, through an empty message.
  const bool keep_stale_yolo = c.detector.keep_stale_yolo_boxes && people.boxes.empty();
  impl_->last_people = people;
  if (fresh) {
    impl_->mask_people.stamp_ns = people.stamp_ns;
    impl_->mask_people.boxes = PersonBoxesInDepthPixels(people, in.depth.width_px, in.depth.height_px, color_w, color_h,
                                                        c.detector.person_class_id);
  }
  summary.num_people_2d = static_cast<int>(people.boxes.size());

  const SectionClock detection_clock;
  const DepthFrame* depth = &in.depth;
  DepthFrame erased;
  if (c.detector.yolo_border_erase_px > 0 && !people.boxes.empty()) {
    erased = EraseBoxBorders(in.depth, people, c.detector.yolo_border_erase_px);
    depth = &erased;
  }
  const DepthSampling detector_sampling = DetectorDepthSampling(c.detector, c.camera);
  const DepthPoints points = ProjectDepth(*depth, in.camera.intrinsics, X_WC, detector_sampling);
  const bool asks_hidden = c.classifier.dynamic_from_voting && c.classifier.voting_skips_hidden_points;
  if (asks_hidden) {
    impl_->depth_history.Add(in.depth.stamp_ns, points, detector_sampling);
  }
  const FilteredPoints kept = FilterVoxels(points, DetectorVoxelFilterSettings(c.detector, c.camera));
  const std::vector<Eigen::Vector3d>& filtered_W = kept.points_W;

  const std::vector<DetectedBox> dbscan = DetectDbscanBoxes(filtered_W, c.detector);
  const std::vector<DetectedBox> u_depth =
      DetectUDepthBoxes(*depth, in.camera.intrinsics, X_WC, c.detector, c.camera.detector_depth_scale);
  if (!keep_stale_yolo) {
    impl_->yolo = DetectYoloFusionBoxes(people, points, kept, in.depth.width_px, in.depth.height_px, color_w, color_h,
                                        c.detector, &impl_->map);
  }
  const std::vector<DetectedBox>& yolo = impl_->yolo;
  const std::vector<Box3> movers =
      c.detector.movers_confirm_single_depth_box
          ? impl_->tracker.MoverBoxesInView(in.depth.stamp_ns, points.view, X_WC.translation().z(),
                                            c.detector.mover_min_speed_mps)
          : std::vector<Box3>{};
  impl_->fused = FuseDetections(u_depth, dbscan, yolo, X_WC.translation(), c.detector, movers);
  summary.num_projected = static_cast<int>(points.size());
  summary.num_filtered = static_cast<int>(kept.size());
  summary.num_u_depth = static_cast<int>(u_depth.size());
  summary.num_dbscan = static_cast<int>(dbscan.size());
  summary.num_yolo = static_cast<int>(yolo.size());
  summary.num_fused = static_cast<int>(impl_->fused.size());
  summary.detection_cost_s = detection_clock.Seconds();

  const SectionClock tracking_clock;
  if (impl_->fused.empty()) {
    impl_->tracker.MissedTick();
  }
  impl_->tracker.Update(in.depth.stamp_ns, impl_->fused, X_WC, points.view);
  summary.num_tracks = static_cast<int>(impl_->tracker.tracks().size());
  summary.tracking_cost_s = tracking_clock.Seconds();
  const SectionClock classification_clock;

  PerceptionOutput out;
  out.stamp_ns = in.depth.stamp_ns;
  out.dynamic_obstacles =
      ClassifyTracks(&impl_->tracker.mutable_tracks(), filtered_W, c.classifier, c.tracker, &impl_->map,
                     asks_hidden ? &impl_->depth_history : nullptr);
  std::vector<MovingBox> dynamic_boxes;
  impl_->coasting_movers.clear();
  impl_->coasting_stamp_ns = in.depth.stamp_ns;
  for (const DynamicObstacle& o : out.dynamic_obstacles) {
    if (!o.coasting) {
      dynamic_boxes.push_back({o.box, o.velocity_mps});
    } else if (c.map.hold_coasting_movers) {
      impl_->coasting_movers.push_back({o.box, o.velocity_mps});
    }
    out.dynamic_points_W.insert(out.dynamic_points_W.end(), o.points_W.begin(), o.points_W.end());
  }
  impl_->map.AddDynamicBoxes(dynamic_boxes);
  out.frame_points_W = filtered_W;
  summary.classification_cost_s = classification_clock.Seconds();
  return out;
}

PerceptionOutput PerceptionStage::Step(const PerceptionInputs& inputs) {
  UpdateMap(inputs);
  PerceptionOutput out = DetectAndTrack(inputs);
  out.static_occupied_W = impl_->map.OccupiedCentres();
  return out;
}

const OccupancyMap& PerceptionStage::map() const { return impl_->map; }
const ObstacleTracker& PerceptionStage::tracker() const { return impl_->tracker; }
const DetectionSummary& PerceptionStage::last_detection() const { return impl_->summary; }
const std::vector<DetectedBox>& PerceptionStage::last_fused_boxes() const { return impl_->fused; }

const Detections2D& PerceptionStage::last_people() const { return impl_->last_people; }

}  // namespace pccbf::pipeline
