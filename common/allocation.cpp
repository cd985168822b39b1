#include "common/allocation.hpp"

#include <malloc.h>

namespace pccbf {

void ReuseLargeBuffers() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace pccbf
