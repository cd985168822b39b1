#include "replay/tf_tree.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <tf2_msgs/TFMessage.h>

#include "common/error.hpp"
#include "replay/internal/ros_decode.hpp"
#include "replay/internal/ros_geometry.hpp"

namespace pccbf::replay {
namespace {

std::string StripSlash(const std::string& frame) {
  return !frame.empty() && frame.front() == '/' ? frame.substr(1) : frame;
}

TimeNs SecondsToNs(double seconds) { return static_cast<TimeNs>(std::llround(seconds * 1e9)); }

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& X_0, const Eigen::Isometry3d& X_1,
                              double fraction) {
  const Eigen::Quaterniond q0(X_0.linear());
  const Eigen::Quaterniond q1(X_1.linear());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q0.slerp(fraction, q1).toRotationMatrix();
  X.translation() = (1.0 - fraction) * X_0.translation() + fraction * X_1.translation();
  return X;
}

}  // namespace

DecodeResult<TfMessageContent> DecodeTfMessage(const RawMessage& message) {
  using Result = DecodeResult<TfMessageContent>;
  // tf/tfMessage, written by ROS before tf2, has the same fields and MD5.
  auto ros = internal::DeserializeRos<tf2_msgs::TFMessage>(message, "tf/tfMessage");
  if (!ros.ok()) return Result::FailureOf(ros);
  TfMessageContent content;
  content.transforms.reserve(ros.value().transforms.size());
  for (std::size_t i = 0; i < ros.value().transforms.size(); ++i) {
    const geometry_msgs::TransformStamped& stamped = ros.value().transforms[i];
    FrameTransform transform;
    transform.stamp_ns = internal::ToTimeNs(stamped.header.stamp);
    transform.parent_frame = StripSlash(stamped.header.frame_id);
    transform.child_frame = StripSlash(stamped.child_frame_id);
    std::string error;
    if (transform.parent_frame.empty() || transform.child_frame.empty()) {
      error = " has an empty frame name";
    } else if (transform.parent_frame == transform.child_frame) {
      error = " names the same frame as parent and child";
    } else {
      error = internal::ToIsometry(stamped.transform.translation, stamped.transform.rotation, &transform.X_PC);
      if (!error.empty()) error = ": " + error;
    }
    if (!error.empty()) {
      content.dropped.push_back(DescribeMessage(message) + ": transform " + std::to_string(i) + " (" +
                                transform.parent_frame + " -> " + transform.child_frame + ")" + error);
      continue;
    }
    content.transforms.push_back(std::move(transform));
  }
  return Result::Success(std::move(content));
}

TfTree::TfTree(const TfTreeOptions& options) : options_(options) {
  PCCBF_THROW_UNLESS(options.history_s > 0.0, kConfig,
                     "tf history_s = " + std::to_string(options.history_s) +
                         ", expected a value > 0 s");
  PCCBF_THROW_UNLESS(options.max_extrapolation_s >= 0.0, kConfig,
                     "tf max_extrapolation_s = " + std::to_string(options.max_extrapolation_s) +
                         ", expected a value >= 0 s");
}

void TfTree::Add(const FrameTransform& transform, bool is_static) {
  FrameTransform sample = transform;
  sample.parent_frame = StripSlash(sample.parent_frame);
  sample.child_frame = StripSlash(sample.child_frame);
  PCCBF_DEMAND(!sample.parent_frame.empty() && !sample.child_frame.empty());
  Edge& edge = edges_[sample.child_frame];
  // tf2 keeps an edge static once it was static: a republish on /tf only updates its value.
  const bool keep_static = edge.is_static && edge.parent == sample.parent_frame;
  is_static = is_static || keep_static;
  if (edge.parent != sample.parent_frame || edge.is_static != is_static) {
    edge.parent = sample.parent_frame;
    edge.is_static = is_static;
    edge.samples.clear();
  }
  if (is_static) {
    edge.samples.assign(1, sample);
    return;
  }
  const auto later = std::upper_bound(
      edge.samples.begin(), edge.samples.end(), sample.stamp_ns,
      [](TimeNs stamp, const FrameTransform& other) { return stamp < other.stamp_ns; });
  edge.samples.insert(later, sample);
  const TimeNs oldest_kept = edge.samples.back().stamp_ns - SecondsToNs(options_.history_s);
  const auto first_kept = std::lower_bound(
      edge.samples.begin(), edge.samples.end(), oldest_kept,
      [](const FrameTransform& other, TimeNs stamp) { return other.stamp_ns < stamp; });
  edge.samples.erase(edge.samples.begin(), first_kept);
}

DecodeResult<int> TfTree::AddMessage(const RawMessage& message, bool is_static,
                                     std::vector<std::string>* dropped) {
  auto decoded = DecodeTfMessage(message);
  if (!decoded.ok()) return DecodeResult<int>::FailureOf(decoded);
  const TfMessageContent& content = decoded.value();
  for (const FrameTransform& transform : content.transforms) Add(transform, is_static);
  if (dropped != nullptr) dropped->insert(dropped->end(), content.dropped.begin(), content.dropped.end());
  return DecodeResult<int>::Success(static_cast<int>(content.transforms.size()));
}

