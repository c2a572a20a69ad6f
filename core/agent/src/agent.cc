#include "nbv/core/agent.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "nbv/core/pose6.h"
#include "nbv/core/ring_follower.h"

namespace nbv {
namespace {

// Number of different poses among the particles (exact equality: resampling copies).
int DistinctPoses(const std::vector<Pose6>& particles) {
  std::vector<std::array<double, 6>> poses;
  poses.reserve(particles.size());
  for (const Pose6& p : particles) poses.push_back({p.x, p.y, p.z, p.alpha, p.beta, p.gamma});
  std::sort(poses.begin(), poses.end());
  return static_cast<int>(std::unique(poses.begin(), poses.end()) - poses.begin());
}

}  // namespace

void AgentOptions::Validate() const {
  if (!(duration_s > 0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("AgentOptions.duration_s = " + std::to_string(duration_s) +
                                " must be > 0");
  }
  if (settle_frames < 0) {
    throw std::invalid_argument("AgentOptions.settle_frames = " +
                                std::to_string(settle_frames) + " must be >= 0");
  }
  roi.Validate();
}

Agent::Agent(Backend& backend, const StereoFeatureExtractor& extractor,
             const ModelDatabase& database, const MultiModelTrackerOptions& tracker_options,
             ActionPlanner& planner, const AgentOptions& options)
    : backend_(backend),
      extractor_(extractor),
      tracker_(database, tracker_options),
      planner_(planner),
      options_(options),
      boxes_O_(FeatureBoundingBoxes(database)) {
  options_.Validate();
}

std::optional<StereoRegion> Agent::PredictRegion(const Eigen::Isometry3d& X_WC) const {
  std::vector<PredictedObject> objects;
  for (int i = 0; i < tracker_.num_models(); ++i) {
    const ModelEstimate e = tracker_.Estimate(i);
    if (!e.initialized || e.probability < options_.roi.min_probability) continue;
    objects.push_back({boxes_O_[i], e.mean_X_WO.ToIsometry(), e.covariance});
  }
  return PredictStereoRegion(objects, X_WC, backend_.camera().calibration(), options_.roi);
}

FrameRecord Agent::MakeFrameRecord(const Measurement& measurement,
                                   const Odometry& odometry) const {
  FrameRecord r;
  r.frame = frames_;
  r.stamp_s = measurement.stamp_s;
  r.features = static_cast<int>(measurement.features.size());
  r.ring_angle_rad = odometry.ring_angle_rad;
  const auto X_WO = backend_.TrueX_WO();
  if (X_WO) r.true_X_WO = Pose6::FromIsometry(*X_WO).ToVector();
  if (const auto X_WB = backend_.TrueX_WB()) {
    const Eigen::Isometry3d true_X_WC = *X_WB * backend_.X_BC();
    r.true_X_WC = Pose6::FromIsometry(true_X_WC).ToVector();
    r.true_ring_angle_rad = RingFollower::RingAngle(*X_WB, odometry.ring_angle_rad);
    if (X_WO) {
      const Eigen::Isometry3d odometry_X_WC = odometry.X_WB * backend_.X_BC();
      r.reference_X_WO =
          Pose6::FromIsometry(odometry_X_WC * true_X_WC.inverse() * *X_WO).ToVector();
    }
  }
  r.entropy_bits = tracker_.entropy_bits();
  for (int i = 0; i < tracker_.num_models(); ++i) {
    const ModelEstimate e = tracker_.Estimate(i);
    ModelEstimateRecord m;
    m.probability = e.probability;
    m.matches = e.num_matches;
    if (e.initialized) {
      m.mean_X_WO = e.mean_X_WO.ToVector();
      m.stddev_X_WO = e.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
      m.covariance_X_WO = e.covariance;
      const PoseFilter& filter = tracker_.filter(i);
      m.effective_sample_size = e.effective_sample_size;  // before resampling
      m.particles = static_cast<int>(filter.particles().size());
      m.distinct_particles = DistinctPoses(filter.particles());
    } else {
      m.mean_X_WO.setConstant(std::nan(""));
      m.stddev_X_WO.setConstant(std::nan(""));
      m.covariance_X_WO.setConstant(std::nan(""));
      m.effective_sample_size = std::nan("");
    }
    r.models.push_back(m);
  }
  return r;
}

bool Agent::Step(AgentObserver* observer) {
  MobileBase& base = backend_.base();
  // Stop before grabbing a frame past the end (a recording has none to give).
  if (frames_ > 0 && backend_.clock().Now() >= options_.duration_s - 1e-9) return false;
  StageTimes* times = options_.stage_times;
  const StereoFrame frame = [&] {
    const ScopedStageTimer timer(times, "camera");
    return backend_.camera().Grab();
  }();
  if (frame.stamp_s > options_.duration_s) return false;
  const Odometry odometry = base.GetOdometry();
  const Eigen::Isometry3d X_WC = odometry.X_WB * backend_.X_BC();
  Measurement measurement;
  std::vector<std::vector<FeatureMatch>> matches;
  {
    const ScopedStageTimer timer(times, "perception");
    const StereoCalibration& calibration = backend_.camera().calibration();
    const auto extract = [&](const std::optional<StereoRegion>& region) {
      measurement = extractor_.Extract(frame, calibration, times, region);
      const ScopedStageTimer matching(times, "perception/database_matching");
      matches = tracker_.matcher().Match(measurement);
    };
    last_region_.reset();
    if (options_.roi.enabled && frames_ > 0 &&
        frames_since_full_frame_ + 1 < options_.roi.full_frame_every) {
      last_region_ = PredictRegion(X_WC);
    }
    extract(last_region_);
    if (last_region_) {
      size_t most = 0;
      for (const auto& m : matches) most = std::max(most, m.size());
      if (most < static_cast<size_t>(options_.roi.min_matches)) {
        const ScopedStageTimer retry(times, "perception/full_frame_retry");
        last_region_.reset();
        ++full_frame_retries_;
        extract(std::nullopt);
      }
    }
    if (last_region_) {
      ++frames_since_full_frame_;
      ++region_frames_;
    } else {
      frames_since_full_frame_ = 0;
    }
  }
  {
    const ScopedStageTimer timer(times, "f1");
    tracker_.Update(measurement, matches, X_WC);  // F1 (calcCurrentEntropy)
  }

  FrameRecord record = [&] {
    const ScopedStageTimer timer(times, "frame_record");
    return MakeFrameRecord(measurement, odometry);
  }();
  const bool idle = base.IsIdle();
  record.robot_idle = idle;
  if (observer != nullptr) observer->OnFrame(record);
  if (observer != nullptr) observer->OnMeasurement(record, frame, measurement, matches, X_WC);
  ++frames_;

  if (!idle) {
    idle_frames_ = 0;
    return true;
  }
  if (acting_) {
    acting_ = false;
    idle_frames_ = 0;
  }
  if (idle_frames_++ < options_.settle_frames && decisions_ > 0) return true;

  const StageTimes::Clock::time_point decision_start =
      times != nullptr ? StageTimes::Clock::now() : StageTimes::Clock::time_point{};
  const Decision decision = planner_.Decide(tracker_, odometry);
  if (times != nullptr) {
    const StageTimes::Clock::duration elapsed = StageTimes::Clock::now() - decision_start;
    times->Add("decisions", elapsed);
    // A decision that evaluated F2 for no candidate (every one unwinnable once H_k = 0, or
    // a baseline's pick) takes next to nothing; their mean would hide what a decision
    // with F2 costs, so those are timed again as a part of their own.
    if (std::any_of(decision.expected_entropy_bits.begin(), decision.expected_entropy_bits.end(),
                    [](double h) { return std::isfinite(h); })) {
      times->Add("decisions/expected_entropy", elapsed);
    }
  }
  DecisionRecord d;
  d.decision = decisions_;
  d.frame = record.frame;
  d.stamp_s = record.stamp_s;
  d.planner = decision.planner;
  d.ring_angle_rad = odometry.ring_angle_rad;
  d.entropy_bits = decision.current_entropy_bits;
  for (const CandidateAction& c : decision.candidates) {
    d.candidate_angles_rad.push_back(c.ring.target_angle_rad);
    d.candidate_p_WC.push_back(c.X_WC.translation());
  }
  d.information_gain_bits = decision.information_gain_bits;
  d.chosen = decision.chosen;
  if (decision.has_action() && decision.action().travel_m > 1e-9) {
    d.action = decision.action().ring;
    base.Execute(d.action);
    acting_ = true;
  }
  idle_frames_ = 0;
  ++decisions_;
  if (observer != nullptr) observer->OnDecision(d, frame.left);
  return true;
}

Agent::RunEnd Agent::Run(AgentObserver* observer, const std::atomic<bool>* stop,
                         const std::function<bool()>& done) {
  const StopMotorsOnExit guard(backend_.base());
  while (true) {
    if (stop != nullptr && stop->load()) return RunEnd::kStopped;
    if (!Step(observer)) return RunEnd::kDuration;
    if (done && done()) return RunEnd::kDone;
  }
}

}  // namespace nbv
