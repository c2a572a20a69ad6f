#include "nbv/core/model_database.h"

#include "nbv/core/internal/prior_checks.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "nbv/core/internal/binary_io.h"

namespace nbv {
namespace {

constexpr char kMagic[8] = {'N', 'B', 'V', 'M', 'D', 'B', '0', '1'};

// The values a trained feature can have; anything else is a corrupt (or hand-made) file,
// named with its model, feature index and value.
void CheckFeatureContent(const std::string& what, const ModelEntry& m, int f) {
  auto fail = [&](const std::string& problem) {
    throw std::runtime_error(what + ": model '" + m.name + "' feature " + std::to_string(f) +
                             ": " + problem + " (the file is corrupt; retrain the database)");
  };
  const Eigen::Vector3d& p = m.points_O[f];
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > ModelDatabase::kMaxPointCoordinateM) {
    std::ostringstream os;
    os << "point p_O = (" << p.x() << ", " << p.y() << ", " << p.z()
       << ") m is not finite or outside +-" << ModelDatabase::kMaxPointCoordinateM
       << " m of the object origin";
    fail(os.str());
  }
  const float* d = m.descriptors.ptr<float>(f);
  for (int k = 0; k < m.descriptors.cols; ++k) {
    if (!std::isfinite(d[k])) {
      std::ostringstream os;
      os << "descriptor entry " << k << " = " << d[k] << " is not finite";
      fail(os.str());
    }
  }
}

}  // namespace

int ModelDatabase::AddModel(const std::string& name, double prior) {
  if (name.empty()) throw std::invalid_argument("ModelDatabase::AddModel: name is empty");
  for (const ModelEntry& m : models_) {
    if (m.name == name) {
      throw std::invalid_argument("ModelDatabase::AddModel: model name '" + name + "' repeats");
    }
  }
  if (!(prior >= 0.0) || !std::isfinite(prior)) {
    std::ostringstream os;
    os << "ModelDatabase::AddModel: model '" << name << "' prior = " << prior
       << ", must be finite and >= 0";
    throw std::invalid_argument(os.str());
  }
  ModelEntry m;
  m.name = name;
  m.prior = prior;
  models_.push_back(std::move(m));
  identities_.identity.emplace_back();
  return num_models() - 1;
}

void ModelDatabase::CheckModel(int model, const char* where) const {
  if (model < 0 || model >= num_models()) {
    throw std::invalid_argument(std::string("ModelDatabase::") + where + ": model index " +
                                std::to_string(model) + " out of range [0, " +
                                std::to_string(num_models()) + ")");
  }
}

int ModelDatabase::AddFeature(int model, const Eigen::Vector3d& p_O, const cv::Mat& descriptor,
                              int label) {
  CheckModel(model, "AddFeature");
  if (!p_O.allFinite()) {
    throw std::invalid_argument("ModelDatabase::AddFeature: model '" + models_[model].name +
                                "': p_O is not finite");
  }
  if (descriptor.type() != CV_32F || descriptor.rows != 1 || descriptor.cols < 1) {
    throw std::invalid_argument("ModelDatabase::AddFeature: model '" + models_[model].name +
                                "': descriptor must be 1xD CV_32F, got " +
                                std::to_string(descriptor.rows) + "x" +
                                std::to_string(descriptor.cols) + " type " +
                                std::to_string(descriptor.type()));
  }
  if (descriptor_size_ == 0) descriptor_size_ = descriptor.cols;
  if (descriptor.cols != descriptor_size_) {
    throw std::invalid_argument("ModelDatabase::AddFeature: model '" + models_[model].name +
                                "': descriptor length " + std::to_string(descriptor.cols) +
                                " differs from the database's " + std::to_string(descriptor_size_));
  }
  ModelEntry& m = models_[model];
  m.points_O.push_back(p_O);
  m.descriptors.push_back(descriptor.clone());
  m.labels.push_back(label);
  identities_.identity[model].push_back(identities_.num_identities());
  identities_.owners.push_back({{model, m.num_features() - 1}});
  return m.num_features() - 1;
}

