#include "render/internal/world_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace pccbf::render::internal {
namespace {

// Heights of the flat things on the floor, so that they neither fight for depth with the
// floor grid nor with each other in the chase view.
constexpr double kGridZ_m = 0.002;
constexpr double kCloudZ_m = 0.006;
constexpr double kPreviousZ_m = 0.010;
constexpr double kCircleZ_m = 0.014;
constexpr double kTrajectoryZ_m = 0.020;
constexpr double kFlatThickness_m = 0.004;
constexpr int kCircleSides = 48;

class Builder {
 public:
  Builder(std::vector<Cuboid>* out, const Rgb& color) : out_(out) { SetColor(color); }

  void SetColor(const Rgb& color) {
    for (int i = 0; i < 3; ++i) color_[i] = color[i] / 255.0f;
  }

  // An axis-aligned box, yawed by `yaw_rad` about its centre.
  void Box(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw_rad = 0.0,
           std::uint8_t hidden_faces = 0) {
    Cuboid c;
    c.hidden_faces = hidden_faces;
    for (int i = 0; i < 3; ++i) {
      c.center[i] = static_cast<float>(center[i]);
      c.half_size[i] = static_cast<float>(0.5 * size[i]);
      c.color[i] = color_[i];
    }
    c.cos_sin[0] = static_cast<float>(std::cos(yaw_rad));
    c.cos_sin[1] = static_cast<float>(std::sin(yaw_rad));
    out_->push_back(c);
  }

  // A flat ribbon from a to b at height z, `width` wide, its ends extended by half the width
  // so that consecutive segments join without a notch.
  void Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z, double width) {
    const Eigen::Vector2d d = b - a;
    const double length = d.norm();
    const Eigen::Vector2d mid = 0.5 * (a + b);
    Box({mid.x(), mid.y(), z}, {length + width, width, kFlatThickness_m},
        length > 0.0 ? std::atan2(d.y(), d.x()) : 0.0);
  }

  // A segment of a 3-D edge between two points that differ along one axis only.
  void Edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width) {
    Eigen::Vector3d size = (b - a).cwiseAbs();
    for (int i = 0; i < 3; ++i) size[i] += width;
    Box(0.5 * (a + b), size);
  }

  void Circle(const Eigen::Vector2d& center, double radius, double z, double width) {
    Eigen::Vector2d previous = center + Eigen::Vector2d(radius, 0.0);
    for (int i = 1; i <= kCircleSides; ++i) {
      const double angle = 2.0 * M_PI * i / kCircleSides;
      const Eigen::Vector2d next = center + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      Segment(previous, next, z, width);
      previous = next;
    }
  }

  void Polyline(const std::vector<pipeline::UnicycleState>& states, double z, double width) {
    for (std::size_t i = 1; i < states.size(); ++i) {
      Segment(states[i - 1].position_m(), states[i].position_m(), z, width);
    }
    for (const auto& state : states) {
      Box({state.x_m, state.y_m, z + 0.001}, {1.6 * width, 1.6 * width, kFlatThickness_m});
    }
  }

  void Arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double z, double width) {
    const Eigen::Vector2d d = to - from;
    const double length = d.norm();
    Segment(from, to, z, width);
    const double head = std::min(0.3, 0.4 * length);
    const double angle = std::atan2(d.y(), d.x());
    for (double side : {-1.0, 1.0}) {
      const double a = angle + side * 2.6;
      Segment(to, to + head * Eigen::Vector2d(std::cos(a), std::sin(a)), z, width);
    }
  }

 private:
  std::vector<Cuboid>* out_;
  float color_[3] = {0.0f, 0.0f, 0.0f};
};

}  // namespace

void BuildGrid(const PanelScene& scene, const RenderConfig& config, double half_extent_m,
               double width, std::vector<Cuboid>* out) {
  out->clear();
  Builder grid(out, ParseHexColor(config.grid_color));
  const Eigen::Vector2d p_B = scene.X_WB.translation().head<2>();
  const double step = config.grid_step_m;
  const int max_lines = 400;
  const double extent = std::min(half_extent_m, 0.5 * max_lines * step);
  const double x_lo = std::ceil((p_B.x() - extent) / step) * step;
  const double y_lo = std::ceil((p_B.y() - extent) / step) * step;
  for (double x = x_lo; x <= p_B.x() + extent; x += step) {
    grid.Box({x, p_B.y(), kGridZ_m}, {width, 2.0 * extent, kFlatThickness_m});
  }
  for (double y = y_lo; y <= p_B.y() + extent; y += step) {
    grid.Box({p_B.x(), y, kGridZ_m}, {2.0 * extent, width, kFlatThickness_m});
  }
}

