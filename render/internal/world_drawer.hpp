#pragma once

// Draws a WorldGeometry with OpenGL 3.3 core: every visible face of every cuboid is one
// instance of a 4-vertex triangle strip. Faces the camera cannot see (turned away from it,
// hidden against a neighbour, the sides of flat cuboids) are dropped on the CPU, so llvmpipe
// shades and bins only what may show. Holds a shader program and buffers in the context that
// is current at construction, which must stay current (and alive) whenever Draw is called and
// when the drawer is destroyed.

#include <optional>
#include <vector>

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
  // cleared first to `background`. `eye_W` is a perspective camera's position; without one
  // the camera is orthographic looking down (the top view), which sees only top faces and
  // paints the overlay in order over the map. Otherwise everything is depth-tested.
  void Draw(const WorldGeometry& geometry, const Eigen::Matrix4d& view_projection,
            const std::optional<Eigen::Vector3d>& eye_W, int x_px, int y_px, int width_px,
            int height_px, const Rgb& background);

  // One face to draw, as the GPU reads it.
  struct Face {
    float center[3];
    float half_size[3];
    float cos_sin[2];
    float color[3];
    float face;  // 0..5 in the order of CuboidFace.
  };

 private:
  unsigned program_ = 0;
  unsigned vertex_array_ = 0;
  unsigned instance_buffer_ = 0;
  int view_projection_location_ = -1;
  std::vector<Face> faces_;
};

}  // namespace pccbf::render::internal
