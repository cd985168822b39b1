#include "replay/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <memory>
#include <string_view>
#include <utility>

#include "common/error.hpp"

namespace pccbf::replay {
namespace {

constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();

// A topic's history, for the stamp and gap checks.
// The receive intervals a topic's median period is taken over: its latest ones, so that the
// work and memory per message stay bounded however long the bag (a median over all of them was
// quadratic in the topic's message count), and a rate that changes is followed.
constexpr std::size_t kMedianWindow = 64;

struct TopicState {
  TimeNs last_stamp_ns = -1;
  TimeNs last_receive_ns = -1;
  std::deque<TimeNs> periods_ns;  // The latest kMedianWindow receive intervals.
};

TimeNs MedianPeriod(const std::deque<TimeNs>& periods) {
  std::vector<TimeNs> sorted(periods.begin(), periods.end());
  const auto middle = sorted.begin() + sorted.size() / 2;
  std::nth_element(sorted.begin(), middle, sorted.end());
  return *middle;
}

// The run's mutable state: the timers' next ticks and the per-source counters.
class EventLoop {
 public:
  EventLoop(const std::vector<TimerSpec>& timers, const ScheduleOptions& options, EventSink& sink)
      : timers_(timers), options_(options), sink_(sink), next_tick_ns_(timers.size(), kNever),
        tick_index_(timers.size(), 0) {
    summary_.timer_ticks.assign(timers.size(), 0);
  }

  bool InWindow(TimeNs time_ns) const {
    return time_ns >= options_.window_begin_ns &&
           (options_.window_end_ns == 0 || time_ns <= options_.window_end_ns);
  }

  bool IsLatched(const std::string& topic) const {
    return std::find(options_.latched_topics.begin(), options_.latched_topics.end(), topic) !=
           options_.latched_topics.end();
  }

  // Delivers one group of messages that share a receive time, after the ticks before it.
  void DeliverGroup(std::vector<RawMessage>& group, TimeNs time_ns, bool latched_from_before) {
    if (!latched_from_before) FireTicksBefore(time_ns);
    std::stable_sort(group.begin(), group.end(),
                     [](const RawMessage& a, const RawMessage& b) { return a.topic < b.topic; });
    for (const RawMessage& message : group) {
      ScheduledEvent event;
      event.kind = ScheduledEvent::Kind::kMessage;
      event.time_ns = time_ns;
      event.message = &message;
      event.latched_from_before = latched_from_before;
      event.stamp_check = CheckAndCount(message, latched_from_before);
      event.sequence = summary_.topics[message.topic].messages++;
      Emit(event);
      if (!latched_from_before) StartOrFollowTimers(message);
    }
  }

  void FireTicksBefore(TimeNs time_ns) { FireTicks(time_ns, /*inclusive=*/false); }

  // At the end: ticks up to the window end, or up to the last event when the window is open.
  void Finish() {
    const TimeNs end_ns = options_.window_end_ns != 0 ? options_.window_end_ns : summary_.last_ns;
    if (end_ns >= 0) FireTicks(end_ns, /*inclusive=*/true);
  }

  ScheduleSummary TakeSummary() { return std::move(summary_); }
  void CountOutOfOrder() { ++summary_.out_of_order_receive; }

 private:
  void FireTicks(TimeNs limit_ns, bool inclusive) {
    while (true) {
      int due = -1;
      for (std::size_t i = 0; i < timers_.size(); ++i) {
        const TimeNs tick = next_tick_ns_[i];
        const bool ready = inclusive ? tick <= limit_ns : tick < limit_ns;
        if (tick != kNever && ready && (due < 0 || tick < next_tick_ns_[due])) due = static_cast<int>(i);
      }
      if (due < 0) return;
      ScheduledEvent event;
      event.kind = ScheduledEvent::Kind::kTimer;
      event.time_ns = next_tick_ns_[due];
      event.timer_index = due;
      event.sequence = summary_.timer_ticks[due]++;
      Emit(event);
      AdvanceTimer(static_cast<std::size_t>(due));
    }
  }

