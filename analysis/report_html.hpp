#pragma once

/// @file
/// `report.html` of a replay (DESIGN.md §5, issue 13): one self-contained page that opens
/// offline from the output folder. It holds the summary with the run's metrics (run_metrics.hpp),
/// the near-collision events with their causes and, when the replay wrote frames, the worst
/// tick's picture; plots against bag time drawn by uPlot (vendored in third_party/uplot,
/// inlined into the page): clearance to the nearest static and dynamic map point (and, with
/// ground truth, to the nearest true solid and pedestrian), speed and turn rate, the smallest CBF margin, solve time
/// and the difference from the field command; and a tick scrubber: moving it (or clicking a
/// plot) shows that tick's numbers, its frame and the events around it. `report.html#tick=K`
/// opens at tick K.
///
/// The page's data is report.json's content plus one series per plotted quantity. Solve time is
/// wall time, so unlike report.json the page differs between runs.

#include <string>
#include <vector>

#include "analysis/near_collision.hpp"
#include "analysis/replay_run.hpp"

namespace pccbf::analysis {

/// Writes the page to `path` through an AtomicFile, with uPlot read from the shipped data
/// (common/data_dir.hpp: share/pccbf/uplot/).
/// @throws pccbf::Error (kInput) naming the file when uPlot is missing or the page cannot be
///   written.
void WriteReportHtml(const std::string& path, const std::string& bag_path, const ReplaySummary& summary,
                     const std::vector<TickRecord>& records, const std::vector<NearCollisionEvent>& events);

}  // namespace pccbf::analysis
