#include "nbv/core/synthetic_world.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "nbv/core/check.h"
#include "nbv/core/internal/splitmix64.h"

namespace nbv {
namespace {

using internal::SplitMix64;

// Features of one lateral face of a box centred on the z axis with its bottom at z = 0.
// `side` 0: +x, 1: +y, 2: -x, 3: -y. Positions come from an engine seeded by the face
// identity, so a face shared between models has identical points.
std::vector<SyntheticFeature> FaceFeatures(int side, int face_id, int features_per_face,
                                           const Eigen::Vector3d& size, std::uint64_t seed) {
  std::mt19937_64 rng(SplitMix64(seed ^ SplitMix64(0xface0000ull + static_cast<std::uint64_t>(face_id))));
  std::uniform_real_distribution<double> u(0.08, 0.92);
  const double hx = size.x() / 2, hy = size.y() / 2;
  Eigen::Vector3d normal, origin, a_axis;
  double a_len;
  switch (side) {
    case 0: normal = {1, 0, 0}; origin = {hx, -hy, 0}; a_axis = {0, 1, 0}; a_len = size.y(); break;
    case 1: normal = {0, 1, 0}; origin = {hx, hy, 0}; a_axis = {-1, 0, 0}; a_len = size.x(); break;
    case 2: normal = {-1, 0, 0}; origin = {-hx, hy, 0}; a_axis = {0, -1, 0}; a_len = size.y(); break;
    default: normal = {0, -1, 0}; origin = {-hx, -hy, 0}; a_axis = {1, 0, 0}; a_len = size.x(); break;
  }
  std::vector<SyntheticFeature> out;
  for (int k = 0; k < features_per_face; ++k) {
    SyntheticFeature f;
    f.p_O = origin + u(rng) * a_len * a_axis + Eigen::Vector3d(0, 0, u(rng) * size.z());
    f.normal_O = normal;
    f.face = face_id;
    f.identity = face_id * 100000 + k;
    out.push_back(f);
  }
  return out;
}

}  // namespace

StereoCalibration SyntheticWorldOptions::DefaultCamera() {
  StereoCalibration c;
  c.K << 256.0, 0.0, 160.0, 0.0, 256.0, 120.0, 0.0, 0.0, 1.0;
  c.baseline_m = 0.12;
  c.size = cv::Size(320, 240);
  return c;
}

void SyntheticWorldOptions::Validate() const {
  auto fail = [](const char* field, double value, const char* allowed) {
    std::ostringstream os;
    os << "SyntheticWorldOptions." << field << " = " << value << ": " << allowed;
    throw std::invalid_argument(os.str());
  };
  camera.Validate();
  if (descriptor_size < 1) fail("descriptor_size", descriptor_size, "must be >= 1");
  if (!(descriptor_noise >= 0.0)) fail("descriptor_noise", descriptor_noise, "must be >= 0");
  if (!(pixel_sigma_px >= 0.0)) fail("pixel_sigma_px", pixel_sigma_px, "must be >= 0");
  if (!(disparity_sigma_px >= 0.0)) fail("disparity_sigma_px", disparity_sigma_px, "must be >= 0");
  if (!(detect_probability >= 0.0 && detect_probability <= 1.0))
    fail("detect_probability", detect_probability, "must be in [0, 1]");
  if (!(max_view_angle_rad > 0.0 && max_view_angle_rad <= M_PI / 2))
    fail("max_view_angle_rad", max_view_angle_rad, "must be in (0, pi/2]");
  if (!(min_depth_m > 0.0)) fail("min_depth_m", min_depth_m, "must be > 0");
  if (num_outliers < 0) fail("num_outliers", num_outliers, "must be >= 0");
}

SyntheticWorld::SyntheticWorld(std::vector<SyntheticModel> models,
                               const SyntheticWorldOptions& options)
    : models_(std::move(models)), options_(options) {
  options_.Validate();
  if (models_.empty()) throw std::invalid_argument("SyntheticWorld: no models");
}

SyntheticWorld SyntheticWorld::SharedFaceBoxes(int num_models, const SyntheticWorldOptions& options,
                                               int features_per_face,
                                               const Eigen::Vector3d& size_m) {
  if (num_models < 1) {
    throw std::invalid_argument("SyntheticWorld::SharedFaceBoxes: num_models = " +
                                std::to_string(num_models) + ", must be >= 1");
  }
  if (features_per_face < 1) {
    throw std::invalid_argument("SyntheticWorld::SharedFaceBoxes: features_per_face = " +
                                std::to_string(features_per_face) + ", must be >= 1");
  }
  std::vector<SyntheticModel> models;
  for (int m = 0; m < num_models; ++m) {
    SyntheticModel model;
    model.name = "box" + std::to_string(m + 1);
    model.prior = 1.0 / num_models;
    model.size_m = size_m;
    for (int side = 0; side < 3; ++side) {
      const auto f = FaceFeatures(side, side, features_per_face, size_m, options.seed);
      model.features.insert(model.features.end(), f.begin(), f.end());
    }
    const auto f = FaceFeatures(3, 3 + m, features_per_face, size_m, options.seed);
    model.features.insert(model.features.end(), f.begin(), f.end());
    model.distinguishing_normal_O = Eigen::Vector3d(0, -1, 0);
    models.push_back(std::move(model));
  }
  return SyntheticWorld(std::move(models), options);
}

SyntheticWorld SyntheticWorld::PaperBoxes(const SyntheticWorldOptions& options,
                                          int features_per_face, const Eigen::Vector3d& size_m) {
  return SharedFaceBoxes(4, options, features_per_face, size_m);
}

const SyntheticModel& SyntheticWorld::model(int i) const {
  if (i < 0 || i >= num_models()) {
    throw std::invalid_argument("SyntheticWorld: model index " + std::to_string(i) +
                                " out of range [0, " + std::to_string(num_models()) + ")");
  }
  return models_[i];
}

cv::Mat SyntheticWorld::Descriptor(int identity) const {
  std::mt19937_64 rng(SplitMix64(options_.seed ^ SplitMix64(static_cast<std::uint64_t>(identity) + 17)));
  std::normal_distribution<float> n(0.0f, 1.0f);
  cv::Mat d(1, options_.descriptor_size, CV_32F);
  for (int k = 0; k < options_.descriptor_size; ++k) d.at<float>(0, k) = n(rng);
  return d;
}

bool SyntheticWorld::IsVisible(int model_index, int feature, const Eigen::Isometry3d& X_CO) const {
  const SyntheticModel& m = model(model_index);
  NBV_DEMAND(feature >= 0 && feature < static_cast<int>(m.features.size()), "feature index");
  const SyntheticFeature& f = m.features[feature];
  const Eigen::Vector3d p_C = X_CO * f.p_O;
  if (p_C.z() < options_.min_depth_m) return false;
  const Eigen::Vector3d n_C = X_CO.linear() * f.normal_O;
  if (n_C.dot(-p_C.normalized()) < std::cos(options_.max_view_angle_rad)) return false;
  const StereoCalibration& c = options_.camera;
  const double u = c.fx() * p_C.x() / p_C.z() + c.cx();
  const double v = c.fy() * p_C.y() / p_C.z() + c.cy();
  const double margin = options_.image_margin_px;
  return u >= margin && u <= c.size.width - 1 - margin && v >= margin &&
         v <= c.size.height - 1 - margin;
}

double SyntheticWorld::DetectProbability(int model_index, int feature,
                                         const Eigen::Isometry3d& X_CO) const {
  return IsVisible(model_index, feature, X_CO) ? options_.detect_probability : 0.0;
}

namespace {
Eigen::Matrix3d StereoJacobian(const StereoCalibration& c, double u, double v, double d) {
  const double fb = c.fx() * c.baseline_m;
  const double z = fb / d;
  const double dz_dd = -fb / (d * d);
  Eigen::Matrix3d J;  // d(x, y, z) / d(u, v, d)
  J << z / c.fx(), 0.0, (u - c.cx()) / c.fx() * dz_dd,
       0.0, z / c.fy(), (v - c.cy()) / c.fy() * dz_dd,
       0.0, 0.0, dz_dd;
  return J;
}
}  // namespace

Eigen::Vector3d SyntheticWorld::PointSigma(const Eigen::Vector3d& p_C) const {
  const StereoCalibration& c = options_.camera;
  const double u = c.fx() * p_C.x() / p_C.z() + c.cx();
  const double v = c.fy() * p_C.y() / p_C.z() + c.cy();
  const double d = c.fx() * c.baseline_m / p_C.z();
  const Eigen::Matrix3d J = StereoJacobian(c, u, v, d);
  const Eigen::Vector3d s2(options_.pixel_sigma_px * options_.pixel_sigma_px,
                           options_.pixel_sigma_px * options_.pixel_sigma_px,
                           options_.disparity_sigma_px * options_.disparity_sigma_px);
  const Eigen::Matrix3d cov = J * s2.asDiagonal() * J.transpose();
  return cov.diagonal().cwiseMax(0.0).cwiseSqrt();
}

Measurement SyntheticWorld::Observe(int model_index, const Eigen::Isometry3d& X_WO,
                                    const Eigen::Isometry3d& X_WC, double stamp_s,
                                    std::mt19937_64& rng, SyntheticObservationTruth* truth) const {
  const SyntheticModel& m = model(model_index);
  const StereoCalibration& c = options_.camera;
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  const double fb = c.fx() * c.baseline_m;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d s2(options_.pixel_sigma_px * options_.pixel_sigma_px,
                           options_.pixel_sigma_px * options_.pixel_sigma_px,
                           options_.disparity_sigma_px * options_.disparity_sigma_px);
  Measurement out;
  out.stamp_s = stamp_s;
  if (truth) truth->model_feature.clear();
  std::vector<cv::Mat> rows;
  auto add = [&](double u, double v, double d, const cv::Mat& descriptor, int source) {
    StereoFeature f;
    const double z = fb / d;
    f.p_C = Eigen::Vector3d((u - c.cx()) * z / c.fx(), (v - c.cy()) * z / c.fy(), z);
    const Eigen::Matrix3d J = StereoJacobian(c, u, v, d);
    f.cov_C = J * s2.asDiagonal() * J.transpose() + 1e-12 * Eigen::Matrix3d::Identity();
    f.uv = Eigen::Vector2d(u, v);
    f.disparity_px = d;
    out.features.push_back(f);
    rows.push_back(descriptor);
    if (truth) truth->model_feature.push_back(source);
  };
  for (int k = 0; k < static_cast<int>(m.features.size()); ++k) {
    if (!IsVisible(model_index, k, X_CO)) continue;
    if (uniform(rng) >= options_.detect_probability) continue;
    const Eigen::Vector3d p_C = X_CO * m.features[k].p_O;
    const double u = c.fx() * p_C.x() / p_C.z() + c.cx() + options_.pixel_sigma_px * normal(rng);
    const double v = c.fy() * p_C.y() / p_C.z() + c.cy() + options_.pixel_sigma_px * normal(rng);
    const double d = fb / p_C.z() + options_.disparity_sigma_px * normal(rng);
    if (d < 0.5) continue;
    cv::Mat desc = Descriptor(m.features[k].identity);
    for (int j = 0; j < desc.cols; ++j) {
      desc.at<float>(0, j) += static_cast<float>(options_.descriptor_noise * normal(rng));
    }
    add(u, v, d, desc, k);
  }
  for (int k = 0; k < options_.num_outliers; ++k) {
    const double u = uniform(rng) * (c.size.width - 1);
    const double v = uniform(rng) * (c.size.height - 1);
    const double z = 0.5 + 2.5 * uniform(rng);
    cv::Mat desc(1, options_.descriptor_size, CV_32F);
    for (int j = 0; j < desc.cols; ++j) desc.at<float>(0, j) = static_cast<float>(normal(rng));
    add(u, v, fb / z, desc, -1);
  }
  if (!rows.empty()) cv::vconcat(rows, out.descriptors);
  return out;
}

ModelDatabase SyntheticWorld::BuildDatabase(const ViewTableGrid& grid,
                                            int subsamples_per_axis) const {
  grid.Validate();
  if (subsamples_per_axis < 1) {
    throw std::invalid_argument("SyntheticWorld::BuildDatabase: subsamples_per_axis = " +
                                std::to_string(subsamples_per_axis) + ", must be >= 1");
  }
  ModelDatabase db;
  db.set_model_set_fingerprint(ToModelSet().Fingerprint());
  const int k = subsamples_per_axis;
  const double daz = 2.0 * M_PI / grid.num_azimuth;
  const double del = (grid.max_elevation_rad - grid.min_elevation_rad) / grid.num_elevation;
  std::vector<std::vector<int>> identity(num_models());
  for (int mi = 0; mi < num_models(); ++mi) {
    const SyntheticModel& m = models_[mi];
    const int id = db.AddModel(m.name, m.prior);
    for (const SyntheticFeature& f : m.features) {
      db.AddFeature(id, f.p_O, Descriptor(f.identity), f.identity);
      identity[mi].push_back(f.identity);
    }
    ViewTableBuilder builder(grid, static_cast<int>(m.features.size()));
    const Eigen::Vector3d target_O(0, 0, m.size_m.z() / 2);
    for (int b = 0; b < grid.num_bins(); ++b) {
      const Eigen::Vector3i idx = grid.BinIndices(b);
      const double dist = grid.BinCenter(b).norm();
      for (int sa = 0; sa < k; ++sa) {
        for (int se = 0; se < k; ++se) {
          const double az = -M_PI + (idx[0] + (sa + 0.5) / k) * daz;
          const double el = grid.min_elevation_rad + (idx[1] + (se + 0.5) / k) * del;
          const Eigen::Vector3d p_OC =
              dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                     std::sin(el));
          const Eigen::Isometry3d X_CO = LookAt(p_OC, target_O).inverse();
          std::vector<ViewTableBuilder::Expected> expected;
          for (int fi = 0; fi < static_cast<int>(m.features.size()); ++fi) {
            const double p = DetectProbability(mi, fi, X_CO);
            if (p <= 0.0) continue;
            expected.push_back({fi, p, PointSigma(X_CO * m.features[fi].p_O)});
          }
          builder.AddExpectedObservation(X_CO, expected);
        }
      }
    }
    db.SetViewTable(id, builder.Build());
  }
  db.SetFeatureIdentities(identity);  // the world knows which features are one feature
  return db;
}

ModelSet SyntheticWorld::ToModelSet() const {
  ModelSet set;
  set.source_path = "synthetic";
  for (const SyntheticModel& m : models_) {
    set.models.emplace_back();
    ModelSpec& spec = set.models.back();
    spec.name = m.name;
    spec.size_m = m.size_m;
    spec.prior = m.prior;
    if (m.distinguishing_normal_O) spec.distinguishing_normal_O.emplace(*m.distinguishing_normal_O);
  }
  return set;
}

}  // namespace nbv
