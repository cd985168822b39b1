#pragma once

/// @file
/// The bag-time discrete-event scheduler (DESIGN.md §2).
///
/// Every message is an event at its recorded receive time. Every pipeline stage has a timer
/// that fires at `t0 + k * period` (k = 0, 1, ...), with t0 the receive time of the first
/// message on the anchor topic (the first depth frame), or at the receive times of a followed
/// topic (`--timing recorded`: the planner ticks when the field planner published /cmd_vel).
/// Nothing reads the wall clock, so the same bag and timers give the same events on every run.
///
/// Order of events with equal times, fixed and documented:
///  1. messages before timers: a callback at time t sees every message received at or before t;
///  2. among messages of one time: by topic name, then in the bag's order;
///  3. among timers of one time: in the order the timers were given (the pipeline's stage order).
///
/// Per topic, messages that carry a std_msgs/Header are checked for header-stamp trouble: a
/// stamp equal to the previous one is a duplicate, an earlier one a backward jump; both are
/// delivered flagged, so the caller decides (the replay skips them and counts them). A receive
/// time gap longer than `gap_factor` times the median of the topic's latest 64 periods is counted.
///
/// Usage:
/// @code
///   Scheduler scheduler(timers, options);
///   ScheduleSummary summary = scheduler.Run(source, sink);
///   // or, message by message: ScheduleRun run(scheduler, sink); run.Push(m); run.AdvanceTo(t); ...
/// @endcode

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// One timer of the schedule.
struct TimerSpec {
  std::string name;          ///< Shown in the timeline, e.g. "planner".
  TimeNs period_ns = 0;      ///< > 0 for a periodic timer; ignored if follow_topic is set.
  std::string follow_topic;  ///< If set, the timer fires at each receive time of this topic.
};

/// What the scheduler is asked to do besides the timers.
struct ScheduleOptions {
  std::string anchor_topic;      ///< Periodic timers are phase-locked to its first message.
  TimeNs window_begin_ns = 0;    ///< Messages before this are not delivered (0: from the start)...
  TimeNs window_end_ns = 0;      ///< ...nor after this (0: to the end). Timers stop here too.
  std::vector<std::string> latched_topics;  ///< Delivered even from before window_begin_ns.
  double gap_factor = 3.0;       ///< A receive gap over this many (recent) median periods is counted.
};

/// Header-stamp checks of one message.
enum class StampCheck {
  kOk,            ///< No header, or its stamp is later than the previous one on the topic.
  kDuplicate,     ///< Same header stamp as the previous message on the topic.
  kBackward,      ///< Earlier header stamp than the previous message on the topic.
};

/// One event handed to the sink.
struct ScheduledEvent {
  enum class Kind { kMessage, kTimer };
  Kind kind = Kind::kMessage;
  TimeNs time_ns = 0;            ///< Event time in bag time.
  std::uint64_t sequence = 0;    ///< Per source (topic or timer), from 0.
  int timer_index = -1;          ///< Index into the timers for a timer event.
  const RawMessage* message = nullptr;  ///< The message for a message event; valid during the call.
  StampCheck stamp_check = StampCheck::kOk;
  bool latched_from_before = false;     ///< A latched message recorded before the window.
};

/// Receives the events in order. Not owned by the scheduler.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void OnEvent(const ScheduledEvent& event) = 0;
};

/// A time-ordered stream of messages (the bag reader, or a test's list).
class MessageSource {
 public:
  virtual ~MessageSource() = default;
  /// Fills `message` with the next message in receive-time order; false at the end.
  virtual bool Next(RawMessage* message) = 0;
};

/// Counts of one topic over a run.
struct TopicCounts {
  std::uint64_t messages = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t backward = 0;
  std::uint64_t gaps = 0;
  TimeNs largest_gap_ns = 0;
};

/// What a run did.
struct ScheduleSummary {
  std::map<std::string, TopicCounts> topics;
  std::vector<std::uint64_t> timer_ticks;   ///< Per timer, in the timers' order.
  TimeNs anchor_ns = -1;                    ///< t0, or -1 if the anchor topic never appeared.
  TimeNs first_ns = -1;                     ///< Time of the first event, -1 if none.
  TimeNs last_ns = -1;                      ///< Time of the last event.
  std::uint64_t events = 0;
  std::uint64_t out_of_order_receive = 0;   ///< Messages whose receive time went back (source bug).
};

/// Runs the event loop. Copyable; holds only its configuration.
class Scheduler {
 public:
  /// @throws pccbf::Error (kConfig) if a periodic timer has period <= 0 or the window is empty.
  Scheduler(std::vector<TimerSpec> timers, ScheduleOptions options);

  /// Pulls every message from `source`, interleaves the timer ticks, and hands each event to
  /// `sink` in the documented order.
  ScheduleSummary Run(MessageSource& source, EventSink& sink) const;

  const std::vector<TimerSpec>& timers() const { return timers_; }
  const ScheduleOptions& options() const { return options_; }

 private:
  std::vector<TimerSpec> timers_;
  ScheduleOptions options_;
};

/// A run fed by its caller instead of a MessageSource: the closed loop, whose messages are made
/// as the run goes and depend on what earlier timer callbacks did. Push() the messages in
/// receive-time order; AdvanceTo(t) promises that none will come before t, so every event before
/// t is handed to the sink now (a timer callback at t' < t sees exactly what a replay of the
/// same messages shows it). Scheduler::Run is this loop over a source, so both give the same
/// events. Borrows the scheduler and the sink, which must outlive it.
class ScheduleRun {
 public:
  ScheduleRun(const Scheduler& scheduler, EventSink& sink);
  ~ScheduleRun();
  ScheduleRun(const ScheduleRun&) = delete;
  ScheduleRun& operator=(const ScheduleRun&) = delete;

  /// The next message; one received before the previous is delivered and counted as out of order.
  void Push(RawMessage message);
  /// Delivers every message and fires every timer tick before `time_ns`.
  void AdvanceTo(TimeNs time_ns);
  /// Delivers the rest, fires the ticks to the window's end, and returns the summary.
  ScheduleSummary Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The header stamp of a serialized message whose definition starts with a std_msgs/Header,
/// or -1 when the type has no header (e.g. geometry_msgs/Twist) or the bytes are too short.
TimeNs HeaderStampNs(const RawMessage& message);

/// Seconds to integer nanoseconds, rounded to the nearest nanosecond.
TimeNs SecondsToNs(double seconds);

}  // namespace pccbf::replay
