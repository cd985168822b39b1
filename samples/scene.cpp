#include "samples/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "common/error.hpp"
#include "samples/internal/planar_overlap.hpp"
#include "samples/internal/ray_entry.hpp"

namespace pccbf::samples {
namespace {

constexpr int kCylinderSides = 24;
// Where the projected box is cut: corners closer to the camera plane than this are replaced
// by the points where their edges cross it.
constexpr double kProjectionNearM = 0.05;

// A pose turned by yaw about the vertical, its origin at (x, y, z).
Eigen::Isometry3d YawPose(const Eigen::Vector2d& xy_m, double z_m, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(xy_m.x(), xy_m.y(), z_m);
  return X;
}

SolidPart Box(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WP,
              render::ColorRgb color, const render::SurfaceTexture& texture) {
  return {SolidPart::Shape::kBox, size_m, X_WP, color, texture};
}

// A vertical cylinder whose bottom is at bottom_m.
SolidPart Cylinder(double radius_m, double height_m, const Eigen::Vector2d& xy_m,
                   double bottom_m, render::ColorRgb color, const render::SurfaceTexture& texture) {
  return {SolidPart::Shape::kCylinder, Eigen::Vector3d(2 * radius_m, 2 * radius_m, height_m),
          YawPose(xy_m, bottom_m + 0.5 * height_m, 0.0), color, texture};
}

// A point given in an obstacle's own frame (centre, yaw) in W.
Eigen::Vector2d Place(const Eigen::Vector2d& centre_m, double yaw_rad,
                      const Eigen::Vector2d& offset_m) {
  return centre_m + Eigen::Rotation2Dd(yaw_rad) * offset_m;
}

struct PartsOf {
  std::vector<SolidPart>* parts;

