#include "pipeline/perception/yolo_fusion.hpp"

#include <algorithm>
#include <limits>

#include "pipeline/perception/dbscan.hpp"
#include "pipeline/perception/dbscan_detector.hpp"

namespace pccbf::pipeline {
namespace {

// How far a side of a box of `extent_px` moves in: shrink_px or shrink_ratio of the extent.
double ShrinkOf(double extent_px, double shrink_px, double shrink_ratio) {
  return std::max(shrink_px, shrink_ratio * extent_px);
}

// YOLO-Fusion's person among a box's clusters (detector.yolo_cluster_top_ratio): the nearest
// one whose top row reaches the shrunk box's head rows, at whose depth the box is person tall
// (detector.yolo_person_min_height_m) and whose points reach a person's height
// (detector.yolo_person_min_top_m); null if none is. rows_px[k] is the pixel row of
// point pts[k].
const std::vector<int>* ClusterReachingTheHead(const std::vector<std::vector<int>>& clusters,
                                               const std::vector<Eigen::Vector3d>& pts,
                                               const std::vector<double>& rows_px, const Detection2D& box,
                                               const DepthPoints& points, int depth_height_px,
                                               const DetectorConfig& config) {
  const double shrink = ShrinkOf(box.height_px, config.yolo_box_shrink_px, config.yolo_box_shrink_ratio);
  const double head_row_limit = box.y_min_px + shrink + config.yolo_cluster_top_ratio * (box.height_px - 2.0 * shrink);
  const bool cut_by_image = box.y_min_px <= 1.0 || box.y_min_px + box.height_px >= depth_height_px - 1.0;
  const bool test_height = config.yolo_person_min_height_m > 0.0 && !cut_by_image && points.view.fy_px > 0.0;
  const bool test_top = config.yolo_person_min_top_m > 0.0 && box.y_min_px > 1.0;
  const std::vector<int>* person = nullptr;
  double nearest_m = std::numeric_limits<double>::infinity();
  for (const std::vector<int>& cluster : clusters) {
    double top_row = std::numeric_limits<double>::infinity(), depth_sum_m = 0.0;
    double top_m = -std::numeric_limits<double>::infinity();
    for (const int k : cluster) {
      top_row = std::min(top_row, rows_px[k]);
      top_m = std::max(top_m, pts[k].z());
      depth_sum_m += (points.view.X_CW * pts[k]).z();
    }
    const double depth_m = depth_sum_m / static_cast<double>(cluster.size());
    const bool tall_enough =
        (!test_height || box.height_px * depth_m / points.view.fy_px >= config.yolo_person_min_height_m) &&
        (!test_top || top_m >= config.yolo_person_min_top_m);
    if (top_row <= head_row_limit && tall_enough && depth_m < nearest_m) {
      nearest_m = depth_m;
      person = &cluster;
    }
  }
  return person;
}

// Whether some point of `a` lies within radius_m of some point of `b`.
bool PointsTouch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double radius_m) {
  for (const Eigen::Vector3d& p : a) {
    for (const Eigen::Vector3d& q : b) {
      if ((p - q).squaredNorm() <= radius_m * radius_m) return true;
    }
  }
  return false;
}

// Drops every person whose points touch (within radius_m) those of a person with more points
// (of equals, the earlier stays): two 2-D boxes lifted onto one body, split where they meet.
std::vector<DetectedBox> WithoutDuplicatePeople(std::vector<DetectedBox> people, double radius_m) {
  const auto outranks = [&](std::size_t a, std::size_t b) {
    return people[a].points_W.size() > people[b].points_W.size() ||
           (people[a].points_W.size() == people[b].points_W.size() && a < b);
  };
  std::vector<bool> duplicate(people.size(), false);
  for (std::size_t i = 0; i < people.size(); ++i) {
    for (std::size_t j = 0; j < people.size() && !duplicate[i]; ++j) {
      duplicate[i] = j != i && outranks(j, i) && PointsTouch(people[i].points_W, people[j].points_W, radius_m);
    }
  }
  std::vector<DetectedBox> kept;
  for (std::size_t i = 0; i < people.size(); ++i) {
    if (!duplicate[i]) kept.push_back(std::move(people[i]));
  }
  return kept;
}

}  // namespace

