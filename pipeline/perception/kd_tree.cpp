#include "pipeline/perception/kd_tree.hpp"

#include <cmath>
#include <cstdint>
#include <utility>

#include <nanoflann.hpp>

namespace pccbf::pipeline {
namespace {

// nanoflann's dataset interface over a vector of Eigen points.
struct PointCloudAdaptor {
  const std::vector<Eigen::Vector3d>* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t index, std::size_t dim) const { return (*points)[index][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>, PointCloudAdaptor, 3, std::uint32_t>;

}  // namespace

struct KdTree3::Impl {
  std::vector<Eigen::Vector3d> points;
  PointCloudAdaptor adaptor;
  std::unique_ptr<Tree> tree;
};

KdTree3::KdTree3(std::vector<Eigen::Vector3d> points) : impl_(std::make_unique<Impl>()) {
  impl_->points = std::move(points);
  impl_->adaptor.points = &impl_->points;
  impl_->tree = std::make_unique<Tree>(3, impl_->adaptor,
                                       nanoflann::KDTreeSingleIndexAdaptorParams(10));
  if (!impl_->points.empty()) impl_->tree->buildIndex();
}

KdTree3::~KdTree3() = default;
KdTree3::KdTree3(KdTree3&&) noexcept = default;
KdTree3& KdTree3::operator=(KdTree3&&) noexcept = default;

KdTree3::Nearest KdTree3::FindNearest(const Eigen::Vector3d& query) const {
  Nearest nearest;
  if (impl_->points.empty()) return nearest;
  std::uint32_t index = 0;
  double distance_sq = 0.0;
  impl_->tree->knnSearch(query.data(), 1, &index, &distance_sq);
  nearest.index = static_cast<int>(index);
  nearest.distance_m = std::sqrt(distance_sq);
  return nearest;
}

std::size_t KdTree3::size() const { return impl_->points.size(); }
const std::vector<Eigen::Vector3d>& KdTree3::points() const { return impl_->points; }

}  // namespace pccbf::pipeline
