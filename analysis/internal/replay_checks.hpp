#pragma once

// What a finished replay run must have delivered, and what its skipped ticks mean: the checks
// RunReplay makes after the scheduler has run.

#include <string>

#include "analysis/parameters.hpp"
#include "analysis/replay_run.hpp"

namespace pccbf::analysis::internal {

// Throws Error (kInput), naming the bag and the depth topic, when not one depth frame decoded
// (with the first decode failure) or, in a run with stages, when no frame reached a stage; the
// message counts the ticks skipped per reason, says what a camera model waited for (the
// camera_info topic's counts and first failure), and names the bag's unreadable parts, which
// may have held what was missing.
void RequireUsableDepth(const ReplayRequest& request, const Parameters& parameters, const ReplaySummary& summary);

// The warning for ticks skipped because the nearest pose was farther than
// scheduler.max_pose_gap_s from the depth stamp, or "" when none was.
std::string PoseGapWarning(const Parameters& parameters, const ReplaySummary& summary);

}  // namespace pccbf::analysis::internal
