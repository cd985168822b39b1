#pragma once

/// @file
/// Outcome of an operation whose failure is expected and handled by the caller, such as
/// opening a truncated or unindexed bag.

#include <string>
#include <utility>

namespace pccbf {

/// What kind of trouble a Status reports.
enum class StatusCode {
  kOk,
  kNotFound,      ///< The path does not exist.
  kNotAFile,      ///< The path is a folder or another non-regular file.
  kEmpty,         ///< The file has no bytes.
  kNotABag,       ///< The file does not start with a ROS bag header.
  kUnsupported,   ///< A bag version or record this tool does not read.
  kTruncated,     ///< The file ends inside a record.
  kUnindexed,     ///< The bag has no index (a recording that did not close).
  kCorrupt,       ///< A record or message cannot be decoded.
};

/// A code plus a one-line message; ok() when code is kOk.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

}  // namespace pccbf
