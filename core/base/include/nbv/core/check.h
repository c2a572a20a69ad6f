#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace nbv::internal {
[[noreturn]] void AbortWithMessage(const char* condition, const char* file, int line,
                                   const std::string& message);
}  // namespace nbv::internal

/// Always-on invariant check (a broken invariant is a bug, not bad input): prints the
/// condition, location and message to stderr and aborts, after running the emergency stops
/// (emergency_stop.h: a robot base in use is commanded to stop first). Bad input throws
/// instead.
#define NBV_DEMAND(condition, message)                                             \
  do {                                                                             \
    if (!(condition)) {                                                            \
      ::nbv::internal::AbortWithMessage(#condition, __FILE__, __LINE__, (message)); \
    }                                                                              \
  } while (false)

/// Bad-input check (a config value, an option, a file): throws std::invalid_argument
/// "<message>" when `condition` is false. `message` is streamed, so it may mix text and
/// values: NBV_THROW_UNLESS(x > 0, "x must be > 0, got " << x). An invariant of the code
/// itself is NBV_DEMAND's, not this.
#define NBV_THROW_UNLESS(condition, message)                 \
  do {                                                       \
    if (!(condition)) {                                      \
      std::ostringstream nbv_throw_unless_text;              \
      nbv_throw_unless_text << message;                      \
      throw std::invalid_argument(nbv_throw_unless_text.str()); \
    }                                                        \
  } while (false)
