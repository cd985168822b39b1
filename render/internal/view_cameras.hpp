#pragma once

// The cameras of the two 3-D views as OpenGL view-projection matrices (clip = M * (p_W, 1)),
// and the projection of a world point to panel pixels through one of them.

#include <optional>

#include <Eigen/Core>

#include "render/panel_layout.hpp"
#include "render/panel_scene.hpp"
#include "render/render_config.hpp"

namespace pccbf::render::internal {

// Perspective chase camera chase_distance_m behind and chase_height_m above the robot, looking
// at the floor chase_look_ahead_m ahead of it, for a viewport of the given aspect (w / h).
Eigen::Matrix4d ChaseViewProjection(const PanelScene& scene, const RenderConfig& config,
                                    double aspect);

// Where the chase camera is, in W.
Eigen::Vector3d ChaseEye(const PanelScene& scene, const RenderConfig& config);

// Orthographic camera looking down on the robot (panel_layout.hpp, TopViewPixel).
Eigen::Matrix4d TopViewProjection(const PanelScene& scene, const RenderConfig& config,
                                  const PixelRect& rect);

// The continuous panel position of p_W drawn through `view_projection` into `rect`, or
// nothing when it lies behind the camera or outside the clip volume.
std::optional<Eigen::Vector2d> ProjectToPanel(const Eigen::Matrix4d& view_projection,
                                              const PixelRect& rect, const Eigen::Vector3d& p_W);

}  // namespace pccbf::render::internal
