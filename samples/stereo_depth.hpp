#pragma once

/// @file
/// Depth the way a ZED2i makes it: by matching a rectified stereo pair. Used by the simulated
/// ZED2i's `stereo` depth model (zed2i_simulator.hpp) on the two images its renderer draws.
///
/// Frames and geometry. The left camera L is the depth camera (the pipeline's optical frame C);
/// the right camera R has the same intrinsics and sits baseline_m to the right, X_LR a pure
/// translation by (b, 0, 0) in L. A surface point at depth z seen at column u in L appears at
/// u - d in R, with the disparity d = fx * b / z pixels, hence z = fx * b / d.
///
/// Steps, per frame:
/// 1. Image formation, per camera (ExposeAndAddNoise): each 8-bit channel value c becomes
///    round(exposure * c + sigma * n), clamped to [0, 255], with n ~ N(0, 1) per pixel and
///    channel: one of a fixed table of 65536 normal draws, picked by 16 bits of a
///    std::mt19937_64 seeded with (seed, frame, camera) alone.
/// 2. Matching (StereoMatcher): both images to grey, then OpenCV's StereoSGBM in
///    MODE_SGBM_3WAY on the left image, disparities 0 .. num_disparities - 1 with 1/16-pixel
///    sub-pixel steps (a parabola through the three costs around the best), a uniqueness
///    test, OpenCV's 3x3 median, its speckle filter and a left-right consistency check
///    (lr_check): `opencv` is OpenCV's own (disp12MaxDiff = lr_max_diff_px: in 3-way mode it
///    compares each match with the best left match of the right pixel it lands on, from the
///    same cost volume, so it costs nothing); `two_way` matches the mirrored pair too (the
///    right image as reference), on a second thread while the first matches the left image,
///    and keeps a left pixel u's disparity d only if the right pixel it lands on, u - round(d),
///    has a disparity within lr_max_diff_px of d (twice the matching work; removes more
///    mismatches); `off` keeps every match. Penalties P1 = 8 * block^2, P2 = 32 * block^2
///    (OpenCV's recommendation for one channel). The matcher cannot search left of column num_disparities, so both images are first padded
///    on the left by num_disparities replicated columns, and the padding cut off again: the
///    left image's edge gets depth wherever its match lies inside the right image, as on the
///    real camera, whose band without depth on the left is as wide as the disparity there.
///    A texture test, like the SDK's texture confidence, then drops the disparity of a left
///    pixel whose grey values over the block_size_px window vary less than min_texture_dn
///    (standard deviation, 8-bit levels): pixel noise alone (image_noise_dn) is no texture,
///    and SGBM's paths otherwise carry random matches across plain walls, floors and sky.
///    OpenCV's 3-way matcher splits the image into a fixed 4 stripes, whatever the number of
///    threads, so its output does not depend on the machine's cores.
///    Sub-pixel refinement (subpixel_iterations): SGBM's parabola through smoothed path costs
///    pulls disparities toward whole pixels ("pixel locking": a wall at 0.5 m, true 31.68 px,
///    read 31.94 px), a bias that grows as z^2 in depth. Each kept disparity d then takes
///    Gauss-Newton steps on the grey images themselves: with R_w(u) = R(u - d(u)) (linear
///    interpolation) and g its x-gradient, d -= sum(g (L - R_w)) / sum(g^2) over the
///    block_size_px window, staying within half a pixel of SGBM's value (the most locking
///    moves it), as a real stereo camera's sub-pixel stage refines its matches on the images.
///    A window with a pixel without disparity, or whose disparities spread over 1 px (a depth
///    edge), is left as matched, so the refinement adds no flying depths of its own.
/// 3. Depth: z = fx * b / d on the left camera's pixels; NaN where the matcher gives no
///    disparity (invalid or 0), +inf where z > max_range_m and -inf where z < min_range_m
///    (the ZED SDK's codes).
///
/// What this gives, as on a real ZED2i: depth error from disparity noise growing as z^2,
/// holes on textureless surfaces (plain walls and floors), "flying" depths between a
/// foreground edge and the background where the matching window straddles both, and
/// streaks and holes in occluded borders.
///
/// ZED SDK confidence threshold. The SDK's RuntimeParameters::confidence_threshold c in
/// [1, 100] (100 keeps every match; the ROS wrapper's default depth_confidence is 50) is
/// mapped onto the matcher's filters by ApplyZedConfidence:
///     uniqueness_ratio  = round(15 * (100 - c) / 100)   (0 at c = 100, 8 at 50, 15 at 1)
///     speckle_window_px = round(2 * (100 - c))          (0 = off at 100, 100 at 50)
///     speckle_range_px  = 2
///     lr_check          = opencv for c < 100 (off at 100), lr_max_diff_px = 2 for c >= 50,
///                         else 1.
/// Lower thresholds remove more doubtful depth, as the SDK's do; the numbers are this
/// simulator's choice, not Stereolabs'.
///
/// Usage:
/// @code
///   samples::StereoMatcher matcher(config);
///   samples::ExposeAndAddNoise(config, seed, frame, 0, &left);
///   samples::ExposeAndAddNoise(config, seed, frame, 1, &right);
///   matcher.ComputeDepth(left, right, fx_px, baseline_m, 0.3, 10.0, &depth);
/// @endcode

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/params/param_spec.hpp"
#include "pipeline/inputs.hpp"

