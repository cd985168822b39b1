#pragma once

/// @file
/// A simulated ZED2i: renders a Scene's depth and colour images from the robot's camera into
/// the pipeline's DepthFrame and ColorFrame, with one of two depth models, chosen by the
/// scenario's camera.depth_model (scenario.hpp).
///
/// Pixels without a depth carry the ZED SDK's codes, as the ZED ROS wrapper publishes them:
/// +inf where the scene lies beyond max_range_m (or nothing was hit), -inf where it lies nearer
/// than min_range_m, and NaN where the depth could not be measured (unmatched or occluded).
///
/// `exact_noise`, applied to the rendered z-depth z (metres along the optical axis):
/// - +inf where nothing was hit or z > max_range_m, -inf where z < min_range_m;
/// - a stereo camera measures disparity d = fx * b / z with a roughly constant error
///   sigma_d (pixels), so the depth error grows with the square of range:
///       sigma_z = z^2 * sigma_d / (fx * b)                     (StereoDepthSigmaM)
///   and a measured depth is z + sigma_z * n with n ~ N(0, 1) drawn per pixel;
/// - stereo matching fails at depth discontinuities: a pixel is an edge pixel when one of its
///   four neighbours has no hit or a depth differing by more than edge_jump_ratio * z; each
///   edge pixel loses its return (NaN) with probability edge_dropout_probability.
/// Colour is the rendered BGR8 image without noise.
///
/// `stereo`: depth computed the way the real camera does (stereo_depth.hpp). The renderer
/// draws the left camera (the depth camera) and a right camera baseline_m to its right
/// (translated along x_C, same intrinsics); each image gets the exposure gain and pixel noise
/// of the `stereo` settings; OpenCV's SGBM matches them and depth = fx * b / d on the left
/// pixels, NaN where there is no disparity, +inf / -inf where the depth lies beyond
/// max_range_m / nearer than min_range_m.
/// Colour is the left image, with its exposure and noise. Surfaces need a texture
/// (scenario.hpp `texture`) to be matched; plain ones come out mostly without depth.
///
/// Determinism: the noise of frame k comes from a std::mt19937_64 seeded with (seed, k) only
/// (and the camera, for stereo), so a frame is reproducible by itself, in any order, with no
/// clock and no global RNG. The renderer and the matcher give the same bytes for the same
/// input on one machine whatever the number of threads (stereo_depth.hpp).
///
/// Usage:
/// @code
///   const samples::Scene scene(samples::LoadScenarioFile("world.yaml"));
///   samples::Zed2iSimulator zed(&scene, {});
///   DepthFrame depth;
///   ColorFrame color;
///   zed.Render(X_WB, /*t_s=*/2.0, /*frame_index=*/30, &depth, &color);
/// @endcode

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "common/params/param_spec.hpp"
#include "pipeline/inputs.hpp"
#include "render/scene_renderer.hpp"
#include "samples/scene.hpp"
#include "samples/stereo_depth.hpp"

namespace pccbf::render {
class EglContext;
}

namespace pccbf::samples {

/// Settings of the simulated camera (section `simulator`). The intrinsics, mount and rates
/// come from the scenario.
struct Zed2iSimulatorConfig {
  static constexpr const char* kSection = "simulator";

  double min_range_m = 0.3;              ///< Closest return, metres, (0, 100] (ZED2i: 0.3 m).
  double max_range_m = 10.0;             ///< Farthest return, metres, > min_range_m, <= 100.
  double baseline_m = 0.12;              ///< Stereo baseline, metres, (0, 2] (ZED2i: 0.12 m).
  double disparity_noise_px = 0.15;      ///< sigma_d, pixels, [0, 10] (typical 0.1 to 0.2).
  double edge_jump_ratio = 0.05;         ///< Relative depth jump that makes an edge, (0, 10].
  double edge_dropout_probability = 0.1; ///< Chance an edge pixel has no return, in [0, 1].
  bool use_noise = true;                 ///< False: exact depth, only the range limits apply.
  std::string frame_id = "zed2i_left_camera_optical_frame";  ///< Written into each frame.
  /// Seed of the per-frame noise. Not a parameter of the tree: the run's seed sets it.
  std::uint64_t seed = 1;
  /// Clip planes, background and lighting of the renderer (far_m must exceed max_range_m).
  render::SceneRendererConfig renderer;
  /// Image formation and matching of the `stereo` depth model.
  StereoDepthConfig stereo;

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("min_range_m", &min_range_m, Unit::kMeters, Range::AboveTo(0, 100), "Closest depth return");
    a->Visit("max_range_m", &max_range_m, Unit::kMeters, Range::AboveTo(0, 100), "Farthest depth return");
    a->Visit("baseline_m", &baseline_m, Unit::kMeters, Range::AboveTo(0, 2), "Stereo baseline b");
    a->Visit("disparity_noise_px", &disparity_noise_px, Unit::kPixels, Range(0, 10), "Disparity noise sigma_d; sigma_z = z^2 sigma_d / (fx b)");
    a->Visit("edge_jump_ratio", &edge_jump_ratio, Unit::kRatio, Range::AboveTo(0, 10), "Relative depth jump that makes an edge pixel");
    a->Visit("edge_dropout_probability", &edge_dropout_probability, Unit::kRatio, Range(0, 1), "Chance an edge pixel has no return");
    a->Visit("use_noise", &use_noise, "Apply the depth noise and edge dropouts");
    a->Visit("frame_id", &frame_id, "Optical frame name written into each image");
    a->Section(render::SceneRendererConfig::kSection, &renderer);
    a->Section(StereoDepthConfig::kSection, &stereo);
  }

