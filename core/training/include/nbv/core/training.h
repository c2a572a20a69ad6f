#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "nbv/core/look_at.h"
#include "nbv/core/measurement.h"
#include "nbv/core/model_database.h"
#include "nbv/core/model_set.h"
#include "nbv/core/name_value.h"
#include "nbv/core/shared_features.h"
#include "nbv/core/stereo_feature_extractor.h"
#include "nbv/core/training_stage.h"
#include "nbv/core/view_table.h"

namespace nbv {

/// How the training phase looks at each model (paper Sec. IV-A: "the database of features
/// for each model was generated during an off-line training phase in which the robot was
/// allowed to learn each object from varying viewpoints").
///
/// Viewpoints: for every distance d and height h, `num_azimuths` camera positions evenly
/// round the object at p_OC = (d cos a, d sin a, h) in the object frame O, each looking at
/// the object's z axis, pitched down by `pitch_down_rad` from horizontal (0: optical axis
/// horizontal, like the ER-1's head). The azimuths are the centres of `num_azimuths` equal
/// sectors from `first_azimuth_rad`: a_k = first_azimuth_rad + (k + 1/2) 2 pi / num_azimuths.
/// With num_azimuths a multiple of view_table_grid.num_azimuth and first_azimuth_rad on a bin
/// edge (0 and -pi are), every azimuth bin holds the same number of views and none lies on
/// a bin's edge, so a bin's detection probabilities average over the bin. (Views on the
/// edges, a_k = 2 pi k / 36 as before, fell into one bin or its neighbour by rounding: 6 of
/// the 36 bins had no view and copied a neighbour's, 5 had two azimuths, and every bin's
/// statistics came from its edge, 10 degrees from where its other edge sees the object.)
struct TrainingOptions {
  std::vector<double> distances_m = {0.85, 1.0, 1.15};  ///< camera to O's z axis (m), > 0
  /// Height of the optical centre above O's origin (m). Default: the ER-1 camera (0.32 m)
  /// over an object standing on the 0.10 m turntable.
  std::vector<double> heights_m = {0.22};
  int num_azimuths = 36;           ///< views per (distance, height), >= 1
  double first_azimuth_rad = 0.0;  ///< where the first view's sector starts (rad)
  double pitch_down_rad = 0.0;     ///< downward pitch of the optical axis (rad), |.| < pi/2
  /// Where the model is shown (O in W). Default: origin, z up.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();

  StereoFeatureOptions features;  ///< the stereo front end used for training

  /// Only features inside the model's bounding box ([-sx/2, sx/2] x [-sy/2, sy/2] x
  /// [0, sz] in O) grown by this margin are kept: background and the floor are not the
  /// model (m), >= 0.
  double bounding_box_margin_m = 0.01;
  /// Two observations (from different views) are the same model feature when their points
  /// in O are closer than this (m), > 0 ...
  double merge_distance_m = 0.015;
  /// ... and their descriptors closer than this (L2, OpenCV SIFT scale), > 0.
  double merge_descriptor_distance = 250.0;
  /// A model feature must be seen in at least this many views, >= 1: drops one-off
  /// noise features. A feature learned jointly by several models counts the distinct
  /// viewpoints it was seen from in any of them.
  int min_views_per_feature = 2;
  /// Features that several models have -- the same place in O (merge_distance_m) and the
  /// same look (merge_descriptor_distance), as on the box set's shared faces -- are learned
  /// jointly: one point, one descriptor and one set of view-table statistics pooled over
  /// the views of every model that has them, written identically into each of those
  /// models. Then models that share the faces seen so far explain the data alike (up to
  /// descriptor matching), and stay equally likely until a distinguishing face is seen
  /// (paper Fig. 2); trained separately, training noise alone makes them differ by tens
  /// of nats per frame. false: every model is learned on its own views only.
  bool share_features_across_models = true;
  /// The last step of training when share_features_across_models: which features are one
  /// physical feature across models, decided once and stored in the database
  /// (ShareFeaturesAcrossModels). Without sharing every feature is its own identity.
  SharedFeatureOptions shared_features;

