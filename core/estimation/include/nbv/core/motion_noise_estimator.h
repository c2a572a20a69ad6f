#pragma once

#include <deque>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "nbv/core/name_value.h"
#include "nbv/core/pose6.h"
#include "nbv/core/pose_algebra.h"

namespace nbv {

struct MotionNoiseEstimatorOptions {
  /// Displacements are taken between estimates this far apart (s), > 0: long enough that
  /// the estimate's own frame-to-frame jitter is small against real motion.
  double lag_s = 1.0;
  /// Time constant of the running average of the squared displacement rate (s), > 0.
  double averaging_time_s = 4.0;
  /// What is assumed before the tracked motion says otherwise (per axis, as SigmaPerSqrtS):
  /// a prior that the average starts from with the weight of `initial_weight_s` seconds of
  /// observed displacement, forgotten like every observation. Generous on purpose: the
  /// first displacement over a full lag comes `lag_s` after the first estimate and the
  /// average needs a few seconds more, and a prediction narrower than the operator's
  /// motion in that time makes the belief over-confident (NEES 23-290 in the first 5 s of
  /// a random-walk trial with the floor alone), where a wider one only costs a few frames'
  /// precision. The defaults cover the simulated operators (0.02 m/s, 0.1-0.2 rad/s).
  Vector6d initial_sigma_per_sqrt_s =
      (Vector6d() << 0.02, 0.02, 0.01, 0.05, 0.05, 0.2).finished();
  double initial_weight_s = 2.0;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(lag_s), Bounds{1e-3, 1e6});
    a->Visit(NBV_NVP(averaging_time_s), Bounds{1e-3, 1e6});
    a->Visit(NBV_NVP(initial_sigma_per_sqrt_s), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(initial_weight_s), Bounds{0.0, 1e6});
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
/// random walk (pose_algebra.h): each frame's d^2 / lag weighs its frame interval, every
/// weight decays as exp(-age / averaging_time_s), and the prior initial_sigma^2 weighs
/// initial_weight_s from the start (a normalised average, so no value is biased to zero). An operator turning the object at w rad/s gives
/// sigma = w sqrt(lag) on that axis: the random walk that covers the turn over the lag.
/// The estimate's own noise only raises the value (the safe side for a prediction).
class MotionNoiseEstimator {
 public:
  explicit MotionNoiseEstimator(const MotionNoiseEstimatorOptions& options = {});

  /// A pose estimate at stamp_s (non-decreasing). Throws std::invalid_argument for a
  /// non-finite pose or a stamp that goes backwards.
  void Observe(double stamp_s, const Pose6& X_WO);
  /// Forgets every observation and the estimate (back to the prior).
  void Reset();
  /// Forgets the observations but keeps the estimate: the next displacement is taken from
  /// the next observations, not across a jump (the filter re-initialised elsewhere).
  void Restart();

  /// Per-axis sigma (x, y, z m; rotations about W's x, y, z rad, per sqrt(s)); the prior's
  /// (options.initial_sigma_per_sqrt_s) before the first displacement over a full lag.
  Vector6d SigmaPerSqrtS() const;
  /// Whether any displacement has been averaged yet.
  bool has_estimate() const { return observed_; }

 private:
  MotionNoiseEstimatorOptions options_;
  std::deque<std::pair<double, Pose6>> history_;
  // The average is weighted_rate_sq_ / weight_ (weights in seconds).
  Vector6d weighted_rate_sq_ = Vector6d::Zero();
  double weight_ = 0.0;
  double last_update_s_ = 0.0;
  bool observed_ = false;
};

}  // namespace nbv
