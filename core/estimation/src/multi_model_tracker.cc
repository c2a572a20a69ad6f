#include "nbv/core/multi_model_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/laplace_proposal.h"
#include "nbv/core/progressive_correction.h"
#include "nbv/core/shared_term_likelihoods.h"

namespace nbv {

void MultiModelTrackerOptions::Validate() const {
  ThrowUnlessInBounds(*this, "MultiModelTrackerOptions.");
  measurement.Validate();  // its check across fields
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whether two models' prepared terms are the same term by term: the same measured features,
// in the same order, matched to features of one term class (SharedTermLikelihoods::
// TermClasses: the same point, hit bonuses, grid and measurement scalars), and the same
// number of unmatched features.
bool SameTerms(const PreparedMeasurement& a, const std::vector<int>& classes_a,
               const PreparedMeasurement& b, const std::vector<int>& classes_b) {
  if (a.matched.size() != b.matched.size() || a.num_unmatched != b.num_unmatched) return false;
  for (size_t t = 0; t < a.matched.size(); ++t) {
    if (a.matched[t].measured != b.matched[t].measured ||
        classes_a[a.matched[t].model_feature] != classes_b[b.matched[t].model_feature]) {
      return false;
    }
  }
  return true;
}
const ModelDatabase& Validated(const ModelDatabase& db, const MultiModelTrackerOptions& o) {
  db.Validate();
  o.Validate();
  return db;
}
}  // namespace

MultiModelTracker::MultiModelTracker(const ModelDatabase& database,
                                     const MultiModelTrackerOptions& options)
    : database_(&Validated(database, options)),
      options_(options),
      matcher_(database, options.matcher),
      belief_(database.priors(), options.probability_floor),
      motion_noise_(options.motion_noise) {
  for (int i = 0; i < database.num_models(); ++i) {
    const std::uint64_t seed =
        options_.common_random_numbers ? options_.seed : options_.seed + static_cast<std::uint64_t>(i);
    filters_.emplace_back(database.model(i), options_.filter, options_.measurement, seed);
  }
  last_log_likelihoods_.assign(database.num_models(), 0.0);
  last_detection_log_likelihoods_.assign(database.num_models(), kNaN);
  last_num_matches_.assign(database.num_models(), 0);
  last_ess_.assign(database.num_models(), 0.0);
  shared_rng_.seed(options_.seed ^ 0x5eedc0ffee123457ull);
  if (options_.identity_matching) matcher_.UseIdentities();
  if (options_.pose_common_mode_marginal && !options_.shared_support) {
    throw std::invalid_argument(
        "MultiModelTrackerOptions: pose_common_mode_marginal = true needs shared_support = true");
  }
  if (!options_.pose_negative_information && options_.measurement.negative_information) {
    if (!options_.shared_support) {
      throw std::invalid_argument(
          "MultiModelTrackerOptions: pose_negative_information = false (the default) needs "
          "shared_support = true; without shared support set pose_negative_information = true");
    }
    split_pose_likelihood_ = true;
  }
  if (options_.shared_support && options_.share_identical_terms) {
    term_classes_ =
        SharedTermLikelihoods::TermClasses(MeasurementModels(), database.feature_identities());
  }
  // The filters predict with the estimator's prior until the tracked motion replaces it.
  ApplyMotionNoise();
}

double MultiModelTracker::Update(const Measurement& measurement, const Eigen::Isometry3d& X_WC) {
  return Update(measurement, matcher_.Match(measurement), X_WC);
}

double MultiModelTracker::Update(const Measurement& measurement,
                                 const std::vector<std::vector<FeatureMatch>>& matches,
                                 const Eigen::Isometry3d& X_WC) {
  if (static_cast<int>(matches.size()) != num_models()) {
    throw std::invalid_argument("MultiModelTracker::Update: " + std::to_string(matches.size()) +
                                " match lists for " + std::to_string(num_models()) + " models");
  }
  if (!std::isfinite(measurement.stamp_s)) {
    throw std::invalid_argument("MultiModelTracker::Update: measurement stamp is not finite");
  }
  if (last_stamp_s_ >= 0.0 && measurement.stamp_s < last_stamp_s_) {
    std::ostringstream os;
    os << "MultiModelTracker::Update: measurement stamp " << measurement.stamp_s
       << " s is before the previous one (" << last_stamp_s_ << " s)";
    throw std::invalid_argument(os.str());
  }
  const double dt = last_stamp_s_ >= 0.0 ? measurement.stamp_s - last_stamp_s_ : 0.0;
  const double tau = EvidenceExponent(measurement, matches, X_WC);
  const double kappa = last_kappa_;
  std::vector<double> log_likelihoods(num_models());
  if (options_.shared_support) {
    log_likelihoods = SharedUpdate(measurement, matches, X_WC, dt, kappa, tau);  // F1 lines 3-5
  } else {
    for (int i = 0; i < num_models(); ++i) {
      filters_[i].Predict(dt);                                            // F1 line 3, Eq. (11)
      log_likelihoods[i] = filters_[i].Update(measurement, matches[i], X_WC, kappa, tau,  // 4-5
                                              PoseCommonVariance());
    }
  }
  for (int i = 0; i < num_models(); ++i) {
    last_num_matches_[i] = static_cast<int>(matches[i].size());
  }
  belief_.Update(log_likelihoods);  // F1 line 6, Eq. (7)
  for (int i = 0; i < num_models(); ++i) {
    last_ess_[i] = !filters_[i].initialized() ? 0.0
                   : options_.shared_support  ? filters_[i].EffectiveSampleSize()
                                              : filters_[i].last_update_ess();
  }
  if (options_.shared_support && shared_initialized_) SharedResample();
  // The particle sets are final for this frame: their moments once, for every reader.
  for (PoseFilter& f : filters_) f.StoreMoments();
  last_log_likelihoods_ = log_likelihoods;
  last_stamp_s_ = measurement.stamp_s;
  ++num_updates_;
  RememberView(X_WC);
  if (last_X_WO_) AdaptMotionNoise(measurement.stamp_s, *last_X_WO_, last_X_WO_variance_);
  return belief_.EntropyBits();  // F1 line 7, Eq. (4)
}

double MultiModelTracker::EvidenceExponent(const Measurement& measurement,
                                           const std::vector<std::vector<FeatureMatch>>& matches,
                                           const Eigen::Isometry3d& X_WC) {
  last_kappa_ = 1.0;
  last_evidence_kappa_ = 1.0;
  last_nu_ = 1.0;
  if (!options_.evidence.enabled) return 1.0;
  // kappa: from the points that carry pose information under some model (the union of
  // the matched measured features), the same for every model.
  std::vector<char> used(measurement.features.size(), 0);
  std::vector<Eigen::Matrix3d> covariances;
  for (const auto& list : matches) {
    for (const FeatureMatch& m : list) {
      if (m.measured < 0 || m.measured >= static_cast<int>(used.size()) || used[m.measured]) continue;
      used[m.measured] = 1;
      covariances.push_back(measurement.features[m.measured].cov_C);
    }
  }
  const double s = options_.measurement.model_point_sigma_m;
  const Eigen::Matrix3d information = FrameTranslationInformation(covariances, s * s);
  last_kappa_ = CommonModeExponentFromInformation(
      information, options_.evidence.pose_frame_position_sigma_m);
  last_evidence_kappa_ =
      CommonModeExponentFromInformation(information, options_.evidence.frame_position_sigma_m);
  // nu: the view of the object against the previous frame's, at the most probable model's
  // pose estimate (with shared support every model's particles are the same). Nothing
  // has moved the particles since the last update, so that estimate is last_X_WO_.
  if (last_X_WO_) {
    const Eigen::Isometry3d X_WO = last_X_WO_->ToIsometry();
    last_nu_ = ViewNovelty(X_WC.inverse() * X_WO, measurement.stamp_s,
                           last_X_WC_.inverse() * X_WO, last_stamp_s_, options_.evidence);
  }
  return last_evidence_kappa_ * last_nu_;
}

void MultiModelTracker::RememberView(const Eigen::Isometry3d& X_WC) {
  // The view this frame's evidence was counted for, at the updated estimate: the next
  // frame's nu is measured against it (also right after a (re-)initialisation).
  const int best = belief_.MostLikely();
  if (filters_[best].initialized()) {
    const PoseFilter::Moments moments = filters_[best].MeanAndCovariance();
    last_X_WO_ = moments.mean;
    last_X_WO_variance_ = moments.covariance.diagonal().cwiseMax(0.0);
  } else {
    last_X_WO_.reset();
  }
  last_X_WC_ = X_WC;
}

void MultiModelTracker::AdaptMotionNoise(double stamp_s, const Pose6& X_WO,
                                         const Vector6d& variance) {
  if (!options_.adapt_motion_noise) return;
  motion_noise_.Observe(stamp_s, X_WO, variance);
  ApplyMotionNoise();
}

void MultiModelTracker::ApplyMotionNoise() {
  if (!options_.adapt_motion_noise) return;
  const Vector6d sigma =
      options_.filter.motion_sigma_per_sqrt_s.cwiseMax(motion_noise_.SigmaPerSqrtS());
  for (PoseFilter& f : filters_) f.set_motion_sigma_per_sqrt_s(sigma);
}

const PoseFilter& MultiModelTracker::filter(int model) const {
  if (model < 0 || model >= num_models()) {
    throw std::invalid_argument("MultiModelTracker: model index " + std::to_string(model) +
                                " out of range");
  }
  return filters_[model];
}

PoseFilter& MultiModelTracker::mutable_filter(int model) {
  return const_cast<PoseFilter&>(static_cast<const MultiModelTracker*>(this)->filter(model));
}

ModelEstimate MultiModelTracker::Estimate(int model) const {
  const PoseFilter& f = filter(model);
  ModelEstimate e;
  e.initialized = f.initialized();
  if (e.initialized) {
    const PoseFilter::Moments moments = f.MeanAndCovariance();
    e.mean_X_WO = moments.mean;
    e.covariance = moments.covariance;
  }
  e.probability = belief_.probability(model);
  e.log_likelihood = last_log_likelihoods_[model];
  e.num_matches = last_num_matches_[model];
  e.effective_sample_size = last_ess_[model];
  return e;
}


std::vector<double> MultiModelTracker::SharedUpdate(
    const Measurement& measurement, const std::vector<std::vector<FeatureMatch>>& matches,
    const Eigen::Isometry3d& X_WC, double dt_s, double kappa, double tau) {
  const int n_models = num_models();
  std::vector<PreparedMeasurement> prepared;
  prepared.reserve(n_models);
  for (int i = 0; i < n_models; ++i) {
    prepared.push_back(filters_[i].measurement_model().Prepare(measurement, matches[i]));
  }
  std::vector<double> log_l(n_models);
  last_detection_log_likelihoods_.assign(
      n_models, options_.measurement.negative_information ? kNaN : 0.0);
  // A support (re-)initialised this frame is spread about a RANSAC hypothesis kept as one
  // particle, which in 6-D is closer than any draw; correcting in steps would resample it
  // away (a kidnapped box was then tracked 2 cm and 0.12 rad off for 10 s), so that frame
  // takes Eq. (12) in one step.
  bool initialized_now = !shared_initialized_;
  if (!shared_initialized_) {
    if (!SharedInitialize(measurement, matches, X_WC, /*only_if_lost=*/false)) {
      // No pose hypothesis yet: under every model every feature is clutter (Eq. 10 with
      // nothing to integrate over).
      for (int i = 0; i < n_models; ++i) {
        log_l[i] = tau * filters_[i].measurement_model().ClutterOnlyLogLikelihood(prepared[i]);
      }
      return log_l;
    }
  } else {
    // Eq. (11), once for all models: the same random walk moves the common support; each
    // model keeps its own weights, so bel_k,i = sum_p w_i,p delta(X - X_p).
    std::vector<Pose6> support = filters_[0].particles();
    for (Pose6& x : support) x = PoseFilter::RandomWalk(x, dt_s, filters_[0].options(), shared_rng_);
    for (int i = 0; i < n_models; ++i) filters_[i].SetParticles(support, filters_[i].weights());
  }
  // Eq. (12) with the frame's common-mode exponent kappa: bel_k,i(X_p) ~ w_i,p p(D_k|X_p)^kappa
  // (every frame observes where the object is now); Eq. (10) with tau = kappa_e nu (kappa_e
  // the evidence's common-mode exponent):
  // p(D_k | M_i) = sum_p w_i,p p(D_k | X_p, M_i)^tau (a view's evidence on which model it
  // is counts once, however many frames repeat it). See EvidenceWeightOptions.
  // ll: what the particles are weighted with (Eq. 12); ll_evidence: what Eq. (10)'s
  // marginal integrates (the same, unless the pose update leaves out the detection terms).
  std::vector<std::vector<double>> ll(n_models), ll_full(n_models), log_prior(n_models);
  // The likelihood without the detection terms, for last_detection_log_likelihoods (split:
  // the pose update's ll itself, or with the marginal its own vector).
  std::vector<std::vector<double>> ll_without(n_models);
  const bool split = split_pose_likelihood_;
  const std::vector<std::vector<double>>& ll_evidence =
      split || options_.pose_common_mode_marginal ? ll_full : ll;
  // evidence_too = false: only what the weights take (the evidence is of the predicted
  // support and is not computed again after a resampling step).
  // pose_common_mode_marginal: the weights take the likelihood with the common error
  // marginalised, in full (kappa = 1); the evidence is as before.
  const bool marginal = options_.pose_common_mode_marginal;
  const double common_variance = PoseCommonVariance();
  if (marginal) kappa = 1.0;
  // share_identical_terms: the terms several models share are evaluated once for all (with
  // the marginal, those of the evidence's likelihood; the marginal's own terms are each
  // model's, as its common shift is).
  std::optional<SharedTermLikelihoods> shared_terms;
  if (!term_classes_.empty()) shared_terms.emplace(MeasurementModels(), term_classes_, prepared);
  // With the marginal: a model whose matched terms are an earlier model's, term by term
  // (the same measured features matched, in the same order, to features of the same term
  // classes; the same unmatched count), has that model's marginal at every particle, when
  // the marginal leaves out the detection terms (or there are none): it is copied, not
  // computed again. On box4 that is every model whenever only shared faces are in view.
  std::vector<int> marginal_of(n_models);
  for (int i = 0; i < n_models; ++i) {
    marginal_of[i] = i;
    if (!marginal || term_classes_.empty() || (!split && options_.measurement.negative_information)) {
      continue;
    }
    for (int k = 0; k < i && marginal_of[i] == i; ++k) {
      if (marginal_of[k] == k && SameTerms(prepared[k], term_classes_[k], prepared[i], term_classes_[i])) {
        marginal_of[i] = k;
      }
    }
  }
  auto evaluate = [&](bool evidence_too) {
    if (shared_terms && !marginal) {
      if (!split) {
        shared_terms->Evaluate(filters_[0].particles(), X_WC, &ll, nullptr);
      } else {
        shared_terms->Evaluate(filters_[0].particles(), X_WC, evidence_too ? &ll_full : nullptr, &ll);
      }
      return;
    }
    if (marginal && evidence_too && shared_terms) {
      shared_terms->Evaluate(filters_[0].particles(), X_WC, &ll_full, split ? &ll_without : nullptr);
    }
    for (int i = 0; i < n_models; ++i) {
      if (marginal) {
        if (evidence_too && !shared_terms) {
          ll_full[i] = filters_[i].ParticleLogLikelihoods(prepared[i], X_WC,
                                                          split ? &ll_without[i] : nullptr);
        }
        ll[i] = marginal_of[i] != i ? ll[marginal_of[i]]
                                    : filters_[i].ParticleCommonModeMarginalLogLikelihoods(
                                          prepared[i], X_WC, common_variance, !split);
      } else if (!split) {
        ll[i] = filters_[i].ParticleLogLikelihoods(prepared[i], X_WC);
      } else if (evidence_too) {
        ll_full[i] = filters_[i].ParticleLogLikelihoods(prepared[i], X_WC, &ll[i]);
      } else {
        ll[i] = filters_[i].ParticleLogLikelihoodsWithoutDetection(prepared[i], X_WC);
      }
    }
  };
  auto weigh = [&](bool uniform_prior) {
    evaluate(/*evidence_too=*/true);
    for (int i = 0; i < n_models; ++i) {
      const std::vector<double>& w = filters_[i].weights();
      const double log_n = std::log(static_cast<double>(w.size()));
      log_prior[i].resize(w.size());
      std::vector<double> log_evidence(w.size());
      for (size_t p = 0; p < w.size(); ++p) {
        log_prior[i][p] = uniform_prior ? -log_n : std::log(w[p]);
        log_evidence[p] = tau * ll_evidence[i][p] + log_prior[i][p];
      }
      log_l[i] = LogSumExp(log_evidence);
      if (split) {
        const std::vector<double>& without = marginal ? ll_without[i] : ll[i];
        double detection = 0.0;
        for (size_t p = 0; p < w.size(); ++p) {
          const double prior = uniform_prior ? 1.0 / static_cast<double>(w.size()) : w[p];
          detection += prior * (ll_evidence[i][p] - without[p]);
        }
        last_detection_log_likelihoods_[i] = tau * detection;
      }
      filters_[i].SetParticles(filters_[i].particles(), TemperedWeights(log_prior[i], ll[i], kappa));
    }
  };
  weigh(false);
  if (options_.filter.reinitialize_when_lost &&
      SharedInitialize(measurement, matches, X_WC, /*only_if_lost=*/true)) {
    ++num_shared_reinitializations_;
    // The jump to the new hypothesis is no motion of the object; the motion learned so
    // far stays (resetting it kept a filter that re-initialises often at the floor).
    motion_noise_.Restart();
    weigh(true);  // this frame's evidence under the new support
    initialized_now = true;
  }
  // Eq. (12) in steps (progressive_correction.h) when one step would leave the common
  // support too few particles. The criterion and the resampling between steps are of the
  // defensive mixture SharedResample draws from, with this frame's posterior model
  // probabilities; the marginals above are of the predicted support and stay.
  // A frame that (re-)initialised the support takes Eq. (12) in one step instead, on a
  // support drawn from Laplace's approximation of the hypothesis model's posterior
  // (laplace_initial_proposal): on the spread itself one step leaves the weight on the
  // hypothesis particle alone. The evidence above stays that of the spread.
  if (initialized_now && options_.laplace_initial_proposal) {
    const int b = hypothesis_model_;
    const Vector6d spread = filters_[b].options().init_spread;
    // The support set to `poses` (uniform weights) and every model's likelihood there as
    // the weights take it, into ll (`evaluate`); restored below if there is no proposal.
    const std::vector<Pose6> support = filters_[0].particles();
    std::vector<std::vector<double>> weights(n_models);
    for (int i = 0; i < n_models; ++i) weights[i] = filters_[i].weights();
    auto evaluate_at = [&](const std::vector<Pose6>& poses) {
      const std::vector<double> uniform(poses.size(), 1.0);
      for (int i = 0; i < n_models; ++i) filters_[i].SetParticles(poses, uniform);
      evaluate(/*evidence_too=*/false);
    };
    auto pose_ll = [&](const std::vector<Pose6>& poses) {
      evaluate_at(poses);
      return ll[b];
    };
    // Steps of a hundredth of the spread: 0.1-0.8 mm and mrad, under the posterior's sd.
    const std::optional<LaplaceApproximation> laplace =
        (spread.array() > 0.0).all()
            ? LaplacePosterior(hypothesis_, hypothesis_, spread, kappa, 0.01 * spread, pose_ll)
            : std::nullopt;
    if (laplace) {
      const ProposalDraws draws = DrawGaussianProposal(
          *laplace, hypothesis_, spread, static_cast<int>(support.size()), shared_rng_);
      evaluate_at(draws.poses);
      for (int i = 0; i < n_models; ++i) {
        filters_[i].SetParticles(draws.poses,
                                 TemperedWeights(draws.log_prior_over_proposal, ll[i], kappa));
      }
    } else {
      for (int i = 0; i < n_models; ++i) filters_[i].SetParticles(support, weights[i]);
    }
  }
  last_correction_steps_ = 1;
  if (!options_.filter.progressive_correction || initialized_now) return log_l;
  ModelBelief posterior = belief_;
  posterior.Update(log_l);
  const std::vector<double> c = MixtureCoefficients(posterior.Probabilities());
  last_correction_steps_ = RunProgressiveCorrection(
      &log_prior, &ll, c, kappa, options_.filter.max_correction_steps,
      options_.filter.correction_ess_fraction,
      [&](double phi) {
        for (int i = 0; i < n_models; ++i) {
          filters_[i].SetParticles(filters_[i].particles(), TemperedWeights(log_prior[i], ll[i], phi));
        }
      },
      [&] {
        ResampleSupport(c);
        for (int i = 0; i < n_models; ++i) {
          const std::vector<double>& w = filters_[i].weights();
          for (size_t p = 0; p < w.size(); ++p) log_prior[i][p] = std::log(w[p]);
        }
        evaluate(/*evidence_too=*/false);
      });
  return log_l;
}

std::vector<const MeasurementModel*> MultiModelTracker::MeasurementModels() const {
  std::vector<const MeasurementModel*> models;
  for (const PoseFilter& f : filters_) models.push_back(&f.measurement_model());
  return models;
}

int MultiModelTracker::num_reinitializations() const {
  if (options_.shared_support) return num_shared_reinitializations_;
  int n = 0;
  for (const PoseFilter& f : filters_) n += f.num_reinitializations();
  return n;
}

bool MultiModelTracker::SharedInitialize(const Measurement& measurement,
                                         const std::vector<std::vector<FeatureMatch>>& matches,
                                         const Eigen::Isometry3d& X_WC, bool only_if_lost) {
  // The hypothesis comes from the model with the most matches (the first on ties).
  int best = 0;
  for (int i = 1; i < num_models(); ++i) {
    if (matches[i].size() > matches[best].size()) best = i;
  }
  const int num_matched = static_cast<int>(matches[best].size());
  if (num_matched < options_.filter.min_hypothesis_inliers) return false;
  const PreparedMeasurement prepared =
      filters_[best].measurement_model().Prepare(measurement, matches[best]);
  // Lost: even the set's most probable particle, allowed the frame's common translation
  // error (EvidenceWeightOptions), explains fewer than lost_inlier_fraction of the matches,
  // and a RANSAC hypothesis explains twice as many: PoseFilter's own check, on the model
  // with the most matches. (The weighted mean tested against the points' own covariances,
  // as before 2026-12-20, called precise points lost whenever the mean was off by its own
  // uncertainty or the common error: the synthetic world's moving object re-initialised in
  // 64% of its frames, 5% now.)
  const double common_variance = PoseCommonVariance();
  int top_inliers = 0;
  if (only_if_lost && !filters_[best].LooksLost(prepared, X_WC, common_variance, &top_inliers)) {
    return false;
  }
  PoseFilter probe = filters_[best];  // RANSAC on a copy: the filters stay as they are
  if (only_if_lost) {
    const auto X_WO = probe.BetterHypothesis(prepared, X_WC, common_variance, top_inliers);
    if (!X_WO) return false;
    probe.Initialize(Pose6::FromIsometry(*X_WO));
  } else if (!probe.InitializeFromMeasurement(prepared, X_WC)) {
    return false;
  }
  const std::vector<double> uniform(probe.particles().size(), 1.0);
  for (int i = 0; i < num_models(); ++i) filters_[i].SetParticles(probe.particles(), uniform);
  shared_initialized_ = true;
  hypothesis_model_ = best;
  hypothesis_ = probe.particles()[0];  // PoseFilter::Initialize keeps the hypothesis there
  return true;
}

std::vector<double> MultiModelTracker::MixtureCoefficients(
    const std::vector<double>& probability) const {
  // The defensive mixture q = 1/2 sum_i P_i bel_i + 1/2 mean_i bel_i: the common support
  // follows the probable models but keeps particles where every model's belief lives.
  const double n_models = static_cast<double>(num_models());
  std::vector<double> c(probability.size());
  for (size_t i = 0; i < c.size(); ++i) c[i] = 0.5 * probability[i] + 0.5 / n_models;
  return c;
}

void MultiModelTracker::SharedResample() {
  const std::vector<double> c = MixtureCoefficients(belief_.Probabilities());
  std::vector<std::vector<double>> w(num_models());
  for (int i = 0; i < num_models(); ++i) w[i] = filters_[i].weights();
  const double ess = EffectiveSampleSize(MixtureWeights(w, c));
  if (ess >= options_.filter.resample_ess_fraction * static_cast<double>(w[0].size())) return;
  ResampleSupport(c);
}

void MultiModelTracker::ResampleSupport(const std::vector<double>& c) {
  const int n_models = num_models();
  std::vector<std::vector<double>> w(n_models);
  for (int i = 0; i < n_models; ++i) w[i] = filters_[i].weights();
  const std::vector<double> q = MixtureWeights(w, c);
  const size_t n = q.size();
  // Systematic resampling from q; each model's weights become bel_i / q at the draws.
  const std::vector<int> index = PoseFilter::SystematicResample(q, static_cast<int>(n), shared_rng_);
  std::vector<Pose6> support(n);
  for (size_t k = 0; k < n; ++k) support[k] = filters_[0].particles()[index[k]];
  PoseFilter::Regularize(filters_[0].particles(), q, filters_[0].options(), &support, shared_rng_);
  for (int i = 0; i < n_models; ++i) {
    std::vector<double> resampled(n);
    double total = 0.0;
    for (size_t k = 0; k < n; ++k) {
      resampled[k] = w[i][index[k]] / q[index[k]];
      total += resampled[k];
    }
    if (!(total > 0.0)) resampled.assign(n, 1.0);
    filters_[i].SetParticles(support, std::move(resampled));
  }
}

}  // namespace nbv