  /// How the view tables catalogue relative poses. The default suits the default views:
  /// 36 azimuth bins (10 degrees, one per azimuth), one elevation bin (a ring camera at
  /// one height sees the object from one elevation) and one distance bin over
  /// [0.7, 1.3] m, so each bin holds the 3 views of the 3 rings, at its centre, and its
  /// detection probabilities are estimated from 3 looks (with independent pixel noise)
  /// instead of 1.
  /// Bins that no training view falls in copy the nearest trained bin, so a grid finer than
  /// the views only makes the database bigger; add elevation bins along with heights_m.
  ViewTableGrid view_table_grid = DefaultTrainingGrid();
  /// Noise given to a view-table entry whose feature was seen only once in a bin, per axis
  /// of C (m), > 0. Otherwise the RMS training residual is used.
  Eigen::Vector3d default_sigma_C = Eigen::Vector3d::Constant(0.005);

  static ViewTableGrid DefaultTrainingGrid() {
    ViewTableGrid g;
    g.num_azimuth = 36;
    g.num_elevation = 1;
    g.num_distance = 1;
    g.min_distance_m = 0.7;
    g.max_distance_m = 1.3;
    return g;
  }

  /// Visits every field with its name (name_value.h): the config's `training:` section,
  /// the training fingerprint and the ranges Validate checks are made from this list, so a
  /// field added here is part of all three.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NBV_NVP(distances_m), Bounds{0.2, 20.0});
    a->Visit(NBV_NVP(heights_m), Bounds{-10.0, 10.0});
    a->Visit(MakeNameValue("views", &num_azimuths), Bounds{1, 3600});
    a->Visit(NBV_NVP(first_azimuth_rad), Bounds{-1e6, 1e6});
    a->Visit(NBV_NVP(pitch_down_rad), Bounds{-1.5, 1.5});
    a->Visit(NBV_NVP(X_WO));
    a->Visit(NBV_NVP(features));
    a->Visit(NBV_NVP(bounding_box_margin_m), Bounds{0.0, 1.0});
    a->Visit(NBV_NVP(merge_distance_m), Bounds{1e-4, 1.0});
    a->Visit(NBV_NVP(merge_descriptor_distance), Bounds{1e-3, 1e4});
    a->Visit(NBV_NVP(min_views_per_feature), Bounds{1, 1000});
    a->Visit(NBV_NVP(share_features_across_models));
    a->Visit(NBV_NVP(shared_features));
    a->Visit(NBV_NVP(view_table_grid));
    a->Visit(NBV_NVP(default_sigma_C));
  }

  /// Throws std::invalid_argument naming the field and value: outside the Bounds Serialize
  /// lists, an empty list of distances or heights, a non-positive default_sigma_C, bad
  /// features or view_table_grid.
  void Validate() const;
  int num_views() const {
    return static_cast<int>(distances_m.size() * heights_m.size()) * num_azimuths;
  }
};

/// The camera poses X_OC (left optical frame C in O) of the training views, in the order
/// they are taken: distance-major, then height, then azimuth. Each is LookAt (look_at.h: optical z to the target, image y as close to -z_O as possible).
std::vector<Eigen::Isometry3d> TrainingViewpoints(const TrainingOptions& options);

/// One stereo feature of one training view, brought into the object frame.
struct TrainingObservation {
  int view = 0;                                   ///< training view index
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  ///< point in O (m)
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();  ///< the measured point in C (m)
  cv::Mat descriptor;                             ///< 1 x 128, CV_32F
};

/// A model feature merged from observations in several views.
struct MergedFeature {
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  ///< mean of the observations' p_O (m)
  cv::Mat descriptor;                             ///< mean descriptor, 1 x 128 CV_32F
  std::vector<int> observations;                  ///< indices into the observations, by view
};

/// Merges observations across views by position and descriptor: in view order, each
/// observation joins the existing feature whose mean point is within merge_distance_m and
/// whose mean descriptor is closest (and within merge_descriptor_distance), never two
/// observations of one view in one feature; otherwise it starts a new feature. Features
/// seen in fewer than min_views_per_feature views are dropped. Deterministic.
std::vector<MergedFeature> MergeObservations(const std::vector<TrainingObservation>& observations,
                                             const TrainingOptions& options);

