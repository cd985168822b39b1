#pragma once

// Interrupts a running pccbf the way Ctrl-C or a batch scheduler's cancel does.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/test_support.hpp"

namespace pccbf::testing {

// How an interrupted run went.
struct Interrupted {
  bool appeared = false;  // `watched` existed while the process ran, and the signal was sent.
  int status = 0;         // waitpid's status.
};

// Starts pccbf with `args` (output to /dev/null), waits up to `timeout_s` for the file
// `watched(pid)` to exist, sends `signal_number` and waits for the process to end. A process
// that never writes the file is killed after the timeout.
inline Interrupted InterruptPccbfWhen(const std::vector<std::string>& args,
                                      const std::function<std::filesystem::path(pid_t)>& watched,
                                      int signal_number, double timeout_s = 60.0) {
  std::vector<std::string> argv{PccbfBinary().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDWR);
    dup2(null_fd, 0);
    dup2(null_fd, 1);
    dup2(null_fd, 2);
    std::vector<char*> raw;
    for (const std::string& arg : argv) raw.push_back(const_cast<char*>(arg.c_str()));
    raw.push_back(nullptr);
    execv(raw[0], raw.data());
    _exit(127);
  }
  Interrupted result;
  const std::filesystem::path file = watched(pid);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline && waitpid(pid, &result.status, WNOHANG) == 0) {
    if (std::filesystem::exists(file)) {
      result.appeared = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (result.appeared) {
    kill(pid, signal_number);
    waitpid(pid, &result.status, 0);
  } else if (waitpid(pid, &result.status, WNOHANG) == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &result.status, 0);
  }
  return result;
}

}  // namespace pccbf::testing
