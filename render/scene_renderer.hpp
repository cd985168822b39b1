#pragma once

/// @file
/// Draws triangle meshes from a pinhole camera into an EglContext's offscreen framebuffer and
/// reads back what a depth camera reports: z-depth in metres and a BGR8 colour image.
///
/// Camera model. The camera frame C is the optical frame of pipeline/inputs.hpp (z forward,
/// x right, y down). A point p_C with z > 0 lands at the pixel
///     u = fx * x / z + cx,   v = fy * y / z + cy,
/// where pixel (i, j) of the image (column i, row j from the top) covers u in [i - 0.5, i + 0.5)
/// and v in [j - 0.5, j + 0.5): pixel centres sit on whole numbers, as in OpenCV and ROS
/// camera_info. The projection matrix reproduces this exactly (PinholeProjectionMatrix), and
/// the read-back images are row 0 at the top (OpenGL's bottom-up rows are flipped).
///
/// Depth. A pixel's depth is the z coordinate in C (distance along the optical axis, as a
/// ZED2i reports it, not the ray length) of the nearest surface whose projection covers the
/// pixel centre, recovered from the depth buffer. NaN where no surface covers the pixel or the
/// surface lies beyond the far plane. Accuracy: the depth buffer is 32-bit float, so the
/// error is below about z^2 * 1e-7 / near_m (1e-4 m at 10 m with near_m = 0.05).
///
/// Colour. Each mesh's colour times its texture's factor (surface_texture.hpp), Lambert-shaded
/// by one directional light fixed in the world plus an ambient term; pixels that nothing covers
/// get the background colour.
///
/// Usage:
/// @code
///   render::EglContext context;
///   render::SceneRenderer renderer(&context, {});
///   const render::Mesh box = render::MakeBox({1, 1, 1}, {255, 0, 0});
///   renderer.Render(intrinsics, X_WC, {{&box, X_WM}}, &depth, &color);
/// @endcode

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "common/params/param_spec.hpp"
#include "pipeline/inputs.hpp"
#include "render/mesh.hpp"

namespace pccbf::render {

class EglContext;

/// Settings of the SceneRenderer (section `renderer`).
struct SceneRendererConfig {
  static constexpr const char* kSection = "renderer";

  double near_m = 0.05;   ///< Near clip plane, metres, (0, 10]. Surfaces closer are not drawn.
  double far_m = 100.0;   ///< Far clip plane, metres, > near_m, <= 1e5. Beyond it depth is NaN.
  double ambient = 0.35;  ///< Share of a colour lit regardless of the light, in [0, 1].
  /// Colour where nothing is hit: the pale grey of an indoor ceiling and far walls, as the
  /// built-in worlds are indoors. Against a pale-blue sky a COCO detector takes the walkers,
  /// dark and upright, for traffic lights.
  ColorRgb background{205, 202, 195};
  /// Direction towards the light in W (need not be unit length, must be finite and non-zero).
  Eigen::Vector3d to_light_W{0.3, 0.2, 1.0};

  /// The numeric fields (background and to_light_W are set in code only).
  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("near_m", &near_m, Unit::kMeters, Range::AboveTo(0, 10), "Near clip plane");
    a->Visit("far_m", &far_m, Unit::kMeters, Range::AboveTo(0, 1e5), "Far clip plane; depth beyond is NaN");
    a->Visit("ambient", &ambient, Unit::kRatio, Range(0, 1), "Share of a colour lit without the light");
  }

  /// Checks the ranges of Serialize, near_m < far_m and the light direction, naming keys as
  /// `<section>.near_m`.
  /// @throws pccbf::Error (kConfig) naming the key, its value and the rule broken.
  void Validate(const char* section = kSection) const;
};

/// The 4x4 OpenGL projection matrix (column vectors, clip = P * p_E) for a camera whose eye
/// frame E is OpenGL's (x right, y up, looking along -z): p_E = (x_C, -y_C, -z_C). With the
/// viewport equal to the image size, it maps p_C to the window position (u + 0.5, H - v - 0.5)
/// of the pinhole pixel (u, v) above, and z_C in [near_m, far_m] to depth [0, 1].
Eigen::Matrix4d PinholeProjectionMatrix(const CameraIntrinsics& intrinsics, double near_m,
                                        double far_m);

/// Draws meshes and reads back depth and colour. Holds GL objects (shader program, vertex
/// buffers) in the context it was given: the context is not owned and must outlive the
/// renderer. Move-only.
class SceneRenderer {
 public:
  /// @throws pccbf::Error (kConfig) if the config is invalid.
  SceneRenderer(EglContext* context, SceneRendererConfig config);
  ~SceneRenderer();
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders the meshes seen from camera pose X_WC with the given intrinsics.
  /// @param depth  if not null: width_px, height_px and depth_m are overwritten (z-depth in
  ///   metres, NaN for no hit); stamp_ns and frame_id are left as they are.
  /// @param color  if not null: width_px, height_px and bgr are overwritten; stamp_ns and
  ///   frame_id are left as they are.
  /// @throws pccbf::Error (kConfig) if the intrinsics have a size < 1 or fx, fy <= 0.
  void Render(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& X_WC,
              const std::vector<MeshInstance>& meshes, DepthFrame* depth, ColorFrame* color);

  const SceneRendererConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::render
