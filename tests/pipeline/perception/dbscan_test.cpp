#include "pipeline/perception/dbscan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "pipeline/perception/kd_tree.hpp"

namespace pccbf::pipeline {
namespace {

// A 5 x 5 x 3 grid of points at `spacing_m` starting at `origin`.
std::vector<Eigen::Vector3d> Blob(const Eigen::Vector3d& origin, double spacing_m) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 3; ++k) points.push_back(origin + spacing_m * Eigen::Vector3d(i, j, k));
  return points;
}

TEST(Dbscan, TwoBlobsAtKnownDistanceGiveTwoClusters) {
  // Blobs 1.0 m apart (gap between nearest points 1.0 - 0.2 = 0.8 m > radius 0.3 m).
  std::vector<Eigen::Vector3d> points = Blob({0, 0, 0}, 0.05);
  const auto second = Blob({1.0, 0, 0}, 0.05);
  points.insert(points.end(), second.begin(), second.end());
  points.push_back({5.0, 5.0, 5.0});  // An isolated point is noise.
  const auto labels = DbscanLabels(points, 0.3, 10);
  ASSERT_EQ(labels.size(), 151u);
  for (int i = 0; i < 75; ++i) EXPECT_EQ(labels[i], 0) << i;
  for (int i = 75; i < 150; ++i) EXPECT_EQ(labels[i], 1) << i;
  EXPECT_EQ(labels[150], kDbscanNoise);
  const auto clusters = DbscanClusters(points, 0.3, 10);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 75u);
  EXPECT_EQ(clusters[1].size(), 75u);
}

TEST(Dbscan, BlobsCloserThanRadiusMerge) {
  // Gap 0.45 - 0.2 = 0.25 m < radius 0.3 m: one cluster.
  std::vector<Eigen::Vector3d> points = Blob({0, 0, 0}, 0.05);
  const auto second = Blob({0.45, 0, 0}, 0.05);
  points.insert(points.end(), second.begin(), second.end());
  EXPECT_EQ(DbscanClusters(points, 0.3, 10).size(), 1u);
  // Upstream's eps 0.05 is a squared distance: radius 0.2236 m < gap 0.25 m, so two.
  EXPECT_EQ(DbscanClusters(points, UpstreamDbscanRadius(0.05), 10).size(), 2u);
}

TEST(Dbscan, MinPointsCountsThePointItself) {
  // Three points pairwise 0.1 m apart on a line: with min_points 3 the middle one is core
  // (itself plus two neighbours), so all three form one cluster; with 4 all are noise.
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}};
  EXPECT_EQ(DbscanLabels(points, 0.15, 3), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(DbscanLabels(points, 0.15, 4), (std::vector<int>(3, kDbscanNoise)));
  EXPECT_TRUE(DbscanLabels({}, 0.15, 3).empty());
}

// DBSCAN with brute-force neighbours (strictly within the radius), as a reference.
std::vector<int> BruteForceLabels(const std::vector<Eigen::Vector3d>& points, double radius_m, int min_points) {
  const auto neighbours = [&](std::size_t i) {
    std::vector<std::size_t> found;
    for (std::size_t j = 0; j < points.size(); ++j) {
      if ((points[j] - points[i]).squaredNorm() < radius_m * radius_m) found.push_back(j);
    }
    return found;
  };
  constexpr int kUnvisited = -2;
  std::vector<int> labels(points.size(), kUnvisited);
  int next_label = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (labels[seed] != kUnvisited) continue;
    if (static_cast<int>(neighbours(seed).size()) < min_points) {
      labels[seed] = kDbscanNoise;
      continue;
    }
    const int label = next_label++;
    std::vector<std::size_t> frontier{seed};
    labels[seed] = label;
    for (std::size_t k = 0; k < frontier.size(); ++k) {
      const std::vector<std::size_t> found = neighbours(frontier[k]);
      if (static_cast<int>(found.size()) < min_points) continue;
      for (const std::size_t n : found) {
        if (labels[n] == kUnvisited) frontier.push_back(n);
        if (labels[n] == kUnvisited || labels[n] == kDbscanNoise) labels[n] = label;
      }
    }
  }
  return labels;
}

TEST(Dbscan, LabelsMatchBruteForceNeighboursOnDenseAndSpreadClouds) {
  std::mt19937 rng(11);
  // A frame's cloud in a 4 m box: six people-sized blobs, a wall and scattered points; then
  // the same points spread over 2 km, so that the neighbour grid must widen its cells.
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::normal_distribution<double> normal(0.0, 0.15);
  std::vector<Eigen::Vector3d> points;
  for (int blob = 0; blob < 6; ++blob) {
    const Eigen::Vector3d centre(uniform(rng), uniform(rng), uniform(rng));
    for (int i = 0; i < 150; ++i) points.push_back(centre + Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
  }
  for (int i = 0; i < 600; ++i) points.push_back({0.5 * uniform(rng), 1.9, 0.25 * uniform(rng)});
  for (int i = 0; i < 300; ++i) points.push_back({uniform(rng), uniform(rng), uniform(rng)});
  std::vector<Eigen::Vector3d> spread = points;
  for (int i = 0; i < 40; ++i) spread.push_back({1000.0 * uniform(rng), 1000.0 * uniform(rng), uniform(rng)});
  for (const auto* cloud : {&points, &spread}) {
    for (const double radius_m : {0.1, 0.3162, 0.6}) {
      const std::vector<int> labels = DbscanLabels(*cloud, radius_m, 10);
      EXPECT_EQ(labels, BruteForceLabels(*cloud, radius_m, 10)) << "radius " << radius_m;
      EXPECT_GT(*std::max_element(labels.begin(), labels.end()), 0) << "radius " << radius_m;
    }
  }
}

TEST(KdTree3, FindNearestMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::vector<Eigen::Vector3d> points(537);
  for (auto& p : points) p = {uniform(rng), uniform(rng), uniform(rng)};
  const KdTree3 tree(points);
  const Eigen::Vector3d query(0.3, -0.2, 0.1);
  int best = 0;
  for (int i = 1; i < static_cast<int>(points.size()); ++i)
    if ((points[i] - query).norm() < (points[best] - query).norm()) best = i;
  EXPECT_EQ(tree.FindNearest(query).index, best);
  EXPECT_NEAR(tree.FindNearest(query).distance_m, (points[best] - query).norm(), 1e-12);
  EXPECT_EQ(KdTree3({}).FindNearest(query).index, -1);
}

}  // namespace
}  // namespace pccbf::pipeline
