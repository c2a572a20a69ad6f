#include "nbv/core/check.h"

#include <cstdio>
#include <cstdlib>

#include "nbv/core/emergency_stop.h"

namespace nbv::internal {

void AbortWithMessage(const char* condition, const char* file, int line,
                      const std::string& message) {
  // A broken invariant on the robot must still stop it: abort() skips every destructor
  // (the motor stop on unwind) and kills the watchdog thread with the process.
  RunEmergencyStopsBeforeDeath();
  std::fprintf(stderr, "nbv: invariant failed: %s at %s:%d: %s\n", condition, file, line,
               message.c_str());
  std::abort();
}

}  // namespace nbv::internal