  void operator()(const BoxObstacle& box) const {
    parts->push_back(Box(box.size_m, YawPose(box.centre_m, box.elevation_m + 0.5 * box.size_m.z(),
                                             box.yaw_rad),
                         box.color, box.texture));
  }
  void operator()(const CylinderObstacle& c) const {
    parts->push_back(
        Cylinder(c.radius_m, c.height_m, c.centre_m, c.elevation_m, c.color, c.texture));
  }
  void operator()(const WallObstacle& wall) const {
    const Eigen::Vector2d along = wall.to_m - wall.from_m;
    parts->push_back(Box(Eigen::Vector3d(along.norm(), wall.thickness_m, wall.height_m),
                         YawPose(0.5 * (wall.from_m + wall.to_m), 0.5 * wall.height_m,
                                 std::atan2(along.y(), along.x())),
                         wall.color, wall.texture));
  }
  void operator()(const TableObstacle& t) const {
    const double top_z = t.top_height_m - 0.5 * t.top_thickness_m;
    parts->push_back(Box(Eigen::Vector3d(t.top_size_m.x(), t.top_size_m.y(), t.top_thickness_m),
                         YawPose(t.centre_m, top_z, t.yaw_rad), t.color, t.texture));
    const Eigen::Vector2d leg = 0.5 * t.top_size_m - t.leg_inset_m;
    const double leg_height = t.top_height_m - t.top_thickness_m;
    for (const Eigen::Vector2d& sign : {Eigen::Vector2d(1, 1), Eigen::Vector2d(1, -1),
                                       Eigen::Vector2d(-1, 1), Eigen::Vector2d(-1, -1)}) {
      parts->push_back(Cylinder(t.leg_radius_m, leg_height,
                                Place(t.centre_m, t.yaw_rad, leg.cwiseProduct(sign)), 0.0,
                                t.color, t.texture));
    }
  }
  void operator()(const BlackboardObstacle& b) const {
    parts->push_back(Box(Eigen::Vector3d(b.board_width_m, b.board_thickness_m, b.board_height_m),
                         YawPose(b.centre_m, b.bottom_height_m + 0.5 * b.board_height_m,
                                 b.yaw_rad),
                         b.color, b.texture));
    const double leg_x = 0.5 * b.board_width_m + b.leg_radius_m;
    for (double sign : {1.0, -1.0}) {
      parts->push_back(Cylinder(b.leg_radius_m, b.bottom_height_m + b.board_height_m,
                                Place(b.centre_m, b.yaw_rad, Eigen::Vector2d(sign * leg_x, 0.0)),
                                0.0, render::ColorRgb{90, 90, 95}, b.texture));
    }
  }
};

// A pedestrian's body in its own frame (origin on the floor, x along the walk, y to the left),
// filling size_m's box: two legs, a torso between two arms, a neck and a head under hair. A
// person-shaped outline matters: a torso as wide as the body on bare legs reads to a COCO
// detector as a traffic light.
std::vector<SolidPart> PedestrianBodyParts(const Pedestrian& person) {
  const double depth = person.size_m.y();
  const double width = person.size_m.x();
  const double height = person.size_m.z();
  const double leg_height = 0.47 * height;
  const double shoulder = 0.81 * height;
  const double neck_top = 0.86 * height;
  const double arm_width = 0.12 * width;
  const double torso_width = width - 2.0 * arm_width;
  const render::ColorRgb skin{225, 180, 150};
  const render::ColorRgb hair{45, 35, 30};
  std::vector<SolidPart> parts;
  const auto upright = [](const Eigen::Vector3d& size_m, double y_m, double bottom_m) {
    return YawPose(Eigen::Vector2d(0.0, y_m), bottom_m + 0.5 * size_m.z(), 0.0);
  };
  const render::ColorRgb shoes{35, 30, 30};
  for (double side : {1.0, -1.0}) {
    const Eigen::Vector3d leg(0.6 * depth, 0.36 * torso_width, leg_height - 0.05 * height);
    const double leg_y = side * 0.3 * torso_width;
    parts.push_back(Box(leg, upright(leg, leg_y, 0.05 * height), person.trousers_color, person.texture));
    const Eigen::Vector3d shoe(0.8 * depth, 0.36 * torso_width, 0.05 * height);
    parts.push_back(Box(shoe, upright(shoe, leg_y, 0.0), shoes, person.texture));
    const Eigen::Vector3d arm(0.5 * depth, arm_width, 0.3 * height);
    const double arm_y = side * 0.5 * (width - arm.y());
    parts.push_back(Box(arm, upright(arm, arm_y, shoulder - arm.z()), person.color, person.texture));
    const Eigen::Vector3d hand(0.4 * depth, 0.7 * arm_width, 0.07 * height);
    parts.push_back(Box(hand, upright(hand, arm_y, shoulder - arm.z() - hand.z()), skin,
                        person.texture));
  }
  const Eigen::Vector3d torso(0.9 * depth, torso_width, shoulder - leg_height);
  parts.push_back(Box(torso, upright(torso, 0.0, leg_height), person.color, person.texture));
  const double head_radius = std::min(0.35 * std::min(width, depth), 0.065 * height);
  parts.push_back(Cylinder(0.45 * head_radius, neck_top - shoulder, Eigen::Vector2d::Zero(), shoulder, skin,
                           person.texture));
  parts.push_back(Cylinder(head_radius, 0.8 * (height - neck_top), Eigen::Vector2d::Zero(), neck_top, skin,
                           person.texture));
  parts.push_back(Cylinder(1.05 * head_radius, 0.2 * (height - neck_top), Eigen::Vector2d::Zero(),
                           neck_top + 0.8 * (height - neck_top), hair, person.texture));
  return parts;
}

// The first and last column and row of a set of grid cells.
struct CellBounds {
  int first_column = std::numeric_limits<int>::max();
  int last_column = -1;
  int first_row = std::numeric_limits<int>::max();
  int last_row = -1;

