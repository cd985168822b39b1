#pragma once

/// @file
/// A small transform buffer in bag time, fed with the `tf2_msgs/TFMessage`s of `/tf` and
/// `/tf_static`, answering "where is frame B in frame A at time t" through the frame tree.
///
/// Each transform of a TFMessage is one edge parent P -> child C holding X_PC (the pose of C
/// in P; geometry_msgs/TransformStamped with header.frame_id = P, child_frame_id = C). As in
/// tf2, every child has one parent; a later message naming a new parent for a child replaces
/// the edge.
/// - Static edges (`/tf_static`) hold for all times: tf_static is latched, so a replay that
///   starts mid-bag still sees it when the bag reader hands over the latched messages. As in
///   tf2, a static edge stays static when the same edge is republished on `/tf` (some drivers
///   publish their mounts on both); the newer value replaces the old one.
/// - Dynamic edges (`/tf`) keep a bounded history (the newest `history_s` seconds) and are
///   interpolated between the two samples around the query time (linear in translation,
///   slerp in rotation). A query outside the samples of an edge by more than
///   `max_extrapolation_s` fails; within it, the nearest sample is used.
///
/// Usage:
/// @code
///   TfTree tf;
///   for (const RawMessage& m : tf_messages) tf.AddMessage(m, m.topic == "/tf_static");
///   auto X_BC = tf.Lookup("base_link", "left_camera_optical_frame", depth.stamp_ns);
///   if (X_BC.ok()) model.X_BC = X_BC.value(); else warn(X_BC.message());
/// @endcode

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// One stamped edge of the frame tree.
struct FrameTransform {
  TimeNs stamp_ns = 0;
  std::string parent_frame;   ///< P (header.frame_id), without a leading '/'.
  std::string child_frame;    ///< C (child_frame_id), without a leading '/'.
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
};

/// The usable transforms of one TFMessage and what was wrong with the others.
struct TfMessageContent {
  std::vector<FrameTransform> transforms;  ///< In message order, the invalid ones left out.
  /// One line per transform left out: "<topic> at <receive time> s: transform i (P -> C): what".
  std::vector<std::string> dropped;
};

/// Decodes a `tf2_msgs/TFMessage` (or the older `tf/tfMessage`, which has the same layout and
/// MD5). A transform with an empty frame name, a frame that is its own parent, a non-finite
/// translation or a quaternion far from unit norm is left out (and named in `dropped`); the
/// message's other transforms are kept, as tf2 rejects one transform, not its neighbours. Fails
/// only when the bytes are not a TFMessage.
DecodeResult<TfMessageContent> DecodeTfMessage(const RawMessage& message);

/// Settings of a TfTree.
struct TfTreeOptions {
  /// How much history a dynamic edge keeps before its newest sample, seconds, > 0.
  double history_s = 10.0;
  /// How far a query may lie before the first or after the last sample of a dynamic edge and
  /// still use that sample, seconds, >= 0.
  double max_extrapolation_s = 0.0;
};

/// The frame tree of one run.
class TfTree {
 public:
  /// @throws Error (kConfig) if an option is out of range.
  explicit TfTree(const TfTreeOptions& options = TfTreeOptions{});

  /// Adds one edge sample; `is_static` for /tf_static edges (valid at all times).
  void Add(const FrameTransform& transform, bool is_static);

  /// Decodes a TFMessage and adds its valid transforms. Returns the number added, or the
  /// decode failure (then nothing is added). Each invalid transform left out appends its line
  /// to `dropped` when that is not null.
  DecodeResult<int> AddMessage(const RawMessage& message, bool is_static,
                               std::vector<std::string>* dropped = nullptr);

  /// X_AB, the pose of `child_frame` B in `parent_frame` A at `time_ns`, through the tree
  /// (B and A need not be adjacent, and A may be below B). Fails, naming the frames the tree
  /// knows, when a frame is unknown or the two are not connected; and, naming the edge and its
  /// sample times, when the time is outside an edge's history.
  DecodeResult<Eigen::Isometry3d> Lookup(const std::string& parent_frame,
                                         const std::string& child_frame, TimeNs time_ns) const;

  /// Every frame the tree knows, sorted.
  std::vector<std::string> Frames() const;

 private:
  struct Edge {
    std::string parent;
    bool is_static = false;
    std::vector<FrameTransform> samples;  // Sorted by stamp; one sample for a static edge.
  };
  // The pose of `child` in its parent at `time_ns`, or the failure text.
  std::string EdgeAt(const std::string& child, const Edge& edge, TimeNs time_ns,
                     Eigen::Isometry3d* X_PC) const;
  // The chain from `frame` up to its root: frame, parent, grandparent, ...
  std::vector<std::string> ChainToRoot(const std::string& frame) const;
  std::string KnownFramesText() const;

  TfTreeOptions options_;
  std::map<std::string, Edge> edges_;  // By child frame.
};

}  // namespace pccbf::replay
