#include "nbv/core/training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "nbv/core/check.h"
#include "nbv/core/internal/descriptor_distance.h"
#include "nbv/core/internal/binary_io.h"
#include "nbv/core/internal/fingerprint_archive.h"

namespace nbv {
namespace {

bool InsideBox(const Eigen::Vector3d& p_O, const Eigen::Vector3d& size, double margin) {
  return std::abs(p_O.x()) <= size.x() / 2 + margin && std::abs(p_O.y()) <= size.y() / 2 + margin &&
         p_O.z() >= -margin && p_O.z() <= size.z() + margin;
}

}  // namespace

namespace {

// What one model's training views gave.
struct ModelViews {
  std::vector<TrainingObservation> observations;
  std::vector<Eigen::Isometry3d> X_CO_of_view;
  std::vector<int> bin_of_view;
  std::vector<MergedFeature> merged;
};

// A feature as written to the database: the members (model, merged feature) it stands for
// (one unless shared across models) and its canonical point and descriptor.
struct SharedFeature {
  std::vector<std::pair<int, int>> members;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  std::vector<double> sum_descriptor;
  double weight = 0.0;
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
  std::vector<float> descriptor;
  int last_model = -1;

  std::set<int> viewpoints;  // training viewpoints it was seen from, in any model

  void Add(int model, int feature, const MergedFeature& f,
           const std::vector<TrainingObservation>& observations) {
    for (int i : f.observations) viewpoints.insert(observations[i].view);
    const double w = static_cast<double>(f.observations.size());
    if (sum_descriptor.empty()) {
      sum_descriptor.assign(f.descriptor.cols, 0.0);
      descriptor.assign(f.descriptor.cols, 0.0f);
    }
    members.emplace_back(model, feature);
    sum_p += w * f.p_O;
    const float* d = f.descriptor.ptr<float>(0);
    for (size_t k = 0; k < sum_descriptor.size(); ++k) sum_descriptor[k] += w * d[k];
    weight += w;
    p_O = sum_p / weight;
    for (size_t k = 0; k < sum_descriptor.size(); ++k) {
      descriptor[k] = static_cast<float>(sum_descriptor[k] / weight);
    }
    last_model = model;
  }
};

// Groups the models' merged features: in model order, a feature joins the group (without a
// member of its own model yet) whose canonical point is within merge_distance_m and whose
// descriptor is closest within merge_descriptor_distance; otherwise it starts a group.
// group_of[m][f] is the group of model m's feature f.
std::vector<SharedFeature> GroupAcrossModels(const std::vector<ModelViews>& models,
                                             const TrainingOptions& options,
                                             std::vector<std::vector<int>>* group_of) {
  std::vector<SharedFeature> groups;
  group_of->assign(models.size(), {});
  const double r2 = options.merge_distance_m * options.merge_distance_m;
  for (size_t m = 0; m < models.size(); ++m) {
    const std::vector<MergedFeature>& merged = models[m].merged;
    (*group_of)[m].assign(merged.size(), -1);
    // Groups formed by earlier models only: a model's own features never merge.
    const size_t searchable = groups.size();
    for (size_t f = 0; f < merged.size(); ++f) {
      int best = -1;
      float best_distance = std::numeric_limits<float>::max();
      if (options.share_features_across_models) {
        for (size_t g = 0; g < searchable; ++g) {
          if (groups[g].last_model == static_cast<int>(m)) continue;
          if ((groups[g].p_O - merged[f].p_O).squaredNorm() >= r2) continue;
          const float dd = internal::DescriptorDistance(
              groups[g].descriptor.data(), merged[f].descriptor.ptr<float>(0),
              static_cast<int>(groups[g].descriptor.size()));
          if (dd < options.merge_descriptor_distance && dd < best_distance) {
            best_distance = dd;
            best = static_cast<int>(g);
          }
        }
      }
      if (best < 0) {
        groups.emplace_back();
        best = static_cast<int>(groups.size()) - 1;
      }
      groups[best].Add(static_cast<int>(m), static_cast<int>(f), merged[f], models[m].observations);
      (*group_of)[m][f] = best;
    }
  }
  return groups;
}

// Which training observations are twins of an observation of another model that went to a
// different database feature: found in the same view at the same place with the same look
// (renders of faces two models share are the same image), yet assigned differently -- a
// silhouette patch merged into one model's distinguishing-face feature and into another
// model's shared-face feature, say. Such a detection is evidence about an appearance both
// models have; counted for one model's own feature only, it would make a view of shared
// faces favour the other model (negative information on every frame). ambiguous[m][i] for
// model m's observation i; feature_of[m][i] is its database group, -1 when not kept.
std::vector<std::vector<char>> AmbiguousObservations(const std::vector<ModelViews>& models,
                                                     const std::vector<std::vector<int>>& group_of,
                                                     const std::vector<std::vector<int>>& kept,
                                                     const TrainingOptions& options) {
  const size_t num_models = models.size();
  std::vector<std::vector<int>> feature_of(num_models);
  for (size_t m = 0; m < num_models; ++m) {
    feature_of[m].assign(models[m].observations.size(), -1);
    for (int f : kept[m]) {
      for (int i : models[m].merged[f].observations) feature_of[m][i] = group_of[m][f];
    }
  }
  // Observations are in view order: the index range of each view per model.
  auto view_range = [&](size_t m, int v) {
    const auto& obs = models[m].observations;
    auto lo = std::lower_bound(obs.begin(), obs.end(), v,
                               [](const TrainingObservation& o, int view) { return o.view < view; });
    auto hi = std::upper_bound(obs.begin(), obs.end(), v,
                               [](int view, const TrainingObservation& o) { return view < o.view; });
    return std::make_pair(static_cast<int>(lo - obs.begin()), static_cast<int>(hi - obs.begin()));
  };
  const double r = 0.25 * options.merge_distance_m;
  const double max_desc = 0.25 * options.merge_descriptor_distance;
  std::vector<std::vector<char>> ambiguous(num_models);
  for (size_t m = 0; m < num_models; ++m) ambiguous[m].assign(models[m].observations.size(), 0);
  const int num_views = models.empty() ? 0 : static_cast<int>(models[0].X_CO_of_view.size());
  for (int v = 0; v < num_views; ++v) {
    for (size_t a = 0; a < num_models; ++a) {
      const auto [a_lo, a_hi] = view_range(a, v);
      for (size_t b = a + 1; b < num_models; ++b) {
        const auto [b_lo, b_hi] = view_range(b, v);
        for (int i = a_lo; i < a_hi; ++i) {
          const TrainingObservation& oa = models[a].observations[i];
          for (int j = b_lo; j < b_hi; ++j) {
            const TrainingObservation& ob = models[b].observations[j];
            if ((oa.p_O - ob.p_O).squaredNorm() > r * r) continue;
            if (cv::norm(oa.descriptor, ob.descriptor, cv::NORM_L2) > max_desc) continue;
            if (feature_of[a][i] != feature_of[b][j]) ambiguous[a][i] = ambiguous[b][j] = 1;
          }
        }
      }
    }
  }
  return ambiguous;
}

// Per-bin detection statistics of one database feature, pooled over its members' views.
struct BinStats {
  double views = 0.0;
  double detections = 0.0;
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
};

// Step 1 for one model: shows it, looks at it from every viewpoint and keeps the stereo
// features inside its bounding box, in O; then merges them across views (every merged
// feature for now: the views-per-feature threshold is applied after the grouping across
// models, to the views of all models that have the feature).
ModelViews ObserveModel(int m, const ModelSet& set, TrainingStage& stage,
                        const std::vector<Eigen::Isometry3d>& viewpoints,
                        const TrainingOptions& options, const TrainingProgressCallback& progress) {
  const ModelSpec& spec = set.models[m];
  const StereoFeatureExtractor extractor(options.features);
  const Eigen::Isometry3d X_OW = options.X_WO.inverse();
  ModelViews mv;
  stage.ShowModel(m, options.X_WO);
  const StereoCalibration calibration = stage.camera().calibration();
  for (size_t v = 0; v < viewpoints.size(); ++v) {
    const Eigen::Isometry3d X_WC = stage.MoveCameraTo(options.X_WO * viewpoints[v]);
    const Eigen::Isometry3d X_OC = X_OW * X_WC;
    mv.X_CO_of_view.push_back(X_OC.inverse());
    mv.bin_of_view.push_back(options.view_table_grid.BinOfRelativePose(mv.X_CO_of_view.back()));
    const Measurement meas = extractor.Extract(stage.camera().Grab(), calibration);
    int on_model = 0;
    for (size_t k = 0; k < meas.features.size(); ++k) {
      const Eigen::Vector3d p_O = X_OC * meas.features[k].p_C;
      if (!InsideBox(p_O, spec.size_m, options.bounding_box_margin_m)) continue;
      TrainingObservation o;
      o.view = static_cast<int>(v);
      o.p_O = p_O;
      o.p_C = meas.features[k].p_C;
      o.descriptor = meas.descriptors.row(static_cast<int>(k)).clone();
      mv.observations.push_back(std::move(o));
      ++on_model;
    }
    if (progress) {
      TrainingProgress p;
      p.model = m;
      p.num_models = static_cast<int>(set.models.size());
      p.model_name = spec.name;
      p.view = static_cast<int>(v) + 1;
      p.num_views = static_cast<int>(viewpoints.size());
      p.view_features = on_model;
      progress(p);
    }
  }
  TrainingOptions every_feature = options;
  every_feature.min_views_per_feature = 1;
  mv.merged = MergeObservations(mv.observations, every_feature);
  return mv;
}

// Step 2: per model, its merged features whose group was seen from at least
// min_views_per_feature distinct viewpoints by the models that have it together (a
// mis-triangulation repeated in two models' renders of one view is not confirmed).
// Throws, naming the model, when a model keeps none.
std::vector<std::vector<int>> KeptFeatures(const ModelSet& set, const std::vector<ModelViews>& models,
                                           const std::vector<SharedFeature>& groups,
                                           const std::vector<std::vector<int>>& group_of,
                                           const TrainingOptions& options,
                                           const TrainingProgressCallback& progress,
                                           int num_views) {
  const int num_models = static_cast<int>(models.size());
  std::vector<std::vector<int>> kept(num_models);
  for (int m = 0; m < num_models; ++m) {
    for (size_t f = 0; f < models[m].merged.size(); ++f) {
      if (static_cast<int>(groups[group_of[m][f]].viewpoints.size()) >= options.min_views_per_feature) {
        kept[m].push_back(static_cast<int>(f));
      }
    }
    const ModelSpec& spec = set.models[m];
    if (kept[m].empty()) {
      throw std::runtime_error("training model '" + spec.name + "' (mesh '" + spec.mesh_path +
                               "'): no stereo feature on the model was seen in at least " +
                               std::to_string(options.min_views_per_feature) +
                               " views; is the model textured and in view?");
    }
    if (progress) {
      TrainingProgress p;
      p.model = m;
      p.num_models = num_models;
      p.model_name = spec.name;
      p.view = num_views;
      p.num_views = num_views;
      p.model_done = true;
      p.model_features = static_cast<int>(kept[m].size());
      progress(p);
    }
  }
  return kept;
}

// Step 3 for one model: its kept features (each group's canonical point and descriptor)
// and its view table, whose statistics are pooled over every model that has the feature
// (so shared features get identical entries in every model that shares them).
void WriteModel(int m, const ModelSet& set, const std::vector<ModelViews>& models,
                const std::vector<SharedFeature>& groups,
                const std::vector<std::vector<int>>& group_of,
                const std::vector<std::vector<int>>& kept,
                const std::vector<std::vector<char>>& ambiguous,
                const std::vector<std::map<int, double>>& views_per_bin,
                const TrainingOptions& options, ModelDatabase* db,
                TrainingModelSummary* summary) {
  const ModelSpec& spec = set.models[m];
  const ModelViews& mv = models[m];
  const int model = db->AddModel(spec.name, spec.prior);
  // bin -> expected entries of this model's features in that bin.
  std::map<int, std::vector<ViewTableBuilder::Expected>> expected;
  int shared = 0;
  std::vector<double> views_per_feature;
  for (int f : kept[m]) {
    const SharedFeature& g = groups[group_of[m][f]];
    cv::Mat descriptor(1, static_cast<int>(g.descriptor.size()), CV_32F);
    std::copy(g.descriptor.begin(), g.descriptor.end(), descriptor.ptr<float>(0));
    const int feature = db->AddFeature(model, g.p_O, descriptor, BoxFaceLabel(g.p_O, spec.size_m));
    if (g.members.size() > 1) ++shared;
    views_per_feature.push_back(static_cast<double>(mv.merged[f].observations.size()));
    std::map<int, BinStats> stats;
    for (const auto& [k, member] : g.members) {
      for (const auto& [bin, n] : views_per_bin[k]) stats[bin].views += n;
      for (int i : models[k].merged[member].observations) {
        if (!ambiguous[k].empty() && ambiguous[k][i]) continue;  // not this feature's evidence
        const TrainingObservation& o = models[k].observations[i];
        BinStats& s = stats[models[k].bin_of_view[o.view]];
        s.detections += 1.0;
        s.sum_sq += (o.p_C - models[k].X_CO_of_view[o.view] * g.p_O).cwiseAbs2();
      }
    }
    for (const auto& [bin, s] : stats) {
      if (s.detections <= 0.0 || s.views <= 0.0) continue;
      ViewTableBuilder::Expected e;
      e.feature = feature;
      e.detect_probability = std::min(1.0, s.detections / s.views);
      e.sigma_C = (s.sum_sq / s.detections).cwiseSqrt();
      expected[bin].push_back(e);
    }
  }
  ViewTableBuilder builder(options.view_table_grid, static_cast<int>(kept[m].size()),
                           options.default_sigma_C);
  // One expected observation per bin this model was viewed in, at one of its views there.
  std::map<int, bool> added;
  for (size_t v = 0; v < mv.X_CO_of_view.size(); ++v) {
    const int bin = mv.bin_of_view[v];
    if (added[bin]) continue;
    added[bin] = true;
    builder.AddExpectedObservation(mv.X_CO_of_view[v], expected[bin]);
  }
  db->SetViewTable(model, builder.Build());

  summary->name = spec.name;
  summary->views = static_cast<int>(mv.X_CO_of_view.size());
  summary->observations = static_cast<int>(mv.observations.size());
  summary->merged_features = static_cast<int>(kept[m].size());
  summary->shared_features = shared;
  std::nth_element(views_per_feature.begin(),
                   views_per_feature.begin() + views_per_feature.size() / 2,
                   views_per_feature.end());
  summary->median_views_per_feature = views_per_feature[views_per_feature.size() / 2];
}

}  // namespace

ModelDatabase TrainModelDatabase(const ModelSet& set, TrainingStage& stage,
                                 const TrainingOptions& options,
                                 const TrainingProgressCallback& progress,
                                 std::vector<TrainingModelSummary>* summary) {
  options.Validate();
  set.Validate();
  const std::vector<Eigen::Isometry3d> viewpoints = TrainingViewpoints(options);
  const int num_models = static_cast<int>(set.models.size());

  // 1. Look at every model from every viewpoint; merge each model's features across views.
  std::vector<ModelViews> models;
  for (int m = 0; m < num_models; ++m) {
    models.push_back(ObserveModel(m, set, stage, viewpoints, options, progress));
  }
  // 2. Features several models have (the box set's shared faces) become one feature; it is
  // kept when seen often enough by those models together.
  std::vector<std::vector<int>> group_of;
  const std::vector<SharedFeature> groups = GroupAcrossModels(models, options, &group_of);
  const std::vector<std::vector<int>> kept = KeptFeatures(
      set, models, groups, group_of, options, progress, static_cast<int>(viewpoints.size()));
  const std::vector<std::vector<char>> ambiguous =
      options.share_features_across_models
          ? AmbiguousObservations(models, group_of, kept, options)
          : std::vector<std::vector<char>>(num_models);
  // 3. Write each model.
  ModelDatabase db;
  db.set_model_set_fingerprint(set.Fingerprint() + "/" + TrainingFingerprint(options));
  std::vector<std::map<int, double>> views_per_bin(num_models);
  for (int m = 0; m < num_models; ++m) {
    for (int b : models[m].bin_of_view) views_per_bin[m][b] += 1.0;
  }
  std::vector<TrainingModelSummary> summaries(num_models);
  for (int m = 0; m < num_models; ++m) {
    WriteModel(m, set, models, groups, group_of, kept, ambiguous, views_per_bin, options, &db,
               &summaries[m]);
  }
  if (summary != nullptr) *summary = std::move(summaries);
  // 4. Which features are one feature across models, decided once, stored in the database
  // (learned apart, no feature is shared: each keeps an identity of its own).
  if (options.share_features_across_models) ShareFeaturesAcrossModels(options.shared_features, &db);
  db.Validate();
  return db;
}

std::string TrainingFingerprint(const TrainingOptions& options) {
  // Every field TrainingOptions::Serialize lists, by name: all of them decide the database.
  TrainingOptions o = options;
  internal::FingerprintArchive archive;
  o.Serialize(&archive);
  std::ostringstream text;
  text << "v" << kTrainingAlgorithmVersion << archive.text();
  const std::string bytes = text.str();
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0')
      << internal::Fnv1a64(bytes.data(), bytes.size());
  return hex.str();
}

namespace {

// The database at `path` loaded once and checked against `set` and, when given, the
// training options; "" when it is usable.
std::string StaleReason(const std::string& path, const ModelSet& set,
                        const TrainingOptions* options) {
  if (!std::filesystem::exists(path)) return "model database '" + path + "' does not exist";
  std::string fingerprint;
  try {
    const ModelDatabase db = ModelDatabase::Load(path);
    db.CheckBuiltFrom(set);
    fingerprint = db.model_set_fingerprint();
  } catch (const std::exception& e) {
    return e.what();
  }
  if (options == nullptr) return "";
  const std::string wanted = TrainingFingerprint(*options);
  const size_t slash = fingerprint.find('/');
  const std::string trained = slash == std::string::npos ? "" : fingerprint.substr(slash + 1);
  if (trained != wanted) {
    return "model database '" + path + "' was trained with other training options or an " +
           "older training procedure (training fingerprint '" + trained + "', now '" + wanted +
           "'): retrain it";
  }
  return "";
}

}  // namespace

std::string DatabaseStaleReason(const std::string& path, const ModelSet& set,
                                const TrainingOptions& options) {
  return StaleReason(path, set, &options);
}

std::string DatabaseStaleReason(const std::string& path, const ModelSet& set) {
  return StaleReason(path, set, nullptr);
}

ModelDatabase LoadOrTrainModelDatabase(
    const std::string& path, const ModelSet& set,
    const std::function<std::unique_ptr<TrainingStage>()>& make_stage,
    const TrainingOptions& options, const TrainingProgressCallback& progress, bool* retrained) {
  const std::string reason = DatabaseStaleReason(path, set, options);
  if (reason.empty()) {
    if (retrained != nullptr) *retrained = false;
    return ModelDatabase::Load(path);
  }
  std::unique_ptr<TrainingStage> stage = make_stage();
  NBV_DEMAND(stage != nullptr, "make_stage returned no TrainingStage");
  ModelDatabase db = TrainModelDatabase(set, *stage, options, progress);
  db.Save(path);
  if (retrained != nullptr) *retrained = true;
  return db;
}

}  // namespace nbv
