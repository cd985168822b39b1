#include "common/temporary_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

#include "common/error.hpp"

namespace pccbf {
namespace {

enum SlotState : int { kFree = 0, kFilling = 1, kHeld = 2 };

// Plain static storage: the signal handler reads it without allocating or locking.
std::atomic<int> g_states[kMaxTemporaries];
char g_paths[kMaxTemporaries][kMaxTemporaryPathBytes];

void RemoveAndReraise(int signal_number) {
  for (std::size_t i = 0; i < kMaxTemporaries; ++i) {
    if (g_states[i].load() == kHeld) ::unlink(g_paths[i]);
  }
  // SA_RESETHAND restored the default action; the re-raised signal is delivered on return.
  ::raise(signal_number);
}

}  // namespace

RegisteredTemporary::RegisteredTemporary(const std::string& path) : slot_(kMaxTemporaries) {
  PCCBF_THROW_UNLESS(path.size() < kMaxTemporaryPathBytes, kOutput, path + ": the path is too long");
  for (std::size_t i = 0; i < kMaxTemporaries && slot_ == kMaxTemporaries; ++i) {
    int expected = kFree;
    if (g_states[i].compare_exchange_strong(expected, kFilling)) slot_ = i;
  }
  PCCBF_THROW_UNLESS(slot_ < kMaxTemporaries, kOutput,
                     path + ": more than " + std::to_string(kMaxTemporaries) + " temporary files at once");
  std::memcpy(g_paths[slot_], path.c_str(), path.size() + 1);
  g_states[slot_].store(kHeld);
}

RegisteredTemporary::~RegisteredTemporary() { g_states[slot_].store(kFree); }

void RemoveTemporariesOnSignals() {
  struct sigaction action {};
  action.sa_handler = RemoveAndReraise;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = SA_RESETHAND;
  for (const int signal_number : {SIGINT, SIGTERM}) ::sigaction(signal_number, &action, nullptr);
}

}  // namespace pccbf