std::vector<std::string> TfTree::Frames() const {
  std::set<std::string> frames;
  for (const auto& [child, edge] : edges_) {
    frames.insert(child);
    frames.insert(edge.parent);
  }
  return {frames.begin(), frames.end()};
}

std::string TfTree::KnownFramesText() const {
  const std::vector<std::string> frames = Frames();
  if (frames.empty()) return "the tf tree is empty";
  std::string text = "the tf tree has frames ";
  for (std::size_t i = 0; i < frames.size(); ++i) text += (i == 0 ? "" : ", ") + frames[i];
  return text;
}

std::vector<std::string> TfTree::ChainToRoot(const std::string& frame) const {
  std::vector<std::string> chain = {frame};
  std::set<std::string> seen = {frame};
  for (auto it = edges_.find(frame); it != edges_.end(); it = edges_.find(chain.back())) {
    // A re-parented frame can close a loop; the walk stops where it would repeat.
    if (!seen.insert(it->second.parent).second) break;
    chain.push_back(it->second.parent);
  }
  return chain;
}

std::string TfTree::EdgeAt(const std::string& child, const Edge& edge, TimeNs time_ns,
                           Eigen::Isometry3d* X_PC) const {
  const std::vector<FrameTransform>& samples = edge.samples;
  PCCBF_DEMAND(!samples.empty());
  if (edge.is_static) {
    *X_PC = samples.front().X_PC;
    return "";
  }
  const TimeNs tolerance_ns = SecondsToNs(options_.max_extrapolation_s);
  const TimeNs first_ns = samples.front().stamp_ns;
  const TimeNs last_ns = samples.back().stamp_ns;
  if (time_ns <= first_ns || time_ns >= last_ns) {
    const bool before = time_ns <= first_ns;
    const TimeNs nearest_ns = before ? first_ns : last_ns;
    if (std::abs(time_ns - nearest_ns) > tolerance_ns) {
      return "edge " + edge.parent + " -> " + child + " has samples from " +
             FormatTimeS(first_ns) + " to " + FormatTimeS(last_ns) + " s, none at " +
             FormatTimeS(time_ns) + " s";
    }
    *X_PC = before ? samples.front().X_PC : samples.back().X_PC;
    return "";
  }
  const auto after = std::upper_bound(
      samples.begin(), samples.end(), time_ns,
      [](TimeNs stamp, const FrameTransform& other) { return stamp < other.stamp_ns; });
  const FrameTransform& next = *after;
  const FrameTransform& previous = *(after - 1);
  const double span = static_cast<double>(next.stamp_ns - previous.stamp_ns);
  const double fraction = span > 0.0 ? static_cast<double>(time_ns - previous.stamp_ns) / span : 0.0;
  *X_PC = Interpolate(previous.X_PC, next.X_PC, fraction);
  return "";
}

DecodeResult<Eigen::Isometry3d> TfTree::Lookup(const std::string& parent_frame,
                                               const std::string& child_frame,
                                               TimeNs time_ns) const {
  using Result = DecodeResult<Eigen::Isometry3d>;
  const std::string a = StripSlash(parent_frame);
  const std::string b = StripSlash(child_frame);
  const std::string query = "tf " + a + " -> " + b + " at " + FormatTimeS(time_ns) + " s: ";
  const std::vector<std::string> known = Frames();
  for (const std::string& frame : {a, b}) {
    if (!std::binary_search(known.begin(), known.end(), frame)) {
      return Result::Failure(DecodeFailure::kInvalid,
                             query + "frame '" + frame + "' is unknown; " + KnownFramesText());
    }
  }
  const std::vector<std::string> chain_a = ChainToRoot(a);
  const std::vector<std::string> chain_b = ChainToRoot(b);
  const auto common = std::find_first_of(chain_b.begin(), chain_b.end(), chain_a.begin(),
                                         chain_a.end());
  if (common == chain_b.end()) {
    return Result::Failure(DecodeFailure::kInvalid,
                           query + "the frames are not connected (roots " + chain_a.back() +
                               " and " + chain_b.back() + "); " + KnownFramesText());
  }
  // X_RF for R the common ancestor, composed edge by edge from F up to R.
  auto pose_in_common = [&](const std::vector<std::string>& chain, Eigen::Isometry3d* X_RF) {
    *X_RF = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; chain[i] != *common; ++i) {
      Eigen::Isometry3d X_PC;
      const std::string error = EdgeAt(chain[i], edges_.at(chain[i]), time_ns, &X_PC);
      if (!error.empty()) return error;
      *X_RF = X_PC * *X_RF;
    }
    return std::string();
  };
  Eigen::Isometry3d X_RA;
  Eigen::Isometry3d X_RB;
  std::string error = pose_in_common(chain_a, &X_RA);
  if (error.empty()) error = pose_in_common(chain_b, &X_RB);
  if (!error.empty()) return Result::Failure(DecodeFailure::kInvalid, query + error);
  return Result::Success(X_RA.inverse() * X_RB);
}

}  // namespace pccbf::replay
