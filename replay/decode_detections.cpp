#include "replay/decode_detections.hpp"

#include <cmath>
#include <map>

#include "replay/internal/ros_decode.hpp"
#include "replay/internal/ros_message_schema.hpp"

namespace pccbf::replay {
namespace {

using internal::WireValue;

constexpr char kDetectionArrayType[] = "vision_msgs/Detection2DArray";

// The number at the first of `paths` that exists and holds a number.
bool NumberAt(const WireValue& node, std::initializer_list<const char*> paths, double* number) {
  for (const char* path : paths) {
    const WireValue* value = node.Path(path);
    if (value != nullptr && value->kind == WireValue::Kind::kNumber) {
      *number = value->number;
      return true;
    }
  }
  return false;
}

int ClassIdOf(const WireValue& id) {
  if (id.kind == WireValue::Kind::kNumber) return static_cast<int>(id.integer);
  if (id.kind != WireValue::Kind::kString) return -1;
  if (id.text == "person") return 0;
  if (!id.text.empty() && id.text.size() < 10 &&
      id.text.find_first_not_of("0123456789") == std::string::npos) {
    return std::stoi(id.text);
  }
  return -1;
}

// Reads one detection; returns the failure text or empty.
std::string ReadDetection(const WireValue& detection, bool center_is_top_left, Detection2D* box) {
  const WireValue* bbox = detection.Field("bbox");
  if (bbox == nullptr) return "has no field bbox";
  double center_x = 0.0;
  double center_y = 0.0;
  if (!NumberAt(*bbox, {"center.x", "center.position.x"}, &center_x) ||
      !NumberAt(*bbox, {"center.y", "center.position.y"}, &center_y)) {
    return "has no field bbox.center.x/y (or bbox.center.position.x/y)";
  }
  if (!NumberAt(*bbox, {"size_x"}, &box->width_px) || !NumberAt(*bbox, {"size_y"}, &box->height_px)) {
    return "has no field bbox.size_x/size_y";
  }
  if (!(std::isfinite(center_x) && std::isfinite(center_y) && std::isfinite(box->width_px) &&
        std::isfinite(box->height_px))) {
    return "has a non-finite centre or size";
  }
  if (box->width_px < 0.0 || box->height_px < 0.0) {
    return "has a negative size " + std::to_string(box->width_px) + " x " +
           std::to_string(box->height_px) + " px";
  }
  box->x_min_px = center_is_top_left ? center_x : center_x - 0.5 * box->width_px;
  box->y_min_px = center_is_top_left ? center_y : center_y - 0.5 * box->height_px;
  box->score = 1.0;
  box->class_id = 0;
  const WireValue* results = detection.Field("results");
  if (results != nullptr && results->kind == WireValue::Kind::kArray && !results->elements.empty()) {
    const WireValue& first = results->elements.front();
    NumberAt(first, {"score", "hypothesis.score"}, &box->score);
    const WireValue* id = first.Field("id");
    if (id == nullptr) id = first.Path("hypothesis.class_id");
    if (id != nullptr) box->class_id = ClassIdOf(*id);
  }
  return "";
}

}  // namespace

struct DetectionDecoder::Cache {
  struct Entry {
    std::shared_ptr<const ConnectionType> type;  // Keeps the key's address valid.
    internal::MessageSchema schema;
    std::string error;                           // Why the definition is unusable, or empty.
  };
  std::map<const ConnectionType*, Entry> by_connection;
};

DetectionDecoder::DetectionDecoder(const DetectionDecodeOptions& options)
    : options_(options), cache_(std::make_unique<Cache>()) {}
DetectionDecoder::~DetectionDecoder() = default;
DetectionDecoder::DetectionDecoder(DetectionDecoder&&) noexcept = default;
DetectionDecoder& DetectionDecoder::operator=(DetectionDecoder&&) noexcept = default;

DecodeResult<Detections2D> DetectionDecoder::Decode(const RawMessage& message) {
  using internal::FailAt;
  PCCBF_DEMAND(message.type != nullptr);
  if (message.type->datatype != kDetectionArrayType) {
    return FailAt<Detections2D>(message, DecodeFailure::kWrongType,
                                "type " + message.type->datatype + ", expected " +
                                    kDetectionArrayType);
  }
  auto [it, inserted] = cache_->by_connection.try_emplace(message.type.get());
  Cache::Entry& entry = it->second;
  if (inserted) {
    entry.type = message.type;
    Status parsed = internal::ParseMessageSchema(kDetectionArrayType, message.type->definition,
                                                 &entry.schema);
    if (!parsed.ok()) {
      entry.error = "the stored definition does not parse: " + parsed.message();
    } else {
      const std::string md5 = internal::ComputeMd5(entry.schema);
      if (md5 != message.type->md5sum) {
        entry.error = "MD5 " + message.type->md5sum + " does not match the stored definition of " +
                      kDetectionArrayType + " (" + md5 + ")";
      }
    }
  }
  if (!entry.error.empty()) {
    const bool is_md5 = entry.error.rfind("MD5", 0) == 0;
    return FailAt<Detections2D>(message, is_md5 ? DecodeFailure::kWrongType : DecodeFailure::kInvalid,
                                entry.error);
  }
  WireValue root;
  Status read = internal::ReadWireMessage(entry.schema, message.bytes.data(), message.bytes.size(),
                                          &root);
  if (!read.ok()) return FailAt<Detections2D>(message, DecodeFailure::kMalformed, read.message());
  const WireValue* detections = root.Field("detections");
  if (detections == nullptr || detections->kind != WireValue::Kind::kArray) {
    return FailAt<Detections2D>(message, DecodeFailure::kInvalid,
                                "the stored definition has no array field detections");
  }
  Detections2D result;
  const WireValue* stamp = root.Path("header.stamp");
  result.stamp_ns = stamp != nullptr && stamp->integer != 0 ? stamp->integer : message.receive_ns;
  for (std::size_t i = 0; i < detections->elements.size(); ++i) {
    Detection2D box;
    const std::string error = ReadDetection(detections->elements[i], options_.center_is_top_left, &box);
    if (!error.empty()) {
      return FailAt<Detections2D>(message, DecodeFailure::kInvalid,
                                  "detection " + std::to_string(i) + " " + error);
    }
    result.boxes.push_back(box);
  }
  return DecodeResult<Detections2D>::Success(std::move(result));
}

}  // namespace pccbf::replay
