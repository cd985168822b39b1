#pragma once

// Helpers for the decoder tests: write messages into a real lz4 bag with the rosbag C++ API,
// read them back as RawMessages through rosbag::View (as the bag reader does), and write
// messages of any datatype, MD5 and definition from hand-built bytes.

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <ros/serialization.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "replay/raw_message.hpp"

namespace pccbf::testing {

// A message whose datatype, MD5, definition and serialized bytes are chosen at run time: a
// type the system does not package (vision_msgs), a declared type that does not match its
// bytes, or bytes cut short.
struct HandMadeMessage {
  std::string datatype;
  std::string md5sum;
  std::string definition;
  std::vector<std::uint8_t> bytes;
};

// Little-endian ROS 1 wire encoding by hand.
class WireWriter {
 public:
  template <typename T>
  WireWriter& Put(T value) {
    const auto* raw = reinterpret_cast<const std::uint8_t*>(&value);
    bytes_.insert(bytes_.end(), raw, raw + sizeof(T));
    return *this;
  }
  WireWriter& U8(std::uint8_t v) { return Put(v); }
  WireWriter& U32(std::uint32_t v) { return Put(v); }
  WireWriter& I64(std::int64_t v) { return Put(v); }
  WireWriter& F64(double v) { return Put(v); }
  WireWriter& Str(const std::string& text) {
    U32(static_cast<std::uint32_t>(text.size()));
    bytes_.insert(bytes_.end(), text.begin(), text.end());
    return *this;
  }
  // std_msgs/Header: seq, stamp (sec, nsec), frame_id.
  WireWriter& Header(std::uint32_t seq, std::uint32_t sec, std::uint32_t nsec,
                     const std::string& frame_id) {
    return U32(seq).U32(sec).U32(nsec).Str(frame_id);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

}  // namespace pccbf::testing

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<pccbf::testing::HandMadeMessage> {
  static const char* value(const pccbf::testing::HandMadeMessage& m) { return m.md5sum.c_str(); }
};
template <>
struct DataType<pccbf::testing::HandMadeMessage> {
  static const char* value(const pccbf::testing::HandMadeMessage& m) { return m.datatype.c_str(); }
};
template <>
struct Definition<pccbf::testing::HandMadeMessage> {
  static const char* value(const pccbf::testing::HandMadeMessage& m) {
    return m.definition.c_str();
  }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<pccbf::testing::HandMadeMessage> {
  template <typename Stream>
  inline static void write(Stream& stream, const pccbf::testing::HandMadeMessage& m) {
    if (!m.bytes.empty()) std::memcpy(stream.advance(m.bytes.size()), m.bytes.data(), m.bytes.size());
  }
  inline static uint32_t serializedLength(const pccbf::testing::HandMadeMessage& m) {
    return static_cast<uint32_t>(m.bytes.size());
  }
};
}  // namespace serialization
}  // namespace ros

namespace pccbf::testing {

inline ros::Time ToRosTime(TimeNs time_ns) {
  ros::Time time;
  time.fromNSec(static_cast<std::uint64_t>(time_ns));
  return time;
}

// The serialized bytes of a compiled ROS message.
template <typename M>
std::vector<std::uint8_t> Serialize(const M& message) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(message));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, message);
  return bytes;
}

// A compiled message's type with other bytes (e.g. cut short, or a length field damaged).
template <typename M>
HandMadeMessage WithBytes(const std::vector<std::uint8_t>& bytes) {
  return HandMadeMessage{ros::message_traits::DataType<M>::value(),
                         ros::message_traits::MD5Sum<M>::value(),
                         ros::message_traits::Definition<M>::value(), bytes};
}

// A bag in a test's folder: write messages (lz4 chunks), then read them all back.
class TestBag {
 public:
  explicit TestBag(const std::filesystem::path& path) : path_(path) {
    bag_.open(path.string(), rosbag::bagmode::Write);
    bag_.setCompression(rosbag::compression::LZ4);
  }

  template <typename M>
  void Write(const std::string& topic, TimeNs receive_ns, const M& message) {
    bag_.write(topic, ToRosTime(receive_ns), message);
  }

  // Closes the bag and reads every message back in time order, as RawMessages.
  std::vector<replay::RawMessage> ReadAll() {
    bag_.close();
    rosbag::Bag bag(path_.string(), rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::map<std::tuple<std::string, std::string, std::string>,
             std::shared_ptr<const replay::ConnectionType>>
        types;
    std::vector<replay::RawMessage> messages;
    for (const rosbag::MessageInstance& instance : view) {
      auto& type = types[{instance.getDataType(), instance.getMD5Sum(),
                          instance.getMessageDefinition()}];
      if (type == nullptr) {
        type = std::make_shared<const replay::ConnectionType>(replay::ConnectionType{
            instance.getDataType(), instance.getMD5Sum(), instance.getMessageDefinition()});
      }
      replay::RawMessage raw;
      raw.topic = instance.getTopic();
      raw.receive_ns = static_cast<TimeNs>(instance.getTime().toNSec());
      raw.type = type;
      ros::serialization::OStream stream(raw.bytes.Allocate(instance.size()), instance.size());
      instance.write(stream);
      messages.push_back(std::move(raw));
    }
    return messages;
  }

 private:
  std::filesystem::path path_;
  rosbag::Bag bag_;
};

// Writes one message into a fresh bag at `path` and reads it back.
template <typename M>
replay::RawMessage RoundTrip(const std::filesystem::path& path, const std::string& topic,
                             TimeNs receive_ns, const M& message) {
  TestBag bag(path);
  bag.Write(topic, receive_ns, message);
  std::vector<replay::RawMessage> messages = bag.ReadAll();
  return messages.at(0);
}

}  // namespace pccbf::testing
