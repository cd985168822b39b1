#include "analysis/parameters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/params/param_table.hpp"
#include "tests/common/params/test_config.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf::analysis {
namespace {

using params::testing::ConfigErrorOf;
using pipeline::BarrierForm;

ResolvedParameters Resolve(std::vector<std::string> profiles, std::vector<std::string> sets = {}) {
  return ResolveParameters(ParameterRequest{std::move(profiles), {}, std::move(sets)});
}

TEST(Parameters, DefaultsAreInRangeAndValid) {
  Parameters parameters;
  EXPECT_NO_THROW(params::ParamTable::Of(&parameters).CheckRanges());
  EXPECT_NO_THROW(parameters.Validate());
}

TEST(Parameters, EveryProfileAloneAndWithEachRobotValidates) {
  for (const std::string& profile : ProfileNames()) {
    EXPECT_NO_THROW(Resolve({profile})) << profile;
    for (const char* robot : {"turtlebot4", "jackal"}) {
      EXPECT_NO_THROW(Resolve({profile, robot})) << profile << " + " << robot;
    }
  }
  EXPECT_EQ(ProfileNames(), (std::vector<std::string>{"paper", "upstream", "turtlebot4", "jackal"}));
}

TEST(Parameters, KeysCarryTheirUnitSuffixAndEveryKeyHasADoc) {
  const std::map<params::Unit, std::string> suffixes = {
      {params::Unit::kMeters, "_m"},   {params::Unit::kSeconds, "_s"}, {params::Unit::kRadians, "_rad"},
      {params::Unit::kMps, "_mps"},    {params::Unit::kRadps, "_radps"}, {params::Unit::kHz, "_hz"},
      {params::Unit::kPixels, "_px"}};
  Parameters parameters;
  const params::ParamTable table = params::ParamTable::Of(&parameters);
  EXPECT_GT(table.entries().size(), 200u);
  for (const params::ParamEntry& entry : table.entries()) {
    EXPECT_FALSE(entry.doc().empty()) << entry.key();
    for (const char c : entry.key()) {
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) ||
                  c == '_' || c == '.')
          << entry.key();
    }
    const auto suffix = suffixes.find(entry.unit());
    if (suffix == suffixes.end()) continue;
    const std::string& key = entry.key();
    EXPECT_EQ(key.substr(key.size() - std::min(key.size(), suffix->second.size())), suffix->second) << key;
  }
}

TEST(Parameters, PaperIsTheDefaultProfileWithThePublishedValues) {
  const ResolvedParameters resolved = Resolve({});
  EXPECT_EQ(resolved.profiles(), std::vector<std::string>{"paper"});
  const Parameters& p = resolved.values();
  EXPECT_EQ(p.mpc.horizon, 30);                       // §IV: N = 30.
  EXPECT_DOUBLE_EQ(p.map.resolution_m, 0.1);          // §IV: resolution 0.1 m.
  EXPECT_DOUBLE_EQ(p.map.p_miss, 0.4);                // Ours: OctoMap's miss.
  EXPECT_DOUBLE_EQ(p.map.free_sweep_s, 0.5);          // Ours: free regions follow the mover.
  EXPECT_DOUBLE_EQ(p.classifier.dynamic_velocity_mps, 0.1);  // V_dyn.
  EXPECT_DOUBLE_EQ(p.classifier.voting_ratio, 0.8);   // V_vote.
  EXPECT_DOUBLE_EQ(p.classifier.max_skip_ratio, 0.5); // T_ratio.
  EXPECT_DOUBLE_EQ(p.classifier.voting_static_map_slack_m, 0.2);  // Ours: stereo's error before a face.
  EXPECT_DOUBLE_EQ(p.cbf.gamma, 0.9);                 // §IV-A.
  EXPECT_DOUBLE_EQ(p.cbf.delta_s_m, 0.271);           // §IV-A.
  EXPECT_GE(p.cbf.delta_d_m, p.cbf.delta_s_m);        // Eq. (12).
  EXPECT_EQ(p.cbf.barrier, BarrierForm::kSquared);    // Eqs. (6), (10), (12).
  EXPECT_DOUBLE_EQ(p.robot.max_linear_mps, 1.2);      // §IV-B, Table I runs.
  EXPECT_DOUBLE_EQ(p.robot.max_angular_radps, 1.2);
  EXPECT_DOUBLE_EQ(p.mpc.goal_x_m, 15.0);             // §IV-B: 15 m to the target.
  EXPECT_DOUBLE_EQ(p.scheduler.detection_period_s, 0.033);  // Perception at 33 Hz.
  EXPECT_DOUBLE_EQ(p.scheduler.planner_period_s, 0.1);      // Planning at 10 Hz.
  EXPECT_EQ(p.tracker.time_base, pipeline::KalmanTimeBase::kStamps);
  EXPECT_EQ(p.risk.dynamic_source, pipeline::DynamicRiskSource::kPointCloud);
  EXPECT_EQ(p.risk.history_removal, pipeline::HistoryRemoval::kBehindRobot);
  EXPECT_TRUE(p.risk.history_dedup);
  EXPECT_EQ(resolved.table().Find("mpc.horizon")->source(), "profile:paper");
  EXPECT_EQ(resolved.table().Find("mpc.q_x")->source(), "default");
}

