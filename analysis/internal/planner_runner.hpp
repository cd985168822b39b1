#pragma once

// The planner timer's callback of the replay run (analysis/planner_tick.hpp): plans from the
// latest perception output and the pose at the tick, compares with the bag's /cmd_vel, records
// the tick in ticks.csv and the summary, and hands it to the planner hook.

#include <memory>
#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/replay_run.hpp"
#include "analysis/ticks_csv.hpp"
#include "pipeline/perception/perception_stage.hpp"
#include "pipeline/planning/planner.hpp"
#include "replay/decode_ground_truth.hpp"
#include "replay/pose_buffer.hpp"

namespace pccbf::analysis::internal {

class PlannerRunner {
 public:
  // Borrows everything; `ticks` may be null (no file), `truth` too (a bag without ground truth).
  PlannerRunner(const Parameters& parameters, TicksCsvWriter* ticks, ReplaySummary& summary, const ReplayHooks& hooks,
                const replay::GroundTruth* truth);

  // One tick at `time_ns`. `latest` is the latest detection tick's output (null before the
  // first), `perception` the stage whose map gives P_static; `field_commands` the bag's
  // /cmd_vel received so far, in receive order; `color` and `camera` the latest colour frame
  // and the settled camera model, or null (for the tick's picture only).
  void Tick(TimeNs time_ns, const pipeline::PerceptionOutput* latest, const pipeline::PerceptionStage& perception,
            const replay::PoseBuffer& poses, const std::vector<VelocityCommand>& field_commands,
            const ColorFrame* color, const CameraModel* camera);

 private:
  const Parameters& parameters_;
  TicksCsvWriter* ticks_;
  ReplaySummary& summary_;
  const ReplayHooks& hooks_;
  const replay::GroundTruth* truth_;
  std::unique_ptr<pipeline::Planner> planner_;  // Of planner.method.
};

}  // namespace pccbf::analysis::internal
