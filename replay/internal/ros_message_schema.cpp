#include "replay/internal/ros_message_schema.hpp"

#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include <boost/uuid/detail/md5.hpp>

#include "replay/internal/image_checks.hpp"

namespace pccbf::replay::internal {
namespace {

constexpr int kMaxNesting = 32;

struct PrimitiveName {
  const char* name;
  WireType type;
};

// ROS 1 aliases: byte is int8 and char is uint8 (both deprecated but still found in bags).
constexpr PrimitiveName kPrimitives[] = {
    {"bool", WireType::kBool},       {"int8", WireType::kInt8},       {"byte", WireType::kInt8},
    {"uint8", WireType::kUint8},     {"char", WireType::kUint8},      {"int16", WireType::kInt16},
    {"uint16", WireType::kUint16},   {"int32", WireType::kInt32},     {"uint32", WireType::kUint32},
    {"int64", WireType::kInt64},     {"uint64", WireType::kUint64},   {"float32", WireType::kFloat32},
    {"float64", WireType::kFloat64}, {"string", WireType::kString},   {"time", WireType::kTime},
    {"duration", WireType::kDuration},
};

bool LookUpPrimitive(const std::string& name, WireType* type) {
  for (const PrimitiveName& primitive : kPrimitives) {
    if (name == primitive.name) {
      *type = primitive.type;
      return true;
    }
  }
  return false;
}


std::string PackageOf(const std::string& full_name) {
  const auto slash = full_name.find('/');
  return slash == std::string::npos ? "" : full_name.substr(0, slash);
}

Status Corrupt(const std::string& message) { return Status(StatusCode::kCorrupt, message); }

// Parses one field line ("float64[36] covariance", "Header header") of a section of `package`.
// Sets *is_field to false for lines that hold no field: blank, comment, constant.
// A constant ("uint8 PERSON=0") is not on the wire; its canonical text goes to *constant.
Status ParseFieldLine(const std::string& raw_line, const std::string& package, FieldSpec* field,
                      bool* is_field, std::string* constant) {
  *is_field = false;
  const auto hash = raw_line.find('#');
  const auto equals = raw_line.find('=');
  if (equals != std::string::npos && (hash == std::string::npos || equals < hash)) {
    std::istringstream tokens(raw_line.substr(0, equals));
    std::string type;
    std::string name;
    tokens >> type >> name;
    // A string constant's value is everything after '='; other values end at a comment.
    const std::string value =
        type == "string" ? raw_line.substr(equals + 1)
                         : raw_line.substr(equals + 1, hash == std::string::npos
                                                           ? std::string::npos
                                                           : hash - equals - 1);
    *constant = type + " " + name + "=" + internal::TrimBlanks(value);
    return Status::Ok();
  }
  const std::string line = internal::TrimBlanks(raw_line.substr(0, hash));
  if (line.empty()) return Status::Ok();
  std::istringstream tokens(line);
  std::string type_token;
  std::string name;
  std::string extra;
  tokens >> type_token >> name;
  if (name.empty() || (tokens >> extra)) {
    return Corrupt("cannot read the definition line '" + line + "'");
  }
  field->name = name;
  field->declared_type = type_token;
  std::string base = type_token;
  const auto bracket = type_token.find('[');
  if (bracket != std::string::npos) {
    if (type_token.back() != ']') return Corrupt("bad array type '" + type_token + "'");
    base = type_token.substr(0, bracket);
    const std::string length = type_token.substr(bracket + 1, type_token.size() - bracket - 2);
    field->is_array = true;
    field->fixed_length = -1;
    if (!length.empty()) {
      if (length.find_first_not_of("0123456789") != std::string::npos || length.size() > 9) {
        return Corrupt("bad array length in '" + type_token + "'");
      }
      field->fixed_length = std::stoi(length);
    }
  }
  if (LookUpPrimitive(base, &field->type)) {
    *is_field = true;
    return Status::Ok();
  }
  field->type = WireType::kMessage;
  if (base == "Header") {
    field->message_type = "std_msgs/Header";
  } else if (base.find('/') != std::string::npos) {
    field->message_type = base;
  } else {
    field->message_type = package + "/" + base;
  }
  *is_field = true;
  return Status::Ok();
}

Status ParseSection(const std::string& full_name, const std::vector<std::string>& lines,
                    std::map<std::string, MessageSpec>* specs) {
  MessageSpec spec;
  spec.full_name = full_name;
  const std::string package = PackageOf(full_name);
  for (const std::string& line : lines) {
    FieldSpec field;
    bool is_field = false;
    std::string constant;
    Status status = ParseFieldLine(line, package, &field, &is_field, &constant);
    if (!status.ok()) return Corrupt(full_name + ": " + status.message());
    if (is_field) spec.fields.push_back(std::move(field));
    if (!constant.empty()) spec.constants.push_back(std::move(constant));
  }
  (*specs)[full_name] = std::move(spec);
  return Status::Ok();
}

bool IsSeparator(const std::string& line) {
  const std::string trimmed = internal::TrimBlanks(line);
  return trimmed.size() >= 3 && trimmed.find_first_not_of('=') == std::string::npos;
}

// The smallest number of bytes one element of `field` takes on the wire.
std::size_t MinWireSize(WireType type) {
  switch (type) {
    case WireType::kBool: case WireType::kInt8: case WireType::kUint8: return 1;
    case WireType::kInt16: case WireType::kUint16: return 2;
    case WireType::kInt32: case WireType::kUint32: case WireType::kFloat32:
    case WireType::kString: return 4;
    case WireType::kInt64: case WireType::kUint64: case WireType::kFloat64:
    case WireType::kTime: case WireType::kDuration: return 8;
    case WireType::kMessage: return 0;
  }
  return 0;
}

std::size_t ScalarSize(WireType type) { return MinWireSize(type); }

class WireReader {
 public:
  WireReader(const MessageSchema& schema, const std::uint8_t* data, std::size_t size)
      : schema_(schema), data_(data), size_(size) {}

