#include "common/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace pccbf {

void ThrowConfigError(const std::string& message) { throw Error(ErrorKind::kConfig, message); }

void ThrowInputError(const std::string& message) { throw Error(ErrorKind::kInput, message); }

namespace internal {

void Abort(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "pccbf: internal error: %s failed at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace internal
}  // namespace pccbf
