#include "render/mesh.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace pccbf::render {
namespace {

// Appends a flat quad a-b-c-d (counter-clockwise seen from the side `normal` points to).
void AddQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
             const Eigen::Vector3f& d, const Eigen::Vector3f& normal, Mesh* mesh) {
  const auto first = static_cast<std::uint32_t>(mesh->positions_m.size());
  for (const Eigen::Vector3f* corner : {&a, &b, &c, &d}) {
    mesh->positions_m.push_back(*corner);
    mesh->normals.push_back(normal);
  }
  mesh->triangles.push_back({first, first + 1, first + 2});
  mesh->triangles.push_back({first, first + 2, first + 3});
}

void CheckPositive(double value, const char* what) {
  PCCBF_THROW_UNLESS(value > 0.0 && std::isfinite(value), kConfig,
                     std::string("mesh: ") + what + " must be a finite number > 0, got " +
                         std::to_string(value));
}

}  // namespace

Mesh MakeBox(const Eigen::Vector3d& size_m, ColorRgb color) {
  CheckPositive(size_m.x(), "box size x_m");
  CheckPositive(size_m.y(), "box size y_m");
  CheckPositive(size_m.z(), "box size z_m");
  Mesh mesh;
  mesh.color = color;
  const Eigen::Vector3f h = (0.5 * size_m).cast<float>();
  // Each face: its normal axis, and two tangent axes t1, t2 with t1 x t2 = normal.
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {1.0f, -1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      Eigen::Vector3f t1 = Eigen::Vector3f::Zero();
      Eigen::Vector3f t2 = Eigen::Vector3f::Zero();
      t1[(axis + 1) % 3] = 1.0f;
      t2[(axis + 2) % 3] = sign;
      const Eigen::Vector3f centre = n.cwiseProduct(h);
      const Eigen::Vector3f u = t1.cwiseProduct(h);
      const Eigen::Vector3f v = t2.cwiseProduct(h);
      AddQuad(centre - u - v, centre + u - v, centre + u + v, centre - u + v, n, &mesh);
    }
  }
  return mesh;
}

Mesh MakeCylinder(double radius_m, double height_m, int num_sides, ColorRgb color) {
  CheckPositive(radius_m, "cylinder radius_m");
  CheckPositive(height_m, "cylinder height_m");
  PCCBF_THROW_UNLESS(num_sides >= 3, kConfig,
                     "mesh: a cylinder needs num_sides >= 3, got " + std::to_string(num_sides));
  Mesh mesh;
  mesh.color = color;
  const auto r = static_cast<float>(radius_m);
  const auto hz = static_cast<float>(0.5 * height_m);
  const Eigen::Vector3f up(0.0f, 0.0f, 1.0f);
  const auto top_centre = static_cast<std::uint32_t>(mesh.positions_m.size());
  mesh.positions_m.emplace_back(0.0f, 0.0f, hz);
  mesh.normals.push_back(up);
  mesh.positions_m.emplace_back(0.0f, 0.0f, -hz);
  mesh.normals.push_back(-up);
  for (int i = 0; i < num_sides; ++i) {
    const double a0 = 2.0 * M_PI * i / num_sides;
    const double a1 = 2.0 * M_PI * (i + 1) / num_sides;
    const Eigen::Vector3f n0(static_cast<float>(std::cos(a0)), static_cast<float>(std::sin(a0)),
                             0.0f);
    const Eigen::Vector3f n1(static_cast<float>(std::cos(a1)), static_cast<float>(std::sin(a1)),
                             0.0f);
    // Side: two triangles with smooth normals.
    const auto s = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (const Eigen::Vector3f& n : {n0, n1}) {
      mesh.positions_m.push_back(r * n - hz * up);
      mesh.normals.push_back(n);
      mesh.positions_m.push_back(r * n + hz * up);
      mesh.normals.push_back(n);
    }
    mesh.triangles.push_back({s, s + 2, s + 3});
    mesh.triangles.push_back({s, s + 3, s + 1});
    // Caps: flat normals, fanned around the centre vertices.
    const auto c = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (const Eigen::Vector3f& n : {n0, n1}) {
      mesh.positions_m.push_back(r * n + hz * up);
      mesh.normals.push_back(up);
      mesh.positions_m.push_back(r * n - hz * up);
      mesh.normals.push_back(-up);
    }
    mesh.triangles.push_back({top_centre, c, c + 2});
    mesh.triangles.push_back({top_centre + 1, c + 3, c + 1});
  }
  return mesh;
}

Mesh MakePlane(double size_x_m, double size_y_m, ColorRgb color) {
  CheckPositive(size_x_m, "plane size_x_m");
  CheckPositive(size_y_m, "plane size_y_m");
  Mesh mesh;
  mesh.color = color;
  const auto hx = static_cast<float>(0.5 * size_x_m);
  const auto hy = static_cast<float>(0.5 * size_y_m);
  AddQuad({-hx, -hy, 0.0f}, {hx, -hy, 0.0f}, {hx, hy, 0.0f}, {-hx, hy, 0.0f}, {0.0f, 0.0f, 1.0f},
          &mesh);
  return mesh;
}

}  // namespace pccbf::render
