#include "nbv/core/ring_action.h"

#include <cstdio>

namespace nbv {

std::string RingAction::ToString() const {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "RingAction{target=%.4f rad, v=%.4f m/s, w=%.4f rad/s}",
                target_angle_rad, linear_speed_mps, turn_rate_radps);
  return buf;
}

}  // namespace nbv