  void Add(int column, int row) {
    first_column = std::min(first_column, column);
    last_column = std::max(last_column, column);
    first_row = std::min(first_row, row);
    last_row = std::max(last_row, row);
  }
};

// Where the ray first enters any of the parts (RayEntry), +infinity if it misses them all.
double NearestEntry(const std::vector<SolidPart>& parts, const Eigen::Vector3d& origin_W,
                    const Eigen::Vector3d& direction_W) {
  double t = std::numeric_limits<double>::infinity();
  for (const SolidPart& part : parts) t = std::min(t, internal::RayEntry(part, origin_W, direction_W));
  return t;
}

render::Mesh MeshOf(const SolidPart& part) {
  render::Mesh mesh =
      part.shape == SolidPart::Shape::kBox
          ? render::MakeBox(part.size_m, part.color)
          : render::MakeCylinder(0.5 * part.size_m.x(), part.size_m.z(), kCylinderSides,
                                 part.color);
  mesh.texture = part.texture;
  return mesh;
}

internal::PlanarShape PlanarOf(const SolidPart& part) {
  internal::PlanarShape shape;
  shape.is_disc = part.shape == SolidPart::Shape::kCylinder;
  shape.centre_m = part.X_WP.translation().head<2>();
  shape.radius_m = 0.5 * part.size_m.x();
  shape.half_size_m = 0.5 * part.size_m.head<2>();
  const Eigen::Vector3d x_axis = part.X_WP.linear().col(0);
  shape.yaw_rad = std::atan2(x_axis.y(), x_axis.x());
  return shape;
}

}  // namespace

RobotFootprint DefaultFootprint(RobotProfile profile) {
  RobotFootprint footprint;
  if (profile == RobotProfile::kJackal) {
    footprint.shape = RobotFootprint::Shape::kRectangle;
    footprint.size_m = Eigen::Vector2d(0.508, 0.430);
    footprint.height_m = 0.25;
  } else {
    footprint.shape = RobotFootprint::Shape::kDisc;
    footprint.radius_m = 0.171;
    footprint.height_m = 0.351;
  }
  return footprint;
}

Scene::Scene(Scenario scenario) : scenario_(std::move(scenario)) {
  for (std::size_t i = 0; i < scenario_.obstacles.size(); ++i) {
    std::visit(PartsOf{&static_parts_}, scenario_.obstacles[i]);
    static_part_obstacle_.resize(static_parts_.size(), i);
  }
  for (const SolidPart& part : static_parts_) static_meshes_.push_back(MeshOf(part));
  floor_mesh_ = render::MakePlane(scenario_.floor.size_m.x(), scenario_.floor.size_m.y(),
                                  scenario_.floor.color);
  floor_mesh_.texture = scenario_.floor.texture;
  for (const Pedestrian& person : scenario_.pedestrians) {
    PCCBF_DEMAND(person.waypoints_m.size() >= 2 && person.speed_mps > 0.0);
    PedestrianModel model;
    model.parts_B = PedestrianBodyParts(person);
    for (const SolidPart& part : model.parts_B) model.meshes.push_back(MeshOf(part));
    pedestrian_models_.push_back(std::move(model));
    double length = 0.0;
    for (std::size_t i = 1; i < person.waypoints_m.size(); ++i) {
      length += (person.waypoints_m[i] - person.waypoints_m[i - 1]).norm();
    }
    path_lengths_m_.push_back(length);
  }
  trigger_fired_s_.assign(scenario_.pedestrians.size(), std::numeric_limits<double>::infinity());
}

void Scene::UpdateTriggers(const Pose2D& robot_pose, double t_s) {
  const Eigen::Vector2d robot_m(robot_pose.x_m, robot_pose.y_m);
  for (std::size_t i = 0; i < scenario_.pedestrians.size(); ++i) {
    const std::optional<PedestrianTrigger>& when = scenario_.pedestrians[i].start_when;
    if (!when || std::isfinite(trigger_fired_s_[i])) continue;
    if ((robot_m - when->point_m).norm() <= when->robot_within_m) trigger_fired_s_[i] = t_s;
  }
}

double Scene::PedestrianStartS(std::size_t index) const {
  PCCBF_DEMAND(index < scenario_.pedestrians.size());
  const Pedestrian& person = scenario_.pedestrians[index];
  return person.start_when ? trigger_fired_s_[index] + person.start_time_s : person.start_time_s;
}

PedestrianState Scene::PedestrianAt(std::size_t index, double t_s) const {
  PCCBF_DEMAND(index < scenario_.pedestrians.size());
  const Pedestrian& person = scenario_.pedestrians[index];
  const std::vector<Eigen::Vector2d>& points = person.waypoints_m;
  const double length = path_lengths_m_[index];
  const auto heading = [&points](std::size_t segment) {
    const Eigen::Vector2d d = points[segment + 1] - points[segment];
    return std::atan2(d.y(), d.x());
  };
  PedestrianState state;
  const double start_s = PedestrianStartS(index);
  if (!(t_s >= start_s)) {
    state.position_m = points.front();
    state.yaw_rad = heading(0);
    return state;
  }
  double s = (t_s - start_s) * person.speed_mps;  // Distance walked.
  if (person.loop) {
    s = std::fmod(s, length);
  } else if (s >= length) {
    state.position_m = points.back();
    state.yaw_rad = heading(points.size() - 2);
    return state;
  }
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d d = points[i + 1] - points[i];
    const double segment = d.norm();
    if (s < segment || i + 2 == points.size()) {
      const Eigen::Vector2d direction = d / segment;
      state.position_m = points[i] + std::min(s, segment) * direction;
      state.velocity_mps = person.speed_mps * direction;
      state.yaw_rad = heading(i);
      state.walking = true;
      return state;
    }
    s -= segment;
  }
  PCCBF_DEMAND(false);
  return state;
}

