#pragma once

// A generic reader for ROS 1 messages whose C++ type is not available (vision_msgs is not
// packaged in Debian): it parses the full message definition text that a bag stores with each
// connection (the root type, then "MSG: pkg/Type" sections separated by lines of '='), and walks
// the serialized bytes with it, checking every length against the bytes that remain.
//
// The same walker checks the layout of messages that are then deserialized with the compiled
// ROS types, so a corrupt length field is reported instead of making roscpp allocate gigabytes.
//
// ROS 1 wire format: little-endian; bool/int8/uint8 1 byte ... float64 8 bytes; string =
// uint32 length + bytes; time = uint32 sec + uint32 nsec; duration = int32 sec + int32 nsec;
// T[] = uint32 count + elements; T[N] = N elements; nested messages are their fields in order.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/status.hpp"

namespace pccbf::replay::internal {

/// The wire type of a field (or of one element of an array field).
enum class WireType {
  kBool, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kInt64, kUint64,
  kFloat32, kFloat64, kString, kTime, kDuration, kMessage,
};

struct FieldSpec {
  std::string name;
  std::string declared_type;  // The type as written ("float64[36]", "Header"), for the MD5.
  WireType type = WireType::kUint8;
  std::string message_type;   // Full name ("geometry_msgs/Pose2D") when type is kMessage.
  bool is_array = false;
  int fixed_length = -1;      // Element count of T[N]; -1 for a variable-length T[].
};

struct MessageSpec {
  std::string full_name;
  std::vector<FieldSpec> fields;  // In wire order; constants are left out.
  std::vector<std::string> constants;  // "type NAME=value" per constant, for the MD5.
};

/// All message types of one stored definition, by full name.
class MessageSchema {
 public:
  const std::string& root_type() const { return root_type_; }
  const MessageSpec& root() const { return specs_.at(root_type_); }
  /// The spec of `full_name`, or nullptr.
  const MessageSpec* Find(const std::string& full_name) const;

 private:
  friend Status ParseMessageSchema(const std::string&, const std::string&, MessageSchema*);
  std::string root_type_;
  std::map<std::string, MessageSpec> specs_;
};

/// Parses `definition` (as stored in a bag connection) whose first section is `root_type`.
/// A std_msgs/Header referenced but not defined in the text gets its standard definition.
/// Returns kCorrupt with a message naming the line or type at fault.
Status ParseMessageSchema(const std::string& root_type, const std::string& definition,
                          MessageSchema* schema);

/// The MD5 of the schema's root type as ROS 1 (genmsg) computes it: the MD5 of the text with
/// one line per constant ("type NAME=value") and per field ("type name" for built-in types,
/// "<MD5 of the type> name" for message types), which a bag stores with every connection.
std::string ComputeMd5(const MessageSchema& schema);

/// The MD5 of `text` as 32 lowercase hex digits, as genmsg writes it.
std::string Md5Hex(const std::string& text);

/// One decoded value of the generic walker.
struct WireValue {
  enum class Kind { kNumber, kString, kBytes, kArray, kMessage };
  Kind kind = Kind::kNumber;
  double number = 0.0;          // Numbers; time and duration in seconds.
  std::int64_t integer = 0;     // Integers and bools exactly; time and duration in nanoseconds.
  std::string text;             // kString, and kBytes: the raw bytes of a uint8/int8/bool array.
  std::vector<WireValue> elements;                        // kArray.
  std::vector<std::pair<std::string, WireValue>> fields;  // kMessage, in wire order.

  /// The field called `name` of a message value, or nullptr (also for non-messages).
  const WireValue* Field(const std::string& name) const;
  /// Follows a dotted path of field names ("bbox.center.x"), or nullptr where one is missing.
  const WireValue* Path(const std::string& dotted) const;
};

/// Walks `size` bytes as one message of the schema's root type. With `value` non-null the
/// decoded tree is stored there; with nullptr the bytes are only checked. Fails (kCorrupt)
/// when the bytes end early, a count cannot fit in what remains, or bytes are left over.
Status ReadWireMessage(const MessageSchema& schema, const std::uint8_t* data, std::size_t size,
                       WireValue* value);

}  // namespace pccbf::replay::internal
