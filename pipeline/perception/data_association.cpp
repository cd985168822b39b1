#include "pipeline/perception/data_association.hpp"

#include "pipeline/perception/box_fusion.hpp"

namespace pccbf::pipeline {

AssociationFeature AssociationFeatureOf(const DetectedBox& box, const Eigen::Vector3d& camera_W) {
  AssociationFeature f;
  f.segment<3>(0) = 2.0 * (box.box.center_m - camera_W);
  f.segment<3>(3) = box.box.size_m;
  f[6] = 0.5 * static_cast<double>(box.points_W.size());
  f.segment<3>(7) = 0.5 * box.point_std_m;
  return f;
}

double CosineSimilarity(const AssociationFeature& a, const AssociationFeature& b) {
  const double norms = a.norm() * b.norm();
  return norms > 0.0 ? a.dot(b) / norms : 0.0;
}

std::vector<int> AssociateBoxes(const std::vector<DetectedBox>& current,
                                const std::vector<DetectedBox>& propagated,
                                const Eigen::Vector3d& camera_W, const TrackerConfig& config) {
  const double max_distance_m = config.max_match_distance_m;
  std::vector<AssociationFeature> track_features;
  std::vector<Box3> overlap_boxes;
  track_features.reserve(propagated.size());
  overlap_boxes.reserve(propagated.size());
  for (const DetectedBox& p : propagated) {
    track_features.push_back(AssociationFeatureOf(p, camera_W));
    overlap_boxes.push_back(p.box);
    overlap_boxes.back().size_m.array() += 2.0 * config.overlap_margin_m;
  }
  std::vector<int> match(current.size(), -1);
  std::vector<double> similarity(current.size(), 0.0);
  for (std::size_t i = 0; i < current.size(); ++i) {
    const AssociationFeature f = AssociationFeatureOf(current[i], camera_W);
    int best = -1;
    double best_similarity = -2.0;
    for (std::size_t j = 0; j < propagated.size(); ++j) {
      const double distance_m =
          (current[i].box.center_m.head<2>() - propagated[j].box.center_m.head<2>()).norm();
      if (max_distance_m > 0.0 && distance_m > max_distance_m) continue;
      const double s = CosineSimilarity(f, track_features[j]);
      if (s >= best_similarity) {
        best_similarity = s;
        best = static_cast<int>(j);
      }
    }
    if (best >= 0 && best_similarity > config.similarity_threshold &&
        Iou3D(current[i].box, overlap_boxes[best]) > 0.0) {
      match[i] = best;
      similarity[i] = best_similarity;
    }
  }
  if (!config.one_box_per_track) return match;
  // Per track, the box of highest similarity keeps it (ties: the first box).
  std::vector<int> keeper(propagated.size(), -1);
  for (std::size_t i = 0; i < current.size(); ++i) {
    const int j = match[i];
    if (j >= 0 && (keeper[j] < 0 || similarity[i] > similarity[keeper[j]])) keeper[j] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < current.size(); ++i) {
    if (match[i] >= 0 && keeper[match[i]] != static_cast<int>(i)) match[i] = -1;
  }
  return match;
}

}  // namespace pccbf::pipeline