  std::size_t remaining() const { return size_ - offset_; }

  Status ReadMessage(const MessageSpec& spec, int depth, WireValue* out) {
    if (depth > kMaxNesting) return Corrupt("message types nest deeper than 32 levels");
    if (out != nullptr) out->kind = WireValue::Kind::kMessage;
    for (const FieldSpec& field : spec.fields) {
      WireValue* slot = nullptr;
      if (out != nullptr) {
        out->fields.emplace_back(field.name, WireValue{});
        slot = &out->fields.back().second;
      }
      Status status = field.is_array ? ReadArray(field, depth, slot) : ReadOne(field, depth, slot);
      if (!status.ok()) return status;
    }
    return Status::Ok();
  }

 private:
  Status Overrun(const std::string& what) const {
    return Corrupt("the message ends inside " + what + " (at byte " + std::to_string(offset_) +
                   " of " + std::to_string(size_) + ")");
  }

  Status Take(std::size_t count, const std::string& what, const std::uint8_t** bytes) {
    if (count > remaining()) return Overrun(what);
    *bytes = data_ + offset_;
    offset_ += count;
    return Status::Ok();
  }

  Status ReadUint32(const std::string& what, std::uint32_t* value) {
    const std::uint8_t* bytes = nullptr;
    Status status = Take(4, what, &bytes);
    if (!status.ok()) return status;
    *value = static_cast<std::uint32_t>(bytes[0]) | (static_cast<std::uint32_t>(bytes[1]) << 8) |
             (static_cast<std::uint32_t>(bytes[2]) << 16) |
             (static_cast<std::uint32_t>(bytes[3]) << 24);
    return Status::Ok();
  }

  const MessageSpec* SpecOf(const FieldSpec& field) const {
    return schema_.Find(field.message_type);
  }

