#include "nbv/core/view_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "nbv/core/bounds_check.h"
#include "nbv/core/check.h"
#include "nbv/core/internal/binary_io.h"

namespace nbv {
namespace {

int ClampIndex(double t, int n) {
  const int i = static_cast<int>(std::floor(t));
  return std::clamp(i, 0, n - 1);
}

std::string Field(const char* name, double value, const char* allowed) {
  std::ostringstream os;
  os << "ViewTableGrid." << name << " = " << value << ": " << allowed;
  return os.str();
}

const std::vector<ViewEntry>& EmptyEntries() {
  static const std::vector<ViewEntry> kEmpty;
  return kEmpty;
}

}  // namespace

void ViewTableGrid::Validate() const {
  ThrowUnlessInBounds(*this, "ViewTableGrid.");
  if (!(min_elevation_rad < max_elevation_rad)) {
    throw std::invalid_argument(Field("min_elevation_rad", min_elevation_rad,
                                      "must be < max_elevation_rad"));
  }
  if (!(min_distance_m < max_distance_m)) {
    throw std::invalid_argument(Field("min_distance_m", min_distance_m,
                                      "must be < max_distance_m"));
  }
  if (static_cast<long long>(num_azimuth) * num_elevation * num_distance > 10'000'000) {
    throw std::invalid_argument(Field("num_azimuth", num_azimuth, "too many bins (> 1e7)"));
  }
}

Eigen::Vector3i ViewTableGrid::BinIndices(int bin) const {
  const int a = bin % num_azimuth;
  const int e = (bin / num_azimuth) % num_elevation;
  const int d = bin / (num_azimuth * num_elevation);
  return Eigen::Vector3i(a, e, d);
}

int ViewTableGrid::BinOf(const Eigen::Vector3d& p_OC) const {
  // sqrt, not std::hypot: the coordinates are metres, far from overflow, and hypot's
  // care costs more than the two atan2 (F2 bins thousands of pose samples a decision).
  const double rho = std::sqrt(p_OC.x() * p_OC.x() + p_OC.y() * p_OC.y());
  const double az = std::atan2(p_OC.y(), p_OC.x());
  const double el = std::atan2(p_OC.z(), rho);
  const double dist = p_OC.norm();
  int a = static_cast<int>(std::floor((az + M_PI) / (2.0 * M_PI) * num_azimuth));
  if (a >= num_azimuth) a -= num_azimuth;
  if (a < 0) a = 0;
  const int e = ClampIndex((el - min_elevation_rad) / (max_elevation_rad - min_elevation_rad) *
                               num_elevation, num_elevation);
  return BinFromIndices(a, e, DistanceIndex(dist));
}

int ViewTableGrid::BinOfRelativePose(const Eigen::Isometry3d& X_CO) const {
  // Camera centre in O: p_OC = -R_CO^T t_CO.
  const Eigen::Vector3d p_OC = -(X_CO.linear().transpose() * X_CO.translation());
  return BinOf(p_OC);
}

Eigen::Vector3d ViewTableGrid::BinCenter(int bin) const {
  const Eigen::Vector3i idx = BinIndices(bin);
  const double az = -M_PI + (idx[0] + 0.5) * 2.0 * M_PI / num_azimuth;
  const double el =
      min_elevation_rad + (idx[1] + 0.5) * (max_elevation_rad - min_elevation_rad) / num_elevation;
  const double d =
      min_distance_m + (idx[2] + 0.5) * (max_distance_m - min_distance_m) / num_distance;
  return d * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                             std::sin(el));
}

bool ViewTableGrid::operator==(const ViewTableGrid& o) const {
  return num_azimuth == o.num_azimuth && num_elevation == o.num_elevation &&
         min_elevation_rad == o.min_elevation_rad && max_elevation_rad == o.max_elevation_rad &&
         num_distance == o.num_distance && min_distance_m == o.min_distance_m &&
         max_distance_m == o.max_distance_m;
}

// ---------------------------------------------------------------------------------------

const std::vector<ViewEntry>& ViewTable::Entries(int bin) const {
  if (bins_.empty()) return EmptyEntries();
  NBV_DEMAND(bin >= 0 && bin < static_cast<int>(bins_.size()), "view table bin out of range");
  return bins_[bin];
}

const std::vector<ViewEntry>& ViewTable::Lookup(const Eigen::Isometry3d& X_CO) const {
  if (bins_.empty()) return EmptyEntries();
  return bins_[grid_.BinOfRelativePose(X_CO)];
}

float ViewTable::DetectProbability(int bin, int feature) const {
  if (bins_.empty()) return 0.0f;
  NBV_DEMAND(feature >= 0 && feature < num_features_, "feature out of range");
  return dense_probability_[static_cast<size_t>(bin) * num_features_ + feature];
}

