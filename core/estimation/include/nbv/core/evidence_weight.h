#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nbv/core/name_value.h"

namespace nbv {

/// How much independent evidence one frame D_k carries. The paper's measurement model
/// (Eq. 2 with white xi) scores every matched point of every frame as independent; real
/// stereo points are not: the points of one frame share a common error (calibration,
/// rectification, disparity bias, the trained model points' own errors), and a frame of
/// an unchanged view repeats the previous frame's data (a rendered static scene repeats it
/// exactly). Counted as independent, ~200 points a frame at 5 frames a second make one
/// stray match tens of nats and a pose posterior far narrower than its error.
///
/// The remedy here is a power likelihood, with the same exponents for every model (so
/// models that share every feature seen stay exactly equal): the pose update, Eq. (12),
/// weighs the particles with p(D_k | X, M_i)^kappa_k (every frame does observe where the
/// object is now), and the model evidence, Eq. (10), is the marginal of
/// p(D_k | X, M_i)^tau_k with tau_k = kappa_k * nu_k (what a view says about which model it
/// is counts once, however many frames repeat it):
///  - kappa_k, common-mode error: the frame's points share a translation error of standard
///    deviation `pose_frame_position_sigma_m` (Eq. 12; `frame_position_sigma_m` for the
///    kappa in tau, Eq. 10). Marginalising it, a frame whose points give the
///    translation information I (3x3, sum of the points' inverse covariances) carries
///    only I_c = (I^-1 + sigma^2 1)^-1; kappa = tr(I_c) / tr(I) makes the tempered point
///    likelihood carry that much. Few or noisy points: kappa ~ 1 (no change).
///  - nu_k, repeated views: the view of the object (camera pose in the object frame)
///    changed by d_theta (rotation angle) and d_r / range (translation, relative) since
///    the previous frame, dt seconds ago:
///    nu = min(1, max(d_theta, d_r / range) / view_correlation_angle_rad + dt / view_correlation_time_s),
///    so a view held still counts in full once per correlation time, and a view swept
///    slowly counts once per correlation angle, however many frames it is seen in.
struct EvidenceWeightOptions {
  /// false: tau = 1, the paper's independent points (Eq. 2 as written).
  bool enabled = true;
  /// Common translation error of one frame's points (m), > 0, as it bears on which model
  /// the frame shows: the kappa in Eq. (10)'s tau = kappa nu (and in the planner's
  /// simulated frames, expected_entropy.cc).
  double frame_position_sigma_m = 0.002;
  /// The same for the pose update, Eq. (12)'s kappa (m), > 0. Separate because the two
  /// are calibrated on different things: the pose exponent on the pose error against the
  /// reported covariance (NEES), the evidence exponent on how often a confident model is
  /// wrong. Measured 2026-12-20 with 1 mm here and 2 mm for the evidence: the pose's NEES
  /// rose towards its band in simulation (static varied4 box 0.5 -> 1.2, paper_box4
  /// 1.3 -> 2.2, varied4 adversarial 12 trials 3.1) where 1 mm for both gave 2 of those 12
  /// trials a wrong model at 0.98; but the synthetic world's random-walk object
  /// (filter_consistency_test, its common error at this value) was then overconfident
  /// (NEES 11 against a band of 5.1-7.0; 0.7 at 2 mm), so the default stays 2 mm.
  double pose_frame_position_sigma_m = 0.002;
  /// Change of view after which a frame is new evidence (rad), > 0.
  double view_correlation_angle_rad = 0.175;
  /// Time after which an unchanged view is new evidence (s), > 0. Long: what repeats in
  /// an unchanged view is mostly systematic (the same stray match, the same disparity
  /// bias; a rendered static scene repeats its frame exactly), not fresh sensor noise.
  double view_correlation_time_s = 120.0;

  /// The fields and their ranges (name_value.h): the one place each range is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(enabled));
    a->Visit(NBV_NVP(frame_position_sigma_m), Bounds{1e-6, 1.0});
    a->Visit(NBV_NVP(pose_frame_position_sigma_m), Bounds{1e-6, 1.0});
    a->Visit(NBV_NVP(view_correlation_angle_rad), Bounds{1e-4, 3.14159265358979323846});
    a->Visit(NBV_NVP(view_correlation_time_s), Bounds{1e-3, 1e6});
  }

  /// Throws std::invalid_argument naming the field and value outside the Bounds
  /// Serialize lists.
  void Validate() const;
};

/// The translation information of a frame (1/m^2): the sum over the points that carry pose
/// information of (covariance + model_point_variance 1)^-1; a covariance that is not
/// positive definite adds nothing. Computed once, it serves every CommonModeExponent of
/// the frame (the pose's and the evidence's).
Eigen::Matrix3d FrameTranslationInformation(const std::vector<Eigen::Matrix3d>& point_covariances,
                                            double model_point_variance);
/// kappa of a frame from the covariances (m^2) of the points that carry pose information
/// (model_point_variance m^2 added to each), see EvidenceWeightOptions. 1 when there are none.
/// CommonModeExponentFromInformation(FrameTranslationInformation(...), sigma).
double CommonModeExponent(const std::vector<Eigen::Matrix3d>& point_covariances,
                          double model_point_variance, double frame_position_sigma_m);
/// kappa from per-point translation information matrices (the inverses of the covariances
/// above, already including the model point variance).
double CommonModeExponentFromInformation(const Eigen::Matrix3d& information,
                                         double frame_position_sigma_m);

/// nu of a frame seen with the object at X_CO (camera-to-object pose) at `stamp_s`,
/// given the previous frame's; 1 when there is no previous frame.
double ViewNovelty(const Eigen::Isometry3d& X_CO, double stamp_s,
                   const std::optional<Eigen::Isometry3d>& previous_X_CO, double previous_stamp_s,
                   const EvidenceWeightOptions& options);

}  // namespace nbv
