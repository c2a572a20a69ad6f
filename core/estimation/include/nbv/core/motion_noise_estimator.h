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
  /// The displacement of the *estimated* pose over a lag is the object's plus the
  /// difference of the estimate's errors at both ends, so E[d^2] = q lag + var(t) +
  /// var(t - lag) for errors uncorrelated over the lag. true: the filter's reported
  /// variances (Observe's estimate_variance) are taken off. Not the default: measured
  /// 2026-12-20 it made the synthetic random-walk object overconfident (filter_consistency_
  /// test's moving object, NEES 27.8 against 11.3 without, pose exponent from 1 mm), since
  /// right after a (re-)initialisation the variance reported is the initial spread's, not
  /// the error's, and taking it off hid real motion; at rest in simulation it changed
  /// little (NEES 0.45 -> 0.55 on paper_box4, 0.18 -> 0.22 static). false: d^2 as it is
  /// (the estimate's jitter only raises the value, the safe side).
  bool subtract_estimate_variance = false;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(lag_s), Bounds{1e-3, 1e6});
    a->Visit(NBV_NVP(averaging_time_s), Bounds{1e-3, 1e6});
    a->Visit(NBV_NVP(initial_sigma_per_sqrt_s), Bounds{0.0, 10.0});
    a->Visit(NBV_NVP(initial_weight_s), Bounds{0.0, 1e6});
    a->Visit(NBV_NVP(subtract_estimate_variance));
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
/// The estimate's own noise raises d^2 by the two ends' error variances (taken off with
/// subtract_estimate_variance; the average is then clamped at 0 when read).
class MotionNoiseEstimator {
 public:
  explicit MotionNoiseEstimator(const MotionNoiseEstimatorOptions& options = {});

  /// A pose estimate at stamp_s (non-decreasing) with the per-axis variance of its error
  /// the filter reports (the diagonal of its covariance, in PoseMinus's coordinates; zero:
  /// unknown). Throws std::invalid_argument for a non-finite pose, a negative or
  /// non-finite variance or a stamp that goes backwards.
  void Observe(double stamp_s, const Pose6& X_WO,
               const Vector6d& estimate_variance = Vector6d::Zero());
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
  struct Observation {
    double stamp_s;
    Pose6 X_WO;
    Vector6d variance;
  };
  std::deque<Observation> history_;
  // The average is weighted_rate_sq_ / weight_ (weights in seconds).
  Vector6d weighted_rate_sq_ = Vector6d::Zero();
  double weight_ = 0.0;
  double last_update_s_ = 0.0;
  bool observed_ = false;
};

}  // namespace nbv
