#pragma once

/// @file
/// The robot pose at an image's stamp, from the odometry received so far.
///
/// Odometry (or PoseStamped) samples arrive in bag order; a depth frame is stamped at its
/// exposure. `kInterpolate` blends the two samples around the stamp (linear in position and
/// velocity, spherical in orientation); `kLatestBefore` takes the last sample at or before it.
/// The buffer never extrapolates: a stamp past the newest sample gets the newest one, and the
/// lookup says so, because in the field the planner could not have known more either.

#include <cstddef>
#include <deque>
#include <optional>

#include "pipeline/inputs.hpp"
#include "replay/scheduler_config.hpp"  // PoseLookup (scheduler.pose_lookup)

namespace pccbf::replay {

/// How the returned pose relates to the samples.
enum class PoseSource {
  kExact,         ///< A sample carries exactly this stamp.
  kInterpolated,  ///< Blended between the samples before and after the stamp.
  kLatestBefore,  ///< The last sample before the stamp (kLatestBefore lookups).
  kNewest,        ///< The stamp is past the newest sample, which is returned unchanged.
};

/// A looked-up pose with where it came from.
struct PoseAtStamp {
  OdometrySample sample;       ///< stamp_ns is the requested stamp.
  PoseSource source = PoseSource::kExact;
  TimeNs nearest_gap_ns = 0;   ///< Distance in time to the nearest sample used.
};

/// A bounded, time-ordered history of odometry samples. Copyable.
class PoseBuffer {
 public:
  /// Keeps samples no older than `history_ns` before the newest one (and at least two).
  explicit PoseBuffer(TimeNs history_ns = 10'000'000'000);

  /// Adds a sample. Returns false, and ignores it, if its stamp is not after the newest one.
  bool Add(const OdometrySample& sample);

  /// The pose at `stamp_ns`, or nullopt if the buffer is empty or the stamp precedes every
  /// sample still held.
  std::optional<PoseAtStamp> At(TimeNs stamp_ns, PoseLookup lookup) const;

  std::size_t size() const { return samples_.size(); }

 private:
  TimeNs history_ns_;
  std::deque<OdometrySample> samples_;
};

}  // namespace pccbf::replay
