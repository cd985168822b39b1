#include "pipeline/perception/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {
constexpr int kUnvisited = -2;
// Grid cells per radius: half-radius cells leave fewer points to test than radius-wide ones.
constexpr int kCellsPerRadius = 2;

// The points strictly within a fixed radius of a point of the set, from a uniform grid of
// cells 1 / kCellsPerRadius of the radius wide: a query looks at the cells the radius reaches.
// DBSCAN asks once per point; on a frame's cloud, building (a counting sort) and asking take
// 60 % of a KD tree's time. The distance is summed as nanoflann sums it, so the sets agree.
class NeighbourGrid {
 public:
  NeighbourGrid(const std::vector<Eigen::Vector3d>& points, double radius_m)
      : points_(points), radius_sq_(radius_m * radius_m) {
    Eigen::Vector3d lo = points.front(), hi = points.front();
    for (const Eigen::Vector3d& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    PCCBF_DEMAND(lo.allFinite() && hi.allFinite());
    // A hair wider than its share of the radius, so that rounding never puts a neighbour a cell
    // further away; doubled while a spread-out cloud would need more cells than a few per point.
    const double max_cells = std::max(65536.0, 8.0 * static_cast<double>(points.size()));
    const auto cells_along = [&](double cell_m) { return (((hi - lo) / cell_m).array().floor() + 1.0).matrix(); };
    cell_m_ = radius_m / kCellsPerRadius * (1.0 + 1e-9);
    while (cells_along(cell_m_).prod() > max_cells) cell_m_ *= 2.0;
    lo_ = lo;
    dims_ = cells_along(cell_m_).cast<int>();
    cell_of_.resize(points.size());
    start_.assign(static_cast<std::size_t>(dims_.prod()) + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of_[i] = CellOf(points[i]);
      ++start_[KeyOf(cell_of_[i]) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(points.size());
    std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) order_[next[KeyOf(cell_of_[i])]++] = static_cast<std::uint32_t>(i);
    sorted_.reserve(points.size());
    for (const std::uint32_t i : order_) sorted_.push_back(points[i]);
  }

  // The indices of the points within the radius of point `i`, itself included, into *found.
  void Find(std::size_t i, std::vector<std::uint32_t>* found) const {
    found->clear();
    const Eigen::Vector3d& q = points_[i];
    const Eigen::Vector3i lo = (cell_of_[i].array() - kCellsPerRadius).matrix().cwiseMax(0);
    const Eigen::Vector3i hi =
        (cell_of_[i].array() + kCellsPerRadius).matrix().cwiseMin(dims_ - Eigen::Vector3i::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const std::size_t row = KeyOf({0, y, z});
        for (std::uint32_t k = start_[row + lo.x()]; k < start_[row + hi.x() + 1]; ++k) {
          const Eigen::Vector3d& p = sorted_[k];
          double distance_sq = 0.0;
          for (int axis = 0; axis < 3; ++axis) {
            const double diff = q[axis] - p[axis];
            distance_sq += diff * diff;
          }
          if (distance_sq < radius_sq_) found->push_back(order_[k]);
        }
      }
  }

 private:
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i cell = ((p - lo_) / cell_m_).array().floor().cast<int>();
    return cell.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  }
  std::size_t KeyOf(const Eigen::Vector3i& cell) const {
    return (static_cast<std::size_t>(cell.z()) * dims_.y() + cell.y()) * dims_.x() + cell.x();
  }

  const std::vector<Eigen::Vector3d>& points_;
  double radius_sq_;
  double cell_m_ = 0.0;
  Eigen::Vector3d lo_;
  Eigen::Vector3i dims_;
  std::vector<Eigen::Vector3i> cell_of_;
  std::vector<std::uint32_t> start_;  // Cell c's points are order_[start_[c] .. start_[c + 1]).
  std::vector<std::uint32_t> order_;
  std::vector<Eigen::Vector3d> sorted_;  // points_[order_[k]], in cell order: the scans read memory in turn.
};

}  // namespace

std::vector<int> DbscanLabels(const std::vector<Eigen::Vector3d>& points, double radius_m, int min_points) {
  PCCBF_DEMAND(radius_m > 0.0 && min_points >= 1);
  std::vector<int> labels(points.size(), kUnvisited);
  if (points.empty()) return labels;
  const NeighbourGrid grid(points, radius_m);
  std::vector<std::uint32_t> neighbours;
  std::vector<std::uint32_t> frontier;
  int next_label = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (labels[seed] != kUnvisited) continue;
    grid.Find(seed, &neighbours);
    if (static_cast<int>(neighbours.size()) < min_points) {
      labels[seed] = kDbscanNoise;  // May still become a border point of a later cluster.
      continue;
    }
    const int label = next_label++;
    labels[seed] = label;
    frontier.clear();
    // Claims the neighbours of a core point: unvisited ones are queued for expansion, noise
    // ones become border points (they were found not to be core already). Whatever order a
    // query gives, a cluster claims the same points, so the labels do not depend on it.
    const auto claim = [&](const std::vector<std::uint32_t>& found) {
      for (const std::uint32_t n : found) {
        if (labels[n] == kUnvisited) frontier.push_back(n);
        if (labels[n] == kUnvisited || labels[n] == kDbscanNoise) labels[n] = label;
      }
    };
    claim(neighbours);
    for (std::size_t k = 0; k < frontier.size(); ++k) {
      grid.Find(frontier[k], &neighbours);
      if (static_cast<int>(neighbours.size()) >= min_points) claim(neighbours);
    }
  }
  return labels;
}

std::vector<std::vector<int>> DbscanClusters(const std::vector<Eigen::Vector3d>& points, double radius_m,
                                             int min_points) {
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
