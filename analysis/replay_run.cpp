#include "analysis/replay_run.hpp"

#include <utility>

#include "analysis/replay_session.hpp"
#include "replay/bag_reader.hpp"

namespace pccbf::analysis {

ReplaySummary RunReplay(const ReplayRequest& request, const Parameters& parameters,
                        const ReplayHooks& hooks) {
  replay::BagReader bag(request.bag_path);
  ReplaySession session(request, SessionBag{request.bag_path, bag.topics(), bag.begin_ns(), bag.end_ns()},
                        parameters, hooks);
  // Latched topics are read from the start of the bag; the scheduler holds them back.
  auto source = bag.Messages(session.topics(), 0, session.read_end_ns());
  replay::RawMessage message;
  while (source->Next(&message)) session.Push(std::move(message));
  return session.Finish(bag.damage());
}

}  // namespace pccbf::analysis
