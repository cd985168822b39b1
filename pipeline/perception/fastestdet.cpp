#include "pipeline/perception/fastestdet.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>

#include "common/error.hpp"

namespace pccbf::pipeline {
namespace {

double Sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

}  // namespace

std::vector<Detection2D> DecodeFastestDetOutput(const float* output, int num_channels, int grid_h,
                                                int grid_w, int image_width_px,
                                                int image_height_px, double score_threshold,
                                                int class_filter) {
  PCCBF_DEMAND(num_channels > 5 && grid_h > 0 && grid_w > 0);
  const std::size_t plane = static_cast<std::size_t>(grid_h) * grid_w;
  const auto at = [&](int channel, int gy, int gx) {
    return static_cast<double>(output[channel * plane + static_cast<std::size_t>(gy) * grid_w + gx]);
  };
  std::vector<Detection2D> boxes;
  for (int gy = 0; gy < grid_h; ++gy) {
    for (int gx = 0; gx < grid_w; ++gx) {
      int best_class = 0;
      double best_prob = at(5, gy, gx);
      for (int c = 1; c < num_channels - 5; ++c) {
        const double p = at(5 + c, gy, gx);
        if (p > best_prob) {
          best_prob = p;
          best_class = c;
        }
      }
      if (class_filter >= 0 && best_class != class_filter) continue;
      const double obj = at(0, gy, gx);
      const double score = std::pow(std::max(obj, 0.0), 0.6) * std::pow(std::max(best_prob, 0.0), 0.4);
      if (!(score > score_threshold)) continue;
      const double cx = (std::tanh(at(1, gy, gx)) + gx) / grid_w;
      const double cy = (std::tanh(at(2, gy, gx)) + gy) / grid_h;
      const double w = Sigmoid(at(3, gy, gx));
      const double h = Sigmoid(at(4, gy, gx));
      const double x0 = std::clamp((cx - 0.5 * w) * image_width_px, 0.0, double(image_width_px));
      const double y0 = std::clamp((cy - 0.5 * h) * image_height_px, 0.0, double(image_height_px));
      const double x1 = std::clamp((cx + 0.5 * w) * image_width_px, 0.0, double(image_width_px));
      const double y1 = std::clamp((cy + 0.5 * h) * image_height_px, 0.0, double(image_height_px));
      Detection2D d;
      d.x_min_px = x0;
      d.y_min_px = y0;
      d.width_px = x1 - x0;
      d.height_px = y1 - y0;
      d.score = score;
      d.class_id = best_class;
      boxes.push_back(d);
    }
  }
  return boxes;
}

double Iou2D(const Detection2D& a, const Detection2D& b) {
  const double ix = std::min(a.x_min_px + a.width_px, b.x_min_px + b.width_px) -
                    std::max(a.x_min_px, b.x_min_px);
  const double iy = std::min(a.y_min_px + a.height_px, b.y_min_px + b.height_px) -
                    std::max(a.y_min_px, b.y_min_px);
  if (ix <= 0.0 || iy <= 0.0) return 0.0;
  const double inter = ix * iy;
  const double uni = a.width_px * a.height_px + b.width_px * b.height_px - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

std::vector<Detection2D> NonMaximumSuppression(std::vector<Detection2D> boxes,
                                               double iou_threshold) {
  std::stable_sort(boxes.begin(), boxes.end(),
                   [](const Detection2D& a, const Detection2D& b) { return a.score > b.score; });
  std::vector<Detection2D> kept;
  for (const Detection2D& box : boxes) {
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](const Detection2D& k) {
      return k.class_id == box.class_id && Iou2D(k, box) > iou_threshold;
    });
    if (!suppressed) kept.push_back(box);
  }
  return kept;
}

struct FastestDet::Impl {
  mutable cv::dnn::Net net;
};

