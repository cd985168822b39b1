#pragma once

/// @file
/// `timeline.csv`: one row per scheduler event, the replay's record of what happened when.
///
/// Columns: `bag_time_ns,event,source,sequence,note`
/// - `event` is `message` or `timer`; `source` the topic or timer name; `sequence` counts per
///   source from 0;
/// - `note` is empty, or one of `duplicate`, `backward` (header-stamp checks), `latched`
///   (a latched message recorded before the replay window), or a skip reason given by the
///   caller (for example `skipped: decode failed`).
/// The file is written through an AtomicFile: it appears whole when Close() succeeds.

#include <memory>
#include <string>
#include <vector>

#include "replay/scheduler.hpp"

namespace pccbf::replay {

class TimelineWriter {
 public:
  /// @param timers the scheduler's timers, to name timer events.
  /// @throws pccbf::Error (kInput) if `path` cannot be created.
  TimelineWriter(const std::string& path, std::vector<TimerSpec> timers);
  ~TimelineWriter();
  TimelineWriter(const TimelineWriter&) = delete;
  TimelineWriter& operator=(const TimelineWriter&) = delete;

  /// Appends one row; `note` overrides the note derived from the event when not empty.
  void Write(const ScheduledEvent& event, const std::string& note = "");

  /// Finishes the file and moves it into place.
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::replay