namespace {

// A voxel's cell on the lattice of the map's resolution, packed into one key (21 bits per
// axis, so +-100 km at 0.1 m).
std::int64_t CellKey(std::int64_t i, std::int64_t j, std::int64_t k) {
  constexpr std::int64_t kMask = (1 << 21) - 1;
  return ((i & kMask) << 42) | ((j & kMask) << 21) | (k & kMask);
}

void AddMap(const PanelScene& scene, const RenderConfig& config, std::vector<Cuboid>* out) {
  Builder map(out, {0, 0, 0});
  const double v = config.voxel_size_m;
  const double edge = v;
  const Eigen::Vector3d size(edge, edge, edge);
  // A face against an occupied neighbour is never seen, so it is not drawn.
  std::vector<std::int64_t> occupied;
  occupied.reserve(scene.static_voxels_W.size());
  std::vector<Eigen::Matrix<std::int64_t, 3, 1>> cells;
  cells.reserve(scene.static_voxels_W.size());
  for (const Eigen::Vector3d& p : scene.static_voxels_W) {
    const Eigen::Matrix<std::int64_t, 3, 1> c(std::llround(p.x() / v), std::llround(p.y() / v),
                                              std::llround(p.z() / v));
    cells.push_back(c);
    occupied.push_back(CellKey(c.x(), c.y(), c.z()));
  }
  std::sort(occupied.begin(), occupied.end());
  constexpr int kOffsets[6][3] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (std::size_t n = 0; n < cells.size(); ++n) {
    const auto& c = cells[n];
    std::uint8_t hidden = 0;
    for (int face = 0; face < 6; ++face) {
      if (std::binary_search(occupied.begin(), occupied.end(),
                             CellKey(c.x() + kOffsets[face][0], c.y() + kOffsets[face][1],
                                     c.z() + kOffsets[face][2]))) {
        hidden |= static_cast<std::uint8_t>(1 << face);
      }
    }
    if (hidden == 0x3f) continue;
    const Eigen::Vector3d& p = scene.static_voxels_W[n];
    map.SetColor(HeightColor(p.z(), config.map_min_z_m, config.map_max_z_m));
    map.Box(p, size, 0.0, hidden);
  }
}

void AddTrack(const TrackedObstacle& track, const RenderConfig& config, Builder* b,
              std::vector<WorldLabel>* labels) {
  const double w = 0.6 * config.line_width_m;
  const Eigen::Vector3d lo = track.box.min_m();
  const Eigen::Vector3d hi = track.box.max_m();
  for (int i = 0; i < 4; ++i) {
    const double x = (i & 1) ? hi.x() : lo.x();
    const double y = (i & 2) ? hi.y() : lo.y();
    b->Edge({x, y, lo.z()}, {x, y, hi.z()}, w);
    for (double z : {lo.z(), hi.z()}) {
      if (!(i & 1)) b->Edge({lo.x(), y, z}, {hi.x(), y, z}, w);
      if (!(i & 2)) b->Edge({x, lo.y(), z}, {x, hi.y(), z}, w);
    }
  }
  const Eigen::Vector2d c = track.box.center_m.head<2>();
  if (track.velocity_mps.norm() >= 0.05) {
    b->Arrow(c, c + track.velocity_mps, track.box.center_m.z(), config.line_width_m);
  }
  labels->push_back({Eigen::Vector3d(c.x(), c.y(), hi.z() + 0.15), hi,
                     "#" + std::to_string(track.track_id) + (track.is_human ? " person" : "")});
}

}  // namespace

Rgb ParseHexColor(const std::string& text) {
  const long value = std::strtol(text.c_str() + 1, nullptr, 16);
  return {static_cast<std::uint8_t>((value >> 16) & 0xff),
          static_cast<std::uint8_t>((value >> 8) & 0xff), static_cast<std::uint8_t>(value & 0xff)};
}