void ModelDatabase::SetFeatureIdentities(const std::vector<std::vector<int>>& identity) {
  if (static_cast<int>(identity.size()) != num_models()) {
    throw std::invalid_argument("ModelDatabase::SetFeatureIdentities: " +
                                std::to_string(identity.size()) + " identity lists for " +
                                std::to_string(num_models()) + " models");
  }
  for (int i = 0; i < num_models(); ++i) {
    if (static_cast<int>(identity[i].size()) != models_[i].num_features()) {
      throw std::invalid_argument("ModelDatabase::SetFeatureIdentities: model '" +
                                  models_[i].name + "' has " +
                                  std::to_string(models_[i].num_features()) + " features but " +
                                  std::to_string(identity[i].size()) + " identities");
    }
    for (int u : identity[i]) {
      if (u < 0) {
        throw std::invalid_argument("ModelDatabase::SetFeatureIdentities: model '" +
                                    models_[i].name + "' has a negative identity (" +
                                    std::to_string(u) + ")");
      }
    }
  }
  identities_.identity = identity;
  RebuildOwners();
}

void ModelDatabase::RebuildOwners() {
  // Renumbers densely in order of first appearance and lists each identity's owners.
  std::map<int, int> dense;
  identities_.owners.clear();
  for (int i = 0; i < num_models(); ++i) {
    for (int f = 0; f < models_[i].num_features(); ++f) {
      int& u = identities_.identity[i][f];
      const auto [it, inserted] = dense.emplace(u, static_cast<int>(dense.size()));
      if (inserted) identities_.owners.emplace_back();
      u = it->second;
      identities_.owners[u].emplace_back(i, f);
    }
  }
}

bool ModelDatabase::IsSharedWithAnotherModel(int model, int feature) const {
  CheckModel(model, "IsSharedWithAnotherModel");
  for (const auto& [j, g] : identities_.owners[identities_.identity[model].at(feature)]) {
    if (j != model) return true;
  }
  return false;
}

void ModelDatabase::SetViewTable(int model, ViewTable table) {
  CheckModel(model, "SetViewTable");
  if (table.num_features() != models_[model].num_features()) {
    throw std::invalid_argument("ModelDatabase::SetViewTable: model '" + models_[model].name +
                                "' has " + std::to_string(models_[model].num_features()) +
                                " features, the view table " +
                                std::to_string(table.num_features()));
  }
  models_[model].view_table = std::move(table);
}

void ModelDatabase::PoolSharedViewStatistics() {
  if (models_.empty()) return;
  const std::vector<std::vector<int>>& identity = identities_.identity;
  const ViewTableGrid& grid = models_[0].view_table.grid();
  const int num_identities = identities_.num_identities();
  for (const ModelEntry& m : models_) {
    if (m.view_table.empty() || !(m.view_table.grid() == grid)) {
      throw std::invalid_argument("ModelDatabase::PoolSharedViewStatistics: model '" + m.name +
                                  "' has no view table or a different grid");
    }
  }
  std::vector<int> owners(num_identities, 0);
  for (int u = 0; u < num_identities; ++u) owners[u] = static_cast<int>(identities_.owners[u].size());
  const int num_bins = grid.num_bins();
  std::vector<std::vector<std::vector<ViewEntry>>> pooled(num_models());
  std::vector<double> sum_p(num_identities);
  std::vector<Eigen::Vector3d> sum_sigma(num_identities);
  for (int i = 0; i < num_models(); ++i) pooled[i].resize(num_bins);
  for (int b = 0; b < num_bins; ++b) {
    std::fill(sum_p.begin(), sum_p.end(), 0.0);
    std::fill(sum_sigma.begin(), sum_sigma.end(), Eigen::Vector3d::Zero());
    for (int i = 0; i < num_models(); ++i) {
      for (const ViewEntry& e : models_[i].view_table.Entries(b)) {
        const int u = identity[i][e.feature];
        sum_p[u] += e.detect_probability;
        sum_sigma[u] += e.detect_probability * e.sigma_C.cast<double>();
      }
    }
    for (int i = 0; i < num_models(); ++i) {
      for (int f = 0; f < models_[i].num_features(); ++f) {
        const int u = identity[i][f];
        if (!(sum_p[u] > 0.0)) continue;
        ViewEntry e;
        e.feature = f;
        e.detect_probability = static_cast<float>(sum_p[u] / owners[u]);
        e.sigma_C = (sum_sigma[u] / sum_p[u]).cast<float>();
        if (e.detect_probability > 0.0f) pooled[i][b].push_back(e);
      }
    }
  }
  for (int i = 0; i < num_models(); ++i) {
    models_[i].view_table =
        ViewTable::FromBins(grid, models_[i].num_features(), std::move(pooled[i]));
  }
}

