#include "analysis/ticks_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "common/atomic_file.hpp"

namespace pccbf::analysis {
namespace {

// 17 significant digits: a double prints back to the same bits.
std::string Number(double value) { return std::isfinite(value) ? fmt::format("{:.17g}", value) : std::string(); }

// A name as one CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

const char* CommandSourceName(pipeline::CommandSource source) {
  switch (source) {
    case pipeline::CommandSource::kSolution:
      return "solution";
    case pipeline::CommandSource::kFallback:
      return "fallback";
    case pipeline::CommandSource::kNoSolution:
      return "no_solution";
    case pipeline::CommandSource::kGoalReached:
      return "goal_reached";
    case pipeline::CommandSource::kDetourTurn:
      return "detour_turn";
  }
  return "";
}

}  // namespace

struct TicksCsvWriter::Impl {
  explicit Impl(const std::filesystem::path& dir)
      : ticks((dir / "ticks.csv").string()),
        risk_points((dir / "risk_points.csv").string()),
        cbf_rows((dir / "cbf_rows.csv").string()),
        plans((dir / "plans.csv").string()),
        solve_times((dir / "solve_times.csv").string()) {}
  AtomicFile ticks;
  AtomicFile risk_points;
  AtomicFile cbf_rows;
  AtomicFile plans;
  AtomicFile solve_times;
};

TicksCsvWriter::TicksCsvWriter(const std::string& out_dir) : impl_(std::make_unique<Impl>(out_dir)) {
  impl_->risk_points.stream() << "bag_time_ns,tick,index,kind,source,step,x_m,y_m,next_x_m,next_y_m\n";
  impl_->cbf_rows.stream() << "bag_time_ns,tick,risk_index,step,h,h_next,margin\n";
  impl_->plans.stream() << "bag_time_ns,tick,step,x_m,y_m,theta_rad,v_mps,omega_radps\n";
  impl_->ticks.stream() << "bag_time_ns,tick,planned,status,iterations,plan_rechecks,objective,command_v_mps,command_omega_radps,"
                           "command_source,fallback,warm_started,num_static_risk,num_dynamic_risk,num_cbf_rows,"
                           "min_cbf_margin,static_distance_m,dynamic_distance_m,field_time_ns,field_v_mps,"
                           "field_omega_radps,diff_v_mps,diff_omega_radps,truth_static_clearance_m,truth_static,"
                           "truth_pedestrian_clearance_m,truth_pedestrian\n";
  impl_->solve_times.stream() << "bag_time_ns,tick,solve_ms\n";
}

TicksCsvWriter::~TicksCsvWriter() = default;

void TicksCsvWriter::Write(const PlannerTick& tick) {
  const pipeline::PlanResult& plan = tick.plan;
  const PlanFigures& f = tick.figures;
  std::string field = ",,,,";
  if (tick.field_command != nullptr) {
    const VelocityCommand& c = *tick.field_command;
    field = fmt::format("{},{},{},{},{}", c.stamp_ns, Number(c.linear_mps), Number(c.angular_radps),
                        Number(tick.command.linear_mps - c.linear_mps),
                        Number(tick.command.angular_radps - c.angular_radps));
  }
  std::string truth = ",,,";
  if (tick.truth != nullptr) {
    const TruthClearance& t = *tick.truth;
    truth = fmt::format("{},{},{},{}", Number(t.static_m), CsvText(t.static_name), Number(t.pedestrian_m),
                        CsvText(t.pedestrian_name));
  }
  impl_->ticks.stream() << fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", tick.time_ns, tick.index,
      tick.planned ? std::string("1") : tick.skip_reason, pipeline::SolveStatusName(plan.status), plan.iterations,
      plan.plan_rechecks,
      tick.planned ? Number(plan.objective) : std::string(), Number(tick.command.linear_mps),
      Number(tick.command.angular_radps), tick.planned ? CommandSourceName(plan.command_source) : "",
      plan.fallback_used ? 1 : 0, plan.warm_started ? 1 : 0, f.num_static_risk_points, f.num_dynamic_risk_points,
      f.num_cbf_rows, Number(f.min_cbf_margin), Number(f.static_distance_m), Number(f.dynamic_distance_m), field,
      truth);
  if (!tick.planned) return;
  for (std::size_t i = 0; i < plan.risk_points.size(); ++i) {
    const pipeline::RiskPoint& p = plan.risk_points[i];
    impl_->risk_points.stream() << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", tick.time_ns, tick.index, i,
                                               p.kind == pipeline::RiskKind::kStatic ? "static" : "dynamic",
                                               pipeline::RiskSourceName(p.source), p.step, Number(p.position_m.x()),
                                               Number(p.position_m.y()), Number(p.next_position_m.x()),
                                               Number(p.next_position_m.y()));
  }
  for (const pipeline::CbfValue& v : plan.cbf_values) {
    impl_->cbf_rows.stream() << fmt::format("{},{},{},{},{},{},{}\n", tick.time_ns, tick.index, v.risk_index, v.step,
                                            Number(v.h), Number(v.h_next), Number(v.margin));
  }
  for (std::size_t k = 0; k < plan.states.size(); ++k) {
    const pipeline::UnicycleState& x = plan.states[k];
    const bool has_input = k < plan.inputs.size();
    impl_->plans.stream() << fmt::format(
        "{},{},{},{},{},{},{},{}\n", tick.time_ns, tick.index, k, Number(x.x_m), Number(x.y_m), Number(x.theta_rad),
        has_input ? Number(plan.inputs[k].v_mps) : std::string(),
        has_input ? Number(plan.inputs[k].omega_radps) : std::string());
  }
  impl_->solve_times.stream() << fmt::format("{},{},{:.4f}\n", tick.time_ns, tick.index, 1e3 * plan.solve_wall_s);
}

void TicksCsvWriter::Close() {
  impl_->ticks.Commit();
  impl_->risk_points.Commit();
  impl_->cbf_rows.Commit();
  impl_->plans.Commit();
  impl_->solve_times.Commit();
}

}  // namespace pccbf::analysis