  // The fewest bytes one element of `field` can take: fixed arrays count in full, variable ones
  // as their length prefix only. Each message type's is computed once (a type referred to from
  // many places would otherwise cost the number of paths to it); a type that contains itself
  // counts as 0 where it recurs. Saturates rather than overflows.
  std::size_t MinElementSize(const FieldSpec& field) {
    if (field.type != WireType::kMessage) return MinWireSize(field.type);
    const MessageSpec* spec = SpecOf(field);
    if (spec == nullptr) return 0;
    const auto [known, added] = min_sizes_.emplace(spec, 0);
    if (!added) return known->second;
    // Sizes past this are impossible anyway; capping them keeps the sums from overflowing.
    constexpr std::size_t kHuge = std::numeric_limits<std::size_t>::max() / 4;
    std::size_t total = 0;
    for (const FieldSpec& inner : spec->fields) {
      std::size_t part = 4;  // A variable array: its length prefix.
      if (!inner.is_array || inner.fixed_length >= 0) {
        const std::size_t count = inner.is_array ? static_cast<std::size_t>(inner.fixed_length) : 1;
        const std::size_t each = MinElementSize(inner);
        part = each != 0 && count > kHuge / each ? kHuge : count * each;
      }
      total = std::min(total + part, kHuge);
    }
    return min_sizes_[spec] = total;
  }

  // Counts one value walked; fails once the walk has visited more values than the bytes could
  // hold, counting generously for the message nodes of nested types. Values of no size (empty
  // messages, in fixed arrays of any length) could otherwise make a few bytes take hours.
  Status Visit() {
    if (++visits_ <= 64 * size_ + 4096) return Status::Ok();
    return Corrupt("the definition makes " + std::to_string(size_) + " bytes hold more than " +
                   std::to_string(64 * size_ + 4096) + " values");
  }

  Status ReadArray(const FieldSpec& field, int depth, WireValue* out) {
    std::uint32_t count = static_cast<std::uint32_t>(field.fixed_length);
    if (field.fixed_length < 0) {
      Status status = ReadUint32("the length of " + field.name, &count);
      if (!status.ok()) return status;
    }
    const std::size_t min_size = MinElementSize(field);
    const bool impossible = min_size == 0 ? count > (1u << 20) : count > remaining() / min_size;
    if (impossible) {
      return Corrupt("array " + field.name + " claims " + std::to_string(count) +
                     " elements but only " + std::to_string(remaining()) + " bytes remain");
    }
    const bool is_byte_blob = field.type == WireType::kUint8 || field.type == WireType::kInt8 ||
                              field.type == WireType::kBool;
    if (is_byte_blob) {
      const std::uint8_t* bytes = nullptr;
      Status status = Take(count, field.name, &bytes);
      if (!status.ok()) return status;
      if (out != nullptr) {
        out->kind = WireValue::Kind::kBytes;
        out->text.assign(reinterpret_cast<const char*>(bytes), count);
      }
      return Status::Ok();
    }
    if (out != nullptr) out->kind = WireValue::Kind::kArray;
    for (std::uint32_t i = 0; i < count; ++i) {
      WireValue* slot = nullptr;
      if (out != nullptr) {
        out->elements.emplace_back();
        slot = &out->elements.back();
      }
      Status status = ReadOne(field, depth, slot);
      if (!status.ok()) return status;
    }
    return Status::Ok();
  }

  Status ReadOne(const FieldSpec& field, int depth, WireValue* out) {
    Status visited = Visit();
    if (!visited.ok()) return visited;
    if (field.type == WireType::kMessage) {
      const MessageSpec* spec = SpecOf(field);
      if (spec == nullptr) return Corrupt("type " + field.message_type + " is not defined");
      return ReadMessage(*spec, depth + 1, out);
    }
    if (field.type == WireType::kString) {
      std::uint32_t length = 0;
      Status status = ReadUint32("the length of " + field.name, &length);
      if (!status.ok()) return status;
      const std::uint8_t* bytes = nullptr;
      status = Take(length, "string " + field.name, &bytes);
      if (!status.ok()) return status;
      if (out != nullptr) {
        out->kind = WireValue::Kind::kString;
        out->text.assign(reinterpret_cast<const char*>(bytes), length);
      }
      return Status::Ok();
    }
    const std::uint8_t* bytes = nullptr;
    Status status = Take(ScalarSize(field.type), field.name, &bytes);
    if (!status.ok() || out == nullptr) return status;
    out->kind = WireValue::Kind::kNumber;
    DecodeScalar(field.type, bytes, out);
    return Status::Ok();
  }

