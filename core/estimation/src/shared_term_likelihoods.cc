#include "nbv/core/shared_term_likelihoods.h"

#include <algorithm>
#include <map>
#include <utility>

#include "nbv/core/check.h"
#include "nbv/core/log_add_exp_sum.h"

namespace nbv {
namespace {

const ViewTableGrid* GridOf(const MeasurementModel& m) {
  return m.model().view_table.empty() ? nullptr : &m.model().view_table.grid();
}

// Both models have a view table on the same grid.
bool SameGrid(const MeasurementModel& a, const MeasurementModel& b) {
  const ViewTableGrid* ga = GridOf(a);
  const ViewTableGrid* gb = GridOf(b);
  return ga != nullptr && gb != nullptr && *ga == *gb;
}

// Whether models a and b score a term alike: the same view grid (or none) and the same
// measurement scalars (the tracker builds every model from one MeasurementModelOptions).
bool SameScoring(const MeasurementModel& a, const MeasurementModel& b) {
  const bool no_tables = GridOf(a) == nullptr && GridOf(b) == nullptr;
  if (!no_tables && !SameGrid(a, b)) return false;
  return a.log_clutter() == b.log_clutter() && a.log_unmatched() == b.log_unmatched() &&
         a.options().symmetric_outliers == b.options().symmetric_outliers &&
         a.options().outlier_probability == b.options().outlier_probability &&
         a.options().model_point_sigma_m == b.options().model_point_sigma_m;
}

int NumBins(const MeasurementModel& m) {
  const ViewTableGrid* g = GridOf(m);
  return g == nullptr ? 1 : g->num_bins();
}

// Model a's feature f and model b's feature g give the same term for a measured feature.
bool SameTerm(const MeasurementModel& a, int f, const MeasurementModel& b, int g) {
  if (!(a.model().points_O[f] == b.model().points_O[g])) return false;
  const int bins = NumBins(a);
  for (int bin = 0; bin < bins; ++bin) {
    if (a.HitBonus(bin, f) != b.HitBonus(bin, g)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::vector<int>> SharedTermLikelihoods::TermClasses(
    const std::vector<const MeasurementModel*>& models, const FeatureIdentities& identities) {
  const int n_models = static_cast<int>(models.size());
  std::vector<std::vector<int>> classes(n_models);
  int next = 0;
  for (int i = 0; i < n_models; ++i) {
    classes[i].resize(models[i]->model().num_features());
    for (int& c : classes[i]) c = next++;
  }
  if (static_cast<int>(identities.owners.size()) == 0) return classes;
  NBV_DEMAND(static_cast<int>(identities.identity.size()) == n_models,
             "SharedTermLikelihoods::TermClasses: identities of another database");
  std::vector<std::vector<char>> same_scoring(n_models, std::vector<char>(n_models, 0));
  for (int i = 0; i < n_models; ++i) {
    for (int j = 0; j < n_models; ++j) same_scoring[i][j] = SameScoring(*models[i], *models[j]);
  }
  // Each owner of an identity joins the class of the first earlier owner it agrees with.
  for (const auto& owners : identities.owners) {
    for (size_t k = 1; k < owners.size(); ++k) {
      const auto [j, g] = owners[k];
      for (size_t l = 0; l < k; ++l) {
        const auto [i, f] = owners[l];
        if (i != j && same_scoring[i][j] && SameTerm(*models[i], f, *models[j], g)) {
          classes[j][g] = classes[i][f];
          break;
        }
      }
    }
  }
  return classes;
}

SharedTermLikelihoods::SharedTermLikelihoods(const std::vector<const MeasurementModel*>& models,
                                             const std::vector<std::vector<int>>& classes,
                                             const std::vector<PreparedMeasurement>& prepared)
    : models_(models) {
  const int n_models = static_cast<int>(models.size());
  bin_of_first_.assign(n_models, 0);
  for (int i = 1; i < n_models; ++i) bin_of_first_[i] = SameGrid(*models[i], *models[0]);
  NBV_DEMAND(static_cast<int>(prepared.size()) == n_models &&
                 static_cast<int>(classes.size()) == n_models,
             "SharedTermLikelihoods: one prepared measurement and class list per model");
  // A term is (measured feature, class): the models that have it form its owner set.
  std::map<std::pair<int, int>, int> term_of;
  std::vector<std::vector<int>> owners;
  for (int i = 0; i < n_models; ++i) {
    num_unmatched_.push_back(prepared[i].num_unmatched);
    for (const PreparedMeasurement::Term& t : prepared[i].matched) {
      NBV_DEMAND(t.measured >= 0, "SharedTermLikelihoods: a term without its measured index");
      const auto key = std::make_pair(t.measured, classes[i][t.model_feature]);
      const auto [it, inserted] = term_of.emplace(key, static_cast<int>(terms_.size()));
      if (inserted) {
        terms_.push_back({i, t.model_feature, -1, t.p_C, t.information, t.log_normalizer});
        owners.emplace_back();
      }
      owners[it->second].push_back(i);
      ++num_model_terms_;
    }
  }
  std::map<std::vector<int>, int> set_of;
  sets_of_model_.resize(n_models);
  for (size_t k = 0; k < terms_.size(); ++k) {
    const auto [it, inserted] = set_of.emplace(owners[k], num_owner_sets_);
    if (inserted) {
      ++num_owner_sets_;
      for (int i : owners[k]) sets_of_model_[i].push_back(it->second);
    }
    terms_[k].owner_set = it->second;
  }
}

void SharedTermLikelihoods::Evaluate(const std::vector<Pose6>& particles,
                                     const Eigen::Isometry3d& X_WC,
                                     std::vector<std::vector<double>>* with_detection,
                                     std::vector<std::vector<double>>* without_detection) const {
  const int n_models = static_cast<int>(models_.size());
  const size_t n = particles.size();
  for (auto* out : {with_detection, without_detection}) {
    if (out == nullptr) continue;
    out->resize(n_models);
    for (auto& v : *out) v.resize(n);
  }
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  std::vector<LogAddExpSum> with(num_owner_sets_), without(num_owner_sets_);
  std::vector<int> bin(n_models);
  for (size_t p = 0; p < n; ++p) {
    const Eigen::Isometry3d X_CO = X_CW * particles[p].ToIsometry();
    for (int i = 0; i < n_models; ++i) {
      bin[i] = bin_of_first_[i] ? bin[0] : models_[i]->ViewBin(X_CO);
    }
    std::fill(with.begin(), with.end(), LogAddExpSum());
    std::fill(without.begin(), without.end(), LogAddExpSum());
    const Eigen::Matrix3d R = X_CO.linear();
    const Eigen::Vector3d t = X_CO.translation();
    for (const Term& term : terms_) {
      const MeasurementModel& m = *models_[term.model];
      const Eigen::Vector3d d = term.p_C - (R * m.model().points_O[term.feature] + t);
      const double m2 = d.dot(term.information * d);
      if (with_detection != nullptr) {
        m.AddMatchTerm(&with[term.owner_set], m.HitBonus(bin[term.model], term.feature), m2,
                       term.log_normalizer);
      }
      if (without_detection != nullptr) {
        m.AddMatchTerm(&without[term.owner_set], 0.0, m2, term.log_normalizer);
      }
    }
    for (int i = 0; i < n_models; ++i) {
      const double unmatched = num_unmatched_[i] * models_[i]->log_unmatched();
      double w = 0.0, wo = 0.0;
      for (int s : sets_of_model_[i]) {
        if (with_detection != nullptr) w += with[s].value();
        if (without_detection != nullptr) wo += without[s].value();
      }
      if (with_detection != nullptr) {
        (*with_detection)[i][p] = models_[i]->LogMissSum(bin[i]) + unmatched + w;
      }
      if (without_detection != nullptr) (*without_detection)[i][p] = unmatched + wo;
    }
  }
}

}  // namespace nbv
