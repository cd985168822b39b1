#include "pipeline/perception/dbscan.hpp"

#include <cmath>
#include <cstdint>

#include "common/error.hpp"
#include "pipeline/perception/kd_tree.hpp"

namespace pccbf::pipeline {
namespace {
constexpr int kUnvisited = -2;
}  // namespace

std::vector<int> DbscanLabels(const std::vector<Eigen::Vector3d>& points, double radius_m,
                              int min_points) {
  PCCBF_DEMAND(radius_m > 0.0 && min_points >= 1);
  std::vector<int> labels(points.size(), kUnvisited);
  if (points.empty()) return labels;
  const KdTree3 tree(points);
  std::vector<std::uint32_t> neighbours;
  std::vector<std::uint32_t> frontier;
  int next_label = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (labels[seed] != kUnvisited) continue;
    tree.RadiusSearch(points[seed], radius_m, &neighbours);
    if (static_cast<int>(neighbours.size()) < min_points) {
      labels[seed] = kDbscanNoise;  // May still become a border point of a later cluster.
      continue;
    }
    const int label = next_label++;
    labels[seed] = label;
    frontier.clear();
    // Claims the neighbours of a core point: unvisited ones are queued for expansion, noise
    // ones become border points (they were found not to be core already).
    const auto claim = [&](const std::vector<std::uint32_t>& found) {
      for (const std::uint32_t n : found) {
        if (labels[n] == kUnvisited) frontier.push_back(n);
        if (labels[n] == kUnvisited || labels[n] == kDbscanNoise) labels[n] = label;
      }
    };
    claim(neighbours);
    for (std::size_t k = 0; k < frontier.size(); ++k) {
      tree.RadiusSearch(points[frontier[k]], radius_m, &neighbours);
      if (static_cast<int>(neighbours.size()) >= min_points) claim(neighbours);
    }
  }
  return labels;
}

std::vector<std::vector<int>> DbscanClusters(const std::vector<Eigen::Vector3d>& points,
                                             double radius_m, int min_points) {
  const std::vector<int> labels = DbscanLabels(points, radius_m, min_points);
  std::vector<std::vector<int>> clusters;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0) continue;
    if (static_cast<std::size_t>(labels[i]) >= clusters.size()) clusters.resize(labels[i] + 1);
    clusters[labels[i]].push_back(static_cast<int>(i));
  }
  return clusters;
}

double UpstreamDbscanRadius(double epsilon_sq_m2) { return std::sqrt(epsilon_sq_m2); }

}  // namespace pccbf::pipeline
