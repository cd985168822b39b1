#pragma once

/// @file
/// Recorded 2-D person detections (`vision_msgs/Detection2DArray`, upstream topic
/// `/yolo_detector/detected_bounding_boxes`) into Detections2D.
///
/// vision_msgs is not packaged in Debian, so the message is read with the definition stored in
/// the bag, and fields are looked up by name. This covers the layouts found in ROS 1 bags:
/// - vision_msgs 0.x/1.x: Detection2D { Header header; ObjectHypothesisWithPose[] results;
///   BoundingBox2D bbox; sensor_msgs/Image source_img }, ObjectHypothesisWithPose { int64 id;
///   float64 score; PoseWithCovariance pose }, BoundingBox2D { geometry_msgs/Pose2D center;
///   float64 size_x; float64 size_y };
/// - newer layouts: results[i].hypothesis { string class_id; float64 score }, and
///   bbox.center { Point2D position; float64 theta }.
///
/// Per detection: the box from bbox.center.x/y (or center.position.x/y) and size_x/size_y in
/// colour-image pixels; score = results[0].score (1 when there are no results, as upstream
/// publishes); class_id = results[0].id, or for a string id: "person" -> 0, a decimal number ->
/// that number, anything else -> -1; 0 when there are no results. The stamp is the array's
/// header stamp, or the receive time when that is zero.
///
/// Failures ("<topic> at <receive time> s: <what>"): a datatype other than
/// vision_msgs/Detection2DArray, an MD5 that does not match the stored definition, a
/// definition that does not parse or lacks the fields above, bytes that do not hold the
/// definition, a non-finite centre or size, a negative size.

#include <memory>

#include "pipeline/inputs.hpp"
#include "replay/decode_result.hpp"
#include "replay/raw_message.hpp"

namespace pccbf::replay {

/// How the recorded boxes are to be read.
struct DetectionDecodeOptions {
  /// False: bbox.center is the box centre (the vision_msgs meaning). True: it holds the box's
  /// top-left corner, as the upstream YOLO node publishes (upstream-algorithms.md §1.3; the
  /// `upstream` profile).
  bool center_is_top_left = false;
};

/// Decodes Detection2DArray messages, parsing each connection's stored definition once.
/// Move-only; not thread-safe.
class DetectionDecoder {
 public:
  explicit DetectionDecoder(const DetectionDecodeOptions& options = DetectionDecodeOptions{});
  ~DetectionDecoder();
  DetectionDecoder(DetectionDecoder&&) noexcept;
  DetectionDecoder& operator=(DetectionDecoder&&) noexcept;
  DetectionDecoder(const DetectionDecoder&) = delete;
  DetectionDecoder& operator=(const DetectionDecoder&) = delete;

  /// Decodes one message (see the file comment for the rules and failures).
  DecodeResult<Detections2D> Decode(const RawMessage& message);

 private:
  struct Cache;
  DetectionDecodeOptions options_;
  std::unique_ptr<Cache> cache_;
};

}  // namespace pccbf::replay
