#pragma once

// The replay run's event sink: decodes each scheduled message into the inputs a timer callback
// may see, runs the stages on their timers (map update, detection and tracking, the planner),
// writes the timeline, and counts what it skipped. The session (replay_session.hpp) owns one.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/replay_run.hpp"
#include "analysis/ticks_csv.hpp"
#include "replay/decode_ground_truth.hpp"
#include "replay/scheduler.hpp"
#include "replay/timeline_writer.hpp"
#include "replay/topic_profile.hpp"

namespace pccbf::analysis::internal {

// The scheduler's timers, in the pipeline's stage order (the planner last); with
// scheduler.timing recorded the planner follows the bag's /cmd_vel.
// Throws Error (kConfig) for recorded timing on a bag without /cmd_vel.
std::vector<replay::TimerSpec> StageTimers(const replay::SchedulerConfig& config, const replay::TopicProfile& topics);

class ReplaySink : public replay::EventSink {
 public:
  // Pose samples decoded so far.
  virtual std::uint64_t pose_samples() const = 0;
  // The decoding of this run's depth and colour frames, to run ahead on the bag reader's
  // thread (null when there is none to do); the sink takes the result from the message.
  virtual replay::MessagePreparer Preparer() const = 0;
};

// The sink of one run. Everything is borrowed and must outlive it; `timeline` and `ticks` may be
// null (no files), `truth` too (no ground truth). `summary.topics` and `summary.person_source`
// must be set.
std::unique_ptr<ReplaySink> MakeReplaySink(const Parameters& parameters, const ReplayRequest& request,
                                           const std::map<std::string, replay::Role>& roles,
                                           replay::TimelineWriter* timeline, TicksCsvWriter* ticks,
                                           ReplaySummary& summary, const ReplayHooks& hooks,
                                           const replay::GroundTruth* truth);

}  // namespace pccbf::analysis::internal