const ModelEntry& ModelDatabase::model(int i) const {
  CheckModel(i, "model");
  return models_[i];
}

std::vector<double> ModelDatabase::priors() const {
  std::vector<double> p;
  for (const ModelEntry& m : models_) p.push_back(m.prior);
  return p;
}

void ModelDatabase::Validate() const {
  if (models_.empty()) throw std::invalid_argument("ModelDatabase: has no models");
  double sum = 0.0;
  for (const ModelEntry& m : models_) {
    const std::string id = "ModelDatabase: model '" + m.name + "'";
    if (m.num_features() == 0) throw std::invalid_argument(id + " has no features");
    if (m.view_table.empty()) throw std::invalid_argument(id + " has no view table");
    if (m.view_table.num_features() != m.num_features()) {
      throw std::invalid_argument(id + ": view table has " +
                                  std::to_string(m.view_table.num_features()) +
                                  " features, the model " + std::to_string(m.num_features()));
    }
    internal::CheckPrior(id, m.prior);
    sum += m.prior;
  }
  internal::CheckPriorSum("ModelDatabase", sum);
}

void ModelDatabase::CheckBuiltFrom(const ModelSet& set) const {
  const std::string what = set.source_path.empty() ? "the model set"
                                                   : "model set '" + set.source_path + "'";
  if (static_cast<int>(set.models.size()) != num_models()) {
    throw std::runtime_error("model database has " + std::to_string(num_models()) +
                             " models but " + what + " has " + std::to_string(set.models.size()) +
                             ": the database was built from another model set; retrain it");
  }
  for (int i = 0; i < num_models(); ++i) {
    if (set.models[i].name != models_[i].name) {
      throw std::runtime_error("model database model " + std::to_string(i) + " is '" +
                               models_[i].name + "' but " + what + " lists '" +
                               set.models[i].name + "': retrain the database");
    }
  }
  const std::string fp = set.Fingerprint();
  // The stored fingerprint is the model set's, then (after '/') the training options'.
  if (fp != fingerprint_.substr(0, fingerprint_.find('/'))) {
    throw std::runtime_error("model database fingerprint '" + fingerprint_ + "' differs from " +
                             what + "'s '" + fp +
                             "' (names, sizes, priors or meshes changed): retrain the database");
  }
}

