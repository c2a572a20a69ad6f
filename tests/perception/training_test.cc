// The training phase on the simulator's training stage (real OSMesa rendering, real SIFT).
#include "nbv/core/training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A quick training configuration: one ring of 12 views.
TrainingOptions QuickTraining() {
  TrainingOptions o;
  o.distances_m = {1.0};
  o.num_azimuths = 12;
  return o;
}

ModelSet OneBox() {
  ModelSet set = experiments::LoadModelSet(sim::DefaultBox4ModelSetPath());
  set.models.resize(1);
  set.models[0].prior = 1.0;
  return set;
}

ModelDatabase Train(const ModelSet& set, const TrainingOptions& o,
                    std::vector<TrainingModelSummary>* summary = nullptr,
                    std::vector<TrainingProgress>* progress = nullptr) {
  sim::SimOptions sim;
  sim.model_set = set;
  sim.pixel_noise_sigma = 2.0;
  sim.seed = 5;
  const std::unique_ptr<TrainingStage> stage = sim::MakeSimTrainingStage(sim);
  return TrainModelDatabase(
      set, *stage, o,
      [progress](const TrainingProgress& p) {
        if (progress != nullptr) progress->push_back(p);
      },
      summary);
}

class Training : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(NBV_BINARY_DIR) / "test_output" / "training";
    fs::create_directories(dir_);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(Training, FeaturesLieOnTheModelAndViewTablesCoverTheViews) {
  const ModelSet set = OneBox();
  std::vector<TrainingModelSummary> summary;
  std::vector<TrainingProgress> progress;
  const ModelDatabase db = Train(set, QuickTraining(), &summary, &progress);
  ASSERT_EQ(db.num_models(), 1);
  EXPECT_EQ(db.model_set_fingerprint(), set.Fingerprint() + "/" + TrainingFingerprint(QuickTraining()));
  const ModelEntry& m = db.model(0);
  EXPECT_EQ(m.name, "box1");
  ASSERT_GT(m.num_features(), 200) << "a feature-rich box seen from 12 views";
  EXPECT_EQ(m.descriptors.rows, m.num_features());
  // Every feature lies on the surface of the 0.3 x 0.3 x 0.4 box: within 1 cm of one side.
  const Eigen::Vector3d size = set.models[0].size_m;
  int on_surface = 0;
  for (const Eigen::Vector3d& p : m.points_O) {
    const double d = std::min({std::abs(std::abs(p.x()) - size.x() / 2),
                               std::abs(std::abs(p.y()) - size.y() / 2), std::abs(p.z() - size.z())});
    if (d < 0.01) ++on_surface;
  }
  EXPECT_GT(on_surface, m.num_features() * 95 / 100);
  // All four lateral faces are represented.
  std::vector<int> per_face(6, 0);
  for (int label : m.labels) ++per_face.at(label);
  for (int face = 0; face < 4; ++face) EXPECT_GT(per_face[face], 30) << "face " << face;
  // The view table predicts detections for the bin of a training view.
  const Eigen::Isometry3d X_OC = TrainingViewpoints(QuickTraining())[3];
  EXPECT_FALSE(m.view_table.Lookup(X_OC.inverse()).empty());
  // Progress: every view, then one "done" per model.
  ASSERT_EQ(progress.size(), 13u);
  EXPECT_EQ(progress[11].view, 12);
  EXPECT_TRUE(progress[12].model_done);
  EXPECT_EQ(progress[12].model_features, m.num_features());
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0].merged_features, m.num_features());
}

TEST_F(Training, TrainingTwiceGivesTheSameDatabaseByteForByte) {
  // Also across OpenCV thread counts: SIFT's parallel detection is sorted afterwards.
  const ModelSet set = OneBox();
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  Train(set, QuickTraining()).Save(Path("one_thread.nbvdb"));
  cv::setNumThreads(2);
  Train(set, QuickTraining()).Save(Path("two_threads.nbvdb"));
  cv::setNumThreads(threads);
  const std::string a = ReadBytes(Path("one_thread.nbvdb")), b = ReadBytes(Path("two_threads.nbvdb"));
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "databases differ (" << a.size() << " vs " << b.size() << " bytes)";
}

TEST_F(Training, StaleCorruptOrForeignDatabasesAreNamed) {
  const ModelSet set = OneBox();
  const std::string good = Path("good.nbvdb");
  Train(set, QuickTraining()).Save(good);
  EXPECT_EQ(DatabaseStaleReason(good, set), "");
  EXPECT_EQ(DatabaseStaleReason(good, set, QuickTraining()), "");
  // Trained with other options (or by an older procedure): stale, and said so.
  TrainingOptions denser = QuickTraining();
  denser.num_azimuths += 1;
  const std::string why_options = DatabaseStaleReason(good, set, denser);
  EXPECT_NE(why_options.find("training options"), std::string::npos) << why_options;
  EXPECT_NE(TrainingFingerprint(denser), TrainingFingerprint(QuickTraining()));

  const std::string missing = Path("missing.nbvdb");
  fs::remove(missing);
  EXPECT_NE(DatabaseStaleReason(missing, set).find(missing), std::string::npos);

  // Truncated: the first half of a good file.
  const std::string bytes = ReadBytes(good);
  const std::string truncated = Path("truncated.nbvdb");
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string why_truncated = DatabaseStaleReason(truncated, set);
  EXPECT_NE(why_truncated.find(truncated), std::string::npos) << why_truncated;
  // Corrupt: one byte flipped in the middle.
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x5a;
  const std::string corrupt = Path("corrupt.nbvdb");
  std::ofstream(corrupt, std::ios::binary) << flipped;
  const std::string why_corrupt = DatabaseStaleReason(corrupt, set);
  EXPECT_NE(why_corrupt.find(corrupt), std::string::npos) << why_corrupt;
  EXPECT_THROW(ModelDatabase::Load(corrupt), std::runtime_error);

  // Built from another model set: box2 instead of box1.
  ModelSet other = experiments::LoadModelSet(sim::DefaultBox4ModelSetPath());
  other.models.erase(other.models.begin());
  other.models.resize(1);
  other.models[0].prior = 1.0;
  const std::string why_foreign = DatabaseStaleReason(good, other);
  EXPECT_FALSE(why_foreign.empty());
  EXPECT_THROW(ModelDatabase::Load(good).CheckBuiltFrom(other), std::runtime_error);
}