std::vector<SimulatedFeature> ViewTable::Sample(const Eigen::Isometry3d& X_CO,
                                                const std::vector<Eigen::Vector3d>& points_O,
                                                std::mt19937_64& rng) const {
  NBV_DEMAND(static_cast<int>(points_O.size()) == num_features_,
             "ViewTable::Sample: points_O does not match the table's feature count");
  std::vector<SimulatedFeature> out;
  if (bins_.empty()) return out;
  const auto& entries = bins_[grid_.BinOfRelativePose(X_CO)];
  out.reserve(entries.size());
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const ViewEntry& e : entries) {
    if (uniform(rng) >= e.detect_probability) continue;
    SimulatedFeature s;
    s.feature = e.feature;
    s.sigma_C = e.sigma_C.cast<double>();
    const Eigen::Vector3d noise(normal(rng), normal(rng), normal(rng));
    s.p_C = X_CO * points_O[e.feature] + s.sigma_C.cwiseProduct(noise);
    out.push_back(s);
  }
  return out;
}

ViewTable ViewTable::FromBins(const ViewTableGrid& grid, int num_features,
                              std::vector<std::vector<ViewEntry>> bins) {
  grid.Validate();
  if (num_features < 1 || static_cast<int>(bins.size()) != grid.num_bins()) {
    throw std::invalid_argument("ViewTable::FromBins: " + std::to_string(bins.size()) +
                                " bins for a grid of " + std::to_string(grid.num_bins()) +
                                " and " + std::to_string(num_features) + " features");
  }
  ViewTable t;
  t.grid_ = grid;
  t.num_features_ = num_features;
  t.dense_probability_.assign(bins.size() * static_cast<size_t>(num_features), 0.0f);
  for (size_t b = 0; b < bins.size(); ++b) {
    std::sort(bins[b].begin(), bins[b].end(),
              [](const ViewEntry& x, const ViewEntry& y) { return x.feature < y.feature; });
    for (size_t k = 0; k < bins[b].size(); ++k) {
      const ViewEntry& e = bins[b][k];
      if (e.feature < 0 || e.feature >= num_features || !(e.detect_probability > 0.0f) ||
          !(e.detect_probability <= 1.0f) || !(e.sigma_C.minCoeff() >= 0.0f) ||
          (k > 0 && bins[b][k - 1].feature == e.feature)) {
        throw std::invalid_argument("ViewTable::FromBins: bad entry for feature " +
                                    std::to_string(e.feature) + " in bin " + std::to_string(b));
      }
      t.dense_probability_[b * num_features + e.feature] = e.detect_probability;
    }
  }
  t.bins_ = std::move(bins);
  return t;
}

void ViewTable::Write(std::ostream& out) const {
  using internal::WritePod;
  WritePod<std::int32_t>(out, grid_.num_azimuth);
  WritePod<std::int32_t>(out, grid_.num_elevation);
  WritePod<double>(out, grid_.min_elevation_rad);
  WritePod<double>(out, grid_.max_elevation_rad);
  WritePod<std::int32_t>(out, grid_.num_distance);
  WritePod<double>(out, grid_.min_distance_m);
  WritePod<double>(out, grid_.max_distance_m);
  WritePod<std::int32_t>(out, num_features_);
  WritePod<std::uint64_t>(out, bins_.size());
  for (const auto& bin : bins_) {
    WritePod<std::uint32_t>(out, static_cast<std::uint32_t>(bin.size()));
    for (const ViewEntry& e : bin) {
      WritePod<std::int32_t>(out, e.feature);
      WritePod<float>(out, e.detect_probability);
      for (int k = 0; k < 3; ++k) WritePod<float>(out, e.sigma_C[k]);
    }
  }
}

