// F2 (calcExpectedEntropy, paper Sec. III-D, Eq. 16-19): the literal reference and the
// fast path.
//
// Fast-path approximations (each tested against the reference in
// tests/core/next_best_view_planner_test.cc):
//  A1 Cross-model correspondences are precomputed (FeatureIdentities) instead of running
//     the descriptor matcher on every simulated measurement D~.
//  A2 The likelihood p(D~ | M_j) = integral over bel_k+1,j (Eq. 10 inside F2 line 10) is
//     evaluated at the mean of bel_k+1,j with the particle spread folded into an
//     isotropic inflation of each feature's covariance (position variance plus rotation
//     variance times the feature's lever arm), instead of a sum over all particles. The
//     view-table bin of model j (hence its predicted visibility) is that of the mean.
//  A3 The simulated point noise enters through its covariance, not through a drawn value:
//     a detected feature contributes the Gaussian term at the offset between the source
//     model's and model j's predicted points (zero when both agree on the pose).
//  A4 D~ is drawn at fast_pose_samples particles of bel_k+1,i per source model, drawn
//     once per decision (the same particles and random-walk noise for every candidate and,
//     by common random numbers, for every model with the same belief). With the default
//     (100 = N) each sample has its own pose as in the reference; fewer poses are cheaper
//     but noisy wherever the pose uncertainty decides visibility. Samples whose poses
//     share a view-table bin share one precomputed list of detectable features.
//  A5 A feature identity owned by every model with the same contribution (within
//     fast_uninformative_tolerance_nats) adds the same constant to every log p(D~|M_j), so
//     it cancels in Eq. (8) and its detection is not drawn. The others touch only their
//     owners; the entropy of each posterior is updated from precomputed sums over all
//     models in O(touched models) (exact, with an O(models) fallback when cancellation
//     would lose precision). This is what makes a decision close to linear in the number
//     of models.
//  A6 Models with p_k,i < fast_prune_probability are not simulated as sources (their
//     share of Eq. 19 is dropped and the rest renormalised); they remain hypotheses M_j.
//  A7 With more than fast_max_sources models left, Eq. 19's sum over sources is estimated
//     from fast_max_sources draws among them in proportion to p_k,i (systematic sampling),
//     each drawn source weighted by its count: with many equally plausible models (a
//     64-box set at its uniform prior) the cost per candidate then grows with the models
//     a simulated feature touches (its owners), not also with the number of sources.
// And, for speed only (the same numbers to rounding): the contributions of a source's
// lists are computed in one vectorised batch (MeasurementModel::LogMatchTerms);
// a pose sample's bin is found from the camera centre rotated into it (CameraInObject)
// instead of the sample's whole pose; and the candidates are scored concurrently
// (NextBestViewPlanner::DoDecide), each on its own stream.
#include "expected_entropy.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "nbv/core/check.h"
#include "nbv/core/model_belief.h"
#include "nbv/core/pose_algebra.h"

namespace nbv::internal {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
// 3 log(2 pi), the normaliser of a 3-D Gaussian.
constexpr double kLog2Pi3 = 5.513631199228036;
// A predicted point not yet computed (FastExpectedEntropy::PredictedPoint).
constexpr double kNotComputed = std::numeric_limits<double>::infinity();

// The camera centre p_WC in the frame of X (+) (sigma .* z), without forming that pose:
// R^T (p_WC - t) with R = Exp(w) R_X, so R^T v = R_X^T Exp(-w) v (Rodrigues on v).
Eigen::Vector3d CameraInObject(const Eigen::Isometry3d& X, const Vector6d& sigma,
                               const Vector6d& z, const Eigen::Vector3d& p_WC) {
  const Vector6d tau = sigma.cwiseProduct(z);
  Eigen::Vector3d v = p_WC - (X.translation() + tau.head<3>());
  const Eigen::Vector3d w = tau.tail<3>();
  const double angle = w.norm();
  if (angle > 0.0) {
    const Eigen::Vector3d k = w / angle;
    const double cos_a = std::cos(angle), sin_a = std::sin(angle);
    v = v * cos_a - k.cross(v) * sin_a + k * (k.dot(v) * (1.0 - cos_a));
  }
  return X.linear().transpose() * v;
}

Vector6d StepSigma(const PoseFilterOptions& o, double horizon_s) {
  return (o.motion_sigma_per_sqrt_s.cwiseAbs2() * horizon_s + o.min_step_sigma.cwiseAbs2())
      .cwiseSqrt();
}

}  // namespace

