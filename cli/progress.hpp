#pragma once

/// @file
/// Progress of long work on stderr: units done, rate, time left. Silent with --quiet.
///
/// The wall clock is read here only to pace the display and estimate time left; nothing it
/// reads reaches a result.

#include <chrono>
#include <cstdio>
#include <string>

namespace pccbf::cli {

class ProgressReporter {
 public:
  /// @param what a short label, e.g. "replay".
  /// @param total the amount of work, in `unit`s (e.g. seconds of bag time); <= 0 if unknown.
  /// @param unit the unit of work, e.g. "s of bag" or "frames".
  ProgressReporter(std::string what, double total, std::string unit, bool quiet);

  /// Changes the amount of work, once it is known.
  void SetTotal(double total) { total_ = total; }

  /// Reports `done` units; prints at most a few times a second.
  void Update(double done);

  /// Prints the final line: units done, wall time and rate.
  void Finish(double done);

 private:
  void Print(double done, bool final_line);

  std::string what_;
  double total_;
  std::string unit_;
  bool quiet_;
  bool is_terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace pccbf::cli
