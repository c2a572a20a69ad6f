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
//  A4 D~ is drawn at fast_pose_samples particles of bel_k+1,i per source model (the same
//     particles and noise for every candidate: common random numbers), not at a fresh
//     particle per sample.
//  A5 A feature identity owned by every model with the same contribution (within
//     fast_uninformative_tolerance_nats) adds the same constant to every log p(D~|M_j), so
//     it cancels in Eq. (8) and its detection is not drawn. The others touch only their
//     owners; the entropy of each posterior is updated from precomputed sums over all
//     models in O(touched models) (exact, with an O(models) fallback when cancellation
//     would lose precision). This is what makes a decision close to linear in the number
//     of models.
//  A6 Models with p_k,i < fast_prune_probability are not simulated as sources (their
//     share of Eq. 19 is dropped and the rest renormalised); they remain hypotheses M_j.
#include "expected_entropy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "nbv/core/check.h"
#include "nbv/core/model_belief.h"

namespace nbv::internal {
namespace {

constexpr double kLn2 = 0.69314718055994530942;

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

Pose6 AddScaled(const Pose6& p, const Vector6d& sigma, const Vector6d& z) {
  Vector6d v = p.ToVector() + sigma.cwiseProduct(z);
  Pose6 out = Pose6::FromVector(v);
  out.alpha = WrapAngle(out.alpha);
  out.beta = WrapAngle(out.beta);
  out.gamma = WrapAngle(out.gamma);
  return out;
}

Vector6d StepSigma(const PoseFilterOptions& o, double horizon_s) {
  return (o.motion_sigma_per_sqrt_s.cwiseAbs2() * horizon_s + o.min_step_sigma.cwiseAbs2())
      .cwiseSqrt();
}

}  // namespace

FeatureIdentities ComputeFeatureIdentities(const ModelDatabase& db, const ModelMatcher& matcher) {
  FeatureIdentities out;
  out.identity.resize(db.num_models());
  bool all_labelled = true;
  for (const ModelEntry& m : db.models()) {
    for (int l : m.labels) all_labelled = all_labelled && l >= 0;
  }
  if (all_labelled) {
    std::unordered_map<int, int> dense;
    for (int i = 0; i < db.num_models(); ++i) {
      const ModelEntry& m = db.model(i);
      for (int f = 0; f < m.num_features(); ++f) {
        auto [it, inserted] = dense.emplace(m.labels[f], static_cast<int>(out.owners.size()));
        if (inserted) out.owners.emplace_back();
        out.identity[i].push_back(it->second);
        out.owners[it->second].emplace_back(i, f);
      }
    }
    return out;
  }
  std::vector<int> offset(db.num_models() + 1, 0);
  for (int i = 0; i < db.num_models(); ++i) offset[i + 1] = offset[i] + db.model(i).num_features();
  UnionFind uf(offset.back());
  for (int i = 0; i < db.num_models(); ++i) {
    for (int j = i + 1; j < db.num_models(); ++j) {
      for (const FeatureMatch& m : matcher.MatchDescriptors(db.model(i).descriptors, j)) {
        uf.Unite(offset[i] + m.measured, offset[j] + m.model_feature);
      }
    }
  }
  std::unordered_map<int, int> dense;
  for (int i = 0; i < db.num_models(); ++i) {
    for (int f = 0; f < db.model(i).num_features(); ++f) {
      const int root = uf.Find(offset[i] + f);
      auto [it, inserted] = dense.emplace(root, static_cast<int>(out.owners.size()));
      if (inserted) out.owners.emplace_back();
      out.identity[i].push_back(it->second);
      out.owners[it->second].emplace_back(i, f);
    }
  }
  return out;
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
          log_lik = mm.ClutterOnlyLogLikelihood(prep);
        } else {
          terms.resize(X_CO[j].size());
          for (size_t q = 0; q < X_CO[j].size(); ++q) {
            terms[q] = log_w[j][q] + mm.LogLikelihood(prep, X_CO[j][q]);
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
                                         const FeatureIdentities& identities,
                                         const NextBestViewPlannerOptions& options,
                                         std::mt19937_64& rng)
    : state_(&state), identities_(&identities), options_(options) {
  const int M = state.num_models();
  NBV_DEMAND(static_cast<int>(identities.identity.size()) == M,
             "feature identities were computed for another database");
  log_p_ = state.belief().log_probabilities();
  p_.resize(M);
  for (int j = 0; j < M; ++j) p_[j] = std::exp(log_p_[j]);
  initialized_.resize(M);
  mean_.resize(M);
  var_position_.assign(M, 0.0);
  var_rotation_.assign(M, 0.0);
  pose_samples_.resize(M);
  unit_noise_.resize(M);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int S = options.fast_pose_samples;
  for (int j = 0; j < M; ++j) {
    const PoseFilter& f = state.filter(j);
    initialized_[j] = f.initialized();
    if (!f.initialized()) continue;
    mean_[j] = f.Mean();
    const Matrix6d cov = f.Covariance();
    var_position_[j] = cov.topLeftCorner<3, 3>().trace() / 3.0;
    var_rotation_[j] = cov.bottomRightCorner<3, 3>().trace() / 3.0;
    // A4: systematic draws of S particles, with unit noise for the random walk.
    const auto& w = f.weights();
    std::uniform_real_distribution<double> u0(0.0, 1.0 / S);
    double pointer = u0(rng), cumulative = w[0];
    size_t k = 0;
    for (int s = 0; s < S; ++s) {
      while (pointer > cumulative && k + 1 < w.size()) cumulative += w[++k];
      pose_samples_[j].push_back(f.particles()[k]);
      Vector6d z;
      for (int a = 0; a < 6; ++a) z[a] = normal(rng);
      unit_noise_[j].push_back(z);
      pointer += 1.0 / S;
    }
    if (p_[j] >= options.fast_prune_probability) {  // A6
      sources_.push_back(j);
      source_weight_sum_ += p_[j];
    }
  }
}

double FastExpectedEntropy::Evaluate(const CandidateAction& u, std::mt19937_64& rng) const {
  const MultiModelTracker& state = *state_;
  const ModelDatabase& db = state.database();
  const FeatureIdentities& ids = *identities_;
  const int M = state.num_models();
  if (sources_.empty() || source_weight_sum_ <= 0.0) return state.belief().EntropyBits();
  const double horizon = PredictionHorizon(u, options_);
  const Eigen::Isometry3d X_CW = u.X_WC.inverse();
  const double log_c = state.filter(0).measurement_model().log_clutter();
  const double s2_model = state.options().measurement.model_point_sigma_m *
                          state.options().measurement.model_point_sigma_m;

  // Per hypothesis model j (A2): pose at the mean of bel_k+1,j, its bin, baseline B_j and
  // predicted points.
  std::vector<Eigen::Isometry3d> X_CO(M);
  std::vector<int> bin(M, 0);
  std::vector<double> base(M);  // b_j = log p_j + B_j
  std::vector<std::vector<Eigen::Vector3d>> mu(M);
  for (int j = 0; j < M; ++j) {
    base[j] = log_p_[j];
    if (!initialized_[j]) continue;
    X_CO[j] = X_CW * mean_[j].ToIsometry();
    const MeasurementModel& mm = state.filter(j).measurement_model();
    bin[j] = db.model(j).view_table.grid().BinOfRelativePose(X_CO[j]);
    base[j] += mm.LogMissSum(bin[j]);
    const auto& pts = db.model(j).points_O;
    mu[j].resize(pts.size());
    for (size_t g = 0; g < pts.size(); ++g) mu[j][g] = X_CO[j] * pts[g];
  }
  // Covariance inflation of model j's predicted points (A2): isotropic, position variance
  // plus rotation variance times the squared lever arm, both after the random walk.
  std::vector<double> inflate0(M, 0.0), inflate_rot(M, 0.0);
  for (int j = 0; j < M; ++j) {
    if (!initialized_[j]) continue;
    const Vector6d step = StepSigma(state.filter(j).options(), horizon);
    inflate0[j] = s2_model + var_position_[j] + step.head<3>().squaredNorm() / 3.0;
    inflate_rot[j] = var_rotation_[j] + step.tail<3>().squaredNorm() / 3.0;
  }
  // Contribution (relative to clutter) of model j's feature g when D~ holds it at `p`
  // with per-axis noise sigma (A3).
  auto delta = [&](int j, int g, const Eigen::Vector3d& p, const Eigen::Vector3f& sigma) {
    const MeasurementModel& mm = state.filter(j).measurement_model();
    const double inflate = inflate0[j] + inflate_rot[j] * db.model(j).points_O[g].squaredNorm();
    const Eigen::Vector3d d = p - mu[j][g];
    double m2 = 0.0, log_det = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double v = static_cast<double>(sigma[k]) * sigma[k] + inflate;
      m2 += d[k] * d[k] / v;
      log_det += std::log(v);
    }
    const double log_norm = -0.5 * (3.0 * std::log(2.0 * M_PI) + log_det);
    return mm.HitBonus(bin[j], g) + mm.LogMatchDensity(m2, log_norm) - log_c;
  };

  // Precomputed sums over all hypotheses for the sparse entropy update (A5).
  const double m0 = *std::max_element(base.begin(), base.end());
  double Z0 = 0.0, S0 = 0.0;
  for (int j = 0; j < M; ++j) {
    const double e = std::exp(base[j] - m0);
    Z0 += e;
    S0 += e * (base[j] - m0);
  }
  const double H_base_nats = std::log(Z0) - S0 / Z0;

  // Informative identities (A5): decided at the probability-weighted consensus point.
  // informative[u]: -1 unknown, 0 no, 1 yes.
  std::vector<signed char> informative(ids.num_identities(), -1);
  int num_initialized = 0;
  for (int j = 0; j < M; ++j) num_initialized += initialized_[j] ? 1 : 0;
  auto is_informative = [&](int identity, const Eigen::Vector3f& sigma) -> bool {
    signed char& flag = informative[identity];
    if (flag >= 0) return flag == 1;
    // Owners are listed in model order; an identity is uninformative only when every
    // initialised model owns it exactly once and contributes the same.
    const auto& owners = ids.owners[identity];
    bool result = true;
    if (static_cast<int>(owners.size()) == num_initialized) {
      bool distinct_initialized = true;
      Eigen::Vector3d consensus = Eigen::Vector3d::Zero();
      double wsum = 0.0;
      for (size_t k = 0; k < owners.size(); ++k) {
        const int j = owners[k].first;
        if (!initialized_[j] || (k > 0 && owners[k - 1].first == j)) {
          distinct_initialized = false;
          break;
        }
        consensus += p_[j] * mu[j][owners[k].second];
        wsum += p_[j];
      }
      if (distinct_initialized && wsum > 0.0) {
        consensus /= wsum;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const auto& [j, g] : owners) {
          const double v = delta(j, g, consensus, sigma);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        result = hi - lo > options_.fast_uninformative_tolerance_nats;
      }
    }
    flag = result ? 1 : 0;
    return result;
  };

  struct Touch {
    int model;
    double delta;
  };
  struct Entry {
    float probability;
    std::vector<Touch> touches;
  };
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> accum(M, 0.0);
  std::vector<int> touched_list;
  std::vector<char> touched(M, 0);
  double H_plus = 0.0;
  const int S = options_.fast_pose_samples;
  for (int i : sources_) {
    const ModelEntry& mi = db.model(i);
    const PoseFilterOptions& fo = state.filter(i).options();
    const Vector6d step = StepSigma(fo, horizon);
    // The informative entries of D~'s distribution at each source pose sample.
    std::vector<std::vector<Entry>> entries(S);
    for (int s = 0; s < S; ++s) {
      const Pose6 x = AddScaled(pose_samples_[i][s], step, unit_noise_[i][s]);
      const Eigen::Isometry3d X_CO_i = X_CW * x.ToIsometry();
      for (const ViewEntry& e : mi.view_table.Lookup(X_CO_i)) {
        const int identity = ids.identity[i][e.feature];
        if (!is_informative(identity, e.sigma_C)) continue;
        const Eigen::Vector3d p_i = X_CO[i] * mi.points_O[e.feature];
        Entry entry{e.detect_probability, {}};
        for (const auto& [j, g] : ids.owners[identity]) {
          if (!initialized_[j]) continue;
          entry.touches.push_back({j, delta(j, g, p_i, e.sigma_C)});
        }
        entries[s].push_back(std::move(entry));
      }
    }
    double G = 0.0;
    for (int n = 0; n < options_.num_samples; ++n) {
      const auto& list = entries[n % S];
      if (list.empty()) {
        G += H_base_nats;
        continue;
      }
      touched_list.clear();
      for (const Entry& e : list) {
        if (uniform(rng) >= e.probability) continue;
        for (const Touch& t : e.touches) {
          if (!touched[t.model]) {
            touched[t.model] = 1;
            touched_list.push_back(t.model);
            accum[t.model] = 0.0;
          }
          accum[t.model] += t.delta;
        }
      }
      if (touched_list.empty()) {
        G += H_base_nats;
        continue;
      }
      double m = m0;
      for (int j : touched_list) m = std::max(m, base[j] + accum[j]);
      const double scale = std::exp(m0 - m);
      double Z = Z0 * scale;
      double Sm = scale * (S0 + (m0 - m) * Z0);
      double removed = 0.0;
      for (int j : touched_list) {
        const double lb = base[j] - m, ll = base[j] + accum[j] - m;
        const double eb = std::exp(lb), el = std::exp(ll);
        Z += el - eb;
        Sm += el * ll - eb * lb;
        removed += eb;
      }
      double h;
      if (Z < 1e-9 * removed || !(Z > 0.0)) {
        // Cancellation would lose precision: recompute over every model.
        std::vector<double> l(base);
        for (int j : touched_list) l[j] += accum[j];
        h = ModelBelief::EntropyBitsFromLog(l) * kLn2;
      } else {
        h = std::log(Z) - Sm / Z;
      }
      G += std::max(0.0, h);
      for (int j : touched_list) touched[j] = 0;
    }
    H_plus += (G / options_.num_samples) * p_[i];
  }
  return H_plus / source_weight_sum_ / kLn2;
}

}  // namespace nbv::internal
