#include "pipeline/perception/yolo_fusion.hpp"

#include <algorithm>

#include "pipeline/perception/dbscan.hpp"
#include "pipeline/perception/dbscan_detector.hpp"

namespace pccbf::pipeline {

int PersonBoxAt(const std::vector<Detection2D>& people, double u_px, double v_px,
                double shrink_px, double shrink_ratio) {
  for (int j = static_cast<int>(people.size()) - 1; j >= 0; --j) {
    const Detection2D& b = people[j];
    const double su = std::max(shrink_px, shrink_ratio * b.width_px);
    const double sv = std::max(shrink_px, shrink_ratio * b.height_px);
    if (u_px >= b.x_min_px + su && u_px <= b.x_min_px + b.width_px - su &&
        v_px >= b.y_min_px + sv && v_px <= b.y_min_px + b.height_px - sv) {
      return j;
    }
  }
  return -1;
}

std::vector<Detection2D> PersonBoxesInDepthPixels(const Detections2D& people, int depth_width_px,
                                                  int depth_height_px, int color_width_px,
                                                  int color_height_px, int person_class_id) {
  const double sx = color_width_px > 0 ? double(depth_width_px) / color_width_px : 1.0;
  const double sy = color_height_px > 0 ? double(depth_height_px) / color_height_px : 1.0;
  std::vector<Detection2D> boxes;
  for (const Detection2D& d : people.boxes) {
    if (d.class_id != person_class_id) continue;
    boxes.push_back({d.x_min_px * sx, d.y_min_px * sy, d.width_px * sx, d.height_px * sy,
                     d.score, d.class_id});
  }
  return boxes;
}

std::vector<DetectedBox> DetectYoloFusionBoxes(const Detections2D& people,
                                               const DepthPoints& points,
                                               const FilteredPoints& filtered,
                                               int depth_width_px, int depth_height_px,
                                               int color_width_px, int color_height_px,
                                               const DetectorConfig& config) {
  const std::vector<Detection2D> boxes =
      PersonBoxesInDepthPixels(people, depth_width_px, depth_height_px, color_width_px,
                               color_height_px, config.person_class_id);
  std::vector<std::vector<Eigen::Vector3d>> tagged(boxes.size());
  if (boxes.empty()) return {};
  for (std::size_t k = 0; k < filtered.size(); ++k) {
    const int i = filtered.indices[k];
    const int j = PersonBoxAt(boxes, points.pixel_u[i], points.pixel_v[i],
                              config.yolo_box_shrink_px, config.yolo_box_shrink_ratio);
    if (j >= 0) tagged[j].push_back(filtered.points_W[k]);
  }
  const double radius = DbscanRadius(config.dbscan_metric, config.yolo_dbscan_epsilon);
  std::vector<DetectedBox> result;
  for (const auto& pts : tagged) {
    if (pts.empty()) continue;
    const auto clusters = DbscanClusters(pts, radius, config.yolo_dbscan_min_points);
    if (clusters.empty()) continue;
    const auto largest = std::max_element(
        clusters.begin(), clusters.end(),
        [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() < b.size(); });
    std::vector<Eigen::Vector3d> member;
    member.reserve(largest->size());
    for (const int k : *largest) member.push_back(pts[k]);
    DetectedBox box = BoxOfPoints(std::move(member), config.min_box_width_m, kDetectorYolo);
    box.is_human = true;
    result.push_back(std::move(box));
  }
  return result;
}

}  // namespace pccbf::pipeline
