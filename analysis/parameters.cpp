#include "analysis/parameters.hpp"

#include "common/data_dir.hpp"
#include "common/params/check.hpp"
#include "common/params/yaml_layer.hpp"

namespace pccbf::analysis {

void Parameters::Validate() const {
  camera.Validate();
  depth.Validate();
  map.Validate();
  detector.Validate();
  tracker.Validate();
  classifier.Validate();
  ftd.Validate();
  risk.Validate();
  mpc.Validate();
  cbf.Validate();
  solver.Validate();
  robot.Validate();
  planner.Validate();
  dcbf_nmpc.Validate();
  depth_cbf_qp.Validate();
  scheduler.Validate();
  render.Validate();
  report.Validate();
  params::CheckOrder(params::Key(mpc.kSection, "horizon"), mpc.horizon, params::Order::kLessOrEqual,
                     params::Key(ftd.kSection, "num_steps"), ftd.num_steps,
                     "the FTD map must predict every MPC step");
}

ResolvedParameters::ResolvedParameters(std::vector<std::string> profiles)
    : values_(std::make_unique<Parameters>()),
      table_(params::ParamTable::Of(values_.get())),
      profiles_(std::move(profiles)) {}

ResolvedParameters ResolveParameters(const ParameterRequest& request) {
  ResolvedParameters resolved(request.profiles.empty() ? std::vector<std::string>{"paper"}
                                                       : request.profiles);
  params::ParamTable& table = resolved.mutable_table();
  params::ParamEntry& model_path = table.FindOrThrow(params::Key(pipeline::DetectorConfig::kSection, "model_path"), "");
  model_path.SetFromText(ShippedFastestDetModel().string(), kShippedSource);
  model_path.set_source(kShippedSource);
  for (const std::string& profile : resolved.profiles()) {
    params::ApplyYamlText(ProfileYaml(profile),
                          params::LayerOrigin{"profile " + profile, "profile:" + profile, false}, &table);
  }
  for (const std::string& file : request.config_files) params::ApplyYamlFile(file, &table);
  for (const std::string& assignment : request.sets) params::ApplySetAssignment(assignment, &table);
  table.CheckRanges();
  resolved.values().Validate();
  return resolved;
}

}  // namespace pccbf::analysis