  void AdvanceTimer(std::size_t index) {
    const TimerSpec& timer = timers_[index];
    if (!timer.follow_topic.empty()) {
      next_tick_ns_[index] = kNever;
      return;
    }
    // Integer multiples of the period from t0, so ticks never drift.
    ++tick_index_[index];
    next_tick_ns_[index] = summary_.anchor_ns + static_cast<TimeNs>(tick_index_[index]) * timer.period_ns;
  }

  void StartOrFollowTimers(const RawMessage& message) {
    if (summary_.anchor_ns < 0 && message.topic == options_.anchor_topic) {
      summary_.anchor_ns = message.receive_ns;
      for (std::size_t i = 0; i < timers_.size(); ++i) {
        if (timers_[i].follow_topic.empty()) next_tick_ns_[i] = message.receive_ns;
      }
    }
    for (std::size_t i = 0; i < timers_.size(); ++i) {
      if (timers_[i].follow_topic == message.topic) next_tick_ns_[i] = message.receive_ns;
    }
  }

  StampCheck CheckAndCount(const RawMessage& message, bool latched_from_before) {
    TopicState& state = topic_state_[message.topic];
    TopicCounts& counts = summary_.topics[message.topic];
    if (!latched_from_before && state.last_receive_ns >= 0) {
      const TimeNs period = message.receive_ns - state.last_receive_ns;
      if (state.periods_ns.size() >= 3) {
        const TimeNs median = MedianPeriod(state.periods_ns);
        if (median > 0 && static_cast<double>(period) > options_.gap_factor * static_cast<double>(median)) {
          ++counts.gaps;
          counts.largest_gap_ns = std::max(counts.largest_gap_ns, period);
        }
      }
      state.periods_ns.push_back(period);
      if (state.periods_ns.size() > kMedianWindow) state.periods_ns.pop_front();
    }
    state.last_receive_ns = message.receive_ns;

    const TimeNs stamp = HeaderStampNs(message);
    if (stamp < 0) return StampCheck::kOk;
    StampCheck check = StampCheck::kOk;
    if (state.last_stamp_ns >= 0 && stamp == state.last_stamp_ns) {
      check = StampCheck::kDuplicate;
      ++counts.duplicates;
    } else if (state.last_stamp_ns >= 0 && stamp < state.last_stamp_ns) {
      check = StampCheck::kBackward;
      ++counts.backward;
    }
    if (check == StampCheck::kOk) state.last_stamp_ns = stamp;
    return check;
  }

  void Emit(const ScheduledEvent& event) {
    if (summary_.first_ns < 0) summary_.first_ns = event.time_ns;
    summary_.last_ns = std::max(summary_.last_ns, event.time_ns);
    ++summary_.events;
    sink_.OnEvent(event);
  }

  const std::vector<TimerSpec>& timers_;
  const ScheduleOptions& options_;
  EventSink& sink_;
  std::vector<TimeNs> next_tick_ns_;
  std::vector<std::uint64_t> tick_index_;
  std::map<std::string, TopicState> topic_state_;
  ScheduleSummary summary_;
};

}  // namespace

Scheduler::Scheduler(std::vector<TimerSpec> timers, ScheduleOptions options)
    : timers_(std::move(timers)), options_(std::move(options)) {
  for (const TimerSpec& timer : timers_) {
    PCCBF_THROW_UNLESS(!timer.follow_topic.empty() || timer.period_ns > 0, kConfig,
                       "timer '" + timer.name + "': period must be > 0 s, got " +
                           std::to_string(timer.period_ns) + " ns");
  }
  PCCBF_THROW_UNLESS(options_.window_end_ns == 0 || options_.window_end_ns >= options_.window_begin_ns,
                     kConfig, "replay window is empty: it ends before it begins");
}

// The pending group of equal receive times and the latched messages from before the window,
// around the event loop.
struct ScheduleRun::Impl {
  Impl(const Scheduler& scheduler, EventSink& sink)
      : options(scheduler.options()), loop(scheduler.timers(), options, sink),
        latched_delivered(options.window_begin_ns == 0) {}

