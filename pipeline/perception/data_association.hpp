#pragma once

/// @file
/// Feature-based data association of the obstacle tracker (upstream-algorithms.md §3.7).
///
/// Every box gets a 10-D feature f = [2 (c - p_cam) (3), size (3), 0.5 num_points,
/// 0.5 point_std (3)]. A current box continues the track whose propagated box (its last box
/// moved by the filter velocity over the frame step) has the highest cosine similarity with
/// it (ties: the later track), provided the similarity exceeds tracker.similarity_threshold
/// and the two boxes overlap (3-D IoU > 0, with tracker.overlap_margin_m of slack); otherwise
/// it starts a new track. Upstream lets two current boxes continue the same track;
/// tracker.one_box_per_track keeps only the most similar.

#include <vector>

#include <Eigen/Core>

#include "pipeline/perception/perception_types.hpp"
#include "pipeline/tracker_config.hpp"

namespace pccbf::pipeline {

using AssociationFeature = Eigen::Matrix<double, 10, 1>;

/// The feature of a box seen from the camera at camera_W.
AssociationFeature AssociationFeatureOf(const DetectedBox& box, const Eigen::Vector3d& camera_W);

/// a.b / (|a| |b|), 0 when either is zero.
double CosineSimilarity(const AssociationFeature& a, const AssociationFeature& b);

/// For each current box, the index into `propagated` of the track it continues, or -1: the
/// track of highest cosine similarity among those whose propagated centre (x, y) lies within
/// config.max_match_distance_m (0 = every track, upstream), if that similarity exceeds
/// config.similarity_threshold and the box overlaps the propagated box grown by
/// config.overlap_margin_m on every side. With config.one_box_per_track, of several boxes that
/// chose one track only the most similar (the first of equals) keeps it; the others get -1.
std::vector<int> AssociateBoxes(const std::vector<DetectedBox>& current,
                                const std::vector<DetectedBox>& propagated,
                                const Eigen::Vector3d& camera_W, const TrackerConfig& config);

}  // namespace pccbf::pipeline
