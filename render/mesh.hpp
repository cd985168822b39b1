#pragma once

/// @file
/// Triangle meshes for the offscreen renderer: boxes, vertical cylinders and floor planes,
/// each with one colour and a procedural texture (plain unless set; surface_texture.hpp).
///
/// A mesh lives in its own frame M (metres). The factories centre every solid on M's origin
/// so that a pose X_WM places the solid's centre: a box spans ±size/2 on each axis, a
/// cylinder has its axis on z and spans z in [-height/2, height/2], a plane lies in z = 0 with
/// its normal +z. Triangles wind counter-clockwise seen from outside (the side the normal
/// points to); the renderer does not cull, so the winding only matters to whoever adds culling.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "render/surface_texture.hpp"

namespace pccbf::render {

/// An 8-bit RGB colour.
struct ColorRgb {
  std::uint8_t r = 200;
  std::uint8_t g = 200;
  std::uint8_t b = 200;
};

/// A triangle mesh with per-vertex normals, one colour and one texture (evaluated at the
/// positions in M, so it moves with the mesh).
struct Mesh {
  std::vector<Eigen::Vector3f> positions_m;    ///< Vertex positions in M.
  std::vector<Eigen::Vector3f> normals;        ///< Unit normals in M, one per vertex.
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< Indices into positions_m.
  ColorRgb color;
  SurfaceTexture texture;                      ///< Plain unless set after the factory.
};

/// A mesh placed in the world for one frame. `mesh` is not owned and must stay valid while
/// the instance is drawn.
struct MeshInstance {
  const Mesh* mesh = nullptr;
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();  ///< Pose of the mesh frame in W.
};

/// A box of the given edge lengths (x, y, z), centred on the origin; 12 triangles with flat
/// normals. @throws pccbf::Error (kConfig) unless every size is > 0.
Mesh MakeBox(const Eigen::Vector3d& size_m, ColorRgb color);

/// A closed cylinder with its axis on z, centred on the origin, approximated by `num_sides`
/// flat sides (>= 3) with smooth side normals plus two caps.
/// @throws pccbf::Error (kConfig) unless radius_m > 0, height_m > 0 and num_sides >= 3.
Mesh MakeCylinder(double radius_m, double height_m, int num_sides, ColorRgb color);

/// A rectangle in z = 0 spanning ±size_x_m/2, ±size_y_m/2, normal +z (two triangles).
/// @throws pccbf::Error (kConfig) unless both sizes are > 0.
Mesh MakePlane(double size_x_m, double size_y_m, ColorRgb color);

}  // namespace pccbf::render