ViewTable ViewTable::Read(std::istream& in, const std::string& what, int num_features) {
  using internal::ReadPod;
  ViewTable t;
  t.grid_.num_azimuth = ReadPod<std::int32_t>(in, what);
  t.grid_.num_elevation = ReadPod<std::int32_t>(in, what);
  t.grid_.min_elevation_rad = ReadPod<double>(in, what);
  t.grid_.max_elevation_rad = ReadPod<double>(in, what);
  t.grid_.num_distance = ReadPod<std::int32_t>(in, what);
  t.grid_.min_distance_m = ReadPod<double>(in, what);
  t.grid_.max_distance_m = ReadPod<double>(in, what);
  t.num_features_ = ReadPod<std::int32_t>(in, what);
  const auto num_bins = ReadPod<std::uint64_t>(in, what);
  if (num_bins == 0) return ViewTable();
  try {
    t.grid_.Validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(what + ": corrupt view table grid (" + e.what() + ")");
  }
  if (num_bins != static_cast<std::uint64_t>(t.grid_.num_bins()) || t.num_features_ < 0 ||
      t.num_features_ > 10'000'000) {
    throw std::runtime_error(what + ": corrupt view table (bin count " +
                             std::to_string(num_bins) + " for a grid of " +
                             std::to_string(t.grid_.num_bins()) + " bins, " +
                             std::to_string(t.num_features_) + " features)");
  }
  // Before the bins * features table is allocated (found by fuzzing: a corrupt count
  // asked for terabytes): the model's feature count, and 4 bytes per bin at least.
  if (t.num_features_ != num_features) {
    throw std::runtime_error(what + " view table has " + std::to_string(t.num_features_) +
                             " features, model " + std::to_string(num_features));
  }
  if (num_bins > internal::RemainingBytes(in) / sizeof(std::uint32_t)) {
    throw std::runtime_error(what + ": truncated view table (" + std::to_string(num_bins) +
                             " bins, " + std::to_string(internal::RemainingBytes(in)) +
                             " bytes left)");
  }
  t.bins_.resize(num_bins);
  t.dense_probability_.assign(num_bins * static_cast<size_t>(t.num_features_), 0.0f);
  for (size_t b = 0; b < num_bins; ++b) {
    const auto n = ReadPod<std::uint32_t>(in, what);
    if (n > static_cast<std::uint32_t>(t.num_features_)) {
      throw std::runtime_error(what + ": corrupt view table (bin " + std::to_string(b) + " has " +
                               std::to_string(n) + " entries)");
    }
    t.bins_[b].resize(n);
    for (auto& e : t.bins_[b]) {
      e.feature = ReadPod<std::int32_t>(in, what);
      e.detect_probability = ReadPod<float>(in, what);
      for (int k = 0; k < 3; ++k) e.sigma_C[k] = ReadPod<float>(in, what);
      if (e.feature < 0 || e.feature >= t.num_features_ || !(e.detect_probability > 0.0f) ||
          !(e.detect_probability <= 1.0f) || !(e.sigma_C.minCoeff() > 0.0f) ||
          !(e.sigma_C.maxCoeff() <= kMaxSigmaM)) {
        std::ostringstream os;
        os << what << ": corrupt view table entry in bin " << b << ": feature " << e.feature
           << " (of " << t.num_features_ << "), P = " << e.detect_probability
           << " (allowed (0, 1]), sigma_C = (" << e.sigma_C.x() << ", " << e.sigma_C.y()
           << ", " << e.sigma_C.z() << ") m (allowed (0, " << kMaxSigmaM << "] per axis)";
        throw std::runtime_error(os.str());
      }
      t.dense_probability_[b * t.num_features_ + e.feature] = e.detect_probability;
    }
  }
  return t;
}