TEST(Parameters, UpstreamProfileHoldsTheCodeValues) {
  const Parameters p = Resolve({"upstream"}).values();
  EXPECT_DOUBLE_EQ(p.map.p_miss, 0.25);
  EXPECT_DOUBLE_EQ(p.map.free_sweep_s, 0.0);
  EXPECT_DOUBLE_EQ(p.map.free_margin_x_m, 0.3);
  EXPECT_DOUBLE_EQ(p.map.free_margin_y_m, 0.5);
  EXPECT_DOUBLE_EQ(p.classifier.voting_static_map_slack_m, 0.0);
  EXPECT_DOUBLE_EQ(p.cbf.gamma, 0.7);
  EXPECT_DOUBLE_EQ(p.cbf.delta_s_m, 0.333);
  EXPECT_DOUBLE_EQ(p.cbf.delta_d_m, 0.533);
  EXPECT_EQ(p.cbf.barrier, BarrierForm::kLinear);
  EXPECT_EQ(p.risk.dynamic_source, pipeline::DynamicRiskSource::kKfCentre);
  EXPECT_EQ(p.ftd.model, pipeline::PredictionModel::kObsKf);
  EXPECT_EQ(p.ftd.time_base, pipeline::KalmanTimeBase::kFixed);
  EXPECT_DOUBLE_EQ(p.ftd.fixed_dt_s, 0.1);
  EXPECT_EQ(p.tracker.time_base, pipeline::KalmanTimeBase::kFixed);
  EXPECT_DOUBLE_EQ(p.tracker.fixed_dt_s, 0.033);
  EXPECT_DOUBLE_EQ(p.camera.map_depth_scale, 10.0);
  EXPECT_DOUBLE_EQ(p.camera.detector_depth_scale, 100.0);
  EXPECT_EQ(p.risk.static_detection, pipeline::StaticDetection::kThresholds);
  EXPECT_DOUBLE_EQ(p.risk.forward_threshold_m, 0.533);
  EXPECT_DOUBLE_EQ(p.risk.inverse_threshold_m, 0.311);
  EXPECT_EQ(p.risk.history_removal, pipeline::HistoryRemoval::kXAhead);
  EXPECT_FALSE(p.risk.history_dedup);
  EXPECT_DOUBLE_EQ(p.risk.band_min_z_m, 0.0);
  EXPECT_DOUBLE_EQ(p.risk.band_max_z_m, 0.3);
  EXPECT_EQ(p.detector.dbscan_metric, pipeline::DbscanMetric::kSquared);
  EXPECT_DOUBLE_EQ(p.detector.dbscan_epsilon, 0.1);
  EXPECT_DOUBLE_EQ(p.detector.yolo_dbscan_epsilon, 0.05);
  EXPECT_FALSE(p.classifier.dynamic_from_voting);
  EXPECT_FALSE(p.solver.use_warm_start);
  EXPECT_DOUBLE_EQ(p.camera.fx_px, 241.245043295);
  EXPECT_DOUBLE_EQ(p.camera.extrinsic.y_m, 0.0);
  EXPECT_DOUBLE_EQ(p.detector.extrinsic.z_m, 0.12);
  EXPECT_EQ(p.depth.too_near, pipeline::DepthPixelRule::kClamp);
  // Values the code shares with the paper profile stay.
  EXPECT_EQ(p.mpc.horizon, 30);
  EXPECT_DOUBLE_EQ(p.mpc.dt_s, 0.1);
  EXPECT_DOUBLE_EQ(p.map.p_hit, 0.70);
  EXPECT_DOUBLE_EQ(p.solver.acceptable_tol, 1e-3);
  EXPECT_EQ(p.solver.max_iter, 2000);
}

TEST(Parameters, RobotProfilesHoldThePaperRobots) {
  const Parameters turtlebot = Resolve({"turtlebot4"}).values();
  EXPECT_DOUBLE_EQ(turtlebot.robot.max_linear_mps, 0.3);
  EXPECT_DOUBLE_EQ(turtlebot.robot.max_angular_radps, 1.2);
  EXPECT_DOUBLE_EQ(turtlebot.cbf.delta_s_m, 0.271);
  EXPECT_DOUBLE_EQ(turtlebot.cbf.delta_d_m, 0.271);
  EXPECT_DOUBLE_EQ(turtlebot.cbf.gamma, 0.9);
  EXPECT_EQ(turtlebot.robot.name, "turtlebot4");
  const Parameters jackal = Resolve({"upstream", "jackal"}).values();
  EXPECT_DOUBLE_EQ(jackal.robot.max_linear_mps, 1.2);
  EXPECT_DOUBLE_EQ(jackal.robot.max_angular_radps, 1.2);
  EXPECT_DOUBLE_EQ(jackal.cbf.delta_s_m, 0.333);
  EXPECT_DOUBLE_EQ(jackal.cbf.delta_d_m, 0.533);
  EXPECT_DOUBLE_EQ(jackal.cbf.gamma, 0.7);  // The robot profile leaves upstream's gamma.
}

