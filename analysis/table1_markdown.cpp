// table1.md of the Table I bench (table1.hpp): the table, what came out, the notes.

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <sstream>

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

// Where this comparison differs from the paper's, and why: what issue 16's runs in the
// comparison world found (seed 1, 20 runs per method), as mechanisms that hold in any world.
const char* Table1Notes() {
  return R"(
## Where this differs from the paper

- **μ_d is the footprint's clearance here.** Every planner keeps the robot's *centre* δ_s (Jackal
  profile: 0.333 m) from the map's voxel centres. The Jackal's half diagonal is 0.333 m, and a voxel
  centre lies up to half a voxel (0.05 m) inside the surface, so a planner that uses its barriers
  fully has a footprint clearance of a few centimetres, and a centre clearance a little under δ_s.
  The paper's 0.327 m is close to δ_s, as the last column is for ours: it was most likely measured
  from the robot's centre.
- **DCBF-NMPC sees a table as its legs.** Its DBSCAN runs on the static map inside the height band,
  as the issue asks and as ours uses it, so the table's top (1.0 m, above the robot) is not an
  obstacle and each leg is a small ellipse of its own. The conservatism the paper reports for
  ellipses (hollow obstacles, μ̂_l 1.086, μ_d 0.609 m) comes from ellipses around whole objects;
  here DCBF-NMPC's path is as long as ours and its μ_d only somewhat larger. Raise
  `risk.band_max_z_m` above the table's top to give it the whole table.
- **DCBF-NMPC's collisions with the table** are the other failure the paper names: the straight line
  to the goal runs between two legs 0.76 m apart, and their inflated ellipses (δ_s plus the leg and
  half a voxel on each side) close the gap. The warm start leads the NMPC into it, Ipopt reports the
  problem infeasible tick after tick, and the fallback of §III-D (the same for both NMPCs) keeps
  driving the last plan into the leg: see the run's ticks.csv (`fallback` before the contact).
- **Both NMPCs use the same cbf.gamma, delta and fallback** and the same Ipopt settings, so that they
  differ only in the obstacle model; Zeng et al. tune their own gamma (`--set cbf.gamma=...`).
- **The pedestrian leaves the camera's view before the robot has passed.** It crosses the robot's
  path from its left just as the robot arrives (the variation delays the walk by up to 3 s), and
  at the end it is beside the robot, outside the image. Under the paper's and upstream's rule, a
  track that no box continues ends; ours then touched the pedestrian in 2 of 20 runs (report:
  `not_tracked`). Both NMPCs here keep such a dynamic track on its Kalman prediction while it is
  out of view (`tracker.coast_out_of_view_s`, 1 s; 0 restores the rule), which kept ours clear in
  all 20. A track that is lost inside the view still ends, and so does its velocity estimate.
- **Depth-CBF-QP does not fail in this world.** Its barriers slow it near every obstacle (μ_t about
  20 s against ours' 14 s), so it reaches the pedestrian's crossing after the pedestrian has passed,
  and the static part (a table, a cylinder, a 3 m gap) is not dense enough for a one-step filter
  with a 0.333 m margin on a noise-free depth camera: its least clearance is a few centimetres, not
  a contact. The paper's failure "in extremely dense environments" was not reproduced: in the
  `dense` scenario (one run, seed 1) Depth-CBF-QP and ours both stopped short of the first small
  table (x ≈ 0.9 m) without contact and did not arrive in 60 s.
- **Time to goal** is shorter than the paper's (16.10 s): both NMPCs drive at the Jackal's 1.2 m/s
  almost the whole way.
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
    md << fmt::format(
        "- **{}**: {} of {} runs reached the goal; {} touched something, {} did not arrive in time. "
        "Mean path {} m, least clearance over all runs {} m.\n",
        r.method.label, r.successes, r.runs, r.contacts, r.goal_not_reached, Cell(r.mean_path_length_m, 2),
        Cell(r.min_clearance_m, 3));
    for (const Table1Run& run : runs) {
      if (run.method != r.method.method || run.metrics.success) continue;
      if (!run.outcome.contacts.empty()) {
        const Table1Contact& c = run.outcome.contacts.front();
        md << fmt::format("  - run {:03d}: contact with {} at t = {:.2f} s, robot at ({:.2f}, {:.2f}) m\n", run.index,
                          c.what, c.t_s, c.position_m.x(), c.position_m.y());
        for (const std::string& cause : run.worst_event_causes) md << "    - report: " << cause << "\n";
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
    md << fmt::format("- ours 100% success: {} ({})\n", YesNo(ours->successes == ours->runs),
                      Percent(ours->success_rate));
    md << fmt::format("- ours shorter than DCBF-NMPC (μ̂_l {} < {}): {}\n", Cell(ours->relative_path_length, 3),
                      Cell(dcbf->relative_path_length, 3),
                      YesNo(ours->relative_path_length < dcbf->relative_path_length));
    md << fmt::format("- ours smoother than DCBF-NMPC (μ̂_s {} < {}): {}\n", Cell(ours->relative_smoothness, 2),
                      Cell(dcbf->relative_smoothness, 2), YesNo(ours->relative_smoothness < dcbf->relative_smoothness));
    md << fmt::format("- Depth-CBF-QP fails: {} ({} of {} runs failed)\n", YesNo(depth->successes < depth->runs),
                      depth->runs - depth->successes, depth->runs);
  }
  md << Table1Notes();
  return md.str();
}

}  // namespace pccbf::analysis