TEST_F(Training, LoadOrTrainTrainsOnlyWhenNeeded) {
  const ModelSet set = OneBox();
  const std::string path = Path("load_or_train.nbvdb");
  fs::remove(path);
  int stages_made = 0;
  auto make_stage = [&]() -> std::unique_ptr<TrainingStage> {
    ++stages_made;
    sim::SimOptions sim;
    sim.model_set = set;
    return sim::MakeSimTrainingStage(sim);
  };
  bool retrained = false;
  const ModelDatabase first = LoadOrTrainModelDatabase(path, set, make_stage, QuickTraining(), {}, &retrained);
  EXPECT_TRUE(retrained);
  EXPECT_TRUE(fs::exists(path));
  const ModelDatabase second = LoadOrTrainModelDatabase(path, set, make_stage, QuickTraining(), {}, &retrained);
  EXPECT_FALSE(retrained);
  EXPECT_EQ(stages_made, 1);
  EXPECT_EQ(second.model(0).num_features(), first.model(0).num_features());
}

TEST_F(Training, AModelThatShowsNoFeaturesIsNamed) {
  // The camera looks away from the object: nothing on the model is seen.
  const ModelSet set = OneBox();
  TrainingOptions o = QuickTraining();
  o.num_azimuths = 3;
  o.heights_m = {5.0};  // far above the box, looking horizontally over it
  try {
    Train(set, o);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("box1"), std::string::npos) << e.what();
  }
}

TEST_F(Training, FeaturesOfSharedFacesAreLearnedJointlyAndWrittenIdentically) {
  ModelSet set = experiments::LoadModelSet(sim::DefaultBox4ModelSetPath());
  set.models.resize(2);
  set.models[0].prior = set.models[1].prior = 0.5;
  std::vector<TrainingModelSummary> summary;
  const ModelDatabase db = Train(set, QuickTraining(), &summary);
  const ModelEntry& a = db.model(0);
  const ModelEntry& b = db.model(1);
  // Pairs of features with exactly the same point and descriptor: the jointly learned ones.
  int identical = 0, shared_face_features = 0;
  for (int i = 0; i < a.num_features(); ++i) {
    if (a.labels[i] != 0) ++shared_face_features;  // every face but +x is shared
    for (int j = 0; j < b.num_features(); ++j) {
      // (Two features may sit at one point -- SIFT's several orientations of one blob.)
      if (a.points_O[i] != b.points_O[j] ||
          cv::norm(a.descriptors.row(i), b.descriptors.row(j), cv::NORM_INF) != 0.0) {
        continue;
      }
      ++identical;
      EXPECT_EQ(a.labels[i], b.labels[j]);
      // box1's own +x face is not shared with box2 (away from its edges, where SIFT blobs
      // straddle the neighbouring shared faces).
      const Eigen::Vector3d& p = a.points_O[i];
      const bool inside_own_face = a.labels[i] == 0 && std::abs(p.y()) < 0.12 && p.z() > 0.03 && p.z() < 0.37;
      EXPECT_FALSE(inside_own_face) << "box1's +x face shared with box2 at " << p.transpose();
      for (int bin = 0; bin < a.view_table.grid().num_bins(); ++bin) {
        EXPECT_EQ(a.view_table.DetectProbability(bin, i), b.view_table.DetectProbability(bin, j));
      }
      break;
    }
  }
  EXPECT_EQ(identical, summary[0].shared_features);
  EXPECT_EQ(identical, summary[1].shared_features);
  // Most features of the shared faces are learned jointly (the rest were seen in too few
  // views of one of the models to be grouped).
  EXPECT_GT(identical, shared_face_features * 6 / 10) << identical << " of " << shared_face_features;

  // Without sharing, no two features coincide exactly (in point or descriptor).
  TrainingOptions separate = QuickTraining();
  separate.share_features_across_models = false;
  const ModelDatabase apart = Train(set, separate);
  int coincide = 0;
  for (const Eigen::Vector3d& p : apart.model(0).points_O) {
    for (const Eigen::Vector3d& q : apart.model(1).points_O) coincide += (p == q) ? 1 : 0;
  }
  EXPECT_EQ(coincide, 0);
  // ... and the database says that no feature is shared.
  for (int i = 0; i < 2; ++i) {
    for (int f = 0; f < apart.model(i).num_features(); ++f) {
      ASSERT_FALSE(apart.IsSharedWithAnotherModel(i, f)) << "model " << i << " feature " << f;
    }
  }
  // With sharing, the stored identities join exactly the features written identically.
  int shared_identities = 0;
  for (int f = 0; f < a.num_features(); ++f) shared_identities += db.IsSharedWithAnotherModel(0, f);
  EXPECT_GE(shared_identities, identical);
}

}  // namespace
}  // namespace nbv
