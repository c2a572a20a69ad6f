#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/internal/descriptor_distance.h"
#include "nbv/core/training.h"

// The parts of the training phase that need no backend: options, viewpoints, merging of
// observations across views, face labels.

namespace nbv {
namespace {

// A feature being merged: running sums of its observations.
struct Track {
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  std::vector<double> sum_descriptor;
  std::vector<float> mean_descriptor;
  Eigen::Vector3d mean_p = Eigen::Vector3d::Zero();
  std::vector<int> observations;
  int last_view = -1;

  void Add(const TrainingObservation& o, int index) {
    if (sum_descriptor.empty()) {
      sum_descriptor.assign(o.descriptor.cols, 0.0);
      mean_descriptor.assign(o.descriptor.cols, 0.0f);
    }
    const float* d = o.descriptor.ptr<float>(0);
    for (size_t k = 0; k < sum_descriptor.size(); ++k) sum_descriptor[k] += d[k];
    sum_p += o.p_O;
    observations.push_back(index);
    last_view = o.view;
    const double n = static_cast<double>(observations.size());
    mean_p = sum_p / n;
    for (size_t k = 0; k < sum_descriptor.size(); ++k) {
      mean_descriptor[k] = static_cast<float>(sum_descriptor[k] / n);
    }
  }
};

}  // namespace

void TrainingOptions::Validate() const {
  NBV_THROW_UNLESS(!distances_m.empty(),
                   "TrainingOptions: distances_m needs at least one distance");
  NBV_THROW_UNLESS(!heights_m.empty(), "TrainingOptions: heights_m needs at least one height");
  ThrowUnlessInBounds(*this, "TrainingOptions: ");
  NBV_THROW_UNLESS(default_sigma_C.allFinite() && (default_sigma_C.array() > 0).all(),
                   "TrainingOptions: default_sigma_C = (" << default_sigma_C.transpose()
                                                          << ") must be finite and > 0");
  features.Validate();
  view_table_grid.Validate();
  shared_features.Validate();
}

std::vector<Eigen::Isometry3d> TrainingViewpoints(const TrainingOptions& options) {
  options.Validate();
  std::vector<Eigen::Isometry3d> views;
  views.reserve(options.num_views());
  for (double d : options.distances_m) {
    for (double h : options.heights_m) {
      for (int k = 0; k < options.num_azimuths; ++k) {
        const double a = options.first_azimuth_rad + 2.0 * M_PI * (k + 0.5) / options.num_azimuths;
        const Eigen::Vector3d p(d * std::cos(a), d * std::sin(a), h);
        const Eigen::Vector3d target(0, 0, h - d * std::tan(options.pitch_down_rad));
        views.push_back(LookAt(p, target));
      }
    }
  }
  return views;
}

std::vector<MergedFeature> MergeObservations(const std::vector<TrainingObservation>& observations,
                                             const TrainingOptions& options) {
  std::vector<Track> tracks;
  const double r2 = options.merge_distance_m * options.merge_distance_m;
  const float max_desc = static_cast<float>(options.merge_descriptor_distance);
  for (size_t i = 0; i < observations.size(); ++i) {
    const TrainingObservation& o = observations[i];
    NBV_DEMAND(o.descriptor.rows == 1 && o.descriptor.type() == CV_32F,
               "training observations carry one CV_32F descriptor row");
    NBV_DEMAND(i == 0 || observations[i - 1].view <= o.view, "observations are in view order");
    int best = -1;
    float best_distance = std::numeric_limits<float>::max();
    for (size_t t = 0; t < tracks.size(); ++t) {
      const Track& track = tracks[t];
      if (track.last_view == o.view) continue;  // one observation per view and feature
      if ((track.mean_p - o.p_O).squaredNorm() >= r2) continue;
      const float dd = internal::DescriptorDistance(track.mean_descriptor.data(),
                                                    o.descriptor.ptr<float>(0), o.descriptor.cols);
      if (dd < max_desc && dd < best_distance) {
        best_distance = dd;
        best = static_cast<int>(t);
      }
    }
    if (best < 0) {
      tracks.emplace_back();
      best = static_cast<int>(tracks.size()) - 1;
    }
    tracks[best].Add(o, static_cast<int>(i));
  }
  std::vector<MergedFeature> merged;
  for (const Track& t : tracks) {
    if (static_cast<int>(t.observations.size()) < options.min_views_per_feature) continue;
    MergedFeature f;
    f.p_O = t.mean_p;
    f.descriptor = cv::Mat(1, static_cast<int>(t.mean_descriptor.size()), CV_32F);
    std::copy(t.mean_descriptor.begin(), t.mean_descriptor.end(), f.descriptor.ptr<float>(0));
    f.observations = t.observations;
    merged.push_back(std::move(f));
  }
  return merged;
}

int BoxFaceLabel(const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  const double d[6] = {std::abs(p.x() - size.x() / 2), std::abs(p.x() + size.x() / 2),
                       std::abs(p.y() - size.y() / 2), std::abs(p.y() + size.y() / 2),
                       std::abs(p.z() - size.z()),     std::abs(p.z())};
  return static_cast<int>(std::min_element(d, d + 6) - d);
}

}  // namespace nbv
