#pragma once

/// @file
/// The whole parameter tree of a replay: one member per stage config, each under its own
/// top-level key (`camera`, `depth`, `map`, `detector`, `tracker`, `classifier`, `ftd`, `risk`,
/// `mpc`, `cbf`, `solver`, `robot`, `planner`, `dcbf_nmpc`, `depth_cbf_qp`, `scheduler`, `render`,
/// `report`), and how it is resolved
/// from layers, later layers winning:
///
///   built-in defaults (the paper's values)
///   < profiles, in the order named (`paper` when none is named; `upstream`; `turtlebot4`; `jackal`)
///   < user YAML files (`--config FILE`), in order
///   < `--set key=value` assignments, in order.
///
/// Each value remembers its layer: "default", "profile:NAME", "file:PATH:LINE" or "--set".
/// `detector.model_path` starts as the FastestDet model that ships with pccbf (found beside the
/// binary, common/data_dir.hpp), with the source "shipped".
/// After all layers the ranges and every config's Validate() run once; a stage then trusts
/// its config.
///
/// @code
///   ResolvedParameters resolved = ResolveParameters({{"upstream"}, {}, {"mpc.horizon=20"}});
///   resolved.values().mpc.horizon;   // 20
///   resolved.values().cbf.gamma;     // 0.7
///   resolved.table().Find("cbf.gamma")->source();   // "profile:upstream"
/// @endcode

#include <memory>
#include <string>
#include <vector>

#include "analysis/report_config.hpp"
#include "common/params/param_table.hpp"
#include "pipeline/camera_config.hpp"
#include "pipeline/cbf_config.hpp"
#include "pipeline/classifier_config.hpp"
#include "pipeline/dcbf_nmpc_config.hpp"
#include "pipeline/depth_cbf_qp_config.hpp"
#include "pipeline/depth_projection_config.hpp"
#include "pipeline/detour_config.hpp"
#include "pipeline/detector_config.hpp"
#include "pipeline/ftd_config.hpp"
#include "pipeline/mpc_config.hpp"
#include "pipeline/occupancy_map_config.hpp"
#include "pipeline/planner_config.hpp"
#include "pipeline/risk_points_config.hpp"
#include "pipeline/robot_config.hpp"
#include "pipeline/solver_config.hpp"
#include "pipeline/tracker_config.hpp"
#include "render/render_config.hpp"
#include "replay/scheduler_config.hpp"

namespace pccbf::analysis {

/// Every parameter of a replay. Copyable; the in-class defaults are the `paper` profile.
struct Parameters {
  pipeline::CameraConfig camera;
  pipeline::DepthProjectionConfig depth;
  pipeline::OccupancyMapConfig map;
  pipeline::DetectorConfig detector;
  pipeline::TrackerConfig tracker;
  pipeline::ClassifierConfig classifier;
  pipeline::FtdConfig ftd;
  pipeline::RiskPointsConfig risk;
  pipeline::MpcConfig mpc;
  pipeline::CbfConfig cbf;
  pipeline::SolverConfig solver;
  pipeline::RobotConfig robot;
  pipeline::DetourConfig detour;
  pipeline::PlannerConfig planner;
  pipeline::DcbfNmpcConfig dcbf_nmpc;
  pipeline::DepthCbfQpConfig depth_cbf_qp;
  replay::SchedulerConfig scheduler;
  render::RenderConfig render;
  ReportConfig report;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Section(camera.kSection, &camera);
    a->Section(depth.kSection, &depth);
    a->Section(map.kSection, &map);
    a->Section(detector.kSection, &detector);
    a->Section(tracker.kSection, &tracker);
    a->Section(classifier.kSection, &classifier);
    a->Section(ftd.kSection, &ftd);
    a->Section(risk.kSection, &risk);
    a->Section(mpc.kSection, &mpc);
    a->Section(cbf.kSection, &cbf);
    a->Section(solver.kSection, &solver);
    a->Section(robot.kSection, &robot);
    a->Section(detour.kSection, &detour);
    a->Section(planner.kSection, &planner);
    a->Section(dcbf_nmpc.kSection, &dcbf_nmpc);
    a->Section(depth_cbf_qp.kSection, &depth_cbf_qp);
    a->Section(scheduler.kSection, &scheduler);
    a->Section(render.kSection, &render);
    a->Section(report.kSection, &report);
  }

  /// Runs every section's Validate(), then the rules across sections:
  /// ftd.num_steps >= mpc.horizon (each MPC step needs its predicted P_dyn,k).
  /// @throws pccbf::Error (kConfig) naming the key, the value and the rule.
  void Validate() const;
};

/// The built-in profile names, in the order `config show` lists them:
/// paper, upstream, turtlebot4, jackal.
std::vector<std::string> ProfileNames();

/// The YAML text of a built-in profile.
/// @throws pccbf::Error (kConfig) "unknown profile 'x'; known profiles: paper, upstream,
///   turtlebot4, jackal".
const std::string& ProfileYaml(const std::string& name);

/// The source label of `detector.model_path` while it names the model shipped with pccbf.
inline constexpr const char* kShippedSource = "shipped";

/// The layers to resolve, each applied in order.
struct ParameterRequest {
  std::vector<std::string> profiles;      ///< Profile names; empty means {"paper"}.
  std::vector<std::string> config_files;  ///< YAML files.
  std::vector<std::string> sets;          ///< `key=value` assignments.
};

/// A resolved tree: the values, the table of its keys with each value's source, and the
/// profiles applied. Move-only; the table stays valid when it is moved (values live on the heap).
class ResolvedParameters {
 public:
  explicit ResolvedParameters(std::vector<std::string> profiles);
  const Parameters& values() const { return *values_; }
  const params::ParamTable& table() const { return table_; }
  params::ParamTable& mutable_table() { return table_; }
  /// The profiles applied, in order (`paper` when none was named).
  const std::vector<std::string>& profiles() const { return profiles_; }

 private:
  std::unique_ptr<Parameters> values_;
  params::ParamTable table_;
  std::vector<std::string> profiles_;
};

/// Applies the layers of `request` onto the defaults, then checks ranges and runs Validate().
/// @throws pccbf::Error (kConfig), one line naming the profile, file (and line) or `--set`
///   argument at fault: unknown profile, malformed file, unknown key (with the nearest known
///   key), wrong type, out-of-range value, or a broken cross-field rule; (kInput) for a
///   missing or unreadable file.
ResolvedParameters ResolveParameters(const ParameterRequest& request);

}  // namespace pccbf::analysis
