#pragma once

/// @file
/// `pccbf sweep merge D` (issue 18): every finished item of a sweep (sweep_manifest.hpp)
/// gathered into one report. Per bag, its variants are compared with its baseline as
/// `pccbf whatif` compares them (whatif.hpp); per variant, the fleet figures are summed over
/// the bags. Items without a result are listed as missing, and the rest is merged.
///
/// D/sweep.json (byte-identical whichever engine ran the items; no wall time in it):
/// @code
/// { "schema_version": 1, "pccbf_version", "items", "finished",
///   "missing": [ { "index", "bag_name", "variant", "log_tail" } ],
///   "variants": [ { "name", "assignments", "bags", "events", "events_appeared",
///                   "events_vanished", "fallbacks", "min_clearance_m", "bags_diverging",
///                   "max_dv_mps", "max_domega_radps", "golden_mismatches" } ],
///   "bags": [ { "name", "bag", "regression", "variants": [ { "name", "events",
///               "events_appeared", "events_vanished", "fallbacks", "min_clearance_m",
///               "divergence", "golden": "match" | "differs" | null } ] } ] }
/// @endcode
/// A bag is a regression when a variant's replay differs from the bag's golden, or an event
/// appears that its baseline does not have; regressions come first, then the bags in the
/// manifest's order. D/sweep_timing.json holds the wall-clock solve times (median, p95, max
/// per variant over its bags' solve_times.csv), apart so that sweep.json stays identical.
/// D/sweep.html shows both; the JUnit XML has one testcase per item, failing for a missing
/// item or a golden that differs.

#include <string>

#include "analysis/sweep_manifest.hpp"

namespace pccbf::analysis {

struct SweepMergeSummary {
  int items = 0;
  int finished = 0;
  int regressions = 0;  ///< Bags that are regressions.
};

/// Writes D/sweep.json, D/sweep_timing.json, D/sweep.html and the JUnit XML at `junit_path`,
/// each through an AtomicFile.
/// @throws pccbf::Error (kInput) naming the file when a finished item's outputs are unreadable
///   or a report cannot be written.
SweepMergeSummary MergeSweep(const std::string& sweep_dir, const SweepManifest& manifest,
                             const std::string& junit_path);

}  // namespace pccbf::analysis
