#pragma once

// Draws a WorldGeometry with OpenGL 3.3 core: one unit cube, instanced once per cuboid. Holds
// a shader program and buffers in the context that is current at construction, which must
// stay current (and alive) whenever Draw is called and when the drawer is destroyed.

#include <Eigen/Core>

#include "render/internal/world_geometry.hpp"

namespace pccbf::render::internal {

class WorldDrawer {
 public:
  WorldDrawer();
  ~WorldDrawer();
  WorldDrawer(const WorldDrawer&) = delete;
  WorldDrawer& operator=(const WorldDrawer&) = delete;

  // Draws into the bound framebuffer's viewport (x_px, y_px from the bottom, width, height),
  // cleared first to `background`. With `top_view` only the cuboids' top faces are drawn and
  // the overlay is painted in order over the map; otherwise every face with the depth test.
  void Draw(const WorldGeometry& geometry, const Eigen::Matrix4d& view_projection,
            int x_px, int y_px, int width_px, int height_px, const Rgb& background,
            bool top_view);

 private:
  void DrawRange(std::size_t first, std::size_t count, bool top_view);

  unsigned program_ = 0;
  unsigned vertex_array_ = 0;
  unsigned cube_buffer_ = 0;
  unsigned index_buffer_ = 0;
  unsigned instance_buffer_ = 0;
  int view_projection_location_ = -1;
};

}  // namespace pccbf::render::internal
