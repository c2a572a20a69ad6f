#include "nbv/core/motion_noise_estimator.h"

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
}

void MotionNoiseEstimator::Reset() {
  history_.clear();
  rate_sq_.setZero();
  weight_ = 0.0;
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
  const Eigen::Matrix<double, 6, 1> d = PoseMinus(X_WO, history_[base].second);
  const Eigen::Matrix<double, 6, 1> rate_sq = d.cwiseAbs2() / lag;
  // Exponential average in time: an observation spaced dt after the last one has weight
  // 1 - exp(-dt / T); the first one sets the value.
  const double dt = weight_ > 0.0 ? stamp_s - last_update_s_ : options_.averaging_time_s;
  const double a = 1.0 - std::exp(-dt / options_.averaging_time_s);
  rate_sq_ = weight_ > 0.0 ? (1.0 - a) * rate_sq_ + a * rate_sq : rate_sq;
  weight_ = 1.0;
  last_update_s_ = stamp_s;
  // Older than the base are no longer needed.
  while (base-- > 0) history_.pop_front();
}

Eigen::Matrix<double, 6, 1> MotionNoiseEstimator::SigmaPerSqrtS() const {
  return rate_sq_.cwiseSqrt();
}

}  // namespace nbv
