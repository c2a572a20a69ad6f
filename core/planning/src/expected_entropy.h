#pragma once

#include <random>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "nbv/core/action_space.h"
#include "nbv/core/model_database.h"
#include "nbv/core/model_matcher.h"
#include "nbv/core/multi_model_tracker.h"
#include "nbv/core/next_best_view_planner.h"

namespace nbv::internal {

/// The predicted-belief horizon of a candidate (s).
double PredictionHorizon(const CandidateAction& u, const NextBestViewPlannerOptions& options);

/// F2 exactly as written (reference mode).
/// The evidence exponent kappa (EvidenceWeightOptions) of the frame the planner simulates
/// at candidate u: from the view-table entries of the most probable initialised model's
/// bin at the mean of its predicted belief, each point's information weighted by its
/// detection probability. 1 with evidence weighting off or no initialised model. Both F2
/// paths use it, so a future frame is worth what the tracker will count it as (a new view,
/// nu = 1).
double PlanningEvidenceExponent(const MultiModelTracker& state, const CandidateAction& u);
/// The same with the most probable initialised model (-1: none) and its mean pose given,
/// as the fast path computes them once per decision.
double PlanningEvidenceExponent(const MultiModelTracker& state, const CandidateAction& u,
                                int best, const Pose6& best_mean_X_WO);
/// The most probable initialised model, -1 if none.
int MostProbableInitializedModel(const MultiModelTracker& state);

double ExpectedEntropyReference(const MultiModelTracker& state, const CandidateAction& u,
                                const NextBestViewPlannerOptions& options, std::mt19937_64& rng);

/// F2's fast path for one recognition state; Evaluate() per candidate, or EvaluateAll().
class FastExpectedEntropy {
 public:
  /// Draws the source pose samples (shared by every candidate: common random numbers).
  /// Reads the cross-model feature identities of the state's database.
  FastExpectedEntropy(const MultiModelTracker& state, const NextBestViewPlannerOptions& options,
                      std::mt19937_64& rng);
  /// E[H+] (bits) for candidate u.
  double Evaluate(const CandidateAction& u, std::mt19937_64& rng) const;
  /// E[H+] (bits) for each candidate, candidate m on engine (*rngs)[m]: each value is
  /// Evaluate's on that engine, bit for bit, computed source by source over all the
  /// candidates (a source's data then stays in the caches).
  std::vector<double> EvaluateAll(const std::vector<const CandidateAction*>& candidates,
                                  std::vector<std::mt19937_64>* rngs) const;

 private:
  // Evaluate's steps, in order (expected_entropy.cc); the state of one candidate lives in
  // a Candidate, the entries of one source model in a SourceEntries.
  struct Candidate;
  struct MatchInputs;
  struct SourceEntries;
  struct Scratch;
  /// Model j's pose at the mean of bel_k+1,j under u, its bin and baseline b_j (A2).
  Candidate PredictHypotheses(const CandidateAction& u) const;
  /// The isotropic inflation of each model's predicted point covariances (A2).
  void InflatePointCovariances(Candidate* c) const;
  /// The sums over all hypotheses that the sparse entropy update starts from (A5).
  void SumBaselines(Candidate* c) const;
  /// Model j's predicted point g in C, cached in c.
  const Eigen::Vector3d& PredictedPoint(Candidate* c, int j, int g) const;
  /// The contribution (relative to clutter) of model j's feature g detected at p_C with
  /// per-axis noise sigma (A3): its inputs, then its value.
  MatchInputs MatchContributionInputs(Candidate* c, int j, int g, const Eigen::Vector3d& p_C,
                                      const Eigen::Vector3f& sigma) const;
  double MatchContribution(const Candidate& c, const MatchInputs& in) const;
  /// Whether a feature identity changes the posterior (A5), cached in c: DecideInformative
  /// on first use.
  bool IsInformative(Candidate* c, int identity, const Eigen::Vector3f& sigma) const;
  bool DecideInformative(Candidate* c, int identity, const Eigen::Vector3f& sigma) const;
  /// D~'s informative entries at each pose sample of source model i (A4, A5).
  void ListInformativeEntries(int i, Candidate* c, SourceEntries* out) const;
  /// G / num_samples of F2 for one source (nats): the mean entropy of the posterior over
  /// num_samples draws of D~.
  double SampleSourceEntropyNats(const Candidate& c, const SourceEntries& entries,
                                 Scratch* scratch, std::mt19937_64& rng) const;

  const MultiModelTracker* state_;
  const FeatureIdentities* identities_;
  NextBestViewPlannerOptions options_;
  std::vector<double> log_p_;
  std::vector<double> p_;
  std::vector<char> initialized_;       // [model] (char, not a bit vector: read per entry)
  // [model] the filter's measurement model and the model's points, looked up once.
  std::vector<const MeasurementModel*> measurement_models_;
  std::vector<const std::vector<Eigen::Vector3d>*> points_O_;
  std::vector<Pose6> mean_;             // [model]
  std::vector<double> var_position_;    // [model] isotropic position variance (m^2)
  std::vector<double> var_rotation_;    // [model] isotropic rotation-vector variance (rad^2)
  std::vector<std::vector<Eigen::Isometry3d>> pose_samples_;  // [model][s]
  std::vector<std::vector<Vector6d>> unit_noise_;   // [model][s]
  /// A7: replaces sources_ by fast_max_sources draws in proportion to their weights.
  void SampleSources(std::mt19937_64& rng);

  std::vector<int> sources_;            // models simulated as the source of D~
  std::vector<double> source_weights_;  // [k] the share of sources_[k] in Eq. 19 (A6, A7)
  double source_weight_sum_ = 0.0;
};

}  // namespace nbv::internal
