#include "pipeline/planning/detour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace pccbf::pipeline {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

// The free cell nearest `cell` by breadth-first steps (itself when free); -1 when none.
int NearestFreeCell(const DetourGrid& grid, int cell) {
  if (cell < 0) return -1;
  std::vector<std::uint8_t> seen(grid.blocked.size(), 0);
  std::deque<int> queue{cell};
  seen[cell] = 1;
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    if (!grid.blocked[c]) return c;
    const int x = c % grid.width;
    const int y = c / grid.width;
    const int next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& n : next) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= grid.width || n[1] >= grid.height) continue;
      const int id = n[1] * grid.width + n[0];
      if (seen[id]) continue;
      seen[id] = 1;
      queue.push_back(id);
    }
  }
  return -1;
}

}  // namespace

int DetourGrid::CellOf(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d local = (p - origin_m) / cell_m;
  const int x = static_cast<int>(std::floor(local.x()));
  const int y = static_cast<int>(std::floor(local.y()));
  if (x < 0 || y < 0 || x >= width || y >= height) return -1;
  return y * width + x;
}

Eigen::Vector2d DetourGrid::CentreOf(int cell) const {
  return origin_m + cell_m * Eigen::Vector2d(cell % width + 0.5, cell / width + 0.5);
}

bool DetourGrid::LineIsFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const int samples = 1 + static_cast<int>(std::ceil(2.0 * (b - a).norm() / cell_m));
  for (int i = 0; i <= samples; ++i) {
    const int cell = CellOf(a + (b - a) * (static_cast<double>(i) / samples));
    if (cell < 0 || blocked[cell]) return false;
  }
  return true;
}

DetourGrid MakeDetourGrid(const std::vector<Eigen::Vector3d>& obstacles_W, const Eigen::Vector2d& from,
                          const Eigen::Vector2d& to, const DetourConfig& config) {
  DetourGrid grid;
  grid.cell_m = config.cell_m;
  const Eigen::Vector2d lo = from.cwiseMin(to).array() - config.search_margin_m;
  const Eigen::Vector2d hi = from.cwiseMax(to).array() + config.search_margin_m;
  grid.origin_m = lo;
  grid.width = 1 + static_cast<int>(std::ceil((hi.x() - lo.x()) / grid.cell_m));
  grid.height = 1 + static_cast<int>(std::ceil((hi.y() - lo.y()) / grid.cell_m));
  grid.blocked.assign(static_cast<std::size_t>(grid.width) * grid.height, 0);
  const int reach = static_cast<int>(std::ceil(config.clearance_m / grid.cell_m));
  const double clearance2 = config.clearance_m * config.clearance_m;
  for (const Eigen::Vector3d& o : obstacles_W) {
    const Eigen::Vector2d p = o.head<2>();
    const Eigen::Vector2d local = (p - grid.origin_m) / grid.cell_m;
    const int cx = static_cast<int>(std::floor(local.x()));
    const int cy = static_cast<int>(std::floor(local.y()));
    for (int y = std::max(0, cy - reach); y <= std::min(grid.height - 1, cy + reach); ++y) {
      for (int x = std::max(0, cx - reach); x <= std::min(grid.width - 1, cx + reach); ++x) {
        const int cell = y * grid.width + x;
        if ((grid.CentreOf(cell) - p).squaredNorm() <= clearance2) grid.blocked[cell] = 1;
      }
    }
  }
  return grid;
}

std::vector<Eigen::Vector2d> FindDetourPath(const DetourGrid& grid, const Eigen::Vector2d& from,
                                            const Eigen::Vector2d& to) {
  const int start = NearestFreeCell(grid, grid.CellOf(from));
  const int target = NearestFreeCell(grid, grid.CellOf(to));
  if (start < 0 || target < 0) return {};
  const int tx = target % grid.width;
  const int ty = target / grid.width;
  const auto heuristic = [&](int cell) {
    const double dx = std::abs(cell % grid.width - tx);
    const double dy = std::abs(cell / grid.width - ty);
    return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
  };
  std::vector<double> cost(grid.blocked.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(grid.blocked.size(), -1);
  using Entry = std::pair<double, int>;  // (cost + heuristic, cell): ties on the cell index
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[start] = 0.0;
  open.push({heuristic(start), start});
  while (!open.empty()) {
    const auto [f, cell] = open.top();
    open.pop();
    if (cell == target) break;
    if (f > cost[cell] + heuristic(cell)) continue;  // stale entry
    const int x = cell % grid.width;
    const int y = cell / grid.width;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx;
        const int ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= grid.width || ny >= grid.height) continue;
        const int next = ny * grid.width + nx;
        if (grid.blocked[next]) continue;
        const double step = (dx != 0 && dy != 0) ? kSqrt2 : 1.0;
        if (cost[cell] + step >= cost[next]) continue;
        cost[next] = cost[cell] + step;
        parent[next] = cell;
        open.push({cost[next] + heuristic(next), next});
      }
    }
  }
  if (parent[target] < 0 && target != start) return {};
  std::vector<Eigen::Vector2d> path;
  for (int c = target; c >= 0; c = parent[c]) path.push_back(grid.CentreOf(c));
  std::reverse(path.begin(), path.end());
  return path;
}

