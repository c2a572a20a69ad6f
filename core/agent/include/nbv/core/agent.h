#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

#include "nbv/core/action_planner.h"
#include "nbv/core/agent_records.h"
#include "nbv/core/backend.h"
#include "nbv/core/detection_region.h"
#include "nbv/core/model_database.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/stage_times.h"
#include "nbv/core/stereo_feature_extractor.h"

namespace nbv {

struct AgentOptions {
  double duration_s = 300.0;  ///< stop when the backend's clock passes this (s), > 0
  /// Frames observed after an action has finished before the next decision: the paper
  /// plans "once the robot has completed the prior sensing action" (Sec. IV-B); the filters
  /// first take in the new view. >= 0.
  int settle_frames = 2;
  /// Save the left image with each decision (Fig. 3 shows it).
  bool keep_decision_images = true;
  /// Not owned; when set, Step() adds the wall time of each stage to it: "camera" (Grab),
  /// "perception" (D_k: "perception/detection", "perception/stereo_matching", then
  /// "perception/database_matching"), "f1" (the filters and probabilities), "frame_record"
  /// (the record's estimates) and "decisions" (the planner; those that evaluated Eq. 19's
  /// E[H+] for at least one candidate also as "decisions/expected_entropy"). Results are the same with or
  /// without it; the observer's own time is the observer's to measure.
  StageTimes* stage_times = nullptr;
  /// Detect only where the belief predicts the object (DetectionRegionOptions). A repeated
  /// full-frame pass is timed as "perception/full_frame_retry" (its detection and matching
  /// also count in "perception/detection" and "perception/stereo_matching").
  DetectionRegionOptions roi;

  /// Throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// Receives the agent's records as they happen (the run directory writes them).
class AgentObserver {
 public:
  virtual ~AgentObserver() = default;
  virtual void OnFrame(const FrameRecord& record) {}
  /// `left` is the left image the decision was made on.
  virtual void OnDecision(const DecisionRecord& record, const cv::Mat& left) {}
  /// Right after OnFrame, what the frame's record was computed from: the stereo pair, the
  /// measurement D_k given to F1, its matches to every model (matches[i] for model i, as
  /// F1 used them) and the camera pose X_WC (from odometry) it was taken at. For observers
  /// that keep the frames (the run viewer's images and features).
  virtual void OnMeasurement(const FrameRecord& record, const StereoFrame& frame,
                             const Measurement& measurement,
                             const std::vector<std::vector<FeatureMatch>>& matches,
                             const Eigen::Isometry3d& X_WC) {}
};

/// The loop of DESIGN's data flow, identical for every backend: every frame, grab a stereo
/// pair, extract D_k, read odometry, run F1 (every model's filter and probability); when
/// the robot is idle (and has settled), let the planner decide (Algorithm 1 for the
/// information-gain planner) and execute u*. The robot's motors are stopped on every way
/// out of Run(), an exception included.
///
/// The agent owns the recognition state (the MultiModelTracker: one pose filter per model
/// and the model probabilities, updated by F1 each frame); the planner is a strategy that
/// reads it.
class Agent {
 public:
  /// Builds the tracker on `database` with `tracker_options` (throws
  /// std::invalid_argument for either being invalid). `backend`, `extractor`, `database`
  /// and `planner` must outlive the agent.
  Agent(Backend& backend, const StereoFeatureExtractor& extractor,
        const ModelDatabase& database, const MultiModelTrackerOptions& tracker_options,
        ActionPlanner& planner, const AgentOptions& options);

  /// Why Run returned.
  enum class RunEnd {
    kDuration,  ///< the clock passed duration_s (or the backend ran out of frames)
    kStopped,   ///< `stop` was true before a frame
    kDone,      ///< `done()` was true after a frame (that frame's decision included)
  };
  /// Runs frames until the clock passes duration_s, `stop` becomes true (checked before
  /// every frame) or `done` (if given) returns true (checked after every frame).
  RunEnd Run(AgentObserver* observer, const std::atomic<bool>* stop = nullptr,
             const std::function<bool()>& done = {});

  /// One frame of the loop (for tests and for callers that drive the loop themselves).
  /// Returns false when the duration has passed.
  bool Step(AgentObserver* observer);

  /// The recognition state after the last frame.
  const MultiModelTracker& tracker() const { return tracker_; }
  int frames() const { return frames_; }
  int decisions() const { return decisions_; }
  /// Frames whose features came from a region pass (options.roi) without a full-frame
  /// retry, and the region of the last frame (nullopt: full-frame).
  int region_frames() const { return region_frames_; }
  const std::optional<StereoRegion>& last_region() const { return last_region_; }
  /// Region passes repeated full-frame (too few matches: options.roi.min_matches).
  int full_frame_retries() const { return full_frame_retries_; }

  /// The region options.roi gives for a camera at X_WC with the tracker's belief now (in
  /// Step: after the last frame; the object's motion since is margin_px's to cover): the
  /// models at least roi.min_probability probable and with a pose estimate, as
  /// PredictStereoRegion. nullopt when none is (or when it gives none).
  std::optional<StereoRegion> PredictRegion(const Eigen::Isometry3d& X_WC) const;

 private:
  FrameRecord MakeFrameRecord(const Measurement& measurement, const Odometry& odometry) const;

  Backend& backend_;
  const StereoFeatureExtractor& extractor_;
  MultiModelTracker tracker_;
  ActionPlanner& planner_;
  AgentOptions options_;
  int frames_ = 0;
  int decisions_ = 0;
  int idle_frames_ = 0;
  bool acting_ = false;
  std::vector<Eigen::AlignedBox3d> boxes_O_;  // FeatureBoundingBoxes of the database
  int frames_since_full_frame_ = 0;
  int region_frames_ = 0;
  int full_frame_retries_ = 0;
  std::optional<StereoRegion> last_region_;
};

}  // namespace nbv
