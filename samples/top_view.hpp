#pragma once

/// @file
/// A scenario seen from above with robot paths drawn over it, like the paper's Fig. 6: the
/// picture of `pccbf bench table1` (paths.png). Drawn with OpenCV in the ground plane, x to the
/// right and y up, at a fixed scale; deterministic (the same inputs give the same pixels).
///
/// Static parts (scene.hpp) that reach into the robot's height are filled (a table's legs,
/// boxes, cylinders); parts wholly above it (a table top, a blackboard's board) are outlined
/// only, as the robot may pass under them; a thin leg is drawn at least 3 px wide.
/// Pedestrians' walks are dashed lines (cut at the view's edge), start and goal
/// a circle and a cross. Each path group has a colour and a legend entry; each contact a black
/// ring.
///
/// Usage:
///   ColorFrame image = DrawTopView(scene, {{"Ours", {0, 160, 0}, paths, contacts}}, {});
///   render::WritePng("paths.png", image, 6);

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"
#include "render/mesh.hpp"
#include "samples/scene.hpp"

namespace pccbf::samples {

/// The paths of one method.
struct TopViewPaths {
  std::string label;  ///< Legend text.
  render::ColorRgb color;
  std::vector<std::vector<Eigen::Vector2d>> paths_m;  ///< Polylines in W.
  std::vector<Eigen::Vector2d> contacts_m;            ///< Where a run touched something.
};

/// How to draw.
struct TopViewConfig {
  double pixels_per_m = 60.0;    ///< Scale, > 0.
  double margin_m = 0.8;         ///< Around the start, goal, static parts and paths, m, >= 0.
  double robot_height_m = 0.25;  ///< Parts above this are outlined only, m.
};

/// The picture (file comment). The view spans the start, the goal, every static part's
/// footprint and every path, plus the margin.
ColorFrame DrawTopView(const Scene& scene, const std::vector<TopViewPaths>& groups, const TopViewConfig& config);

}  // namespace pccbf::samples