Detour::Detour(const DetourConfig& config, double barrier_radius_m)
    : config_(config), barrier_radius_m_(barrier_radius_m) {}

bool Detour::Stalled(TimeNs now_ns, const Eigen::Vector2d& p, const Eigen::Vector2d& goal) const {
  if ((goal - p).norm() <= config_.stuck_distance_m) return false;
  if (history_.empty() || (now_ns - history_.front().t_ns) * 1e-9 < config_.stuck_time_s) return false;
  for (const Sample& s : history_) {
    if ((s.position_m - p).norm() >= config_.stuck_distance_m) return false;
  }
  return true;
}

UnicycleState Detour::GoalFor(TimeNs now_ns, const UnicycleState& x0, const UnicycleState& goal,
                              const std::vector<Eigen::Vector3d>& static_W) {
  if (!config_.enabled) return goal;
  const Eigen::Vector2d p = x0.position_m();
  const Eigen::Vector2d target = goal.position_m();
  // Keep one sample at or before the window's start.
  history_.push_back({now_ns, p});
  const auto window_ns = static_cast<TimeNs>(std::llround(config_.stuck_time_s * 1e9));
  while (history_.size() > 1 && history_[1].t_ns <= now_ns - window_ns) history_.pop_front();

  if (!active_ && Stalled(now_ns, p, target)) {
    history_.clear();  // the next try needs another stall
    grid_ = MakeDetourGrid(static_W, p, target, config_);
    path_ = FindDetourPath(grid_, p, target);
    if (path_.size() >= 2 && !grid_.LineIsFree(p, target)) {
      active_ = true;
      started_ns_ = now_ns;
    }
  }
  if (!active_) return goal;
  if ((now_ns - started_ns_) * 1e-9 > config_.max_time_s || grid_.LineIsFree(p, target)) {
    active_ = false;
    history_.clear();
    return goal;
  }
  std::size_t nearest = 0;
  for (std::size_t i = 1; i < path_.size(); ++i) {
    if ((path_[i] - p).squaredNorm() < (path_[nearest] - p).squaredNorm()) nearest = i;
  }
  // The points that can be near a straight move of lookahead_m.
  std::vector<Eigen::Vector2d> near;
  const double reach = config_.lookahead_m + barrier_radius_m_;
  for (const Eigen::Vector3d& o : static_W) {
    if ((o.head<2>() - p).squaredNorm() <= reach * reach) near.push_back(o.head<2>());
  }
  // The sub-goal: the farthest path point within lookahead_m of path that the robot reaches in
  // a straight line without coming closer to any point than the barrier radius (or than it
  // is now, when it is already closer): the NMPC then has no obstacle between it and its goal.
  std::size_t chosen = nearest;
  double along = 0.0;
  for (std::size_t i = nearest + 1; i < path_.size() && along < config_.lookahead_m; ++i) {
    along += (path_[i] - path_[i - 1]).norm();
    if (StraightMoveIsClear(p, path_[i], near)) chosen = i;
  }
  if (chosen + 1 == path_.size()) {  // the path's end: the goal itself
    active_ = false;
    history_.clear();
    return goal;
  }
  // A sub-goal as near as the path point would cost the NMPC more to turn to (R) than to stay
  // (Q): it is put sub_goal_distance_m away in the direction of that point.
  const Eigen::Vector2d toward = path_[chosen] - p;
  const Eigen::Vector2d sub =
      toward.norm() > 1e-9 ? Eigen::Vector2d(p + config_.sub_goal_distance_m * toward.normalized()) : path_[chosen];
  return {sub.x(), sub.y(), std::atan2(sub.y() - p.y(), sub.x() - p.x())};
}

bool Detour::StraightMoveIsClear(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                 const std::vector<Eigen::Vector2d>& points) const {
  const Eigen::Vector2d d = to - from;
  const double length2 = d.squaredNorm();
  for (const Eigen::Vector2d& o : points) {
    const double start = (o - from).norm();
    const double t = length2 > 0.0 ? std::clamp((o - from).dot(d) / length2, 0.0, 1.0) : 0.0;
    const double closest = (from + t * d - o).norm();
    if (closest < std::min(barrier_radius_m_, start) - 1e-9) return false;
  }
  return true;
}

}  // namespace pccbf::pipeline
