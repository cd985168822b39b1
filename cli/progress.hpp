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

/// Runs `work(callback)`, where callback(done_s, total_s) reports seconds of bag replayed, with
/// a reporter labelled `what`, prints the final line, and returns what `work` returns.
template <typename Work>
auto WithBagProgress(const std::string& what, bool quiet, Work&& work) {
  ProgressReporter progress(what, 0.0, "s of bag", quiet);
  double done_s = 0.0;
  auto result = work([&](double done, double total) {
    progress.SetTotal(total);
    progress.Update(done);
    done_s = done;
  });
  progress.Finish(done_s);
  return result;
}

}  // namespace pccbf::cli
