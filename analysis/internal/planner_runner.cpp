#include "analysis/internal/planner_runner.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "pipeline/baselines/make_planner.hpp"

namespace pccbf::analysis::internal {
namespace {

pipeline::PlannerConfigs PlannerConfigsOf(const Parameters& p) {
  return pipeline::PlannerConfigs{p.planner, pipeline::PlanningConfigs{p.ftd, p.risk, p.cbf, p.mpc, p.solver, p.robot, p.map, p.detour},
                                  p.dcbf_nmpc, p.depth_cbf_qp};
}

}  // namespace

PlannerRunner::PlannerRunner(const Parameters& parameters, TicksCsvWriter* ticks, ReplaySummary& summary,
                             const ReplayHooks& hooks, const replay::GroundTruth* truth)
    : parameters_(parameters),
      ticks_(ticks),
      summary_(summary),
      hooks_(hooks),
      truth_(truth),
      planner_(pipeline::MakePlanner(PlannerConfigsOf(parameters))) {}

void PlannerRunner::Tick(TimeNs time_ns, const pipeline::PerceptionOutput* latest,
                         const pipeline::PerceptionStage& perception, const replay::PoseBuffer& poses,
                         const std::vector<VelocityCommand>& field_commands, const ColorFrame* color,
                         const CameraModel* camera) {
  const std::optional<replay::PoseAtStamp> pose = poses.At(time_ns, parameters_.scheduler.pose_lookup);
  pipeline::PlanResult plan;
  plan.stamp_ns = time_ns;
  PlannerTick tick{time_ns, summary_.planner_ticks++, false, "", nullptr, plan, nullptr, {}, {}, nullptr};
  // The map is the one of this tick: UpdateMap ran on its own timer since the detection tick.
  std::optional<pipeline::PerceptionOutput> inputs;
  if (latest != nullptr) {
    inputs = *latest;
    inputs->static_occupied_W = perception.map().OccupiedCentres();
    tick.perception = &*inputs;
  }
  tick.perception_stage = &perception;
  tick.color = color;
  tick.camera = camera;
  TruthClearance truth;
  if (truth_ != nullptr && pose) {
    truth = MeasureTruthClearance(*truth_, parameters_.robot, pose->sample.X_WB, time_ns);
    tick.truth = &truth;
  }
  if (latest == nullptr) {
    tick.skip_reason = "no perception output yet";
  } else if (!pose) {
    tick.skip_reason = "no pose at the tick";
  } else {
    plan = planner_->Step({time_ns, pose->sample, *inputs});
    tick.planned = true;
    tick.pose = &pose->sample;
    tick.stage = planner_.get();
    tick.figures = MeasurePlan(plan, *planner_, pose->sample);
    tick.command.linear_mps = plan.command.v_mps;
    tick.command.angular_radps = plan.command.omega_radps;
    if (plan.fallback_used) ++summary_.planner_fallbacks;
  }
  tick.command.stamp_ns = time_ns;
  if (!tick.planned) ++summary_.planner_ticks_skipped;
  if (!field_commands.empty()) {
    // Skipped ticks count too: they command zero.
    tick.field_command = &field_commands.back();
    ++summary_.commands_compared;
    summary_.max_command_diff_v_mps =
        std::max(summary_.max_command_diff_v_mps, std::abs(tick.command.linear_mps - tick.field_command->linear_mps));
    summary_.max_command_diff_omega_radps =
        std::max(summary_.max_command_diff_omega_radps,
                 std::abs(tick.command.angular_radps - tick.field_command->angular_radps));
  }
  if (ticks_ != nullptr) ticks_->Write(tick);
  if (hooks_.planner) hooks_.planner(tick);
}

}  // namespace pccbf::analysis::internal
