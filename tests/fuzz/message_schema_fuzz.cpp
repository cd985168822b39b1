// libFuzzer target: the schema walker (replay/internal/ros_message_schema.hpp): the input is a
// message definition as a bag stores it, a NUL byte, then wire bytes; the definition is parsed,
// its MD5 computed, and the bytes walked as the root type, checked only and decoded.

#include <string>

#include "replay/internal/ros_message_schema.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace internal = pccbf::replay::internal;
  const auto [definition, wire] =
      pccbf::fuzz::SplitAt(std::string_view(reinterpret_cast<const char*>(data), size), std::string_view("\0", 1));
  internal::MessageSchema schema;
  if (!internal::ParseMessageSchema("fuzz_msgs/Root", std::string(definition), &schema).ok()) return 0;
  static_cast<void>(internal::ComputeMd5(schema));
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(wire.data());
  static_cast<void>(internal::ReadWireMessage(schema, bytes, wire.size(), nullptr));
  internal::WireValue value;
  static_cast<void>(internal::ReadWireMessage(schema, bytes, wire.size(), &value));
  return 0;
}
