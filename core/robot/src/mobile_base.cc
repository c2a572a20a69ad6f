#include "nbv/core/mobile_base.h"

#include <cmath>
#include <stdexcept>

namespace nbv {

void MobileBase::Execute(const RingAction& action) {
  if (!std::isfinite(action.target_angle_rad) || !std::isfinite(action.linear_speed_mps) ||
      !std::isfinite(action.turn_rate_radps)) {
    throw std::invalid_argument("MobileBase::Execute: action is not finite: " +
                                action.ToString());
  }
  DoExecute(action);
}

}  // namespace nbv
