#pragma once

#include <string>
#include <utility>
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
  std::vector<int> labels;               ///< face label per feature (BoxFaceLabel), -1 none
  ViewTable view_table;

  int num_features() const { return static_cast<int>(points_O.size()); }
};

/// Which features of different models are one physical feature (a face several models
/// share): identity[i][f] is equal for those features. Identities are 0, 1, ... in order
/// of first appearance (model 0's features first).
struct FeatureIdentities {
  std::vector<std::vector<int>> identity;                ///< [model][feature] -> identity
  std::vector<std::vector<std::pair<int, int>>> owners;  ///< [identity] -> (model, feature)
  int num_identities() const { return static_cast<int>(owners.size()); }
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
///   db.SetFeatureIdentities(identity);  // which features models share (default: none)
///   db.Validate();  db.Save(path);
///
/// The database owns the cross-model feature identities: training computes them once
/// (ShareFeaturesAcrossModels in shared_features.h) and they are saved with the file; the
/// matcher, the tracker, the planner's fast path and the greedy baseline read them here.
class ModelDatabase {
 public:
  /// Adds a model; returns its index. Throws std::invalid_argument for an empty or repeated
  /// name or a negative / non-finite prior.
  int AddModel(const std::string& name, double prior);
  /// Adds one trained feature to model `model`: its point in O and a 1xD CV_32F descriptor
  /// (every feature of the database must have the same D). The feature gets an identity of
  /// its own (shared with no other feature) until SetFeatureIdentities. Returns the
  /// feature index.
  int AddFeature(int model, const Eigen::Vector3d& p_O, const cv::Mat& descriptor,
                 int label = -1);
  /// Sets the view table; its feature count must equal the model's.
  void SetViewTable(int model, ViewTable table);

  /// Sets which features are one physical feature across models (identity[i][f] equal;
  /// e.g. from MatchFeatureIdentities in model_matcher.h). Identities are renumbered 0, 1,
  /// ... in order of first appearance. The one check of identity lists: throws
  /// std::invalid_argument when `identity` does not have one list per model, one entry per
  /// feature, or has a negative entry.
  void SetFeatureIdentities(const std::vector<std::vector<int>>& identity);
  /// The cross-model feature identities (one per feature; shared ones as last set).
  const FeatureIdentities& feature_identities() const { return identities_; }
  /// Whether feature f of model i has an owner in another model.
  bool IsSharedWithAnotherModel(int model, int feature) const;

  /// Makes features of one identity share their view-table statistics: in every bin each
  /// owner's P_d becomes the owners' mean (a feature absent from a bin counts as P_d = 0)
  /// and its noise the P_d-weighted mean. Faces shared between models but trained
  /// separately then carry identical detection statistics, so that seeing them cannot
  /// favour one model through sampling noise of the training views (negative information
  /// would otherwise drift the probabilities). Throws std::invalid_argument when a model
  /// has no view table or the view tables use different grids.
  void PoolSharedViewStatistics();
  /// Gives features of one identity one object-frame point and one descriptor: the means
  /// over their owners. Separately trained copies of a shared face then predict identical
  /// measurements, so that seeing it is equally likely under every model that has it
  /// (training noise of a millimetre per point, over ~100 points a frame, would otherwise
  /// favour one model).
  void UnifySharedFeatures();
  /// Removes the features whose set of owning models (by identity) differs from the most
  /// common owner set among the features of the same model and face label (labels[f]; -1
  /// counts as one face): a feature that training found on one copy of a shared face but
  /// not on another, or a distinct-face feature that happens to resemble another model's.
  /// Features that every model owns are always kept (they cannot favour a model).
  /// Such features would make seeing a shared face favour whichever models happened to keep
  /// them. View tables and identities are reindexed. Returns the number of features removed.
  int DropInconsistentlySharedFeatures();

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

  /// One binary file: magic "NBVMDB01", format version, payload (with each feature's
  /// identity since version 2), FNV-1a checksum.
  /// Throws std::runtime_error naming the file on I/O failure.
  void Save(const std::string& path) const;
  /// Throws std::runtime_error naming the file and the problem: missing, wrong magic,
  /// unsupported version, truncated, checksum mismatch, inconsistent contents, or content
  /// no training writes (named with the model, the feature index and the value): a prior
  /// outside [0, 1], a model point not finite or beyond kMaxPointCoordinateM of O, a
  /// descriptor entry not finite, a view-table noise outside ViewTable's range.
  static ModelDatabase Load(const std::string& path);

  /// The largest |coordinate| of a model point in O that Load accepts (m).
  static constexpr double kMaxPointCoordinateM = 10.0;

  /// 2: feature identities are stored (version 1 files get an error that says to retrain).
  static constexpr int kFormatVersion = 2;

 private:
  void CheckModel(int model, const char* where) const;
  void RebuildOwners();
  std::vector<ModelEntry> models_;
  FeatureIdentities identities_;
  int descriptor_size_ = 0;
  std::string fingerprint_;
};

}  // namespace nbv
