#pragma once

/// @file
/// What-if comparisons (DESIGN.md §5, issue 13): a bag replayed with the baseline's parameters
/// and again with changed ones, and what changed. The runs themselves are ordinary replays
/// into one folder each (`pccbf whatif` starts them, in parallel); this file plans the runs and
/// compares their outputs (`report.json` and `ticks.csv`), deterministically:
///
/// @code
///   std::vector<WhatIfRun> runs = PlanWhatIfRuns({"cbf.gamma=0.5"}, {"cbf.delta_d_m=0.3,0.5"}, "out");
///   // ... replay runs[i] into runs[i].dir with its assignments after the baseline's layers ...
///   nlohmann::ordered_json comparison = CompareWhatIfRuns("run.bag", bag_start_ns, runs);
///   WriteWhatIfReport("out", comparison);   // out/whatif.json, out/whatif.html
/// @endcode
///
/// whatif.json:
/// @code
/// { "schema_version": 1, "bag": "run.bag",
///   "runs": [ { "name": "baseline" | "variant-1" ..., "assignments": ["cbf.gamma=0.5", ...],
///               "dir": "runs/baseline", "summary": <its report.json summary>,
///               "events": <its report.json events>,
///               "divergence": null | { "compared_ticks", "max_v_mps", "max_omega_radps",
///                                      "first_diverging_s" | null },
///               "events_appeared": [ <event> ], "events_vanished": [ <event> ],
///               "series": { "t", "v_mps", "omega_radps", "static_distance_m",
///                           "dynamic_distance_m", "abs_dv_mps", "abs_domega_radps" },
///               "plans": { "t": [s], "x": [[m]], "y": [[m]] } } ] }
/// @endcode
/// Run 0 is the baseline (its divergence and event lists are null and empty). A variant's
/// divergence compares its replayed commands with the baseline's at the ticks both planned at
/// the same bag time. An event appears when no baseline event overlaps its [start_s, end_s],
/// and vanishes when no variant event overlaps the baseline's. Times are seconds after the
/// bag's first message, as in report.json. `series` holds each run's ticks (the variants' |dv|
/// and |domega| on their own ticks, null where not compared), `plans` each planned tick's plan.
///
/// A replay drives along the bag's recorded poses whatever the parameters, so the clearance
/// (measured from those poses) is the same in every run; what a variant changes is what the
/// planner would have commanded and planned, its fallbacks, and the events those cause.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "pipeline/inputs.hpp"

namespace pccbf::analysis {

/// One replay of a comparison.
struct WhatIfRun {
  std::string name;                      ///< "baseline", "variant-1", ...
  std::vector<std::string> assignments;  ///< `key=value`, applied after the baseline's layers.
  std::string dir;                       ///< Its output folder: OUT/runs/NAME.
};

/// The baseline and its variants. Each --sweep `key=a,b,c` gives one value per variant; several
/// sweeps give every combination (the first sweep varying slowest); every variant also takes
/// all of `sets`. Without sweeps, `sets` make one variant.
/// @throws pccbf::Error (kConfig) naming the option for a malformed assignment or sweep, a key
///   swept twice, or neither a set nor a sweep.
std::vector<WhatIfRun> PlanWhatIfRuns(const std::vector<std::string>& sets, const std::vector<std::string>& sweeps,
                                      const std::string& out_dir);

/// The parameter options of a run for `pccbf replay` and `pccbf regress`: --timing (unless
/// ""), the baseline's --profile, --config and --set layers, then `assignments` as --set.
std::vector<std::string> LayerArguments(const ParameterRequest& baseline, const std::string& timing,
                                        const std::vector<std::string>& assignments);

/// Resolves every run's parameters (the baseline's layers, the timing, its assignments), so
/// that a bad key or value is found before any run starts.
/// @throws pccbf::Error (kConfig) as ResolveParameters does.
void CheckRunParameters(const ParameterRequest& baseline, const std::string& timing,
                        const std::vector<WhatIfRun>& runs);

/// Reads each run's report.json, ticks.csv and plans.csv and compares the variants with runs[0].
/// `bag_start_ns` is the bag's first receive time (replay::BagInfo::start_ns).
/// @throws pccbf::Error (kInput) naming the file when a run's output is missing or malformed.
nlohmann::ordered_json CompareWhatIfRuns(const std::string& bag_path, TimeNs bag_start_ns,
                                         const std::vector<WhatIfRun>& runs);

/// Writes OUT/whatif.json (the comparison, 2-space indented) and OUT/whatif.html (the metrics
/// side by side, the events that appear or vanish, and plots against bag time of each run's
/// command and clearance and of each variant's divergence, drawn by the vendored uPlot), each
/// through an AtomicFile.
/// @throws pccbf::Error (kInput) naming the file when it cannot be written or uPlot is missing.
void WriteWhatIfReport(const std::string& out_dir, const nlohmann::ordered_json& comparison);

}  // namespace pccbf::analysis
