#pragma once

// The 3-D views' content as a list of coloured, yawed cuboids: voxels, points, risk points,
// ribbons of trajectories and circles, box edges, arrows, the goal and the floor grid. Pure
// geometry on the CPU; world_drawer.hpp puts the list on the GPU.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "render/panel_scene.hpp"
#include "render/render_config.hpp"

namespace pccbf::render::internal {

using Rgb = std::array<std::uint8_t, 3>;

// "#rrggbb" (already validated) as bytes.
Rgb ParseHexColor(const std::string& text);

// The map's colour at height z_m: an earth-tone ramp from min_z_m (light) to max_z_m (dark),
// clamped outside.
Rgb HeightColor(double z_m, double min_z_m, double max_z_m);

// `color` moved towards `background`: share 1 keeps the colour, 0 gives the background.
Rgb Fade(const Rgb& color, const Rgb& background, double share);

// The faces of a cuboid in its own frame, in the order of these bits.
enum CuboidFace : std::uint8_t {
  kFaceTop = 1 << 0,     // +z
  kFaceBottom = 1 << 1,  // -z
  kFacePlusX = 1 << 2,
  kFaceMinusX = 1 << 3,
  kFacePlusY = 1 << 4,
  kFaceMinusY = 1 << 5,
};

// One cuboid: centre in W, half edge lengths in its own frame, (cos, sin) of its yaw about z,
// colour in [0, 1], and the faces that are never seen (a map voxel's faces against occupied
// neighbours). A flat cuboid (half height under kFlatHalfHeight_m: grid lines, ribbons,
// predicted cloud points on the floor) shows its top face only.
struct Cuboid {
  float center[3];
  float half_size[3];
  float cos_sin[2];
  float color[3];
  std::uint8_t hidden_faces = 0;
};

inline constexpr float kFlatHalfHeight_m = 0.005f;

// A text label of a track: centred above the box in the chase view (`above_W`), at the box's
// corner of largest x and y in the top view (`corner_W`).
struct WorldLabel {
  Eigen::Vector3d above_W;
  Eigen::Vector3d corner_W;
  std::string text;
};

// What a 3-D view draws: `grid` and `map` with the depth test, then `overlay` (with the depth
// test in the chase view, painted in order on top in the top view), then the labels. Flat
// cuboids are drawn by their top face only.
struct WorldGeometry {
  std::vector<Cuboid> grid;
  std::vector<Cuboid> map;
  std::vector<Cuboid> overlay;
  std::vector<WorldLabel> labels;
};

// Fills the map, overlay and labels of `geometry` (cleared first) with the scene.
void BuildWorldGeometry(const PanelScene& scene, const RenderConfig& config,
                        WorldGeometry* geometry);

// Fills `grid` (cleared first) with the floor grid lines of spacing grid_step_m that lie
// within `half_extent_m` of the robot along x and y, each `width_m` wide.
void BuildGrid(const PanelScene& scene, const RenderConfig& config, double half_extent_m,
               double width_m, std::vector<Cuboid>* grid);

}  // namespace pccbf::render::internal
