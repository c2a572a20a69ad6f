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

void MotionNoiseEstimator::Observe(double stamp_s, const Pose6& X_WO,
                                   const Vector6d& estimate_variance) {
  if (!std::isfinite(stamp_s) || !X_WO.ToVector().allFinite()) {
    throw std::invalid_argument("MotionNoiseEstimator::Observe: non-finite stamp or pose " +
                                X_WO.ToString());
  }
  if (!estimate_variance.allFinite() || (estimate_variance.array() < 0.0).any()) {
    std::ostringstream os;
    os << "MotionNoiseEstimator::Observe: estimate_variance must be finite and >= 0, got "
       << estimate_variance.transpose();
    throw std::invalid_argument(os.str());
  }
  if (!history_.empty() && stamp_s < history_.back().stamp_s) {
    std::ostringstream os;
    os << "MotionNoiseEstimator::Observe: stamp " << stamp_s << " s is before the previous "
       << history_.back().stamp_s << " s";
    throw std::invalid_argument(os.str());
  }
  history_.push_back({stamp_s, X_WO, estimate_variance});
  // The newest observation at least one lag older than this one.
  int base = -1;
  for (int k = static_cast<int>(history_.size()) - 2; k >= 0; --k) {
    if (stamp_s - history_[k].stamp_s >= options_.lag_s * (1.0 - 1e-9)) {  // frame stamps round
      base = k;
      break;
    }
  }
  if (base < 0) return;
  const Observation& from = history_[base];
  const double lag = stamp_s - from.stamp_s;
  const Vector6d d = PoseMinus(X_WO, from.X_WO);
  Vector6d d_sq = d.cwiseAbs2();
  // Unclamped per frame, so that the average of the jitter-only frames is unbiased; the
  // average is clamped when read.
  if (options_.subtract_estimate_variance) d_sq -= estimate_variance + from.variance;
  // This frame's displacement rate weighs the time since the previous observation (at most
  // a lag); what was averaged before decays over the time since the last update.
  const double interval = std::min(stamp_s - history_[history_.size() - 2].stamp_s, lag);
  const double decay =
      observed_ ? std::exp(-(stamp_s - last_update_s_) / options_.averaging_time_s) : 1.0;
  weighted_rate_sq_ = decay * weighted_rate_sq_ + interval * d_sq / lag;
  weight_ = decay * weight_ + interval;
  observed_ = true;
  last_update_s_ = stamp_s;
  // Older than the base are no longer needed.
  while (base-- > 0) history_.pop_front();
}

Vector6d MotionNoiseEstimator::SigmaPerSqrtS() const {
  if (!(weight_ > 0.0)) return Vector6d::Zero();  // no prior weight and nothing observed yet
  return (weighted_rate_sq_ / weight_).cwiseMax(0.0).cwiseSqrt();
}

}  // namespace nbv
