#pragma once

/// @file
/// What the camera saw along a ray in the last few frames: the detector's sampled depth of
/// each frame, kept as a small image. Point voting asks it whether a point of a cluster was
/// hidden, a few frames back, behind something nearer (ours, issue 15): a wall strip that a
/// walker uncovers looks like a surface sliding along with him.
///
/// Usage:
///   DepthHistory history(2 * config.frame_gap + 1);
///   history.Add(stamp_ns, points, sampling);
///   if (const SampledDepthImage* old = history.At(old_stamp_ns)) old->SeenAlong(p_W);

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "pipeline/perception/depth_projection.hpp"

namespace pccbf::pipeline {

/// One frame's sampled depth: the depth of each sampled pixel that gave a surface return.
class SampledDepthImage {
 public:
  SampledDepthImage() = default;
  /// From one projection (its surface_depth_m) made with `sampling`.
  SampledDepthImage(const DepthPoints& points, const DepthSampling& sampling);

  /// Replaces the image with that of another projection, reusing its storage.
  void Assign(const DepthPoints& points, const DepthSampling& sampling);

  /// The surface point, in W, that the frame saw at the sampled pixel nearest p_W's image
  /// position; nullopt when p_W lies behind the camera or outside the sampled area, or when
  /// that pixel gave no surface return.
  std::optional<Eigen::Vector3d> SeenAlong(const Eigen::Vector3d& p_W) const;

 private:
  ImageView view_;
  Eigen::Isometry3d X_WC_ = Eigen::Isometry3d::Identity();
  int margin_px_ = 0, skip_px_ = 1, columns_ = 0, rows_ = 0;
  std::vector<float> depth_m_;  // columns_ x rows_, row-major, over the sampled pixels.
};

/// The sampled depth images of the newest `capacity` frames, by stamp.
class DepthHistory {
 public:
  /// @param capacity frames kept, >= 1.
  explicit DepthHistory(int capacity);

  /// Adds the newest frame, forgetting the oldest when full.
  void Add(TimeNs stamp_ns, const DepthPoints& points, const DepthSampling& sampling);

  /// The frame of that stamp, or null when it was never added or is forgotten.
  const SampledDepthImage* At(TimeNs stamp_ns) const;

 private:
  struct Frame {
    TimeNs stamp_ns = 0;
    SampledDepthImage image;
  };
  std::vector<Frame> frames_;  // A ring: frames_[next_] is the oldest once full.
  std::size_t capacity_;
  std::size_t next_ = 0;
};

}  // namespace pccbf::pipeline