bool ViewTable::operator==(const ViewTable& o) const {
  if (!(grid_ == o.grid_) || num_features_ != o.num_features_ || bins_.size() != o.bins_.size())
    return false;
  for (size_t b = 0; b < bins_.size(); ++b) {
    if (bins_[b].size() != o.bins_[b].size()) return false;
    for (size_t k = 0; k < bins_[b].size(); ++k) {
      const ViewEntry& x = bins_[b][k];
      const ViewEntry& y = o.bins_[b][k];
      if (x.feature != y.feature || x.detect_probability != y.detect_probability ||
          x.sigma_C != y.sigma_C)
        return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------

ViewTableBuilder::ViewTableBuilder(const ViewTableGrid& grid, int num_features,
                                   const Eigen::Vector3d& default_sigma_C)
    : grid_(grid), num_features_(num_features), default_sigma_C_(default_sigma_C) {
  grid_.Validate();
  if (num_features < 1) {
    throw std::invalid_argument("ViewTableBuilder: num_features = " +
                                std::to_string(num_features) + ", must be >= 1");
  }
  if (!(default_sigma_C.minCoeff() >= 0) || !default_sigma_C.allFinite()) {
    throw std::invalid_argument("ViewTableBuilder: default_sigma_C must be finite and >= 0");
  }
  views_per_bin_.assign(grid_.num_bins(), 0.0);
  acc_.resize(static_cast<size_t>(grid_.num_bins()) * num_features_);
}

void ViewTableBuilder::CheckFeature(int feature) const {
  if (feature < 0 || feature >= num_features_) {
    throw std::invalid_argument("ViewTableBuilder: feature " + std::to_string(feature) +
                                " out of range [0, " + std::to_string(num_features_) + ")");
  }
}

void ViewTableBuilder::AddObservation(const Eigen::Isometry3d& X_CO,
                                      const std::vector<Detection>& detected) {
  if (!X_CO.matrix().allFinite()) {
    throw std::invalid_argument("ViewTableBuilder::AddObservation: X_CO is not finite");
  }
  for (const Detection& d : detected) {
    CheckFeature(d.feature);
    if (d.has_residual && !d.residual_C.allFinite()) {
      throw std::invalid_argument("ViewTableBuilder::AddObservation: residual of feature " +
                                  std::to_string(d.feature) + " is not finite");
    }
  }
  const int bin = grid_.BinOfRelativePose(X_CO);
  views_per_bin_[bin] += 1.0;
  ++num_views_;
  for (const Detection& d : detected) {
    Accumulator& a = acc_[static_cast<size_t>(bin) * num_features_ + d.feature];
    a.detections += 1.0;
    if (d.has_residual) {
      a.sum_sq += d.residual_C.cwiseAbs2();
      a.residual_weight += 1.0;
    }
  }
}

void ViewTableBuilder::AddExpectedObservation(const Eigen::Isometry3d& X_CO,
                                              const std::vector<Expected>& features) {
  if (!X_CO.matrix().allFinite()) {
    throw std::invalid_argument("ViewTableBuilder::AddExpectedObservation: X_CO is not finite");
  }
  for (const Expected& e : features) {
    CheckFeature(e.feature);
    if (!(e.detect_probability >= 0.0 && e.detect_probability <= 1.0) ||
        !(e.sigma_C.minCoeff() >= 0.0) || !e.sigma_C.allFinite()) {
      throw std::invalid_argument(
          "ViewTableBuilder::AddExpectedObservation: feature " + std::to_string(e.feature) +
          " has detect_probability " + std::to_string(e.detect_probability) +
          " (must be in [0, 1]) or a negative / non-finite sigma");
    }
  }
  const int bin = grid_.BinOfRelativePose(X_CO);
  views_per_bin_[bin] += 1.0;
  ++num_views_;
  for (const Expected& e : features) {
    Accumulator& a = acc_[static_cast<size_t>(bin) * num_features_ + e.feature];
    a.detections += e.detect_probability;
    a.sum_sq += e.detect_probability * e.sigma_C.cwiseAbs2();
    a.residual_weight += e.detect_probability;
  }
}

ViewTable ViewTableBuilder::Build() const {
  if (num_views_ == 0) throw std::logic_error("ViewTableBuilder::Build: no observations added");
  ViewTable t;
  t.grid_ = grid_;
  t.num_features_ = num_features_;
  const int num_bins = grid_.num_bins();
  t.bins_.resize(num_bins);
  std::vector<int> trained;
  for (int b = 0; b < num_bins; ++b) {
    if (views_per_bin_[b] <= 0.0) continue;
    trained.push_back(b);
    for (int f = 0; f < num_features_; ++f) {
      const Accumulator& a = acc_[static_cast<size_t>(b) * num_features_ + f];
      if (a.detections <= 0.0) continue;
      ViewEntry e;
      e.feature = f;
      e.detect_probability =
          static_cast<float>(std::min(1.0, a.detections / views_per_bin_[b]));
      if (!(e.detect_probability > 0.0f)) continue;
      const Eigen::Vector3d sigma = a.residual_weight > 0.0
                                        ? Eigen::Vector3d((a.sum_sq / a.residual_weight).cwiseSqrt())
                                        : default_sigma_C_;
      e.sigma_C = sigma.cast<float>();
      t.bins_[b].push_back(e);
    }
  }
  // Untrained bins copy the nearest trained bin: smallest angle between viewing
  // directions, then nearest distance.
  for (int b = 0; b < num_bins; ++b) {
    if (views_per_bin_[b] > 0.0) continue;
    const Eigen::Vector3d c = grid_.BinCenter(b);
    double best = std::numeric_limits<double>::infinity();
    int best_bin = trained.front();
    for (int tb : trained) {
      const Eigen::Vector3d o = grid_.BinCenter(tb);
      const double angle = std::acos(std::clamp(c.normalized().dot(o.normalized()), -1.0, 1.0));
      const double cost = angle + 1e-3 * std::abs(c.norm() - o.norm());
      if (cost < best) {
        best = cost;
        best_bin = tb;
      }
    }
    t.bins_[b] = t.bins_[best_bin];
  }
  t.dense_probability_.assign(static_cast<size_t>(num_bins) * num_features_, 0.0f);
  for (int b = 0; b < num_bins; ++b) {
    for (const ViewEntry& e : t.bins_[b]) {
      t.dense_probability_[static_cast<size_t>(b) * num_features_ + e.feature] =
          e.detect_probability;
    }
  }
  return t;
}

}  // namespace nbv
