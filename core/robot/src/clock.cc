#include "nbv/core/clock.h"

#include <chrono>

namespace nbv {
namespace {

class WallClock final : public Clock {
 public:
  WallClock() : start_(std::chrono::steady_clock::now()) {}

 private:
  double DoNow() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::unique_ptr<Clock> MakeWallClock() { return std::make_unique<WallClock>(); }

}  // namespace nbv