int MostProbableInitializedModel(const MultiModelTracker& state) {
  int best = -1;
  for (int j = 0; j < state.num_models(); ++j) {
    if (!state.filter(j).initialized()) continue;
    if (best < 0 || state.belief().probability(j) > state.belief().probability(best)) best = j;
  }
  return best;
}

double PlanningEvidenceExponent(const MultiModelTracker& state, const CandidateAction& u) {
  const int best = MostProbableInitializedModel(state);
  return PlanningEvidenceExponent(state, u, best,
                                  best >= 0 ? state.filter(best).Mean() : Pose6{});
}

double PlanningEvidenceExponent(const MultiModelTracker& state, const CandidateAction& u,
                                int best, const Pose6& best_mean_X_WO) {
  const EvidenceWeightOptions& ev = state.options().evidence;
  if (!ev.enabled || best < 0) return 1.0;
  const ModelEntry& m = state.database().model(best);
  if (m.view_table.empty()) return 1.0;
  const Eigen::Isometry3d X_CO = u.X_WC.inverse() * best_mean_X_WO.ToIsometry();
  const double s2 = state.options().measurement.model_point_sigma_m *
                    state.options().measurement.model_point_sigma_m;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  const int bin = state.filter(best).measurement_model().ViewBin(X_CO);
  for (const ViewEntry& e : m.view_table.Entries(bin)) {
    const Eigen::Vector3d variance =
        e.sigma_C.cast<double>().cwiseAbs2() + Eigen::Vector3d::Constant(s2);
    information.diagonal() += static_cast<double>(e.detect_probability) * variance.cwiseInverse();
  }
  return CommonModeExponentFromInformation(information, ev.frame_position_sigma_m);
}

double PredictionHorizon(const CandidateAction& u, const NextBestViewPlannerOptions& options) {
  return std::max(u.duration_s, options.min_prediction_horizon_s);
}

// ---------------------------------------------------------------------------------------
// Reference: F2 line by line.

