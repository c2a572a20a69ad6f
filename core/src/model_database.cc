#include "nbv/core/model_database.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>

#include "binary_io.h"

namespace nbv {
namespace {

constexpr char kMagic[8] = {'N', 'B', 'V', 'M', 'D', 'B', '0', '1'};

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
  return m.num_features() - 1;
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
    if (!(m.prior >= 0.0) || !std::isfinite(m.prior)) {
      std::ostringstream os;
      os << id << ": prior = " << m.prior << ", must be >= 0";
      throw std::invalid_argument(os.str());
    }
    sum += m.prior;
  }
  if (std::abs(sum - 1.0) > 1e-6) {
    std::ostringstream os;
    os << std::setprecision(10) << "ModelDatabase: priors sum to " << sum
       << ", must sum to 1 (within 1e-6)";
    throw std::invalid_argument(os.str());
  }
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
  if (fp != fingerprint_) {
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
  for (const ModelEntry& m : models_) {
    WriteString(payload, m.name);
    WritePod<double>(payload, m.prior);
    WritePod<std::uint64_t>(payload, m.points_O.size());
    for (int f = 0; f < m.num_features(); ++f) {
      for (int k = 0; k < 3; ++k) WritePod<double>(payload, m.points_O[f][k]);
      WritePod<std::int32_t>(payload, m.labels[f]);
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
  if (size > (1ull << 36)) throw std::runtime_error(what + ": corrupt (payload size)");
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
  if (num_models > 1000000) throw std::runtime_error(what + ": corrupt (model count)");
  for (std::uint64_t i = 0; i < num_models; ++i) {
    ModelEntry m;
    m.name = ReadString(payload, what);
    m.prior = ReadPod<double>(payload, what);
    const auto n = ReadPod<std::uint64_t>(payload, what);
    if (n > 10000000) throw std::runtime_error(what + ": corrupt (feature count)");
    m.points_O.resize(n);
    m.labels.resize(n);
    m.descriptors = cv::Mat(static_cast<int>(n), db.descriptor_size_, CV_32F);
    for (std::uint64_t f = 0; f < n; ++f) {
      for (int k = 0; k < 3; ++k) m.points_O[f][k] = ReadPod<double>(payload, what);
      m.labels[f] = ReadPod<std::int32_t>(payload, what);
      payload.read(reinterpret_cast<char*>(m.descriptors.ptr<float>(static_cast<int>(f))),
                   static_cast<std::streamsize>(sizeof(float) * db.descriptor_size_));
      if (!payload) throw std::runtime_error(what + ": truncated (descriptors)");
    }
    if (n == 0) m.descriptors = cv::Mat();
    const auto has_table = ReadPod<std::uint8_t>(payload, what);
    if (has_table) m.view_table = ViewTable::Read(payload, what);
    if (!m.view_table.empty() && m.view_table.num_features() != m.num_features()) {
      throw std::runtime_error(what + ": model '" + m.name + "' view table has " +
                               std::to_string(m.view_table.num_features()) + " features, model " +
                               std::to_string(m.num_features()));
    }
    db.models_.push_back(std::move(m));
  }
  return db;
}

}  // namespace nbv
