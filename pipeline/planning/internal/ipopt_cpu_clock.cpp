#include "pipeline/planning/internal/ipopt_cpu_clock.hpp"

#include <dlfcn.h>
#include <link.h>
#include <sys/resource.h>

#include <atomic>
#include <cstdint>
#include <cstring>

#include <IpUtils.hpp>

namespace pccbf::pipeline::internal {
namespace {

std::atomic<int> cpu_clock_users{0};

// The executable address ranges of the shared object that holds Ipopt::CpuTime.
struct CodeRange {
  std::uintptr_t begin = 0;
  std::uintptr_t end = 0;
};
constexpr int kMaxRanges = 4;
struct IpoptCode {
  CodeRange ranges[kMaxRanges];
  int count = 0;
};

IpoptCode FindIpoptCode() {
  IpoptCode code;
  Dl_info info{};
  Ipopt::Number (*cpu_time)() = &Ipopt::CpuTime;
  if (dladdr(reinterpret_cast<void*>(cpu_time), &info) == 0 || info.dli_fbase == nullptr) return code;
  struct Search {
    const void* base;
    IpoptCode* code;
  } search{info.dli_fbase, &code};
  dl_iterate_phdr(
      [](dl_phdr_info* object, std::size_t, void* data) -> int {
        auto* s = static_cast<Search*>(data);
        bool is_ipopt = false;
        for (int i = 0; i < object->dlpi_phnum; ++i) {
          const ElfW(Phdr)& segment = object->dlpi_phdr[i];
          const std::uintptr_t begin = object->dlpi_addr + segment.p_vaddr;
          if (segment.p_type == PT_LOAD && segment.p_offset == 0 && reinterpret_cast<const void*>(begin) == s->base) {
            is_ipopt = true;
          }
        }
        if (!is_ipopt) return 0;
        for (int i = 0; i < object->dlpi_phnum && s->code->count < kMaxRanges; ++i) {
          const ElfW(Phdr)& segment = object->dlpi_phdr[i];
          if (segment.p_type != PT_LOAD || (segment.p_flags & PF_X) == 0) continue;
          const std::uintptr_t begin = object->dlpi_addr + segment.p_vaddr;
          s->code->ranges[s->code->count++] = {begin, begin + segment.p_memsz};
        }
        return 1;
      },
      &search);
  return code;
}

bool FromIpopt(const void* return_address) {
  static const IpoptCode code = FindIpoptCode();
  const auto at = reinterpret_cast<std::uintptr_t>(return_address);
  for (int i = 0; i < code.count; ++i) {
    if (at >= code.ranges[i].begin && at < code.ranges[i].end) return true;
  }
  return false;
}

using GetrusageFunction = int (*)(int, struct rusage*);

}  // namespace

void UseIpoptCpuClock(bool use) { cpu_clock_users.fetch_add(use ? 1 : -1, std::memory_order_relaxed); }

bool IpoptCpuClockIsStubbed() { return cpu_clock_users.load(std::memory_order_relaxed) <= 0; }

}  // namespace pccbf::pipeline::internal

// The process's getrusage (see the header). glibc's is found behind it with RTLD_NEXT.
extern "C" int getrusage(int who, struct rusage* usage) {
  using pccbf::pipeline::internal::FromIpopt;
  using pccbf::pipeline::internal::GetrusageFunction;
  if (pccbf::pipeline::internal::IpoptCpuClockIsStubbed() && FromIpopt(__builtin_return_address(0))) {
    std::memset(usage, 0, sizeof(*usage));
    return 0;
  }
  static const auto real = reinterpret_cast<GetrusageFunction>(dlsym(RTLD_NEXT, "getrusage"));
  return real(who, usage);
}
