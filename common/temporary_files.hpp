#pragma once

/// @file
/// A registry of in-progress temporary files, removed when the process is interrupted.
///
/// Outputs are written under a hidden temporary name and renamed into place when complete
/// (atomic_file.hpp). Destructors remove such a file on an exception, but SIGINT (Ctrl-C) and
/// SIGTERM (a batch scheduler's cancel) end the process without running them. Each writer
/// therefore holds a RegisteredTemporary for as long as its temporary file may exist, and
/// main() calls RemoveTemporariesOnSignals() once: on SIGINT or SIGTERM the handler unlinks
/// every registered path, restores the default action and re-raises the signal, so the
/// process still ends with that signal as its status.
///
/// @code
///   RemoveTemporariesOnSignals();                 // in main(), before any work
///   RegisteredTemporary guard(".out.bag.partial");
///   ... write .out.bag.partial, rename it onto out.bag ...
/// @endcode
///
/// The registry has kMaxTemporaries slots of kMaxTemporaryPathBytes each and is safe to use
/// from several threads; the handler only calls async-signal-safe functions.

#include <cstddef>
#include <string>

namespace pccbf {

inline constexpr std::size_t kMaxTemporaries = 64;
inline constexpr std::size_t kMaxTemporaryPathBytes = 4096;

/// Registers `path` for removal on SIGINT or SIGTERM from construction to destruction.
/// Neither copyable nor movable: it lives in the scope that owns the temporary file.
class RegisteredTemporary {
 public:
  /// @throws pccbf::Error (kOutput) naming the path when it is longer than
  ///   kMaxTemporaryPathBytes - 1 bytes or every slot is taken.
  explicit RegisteredTemporary(const std::string& path);
  ~RegisteredTemporary();
  RegisteredTemporary(const RegisteredTemporary&) = delete;
  RegisteredTemporary& operator=(const RegisteredTemporary&) = delete;

 private:
  std::size_t slot_;
};

/// Installs the SIGINT and SIGTERM handler that removes the registered temporaries and then
/// re-raises the signal. Idempotent.
void RemoveTemporariesOnSignals();

}  // namespace pccbf
