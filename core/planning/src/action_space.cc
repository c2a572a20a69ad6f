#include "nbv/core/action_space.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/pose6.h"

namespace nbv {

std::vector<CandidateAction> ActionSpace::Candidates(const Odometry& odometry) const {
  std::vector<CandidateAction> c = DoCandidates(odometry);
  if (c.empty()) {
    throw std::logic_error("action space '" + name() + "' produced no candidate actions");
  }
  return c;
}

void RingActionSpaceOptions::Validate() const {
  ThrowUnlessInBounds(*this, "RingActionSpaceOptions.");
  NBV_THROW_UNLESS(include_current || num_positions >= 2,
                   "RingActionSpaceOptions.num_positions = "
                       << num_positions << ": must be >= 2 when include_current is false");
  const Eigen::Matrix3d R = X_BC.linear();
  NBV_THROW_UNLESS(X_BC.matrix().allFinite() &&
                       (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() <= 1e-6 &&
                       R.determinant() > 0,
                   "RingActionSpaceOptions.X_BC: not a rigid transform");
}

RingActionSpace::RingActionSpace(const RingActionSpaceOptions& options) : options_(options) {
  options_.Validate();
}

std::vector<CandidateAction> RingActionSpace::DoCandidates(const Odometry& odometry) const {
  if (!std::isfinite(odometry.ring_angle_rad)) {
    throw std::invalid_argument("RingActionSpace: odometry ring angle is not finite");
  }
  const double R = options_.ring_radius_m;
  const double theta = odometry.ring_angle_rad;
  std::vector<CandidateAction> out;
  for (int m = options_.include_current ? 0 : 1; m < options_.num_positions; ++m) {
    // Offset in (-pi, pi]: the shorter way round.
    const double offset = WrapAngle(2.0 * M_PI * m / options_.num_positions);
    CandidateAction a;
    a.ring.target_angle_rad = theta + offset;
    const double travel = std::abs(offset) * R;
    if (travel > 0.0) {
      a.ring.linear_speed_mps = offset > 0 ? options_.speed_mps : -options_.speed_mps;
      a.ring.turn_rate_radps = a.ring.linear_speed_mps / R;
    }
    a.travel_m = travel;
    a.duration_s = travel / options_.speed_mps;
    a.cost = options_.cost_per_m * travel;
    a.X_WB = RingBasePose(a.ring.target_angle_rad, R);
    a.X_WC = a.X_WB * options_.X_BC;
    char label[64];
    std::snprintf(label, sizeof(label), "ring %+.1fdeg", offset * 180.0 / M_PI);
    a.label = label;
    out.push_back(a);
  }
  return out;
}

}  // namespace nbv