namespace pccbf::samples {

/// Settings of the stereo depth model (section `simulator.stereo`).
struct StereoDepthConfig {
  static constexpr const char* kSection = "stereo";

  double exposure = 1.0;        ///< Gain on the rendered 8-bit values, (0, 4].
  double image_noise_dn = 1.5;  ///< Pixel noise sigma, 8-bit levels, [0, 50].
  int num_disparities = 96;     ///< Disparity search range, px, a multiple of 16 in [16, 256].
  int block_size_px = 5;        ///< Matching window, px, odd, [1, 15].
  int uniqueness_ratio = 8;     ///< Best cost must beat the next by this %, [0, 99].
  int speckle_window_px = 100;  ///< Largest speckle removed, px, [0, 10000]; 0 = off.
  int speckle_range_px = 2;     ///< Disparity spread within a speckle, px, [1, 16].
  /// The left-right consistency checks above.
  enum class LrCheck { kOff, kOpenCv, kTwoWay };
  LrCheck lr_check = LrCheck::kOpenCv;
  int lr_max_diff_px = 2;       ///< Its tolerance, px, [1, 16].
  double min_texture_dn = 2.5;  ///< Least grey std-dev in the window, 8-bit levels, [0, 50].
  int subpixel_iterations = 2;  ///< Gauss-Newton refinement steps of each disparity, [0, 10]; 0 = SGBM's own.

  template <typename Archive>
  void Serialize(Archive* a) {
    using params::Range;
    using params::Unit;
    a->Visit("exposure", &exposure, Unit::kNone, Range::AboveTo(0, 4), "Gain on the rendered image values");
    a->Visit("image_noise_dn", &image_noise_dn, Unit::kNone, Range(0, 50), "Pixel noise sigma, 8-bit levels");
    a->Visit("num_disparities", &num_disparities, Unit::kPixels, Range(16, 256),
             "SGBM disparity range (multiple of 16)");
    a->Visit("block_size_px", &block_size_px, Unit::kPixels, Range(1, 15), "SGBM matching window (odd)");
    a->Visit("uniqueness_ratio", &uniqueness_ratio, Unit::kNone, Range(0, 99), "SGBM uniqueness margin, percent");
    a->Visit("speckle_window_px", &speckle_window_px, Unit::kPixels, Range(0, 10000),
             "Largest speckle removed; 0 = off");
    a->Visit("speckle_range_px", &speckle_range_px, Unit::kPixels, Range(1, 16), "Disparity spread within a speckle");
    a->Visit("lr_check", &lr_check,
             {{"off", LrCheck::kOff}, {"opencv", LrCheck::kOpenCv}, {"two_way", LrCheck::kTwoWay}},
             "Left-right consistency check: off|opencv|two_way");
    a->Visit("lr_max_diff_px", &lr_max_diff_px, Unit::kPixels, Range(1, 16), "Left-right check tolerance");
    a->Visit("min_texture_dn", &min_texture_dn, Unit::kNone, Range(0, 50), "Least grey std-dev in the window; 0 = off");
    a->Visit("subpixel_iterations", &subpixel_iterations, Unit::kNone, Range(0, 10),
             "Gauss-Newton refinement steps of each disparity on the images; 0 = SGBM's parabola only");
  }

  /// Checks the ranges of Serialize, num_disparities a multiple of 16 and block_size_px odd,
  /// naming keys as `<section>.num_disparities`.
  /// @throws pccbf::Error (kConfig) naming the key, its value and the rule broken.
  void Validate(const char* section = kSection) const;
};

/// "off", "opencv" or "two_way".
std::string LrCheckName(StereoDepthConfig::LrCheck check);

/// Sets the uniqueness, speckle and left-right settings of `config` from a ZED SDK confidence
/// threshold (the mapping in the file comment).
/// @throws pccbf::Error (kConfig) unless 1 <= confidence <= 100.
void ApplyZedConfidence(int confidence, StereoDepthConfig* config);

/// Step 1 above on one camera's image, in place; `camera` is 0 for left, 1 for right.
void ExposeAndAddNoise(const StereoDepthConfig& config, std::uint64_t seed, std::int64_t frame_index, int camera,
                       ColorFrame* image);

/// Steps 2 and 3 above. Holds the OpenCV matcher and its buffers; move-only. Not thread-safe:
/// one frame at a time per matcher.
class StereoMatcher {
 public:
  /// @throws pccbf::Error (kConfig) for an invalid config.
  explicit StereoMatcher(const StereoDepthConfig& config);
  ~StereoMatcher();
  StereoMatcher(StereoMatcher&&) noexcept;
  StereoMatcher& operator=(StereoMatcher&&) noexcept;

  /// The disparity of each left pixel, px (row-major, width * height), NaN where none.
  /// Both images must have the same size.
  std::vector<float> ComputeDisparity(const ColorFrame& left, const ColorFrame& right);

  /// Depth from the pair: width_px, height_px and depth_m of `depth` are overwritten (metres,
  /// NaN for no disparity, +inf / -inf outside the range, as in 3. above); its stamp and
  /// frame_id are left as they are.
  void ComputeDepth(const ColorFrame& left, const ColorFrame& right, double fx_px, double baseline_m,
                    double min_range_m, double max_range_m, DepthFrame* depth);

  const StereoDepthConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::samples
