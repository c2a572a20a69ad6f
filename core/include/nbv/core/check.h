#pragma once

#include <string>

namespace nbv::internal {
[[noreturn]] void AbortWithMessage(const char* condition, const char* file, int line,
                                   const std::string& message);
}  // namespace nbv::internal

/// Always-on invariant check (a broken invariant is a bug, not bad input): prints the
/// condition, location and message to stderr and aborts. Bad input throws instead.
#define NBV_DEMAND(condition, message)                                             \
  do {                                                                             \
    if (!(condition)) {                                                            \
      ::nbv::internal::AbortWithMessage(#condition, __FILE__, __LINE__, (message)); \
    }                                                                              \
  } while (false)