  /// Checks the ranges of Serialize, min_range_m < max_range_m < renderer.far_m and the
  /// renderer's and stereo settings' own rules, naming keys as `simulator.max_range_m`.
  /// @throws pccbf::Error (kConfig) naming the key, its value and the rule broken.
  void Validate() const;
};

/// Depth standard deviation of the stereo model at depth z_m: z^2 * sigma_d / (fx * b).
double StereoDepthSigmaM(double z_m, double fx_px, const Zed2iSimulatorConfig& config);

/// Applies the depth model above to a rendered (exact) depth image in place, with the noise
/// of frame `frame_index`. `fx_px` is the camera's focal length along u.
void ApplyStereoDepthModel(const Zed2iSimulatorConfig& config, double fx_px,
                           std::int64_t frame_index, DepthFrame* depth);

/// Renders one scene through its scenario's camera. Owns a headless OpenGL context and a
/// renderer; the scene is not owned and must outlive the simulator. Move-only.
class Zed2iSimulator {
 public:
  /// @throws pccbf::Error (kConfig) for an invalid config, (kInput) when no OpenGL context
  ///   can be had (see render::EglContext).
  Zed2iSimulator(const Scene* scene, Zed2iSimulatorConfig config);
  ~Zed2iSimulator();
  Zed2iSimulator(Zed2iSimulator&&) noexcept;
  Zed2iSimulator& operator=(Zed2iSimulator&&) noexcept;

  /// The camera as the pipeline sees it: the scenario's intrinsics, X_BC from its mount,
  /// frame_id from the config, extrinsic_from_tf false.
  CameraModel camera_model() const;

  /// Renders the frame `frame_index` seen at time t_s (seconds from the run's start) by the
  /// robot at pose X_WB, with the scenario's depth model. Either output may be null. Each
  /// frame's stamp_ns is t_s in nanoseconds (rounded) and its frame_id the config's; the caller
  /// shifts stamps to bag time.
  void Render(const Eigen::Isometry3d& X_WB, double t_s, std::int64_t frame_index,
              DepthFrame* depth, ColorFrame* color);

  /// Render with the depth handed out one frame late, so that a stereo frame's matching
  /// overlaps the caller's next frame (its rendering on this thread, the matching on a
  /// worker): the colour, if asked, is ready on return; the depth of this frame (when
  /// with_depth) comes out of the next call with depth, or of FinishOverlapped. Returns true
  /// and moves into *finished the depth of the previous frame with depth, if one is still
  /// held. The same frames give the same bytes as Render. While a depth is held, Render may
  /// draw colour only (as this does for with_depth false): the matcher is the worker's.
  bool RenderOverlapped(const Eigen::Isometry3d& X_WB, double t_s, std::int64_t frame_index, bool with_depth,
                        ColorFrame* color, DepthFrame* finished);

  /// Waits for the depth still held by RenderOverlapped, if any, and moves it into *finished.
  /// @throws what the matching threw.
  bool FinishOverlapped(DepthFrame* finished);

  /// The pose of the right camera of the stereo pair in the left camera's frame C: a
  /// translation by (baseline_m, 0, 0).
  Eigen::Isometry3d X_CR() const;

  const Zed2iSimulatorConfig& config() const { return config_; }

 private:
  // Draws frame `frame_index`: exact_noise, the colour and the modelled depth; stereo, the
  // left view into *color and, when right is not null, the right view into *right.
  void Draw(const Eigen::Isometry3d& X_WB, double t_s, std::int64_t frame_index, DepthFrame* depth,
            ColorFrame* color, ColorFrame* right);
  double fx_px() const { return scene_->scenario().camera.intrinsics.fx_px; }

  const Scene* scene_;
  Zed2iSimulatorConfig config_;
  std::unique_ptr<render::EglContext> context_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::unique_ptr<StereoMatcher> matcher_;  // Only for the stereo depth model.
  ColorFrame left_;                         // The stereo model's images when not returned.
  ColorFrame right_;
  struct HeldDepth;                         // RenderOverlapped's frame; last, so it ends first.
  std::unique_ptr<HeldDepth> held_;
};

}  // namespace pccbf::samples