  // Reads a little-endian scalar; the host is little-endian (x86-64, aarch64), as roscpp assumes.
  template <typename T>
  static T Load(const std::uint8_t* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }

  static void SetInteger(std::int64_t value, WireValue* out) {
    out->integer = value;
    out->number = static_cast<double>(value);
  }

  // time (unsigned) and duration (signed): seconds and nanoseconds.
  template <typename Part>
  static void SetStamp(Part sec, Part nsec, WireValue* out) {
    out->integer = static_cast<std::int64_t>(sec) * 1000000000 + static_cast<std::int64_t>(nsec);
    out->number = static_cast<double>(out->integer) * 1e-9;
  }

  static void DecodeScalar(WireType type, const std::uint8_t* bytes, WireValue* out) {
    switch (type) {
      case WireType::kBool: case WireType::kUint8: SetInteger(bytes[0], out); break;
      case WireType::kInt8: SetInteger(Load<std::int8_t>(bytes), out); break;
      case WireType::kInt16: SetInteger(Load<std::int16_t>(bytes), out); break;
      case WireType::kUint16: SetInteger(Load<std::uint16_t>(bytes), out); break;
      case WireType::kInt32: SetInteger(Load<std::int32_t>(bytes), out); break;
      case WireType::kUint32: SetInteger(Load<std::uint32_t>(bytes), out); break;
      case WireType::kInt64: SetInteger(Load<std::int64_t>(bytes), out); break;
      case WireType::kUint64: {
        const auto value = Load<std::uint64_t>(bytes);
        out->integer = static_cast<std::int64_t>(value);
        out->number = static_cast<double>(value);
        break;
      }
      case WireType::kFloat32: out->number = Load<float>(bytes); break;
      case WireType::kFloat64: out->number = Load<double>(bytes); break;
      case WireType::kTime: SetStamp(Load<std::uint32_t>(bytes), Load<std::uint32_t>(bytes + 4), out); break;
      case WireType::kDuration: SetStamp(Load<std::int32_t>(bytes), Load<std::int32_t>(bytes + 4), out); break;
      case WireType::kString: case WireType::kMessage: break;
    }
  }

