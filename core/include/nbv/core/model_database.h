#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "nbv/core/model_set.h"
#include "nbv/core/view_table.h"

namespace nbv {

/// One known model M_i as learned in the training phase (paper Sec. IV-A): its trained
/// features (object-frame points with descriptors) and its view table.
struct ModelEntry {
  std::string name;
  double prior = 0.0;                    ///< P_o,i (Eq. 15)
  std::vector<Eigen::Vector3d> points_O;  ///< feature f at points_O[f] in O (m)
  cv::Mat descriptors;                   ///< row f is feature f's descriptor, CV_32F
  std::vector<int> labels;               ///< optional face / identity label per feature, -1 none
  ViewTable view_table;

  int num_features() const { return static_cast<int>(points_O.size()); }
};

/// The database M = {M_1, M_2, ...} of known models (paper Sec. III-A) and the ModelSet
/// fingerprint it was built from. Index i is model M_i everywhere (as in the ModelSet).
///
/// Builder-style use (the training phase):
///   ModelDatabase db;  db.set_model_set_fingerprint(set.Fingerprint());
///   int m = db.AddModel("box1", 0.25);
///   int f = db.AddFeature(m, p_O, descriptor_row, label);   // once per feature
///   ViewTableBuilder vb(grid, db.model(m).num_features());  ... vb.AddObservation(...)
///   db.SetViewTable(m, vb.Build());
///   db.Validate();  db.Save(path);
class ModelDatabase {
 public:
  /// Adds a model; returns its index. Throws std::invalid_argument for an empty or repeated
  /// name or a negative / non-finite prior.
  int AddModel(const std::string& name, double prior);
  /// Adds one trained feature to model `model`: its point in O and a 1xD CV_32F descriptor
  /// (every feature of the database must have the same D). Returns the feature index.
  int AddFeature(int model, const Eigen::Vector3d& p_O, const cv::Mat& descriptor,
                 int label = -1);
  /// Sets the view table; its feature count must equal the model's.
  void SetViewTable(int model, ViewTable table);

  /// Makes features that are one physical feature in several models (equal
  /// identity[i][f], e.g. from MatchFeatureIdentities in model_matcher.h) share their
  /// view-table statistics: in every bin each owner's P_d becomes the owners' mean (a
  /// feature absent from a bin counts as P_d = 0) and its noise the P_d-weighted mean.
  /// Faces shared between models but trained separately then carry identical detection
  /// statistics, so that seeing them cannot favour one model through sampling noise of the
  /// training views (negative information would otherwise drift the probabilities).
  /// Throws std::invalid_argument when `identity` does not fit the models, a model has no
  /// view table, or the view tables use different grids.
  void PoolSharedViewStatistics(const std::vector<std::vector<int>>& identity);
  /// Gives features that are one physical feature in several models (equal identity[i][f])
  /// one object-frame point and one descriptor: the means over their owners. Separately
  /// trained copies of a shared face then predict identical measurements, so that seeing
  /// it is equally likely under every model that has it (training noise of a millimetre
  /// per point, over ~100 points a frame, would otherwise favour one model). Throws
  /// std::invalid_argument when `identity` does not fit the models.
  void UnifySharedFeatures(const std::vector<std::vector<int>>& identity);
  /// Removes the features whose set of owning models (equal identity[i][f]) differs from the
  /// most common owner set among the features of the same model and face label (labels[f];
  /// -1 counts as one face): a feature that training found on one copy of a shared face but
  /// not on another, or a distinct-face feature that happens to resemble another model's.
  /// Features that every model owns are always kept (they cannot favour a model).
  /// Such features would make seeing a shared face favour whichever models happened to keep
  /// them. View tables are reindexed. Returns the number of features removed. Throws
  /// std::invalid_argument when `identity` does not fit the models.
  int DropInconsistentlySharedFeatures(const std::vector<std::vector<int>>& identity);

  int num_models() const { return static_cast<int>(models_.size()); }
  const ModelEntry& model(int i) const;
  const std::vector<ModelEntry>& models() const { return models_; }
  /// Descriptor length D (0 before the first feature).
  int descriptor_size() const { return descriptor_size_; }
  std::vector<double> priors() const;

  const std::string& model_set_fingerprint() const { return fingerprint_; }
  void set_model_set_fingerprint(const std::string& fingerprint) { fingerprint_ = fingerprint; }

  /// Throws std::invalid_argument naming the model and what is wrong: no models, a model
  /// without features or view table, priors negative or not summing to 1 within 1e-6.
  void Validate() const;
  /// Throws std::runtime_error when this database was not built from `set`: the
  /// fingerprints differ, or the model names / count differ. The message says to retrain.
  void CheckBuiltFrom(const ModelSet& set) const;

  /// One binary file: magic "NBVMDB01", format version, payload, FNV-1a checksum.
  /// Throws std::runtime_error naming the file on I/O failure.
  void Save(const std::string& path) const;
  /// Throws std::runtime_error naming the file and the problem: missing, wrong magic,
  /// unsupported version, truncated, checksum mismatch, inconsistent contents.
  static ModelDatabase Load(const std::string& path);

  static constexpr int kFormatVersion = 1;

 private:
  void CheckModel(int model, const char* where) const;
  std::vector<ModelEntry> models_;
  int descriptor_size_ = 0;
  std::string fingerprint_;
};

}  // namespace nbv
