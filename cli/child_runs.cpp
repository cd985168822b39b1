#include "cli/child_runs.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include "common/error.hpp"

extern char** environ;

namespace pccbf::cli {
namespace {

namespace fs = std::filesystem;

pid_t Start(const ChildRun& run) {
  fs::create_directories(fs::path(run.log_path).parent_path());
  std::vector<char*> argv;
  for (const std::string& a : run.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, run.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int failed = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  PCCBF_THROW_UNLESS(failed == 0, kInput, "cannot start " + run.label + " (" + run.argv.front() + ")");
  return pid;
}

}  // namespace

std::string SelfExecutable() { return fs::read_symlink("/proc/self/exe").string(); }

std::vector<int> RunChildren(const std::vector<ChildRun>& runs, int jobs, const std::string& what, bool quiet) {
  const int slots = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto begin = std::chrono::steady_clock::now();
  std::map<pid_t, std::size_t> running;
  std::vector<int> exit_codes(runs.size(), 0);
  std::size_t next = 0, done = 0;
  while (done < runs.size()) {
    while (next < runs.size() && static_cast<int>(running.size()) < slots) {
      running[Start(runs[next])] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    const auto found = running.find(pid);
    if (found == running.end()) continue;
    const std::size_t index = found->second;
    running.erase(found);
    exit_codes[index] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    ++done;
    if (!quiet) {
      const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      std::fprintf(stderr, "%s: %zu/%zu runs done (%s %s), %.1f s\n", what.c_str(), done, runs.size(),
                   runs[index].label.c_str(), exit_codes[index] == 0 ? "ok" : "FAILED", elapsed_s);
    }
  }
  return exit_codes;
}

}  // namespace pccbf::cli