  const MessageSchema& schema_;
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
  std::size_t visits_ = 0;                                   // Values walked so far.
  std::map<const MessageSpec*, std::size_t> min_sizes_;  // MinElementSize per message type.
};

}  // namespace

const MessageSpec* MessageSchema::Find(const std::string& full_name) const {
  const auto it = specs_.find(full_name);
  return it == specs_.end() ? nullptr : &it->second;
}

Status ParseMessageSchema(const std::string& root_type, const std::string& definition,
                          MessageSchema* schema) {
  if (root_type.find('/') == std::string::npos) {
    return Corrupt("type name '" + root_type + "' has no package");
  }
  std::map<std::string, MessageSpec> specs;
  std::string section_type = root_type;
  std::vector<std::string> lines;
  std::istringstream text(definition);
  std::string line;
  bool expect_name = false;
  while (std::getline(text, line)) {
    if (IsSeparator(line)) {
      Status status = ParseSection(section_type, lines, &specs);
      if (!status.ok()) return status;
      lines.clear();
      expect_name = true;
      continue;
    }
    if (expect_name) {
      const std::string trimmed = internal::TrimBlanks(line);
      if (trimmed.empty()) continue;
      if (trimmed.rfind("MSG:", 0) != 0) {
        return Corrupt("expected 'MSG: pkg/Type' after a separator, found '" + trimmed + "'");
      }
      section_type = internal::TrimBlanks(trimmed.substr(4));
      if (section_type == "Header") section_type = "std_msgs/Header";
      expect_name = false;
      continue;
    }
    lines.push_back(line);
  }
  if (expect_name) return Corrupt("the definition ends after a separator");
  Status status = ParseSection(section_type, lines, &specs);
  if (!status.ok()) return status;
  if (specs.count("std_msgs/Header") == 0) {
    status = ParseSection("std_msgs/Header", {"uint32 seq", "time stamp", "string frame_id"},
                          &specs);
    if (!status.ok()) return status;
  }
  for (const auto& [name, spec] : specs) {
    for (const FieldSpec& field : spec.fields) {
      if (field.type == WireType::kMessage && specs.count(field.message_type) == 0) {
        return Corrupt(name + "." + field.name + " has type " + field.message_type +
                       ", which the definition does not define");
      }
    }
  }
  schema->root_type_ = root_type;
  schema->specs_ = std::move(specs);
  return Status::Ok();
}

const WireValue* WireValue::Field(const std::string& name) const {
  if (kind != Kind::kMessage) return nullptr;
  for (const auto& [field_name, value] : fields) {
    if (field_name == name) return &value;
  }
  return nullptr;
}

const WireValue* WireValue::Path(const std::string& dotted) const {
  const WireValue* node = this;
  std::size_t begin = 0;
  while (node != nullptr && begin <= dotted.size()) {
    const auto dot = dotted.find('.', begin);
    const std::string name =
        dotted.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    node = node->Field(name);
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return node;
}

namespace {

// The MD5 of `spec`, each nested type's computed once into `memo`: a definition that refers to
// one type from many places (found by fuzzing: 1.6 KB of definition took 6 s) costs its size,
// not the number of paths through it. A type met again while its own MD5 is being computed (a
// definition that contains itself) or deeper than kMaxNesting counts as "".
std::string Md5Of(const MessageSchema& schema, const MessageSpec& spec, int depth,
                  std::map<const MessageSpec*, std::string>* memo) {
  if (depth > kMaxNesting) return "";
  const auto [known, added] = memo->emplace(&spec, std::string());
  if (!added) return known->second;
  std::string text;
  for (const std::string& constant : spec.constants) text += constant + "\n";
  for (const FieldSpec& field : spec.fields) {
    if (field.type == WireType::kMessage) {
      const MessageSpec* inner = schema.Find(field.message_type);
      text += (inner == nullptr ? std::string() : Md5Of(schema, *inner, depth + 1, memo)) + " " + field.name + "\n";
    } else {
      text += field.declared_type + " " + field.name + "\n";
    }
  }
  return (*memo)[&spec] = Md5Hex(internal::TrimBlanks(text.substr(0, text.empty() ? 0 : text.size() - 1)));
}

}  // namespace

std::string Md5Hex(const std::string& text) {
  boost::uuids::detail::md5 hash;
  hash.process_bytes(text.data(), text.size());
  boost::uuids::detail::md5::digest_type digest;
  hash.get_digest(digest);
  // Boost 1.74 returns the digest as four words whose bytes, taken from the most significant,
  // are the MD5 bytes in order.
  char hex[33];
  for (int word = 0; word < 4; ++word) {
    std::snprintf(hex + 8 * word, 9, "%08x", digest[word]);
  }
  return std::string(hex, 32);
}

std::string ComputeMd5(const MessageSchema& schema) {
  std::map<const MessageSpec*, std::string> memo;
  return Md5Of(schema, schema.root(), 0, &memo);
}

Status ReadWireMessage(const MessageSchema& schema, const std::uint8_t* data, std::size_t size,
                       WireValue* value) {
  WireReader reader(schema, data, size);
  Status status = reader.ReadMessage(schema.root(), 0, value);
  if (!status.ok()) return status;
  if (reader.remaining() != 0) {
    return Corrupt(std::to_string(reader.remaining()) + " bytes are left over after the " +
                   schema.root_type() + " message");
  }
  return Status::Ok();
}

}  // namespace pccbf::replay::internal
