#include "samples/closed_loop.hpp"

#include <cmath>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "analysis/replay_session.hpp"
#include "samples/bag_writer.hpp"

namespace pccbf::samples {
namespace {

const char* ProfileName(RobotProfile profile) {
  return profile == RobotProfile::kJackal ? "jackal" : "turtlebot4";
}

// The planner's own outputs, which the session does not read back (see the file comment).
bool IsPlannerOutput(const std::string& topic) {
  return topic == BagTopics::kCmdVel || topic == BagTopics::kPath || topic == BagTopics::kRiskPoints;
}

}  // namespace

analysis::ParameterRequest ClosedLoopParameters(const Scenario& scenario, const analysis::ParameterRequest& user) {
  analysis::ParameterRequest request;
  request.profiles = user.profiles.empty() ? std::vector<std::string>{"paper"} : user.profiles;
  request.profiles.push_back(ProfileName(scenario.robot.profile));
  request.config_files = user.config_files;
  const Eigen::Vector2d start(scenario.robot.start.x_m, scenario.robot.start.y_m);
  const Eigen::Vector2d to_goal = scenario.robot.goal_m - start;
  // 17 digits: the value parses back to the same double.
  request.sets = {fmt::format("mpc.goal_x_m={:.17g}", scenario.robot.goal_m.x()),
                  fmt::format("mpc.goal_y_m={:.17g}", scenario.robot.goal_m.y()),
                  fmt::format("mpc.goal_yaw_rad={:.17g}", std::atan2(to_goal.y(), to_goal.x()))};
  request.sets.insert(request.sets.end(), user.sets.begin(), user.sets.end());
  return request;
}

struct ClosedLoop::Impl {
  Impl(const std::string& bag_path, const std::vector<replay::BagTopicType>& topics, TimeNs begin_ns,
       const analysis::ParameterRequest& request)
      : parameters(analysis::ResolveParameters(request)) {
    hooks.planner = [this](const analysis::PlannerTick& tick) {
      ClosedLoopTick out;
      out.time_ns = tick.time_ns;
      out.command = tick.command;
      out.planned = tick.planned;
      out.figures = tick.figures;
      if (tick.planned) {
        out.path.stamp_ns = tick.time_ns;
        for (const pipeline::UnicycleState& x : tick.plan.states) out.path.poses.push_back({x.x_m, x.y_m, x.theta_rad});
        out.risk_points = tick.plan.risk_points;
      }
      fired.push_back(std::move(out));
    };
    analysis::ReplayRequest replay_request;
    replay_request.bag_path = bag_path;
    session.emplace(replay_request, analysis::SessionBag{bag_path, topics, begin_ns, 0}, parameters.values(), hooks);
  }

  void PushBefore(TimeNs time_ns) {
    while (!held.empty() && held.begin()->first < time_ns) {
      session->Push(std::move(held.begin()->second));
      held.erase(held.begin());
    }
  }

  std::vector<ClosedLoopTick> TakeFired() {
    std::vector<ClosedLoopTick> out = std::move(fired);
    fired.clear();
    return out;
  }

  analysis::ResolvedParameters parameters;
  analysis::ReplayHooks hooks;
  std::optional<analysis::ReplaySession> session;
  // By receive time; equal times keep the order written, as a bag reader's order does per topic.
  std::multimap<TimeNs, replay::RawMessage> held;
  std::vector<ClosedLoopTick> fired;
  analysis::ReplaySummary summary;
};

ClosedLoop::ClosedLoop(const std::string& bag_path, const std::vector<replay::BagTopicType>& topics, TimeNs begin_ns,
                       const analysis::ParameterRequest& parameters)
    : impl_(std::make_unique<Impl>(bag_path, topics, begin_ns, parameters)) {}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::Take(replay::RawMessage message) {
  if (IsPlannerOutput(message.topic)) return;
  const TimeNs receive_ns = message.receive_ns;
  impl_->held.emplace(receive_ns, std::move(message));
}

std::vector<ClosedLoopTick> ClosedLoop::AdvanceTo(TimeNs time_ns) {
  impl_->PushBefore(time_ns);
  impl_->session->AdvanceTo(time_ns);
  return impl_->TakeFired();
}

std::vector<ClosedLoopTick> ClosedLoop::Finish() {
  for (auto& [receive_ns, message] : impl_->held) impl_->session->Push(std::move(message));
  impl_->held.clear();
  impl_->summary = impl_->session->Finish({});
  return impl_->TakeFired();
}

const analysis::ReplaySummary& ClosedLoop::summary() const { return impl_->summary; }

}  // namespace pccbf::samples
