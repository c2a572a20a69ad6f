#include "nbv/core/motion_noise_estimator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/pose_algebra.h"

namespace nbv {

void MotionNoiseEstimatorOptions::Validate() const {
  ThrowUnlessInBounds(*this, "MotionNoiseEstimatorOptions.");
}

MotionNoiseEstimator::MotionNoiseEstimator(const MotionNoiseEstimatorOptions& options)
    : options_(options) {
  options_.Validate();
  Reset();
}

void MotionNoiseEstimator::Reset() {
  history_.clear();
  weight_ = options_.initial_weight_s;
  weighted_rate_sq_ = weight_ * options_.initial_sigma_per_sqrt_s.cwiseAbs2();
  last_update_s_ = 0.0;
  observed_ = false;
}

void MotionNoiseEstimator::Restart() { history_.clear(); }

void MotionNoiseEstimator::Observe(double stamp_s, const Pose6& X_WO) {
  if (!std::isfinite(stamp_s) || !X_WO.ToVector().allFinite()) {
    throw std::invalid_argument("MotionNoiseEstimator::Observe: non-finite stamp or pose " +
                                X_WO.ToString());
  }
  if (!history_.empty() && stamp_s < history_.back().first) {
    std::ostringstream os;
    os << "MotionNoiseEstimator::Observe: stamp " << stamp_s << " s is before the previous "
       << history_.back().first << " s";
    throw std::invalid_argument(os.str());
  }
  history_.emplace_back(stamp_s, X_WO);
  // The newest observation at least one lag older than this one.
  int base = -1;
  for (int k = static_cast<int>(history_.size()) - 2; k >= 0; --k) {
    if (stamp_s - history_[k].first >= options_.lag_s * (1.0 - 1e-9)) {  // frame stamps round
      base = k;
      break;
    }
  }
  if (base < 0) return;
  const double lag = stamp_s - history_[base].first;
  const Vector6d d = PoseMinus(X_WO, history_[base].second);
  // This frame's displacement rate weighs the time since the previous observation (at most
  // a lag); what was averaged before decays over the time since the last update.
  const double interval = std::min(stamp_s - history_[history_.size() - 2].first, lag);
  const double decay =
      observed_ ? std::exp(-(stamp_s - last_update_s_) / options_.averaging_time_s) : 1.0;
  weighted_rate_sq_ = decay * weighted_rate_sq_ + interval * d.cwiseAbs2() / lag;
  weight_ = decay * weight_ + interval;
  observed_ = true;
  last_update_s_ = stamp_s;
  // Older than the base are no longer needed.
  while (base-- > 0) history_.pop_front();
}

Vector6d MotionNoiseEstimator::SigmaPerSqrtS() const {
  if (!(weight_ > 0.0)) return Vector6d::Zero();  // no prior weight and nothing observed yet
  return (weighted_rate_sq_ / weight_).cwiseSqrt();
}

}  // namespace nbv
