#pragma once

#include <memory>

namespace nbv {

/// Time as the agent sees it: simulated (advanced by the simulator) or wall time.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since the backend started.
  double Now() const { return DoNow(); }

 protected:
  virtual double DoNow() const = 0;
};

/// Wall time from std::chrono::steady_clock, zero at construction.
std::unique_ptr<Clock> MakeWallClock();

}  // namespace nbv
