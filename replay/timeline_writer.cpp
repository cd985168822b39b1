#include "replay/timeline_writer.hpp"

#include "common/atomic_file.hpp"

namespace pccbf::replay {

struct TimelineWriter::Impl {
  Impl(const std::string& path, std::vector<TimerSpec> timer_specs)
      : file(path), timers(std::move(timer_specs)) {}
  AtomicFile file;
  std::vector<TimerSpec> timers;
};

TimelineWriter::TimelineWriter(const std::string& path, std::vector<TimerSpec> timers)
    : impl_(std::make_unique<Impl>(path, std::move(timers))) {
  impl_->file.stream() << "bag_time_ns,event,source,sequence,note\n";
}

TimelineWriter::~TimelineWriter() = default;

namespace {

const char* NoteOf(const ScheduledEvent& event) {
  if (event.latched_from_before) return "latched";
  switch (event.stamp_check) {
    case StampCheck::kDuplicate:
      return "duplicate";
    case StampCheck::kBackward:
      return "backward";
    case StampCheck::kOk:
      break;
  }
  return "";
}

}  // namespace

void TimelineWriter::Write(const ScheduledEvent& event, const std::string& note) {
  std::ostream& out = impl_->file.stream();
  const bool is_timer = event.kind == ScheduledEvent::Kind::kTimer;
  out << event.time_ns << (is_timer ? ",timer," : ",message,")
      << (is_timer ? impl_->timers[event.timer_index].name : event.message->topic) << ','
      << event.sequence << ',' << (note.empty() ? NoteOf(event) : note.c_str()) << '\n';
}

void TimelineWriter::Close() { impl_->file.Commit(); }

}  // namespace pccbf::replay
