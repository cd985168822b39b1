#include "pipeline/perception/depth_history.hpp"

#include <cmath>

#include "common/error.hpp"

namespace pccbf::pipeline {

SampledDepthImage::SampledDepthImage(const DepthPoints& points, const DepthSampling& sampling) {
  Assign(points, sampling);
}

void SampledDepthImage::Assign(const DepthPoints& points, const DepthSampling& sampling) {
  view_ = points.view;
  X_WC_ = points.view.X_CW.inverse();
  margin_px_ = sampling.margin_px;
  skip_px_ = sampling.skip_px;
  columns_ = points.sampled_columns;
  rows_ = columns_ > 0 ? static_cast<int>(points.surface_depth_m.size()) / columns_ : 0;
  depth_m_ = points.surface_depth_m;
}

std::optional<Eigen::Vector3d> SampledDepthImage::SeenAlong(const Eigen::Vector3d& p_W) const {
  double u = 0.0, v = 0.0, z = 0.0;
  if (!view_.Project(p_W, &u, &v, &z)) return std::nullopt;
  const long column = std::lround((u - margin_px_) / skip_px_);
  const long row = std::lround((v - margin_px_) / skip_px_);
  if (column < 0 || row < 0 || column >= columns_ || row >= rows_) return std::nullopt;
  const float depth = depth_m_[static_cast<std::size_t>(row) * columns_ + column];
  if (!std::isfinite(depth)) return std::nullopt;
  const double u_px = static_cast<double>(margin_px_ + column * skip_px_);
  const double v_px = static_cast<double>(margin_px_ + row * skip_px_);
  const Eigen::Vector3d seen_C((u_px - view_.cx_px) * depth / view_.fx_px, (v_px - view_.cy_px) * depth / view_.fy_px,
                               depth);
  return X_WC_ * seen_C;
}

DepthHistory::DepthHistory(int capacity) : capacity_(static_cast<std::size_t>(capacity)) {
  PCCBF_DEMAND(capacity >= 1);
  frames_.reserve(capacity_);
}

void DepthHistory::Add(TimeNs stamp_ns, const DepthPoints& points, const DepthSampling& sampling) {
  if (frames_.size() < capacity_) {
    frames_.push_back({stamp_ns, SampledDepthImage(points, sampling)});
    return;
  }
  frames_[next_].stamp_ns = stamp_ns;
  frames_[next_].image.Assign(points, sampling);  // Reuses the oldest frame's storage.
  next_ = (next_ + 1) % capacity_;
}

const SampledDepthImage* DepthHistory::At(TimeNs stamp_ns) const {
  for (const Frame& frame : frames_) {
    if (frame.stamp_ns == stamp_ns) return &frame.image;
  }
  return nullptr;
}

}  // namespace pccbf::pipeline
