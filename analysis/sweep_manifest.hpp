#pragma once

/// @file
/// A fleet sweep as data (issue 18): every (bag, variant) pair is one work item with its exact
/// replay command line and output folder, so that any engine (the local cores, GNU parallel,
/// a Slurm job array) can run the items in any order and `pccbf sweep merge` can gather them.
///
/// D/manifest.json:
/// @code
/// { "schema_version": 1, "pccbf_version": "0.1.0",
///   "baseline": { "profiles": [...], "config_files": [...], "sets": [...], "timing": "recorded" | "" },
///   "variants": [ { "name": "baseline", "assignments": [] }, { "name": "variant-1", ... } ],
///   "mem_mb": 2048,
///   "items": [ { "index": 0, "bag": "/abs/run.bag", "bag_name": "run", "bag_start_ns": 1700000000000000000,
///                "variant": "baseline", "assignments": [...], "out": "items/run/baseline",
///                "golden": "/abs/G/run.json" | null } ] }
/// @endcode
/// Items are bag-major: item b * V + v is bag b under variant v. A bag's name is its file
/// stem, made unique with "-2", "-3"... when two bags share one. `out` is relative to D; the
/// bag and golden paths are absolute, so that the manifest runs on any node that sees the same
/// filesystem. An item is finished when its folder holds `item.json` (written last, through
/// an AtomicFile: `{ "index", "regress_exit_code" | null }`): running it
/// again skips it.

#include <string>
#include <vector>

#include "analysis/parameters.hpp"
#include "analysis/whatif.hpp"

namespace pccbf::analysis {

struct SweepItem {
  int index = 0;
  std::string bag;       ///< Absolute path.
  std::string bag_name;  ///< Unique within the sweep.
  std::string variant;   ///< "baseline", "variant-1", ...
  std::vector<std::string> assignments;
  std::string out;          ///< Relative to the sweep folder.
  std::string golden;       ///< Absolute path of the bag's golden, "" for none.
  TimeNs bag_start_ns = 0;  ///< The bag's first receive time, from its index.
};

/// What a finished item gave: its folder's item.json. An item whose replay failed has none
/// (so that running the sweep again retries it).
struct SweepItemResult {
  int regress_exit_code = -1;  ///< `pccbf regress` against the golden: 0 match, 1 differs; -1 none.
};

struct SweepManifest {
  std::string pccbf_version;
  ParameterRequest baseline;        ///< The layers every item starts from.
  std::string timing;               ///< scheduler timing, "" for the parameters' own.
  std::vector<WhatIfRun> variants;  ///< Names and assignments (dir unused).
  int mem_mb = 2048;                ///< Memory bound per item, for the engines.
  std::vector<SweepItem> items;
};

/// The manifest of `bags` (with their first receive times, `bag_start_ns`) x (baseline + the variants of `sets` and
/// `sweeps`, as PlanWhatIfRuns makes them). With `golden_dir`, each item's golden is golden_dir/NAME.json.
/// @throws pccbf::Error (kConfig) as PlanWhatIfRuns does, and for no bag.
SweepManifest PlanSweep(const std::vector<std::string>& bags, const std::vector<TimeNs>& bag_start_ns,
                        const ParameterRequest& baseline, const std::string& timing,
                        const std::vector<std::string>& sets, const std::vector<std::string>& sweeps,
                        const std::string& golden_dir, int mem_mb, const std::string& pccbf_version);

/// The parameter options of an item for `pccbf replay` and `pccbf regress`: the timing, the
/// baseline's layers, then the item's assignments as --set.
std::vector<std::string> LayerArgumentsOf(const SweepManifest& manifest, const SweepItem& item);

/// D/manifest.json through an AtomicFile.
/// @throws pccbf::Error (kInput) naming the file when it cannot be written.
void WriteSweepManifest(const std::string& sweep_dir, const SweepManifest& manifest);

/// @throws pccbf::Error (kInput) naming the file when it is missing or not a manifest.
SweepManifest ReadSweepManifest(const std::string& sweep_dir);

/// The item's item.json, the mark that it finished, through an AtomicFile.
/// @throws pccbf::Error (kInput) naming the file when it cannot be written.
void WriteSweepItemResult(const std::string& sweep_dir, const SweepItem& item, const SweepItemResult& result);

/// The item's result; false when it has not finished (no readable item.json).
bool ReadSweepItemResult(const std::string& sweep_dir, const SweepItem& item, SweepItemResult* result);

}  // namespace pccbf::analysis