double ExpectedEntropyReference(const MultiModelTracker& state, const CandidateAction& u,
                                const NextBestViewPlannerOptions& options, std::mt19937_64& rng) {
  const int M = state.num_models();
  const ModelDatabase& db = state.database();
  const std::vector<double> log_p = state.belief().log_probabilities();
  const double horizon = PredictionHorizon(u, options);
  const Eigen::Isometry3d X_CW = u.X_WC.inverse();
  const double kappa = PlanningEvidenceExponent(state, u);

  // F2 line 4 for every model: bel_k+1,j, the predicted particle set (random walk). Every
  // model's prediction draws the same noise stream (common random numbers), so models
  // with identical beliefs keep identical predicted beliefs and Eq. (10)'s particle sums
  // differ only where the models differ.
  std::vector<std::vector<Eigen::Isometry3d>> X_CO(M);
  std::vector<std::vector<double>> log_w(M);
  const std::uint64_t prediction_seed = rng();
  for (int j = 0; j < M; ++j) {
    const PoseFilter& f = state.filter(j);
    if (!f.initialized()) continue;
    std::mt19937_64 prediction_rng(prediction_seed);
    for (size_t k = 0; k < f.particles().size(); ++k) {
      const Pose6 x =
          PoseFilter::RandomWalk(f.particles()[k], horizon, f.options(), prediction_rng);
      X_CO[j].push_back(X_CW * x.ToIsometry());
      log_w[j].push_back(std::log(f.weights()[k]));
    }
  }
  double weight_sum = 0.0;
  double H_plus = 0.0;
  std::vector<double> log_post(M);
  std::vector<double> terms;
  for (int i = 0; i < M; ++i) {  // line 2
    const PoseFilter& fi = state.filter(i);
    if (!fi.initialized()) continue;  // no pose: cannot simulate data from M_i
    const ModelEntry& mi = db.model(i);
    std::discrete_distribution<int> pick(fi.weights().begin(), fi.weights().end());
    double G = 0.0;  // line 3
    for (int n = 0; n < options.num_samples; ++n) {  // line 6
      // Line 8: D~ ~ p(D_k+1 | D_1:k, u, M_i): a particle of bel_k+1,i, then the view table.
      const int k = pick(rng);
      const auto sim = mi.view_table.Sample(X_CO[i][k], mi.points_O, rng);
      Measurement D;
      D.stamp_s = 0.0;
      std::vector<cv::Mat> rows;
      for (const SimulatedFeature& s : sim) {
        StereoFeature sf;
        sf.p_C = s.p_C;
        sf.cov_C = s.sigma_C.cwiseAbs2().asDiagonal();
        sf.cov_C += 1e-12 * Eigen::Matrix3d::Identity();
        D.features.push_back(sf);
        rows.push_back(mi.descriptors.row(s.feature));
      }
      if (!rows.empty()) cv::vconcat(rows, D.descriptors);
      // Lines 9-12: P(M_j | D_1:k, D~) for every model and its entropy.
      for (int j = 0; j < M; ++j) {
        const PoseFilter& fj = state.filter(j);
        const MeasurementModel& mm = fj.measurement_model();
        const PreparedMeasurement prep = mm.Prepare(D, state.matcher().MatchModel(D, j));
        double log_lik;
        if (!fj.initialized()) {
          log_lik = kappa * mm.ClutterOnlyLogLikelihood(prep);
        } else {
          terms.resize(X_CO[j].size());
          for (size_t q = 0; q < X_CO[j].size(); ++q) {
            terms[q] = log_w[j][q] + kappa * mm.LogLikelihood(prep, X_CO[j][q]);
          }
          log_lik = LogSumExp(terms);  // Eq. (10) over bel_k+1,j
        }
        log_post[j] = log_p[j] + log_lik;  // line 10 (eta_2 by normalising)
      }
      G += ModelBelief::EntropyBitsFromLog(log_post);  // lines 11, 13
    }
    G /= options.num_samples;                 // line 15
    const double p_i = std::exp(log_p[i]);
    H_plus += G * p_i;                        // line 16
    weight_sum += p_i;
  }
  if (weight_sum <= 0.0) return state.belief().EntropyBits();
  return H_plus / weight_sum;
}

// ---------------------------------------------------------------------------------------
// Fast path.

