#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nbv/core/ring_action.h"

namespace nbv {

/// A pose as the paper plots it: (x, y, z, alpha, beta, gamma) in metres and radians,
/// R = Rz(gamma) Ry(beta) Rx(alpha).
using PoseVector = Eigen::Matrix<double, 6, 1>;
/// A pose covariance in the tangent coordinates of the pose algebra (pose_algebra.h): the
/// residuals X (-) mean = (x, y, z m; rotation vector about W's x, y, z rad), not Euler
/// angles (the last entry is the yaw gamma's, the others agree to first order at alpha =
/// beta = 0).
using PoseCovariance = Eigen::Matrix<double, 6, 6>;

/// One model's state estimate and probability after a frame (paper Fig. 2).
struct ModelEstimateRecord {
  PoseVector mean_X_WO = PoseVector::Zero();    ///< filter mean of the object pose in W
  PoseVector stddev_X_WO = PoseVector::Zero();  ///< square roots of the covariance diagonal
  /// The filter's own covariance of mean_X_WO (PoseFilter::Covariance: weighted particle
  /// covariance, angle residuals wrapped), as it reports it: no floor, so a collapsed
  /// particle set shows as a singular matrix. NaN while the filter is uninitialised.
  PoseCovariance covariance_X_WO = PoseCovariance::Zero();
  /// 1 / sum w^2 of the normalised particle weights after the frame's update and any
  /// resampling (which brings it back up: a filter that resamples on a low ESS never
  /// records one below its resampling fraction for long; distinct_particles shows the
  /// collapse resampling hides). NaN while the filter is uninitialised.
  double effective_sample_size = 0.0;
  int particles = 0;           ///< particles in the set (0 uninitialised)
  int distinct_particles = 0;  ///< different poses among them (1: all are one; 0 uninitialised)
  double probability = 0.0;    ///< p_k,i (Eq. 7)
  int matches = 0;             ///< features matched to this model
};

/// What the agent logs every frame.
struct FrameRecord {
  int frame = 0;
  double stamp_s = 0.0;
  std::optional<PoseVector> true_X_WO;  ///< ground truth where the backend has it
  std::optional<PoseVector> true_X_WC;  ///< true left-camera pose, where known
  /// The object pose as wheel odometry places it -- the paper's Fig. 2 reference: the true
  /// camera-to-object pose put at the odometry camera pose, X_WC,odo X_WC,true^-1 X_WO,true.
  /// The estimate lives in the odometry frame, so its error against this is the estimator's
  /// own; against true_X_WO it also holds the odometry drift. Where both truths are known.
  std::optional<PoseVector> reference_X_WO;
  double ring_angle_rad = 0.0;          ///< from odometry
  std::optional<double> true_ring_angle_rad;
  std::vector<ModelEstimateRecord> models;  ///< index i is model M_i
  double entropy_bits = 0.0;                ///< H_k (Eq. 4)
  int features = 0;                         ///< stereo features in D_k
  bool robot_idle = false;
};

/// What the agent logs at every planning decision (paper Fig. 3).
struct DecisionRecord {
  int decision = 0;
  int frame = 0;
  double stamp_s = 0.0;
  std::string planner;                       ///< planner kind that decided
  double ring_angle_rad = 0.0;               ///< where the robot was (odometry)
  double entropy_bits = 0.0;                 ///< H_k when deciding
  std::vector<double> candidate_angles_rad;  ///< target ring angle of each candidate
  std::vector<Eigen::Vector3d> candidate_p_WC;  ///< camera position each candidate reaches
  std::vector<double> information_gain_bits;    ///< I_u (Eq. 3) per candidate; empty for
                                                ///< planners that do not compute it
  int chosen = -1;                              ///< index into the candidates
  RingAction action;                            ///< u* as executed
};

}  // namespace nbv
