#pragma once

#include <deque>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "nbv/core/name_value.h"
#include "nbv/core/pose6.h"

namespace nbv {

struct MotionNoiseEstimatorOptions {
  /// Displacements are taken between estimates this far apart (s), > 0: long enough that
  /// the estimate's own frame-to-frame jitter is small against real motion.
  double lag_s = 1.0;
  /// Time constant of the running average of the squared displacement rate (s), > 0.
  double averaging_time_s = 4.0;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(lag_s), Bounds{1e-3, 1e6});
    a->Visit(NBV_NVP(averaging_time_s), Bounds{1e-3, 1e6});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists.
  void Validate() const;
};

/// The intensity of Eq. (11)'s random walk estimated from the tracked motion, so that the
/// shipped default works with every operator instead of a per-scenario guess. A random walk
/// of intensity q (per axis, units^2/s) moves the pose by d with E[d^2] = q lag over a lag;
/// Observe() feeds the filter's pose estimates and keeps a running average of
/// d^2 / lag per axis, d = X_WO(t) (-) X_WO(t - lag) in the tangent coordinates of the
/// random walk (pose_algebra.h). An operator turning the object at w rad/s gives
/// sigma = w sqrt(lag) on that axis: the random walk that covers the turn over the lag.
/// The estimate's own noise only raises the value (the safe side for a prediction).
class MotionNoiseEstimator {
 public:
  explicit MotionNoiseEstimator(const MotionNoiseEstimatorOptions& options = {});

  /// A pose estimate at stamp_s (non-decreasing). Throws std::invalid_argument for a
  /// non-finite pose or a stamp that goes backwards.
  void Observe(double stamp_s, const Pose6& X_WO);
  /// Forgets every observation and the estimate.
  void Reset();
  /// Forgets the observations but keeps the estimate: the next displacement is taken from
  /// the next observations, not across a jump (the filter re-initialised elsewhere).
  void Restart();

  /// Per-axis sigma (x, y, z m; rotations about W's x, y, z rad, per sqrt(s)); zero before the
  /// first displacement over a full lag.
  Eigen::Matrix<double, 6, 1> SigmaPerSqrtS() const;
  /// Whether any displacement has been averaged yet.
  bool has_estimate() const { return weight_ > 0.0; }

 private:
  MotionNoiseEstimatorOptions options_;
  std::deque<std::pair<double, Pose6>> history_;
  Eigen::Matrix<double, 6, 1> rate_sq_ = Eigen::Matrix<double, 6, 1>::Zero();
  double weight_ = 0.0;
  double last_update_s_ = 0.0;
};

}  // namespace nbv
