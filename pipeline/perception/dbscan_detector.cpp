#include "pipeline/perception/dbscan_detector.hpp"

#include <cmath>

#include "common/error.hpp"
#include "pipeline/perception/dbscan.hpp"

namespace pccbf::pipeline {

double DbscanRadius(DbscanMetric metric, double epsilon) {
  return metric == DbscanMetric::kSquared ? UpstreamDbscanRadius(epsilon) : epsilon;
}

DetectedBox BoxOfPoints(std::vector<Eigen::Vector3d> points, double min_width_m,
                        std::uint8_t detector) {
  PCCBF_DEMAND(!points.empty());
  Eigen::Vector3d lo = points.front(), hi = points.front(), sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    sum += p;
  }
  DetectedBox box;
  box.point_mean_m = sum / static_cast<double>(points.size());
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) var += (p - box.point_mean_m).cwiseAbs2();
  box.point_std_m = (var / static_cast<double>(points.size())).cwiseSqrt();
  box.box = BoxFromCorners(lo, hi);
  box.box.size_m.x() = std::max(box.box.size_m.x(), min_width_m);
  box.box.size_m.y() = std::max(box.box.size_m.y(), min_width_m);
  box.detectors = detector;
  box.points_W = std::move(points);
  return box;
}

std::vector<DetectedBox> DetectDbscanBoxes(const std::vector<Eigen::Vector3d>& filtered_W,
                                           const DetectorConfig& config) {
  const double radius = DbscanRadius(config.dbscan_metric, config.dbscan_epsilon);
  std::vector<DetectedBox> boxes;
  for (const std::vector<int>& cluster :
       DbscanClusters(filtered_W, radius, config.dbscan_min_points)) {
    std::vector<Eigen::Vector3d> points;
    points.reserve(cluster.size());
    for (const int i : cluster) points.push_back(filtered_W[i]);
    boxes.push_back(BoxOfPoints(std::move(points), config.min_box_width_m, kDetectorDbscan));
  }
  return boxes;
}

}  // namespace pccbf::pipeline