void ModelDatabase::Save(const std::string& path) const {
  using internal::WritePod;
  using internal::WriteString;
  std::ostringstream payload(std::ios::binary);
  WriteString(payload, fingerprint_);
  WritePod<std::int32_t>(payload, descriptor_size_);
  WritePod<std::uint64_t>(payload, models_.size());
  for (int i = 0; i < num_models(); ++i) {
    const ModelEntry& m = models_[i];
    WriteString(payload, m.name);
    WritePod<double>(payload, m.prior);
    WritePod<std::uint64_t>(payload, m.points_O.size());
    for (int f = 0; f < m.num_features(); ++f) {
      for (int k = 0; k < 3; ++k) WritePod<double>(payload, m.points_O[f][k]);
      WritePod<std::int32_t>(payload, m.labels[f]);
      WritePod<std::int32_t>(payload, identities_.identity[i][f]);
      payload.write(reinterpret_cast<const char*>(m.descriptors.ptr<float>(f)),
                    static_cast<std::streamsize>(sizeof(float) * descriptor_size_));
    }
    WritePod<std::uint8_t>(payload, m.view_table.empty() ? 0 : 1);
    if (!m.view_table.empty()) m.view_table.Write(payload);
  }
  const std::string bytes = payload.str();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("model database '" + path + "': cannot open for writing");
  out.write(kMagic, sizeof(kMagic));
  WritePod<std::uint32_t>(out, kFormatVersion);
  WritePod<std::uint64_t>(out, bytes.size());
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  WritePod<std::uint64_t>(out, internal::Fnv1a64(bytes.data(), bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("model database '" + path + "': write failed");
}

ModelDatabase ModelDatabase::Load(const std::string& path) {
  using internal::ReadPod;
  using internal::ReadString;
  const std::string what = "model database '" + path + "'";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(what + ": cannot open (missing or unreadable)");
  char magic[8] = {};
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw std::runtime_error(what + ": not a model database (wrong magic)");
  }
  const auto version = ReadPod<std::uint32_t>(in, what);
  if (version != static_cast<std::uint32_t>(kFormatVersion)) {
    throw std::runtime_error(what + ": format version " + std::to_string(version) +
                             " is not supported (this build reads version " +
                             std::to_string(kFormatVersion) + "); retrain the database");
  }
  const auto size = ReadPod<std::uint64_t>(in, what);
  // The header's payload size must fit the file (payload + 8-byte checksum) before any
  // of it is allocated: a corrupt header must not ask for gigabytes.
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff file_size = in.tellg();
  in.seekg(here);
  if (here < 0 || file_size < here + 8 ||
      size > static_cast<std::uint64_t>(file_size - here - 8)) {
    throw std::runtime_error(what + ": truncated (header announces a payload of " +
                             std::to_string(size) + " bytes, the file has " +
                             std::to_string(file_size) + " bytes in all)");
  }
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in || in.gcount() != static_cast<std::streamsize>(size)) {
    throw std::runtime_error(what + ": truncated (payload shorter than its header says)");
  }
  const auto checksum = ReadPod<std::uint64_t>(in, what);
  if (checksum != internal::Fnv1a64(bytes.data(), bytes.size())) {
    throw std::runtime_error(what + ": checksum mismatch (file is corrupt)");
  }
  std::istringstream payload(bytes, std::ios::binary);
  ModelDatabase db;
  db.fingerprint_ = ReadString(payload, what);
  db.descriptor_size_ = ReadPod<std::int32_t>(payload, what);
  if (db.descriptor_size_ < 0 || db.descriptor_size_ > 100000) {
    throw std::runtime_error(what + ": corrupt (descriptor size " +
                             std::to_string(db.descriptor_size_) + ")");
  }
  const auto num_models = ReadPod<std::uint64_t>(payload, what);
  if (db.descriptor_size_ == 0 && num_models > 0) {
    throw std::runtime_error(what + ": corrupt (descriptor size 0)");
  }
  if (num_models > 1000000) throw std::runtime_error(what + ": corrupt (model count)");
  std::vector<std::vector<int>> identity(num_models);
  for (std::uint64_t i = 0; i < num_models; ++i) {
    ModelEntry m;
    m.name = ReadString(payload, what);
    m.prior = ReadPod<double>(payload, what);
    if (!(m.prior >= 0.0 && m.prior <= 1.0)) {
      std::ostringstream os;
      os << what << ": model '" << m.name << "' prior = " << m.prior
         << " is not in [0, 1] (the file is corrupt; retrain the database)";
      throw std::runtime_error(os.str());
    }
    const auto n = ReadPod<std::uint64_t>(payload, what);
    if (n > 10000000) throw std::runtime_error(what + ": corrupt (feature count)");
    // Before n features are allocated (found by fuzzing: a corrupt count asked for
    // terabytes): each needs its point, label, identity and descriptor in the payload.
    const std::uint64_t feature_bytes = 3 * sizeof(double) + 2 * sizeof(std::int32_t) +
                                        sizeof(float) * static_cast<std::uint64_t>(db.descriptor_size_);
    if (n > internal::RemainingBytes(payload) / feature_bytes) {
      throw std::runtime_error(what + ": truncated (model '" + m.name + "' announces " +
                               std::to_string(n) + " features of " +
                               std::to_string(feature_bytes) + " bytes, the payload has " +
                               std::to_string(internal::RemainingBytes(payload)) + " left)");
    }
    m.points_O.resize(n);
    m.labels.resize(n);
    m.descriptors = cv::Mat(static_cast<int>(n), db.descriptor_size_, CV_32F);
    for (std::uint64_t f = 0; f < n; ++f) {
      for (int k = 0; k < 3; ++k) m.points_O[f][k] = ReadPod<double>(payload, what);
      m.labels[f] = ReadPod<std::int32_t>(payload, what);
      identity[i].push_back(ReadPod<std::int32_t>(payload, what));
      payload.read(reinterpret_cast<char*>(m.descriptors.ptr<float>(static_cast<int>(f))),
                   static_cast<std::streamsize>(sizeof(float) * db.descriptor_size_));
      if (!payload) throw std::runtime_error(what + ": truncated (descriptors)");
      CheckFeatureContent(what, m, static_cast<int>(f));
    }
    if (n == 0) m.descriptors = cv::Mat();
    const auto has_table = ReadPod<std::uint8_t>(payload, what);
    if (has_table) {
      m.view_table = ViewTable::Read(payload, what + ": model '" + m.name + "'", m.num_features());
    }
    db.models_.push_back(std::move(m));
  }
  try {
    db.SetFeatureIdentities(identity);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(what + ": corrupt (" + e.what() + ")");
  }
  return db;
}