Eigen::Isometry3d Scene::PedestrianBodyPose(std::size_t index, double t_s) const {
  const PedestrianState state = PedestrianAt(index, t_s);
  return YawPose(state.position_m, 0.5 * scenario_.pedestrians[index].size_m.z(), state.yaw_rad);
}

std::vector<SolidPart> Scene::PedestrianParts(std::size_t index, double t_s) const {
  const PedestrianState state = PedestrianAt(index, t_s);
  const Eigen::Isometry3d X_WB = YawPose(state.position_m, 0.0, state.yaw_rad);
  std::vector<SolidPart> parts = pedestrian_models_[index].parts_B;
  for (SolidPart& part : parts) part.X_WP = X_WB * part.X_WP;
  return parts;
}

std::vector<render::MeshInstance> Scene::MeshesAt(double t_s) const {
  std::vector<render::MeshInstance> instances;
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.translation().head<2>() = scenario_.floor.centre_m;
  instances.push_back({&floor_mesh_, X_WF});
  for (std::size_t i = 0; i < static_parts_.size(); ++i) {
    instances.push_back({&static_meshes_[i], static_parts_[i].X_WP});
  }
  for (std::size_t p = 0; p < pedestrian_models_.size(); ++p) {
    const std::vector<SolidPart> parts = PedestrianParts(p, t_s);
    for (std::size_t i = 0; i < parts.size(); ++i) {
      instances.push_back({&pedestrian_models_[p].meshes[i], parts[i].X_WP});
    }
  }
  return instances;
}

std::optional<Detection2D> Scene::ProjectPedestrianBox(std::size_t index, double t_s,
                                                       const CameraIntrinsics& k,
                                                       const Eigen::Isometry3d& X_WC) const {
  const Eigen::Vector3d& size = scenario_.pedestrians[index].size_m;
  // Body box edge lengths along its x (heading), y, z: depth, width, height.
  const Eigen::Vector3d half(0.5 * size.y(), 0.5 * size.x(), 0.5 * size.z());
  const Eigen::Isometry3d X_CB = X_WC.inverse() * PedestrianBodyPose(index, t_s);
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    corners[i] = X_CB * half.cwiseProduct(sign);
  }
  std::vector<Eigen::Vector3d> visible;
  for (int i = 0; i < 8; ++i) {
    if (corners[i].z() >= kProjectionNearM) visible.push_back(corners[i]);
    // Edges join corners that differ in one bit; cut those crossing the near plane.
    for (int bit : {1, 2, 4}) {
      const int j = i ^ bit;
      if (j < i) continue;
      const double zi = corners[i].z() - kProjectionNearM;
      const double zj = corners[j].z() - kProjectionNearM;
      if ((zi < 0.0) != (zj < 0.0)) {
        visible.push_back(corners[i] + (zi / (zi - zj)) * (corners[j] - corners[i]));
      }
    }
  }
  if (visible.empty()) return std::nullopt;
  double u_min = std::numeric_limits<double>::infinity();
  double v_min = u_min;
  double u_max = -u_min;
  double v_max = -u_min;
  for (const Eigen::Vector3d& p : visible) {
    const double u = k.fx_px * p.x() / p.z() + k.cx_px;
    const double v = k.fy_px * p.y() / p.z() + k.cy_px;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  u_min = std::max(u_min, 0.0);
  v_min = std::max(v_min, 0.0);
  u_max = std::min(u_max, static_cast<double>(k.width_px));
  v_max = std::min(v_max, static_cast<double>(k.height_px));
  if (u_max <= u_min || v_max <= v_min) return std::nullopt;
  Detection2D box;
  box.x_min_px = u_min;
  box.y_min_px = v_min;
  box.width_px = u_max - u_min;
  box.height_px = v_max - v_min;
  box.score = 1.0;
  box.class_id = 0;
  return box;
}