TEST(Parameters, LayersApplyInOrderAndRecordTheirSource) {
  pccbf::testing::TempDir dir;
  const std::string path = (dir / "what-if.yaml").string();
  std::ofstream(path) << "cbf:\n  gamma: 0.5\n  delta_d_m: 0.6\n";
  const ResolvedParameters resolved =
      ResolveParameters(ParameterRequest{{"upstream"}, {path}, {"cbf.delta_d_m=0.55"}});
  EXPECT_DOUBLE_EQ(resolved.values().cbf.gamma, 0.5);        // The file beats the profile.
  EXPECT_DOUBLE_EQ(resolved.values().cbf.delta_d_m, 0.55);   // --set beats the file.
  EXPECT_DOUBLE_EQ(resolved.values().cbf.delta_s_m, 0.333);  // The profile beats the default.
  EXPECT_EQ(resolved.table().Find("cbf.gamma")->source(), "file:" + path + ":2");
  EXPECT_EQ(resolved.table().Find("cbf.delta_d_m")->source(), "--set");
  EXPECT_EQ(resolved.table().Find("cbf.delta_s_m")->source(), "profile:upstream");
  EXPECT_EQ(resolved.table().Find("mpc.r_v")->source(), "default");
  const ResolvedParameters later = Resolve({"turtlebot4", "jackal"});
  EXPECT_DOUBLE_EQ(later.values().robot.max_linear_mps, 1.2);  // The later profile wins.
}

TEST(Parameters, ErrorsNameProfileKeyAndRule) {
  EXPECT_EQ(ConfigErrorOf([] { Resolve({"paper", "husky"}); }),
            "unknown profile 'husky'; known profiles: paper, upstream, turtlebot4, jackal");
  EXPECT_EQ(ConfigErrorOf([] { Resolve({}, {"cbf.gama=0.5"}); }),
            "--set cbf.gama=0.5: unknown key 'cbf.gama'; did you mean 'cbf.gamma'?");
  EXPECT_EQ(ConfigErrorOf([] { Resolve({}, {"cbf.gamma=0"}); }),
            "--set cbf.gamma=0: cbf.gamma = 0 is out of range (0, 1]");
  EXPECT_EQ(ConfigErrorOf([] { Resolve({"upstream"}, {"cbf.delta_d_m=0.3"}); }),
            "invalid parameters: cbf.delta_d_m = 0.3 must be >= cbf.delta_s_m = 0.333 "
            "(delta_d >= delta_s, eq. (12))");
  EXPECT_EQ(ConfigErrorOf([] { Resolve({}, {"mpc.horizon=31"}); }),
            "invalid parameters: ftd.num_steps = 30 must be >= mpc.horizon = 31 "
            "(the FTD map must predict every MPC step)");
  EXPECT_NO_THROW(Resolve({}, {"mpc.horizon=31", "ftd.num_steps=31"}));
  // The shipped model is the default; clearing the path breaks the rule.
  EXPECT_NO_THROW(Resolve({}, {"detector.person_source=fastestdet"}));
  EXPECT_EQ(ConfigErrorOf([] { Resolve({}, {"detector.person_source=fastestdet", "detector.model_path="}); }),
            "invalid parameter: detector.model_path = \"\": detector.person_source fastestdet needs an "
            "ONNX model file");
  EXPECT_EQ(ConfigErrorOf([] { Resolve({}, {"render.trajectory_color=green"}); }),
            "invalid parameter: render.trajectory_color = \"green\": a colour is written #rrggbb");
  EXPECT_EQ(ConfigErrorOf([] { Resolve({}, {"risk.band_max_z_m=0.05"}); }),
            "invalid parameters: risk.band_max_z_m = 0.05 must be > risk.band_min_z_m = 0.05 "
            "(the height band must not be empty)");
}

TEST(Parameters, ResolvedTableFollowsAMove) {
  ResolvedParameters resolved = Resolve({"upstream"});
  const ResolvedParameters moved = std::move(resolved);
  EXPECT_EQ(moved.table().Find("cbf.gamma")->ValueText(), "0.7");
  EXPECT_DOUBLE_EQ(moved.values().cbf.gamma, 0.7);
}

}  // namespace
}  // namespace pccbf::analysis