void ModelDatabase::UnifySharedFeatures() {
  const std::vector<std::vector<int>>& identity = identities_.identity;
  const int n = identities_.num_identities();
  std::vector<Eigen::Vector3d> sum_p(n, Eigen::Vector3d::Zero());
  std::vector<cv::Mat> sum_d(n);
  std::vector<int> count(n, 0);
  for (int i = 0; i < num_models(); ++i) {
    for (int f = 0; f < models_[i].num_features(); ++f) {
      const int id = identity[i][f];
      sum_p[id] += models_[i].points_O[f];
      cv::Mat d;
      models_[i].descriptors.row(f).convertTo(d, CV_64F);
      if (sum_d[id].empty()) sum_d[id] = d.clone(); else sum_d[id] += d;
      ++count[id];
    }
  }
  for (int i = 0; i < num_models(); ++i) {
    for (int f = 0; f < models_[i].num_features(); ++f) {
      const int id = identity[i][f];
      if (count[id] < 2) continue;
      models_[i].points_O[f] = sum_p[id] / count[id];
      cv::Mat mean = sum_d[id] / count[id];
      mean.convertTo(models_[i].descriptors.row(f), CV_32F);
    }
  }
}

int ModelDatabase::DropInconsistentlySharedFeatures() {
  const std::vector<std::vector<int>> identity = identities_.identity;
  std::map<int, std::set<int>> owners;  // identity -> models owning it
  for (int i = 0; i < num_models(); ++i) {
    for (int id : identity[i]) owners[id].insert(i);
  }
  int removed = 0;
  for (int i = 0; i < num_models(); ++i) {
    ModelEntry& m = models_[i];
    // The most common owner set of each face (ties: the smaller set, for determinism).
    std::map<int, std::map<std::set<int>, int>> counts;
    for (int f = 0; f < m.num_features(); ++f) ++counts[m.labels[f]][owners[identity[i][f]]];
    std::map<int, std::set<int>> mode;
    for (const auto& [label, c] : counts) {
      int best = -1;
      for (const auto& [set, n] : c) {
        if (n > best) {
          best = n;
          mode[label] = set;
        }
      }
    }
    std::vector<int> new_index(m.num_features(), -1);
    std::vector<int> kept_identity;
    ModelEntry kept;
    kept.name = m.name;
    kept.prior = m.prior;
    cv::Mat descriptors;
    for (int f = 0; f < m.num_features(); ++f) {
      const std::set<int>& owned_by = owners[identity[i][f]];
      // A feature every model has explains a view the same under every model: always kept.
      // (On a face with few features the mode is noise: the top face of box1 had two
      // box1-only features and one shared one, which alone was dropped -- from box1 only.)
      if (static_cast<int>(owned_by.size()) != num_models() && owned_by != mode[m.labels[f]]) {
        ++removed;
        continue;
      }
      new_index[f] = static_cast<int>(kept.points_O.size());
      kept.points_O.push_back(m.points_O[f]);
      descriptors.push_back(m.descriptors.row(f));
      kept.labels.push_back(m.labels[f]);
      kept_identity.push_back(identity[i][f]);
    }
    kept.descriptors = descriptors;
    if (!m.view_table.empty()) {
      const ViewTableGrid& grid = m.view_table.grid();
      std::vector<std::vector<ViewEntry>> bins(grid.num_bins());
      for (int b = 0; b < grid.num_bins(); ++b) {
        for (ViewEntry e : m.view_table.Entries(b)) {
          if (new_index[e.feature] < 0) continue;
          e.feature = new_index[e.feature];
          bins[b].push_back(e);
        }
      }
      kept.view_table = ViewTable::FromBins(grid, kept.num_features(), std::move(bins));
    }
    m = std::move(kept);
    identities_.identity[i] = std::move(kept_identity);
  }
  RebuildOwners();
  return removed;
}

}  // namespace nbv
