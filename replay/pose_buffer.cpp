#include "replay/pose_buffer.hpp"

#include <algorithm>

namespace pccbf::replay {

PoseBuffer::PoseBuffer(TimeNs history_ns) : history_ns_(history_ns) {}

bool PoseBuffer::Add(const OdometrySample& sample) {
  if (!samples_.empty() && sample.stamp_ns <= samples_.back().stamp_ns) return false;
  samples_.push_back(sample);
  while (samples_.size() > 2 && samples_.back().stamp_ns - samples_.front().stamp_ns > history_ns_) {
    samples_.pop_front();
  }
  return true;
}

std::optional<PoseAtStamp> PoseBuffer::At(TimeNs stamp_ns, PoseLookup lookup) const {
  if (samples_.empty() || stamp_ns < samples_.front().stamp_ns) return std::nullopt;
  PoseAtStamp result;
  const OdometrySample& newest = samples_.back();
  if (stamp_ns >= newest.stamp_ns) {
    result.sample = newest;
    result.source = stamp_ns == newest.stamp_ns ? PoseSource::kExact : PoseSource::kNewest;
    result.nearest_gap_ns = stamp_ns - newest.stamp_ns;
    result.sample.stamp_ns = stamp_ns;
    return result;
  }
  // The first sample after the stamp; the one before it is at or before the stamp.
  const auto after = std::upper_bound(samples_.begin(), samples_.end(), stamp_ns,
                                      [](TimeNs t, const OdometrySample& s) { return t < s.stamp_ns; });
  const OdometrySample& before = *(after - 1);
  if (before.stamp_ns == stamp_ns || lookup == PoseLookup::kLatestBefore) {
    result.sample = before;
    result.source = before.stamp_ns == stamp_ns ? PoseSource::kExact : PoseSource::kLatestBefore;
    result.nearest_gap_ns = stamp_ns - before.stamp_ns;
    result.sample.stamp_ns = stamp_ns;
    return result;
  }
  const double s = static_cast<double>(stamp_ns - before.stamp_ns) /
                   static_cast<double>(after->stamp_ns - before.stamp_ns);
  const Eigen::Quaterniond q0(before.X_WB.rotation());
  const Eigen::Quaterniond q1(after->X_WB.rotation());
  OdometrySample& blended = result.sample;
  blended.stamp_ns = stamp_ns;
  blended.X_WB = Eigen::Isometry3d::Identity();
  blended.X_WB.linear() = q0.slerp(s, q1).toRotationMatrix();
  blended.X_WB.translation() = (1.0 - s) * before.X_WB.translation() + s * after->X_WB.translation();
  blended.v_B_mps = (1.0 - s) * before.v_B_mps + s * after->v_B_mps;
  blended.w_B_radps = (1.0 - s) * before.w_B_radps + s * after->w_B_radps;
  blended.has_twist = before.has_twist && after->has_twist;
  result.source = PoseSource::kInterpolated;
  result.nearest_gap_ns = std::min(stamp_ns - before.stamp_ns, after->stamp_ns - stamp_ns);
  return result;
}

}  // namespace pccbf::replay
