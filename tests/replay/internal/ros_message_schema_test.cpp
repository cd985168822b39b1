#include "replay/internal/ros_message_schema.hpp"

#include <gtest/gtest.h>

#include <boost/uuid/detail/md5.hpp>
#include <string>
#include <vector>

namespace pccbf::replay::internal {
namespace {

const char kSeparator[] = "================================================================================\n";

// Found by the schema fuzz target: 1.6 KB of definition that refers to a few types from many
// places took 6 s for its MD5, one computation per path through the types. Here 30 levels of a
// type holding two of the next: 2^30 paths, each type's MD5 computed once. genmsg's rule gives
// the expected value level by level: a nested type's field reads "<its MD5> <name>".
TEST(RosMessageSchema, Md5OfATypeReferredToFromManyPathsCostsItsSize) {
  constexpr int kLevels = 30;
  std::string definition = "fuzz_msgs/Level1 a\nfuzz_msgs/Level1 b\n";
  for (int level = 1; level < kLevels; ++level) {
    const std::string next = "fuzz_msgs/Level" + std::to_string(level + 1);
    definition +=
        std::string(kSeparator) + "MSG: fuzz_msgs/Level" + std::to_string(level) + "\n" + next + " a\n" + next + " b\n";
  }
  definition += std::string(kSeparator) + "MSG: fuzz_msgs/Level" + std::to_string(kLevels) + "\nfloat64 x\n";
  MessageSchema schema;
  const Status parsed = ParseMessageSchema("fuzz_msgs/Root", definition, &schema);
  ASSERT_TRUE(parsed.ok()) << parsed.message();

  std::string expected = Md5Hex("float64 x");
  for (int level = kLevels - 1; level >= 0; --level) expected = Md5Hex(expected + " a\n" + expected + " b");
  EXPECT_EQ(ComputeMd5(schema), expected);
}

// Found by the schema fuzz target too: elements of a type with no fields take no bytes, so a
// fixed array of them in a fixed array of them made a few bytes walk a million values. The walk
// is bounded by what the bytes can hold.
TEST(RosMessageSchema, ValuesOfNoSizeCannotMakeAFewBytesWalkForever) {
  const std::string definition = std::string("uint32 seq\nfuzz_msgs/Row[1000] rows\n") + kSeparator +
                                 "MSG: fuzz_msgs/Row\nfuzz_msgs/Empty[1000] cells\n" + kSeparator +
                                 "MSG: fuzz_msgs/Empty\n";
  MessageSchema schema;
  const Status parsed = ParseMessageSchema("fuzz_msgs/Root", definition, &schema);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  const std::vector<std::uint8_t> bytes = {7, 0, 0, 0};
  WireValue decoded;
  for (WireValue* value : {static_cast<WireValue*>(nullptr), &decoded}) {
    const Status walked = ReadWireMessage(schema, bytes.data(), bytes.size(), value);
    EXPECT_EQ(walked.code(), StatusCode::kCorrupt);
    EXPECT_EQ(walked.message(), "the definition makes 4 bytes hold more than 4352 values");
  }
}

}  // namespace
}  // namespace pccbf::replay::internal
