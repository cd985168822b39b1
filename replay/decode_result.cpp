#include "replay/decode_result.hpp"

#include <cinttypes>
#include <cstdio>

#include "replay/raw_message.hpp"

namespace pccbf::replay {

const char* DecodeFailureName(DecodeFailure failure) {
  switch (failure) {
    case DecodeFailure::kNone: return "none";
    case DecodeFailure::kWrongType: return "wrong type";
    case DecodeFailure::kMalformed: return "malformed";
    case DecodeFailure::kInvalid: return "invalid";
    case DecodeFailure::kUnsupported: return "unsupported";
    case DecodeFailure::kCorruptPayload: return "corrupt payload";
  }
  return "unknown";
}

std::string FormatTimeS(TimeNs time_ns) {
  const bool negative = time_ns < 0;
  // Work on the magnitude in unsigned arithmetic so that the most negative value is safe too.
  const std::uint64_t magnitude = negative ? 0 - static_cast<std::uint64_t>(time_ns)
                                           : static_cast<std::uint64_t>(time_ns);
  char text[48];
  std::snprintf(text, sizeof(text), "%s%" PRIu64 ".%09" PRIu64, negative ? "-" : "",
                magnitude / 1000000000u, magnitude % 1000000000u);
  return text;
}

std::string DescribeMessage(const RawMessage& message) {
  return message.topic + " at " + FormatTimeS(message.receive_ns) + " s";
}

}  // namespace pccbf::replay
