#pragma once

/// @file
/// FastestDet (dog-qiuqiu, COCO-80, 352x352 input) run offline through OpenCV DNN: the 2-D
/// person detector of the paper's YOLO-Fusion (§III-A; upstream-algorithms.md §9).
///
/// The network's exported graph ends in one tensor of 1 x 85 x 22 x 22 (stride 16): channel 0
/// is the objectness after its sigmoid, channels 1..4 the raw box regression, channels 5..84
/// the class probabilities after their softmax. Decoding per grid cell (gx, gy):
/// score = obj^0.6 * max_class^0.4, cx = (tanh(r0) + gx) / W, cy = (tanh(r1) + gy) / H,
/// w = sigmoid(r2), h = sigmoid(r3), all normalised to the image; then class-wise NMS.
///
/// Usage:
///   FastestDet det({.model_path = pccbf::ShippedFastestDetModel().string()});
///   Detections2D people = det.Detect(color_frame);

#include <memory>
#include <string>
#include <vector>

#include "pipeline/inputs.hpp"

namespace pccbf::pipeline {

/// Settings of the FastestDet detector. (Fields not yet in the parameter tree.)
struct FastestDetOptions {
  std::string model_path;          ///< The ONNX file; must exist.
  int input_size_px = 352;         ///< Square network input side; the image is resized (no letterbox).
  double score_threshold = 0.65;   ///< Keep a cell if obj^0.6 * cls^0.4 > this; in (0, 1).
  double nms_iou_threshold = 0.45; ///< Class-wise NMS IoU; in (0, 1].
  bool person_only = true;         ///< Keep only COCO class 0 ("person").
};

/// Decodes a FastestDet output tensor of `num_channels` x `grid_h` x `grid_w` floats (NCHW
/// with N = 1; num_channels = 5 + number of classes) into detections in pixels of an image of
/// `image_width_px` x `image_height_px`, before NMS. Boxes are clipped to the image.
/// `class_filter` < 0 keeps every class, otherwise only that class id.
std::vector<Detection2D> DecodeFastestDetOutput(const float* output, int num_channels, int grid_h,
                                                int grid_w, int image_width_px,
                                                int image_height_px, double score_threshold,
                                                int class_filter);

/// Intersection over union of two 2-D boxes; 0 when either has no area.
double Iou2D(const Detection2D& a, const Detection2D& b);

/// Class-wise non-maximum suppression: within one class, a box is dropped when its IoU with a
/// higher-scoring kept box exceeds `iou_threshold`. Returns the kept boxes by falling score.
std::vector<Detection2D> NonMaximumSuppression(std::vector<Detection2D> boxes,
                                               double iou_threshold);

/// The network, loaded once. Move-only; Detect() is const but not thread-safe (OpenCV's Net
/// keeps per-call buffers), so give each thread its own detector.
class FastestDet {
 public:
  /// Loads the model. @throws pccbf::Error (kInput) naming the path when the file is missing
  /// or OpenCV cannot read it; (kConfig) when a threshold is outside its range, or when the
  /// model does not take an input of input_size_px (one trial pass over a blank input).
  explicit FastestDet(const FastestDetOptions& options);
  ~FastestDet();
  FastestDet(FastestDet&&) noexcept;
  FastestDet& operator=(FastestDet&&) noexcept;

  /// Detects in one 8-bit BGR image; the result carries the frame's stamp. An empty frame
  /// gives no boxes. @throws pccbf::Error (kInput) if bgr has the wrong size.
  Detections2D Detect(const ColorFrame& frame) const;

  /// Same, on a raw BGR buffer of width_px * height_px * 3 bytes (not owned, read only).
  std::vector<Detection2D> DetectBgr(const std::uint8_t* bgr, int width_px, int height_px) const;

  const FastestDetOptions& options() const { return options_; }

 private:
  struct Impl;
  FastestDetOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pccbf::pipeline