FastestDet::FastestDet(const FastestDetOptions& options) : options_(options) {
  PCCBF_THROW_UNLESS(options.score_threshold > 0.0 && options.score_threshold < 1.0, kConfig,
                     "detector.score_threshold: expected a value in (0, 1), got " +
                         std::to_string(options.score_threshold));
  PCCBF_THROW_UNLESS(options.nms_iou_threshold > 0.0 && options.nms_iou_threshold <= 1.0, kConfig,
                     "detector.nms_iou: expected a value in (0, 1], got " +
                         std::to_string(options.nms_iou_threshold));
  PCCBF_THROW_UNLESS(options.input_size_px >= 32 && options.input_size_px % 16 == 0, kConfig,
                     "detector.model_input_px: expected a multiple of 16 of at least 32, got " +
                         std::to_string(options.input_size_px));
  std::error_code ec;
  PCCBF_THROW_UNLESS(std::filesystem::is_regular_file(options.model_path, ec), kInput,
                     "FastestDet model '" + options.model_path + "': no such file");
  impl_ = std::make_unique<Impl>();
  try {
    impl_->net = cv::dnn::readNetFromONNX(options.model_path);
  } catch (const cv::Exception&) {
    ThrowInputError("FastestDet model '" + options.model_path +
                    "': OpenCV DNN cannot read it as ONNX");
  }
  PCCBF_THROW_UNLESS(!impl_->net.empty(), kInput,
                     "FastestDet model '" + options.model_path + "': the network is empty");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // A model exported for one input size fails deep inside OpenCV on another: try it here,
  // once, so that the error names the key instead of a reshape layer.
  const int side = options.input_size_px;
  const cv::utils::logging::LogLevel log_level =
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // Its layer dump.
  bool fits = true;
  try {
    impl_->net.setInput(cv::Mat(std::vector<int>{1, 3, side, side}, CV_32F, cv::Scalar(0.0f)));
    impl_->net.forward();
  } catch (const cv::Exception&) {
    fits = false;
  }
  cv::utils::logging::setLogLevel(log_level);
  if (!fits) {
    ThrowConfigError("detector.model_input_px: FastestDet model '" + options.model_path + "' does not take a " +
                     std::to_string(side) + " x " + std::to_string(side) +
                     " input (the model shipped in models/ takes 352)");
  }
}

FastestDet::~FastestDet() = default;
FastestDet::FastestDet(FastestDet&&) noexcept = default;
FastestDet& FastestDet::operator=(FastestDet&&) noexcept = default;

std::vector<Detection2D> FastestDet::DetectBgr(const std::uint8_t* bgr, int width_px,
                                               int height_px) const {
  if (width_px <= 0 || height_px <= 0) return {};
  const cv::Mat image(height_px, width_px, CV_8UC3, const_cast<std::uint8_t*>(bgr));
  const int side = options_.input_size_px;
  // BGR as is, bilinear resize to side x side, /255, no mean: the upstream preprocessing.
  const cv::Mat blob = cv::dnn::blobFromImage(image, 1.0 / 255.0, cv::Size(side, side),
                                              cv::Scalar(), /*swapRB=*/false, /*crop=*/false);
  impl_->net.setInput(blob);
  const cv::Mat out = impl_->net.forward();
  PCCBF_THROW_UNLESS(out.dims == 4 && out.size[0] == 1 && out.size[1] > 5, kInput,
                     "FastestDet model '" + options_.model_path +
                         "': expected one 1 x (5 + classes) x H x W output tensor");
  const auto boxes = DecodeFastestDetOutput(out.ptr<float>(), out.size[1], out.size[2],
                                            out.size[3], width_px, height_px,
                                            options_.score_threshold,
                                            options_.person_only ? 0 : -1);
  return NonMaximumSuppression(boxes, options_.nms_iou_threshold);
}

Detections2D FastestDet::Detect(const ColorFrame& frame) const {
  Detections2D result;
  result.stamp_ns = frame.stamp_ns;
  if (frame.width_px <= 0 || frame.height_px <= 0) return result;
  PCCBF_THROW_UNLESS(frame.bgr.size() == static_cast<std::size_t>(frame.width_px) *
                                             frame.height_px * 3,
                     kInput,
                     "colour frame '" + frame.frame_id + "': expected " +
                         std::to_string(frame.width_px) + "x" + std::to_string(frame.height_px) +
                         "x3 bytes, got " + std::to_string(frame.bgr.size()));
  result.boxes = DetectBgr(frame.bgr.data(), frame.width_px, frame.height_px);
  return result;
}

}  // namespace pccbf::pipeline
