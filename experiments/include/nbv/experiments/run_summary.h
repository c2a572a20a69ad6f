#pragma once

#include <optional>
#include <string>
#include <vector>

#include "nbv/core/agent_records.h"
#include "nbv/core/model_set.h"
#include "nbv/experiments/run_profile.h"

namespace nbv::experiments {

/// Probabilities closer than this are a tie for RunSummary::identified_model.
inline constexpr double kTieProbability = 1e-6;

/// The numbers `summary.json` reports for one run.
struct RunSummary {
  std::string true_model;                   ///< empty when unknown (hardware)
  /// Most probable model at the end; empty (null in JSON) when it leads no other model by
  /// kTieProbability, e.g. every model still at 0.25 because the face was never seen.
  std::string identified_model;
  std::string planner;
  unsigned long long seed = 0;
  double p_true_final = 0.0;                ///< P(true model) at the last frame
  std::optional<double> time_to_identify_s; ///< first time P(true) >= threshold
  std::optional<int> decisions_to_identify; ///< decisions made before that time
  /// The first model, right or wrong, whose probability reached identify_threshold (the
  /// most probable one if several did in the same frame); empty (null) if none did.
  std::string first_identified_model;
  std::optional<double> first_identified_s;  ///< its time, from the first frame (as above)
  /// first_identified_model == true_model; absent when none was identified or the true
  /// model is unknown.
  std::optional<bool> first_identification_correct;
  /// Largest probability any model other than the true one had in any frame.
  std::optional<double> max_wrong_probability;
  /// Total time some wrong model was at or above identify_threshold: the sum of
  /// t_{k+1} - t_k over the frames k where one was (a frame's belief holds until the next
  /// frame; the last frame adds nothing).
  std::optional<double> wrong_confident_s;
  /// First time the true model's distinguishing face was in view (ground truth: its
  /// outward normal within kFaceInViewDeg of the direction to the camera).
  std::optional<double> first_distinguishing_view_s;
  /// max |p_i - prior_i| over all models and frames before that time; none (null in JSON)
  /// when the true model has no distinguishing face (e.g. pairs4, where two faces together
  /// name a model): there is no such time, and the whole trial is not "before" it.
  std::optional<double> max_deviation_before_distinguishing_view;
  /// Final pose error of the true model's estimate against the paper's Fig. 2 reference,
  /// the object pose as wheel odometry places it (FrameRecord::reference_X_WO): the
  /// estimator's own error. Falls back to the ground truth where there is no reference.
  std::optional<double> position_error_m;
  std::optional<double> orientation_error_rad; ///< angle of R_est^T R_ref (rad)
  /// The same against the ground-truth pose in W: adds the drift of the wheel odometry the
  /// estimate is expressed in.
  std::optional<double> world_position_error_m;
  std::optional<double> world_orientation_error_rad;
  /// Filter consistency of the true model's pose, over its "tracked frames": every frame
  /// from the first in which it had matches (matches > 0) and an initialised filter on,
  /// where its filter is initialised. pose_nees_mean is the mean over those of them with a
  /// reference (reference_X_WO, else true_X_WO, as for position_error_m) of
  /// Nees(PoseMinus(estimate, reference), covariance_X_WO): the covariance the filter
  /// reports (tangent coordinates, PoseFilter::Covariance), eigenvalues floored at kCovarianceEigenvalueFloor (nees.h).
  std::optional<double> pose_nees_mean;
  int pose_nees_frames = 0;  ///< frames averaged in pose_nees_mean
  /// MeanNeesBand(pose_nees_frames): the two-sided 95% band of pose_nees_mean for a
  /// consistent filter, [chi2inv(0.025, 6N) / N, chi2inv(0.975, 6N) / N].
  std::optional<double> pose_nees_band_low;
  std::optional<double> pose_nees_band_high;
  /// Smallest effective sample size of the true model's particle set over its tracked
  /// frames, and that divided by the set's particle count.
  std::optional<double> min_true_ess;
  std::optional<double> min_true_ess_fraction;
  /// Smallest number of different poses in that set over its tracked frames (1: all
  /// particles are one, the collapse that resampling hides from the ESS).
  std::optional<int> min_true_distinct_particles;
  /// Times the tracker lost the object and re-initialised its pose belief from a RANSAC
  /// hypothesis (MultiModelTracker::num_reinitializations); set by the run, not by
  /// Summarize (the records do not hold it).
  int reinitializations = 0;
  double simulated_duration_s = 0.0;
  double wall_time_s = 0.0;
  int frames = 0;
  int decisions = 0;
  double identify_threshold = 0.95;
  bool interrupted = false;  ///< stopped by a signal before the configured duration
  /// How the run ended (ToString(RunEnd), stop_rule.h): "duration" (duration_s, or the
  /// end of a recording), "identified_hold" (the stopping rule: a model held
  /// P >= identify_threshold for stop.hold_s; simulated_duration_s is then the time it
  /// ran), "interrupted" or "fault" (the hardware backend failed: `fault`).
  std::string ended_by = "duration";
  /// The stopping rule's model when ended_by is "identified_hold"; empty (null) otherwise.
  std::string held_model;
  /// When ended_by is "fault": the error that ended the run (e.g. the ER-1's "refuses ...
  /// after a fault: ... timed out"); empty (null) otherwise.
  std::string fault;
  /// Where the wall time went (absent: the run was not timed, RunOptions::profile).
  std::optional<RunProfile> profile;
};

/// Computes a RunSummary from a run's records. `true_model` < 0 means unknown.
/// Errors use the final frame; identification is the first frame with
/// P(true) >= identify_threshold. Throws std::invalid_argument when a frame has fewer
/// model records than the model set.
RunSummary Summarize(const ModelSet& models, int true_model,
                     const std::vector<FrameRecord>& frames,
                     const std::vector<DecisionRecord>& decisions, double identify_threshold);

/// A face counts as in view when the angle between its outward normal and the direction
/// from its centre to the camera is below this. 90: the camera is in front of the face's
/// plane, so part of it shows (a box is convex; nothing else hides it). Measured on
/// paper_box4: the first features of the distinguishing face are matched when that angle
/// is 80-85 degrees, since the face's near edge is closer to the camera than its centre.
inline constexpr double kFaceInViewDeg = 90.0;

/// Whether the face of `model` with outward normal n_O (its centre on the box surface)
/// is in view of a camera at p_WC: angle between the world normal and the direction to the
/// camera below kFaceInViewDeg.
bool FaceFacesCamera(const ModelSpec& model, const Eigen::Vector3d& normal_O,
                     const PoseVector& X_WO, const Eigen::Vector3d& p_WC);

/// Rotation angle between two (alpha, beta, gamma) orientations (rad, in [0, pi]).
double OrientationError(const PoseVector& a, const PoseVector& b);

/// The JSON text of a summary (keys as in the struct; null for absent values). Every key
/// is on its own line, indented by two spaces; the profile object's stages are on lines of
/// their own, indented by four (ProfileJson).
std::string ToJson(const RunSummary& summary);

}  // namespace nbv::experiments
