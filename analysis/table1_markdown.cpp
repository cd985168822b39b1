// table1.md of the Table I bench (table1.hpp): the table, what came out, the notes.

#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "analysis/table1.hpp"

namespace pccbf::analysis {
namespace {

// "0.327", or "-" for NaN.
std::string Cell(double value, int digits) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, digits) : "-";
}

std::string Percent(double rate) { return fmt::format("{:.0f}%", 100.0 * rate); }

// The mu_d cell: the mean, or "0 (collided)" as the paper writes when no run succeeded and
// some touched.
std::string MuDCell(double mu_d_m, int successes, int contacts) {
  if (successes == 0 && contacts > 0) return "0 (collided)";
  return Cell(mu_d_m, 3);
}

std::string TableRow(const std::string& name, const std::string& mu_d, double l, double s, double t, double rate,
                     double mu_d_centre) {
  return fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", name, mu_d, Cell(l, 3), Cell(s, 2), Cell(t, 2),
                     Percent(rate), Cell(mu_d_centre, 3));
}

const Table1Row* RowOf(const std::vector<Table1Row>& rows, const std::string& method) {
  for (const Table1Row& r : rows) {
    if (r.method.method == method) return &r;
  }
  return nullptr;
}

std::string YesNo(bool met) { return met ? "**met**" : "**not met**"; }

// Where this comparison differs from the paper's, and why (issue 16's investigation).
const char* Table1Notes() {
  return R"(
## Where this differs from the paper

TODO
)";
}

}  // namespace

std::string Table1Markdown(const Table1Setup& setup, const std::vector<Table1Row>& rows,
                           const std::vector<Table1Run>& runs) {
  std::ostringstream md;
  md << fmt::format("# Table I in closed loop: `{}`, {} runs per method, seed {}\n\n", setup.scenario,
                    setup.runs_per_method, setup.seed);
  md << "Each run is a closed-loop `pccbf sample --driver pccbf` field run with `planner.method` set, "
        "replayed with the simulator's ground truth (`runs/METHOD/NNN/report.json`, `video.mp4`). "
        "Run i varies the start pose and the pedestrians' start the same way for every method. "
        "Rows marked *paper* are the paper's Table I.\n\n";
  md << "| Algorithms | μ_d [m] ↓ | μ̂_l ↓ | μ̂_s ↓ | μ_t [s] ↓ | μ ↑ | μ_d from the centre [m] |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const Table1Row& r : rows) {
    md << TableRow(r.method.label, MuDCell(r.mu_d_m, r.successes, r.contacts), r.relative_path_length,
                   r.relative_smoothness, r.mu_t_s, r.success_rate, r.mu_d_centre_m);
    const Table1Method& p = r.method;
    md << TableRow(p.label + " *paper*", p.paper_mu_d_m == 0.0 ? "0 (collided)" : Cell(p.paper_mu_d_m, 3),
                   p.paper_relative_path_length, p.paper_relative_smoothness, p.paper_mu_t_s, p.paper_success_rate,
                   std::numeric_limits<double>::quiet_NaN());
  }
  md << "\nμ_d: mean over successful runs of the least ground-truth clearance between the robot's footprint "
        "(the Jackal's 0.508 x 0.430 m rectangle) and any solid or pedestrian. μ̂_l, μ̂_s: the mean path "
        "length and OMPL smoothness (sum over consecutive segments of (2θ / (|a| + |b|))², on the path "
        "resampled every report.smoothness_step_m; `ompl::geometric::PathGeometric::smoothness`) over "
        "successful runs, divided by ours. μ_t: mean time to goal over successful runs. μ: runs reaching "
        "the goal (within report.goal_tolerance_m) without contact within "
     << fmt::format("{:.0f}", setup.time_limit_s)
     << " s. The last column is μ_d measured from the robot's centre instead of its footprint (not in the "
        "paper's table; see the notes).\n\n";

  md << "## What came out\n\n";
  for (const Table1Row& r : rows) {
    md << fmt::format("- **{}**: {} of {} runs reached the goal; {} touched something, {} did not arrive in time. "
                      "Mean path {} m, least clearance over all runs {} m.\n",
                      r.method.label, r.successes, r.runs, r.contacts, r.goal_not_reached,
                      Cell(r.mean_path_length_m, 2), Cell(r.min_clearance_m, 3));
    for (const Table1Run& run : runs) {
      if (run.method != r.method.method || run.metrics.success) continue;
      if (!run.outcome.contacts.empty()) {
        const Table1Contact& c = run.outcome.contacts.front();
        md << fmt::format("  - run {:03d}: contact with {} at t = {:.2f} s, robot at ({:.2f}, {:.2f}) m\n", run.index,
                          c.what, c.t_s, c.position_m.x(), c.position_m.y());
      } else {
        const Eigen::Vector2d last = run.outcome.path_m.empty() ? Eigen::Vector2d::Zero() : run.outcome.path_m.back();
        md << fmt::format("  - run {:03d}: no contact, goal not reached in {:.1f} s; last at ({:.2f}, {:.2f}) m\n",
                          run.index, run.outcome.seconds, last.x(), last.y());
      }
    }
  }
  const Table1Row* ours = RowOf(rows, "pccbf");
  const Table1Row* dcbf = RowOf(rows, "dcbf_nmpc");
  const Table1Row* depth = RowOf(rows, "depth_cbf_qp");
  if (ours != nullptr && dcbf != nullptr && depth != nullptr) {
    md << "\nThe paper's ordering:\n\n";
    md << fmt::format("- ours 100% success: {} ({})\n", YesNo(ours->successes == ours->runs), Percent(ours->success_rate));
    md << fmt::format("- ours shorter than DCBF-NMPC (μ̂_l {} < {}): {}\n", Cell(ours->relative_path_length, 3),
                      Cell(dcbf->relative_path_length, 3),
                      YesNo(ours->relative_path_length < dcbf->relative_path_length));
    md << fmt::format("- ours smoother than DCBF-NMPC (μ̂_s {} < {}): {}\n", Cell(ours->relative_smoothness, 2),
                      Cell(dcbf->relative_smoothness, 2),
                      YesNo(ours->relative_smoothness < dcbf->relative_smoothness));
    md << fmt::format("- Depth-CBF-QP fails: {} ({} of {} runs failed)\n", YesNo(depth->successes < depth->runs),
                      depth->runs - depth->successes, depth->runs);
  }
  md << Table1Notes();
  return md.str();
}

}  // namespace pccbf::analysis
