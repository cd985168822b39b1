#include "render/internal/view_cameras.hpp"

#include <cmath>

namespace pccbf::render::internal {
namespace {

// OpenGL's look-at: eye frame E with x right, y up, looking along -z.
Eigen::Matrix4d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// The robot's heading in the floor plane (x of W if B's x axis points straight up or down).
Eigen::Vector3d Forward(const PanelScene& scene) {
  const Eigen::Vector3d x_B = scene.X_WB.linear().col(0);
  const Eigen::Vector3d forward(x_B.x(), x_B.y(), 0.0);
  return forward.norm() < 1e-9 ? Eigen::Vector3d::UnitX() : forward.normalized();
}

Eigen::Vector3d FloorBelowRobot(const PanelScene& scene) {
  const Eigen::Vector3d p_B = scene.X_WB.translation();
  return {p_B.x(), p_B.y(), 0.0};
}

}  // namespace

Eigen::Vector3d ChaseEye(const PanelScene& scene, const RenderConfig& config) {
  return FloorBelowRobot(scene) - config.chase_distance_m * Forward(scene) +
         Eigen::Vector3d(0, 0, config.chase_height_m);
}

Eigen::Matrix4d ChaseViewProjection(const PanelScene& scene, const RenderConfig& config,
                                    double aspect) {
  const Eigen::Vector3d eye = ChaseEye(scene, config);
  const Eigen::Vector3d target = FloorBelowRobot(scene) + config.chase_look_ahead_m * Forward(scene);
  const double near_m = 0.1;
  const double far_m = 200.0;
  const double t = 1.0 / std::tan(0.5 * config.chase_fov_rad);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = -(far_m + near_m) / (far_m - near_m);
  p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  p(3, 2) = -1.0;
  return p * LookAt(eye, target, Eigen::Vector3d::UnitZ());
}

Eigen::Matrix4d TopViewProjection(const PanelScene& scene, const RenderConfig& config,
                                  const PixelRect& rect) {
  // x_ndc = (x - x_B) / half_width, y_ndc = (y - y_B) / half_height; z from 100 m above the
  // floor (depth 0) down to 100 m below it (depth 1).
  const Eigen::Vector3d p_B = scene.X_WB.translation();
  const double half_width = 0.5 * config.top_view_width_m;
  const double half_height = half_width * rect.height / rect.width;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 1.0 / half_width;
  m(0, 3) = -p_B.x() / half_width;
  m(1, 1) = 1.0 / half_height;
  m(1, 3) = -p_B.y() / half_height;
  m(2, 2) = -0.01;
  return m;
}

std::optional<Eigen::Vector2d> ProjectToPanel(const Eigen::Matrix4d& view_projection,
                                              const PixelRect& rect, const Eigen::Vector3d& p_W) {
  const Eigen::Vector4d clip = view_projection * p_W.homogeneous();
  if (clip.w() <= 1e-9) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if ((ndc.array().abs() > 1.0).any()) return std::nullopt;
  return Eigen::Vector2d(rect.x + 0.5 * (ndc.x() + 1.0) * rect.width,
                         rect.y + 0.5 * (1.0 - ndc.y()) * rect.height);
}

}  // namespace pccbf::render::internal
