#include "analysis/replay_session.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

#include "analysis/internal/replay_checks.hpp"
#include "analysis/internal/replay_sink.hpp"
#include "common/error.hpp"
#include "replay/decode_pose.hpp"
#include "replay/decode_result.hpp"
#include "replay/scheduler.hpp"
#include "replay/timeline_writer.hpp"

namespace pccbf::analysis {
namespace {

using replay::Role;
using replay::ScheduledEvent;

// Progress is reported every this many events.
constexpr std::uint64_t kProgressEvents = 256;

// Forwards the scheduler's events and reports progress now and then.
class ProgressSink final : public replay::EventSink {
 public:
  ProgressSink(replay::EventSink& inner, const std::function<void(double, double)>& progress, TimeNs begin_ns,
               TimeNs end_ns)
      : inner_(inner),
        progress_(progress),
        begin_ns_(begin_ns),
        total_s_(1e-9 * static_cast<double>(end_ns - begin_ns)) {}
  void OnEvent(const ScheduledEvent& event) override {
    inner_.OnEvent(event);
    if (progress_ && ++events_ % kProgressEvents == 0) {
      progress_(1e-9 * static_cast<double>(event.time_ns - begin_ns_), total_s_);
    }
  }

 private:
  replay::EventSink& inner_;
  const std::function<void(double, double)>& progress_;
  TimeNs begin_ns_;
  double total_s_;
  std::uint64_t events_ = 0;
};

// The roles the run reads: one pose source (odometry when present, else the wrapper's pose).
std::map<std::string, Role> ReadRoles(const replay::TopicProfile& topics) {
  std::map<std::string, Role> roles;
  const bool has_odom = topics.role(Role::kOdom).present;
  for (const replay::ResolvedRole& resolved : topics.roles) {
    if (!resolved.present || (resolved.role == Role::kPose && has_odom)) continue;
    roles.emplace(resolved.topic, resolved.role);
  }
  return roles;
}

}  // namespace

struct ReplaySession::Impl {
  Impl(const ReplayRequest& request_in, const SessionBag& bag, const Parameters& parameters_in,
       const ReplayHooks& hooks_in)
      : request(request_in), parameters(parameters_in), hooks(hooks_in) {
    request.bag_path = bag.path;
    PCCBF_THROW_UNLESS(request.start_s >= 0.0, kConfig,
                       "--start must be >= 0 s, got " + std::to_string(request.start_s));
    PCCBF_THROW_UNLESS(request.duration_s >= 0.0, kConfig,
                       "--duration must be >= 0 s (0: to the end), got " + std::to_string(request.duration_s));
    const std::vector<replay::TopicRemap> remaps = replay::ParseTopicRemaps(request.topic_remaps);
    summary.topics = replay::ResolveTopicProfile(bag.topics, remaps, request.camera_ns);
    replay::RequireRemappedTopics(summary.topics);
    if (!replay::CanReplay(summary.topics)) {
      std::string why;
      for (const replay::ReplayConsequence& consequence : replay::ReplayConsequences(summary.topics)) {
        if (consequence.blocks_replay) why += (why.empty() ? "" : "; ") + consequence.text;
      }
      ThrowInputError(bag.path + ": " + why + " (see `pccbf info " + bag.path + "`)");
    }
    roles = ReadRoles(summary.topics);
    for (const auto& [topic, role] : roles) topics.push_back(topic);

    summary.bag_begin_ns = bag.begin_ns;
    summary.bag_end_ns = bag.end_ns;
    replay::ScheduleOptions options;
    options.anchor_topic = summary.topics.role(Role::kDepth).topic;
    options.window_begin_ns = bag.begin_ns + replay::SecondsToNs(request.start_s);
    if (bag.end_ns != 0) {
      PCCBF_THROW_UNLESS(options.window_begin_ns <= bag.end_ns, kConfig,
                         "--start " + std::to_string(request.start_s) + " s is past the end of " + bag.path + " (" +
                             std::to_string(1e-9 * static_cast<double>(bag.end_ns - bag.begin_ns)) + " s long)");
    } else {
      PCCBF_THROW_UNLESS(request.duration_s == 0.0, kConfig,
                         bag.path + ": --duration needs the bag's end, which is not known yet");
    }
    // The window ends at the bag's end: timer ticks past it never happened.
    options.window_end_ns =
        request.duration_s > 0.0
            ? std::min(options.window_begin_ns + replay::SecondsToNs(request.duration_s), bag.end_ns)
            : 0;
    if (summary.topics.role(Role::kTfStatic).present) {
      options.latched_topics.push_back(summary.topics.role(Role::kTfStatic).topic);
    }
    window_begin_ns = options.window_begin_ns;
    window_end_ns = options.window_end_ns;
    const std::vector<replay::TimerSpec> timers = internal::StageTimers(parameters.scheduler, summary.topics);
    for (const replay::TimerSpec& timer : timers) summary.timer_names.push_back(timer.name);

    if (!request.out_dir.empty()) {
      std::error_code error;
      std::filesystem::create_directories(request.out_dir, error);
      PCCBF_THROW_UNLESS(
          std::filesystem::is_directory(request.out_dir), kInput,
          request.out_dir + ": cannot create the output folder" + (error ? ": " + error.message() : std::string()));
      const std::filesystem::path out(request.out_dir);
      summary.timeline_path = (out / "timeline.csv").string();
      summary.ticks_path = (out / "ticks.csv").string();
      timeline.emplace(summary.timeline_path, timers);
      ticks.emplace(request.out_dir);
    }

    summary.person_source = pipeline::ResolvePersonSource(
        parameters.detector.person_source, parameters.detector.model_path,
        summary.topics.role(Role::kDetections).present, summary.topics.role(Role::kColor).present);
    sink = internal::MakeReplaySink(parameters, request, roles, timeline ? &*timeline : nullptr,
                                    ticks ? &*ticks : nullptr, summary, this->hooks, bag.ground_truth);
    const TimeNs progress_end_ns = window_end_ns != 0 ? window_end_ns : bag.end_ns;
    progress_sink = std::make_unique<ProgressSink>(*sink, this->hooks.progress, window_begin_ns, progress_end_ns);
    scheduler.emplace(timers, options);
    run = std::make_unique<replay::ScheduleRun>(*scheduler, *progress_sink);
  }

