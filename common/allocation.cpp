#include "common/allocation.hpp"

#include <malloc.h>

namespace pccbf {

void ReuseLargeBuffers() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  // One arena: the bag reader's thread allocates the chunks that the replay's thread frees. In
  // an arena of its own, that untrimmed memory fragmented and grew with the bag's length (peak
  // RSS of a replay with stages, 20 s vs 120 s of bag: 120 vs 144 MB; with one arena 117 vs 120).
  mallopt(M_ARENA_MAX, 1);
}

}  // namespace pccbf