FastExpectedEntropy::FastExpectedEntropy(const MultiModelTracker& state,
                                         const NextBestViewPlannerOptions& options,
                                         std::mt19937_64& rng)
    : state_(&state), identities_(&state.database().feature_identities()), options_(options) {
  const int M = state.num_models();
  log_p_ = state.belief().log_probabilities();
  p_.resize(M);
  for (int j = 0; j < M; ++j) p_[j] = std::exp(log_p_[j]);
  initialized_.resize(M);
  measurement_models_.resize(M);
  points_O_.resize(M);
  for (int j = 0; j < M; ++j) {
    measurement_models_[j] = &state.filter(j).measurement_model();
    points_O_[j] = &state.database().model(j).points_O;
  }
  mean_.resize(M);
  var_position_.assign(M, 0.0);
  var_rotation_.assign(M, 0.0);
  pose_samples_.resize(M);
  unit_noise_.resize(M);
  const int S = options.fast_pose_samples;
  // Every model draws from the same stream (common random numbers): models with identical
  // beliefs get identical pose samples.
  const std::uint64_t pose_seed = rng();
  for (int j = 0; j < M; ++j) {
    const PoseFilter& f = state.filter(j);
    initialized_[j] = f.initialized();
    if (!f.initialized()) continue;
    std::mt19937_64 pose_rng(pose_seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const PoseFilter::Moments moments = f.MeanAndCovariance();
    mean_[j] = moments.mean;
    const Matrix6d& cov = moments.covariance;
    var_position_[j] = cov.topLeftCorner<3, 3>().trace() / 3.0;
    var_rotation_[j] = cov.bottomRightCorner<3, 3>().trace() / 3.0;
    // A4: systematic draws of S particles, with unit noise for the random walk.
    const auto& w = f.weights();
    std::uniform_real_distribution<double> u0(0.0, 1.0 / S);
    double pointer = u0(pose_rng), cumulative = w[0];
    size_t k = 0;
    for (int s = 0; s < S; ++s) {
      while (pointer > cumulative && k + 1 < w.size()) cumulative += w[++k];
      pose_samples_[j].push_back(f.particles()[k].ToIsometry());  // once, not per candidate
      Vector6d z;
      for (int a = 0; a < 6; ++a) z[a] = normal(pose_rng);
      unit_noise_[j].push_back(z);
      pointer += 1.0 / S;
    }
    if (p_[j] >= options.fast_prune_probability) {  // A6
      sources_.push_back(j);
      source_weights_.push_back(p_[j]);
      source_weight_sum_ += p_[j];
    }
  }
  if (static_cast<int>(sources_.size()) > options.fast_max_sources) SampleSources(rng);  // A7
}

void FastExpectedEntropy::SampleSources(std::mt19937_64& rng) {
  // Systematic sampling of B = fast_max_sources draws from the sources in proportion to
  // their p: pointers (u + b) / B, b = 0..B-1, over the cumulative shares. A source
  // drawn c times keeps weight c / B (a source of p above 1/B is drawn at least once).
  const int B = options_.fast_max_sources;
  std::vector<int> drawn;
  std::vector<double> weights;
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  double cumulative = 0.0;
  int b = 0;
  for (size_t k = 0; k < sources_.size() && b < B; ++k) {
    cumulative += source_weights_[k] / source_weight_sum_;
    int count = 0;
    while (b < B && (static_cast<double>(b) + u) / B < cumulative) {
      ++count;
      ++b;
    }
    if (k + 1 == sources_.size()) count += B - b;  // rounding: the rest go to the last
    if (count > 0) {
      drawn.push_back(sources_[k]);
      weights.push_back(static_cast<double>(count) / B);
    }
  }
  sources_ = std::move(drawn);
  source_weights_ = std::move(weights);
  source_weight_sum_ = 1.0;
}

// The per-candidate state of Evaluate: model j's predicted pose, bin and baseline under
// candidate u, and the caches its steps fill on first use.
struct FastExpectedEntropy::Candidate {
  double horizon = 0.0;
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  // the camera centre in W
  double log_c = 0.0;   // log density of an unmatched (clutter) point
  double kappa = 1.0;   // the simulated frame's evidence exponent
  std::vector<Eigen::Isometry3d> X_CO;  // [model] pose at the mean of bel_k+1,j (A2)
  std::vector<int> bin;                 // [model] its view-table bin
  std::vector<double> base;             // [model] b_j = log p_j + B_j
  // Predicted points X_CO^j p_O, computed on first use (most are never needed); a
  // model's vector is empty until then.
  std::vector<std::vector<Eigen::Vector3d>> mu;
  // Isotropic covariance inflation of model j's predicted points (A2).
  std::vector<double> inflate0, inflate_rot;
  // Sums over all hypotheses for the sparse entropy update (A5).
  double m0 = 0.0, Z0 = 0.0, S0 = 0.0, H_base_nats = 0.0;
  std::vector<double> exp_base;  // [model] exp(b_j - m0)
  // informative[identity]: -1 unknown, 0 no, 1 yes (A5).
  std::vector<signed char> informative;
  int num_initialized = 0;
};

// Contribution inputs of model j's feature g when D~ holds it at a point (A3); equal inputs
// give equal contributions, so they can skip the logs.
struct FastExpectedEntropy::MatchInputs {
  double hit_bonus;
  Eigen::Vector3d variance;
  Eigen::Vector3d d;
  bool operator==(const MatchInputs& o) const {
    return hit_bonus == o.hit_bonus && variance == o.variance && d == o.d;
  }
  // The Gaussian term's Mahalanobis square and the determinant of its diagonal covariance
  // (one log of the determinant, not one per axis: three variances of a point in m^2, each
  // at most kMaxSigmaM^2 plus the pose spread, are far from under- or overflow).
  double MahalanobisSq() const { return (d.array().square() / variance.array()).sum(); }
  double VarianceDet() const { return variance.prod(); }
};

// The informative entries of D~'s distribution at each pose sample of one source model.
struct FastExpectedEntropy::SourceEntries {
  struct Touch {
    int model;
    double delta;
  };
  struct Entry {
    std::uint64_t threshold;  // detected when a draw < threshold, i.e. P_d * 2^64
    int begin, end;           // range in `touches`
  };
  struct EntryList {
    int begin, end;           // range in `entries`
  };
  std::vector<Touch> touches;
  std::vector<Entry> entries;
  std::vector<EntryList> lists;     // one per view-table bin of the samples
  std::vector<int> list_of_sample;  // [sample] index into lists
  std::vector<int> list_of_bin;     // [bin] index into lists, -1 for none
  // Each touch's contribution inputs, scored in one batch (LogMatchTerms).
  std::vector<double> hit_bonus, mahalanobis_sq, variance_det;
};

// Per-draw scratch of the sparse entropy update, reused across sources.
struct FastExpectedEntropy::Scratch {
  explicit Scratch(int M) : accum(M, 0.0), touched(M, 0) {}
  std::vector<double> accum;
  std::vector<int> touched_list;
  std::vector<char> touched;
};

static_assert(std::mt19937_64::min() == 0 && std::mt19937_64::max() == ~0ull);

double FastExpectedEntropy::Evaluate(const CandidateAction& u, std::mt19937_64& rng) const {
  std::vector<std::mt19937_64> engine{rng};
  const double H_plus = EvaluateAll({&u}, &engine)[0];
  rng = engine[0];  // advanced as by the draws
  return H_plus;
}

std::vector<double> FastExpectedEntropy::EvaluateAll(
    const std::vector<const CandidateAction*>& candidates,
    std::vector<std::mt19937_64>* rngs) const {
  NBV_DEMAND(candidates.size() == rngs->size(),
             "FastExpectedEntropy::EvaluateAll: one engine per candidate");
  const size_t n = candidates.size();
  if (sources_.empty() || source_weight_sum_ <= 0.0) {
    return std::vector<double>(n, state_->belief().EntropyBits());
  }
  std::vector<Candidate> c;
  c.reserve(n);
  for (const CandidateAction* u : candidates) {
    c.push_back(PredictHypotheses(*u));
    InflatePointCovariances(&c.back());
    SumBaselines(&c.back());
  }
  SourceEntries entries;
  Scratch scratch(state_->num_models());
  std::vector<double> H_plus(n, 0.0);
  // Sources outer, candidates inner: a source's view table, points and pose samples stay
  // in the caches over all the candidates. Each candidate still takes its sources in
  // order on its own engine, so its E[H+] is the one it has alone, bit for bit.
  for (size_t k = 0; k < sources_.size(); ++k) {
    const int i = sources_[k];
    for (size_t m = 0; m < n; ++m) {
      ListInformativeEntries(i, &c[m], &entries);
      H_plus[m] +=
          SampleSourceEntropyNats(c[m], entries, &scratch, (*rngs)[m]) * source_weights_[k];
    }
  }
  for (double& h : H_plus) h = h / source_weight_sum_ / kLn2;
  return H_plus;
}

FastExpectedEntropy::Candidate FastExpectedEntropy::PredictHypotheses(
    const CandidateAction& u) const {
  const MultiModelTracker& state = *state_;
  const int M = state.num_models();
  Candidate c;
  c.horizon = PredictionHorizon(u, options_);
  c.X_CW = u.X_WC.inverse();
  c.p_WC = u.X_WC.translation();
  c.log_c = state.filter(0).measurement_model().log_unmatched();
  const int best = MostProbableInitializedModel(state);
  c.kappa = PlanningEvidenceExponent(state, u, best, best >= 0 ? mean_[best] : Pose6{});
  // Per hypothesis model j (A2): pose at the mean of bel_k+1,j, its bin, baseline B_j.
  c.X_CO.resize(M);
  c.bin.assign(M, 0);
  c.base.resize(M);
  c.mu.resize(M);
  for (int j = 0; j < M; ++j) {
    c.base[j] = log_p_[j];
    if (!initialized_[j]) continue;
    c.X_CO[j] = c.X_CW * mean_[j].ToIsometry();
    const MeasurementModel& mm = state.filter(j).measurement_model();
    c.bin[j] = mm.ViewBin(c.X_CO[j]);
    c.base[j] += c.kappa * mm.LogMissSum(c.bin[j]);
  }
  c.informative.assign(identities_->num_identities(), -1);
  for (int j = 0; j < M; ++j) c.num_initialized += initialized_[j] ? 1 : 0;
  return c;
}

void FastExpectedEntropy::InflatePointCovariances(Candidate* c) const {
  // Isotropic: position variance plus rotation variance times the squared lever arm, both
  // after the random walk (A2).
  const MultiModelTracker& state = *state_;
  const int M = state.num_models();
  const double s2_model = state.options().measurement.model_point_sigma_m *
                          state.options().measurement.model_point_sigma_m;
  c->inflate0.assign(M, 0.0);
  c->inflate_rot.assign(M, 0.0);
  for (int j = 0; j < M; ++j) {
    if (!initialized_[j]) continue;
    const Vector6d step = StepSigma(state.filter(j).options(), c->horizon);
    c->inflate0[j] = s2_model + var_position_[j] + step.head<3>().squaredNorm() / 3.0;
    c->inflate_rot[j] = var_rotation_[j] + step.tail<3>().squaredNorm() / 3.0;
  }
}

void FastExpectedEntropy::SumBaselines(Candidate* c) const {
  const int M = state_->num_models();
  c->m0 = *std::max_element(c->base.begin(), c->base.end());
  c->Z0 = 0.0;
  c->S0 = 0.0;
  c->exp_base.resize(M);
  for (int j = 0; j < M; ++j) {
    const double e = std::exp(c->base[j] - c->m0);
    c->exp_base[j] = e;
    c->Z0 += e;
    c->S0 += e * (c->base[j] - c->m0);
  }
  c->H_base_nats = std::log(c->Z0) - c->S0 / c->Z0;
}

const Eigen::Vector3d& FastExpectedEntropy::PredictedPoint(Candidate* c, int j, int g) const {
  // A model's cache is made on first use: most models' points are never needed, and the
  // caches of every candidate of a decision are alive at once (EvaluateAll).
  std::vector<Eigen::Vector3d>& mu = c->mu[j];
  if (mu.empty()) mu.assign(points_O_[j]->size(), Eigen::Vector3d::Constant(kNotComputed));
  Eigen::Vector3d& p = mu[g];
  if (p.x() == kNotComputed) p = c->X_CO[j] * (*points_O_[j])[g];
  return p;
}

// inline: ListInformativeEntries calls it for every owner of every listed entry, and the
// call returned its inputs through memory (2026-12-21: BM_DecisionFast/4 6.03-6.41 ->
// 5.73-6.14 ms, 64 models 122-125 -> 90 ms, 256 models 590-603 -> 427-430 ms).
inline FastExpectedEntropy::MatchInputs FastExpectedEntropy::MatchContributionInputs(
    Candidate* c, int j, int g, const Eigen::Vector3d& p, const Eigen::Vector3f& sigma) const {
  const double inflate = c->inflate0[j] + c->inflate_rot[j] * (*points_O_[j])[g].squaredNorm();
  MatchInputs in;
  in.hit_bonus = measurement_models_[j]->HitBonus(c->bin[j], g);
  in.variance = sigma.cast<double>().cwiseAbs2() + Eigen::Vector3d::Constant(inflate);
  in.d = p - PredictedPoint(c, j, g);
  return in;
}

double FastExpectedEntropy::MatchContribution(const Candidate& c, const MatchInputs& in) const {
  const double log_norm = -0.5 * (kLog2Pi3 + std::log(in.VarianceDet()));
  // Every model shares the measurement options, so model 0's density serves all.
  return measurement_models_[0]->LogMatchTerm(in.hit_bonus, in.MahalanobisSq(), log_norm) -
         c.log_c;
}

bool FastExpectedEntropy::IsInformative(Candidate* c, int identity,
                                        const Eigen::Vector3f& sigma) const {
  // Read for every entry of every list: the cached answer, decided on first use.
  const signed char flag = c->informative[identity];
  if (flag >= 0) return flag == 1;
  const bool result = DecideInformative(c, identity, sigma);
  c->informative[identity] = result ? 1 : 0;
  return result;
}

bool FastExpectedEntropy::DecideInformative(Candidate* c, int identity,
                                            const Eigen::Vector3f& sigma) const {
  // Decided at the probability-weighted consensus point (A5).
  // Owners are listed in model order; an identity is uninformative only when every
  // initialised model owns it exactly once and contributes the same.
  const auto& owners = identities_->owners[identity];
  bool result = true;
  if (static_cast<int>(owners.size()) == c->num_initialized) {
    bool distinct_initialized = true;
    Eigen::Vector3d consensus = Eigen::Vector3d::Zero();
    double wsum = 0.0;
    for (size_t k = 0; k < owners.size(); ++k) {
      const int j = owners[k].first;
      if (!initialized_[j] || (k > 0 && owners[k - 1].first == j)) {
        distinct_initialized = false;
        break;
      }
      consensus += p_[j] * PredictedPoint(c, j, owners[k].second);
      wsum += p_[j];
    }
    if (distinct_initialized && wsum > 0.0) {
      consensus /= wsum;
      const MatchInputs first =
          MatchContributionInputs(c, owners[0].first, owners[0].second, consensus, sigma);
      const double v0 = MatchContribution(*c, first);
      double lo = v0, hi = v0;
      for (size_t k = 1; k < owners.size(); ++k) {
        const MatchInputs in =
            MatchContributionInputs(c, owners[k].first, owners[k].second, consensus, sigma);
        if (in == first) continue;  // identical inputs, identical contribution
        const double v = MatchContribution(*c, in);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      result = hi - lo > options_.fast_uninformative_tolerance_nats;
    }
  }
  return result;
}

void FastExpectedEntropy::ListInformativeEntries(int i, Candidate* c, SourceEntries* out) const {
  // They depend on the pose only through its bin, so samples in one bin share one list.
  const MultiModelTracker& state = *state_;
  const FeatureIdentities& ids = *identities_;
  const ModelEntry& mi = state.database().model(i);
  const ViewTableGrid& grid = mi.view_table.grid();
  const ViewBinLocator& bins = measurement_models_[i]->view_bins();
  const int S = options_.fast_pose_samples;
  const Vector6d step = StepSigma(state.filter(i).options(), c->horizon);
  out->touches.clear();
  out->entries.clear();
  out->lists.clear();
  out->hit_bonus.clear();
  out->mahalanobis_sq.clear();
  out->variance_det.clear();
  out->list_of_sample.assign(S, -1);
  out->list_of_bin.assign(mi.view_table.empty() ? 1 : grid.num_bins(), -1);
  for (int s = 0; s < S; ++s) {
    const int b = mi.view_table.empty()
                      ? 0
                      : bins.BinOf(CameraInObject(pose_samples_[i][s], step, unit_noise_[i][s],
                                                  c->p_WC));
    int& list = out->list_of_bin[b];
    if (list < 0) {
      list = static_cast<int>(out->lists.size());
      SourceEntries::EntryList range{static_cast<int>(out->entries.size()), 0};
      for (const ViewEntry& e : mi.view_table.Entries(b)) {
        const int identity = ids.identity[i][e.feature];
        if (!IsInformative(c, identity, e.sigma_C)) continue;
        const Eigen::Vector3d p_i = PredictedPoint(c, i, e.feature);
        const double p = std::clamp(static_cast<double>(e.detect_probability), 0.0, 1.0);
        const std::uint64_t threshold =
            p >= 1.0 ? ~0ull : static_cast<std::uint64_t>(std::ldexp(p, 64));
        SourceEntries::Entry entry{threshold, static_cast<int>(out->touches.size()), 0};
        for (const auto& [j, g] : ids.owners[identity]) {
          if (!initialized_[j]) continue;
          const MatchInputs in = MatchContributionInputs(c, j, g, p_i, e.sigma_C);
          out->touches.push_back({j, 0.0});
          out->hit_bonus.push_back(in.hit_bonus);
          out->mahalanobis_sq.push_back(in.MahalanobisSq());
          out->variance_det.push_back(in.VarianceDet());
        }
        entry.end = static_cast<int>(out->touches.size());
        out->entries.push_back(entry);
      }
      range.end = static_cast<int>(out->entries.size());
      out->lists.push_back(range);
    }
    out->list_of_sample[s] = list;
  }
  // Every touch's contribution at once (A3): MatchContribution's, tempered by kappa.
  const auto n = static_cast<Eigen::Index>(out->touches.size());
  if (n == 0) return;
  using Map = Eigen::Map<const Eigen::ArrayXd>;
  const Eigen::ArrayXd log_norm = -0.5 * (kLog2Pi3 + Map(out->variance_det.data(), n).log());
  const Eigen::ArrayXd delta =
      c->kappa * (measurement_models_[0]->LogMatchTerms(Map(out->hit_bonus.data(), n),
                                                        Map(out->mahalanobis_sq.data(), n),
                                                        log_norm) -
                  c->log_c);
  for (Eigen::Index t = 0; t < n; ++t) out->touches[t].delta = delta[t];
}

double FastExpectedEntropy::SampleSourceEntropyNats(const Candidate& c,
                                                    const SourceEntries& entries,
                                                    Scratch* scratch, std::mt19937_64& rng) const {
  // Lines 6-15 of F2 for one source: draw the detections of D~, update the posterior's
  // entropy from the baseline sums in O(touched models) (A5).
  const int S = options_.fast_pose_samples;
  std::vector<double>& accum = scratch->accum;
  std::vector<int>& touched_list = scratch->touched_list;
  std::vector<char>& touched = scratch->touched;
  double G = 0.0;
  for (int n = 0; n < options_.num_samples; ++n) {
    const SourceEntries::EntryList& list = entries.lists[entries.list_of_sample[n % S]];
    if (list.begin == list.end) {
      G += c.H_base_nats;
      continue;
    }
    touched_list.clear();
    for (int k = list.begin; k < list.end; ++k) {
      const SourceEntries::Entry& e = entries.entries[k];
      if (rng() >= e.threshold) continue;
      for (int t = e.begin; t < e.end; ++t) {
        const SourceEntries::Touch& touch = entries.touches[t];
        if (!touched[touch.model]) {
          touched[touch.model] = 1;
          touched_list.push_back(touch.model);
          accum[touch.model] = 0.0;
        }
        accum[touch.model] += touch.delta;
      }
    }
    if (touched_list.empty()) {
      G += c.H_base_nats;
      continue;
    }
    double m = c.m0;
    for (int j : touched_list) m = std::max(m, c.base[j] + accum[j]);
    const double scale = std::exp(c.m0 - m);
    double Z = c.Z0 * scale;
    double Sm = scale * (c.S0 + (c.m0 - m) * c.Z0);
    double removed = 0.0;
    for (int j : touched_list) {
      const double lb = c.base[j] - m, ll = c.base[j] + accum[j] - m;
      const double eb = c.exp_base[j] * scale, el = std::exp(ll);
      Z += el - eb;
      Sm += el * ll - eb * lb;
      removed += eb;
    }
    double h;
    if (Z < 1e-9 * removed || !(Z > 0.0)) {
      // Cancellation would lose precision: recompute over every model.
      std::vector<double> l(c.base);
      for (int j : touched_list) l[j] += accum[j];
      h = ModelBelief::EntropyBitsFromLog(l) * kLn2;
    } else {
      h = std::log(Z) - Sm / Z;
    }
    G += std::max(0.0, h);
    for (int j : touched_list) touched[j] = 0;
  }
  return G / options_.num_samples;
}

}  // namespace nbv::internal
