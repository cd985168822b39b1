#pragma once

/// @file
/// The outcome of decoding one message: either the decoded value or a failure that says, in one
/// line, which topic, which receive time and what is wrong. Decoders never throw on bad bag
/// content; the caller skips the message and counts the failure by its reason.
///
/// Usage:
/// @code
///   DecodeResult<DepthFrame> depth = DecodeDepth(raw);
///   if (!depth.ok()) { ++skipped[depth.failure()]; log(depth.message()); return; }
///   Use(depth.value());
/// @endcode

#include <string>
#include <utility>

#include "common/error.hpp"
#include "pipeline/inputs.hpp"

namespace pccbf::replay {

struct RawMessage;

/// Why a message could not be decoded.
enum class DecodeFailure {
  kNone,          ///< Decoded.
  kWrongType,     ///< The connection's datatype or MD5 is not the one the decoder reads.
  kMalformed,     ///< The serialized bytes end early, or a length inside them is impossible.
  kInvalid,       ///< Well-formed, but the content is unusable (bad size, colour on depth, ...).
  kUnsupported,   ///< A valid encoding or compression this tool does not read (e.g. RVL).
  kCorruptPayload,///< A PNG or JPEG payload that cannot be decoded.
};

/// Short lowercase name of a failure reason, for counters: "wrong type", "malformed", ...
const char* DecodeFailureName(DecodeFailure failure);

/// Formats a bag time as seconds with nine decimals, e.g. 12345678900 -> "12.345678900".
std::string FormatTimeS(TimeNs time_ns);

/// "<topic> at <receive time> s": the prefix every decode failure message starts with.
std::string DescribeMessage(const RawMessage& message);

/// A decoded value of type T, or the reason and message why there is none.
template <typename T>
class DecodeResult {
 public:
  /// A success holding `value`.
  static DecodeResult Success(T value) {
    DecodeResult result;
    result.value_ = std::move(value);
    return result;
  }
  /// A failure; `message` is one line (for message decoders it starts with DescribeMessage()).
  static DecodeResult Failure(DecodeFailure failure, std::string message) {
    PCCBF_DEMAND(failure != DecodeFailure::kNone);
    DecodeResult result;
    result.failure_ = failure;
    result.message_ = std::move(message);
    return result;
  }
  /// The failure of another result, carried over to this value type.
  template <typename U>
  static DecodeResult FailureOf(const DecodeResult<U>& other) {
    return Failure(other.failure(), other.message());
  }

  bool ok() const { return failure_ == DecodeFailure::kNone; }
  DecodeFailure failure() const { return failure_; }
  /// Empty on success.
  const std::string& message() const { return message_; }
  /// The decoded value; only valid when ok() (checked, aborts otherwise).
  const T& value() const {
    PCCBF_DEMAND(ok());
    return value_;
  }
  T& value() {
    PCCBF_DEMAND(ok());
    return value_;
  }

 private:
  DecodeResult() = default;
  T value_{};
  DecodeFailure failure_ = DecodeFailure::kNone;
  std::string message_;
};

}  // namespace pccbf::replay
