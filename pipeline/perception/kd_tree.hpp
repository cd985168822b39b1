#pragma once

/// @file
/// A static 3-D KD-tree over a point set (nanoflann 1.4 underneath), for nearest-point
/// matching in the dynamic classifier and the FTD map's queries.
///
/// The tree copies the points at construction, so the caller's vector may change afterwards.
/// Queries are const and thread-safe. Usage:
///   KdTree3 tree(points_W);
///   const KdTree3::Nearest n = tree.FindNearest(q);  // n.index into points_W, or -1

#include <memory>
#include <vector>

#include <Eigen/Core>

namespace pccbf::pipeline {

/// Static KD-tree over 3-D points (metres). Move-only.
class KdTree3 {
 public:
  /// Builds the tree over a copy of `points` (may be empty: every query then finds nothing).
  explicit KdTree3(std::vector<Eigen::Vector3d> points);
  ~KdTree3();
  KdTree3(KdTree3&&) noexcept;
  KdTree3& operator=(KdTree3&&) noexcept;

  /// Index of the point nearest to `query` and its distance, or index -1 when the tree is empty.
  struct Nearest {
    int index = -1;
    double distance_m = 0.0;
  };
  Nearest FindNearest(const Eigen::Vector3d& query) const;

  std::size_t size() const;
  const std::vector<Eigen::Vector3d>& points() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
