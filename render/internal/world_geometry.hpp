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

// One cuboid, laid out as the GPU reads it: centre in W, half edge lengths in its own frame,
// (cos, sin) of its yaw about z, colour in [0, 1].
struct Cuboid {
  float center[3];
  float half_size[3];
  float cos_sin[2];
  float color[3];
};

// A text label anchored at a point of W (a track id above its box).
struct WorldLabel {
  Eigen::Vector3d p_W;
  std::string text;
};

// What a 3-D view draws: `map` with the depth test, then `overlay` (with the depth test in
// the chase view, painted in order on top in the top view), then the labels.
struct WorldGeometry {
  std::vector<Cuboid> map;
  std::vector<Cuboid> overlay;
  std::vector<WorldLabel> labels;
};

// Fills `geometry` (cleared first) with the scene. `grid_half_extent_m` is how far from the
// robot the floor grid reaches.
void BuildWorldGeometry(const PanelScene& scene, const RenderConfig& config,
                        double grid_half_extent_m, WorldGeometry* geometry);

}  // namespace pccbf::render::internal
