#include "cli/progress.hpp"

#include <unistd.h>

#include <utility>

namespace pccbf::cli {
namespace {

// On a terminal the line is redrawn often; in a log file a line is added every few seconds.
constexpr double kTerminalPeriodS = 0.2;
constexpr double kLogPeriodS = 5.0;

double SecondsBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

ProgressReporter::ProgressReporter(std::string what, double total, std::string unit, bool quiet)
    : what_(std::move(what)), total_(total), unit_(std::move(unit)), quiet_(quiet),
      is_terminal_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

void ProgressReporter::Update(double done) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (SecondsBetween(last_print_, now) < (is_terminal_ ? kTerminalPeriodS : kLogPeriodS)) return;
  last_print_ = now;
  Print(done, false);
}

void ProgressReporter::Finish(double done) {
  if (quiet_) return;
  Print(done, true);
}

void ProgressReporter::Print(double done, bool final_line) {
  const double elapsed_s = SecondsBetween(start_, std::chrono::steady_clock::now());
  const double rate = elapsed_s > 0.0 ? done / elapsed_s : 0.0;
  char buffer[160];
  if (total_ > 0.0) {
    std::snprintf(buffer, sizeof(buffer), "%s: %.1f/%.1f %s (%.0f%%), %.1f %s/s", what_.c_str(), done,
                  total_, unit_.c_str(), 100.0 * done / total_, rate, unit_.c_str());
  } else {
    std::snprintf(buffer, sizeof(buffer), "%s: %.1f %s, %.1f %s/s", what_.c_str(), done, unit_.c_str(), rate,
                  unit_.c_str());
  }
  std::string line = buffer;
  if (final_line) {
    std::snprintf(buffer, sizeof(buffer), ", done in %.1f s", elapsed_s);
  } else if (total_ > 0.0 && rate > 0.0) {
    std::snprintf(buffer, sizeof(buffer), ", %.0f s left", (total_ - done) / rate);
  } else {
    buffer[0] = '\0';
  }
  line += buffer;
  if (is_terminal_) {
    std::fprintf(stderr, "\r%s\033[K%s", line.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
}

}  // namespace pccbf::cli