std::optional<PedestrianSighting> Scene::SeePedestrian(std::size_t index, double t_s,
                                                       const CameraIntrinsics& k,
                                                       const Eigen::Isometry3d& X_WC) const {
  const std::optional<Detection2D> projected = ProjectPedestrianBox(index, t_s, k, X_WC);
  if (!projected) return std::nullopt;
  const std::vector<SolidPart> body = PedestrianParts(index, t_s);
  std::vector<SolidPart> others = static_parts_;
  for (std::size_t p = 0; p < num_pedestrians(); ++p) {
    if (p == index) continue;
    const std::vector<SolidPart> parts = PedestrianParts(p, t_s);
    others.insert(others.end(), parts.begin(), parts.end());
  }
  const int columns = std::clamp(static_cast<int>(std::ceil(0.5 * projected->width_px)), 1, 48);
  const int rows = std::clamp(static_cast<int>(std::ceil(0.5 * projected->height_px)), 1, 96);
  const double cell_u = projected->width_px / columns;
  const double cell_v = projected->height_px / rows;
  CellBounds silhouette, seen;
  int num_on_body = 0, num_seen = 0;
  const Eigen::Vector3d origin_W = X_WC.translation();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const double u = projected->x_min_px + (c + 0.5) * cell_u;
      const double v = projected->y_min_px + (r + 0.5) * cell_v;
      const Eigen::Vector3d direction_W =
          X_WC.linear() * Eigen::Vector3d((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
      const double t_body = NearestEntry(body, origin_W, direction_W);
      if (!std::isfinite(t_body)) continue;
      ++num_on_body;
      silhouette.Add(c, r);
      if (NearestEntry(others, origin_W, direction_W) < t_body) continue;
      ++num_seen;
      seen.Add(c, r);
    }
  }
  if (num_seen == 0) return std::nullopt;
  PedestrianSighting sighting;
  sighting.visible_share = static_cast<double>(num_seen) / num_on_body;
  const double left = (seen.first_column - silhouette.first_column) * cell_u;
  const double right = (silhouette.last_column - seen.last_column) * cell_u;
  const double top = (seen.first_row - silhouette.first_row) * cell_v;
  const double bottom = (silhouette.last_row - seen.last_row) * cell_v;
  sighting.box = *projected;
  sighting.box.x_min_px += left;
  sighting.box.width_px -= left + right;
  sighting.box.y_min_px += top;
  sighting.box.height_px -= top + bottom;
  return sighting;
}

bool Scene::FootprintCollides(const Pose2D& pose, const RobotFootprint& footprint,
                              double t_s) const {
  return FindFootprintContact(pose, footprint, t_s).has_value();
}

std::optional<FootprintContact> Scene::FindFootprintContact(const Pose2D& pose,
                                                            const RobotFootprint& footprint,
                                                            double t_s) const {
  internal::PlanarShape robot;
  robot.is_disc = footprint.shape == RobotFootprint::Shape::kDisc;
  robot.centre_m = Eigen::Vector2d(pose.x_m, pose.y_m);
  robot.radius_m = footprint.radius_m;
  robot.half_size_m = 0.5 * footprint.size_m;
  robot.yaw_rad = pose.yaw_rad;
  const auto hits = [&](const SolidPart& part) {
    const double z = part.X_WP.translation().z();
    const double bottom = z - 0.5 * part.size_m.z();
    const double top = z + 0.5 * part.size_m.z();
    if (bottom >= footprint.height_m || top <= 0.0) return false;
    return internal::ShapesOverlap(robot, PlanarOf(part));
  };
  for (std::size_t i = 0; i < static_parts_.size(); ++i) {
    if (hits(static_parts_[i])) {
      return FootprintContact{FootprintContact::Kind::kObstacle, static_part_obstacle_[i]};
    }
  }
  for (std::size_t p = 0; p < pedestrian_models_.size(); ++p) {
    const std::vector<SolidPart> parts = PedestrianParts(p, t_s);
    if (std::any_of(parts.begin(), parts.end(), hits)) {
      return FootprintContact{FootprintContact::Kind::kPedestrian, p};
    }
  }
  return std::nullopt;
}

}  // namespace pccbf::samples