/// Face label of a point of a box-shaped model: the side of the bounding box it is
/// nearest, 0..5 = +x, -x, +y, -y, +z (top), -z (bottom). Stored with each database feature.
int BoxFaceLabel(const Eigen::Vector3d& p_O, const Eigen::Vector3d& size_m);

/// What the training phase reports while it works (shown on stderr by `nbv train`).
struct TrainingProgress {
  int model = 0;           ///< index of the model being trained
  int num_models = 0;
  std::string model_name;
  int view = 0;            ///< views done for this model (1..num_views)
  int num_views = 0;
  int view_features = 0;   ///< stereo features on the model in the last view
  bool model_done = false; ///< true once per model, after all models' views were merged
  int model_features = 0;  ///< merged features of the model (when model_done)
};
using TrainingProgressCallback = std::function<void(const TrainingProgress&)>;

/// Per-model statistics of a training run.
struct TrainingModelSummary {
  std::string name;
  int views = 0;
  int observations = 0;     ///< stereo features inside the bounding box, over all views
  int merged_features = 0;  ///< features written to the database
  int shared_features = 0;  ///< of which learned jointly with other models
  double median_views_per_feature = 0.0;
};

/// The training phase: for each model of `set`, shows it at options.X_WO on `stage`,
/// moves the camera to every training viewpoint (X_WC = X_WO * X_OC, using the pose the
/// stage reports it reached), extracts stereo features, brings them into O and merges them
/// across views; then (share_features_across_models) groups features common to several
/// models; and builds each model's view table from the training views (per bin of the
/// relative pose X_CO: detection probability = detections / views, noise = RMS residual of
/// the measured p_C against X_CO * p_O, pooled over the models sharing a feature); finally
/// decides the cross-model feature identities (ShareFeaturesAcrossModels), so that the
/// database returned -- and saved -- is exactly the one a run uses. The database records
/// set.Fingerprint(). Deterministic: the same stage output gives the same
/// database.
/// Throws std::invalid_argument for bad options or a set that fails Validate(), and
/// std::runtime_error when a model yields no features (naming it). `progress` runs after
/// every view; an exception it throws ends training there (how `nbv run` stops on Ctrl-C).
ModelDatabase TrainModelDatabase(const ModelSet& set, TrainingStage& stage,
                                 const TrainingOptions& options,
                                 const TrainingProgressCallback& progress = {},
                                 std::vector<TrainingModelSummary>* summary = nullptr);

/// Bumped whenever the training procedure changes what it writes for the same inputs, so
/// that databases trained by an older procedure are retrained. 2: observations that are
/// twins of another model's observation in the same view but went to another feature are
/// not counted as detections (AmbiguousObservations in training.cc). 3: the cross-model
/// feature identities are decided in training and stored (ShareFeaturesAcrossModels).
/// 4: the views sit at the centres of their azimuth sectors (TrainingViewpoints).
inline constexpr int kTrainingAlgorithmVersion = 4;

/// A hash of everything in `options` that decides the trained database, and of
/// kTrainingAlgorithmVersion. TrainModelDatabase stores it in the database's fingerprint,
/// after the model set's: "<ModelSet::Fingerprint()>/<TrainingFingerprint(options)>".
std::string TrainingFingerprint(const TrainingOptions& options);

/// Why a database at `path` cannot be used for `set`, or "" when it can: missing file,
/// unreadable / corrupt / truncated (ModelDatabase::Load's message), or built from another
/// model set (CheckBuiltFrom's message). `nbv run` retrains when this is not empty.
std::string DatabaseStaleReason(const std::string& path, const ModelSet& set);
/// As above, and also when the database was trained with other training options or an
/// older training procedure (its fingerprint does not end in TrainingFingerprint(options)).
std::string DatabaseStaleReason(const std::string& path, const ModelSet& set,
                                const TrainingOptions& options);

/// Loads the database at `path` when it is usable for `set`; otherwise trains one on the
/// stage `make_stage()` creates, saves it to `path` and returns it. `retrained` (optional)
/// tells which happened.
ModelDatabase LoadOrTrainModelDatabase(
    const std::string& path, const ModelSet& set,
    const std::function<std::unique_ptr<TrainingStage>()>& make_stage,
    const TrainingOptions& options, const TrainingProgressCallback& progress = {},
    bool* retrained = nullptr);

}  // namespace nbv
