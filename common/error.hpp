#pragma once

/// @file
/// Errors and checks shared by every folder.
///
/// - A user mistake (a bad config value, a bad command-line argument, unusable bag content)
///   throws through PCCBF_THROW_UNLESS. The message holds the failed condition and what was
///   expected; `cli/` catches it, prints one line and sets the exit code.
/// - A bug of ours hits PCCBF_DEMAND, which is always on and aborts.
/// - Expected I/O trouble that a caller handles (a truncated bag, a bad chunk) is returned as
///   a Status (status.hpp), not thrown.

#include <stdexcept>
#include <string>

namespace pccbf {

/// What went wrong, so that the command line can pick an exit code.
enum class ErrorKind {
  kConfig,  ///< A parameter, profile, config file or command-line argument (exit code 2).
  kInput,   ///< Input data: a bag, a scenario, a model file (exit code 1).
  kOutput,  ///< An output that cannot be written: a full disk, a file over `ulimit -f`, an
            ///< unwritable folder (exit code 3).
};

/// A user-facing error. what() is one line that names the file, topic or key at fault.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Throws Error(ErrorKind::kConfig, message).
[[noreturn]] void ThrowConfigError(const std::string& message);
/// Throws Error(ErrorKind::kInput, message).
[[noreturn]] void ThrowInputError(const std::string& message);

namespace internal {
[[noreturn]] void Abort(const char* condition, const char* file, int line);
}  // namespace internal

}  // namespace pccbf

/// Throws pccbf::Error of kind `kind` (kConfig or kInput) with `message` (a std::string
/// expression) unless `condition` holds.
#define PCCBF_THROW_UNLESS(condition, kind, message)                                  \
  do {                                                                                \
    if (!(condition)) throw ::pccbf::Error(::pccbf::ErrorKind::kind, (message));      \
  } while (false)

/// Aborts with the condition, file and line unless `condition` holds: for our own bugs only.
#define PCCBF_DEMAND(condition)                                                       \
  do {                                                                                \
    if (!(condition)) ::pccbf::internal::Abort(#condition, __FILE__, __LINE__);       \
  } while (false)