int PersonBoxAt(const std::vector<Detection2D>& people, double u_px, double v_px, double shrink_px,
                double shrink_ratio) {
  for (int j = static_cast<int>(people.size()) - 1; j >= 0; --j) {
    const Detection2D& b = people[j];
    const double su = ShrinkOf(b.width_px, shrink_px, shrink_ratio);
    const double sv = ShrinkOf(b.height_px, shrink_px, shrink_ratio);
    if (u_px >= b.x_min_px + su && u_px <= b.x_min_px + b.width_px - su && v_px >= b.y_min_px + sv &&
        v_px <= b.y_min_px + b.height_px - sv) {
      return j;
    }
  }
  return -1;
}

std::vector<Detection2D> PersonBoxesInDepthPixels(const Detections2D& people, int depth_width_px, int depth_height_px,
                                                  int color_width_px, int color_height_px, int person_class_id) {
  const double sx = color_width_px > 0 ? double(depth_width_px) / color_width_px : 1.0;
  const double sy = color_height_px > 0 ? double(depth_height_px) / color_height_px : 1.0;
  std::vector<Detection2D> boxes;
  for (const Detection2D& d : people.boxes) {
    if (d.class_id != person_class_id) continue;
    boxes.push_back({d.x_min_px * sx, d.y_min_px * sy, d.width_px * sx, d.height_px * sy, d.score, d.class_id});
  }
  return boxes;
}

std::vector<DetectedBox> DetectYoloFusionBoxes(const Detections2D& people, const DepthPoints& points,
                                               const FilteredPoints& filtered, int depth_width_px, int depth_height_px,
                                               int color_width_px, int color_height_px, const DetectorConfig& config,
                                               const OccupancyMap* static_map) {
  const std::vector<Detection2D> boxes = PersonBoxesInDepthPixels(
      people, depth_width_px, depth_height_px, color_width_px, color_height_px, config.person_class_id);
  if (boxes.empty()) return {};
  // Each box's points, with the pixel row of the return that filled their voxel.
  std::vector<std::vector<Eigen::Vector3d>> tagged(boxes.size());
  std::vector<std::vector<double>> rows_px(boxes.size());
  for (std::size_t k = 0; k < filtered.size(); ++k) {
    const int i = filtered.indices[k];
    const int j = PersonBoxAt(boxes, points.pixel_u[i], points.pixel_v[i], config.yolo_box_shrink_px,
                              config.yolo_box_shrink_ratio);
    if (j < 0) continue;
    tagged[j].push_back(filtered.points_W[k]);
    rows_px[j].push_back(points.pixel_v[i]);
  }
  const double radius = DbscanRadius(config.dbscan_metric, config.yolo_dbscan_epsilon);
  std::vector<DetectedBox> result;
  for (std::size_t j = 0; j < boxes.size(); ++j) {
    const std::vector<Eigen::Vector3d>& pts = tagged[j];
    if (pts.empty()) continue;
    const auto clusters = DbscanClusters(pts, radius, config.yolo_dbscan_min_points);
    if (clusters.empty()) continue;
    const std::vector<int>* person =
        config.yolo_cluster_top_ratio > 0.0
            ? ClusterReachingTheHead(clusters, pts, rows_px[j], boxes[j], points, depth_height_px, config)
            : &*std::max_element(
                  clusters.begin(), clusters.end(),
                  [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() < b.size(); });
    if (person == nullptr) continue;  // No cluster reaches up to the head: the person is not in these points.
    std::vector<Eigen::Vector3d> member;
    member.reserve(person->size());
    for (const int k : *person) member.push_back(pts[k]);
    if (static_map != nullptr && config.yolo_static_map_max_ratio < 1.0 &&
        static_map->EvidenceOf(member, 0).OccupiedShare() > config.yolo_static_map_max_ratio) {
      continue;
    }
    DetectedBox box = BoxOfPoints(std::move(member), config.min_box_width_m, kDetectorYolo);
    box.is_human = true;
    result.push_back(std::move(box));
  }
  return config.yolo_merge_duplicate_people ? WithoutDuplicatePeople(std::move(result), radius) : result;
}

}  // namespace pccbf::pipeline