  void FlushGroup() {
    if (!group.empty()) loop.DeliverGroup(group, group_time, /*latched_from_before=*/false);
    group.clear();
  }

  void DeliverLatched() {
    if (latched_delivered) return;
    latched_delivered = true;
    if (!latched.empty()) loop.DeliverGroup(latched, options.window_begin_ns, /*latched_from_before=*/true);
    latched.clear();
  }

  const ScheduleOptions& options;
  EventLoop loop;
  std::vector<RawMessage> group;
  std::vector<RawMessage> latched;
  TimeNs group_time = -1;
  TimeNs last_receive = std::numeric_limits<TimeNs>::min();
  bool latched_delivered;
};

ScheduleRun::ScheduleRun(const Scheduler& scheduler, EventSink& sink)
    : impl_(std::make_unique<Impl>(scheduler, sink)) {}

ScheduleRun::~ScheduleRun() = default;

void ScheduleRun::Push(RawMessage message) {
  Impl& run = *impl_;
  if (message.receive_ns < run.last_receive) run.loop.CountOutOfOrder();
  run.last_receive = std::max(run.last_receive, message.receive_ns);
  if (message.receive_ns < run.options.window_begin_ns) {
    if (run.loop.IsLatched(message.topic)) run.latched.push_back(std::move(message));
    return;
  }
  if (!run.loop.InWindow(message.receive_ns)) return;
  run.DeliverLatched();
  if (message.receive_ns != run.group_time) {
    run.FlushGroup();
    run.group_time = message.receive_ns;
  }
  run.group.push_back(std::move(message));
}

void ScheduleRun::AdvanceTo(TimeNs time_ns) {
  Impl& run = *impl_;
  if (time_ns < run.options.window_begin_ns || !run.loop.InWindow(time_ns)) return;
  run.DeliverLatched();
  if (run.group_time < time_ns) run.FlushGroup();
  run.loop.FireTicksBefore(time_ns);
}

ScheduleSummary ScheduleRun::Finish() {
  impl_->FlushGroup();
  impl_->DeliverLatched();
  impl_->loop.Finish();
  return impl_->loop.TakeSummary();
}

ScheduleSummary Scheduler::Run(MessageSource& source, EventSink& sink) const {
  ScheduleRun run(*this, sink);
  RawMessage message;
  while (source.Next(&message)) run.Push(std::move(message));
  return run.Finish();
}

TimeNs HeaderStampNs(const RawMessage& message) {
  // The stored definition of a stamped type starts with "Header header" (comments first).
  std::string_view definition(message.type->definition);
  std::size_t line_start = 0;
  while (line_start < definition.size()) {
    std::size_t line_end = definition.find('\n', line_start);
    if (line_end == std::string_view::npos) line_end = definition.size();
    std::string_view line = definition.substr(line_start, line_end - line_start);
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first != std::string_view::npos && line[first] != '#') {
      line = line.substr(first);
      const bool has_header = line.rfind("Header ", 0) == 0 || line.rfind("std_msgs/Header ", 0) == 0;
      if (!has_header || message.bytes.size() < 12) return -1;
      std::uint32_t sec = 0;
      std::uint32_t nsec = 0;
      std::memcpy(&sec, message.bytes.data() + 4, 4);   // After the uint32 seq.
      std::memcpy(&nsec, message.bytes.data() + 8, 4);
      return static_cast<TimeNs>(sec) * 1000000000 + nsec;
    }
    line_start = line_end + 1;
  }
  return -1;
}

TimeNs SecondsToNs(double seconds) { return static_cast<TimeNs>(std::llround(seconds * 1e9)); }

}  // namespace pccbf::replay
