#include "nbv/core/training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "nbv/core/check.h"

namespace nbv {
namespace {

bool InsideBox(const Eigen::Vector3d& p_O, const Eigen::Vector3d& size, double margin) {
  return std::abs(p_O.x()) <= size.x() / 2 + margin && std::abs(p_O.y()) <= size.y() / 2 + margin &&
         p_O.z() >= -margin && p_O.z() <= size.z() + margin;
}

}  // namespace

ModelDatabase TrainModelDatabase(const ModelSet& set, TrainingStage& stage,
                                 const TrainingOptions& options,
                                 const TrainingProgressCallback& progress,
                                 std::vector<TrainingModelSummary>* summary) {
  options.Validate();
  set.Validate();
  const std::vector<Eigen::Isometry3d> viewpoints = TrainingViewpoints(options);
  const StereoFeatureExtractor extractor(options.features);
  const Eigen::Isometry3d X_OW = options.X_WO.inverse();

  ModelDatabase db;
  db.set_model_set_fingerprint(set.Fingerprint());
  if (summary != nullptr) summary->clear();
  const int num_models = static_cast<int>(set.models.size());
  for (int m = 0; m < num_models; ++m) {
    const ModelSpec& spec = set.models[m];
    stage.ShowModel(m, options.X_WO);
    const StereoCalibration calibration = stage.camera().calibration();

    std::vector<TrainingObservation> observations;
    std::vector<Eigen::Isometry3d> X_CO_of_view;
    X_CO_of_view.reserve(viewpoints.size());
    for (size_t v = 0; v < viewpoints.size(); ++v) {
      const Eigen::Isometry3d X_WC = stage.MoveCameraTo(options.X_WO * viewpoints[v]);
      const Eigen::Isometry3d X_OC = X_OW * X_WC;
      X_CO_of_view.push_back(X_OC.inverse());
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
        observations.push_back(std::move(o));
        ++on_model;
      }
      if (progress) {
        TrainingProgress p;
        p.model = m;
        p.num_models = num_models;
        p.model_name = spec.name;
        p.view = static_cast<int>(v) + 1;
        p.num_views = static_cast<int>(viewpoints.size());
        p.view_features = on_model;
        progress(p);
      }
    }

    const std::vector<MergedFeature> merged = MergeObservations(observations, options);
    if (merged.empty()) {
      throw std::runtime_error("training model '" + spec.name + "' (mesh '" + spec.mesh_path +
                               "'): no stereo feature on the model was seen in at least " +
                               std::to_string(options.min_views_per_feature) +
                               " views; is the model textured and in view?");
    }
    const int model = db.AddModel(spec.name, spec.prior);
    // Which merged feature each observation became, per view, for the view table.
    std::vector<std::vector<ViewTableBuilder::Detection>> detections(viewpoints.size());
    std::vector<double> views_per_feature;
    for (size_t f = 0; f < merged.size(); ++f) {
      const int feature =
          db.AddFeature(model, merged[f].p_O, merged[f].descriptor, BoxFaceLabel(merged[f].p_O, spec.size_m));
      for (int i : merged[f].observations) {
        const TrainingObservation& o = observations[i];
        ViewTableBuilder::Detection d;
        d.feature = feature;
        d.residual_C = o.p_C - X_CO_of_view[o.view] * merged[f].p_O;
        d.has_residual = true;
        detections[o.view].push_back(d);
      }
      views_per_feature.push_back(static_cast<double>(merged[f].observations.size()));
    }
    ViewTableBuilder builder(options.view_table_grid, static_cast<int>(merged.size()),
                             options.default_sigma_C);
    for (size_t v = 0; v < viewpoints.size(); ++v) {
      std::sort(detections[v].begin(), detections[v].end(),
                [](const auto& a, const auto& b) { return a.feature < b.feature; });
      builder.AddObservation(X_CO_of_view[v], detections[v]);
    }
    db.SetViewTable(model, builder.Build());

    if (summary != nullptr) {
      TrainingModelSummary s;
      s.name = spec.name;
      s.views = static_cast<int>(viewpoints.size());
      s.observations = static_cast<int>(observations.size());
      s.merged_features = static_cast<int>(merged.size());
      std::nth_element(views_per_feature.begin(),
                       views_per_feature.begin() + views_per_feature.size() / 2,
                       views_per_feature.end());
      s.median_views_per_feature = views_per_feature[views_per_feature.size() / 2];
      summary->push_back(s);
    }
    if (progress) {
      TrainingProgress p;
      p.model = m;
      p.num_models = num_models;
      p.model_name = spec.name;
      p.view = static_cast<int>(viewpoints.size());
      p.num_views = static_cast<int>(viewpoints.size());
      p.model_done = true;
      p.model_features = static_cast<int>(merged.size());
      progress(p);
    }
  }
  db.Validate();
  return db;
}

std::string DatabaseStaleReason(const std::string& path, const ModelSet& set) {
  if (!std::filesystem::exists(path)) return "model database '" + path + "' does not exist";
  try {
    const ModelDatabase db = ModelDatabase::Load(path);
    db.CheckBuiltFrom(set);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

ModelDatabase LoadOrTrainModelDatabase(
    const std::string& path, const ModelSet& set,
    const std::function<std::unique_ptr<TrainingStage>()>& make_stage,
    const TrainingOptions& options, const TrainingProgressCallback& progress, bool* retrained) {
  const std::string reason = DatabaseStaleReason(path, set);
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
