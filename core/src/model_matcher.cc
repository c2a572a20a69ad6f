#include "nbv/core/model_matcher.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

namespace nbv {

void ModelMatcherOptions::Validate() const {
  auto fail = [](const char* field, double value, const char* allowed) {
    std::ostringstream os;
    os << "ModelMatcherOptions." << field << " = " << value << ": " << allowed;
    throw std::invalid_argument(os.str());
  };
  if (max_checks < 1) fail("max_checks", max_checks, "must be >= 1");
  if (!(ratio > 0.0 && ratio <= 1.0)) fail("ratio", ratio, "must be in (0, 1]");
  if (!(max_distance > 0.0)) fail("max_distance", max_distance, "must be > 0");
}

struct ModelMatcher::Impl {
  // One matcher per model; mutable because cv::DescriptorMatcher::knnMatch is non-const.
  std::vector<cv::Ptr<cv::DescriptorMatcher>> matchers;
  std::vector<int> num_features;
  int descriptor_size = 0;
};

namespace {
// FLANN's kd-tree construction draws from the C library's rand(); building every tree
// right after srand(seed), under one lock, makes the trees (and hence the bounded
// Best-Bin-First searches) identical from run to run.
std::mutex& FlannSeedMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

ModelMatcher::ModelMatcher(const ModelDatabase& database, const ModelMatcherOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Validate();
  impl_->descriptor_size = database.descriptor_size();
  for (int i = 0; i < database.num_models(); ++i) {
    const ModelEntry& m = database.model(i);
    impl_->num_features.push_back(m.num_features());
    cv::Ptr<cv::DescriptorMatcher> matcher;
    if (options_.method == ModelMatcherOptions::Method::kBruteForce) {
      matcher = cv::makePtr<cv::BFMatcher>(cv::NORM_L2, false);
    } else {
      matcher = cv::makePtr<cv::FlannBasedMatcher>(
          cv::makePtr<cv::flann::KDTreeIndexParams>(1),
          cv::makePtr<cv::flann::SearchParams>(options_.max_checks, 0.0f, true));
    }
    if (m.num_features() > 0) {
      matcher->add(std::vector<cv::Mat>{m.descriptors});
      std::lock_guard<std::mutex> lock(FlannSeedMutex());
      std::srand(options_.seed + static_cast<unsigned>(i));
      cv::theRNG().state = options_.seed + static_cast<unsigned>(i);
      matcher->train();
    }
    impl_->matchers.push_back(matcher);
  }
}

ModelMatcher::~ModelMatcher() = default;
ModelMatcher::ModelMatcher(ModelMatcher&&) noexcept = default;
ModelMatcher& ModelMatcher::operator=(ModelMatcher&&) noexcept = default;

int ModelMatcher::num_models() const { return static_cast<int>(impl_->matchers.size()); }

std::vector<std::vector<FeatureMatch>> ModelMatcher::Match(const Measurement& measurement) const {
  std::vector<std::vector<FeatureMatch>> out(num_models());
  for (int i = 0; i < num_models(); ++i) out[i] = MatchModel(measurement, i);
  return out;
}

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

}  // namespace nbv
