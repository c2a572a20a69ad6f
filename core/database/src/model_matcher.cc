#include "nbv/core/model_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <map>
#include <numeric>
#include <unordered_map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include "nbv/core/bounds_check.h"

namespace nbv {

void ModelMatcherOptions::Validate() const { ThrowUnlessInBounds(*this, "ModelMatcherOptions."); }

struct ModelMatcher::Impl {
  // One matcher per model; mutable because cv::DescriptorMatcher::knnMatch is non-const.
  std::vector<cv::Ptr<cv::DescriptorMatcher>> matchers;
  std::vector<int> num_features;
  int descriptor_size = 0;
  // Identity-consistent matching (UseIdentities).
  cv::Ptr<cv::DescriptorMatcher> identity_matcher;
  std::vector<std::vector<std::pair<int, int>>> owners;  // identity -> (model, feature)
  int num_identities = 0;
  std::vector<std::vector<std::pair<int, int>>> database_owners;  // the database's, at construction
};

namespace {
// FLANN's kd-tree construction draws from the C library's rand(); building every tree
// right after srand(seed), under one lock, makes the trees (and hence the bounded
// Best-Bin-First searches) identical from run to run.
std::mutex& FlannSeedMutex() {
  static std::mutex m;
  return m;
}
// A Best-Bin-First (or brute-force) matcher over `descriptors`, trained reproducibly.
cv::Ptr<cv::DescriptorMatcher> MakeTrainedMatcher(const ModelMatcherOptions& options,
                                                  const cv::Mat& descriptors, unsigned seed) {
  cv::Ptr<cv::DescriptorMatcher> matcher;
  if (options.method == ModelMatcherOptions::Method::kBruteForce) {
    matcher = cv::makePtr<cv::BFMatcher>(cv::NORM_L2, false);
  } else {
    matcher = cv::makePtr<cv::FlannBasedMatcher>(
        cv::makePtr<cv::flann::KDTreeIndexParams>(1),
        cv::makePtr<cv::flann::SearchParams>(options.max_checks, 0.0f, true));
  }
  if (descriptors.rows > 0) {
    matcher->add(std::vector<cv::Mat>{descriptors});
    std::lock_guard<std::mutex> lock(FlannSeedMutex());
    std::srand(seed);
    cv::theRNG().state = seed;
    matcher->train();
  }
  return matcher;
}

}  // namespace

ModelMatcher::ModelMatcher(const ModelDatabase& database, const ModelMatcherOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Validate();
  impl_->descriptor_size = database.descriptor_size();
  impl_->database_owners = database.feature_identities().owners;
  for (int i = 0; i < database.num_models(); ++i) {
    const ModelEntry& m = database.model(i);
    impl_->num_features.push_back(m.num_features());
    cv::Ptr<cv::DescriptorMatcher> matcher =
        MakeTrainedMatcher(options_, m.descriptors, options_.seed + static_cast<unsigned>(i));
    impl_->matchers.push_back(matcher);
  }
}

ModelMatcher::~ModelMatcher() = default;
ModelMatcher::ModelMatcher(ModelMatcher&&) noexcept = default;
ModelMatcher& ModelMatcher::operator=(ModelMatcher&&) noexcept = default;

int ModelMatcher::num_models() const { return static_cast<int>(impl_->matchers.size()); }

std::vector<std::vector<FeatureMatch>> ModelMatcher::Match(const Measurement& measurement) const {
  std::vector<std::vector<FeatureMatch>> out(num_models());
  if (!impl_->identity_matcher) {
    for (int i = 0; i < num_models(); ++i) out[i] = MatchModel(measurement, i);
    return out;
  }
  if (measurement.features.empty()) return out;
  if (measurement.descriptors.rows != static_cast<int>(measurement.features.size()) ||
      measurement.descriptors.type() != CV_32F ||
      measurement.descriptors.cols != impl_->descriptor_size) {
    throw std::invalid_argument("ModelMatcher: measurement has " +
                                std::to_string(measurement.features.size()) + " features but " +
                                std::to_string(measurement.descriptors.rows) +
                                " descriptor rows of " + std::to_string(measurement.descriptors.cols) +
                                " CV_32F columns (need " + std::to_string(impl_->descriptor_size) + ")");
  }
  std::vector<std::vector<cv::DMatch>> knn;
  impl_->identity_matcher->knnMatch(measurement.descriptors, knn,
                                    std::min(2, impl_->num_identities));
  std::vector<std::map<int, size_t>> owner(num_models());
  for (const auto& k : knn) {
    if (k.empty()) continue;
    const cv::DMatch& best = k[0];
    if (best.distance > options_.max_distance) continue;
    if (k.size() > 1 && !(best.distance < options_.ratio * k[1].distance)) continue;
    for (const auto& [model, feature] : impl_->owners[best.trainIdx]) {
      const FeatureMatch fm{best.queryIdx, feature, best.distance};
      std::vector<FeatureMatch>& matches = out[model];
      if (options_.unique_model_features) {
        auto it = owner[model].find(feature);
        if (it != owner[model].end()) {
          if (fm.distance < matches[it->second].distance) matches[it->second] = fm;
          continue;
        }
        owner[model][feature] = matches.size();
      }
      matches.push_back(fm);
    }
  }
  return out;
}

void ModelMatcher::UseIdentities() {
  const std::vector<std::vector<std::pair<int, int>>>& owners = impl_->database_owners;
  const int n = static_cast<int>(owners.size());
  if (n == 0) return;
  std::vector<cv::Mat> trained(num_models());
  for (int i = 0; i < num_models(); ++i) {
    impl_->matchers[i]->getTrainDescriptors().at(0).copyTo(trained[i]);
  }
  // One representative descriptor per identity: the first owner's (owners of one identity
  // carry the same descriptor up to training noise); each model owns it once, through its
  // first feature of that identity (owners are listed in model, then feature order).
  cv::Mat representatives(n, impl_->descriptor_size, CV_32F, cv::Scalar(0));
  impl_->owners.assign(n, {});
  for (int u = 0; u < n; ++u) {
    const auto& [first_model, first_feature] = owners[u].front();
    trained[first_model].row(first_feature).copyTo(representatives.row(u));
    for (const auto& [i, f] : owners[u]) {
      if (impl_->owners[u].empty() || impl_->owners[u].back().first != i) {
        impl_->owners[u].push_back({i, f});
      }
    }
  }
  cv::Ptr<cv::DescriptorMatcher> matcher =
      MakeTrainedMatcher(options_, representatives, options_.seed + 7919u);
  impl_->identity_matcher = matcher;
  impl_->num_identities = n;
}

bool ModelMatcher::uses_identities() const { return static_cast<bool>(impl_->identity_matcher); }

std::vector<FeatureMatch> ModelMatcher::MatchModel(const Measurement& measurement,
                                                   int model) const {
  if (measurement.features.empty()) return {};
  if (measurement.descriptors.rows != static_cast<int>(measurement.features.size())) {
    throw std::invalid_argument("ModelMatcher: measurement has " +
                                std::to_string(measurement.features.size()) + " features but " +
                                std::to_string(measurement.descriptors.rows) +
                                " descriptor rows");
  }
  return MatchDescriptors(measurement.descriptors, model);
}

std::vector<FeatureMatch> ModelMatcher::MatchDescriptors(const cv::Mat& descriptors,
                                                         int model) const {
  if (model < 0 || model >= num_models()) {
    throw std::invalid_argument("ModelMatcher: model index " + std::to_string(model) +
                                " out of range [0, " + std::to_string(num_models()) + ")");
  }
  if (descriptors.empty()) return {};
  if (descriptors.type() != CV_32F || descriptors.cols != impl_->descriptor_size) {
    throw std::invalid_argument("ModelMatcher: descriptors must be CV_32F with " +
                                std::to_string(impl_->descriptor_size) + " columns, got type " +
                                std::to_string(descriptors.type()) + " with " +
                                std::to_string(descriptors.cols) + " columns");
  }
  const int n_model = impl_->num_features[model];
  if (n_model == 0) return {};
  std::vector<std::vector<cv::DMatch>> knn;
  impl_->matchers[model]->knnMatch(descriptors, knn, std::min(2, n_model));
  std::vector<FeatureMatch> matches;
  // model feature -> position in `matches` (for unique_model_features)
  std::map<int, size_t> owner;
  for (const auto& k : knn) {
    if (k.empty()) continue;
    const cv::DMatch& best = k[0];
    if (best.distance > options_.max_distance) continue;
    if (k.size() > 1 && !(best.distance < options_.ratio * k[1].distance)) continue;
    FeatureMatch fm{best.queryIdx, best.trainIdx, best.distance};
    if (options_.unique_model_features) {
      auto it = owner.find(fm.model_feature);
      if (it != owner.end()) {
        if (fm.distance < matches[it->second].distance) matches[it->second] = fm;
        continue;
      }
      owner[fm.model_feature] = matches.size();
    }
    matches.push_back(fm);
  }
  return matches;
}

std::vector<std::vector<int>> MatchFeatureIdentities(const ModelDatabase& db,
                                                     const ModelMatcher& matcher,
                                                     double max_point_distance_m) {
  if (!(max_point_distance_m > 0.0)) {
    throw std::invalid_argument("MatchFeatureIdentities: max_point_distance_m = " +
                                std::to_string(max_point_distance_m) + ": must be > 0");
  }
  std::vector<int> offset(db.num_models() + 1, 0);
  for (int i = 0; i < db.num_models(); ++i) offset[i + 1] = offset[i] + db.model(i).num_features();
  std::vector<int> parent(offset.back());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  // Model i's matches against every later model j are found concurrently (each j has its
  // own trained matcher, which only its task searches), then joined in the order of j, as
  // one loop would: the identities do not depend on the number of threads.
  std::vector<std::vector<FeatureMatch>> against;  // [j - i - 1]
  for (int i = 0; i < db.num_models(); ++i) {
    against.assign(db.num_models() - i - 1, {});
    std::exception_ptr error;  // the first, rethrown here (not from a worker thread)
    std::mutex error_mutex;
    cv::parallel_for_(cv::Range(i + 1, db.num_models()), [&](const cv::Range& range) {
      for (int j = range.start; j < range.end; ++j) {
        try {
          against[j - i - 1] = matcher.MatchDescriptors(db.model(i).descriptors, j);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
    if (error) std::rethrow_exception(error);
    for (int j = i + 1; j < db.num_models(); ++j) {
      for (const FeatureMatch& m : against[j - i - 1]) {
        const double apart =
            (db.model(i).points_O[m.measured] - db.model(j).points_O[m.model_feature]).norm();
        if (!(apart <= max_point_distance_m)) continue;  // alike, but not the same place
        const int a = find(offset[i] + m.measured), b = find(offset[j] + m.model_feature);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  std::vector<std::vector<int>> identity(db.num_models());
  std::unordered_map<int, int> dense;
  for (int i = 0; i < db.num_models(); ++i) {
    for (int f = 0; f < db.model(i).num_features(); ++f) {
      const auto [it, inserted] =
          dense.emplace(find(offset[i] + f), static_cast<int>(dense.size()));
      identity[i].push_back(it->second);
    }
  }
  return identity;
}

}  // namespace nbv
