#include "common/temporary_files.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "tests/support/test_support.hpp"

namespace pccbf {
namespace {

namespace fs = std::filesystem;

// Runs `body` in a child process that installed the handler and returns its wait status.
template <typename Body>
int StatusOfChild(Body body) {
  const pid_t pid = fork();
  if (pid == 0) {
    RemoveTemporariesOnSignals();
    body();
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST(RegisteredTemporary, ASignalRemovesTheHeldFilesAndStillEndsTheProcess) {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    testing::TempDir dir;
    const std::string held = (dir / ".out.bag.partial").string();
    const std::string released = (dir / ".done.csv.partial-7").string();
    const int status = StatusOfChild([&] {
      std::ofstream(released) << "kept: its guard ended before the signal";
      { RegisteredTemporary guard(released); }
      std::ofstream(held) << "half a bag";
      RegisteredTemporary guard(held);
      raise(signal_number);
    });
    ASSERT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_FALSE(fs::exists(held));
    EXPECT_TRUE(fs::exists(released));
  }
}

TEST(RegisteredTemporary, SlotsAreReusedAndTheirNumberIsBounded) {
  std::vector<std::unique_ptr<RegisteredTemporary>> guards;
  for (std::size_t i = 0; i < kMaxTemporaries; ++i) {
    guards.push_back(std::make_unique<RegisteredTemporary>("/tmp/slot" + std::to_string(i)));
  }
  try {
    RegisteredTemporary one_too_many("/tmp/one-too-many");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "/tmp/one-too-many: more than 64 temporary files at once");
  }
  guards.pop_back();
  EXPECT_NO_THROW(RegisteredTemporary("/tmp/reused"));
}

}  // namespace
}  // namespace pccbf