  ReplayRequest request;
  const Parameters& parameters;
  const ReplayHooks hooks;  // A copy: the sinks borrow it for the session's life.
  ReplaySummary summary;
  std::map<std::string, Role> roles;
  std::vector<std::string> topics;
  TimeNs window_begin_ns = 0;
  TimeNs window_end_ns = 0;
  std::optional<replay::TimelineWriter> timeline;
  std::optional<TicksCsvWriter> ticks;
  std::unique_ptr<internal::ReplaySink> sink;
  std::unique_ptr<ProgressSink> progress_sink;
  std::optional<replay::Scheduler> scheduler;
  std::unique_ptr<replay::ScheduleRun> run;
};

ReplaySession::ReplaySession(const ReplayRequest& request, const SessionBag& bag, const Parameters& parameters,
                             const ReplayHooks& hooks)
    : impl_(std::make_unique<Impl>(request, bag, parameters, hooks)) {}

ReplaySession::~ReplaySession() = default;

const std::vector<std::string>& ReplaySession::topics() const { return impl_->topics; }

TimeNs ReplaySession::read_end_ns() const { return impl_->window_end_ns; }

replay::MessagePreparer ReplaySession::preparer() const { return impl_->sink->Preparer(); }

void ReplaySession::Push(replay::RawMessage message) {
  if (impl_->roles.count(message.topic) == 0) return;
  impl_->run->Push(std::move(message));
}

void ReplaySession::AdvanceTo(TimeNs time_ns) { impl_->run->AdvanceTo(time_ns); }

ReplaySummary ReplaySession::Finish(std::vector<replay::BagDamage> damage) {
  Impl& s = *impl_;
  ReplaySummary& summary = s.summary;
  summary.schedule = s.run->Finish();
  summary.window_begin_ns = s.window_begin_ns;
  summary.window_end_ns = s.window_end_ns != 0 ? s.window_end_ns : summary.schedule.last_ns;
  summary.damage = std::move(damage);
  for (const replay::BagDamage& part : summary.damage) {
    const std::string span = part.start_ns < 0 ? std::string()
                                               : " (" + replay::FormatTimeS(part.start_ns) + " to " +
                                                     replay::FormatTimeS(part.end_ns) + " s)";
    if (s.hooks.log) {
      s.hooks.log("warning: " + s.request.bag_path + ": unreadable from byte " + std::to_string(part.offset_bytes) +
                  span + ": " + part.what + "; its messages are missing from the replay");
    }
  }
  std::string pose_topics;
  for (Role role : {Role::kOdom, Role::kPose}) {
    const replay::ResolvedRole& resolved = summary.topics.role(role);
    if (resolved.present && s.roles.count(resolved.topic) != 0) {
      pose_topics += (pose_topics.empty() ? "" : ", ") + resolved.topic;
    }
  }
  replay::RequirePoseSamples(s.sink->pose_samples(), pose_topics);
  if (s.timeline) s.timeline->Close();
  internal::RequireUsableDepth(s.request, s.parameters, summary);
  if (s.ticks) s.ticks->Close();
  const std::string pose_warning = internal::PoseGapWarning(s.parameters, summary);
  if (!pose_warning.empty()) {
    summary.warnings.push_back(pose_warning);
    if (s.hooks.log) s.hooks.log("warning: " + pose_warning);
  }
  const TimeNs end_ns = s.window_end_ns != 0 ? s.window_end_ns : summary.bag_end_ns;
  if (s.hooks.progress && end_ns > s.window_begin_ns) {
    const double total_s = 1e-9 * static_cast<double>(end_ns - s.window_begin_ns);
    s.hooks.progress(total_s, total_s);
  }
  return summary;
}

}  // namespace pccbf::analysis
