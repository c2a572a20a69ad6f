#include "nbv/core/check.h"

#include <cstdio>
#include <cstdlib>

namespace nbv::internal {

void AbortWithMessage(const char* condition, const char* file, int line,
                      const std::string& message) {
  std::fprintf(stderr, "nbv: invariant failed: %s at %s:%d: %s\n", condition, file, line,
               message.c_str());
  std::abort();
}

}  // namespace nbv::internal