Rgb HeightColor(double z_m, double min_z_m, double max_z_m) {
  static constexpr double kStops[][3] = {
      {217, 210, 181}, {184, 162, 122}, {140, 109, 79}, {90, 70, 50}};
  constexpr int kLast = 3;
  const double t = std::clamp((z_m - min_z_m) / (max_z_m - min_z_m), 0.0, 1.0) * kLast;
  const int i = std::min(static_cast<int>(t), kLast - 1);
  const double f = t - i;
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<std::uint8_t>(std::lround(kStops[i][c] + f * (kStops[i + 1][c] - kStops[i][c])));
  }
  return out;
}

Rgb Fade(const Rgb& color, const Rgb& background, double share) {
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<std::uint8_t>(std::lround(background[c] + share * (color[c] - background[c])));
  }
  return out;
}

void BuildWorldGeometry(const PanelScene& scene, const RenderConfig& config,
                        WorldGeometry* geometry) {
  geometry->map.clear();
  geometry->overlay.clear();
  geometry->labels.clear();
  AddMap(scene, config, &geometry->map);

  const Rgb background = ParseHexColor(config.background_color);
  const Rgb dynamic_color = ParseHexColor(config.dynamic_point_color);
  Builder b(&geometry->overlay, dynamic_color);
  const double point = config.point_size_m;
  const Eigen::Vector3d point_size(point, point, point);
  const int num_clouds = static_cast<int>(scene.predicted_clouds_W.size());
  for (int k = num_clouds - 1; k >= 0; --k) {
    const double share =
        num_clouds > 1 ? 1.0 - (1.0 - config.faintest_cloud) * k / (num_clouds - 1) : 1.0;
    b.SetColor(Fade(dynamic_color, background, share));
    for (const Eigen::Vector3d& p : scene.predicted_clouds_W[k]) {
      b.Box({p.x(), p.y(), p.z() + kCloudZ_m}, {point, point, kFlatThickness_m});
    }
  }
  b.SetColor(dynamic_color);
  for (const Eigen::Vector3d& p : scene.dynamic_points_W) b.Box(p, point_size);

  const double w = config.line_width_m;
  b.SetColor(ParseHexColor(config.previous_trajectory_color));
  b.Polyline(scene.previous_trajectory, kPreviousZ_m, 0.7 * w);

  const Eigen::Vector2d p_B = scene.X_WB.translation().head<2>();
  const Eigen::Vector3d x_B = scene.X_WB.linear().col(0);
  const double yaw = std::atan2(x_B.y(), x_B.x());
  if (scene.delta_d_m > 0.0) {
    b.SetColor(Fade(ParseHexColor(config.dynamic_risk_color), background, 0.6));
    b.Circle(p_B, scene.delta_d_m, kCircleZ_m, 0.5 * w);
  }
  if (scene.delta_s_m > 0.0) {
    b.SetColor(Fade(ParseHexColor(config.static_risk_color), background, 0.6));
    b.Circle(p_B, scene.delta_s_m, kCircleZ_m, 0.5 * w);
  }
  b.SetColor(ParseHexColor(config.robot_color));
  b.Circle(p_B, scene.footprint_radius_m, kCircleZ_m, w);
  b.Segment(p_B, p_B + 1.3 * scene.footprint_radius_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)),
            kCircleZ_m, w);

  b.SetColor(ParseHexColor(config.trajectory_color));
  b.Polyline(scene.trajectory, kTrajectoryZ_m, w);

  b.SetColor(ParseHexColor(config.box_color));
  for (const TrackedObstacle& track : scene.tracks) AddTrack(track, config, &b, &geometry->labels);

  const double risk = config.risk_point_size_m;
  const Rgb static_color = ParseHexColor(config.static_risk_color);
  const Rgb dynamic_risk_color = ParseHexColor(config.dynamic_risk_color);
  for (const pipeline::RiskPoint& p : scene.risk_points) {
    b.SetColor(p.kind == pipeline::RiskKind::kStatic ? static_color : dynamic_risk_color);
    b.Box({p.position_m.x(), p.position_m.y(), 0.5 * risk}, {risk, risk, risk});
  }

  if (scene.goal_W) {
    const Eigen::Vector2d& g = *scene.goal_W;
    b.SetColor(ParseHexColor(config.goal_color));
    b.Box({g.x(), g.y(), 0.5}, {1.5 * w, 1.5 * w, 1.0});
    b.Box({g.x(), g.y(), kTrajectoryZ_m}, {0.3, 0.3, kFlatThickness_m}, M_PI / 4.0);
    b.Circle(g, 0.35, kTrajectoryZ_m, w);
  }
}

}  // namespace pccbf::render::internal
