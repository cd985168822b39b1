#pragma once

/// @file
/// A replay run fed message by message: what RunReplay does to a bag, with the caller handing
/// over the messages (DESIGN.md §1, "Closed loop is a replay of the bag being written").
/// RunReplay drives one from a bag reader; the closed loop (samples/closed_loop.hpp) drives one
/// with each message it writes, at the message's receive time, and steers its robot by the
/// planner hook's commands. Both see the same events in the same order, so a replay of the
/// closed loop's bag repeats its computation bit for bit.
///
/// The session resolves the topics (replay_run.hpp), sets up the scheduler with the stage timers
/// and feeds a replay::ScheduleRun: Push() the messages in receive-time order, AdvanceTo(t) to
/// fire every tick before t, Finish() at the end.
///
/// Usage:
/// @code
///   ReplaySession session(request, SessionBag{path, topics, begin_ns, end_ns}, parameters, hooks);
///   for (RawMessage& m : messages) session.Push(std::move(m));
///   ReplaySummary summary = session.Finish({});
/// @endcode

#include <memory>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/replay_run.hpp"
#include "replay/bag_damage.hpp"
#include "replay/decode_ground_truth.hpp"
#include "replay/raw_message.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::analysis {

/// What the session knows of the bag before its messages.
struct SessionBag {
  std::string path;                          ///< Names the bag in messages.
  std::vector<replay::BagTopicType> topics;  ///< Every topic the bag holds, with its type.
  TimeNs begin_ns = 0;                       ///< Receive time of the first message, or any time at or before it.
  /// Receive time of the last message; 0 when not known yet (then --duration must be 0).
  TimeNs end_ns = 0;
  /// The bag's /sim/ ground truth, read beforehand, for the ticks' ground-truth clearance;
  /// null when it has none. Borrowed: it must outlive the session.
  const replay::GroundTruth* ground_truth = nullptr;
};

class ReplaySession {
 public:
  /// Resolves the topics, creates request.out_dir (unless "") and the timeline and ticks files,
  /// and builds the stages. Borrows `parameters`, which must outlive the session; copies `hooks`.
  /// @throws pccbf::Error as RunReplay does for the topics, the window and the output folder.
  ReplaySession(const ReplayRequest& request, const SessionBag& bag, const Parameters& parameters,
                const ReplayHooks& hooks);
  ~ReplaySession();
  ReplaySession(const ReplaySession&) = delete;
  ReplaySession& operator=(const ReplaySession&) = delete;

  /// The topics the run reads (one per role present, one pose source), sorted by name.
  const std::vector<std::string>& topics() const;
  /// The last receive time the run reads, or 0 for the whole bag.
  TimeNs read_end_ns() const;
  /// The decoding of the run's frames, for BagReader::Messages to do as it reads (null when
  /// none is needed). Messages pushed without it are decoded by the session, with the same result.
  replay::MessagePreparer preparer() const;

  /// The next message in receive-time order; a topic not in topics() is ignored.
  void Push(replay::RawMessage message);
  /// Fires every timer tick before `time_ns`; no message received before it may follow.
  void AdvanceTo(TimeNs time_ns);
  /// Delivers the rest, fires the ticks to the window's end, makes RunReplay's end-of-run checks
  /// and closes the files. `damage` lists the unreadable parts of the bag (logged).
  /// @throws pccbf::Error (kInput) as RunReplay does when no pose or usable depth frame came.
  ReplaySummary Finish(std::vector<replay::BagDamage> damage);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::analysis
