#pragma once
// Polling a condition against the wall clock, for tests and benchmarks of threads and
// devices (the hardware emulators).

#include <chrono>
#include <functional>
#include <thread>

namespace nbv::test {

/// True as soon as `condition()` holds, false if it still does not after `timeout_s`;
/// polls every `poll` (the finer, the more precise a measured latency).
inline bool WaitFor(const std::function<bool()>& condition, double timeout_s,
                    std::chrono::microseconds poll = std::chrono::microseconds(200)) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(poll);
  }
  return condition();
}

}  // namespace nbv::test
