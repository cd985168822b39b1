#include "samples/stereo_depth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <thread>
#include <utility>

#include "common/error.hpp"
#include "common/params/check.hpp"
#include "common/params/param_table.hpp"
#include "samples/internal/normal_sampler.hpp"

namespace pccbf::samples {
namespace {

// The grey image of a BGR8 frame.
cv::Mat Grey(const ColorFrame& image) {
  const cv::Mat bgr(image.height_px, image.width_px, CV_8UC3, const_cast<std::uint8_t*>(image.bgr.data()));
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

// `grey` padded on the left by `pad` replicated columns.
cv::Mat PadLeft(const cv::Mat& grey, int pad) {
  cv::Mat padded;
  cv::copyMakeBorder(grey, padded, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  return padded;
}

// True (255) where the standard deviation of `grey` over a block x block window is at least
// min_dn.
cv::Mat TexturedMask(const cv::Mat& grey, int block, double min_dn) {
  cv::Mat values;
  grey.convertTo(values, CV_32F);
  cv::Mat mean;
  cv::Mat mean_sq;
  const cv::Size window(block, block);
  cv::boxFilter(values, mean, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::boxFilter(values.mul(values), mean_sq, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  return mean_sq - mean.mul(mean) >= min_dn * min_dn;
}

// The sub-pixel refinement of the file comment, in place on `disparity` (width x height of
// the grey images, NaN where none).
void RefineSubpixel(const cv::Mat& left_grey, const cv::Mat& right_grey, int block, int iterations,
                    std::vector<float>* disparity) {
  constexpr float kMaxShiftPx = 0.5f;   // Pixel locking moves a disparity at most this far.
  constexpr float kMaxSpreadPx = 1.0f;
  const int width = left_grey.cols;
  const int height = left_grey.rows;
  cv::Mat left;
  left_grey.convertTo(left, CV_32F);
  // The right image and its x-gradient as one two-channel image, warped in one pass.
  cv::Mat right;
  right_grey.convertTo(right, CV_32F);
  cv::Mat gradient;
  cv::Sobel(right, gradient, CV_32F, 1, 0, 1, 0.5, 0.0, cv::BORDER_REPLICATE);
  cv::Mat right_and_gradient;
  cv::merge(std::vector<cv::Mat>{right, gradient}, right_and_gradient);
  cv::Mat current(height, width, CV_32F, disparity->data());
  const cv::Mat matched = current.clone();
  // A window across a depth edge (matched disparities spread over kMaxSpreadPx) or a hole is
  // not refined, so mixing two surfaces there adds no flying depths beyond the matcher's own.
  cv::Mat highest;
  cv::Mat lowest;
  {
    cv::Mat for_max = matched.clone();
    cv::Mat for_min = matched.clone();
    cv::patchNaNs(for_max, 1e9);
    cv::patchNaNs(for_min, -1e9);
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(block, block));
    cv::dilate(for_max, highest, kernel);
    cv::erode(for_min, lowest, kernel);
  }
  cv::Mat map_x(height, width, CV_32F);
  cv::Mat map_y(height, width, CV_32F);
  for (int v = 0; v < height; ++v) map_y.row(v).setTo(static_cast<float>(v));
  cv::Mat warped;
  cv::Mat sums(height, width, CV_32FC2);  // Per pixel: g (L - R_w), g^2; then their window sums.
  const cv::Size window(block, block);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    for (int v = 0; v < height; ++v) {
      const float* d = current.ptr<float>(v);
      float* x = map_x.ptr<float>(v);
      for (int u = 0; u < width; ++u) x[u] = static_cast<float>(u) - (std::isnan(d[u]) ? 0.0f : d[u]);
    }
    cv::remap(right_and_gradient, warped, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    for (int v = 0; v < height; ++v) {
      const float* l = left.ptr<float>(v);
      const float* w = warped.ptr<float>(v);
      float* out = sums.ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        const float g = w[2 * u + 1];
        out[2 * u] = g * (l[u] - w[2 * u]);
        out[2 * u + 1] = g * g;
      }
    }
    cv::boxFilter(sums, sums, CV_32F, window, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    for (int v = 0; v < height; ++v) {
      float* d = current.ptr<float>(v);
      const float* start = matched.ptr<float>(v);
      const float* sum = sums.ptr<float>(v);
      const float* high = highest.ptr<float>(v);
      const float* low = lowest.ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        const float energy = sum[2 * u + 1];
        if (high[u] - low[u] > kMaxSpreadPx || energy <= 0.0f) continue;
        d[u] = std::clamp(d[u] - sum[2 * u] / energy, start[u] - kMaxShiftPx, start[u] + kMaxShiftPx);
      }
    }
  }
}

// 65536 fixed N(0, 1) draws (seed 1): the pixel noise picks one by 16 random bits, four to a
// random word, which costs a quarter of a word and no arithmetic per value.
std::vector<float> NormalTable() {
  std::mt19937_64 rng(1);
  const internal::NormalSampler normal;
  std::vector<float> table(65536);
  for (float& value : table) value = static_cast<float>(normal(rng));
  return table;
}

}  // namespace

void StereoDepthConfig::Validate(const char* section) const {
  StereoDepthConfig copy = *this;
  params::ParamTable table;
  params::TableBuilder(&table).Section(section, &copy);
  table.CheckRanges();
  params::CheckRule(num_disparities % 16 == 0, params::Key(section, "num_disparities"), std::to_string(num_disparities),
                    "must be a multiple of 16");
  params::CheckRule(block_size_px % 2 == 1, params::Key(section, "block_size_px"), std::to_string(block_size_px),
                    "must be odd");
}

std::string LrCheckName(StereoDepthConfig::LrCheck check) {
  switch (check) {
    case StereoDepthConfig::LrCheck::kOff:
      return "off";
    case StereoDepthConfig::LrCheck::kOpenCv:
      return "opencv";
    case StereoDepthConfig::LrCheck::kTwoWay:
      return "two_way";
  }
  return "";
}

void ApplyZedConfidence(int confidence, StereoDepthConfig* config) {
  PCCBF_THROW_UNLESS(confidence >= 1 && confidence <= 100, kConfig,
                     "ZED confidence threshold must be in 1..100, got " + std::to_string(confidence));
  const int doubt = 100 - confidence;
  config->uniqueness_ratio = static_cast<int>(std::lround(15.0 * doubt / 100.0));
  config->speckle_window_px = 2 * doubt;
  config->speckle_range_px = 2;
  config->lr_check = confidence < 100 ? StereoDepthConfig::LrCheck::kOpenCv : StereoDepthConfig::LrCheck::kOff;
  config->lr_max_diff_px = confidence >= 50 ? 2 : 1;
}

void ExposeAndAddNoise(const StereoDepthConfig& config, std::uint64_t seed, std::int64_t frame_index, int camera,
                       ColorFrame* image) {
  const auto frame = static_cast<std::uint64_t>(frame_index);
  std::seed_seq seed_sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                              static_cast<std::uint32_t>(frame), static_cast<std::uint32_t>(frame >> 32),
                              static_cast<std::uint32_t>(camera)};
  std::mt19937_64 rng(seed_sequence);
  static const std::vector<float> normal = NormalTable();
  const auto gain = static_cast<float>(config.exposure);
  const auto sigma = static_cast<float>(config.image_noise_dn);
  std::uint8_t* values = image->bgr.data();
  const std::size_t size = image->bgr.size();
  // Four 16-bit table indices per random word; +0.5 and truncation round a value >= 0.
  for (std::size_t i = 0; i < size; i += 4) {
    std::uint64_t bits = rng();
    for (std::size_t j = i; j < std::min(i + 4, size); ++j, bits >>= 16) {
      const float noisy = gain * values[j] + sigma * normal[bits & 0xffff] + 0.5f;
      values[j] = static_cast<std::uint8_t>(std::clamp(noisy, 0.0f, 255.0f));
    }
  }
}

struct StereoMatcher::Impl {
  StereoDepthConfig config;
  cv::Ptr<cv::StereoSGBM> left_matcher;   // The left image as reference.
  cv::Ptr<cv::StereoSGBM> right_matcher;  // The mirrored pair: the right image as reference.
  cv::Mat left_disparity;                 // CV_16S, 1/16 px, of the padded pair.
  cv::Mat right_disparity;                // CV_16S, 1/16 px, of the padded mirrored pair.
};

StereoMatcher::StereoMatcher(const StereoDepthConfig& config) : impl_(std::make_unique<Impl>()) {
  config.Validate();
  impl_->config = config;
  const int block = config.block_size_px;
  // OpenCV's own check is off with a tolerance wider than any disparity.
  const int max_diff =
      config.lr_check == StereoDepthConfig::LrCheck::kOpenCv ? config.lr_max_diff_px : config.num_disparities;
  const auto create = [&config, block, max_diff]() {
    return cv::StereoSGBM::create(
        /*minDisparity=*/0, config.num_disparities, block, /*P1=*/8 * block * block,
        /*P2=*/32 * block * block, max_diff, /*preFilterCap=*/63, config.uniqueness_ratio, config.speckle_window_px,
        config.speckle_range_px, cv::StereoSGBM::MODE_SGBM_3WAY);
  };
  impl_->left_matcher = create();
  if (config.lr_check == StereoDepthConfig::LrCheck::kTwoWay) impl_->right_matcher = create();
}

StereoMatcher::~StereoMatcher() = default;
StereoMatcher::StereoMatcher(StereoMatcher&&) noexcept = default;
StereoMatcher& StereoMatcher::operator=(StereoMatcher&&) noexcept = default;

const StereoDepthConfig& StereoMatcher::config() const { return impl_->config; }

std::vector<float> StereoMatcher::ComputeDisparity(const ColorFrame& left, const ColorFrame& right) {
  PCCBF_DEMAND(left.width_px == right.width_px && left.height_px == right.height_px);
  PCCBF_DEMAND(left.bgr.size() == static_cast<std::size_t>(left.width_px) * left.height_px * 3);
  PCCBF_DEMAND(right.bgr.size() == left.bgr.size());
  Impl& impl = *impl_;
  const StereoDepthConfig& config = impl.config;
  const cv::Mat left_grey = Grey(left);
  const cv::Mat right_grey = Grey(right);
  // The mirrored pair runs on a second thread while this one matches the left image; the two
  // matchers share nothing, so the result does not depend on which finishes first.
  const int pad = config.num_disparities;
  const bool two_way = config.lr_check == StereoDepthConfig::LrCheck::kTwoWay;
  std::thread right_thread;
  if (two_way) {
    right_thread = std::thread([&impl, &left_grey, &right_grey, pad]() {
      cv::Mat left_mirrored;
      cv::Mat right_mirrored;
      cv::flip(left_grey, left_mirrored, 1);
      cv::flip(right_grey, right_mirrored, 1);
      impl.right_matcher->compute(PadLeft(right_mirrored, pad), PadLeft(left_mirrored, pad), impl.right_disparity);
    });
  }
  impl.left_matcher->compute(PadLeft(left_grey, pad), PadLeft(right_grey, pad), impl.left_disparity);
  const cv::Mat textured = config.min_texture_dn > 0.0
                               ? TexturedMask(left_grey, config.block_size_px, config.min_texture_dn)
                               : cv::Mat(left_grey.size(), CV_8U, cv::Scalar(255));
  if (right_thread.joinable()) right_thread.join();
  const int width = left.width_px;
  const int height = left.height_px;
  const int max_diff = config.lr_max_diff_px * cv::StereoMatcher::DISP_SCALE;
  std::vector<float> out(static_cast<std::size_t>(width) * height);
  const float none = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < height; ++v) {
    const std::int16_t* row = impl.left_disparity.ptr<std::int16_t>(v) + pad;
    const std::uint8_t* textured_row = textured.ptr<std::uint8_t>(v);
    float* out_row = out.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      const int d = row[u];
      bool valid = d > 0 && textured_row[u] != 0;
      if (valid && two_way) {
        // The right pixel this one lands on, and its disparity (column width - 1 - u_right of
        // the mirrored map).
        const int u_right = u - ((d + cv::StereoMatcher::DISP_SCALE / 2) >> cv::StereoMatcher::DISP_SHIFT);
        const int d_right = u_right >= 0 ? impl.right_disparity.ptr<std::int16_t>(v)[pad + width - 1 - u_right] : 0;
        valid = d_right > 0 && std::abs(d_right - d) <= max_diff;
      }
      out_row[u] = valid ? static_cast<float>(d) / cv::StereoMatcher::DISP_SCALE : none;
    }
  }
  if (config.subpixel_iterations > 0) {
    RefineSubpixel(left_grey, right_grey, config.block_size_px, config.subpixel_iterations, &out);
  }
  return out;
}

void StereoMatcher::ComputeDepth(const ColorFrame& left, const ColorFrame& right, double fx_px, double baseline_m,
                                 double min_range_m, double max_range_m, DepthFrame* depth) {
  std::vector<float> values = ComputeDisparity(left, right);
  const double fb = fx_px * baseline_m;
  const float too_far = std::numeric_limits<float>::infinity();
  for (float& value : values) {
    if (std::isnan(value)) continue;
    const double z = fb / value;
    value = z > max_range_m ? too_far : z < min_range_m ? -too_far : static_cast<float>(z);
  }
  depth->width_px = left.width_px;
  depth->height_px = left.height_px;
  depth->depth_m = std::move(values);
}

}  // namespace pccbf::samples
