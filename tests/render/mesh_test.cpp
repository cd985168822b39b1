#include "render/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"

namespace pccbf::render {
namespace {

// Every triangle winds counter-clockwise seen from outside: its geometric normal agrees with
// the vertex normals, and points away from the (convex) solid's centre at the origin.
void ExpectClosedConvexAndOutward(const Mesh& mesh) {
  ASSERT_EQ(mesh.positions_m.size(), mesh.normals.size());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.positions_m[t[0]];
    const Eigen::Vector3f& b = mesh.positions_m[t[1]];
    const Eigen::Vector3f& c = mesh.positions_m[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    ASSERT_GT(n.norm(), 0.0f);
    EXPECT_GT(n.dot(mesh.normals[t[0]]), 0.0f);
    EXPECT_GT(n.dot((a + b + c) / 3.0f), 0.0f);
  }
  for (const Eigen::Vector3f& n : mesh.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
}

TEST(Mesh, BoxSpansHalfItsSizeAroundTheOrigin) {
  const Mesh box = MakeBox({0.3, 1.7, 2.9}, {1, 2, 3});
  EXPECT_EQ(box.triangles.size(), 12u);
  Eigen::Vector3f low = box.positions_m[0];
  Eigen::Vector3f high = low;
  for (const Eigen::Vector3f& p : box.positions_m) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  EXPECT_TRUE(low.isApprox(Eigen::Vector3f(-0.15f, -0.85f, -1.45f)));
  EXPECT_TRUE(high.isApprox(Eigen::Vector3f(0.15f, 0.85f, 1.45f)));
  EXPECT_EQ(box.color.b, 3);
  ExpectClosedConvexAndOutward(box);
}

TEST(Mesh, CylinderHasItsRadiusAndHeight) {
  const Mesh cylinder = MakeCylinder(0.4, 1.3, 7, {});
  EXPECT_EQ(cylinder.triangles.size(), 7u * 4u);  // Two side and two cap triangles a side.
  for (const Eigen::Vector3f& p : cylinder.positions_m) {
    EXPECT_NEAR(std::abs(p.z()), 0.65f, 1e-6f);
    const float r = p.head<2>().norm();
    EXPECT_TRUE(std::abs(r - 0.4f) < 1e-6f || r == 0.0f) << r;
  }
  ExpectClosedConvexAndOutward(cylinder);
}

TEST(Mesh, PlaneFacesUp) {
  const Mesh plane = MakePlane(4.0, 2.0, {});
  ASSERT_EQ(plane.triangles.size(), 2u);
  for (const auto& t : plane.triangles) {
    const Eigen::Vector3f n = (plane.positions_m[t[1]] - plane.positions_m[t[0]])
                                  .cross(plane.positions_m[t[2]] - plane.positions_m[t[0]]);
    EXPECT_GT(n.z(), 0.0f);
  }
}

TEST(Mesh, RejectsDegenerateSizes) {
  EXPECT_THROW(MakeBox({1.0, 0.0, 1.0}, {}), Error);
  EXPECT_THROW(MakeCylinder(0.5, 1.0, 2, {}), Error);
  try {
    MakePlane(-1.0, 1.0, {});
    FAIL() << "a negative plane size was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "mesh: plane size_x_m must be a finite number > 0, got -1.000000");
  }
}

}  // namespace
}  // namespace pccbf::render
