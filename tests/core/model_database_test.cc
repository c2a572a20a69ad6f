#include "nbv/core/model_database.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "nbv/core/internal/binary_io.h"
#include "nbv/core/synthetic_world.h"

namespace nbv {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

ViewTableGrid Grid() {
  ViewTableGrid g;
  g.num_azimuth = 12;
  g.num_elevation = 3;
  g.num_distance = 2;
  return g;
}

std::string TempPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/" + name;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(ModelDatabase, SaveLoadRoundTripKeepsEverything) {
  const SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 6);
  const ModelDatabase db = world.BuildDatabase(Grid(), 1);
  ASSERT_NO_THROW(db.Validate());
  const std::string path = TempPath("roundtrip.nbvdb");
  db.Save(path);
  const ModelDatabase back = ModelDatabase::Load(path);
  ASSERT_EQ(back.num_models(), 4);
  EXPECT_EQ(back.model_set_fingerprint(), db.model_set_fingerprint());
  EXPECT_EQ(back.descriptor_size(), 128);
  for (int i = 0; i < 4; ++i) {
    const ModelEntry& a = db.model(i);
    const ModelEntry& b = back.model(i);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.prior, b.prior);
    EXPECT_EQ(a.points_O, b.points_O);
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
    EXPECT_TRUE(a.view_table == b.view_table);
  }
  // The cross-model feature identities travel with the file: the world's shared faces.
  EXPECT_EQ(back.feature_identities().identity, db.feature_identities().identity);
  EXPECT_EQ(back.feature_identities().owners, db.feature_identities().owners);
  EXPECT_TRUE(back.IsSharedWithAnotherModel(0, 0));
  EXPECT_NO_THROW(back.CheckBuiltFrom(world.ToModelSet()));
}

TEST(ModelDatabase, FeatureIdentitiesAreCheckedRenumberedAndListTheirOwners) {
  ModelDatabase db;
  for (int m = 0; m < 2; ++m) {
    const int i = db.AddModel("m" + std::to_string(m), 0.5);
    for (int f = 0; f < 3; ++f) db.AddFeature(i, Eigen::Vector3d(f, 0, 0), cv::Mat::ones(1, 4, CV_32F));
  }
  // Built without identities, no feature is shared.
  EXPECT_EQ(db.feature_identities().num_identities(), 6);
  EXPECT_FALSE(db.IsSharedWithAnotherModel(0, 0));
  // Identities 7 and 9 are renumbered in order of first appearance.
  db.SetFeatureIdentities({{9, 7, 5}, {7, 9, 8}});
  EXPECT_EQ(db.feature_identities().identity, (std::vector<std::vector<int>>{{0, 1, 2}, {1, 0, 3}}));
  using Owners = std::vector<std::pair<int, int>>;
  EXPECT_EQ(db.feature_identities().owners[0], (Owners{{0, 0}, {1, 1}}));
  EXPECT_EQ(db.feature_identities().owners[2], (Owners{{0, 2}}));
  EXPECT_TRUE(db.IsSharedWithAnotherModel(1, 0));
  EXPECT_FALSE(db.IsSharedWithAnotherModel(0, 2));
  // The one check of identity lists: count, sizes and sign.
  EXPECT_THAT([&] { db.SetFeatureIdentities({{0, 1, 2}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("1 identity lists for 2 models")));
  EXPECT_THAT([&] { db.SetFeatureIdentities({{0, 1, 2}, {0, 1}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("'m1' has 3 features but 2 identities")));
  EXPECT_THAT([&] { db.SetFeatureIdentities({{0, 1, 2}, {0, -1, 2}}); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("negative identity (-1)")));
}

class CorruptDatabase : public ::testing::Test {
 protected:
  void SetUp() override {
    const SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 3);
    world.BuildDatabase(Grid(), 1).Save(good_);
    bytes_ = ReadAll(good_);
    ASSERT_GT(bytes_.size(), 100u);
  }
  std::string good_ = TempPath("good.nbvdb");
  std::string bad_ = TempPath("bad.nbvdb");
  std::string bytes_;
};

TEST_F(CorruptDatabase, MissingFileNamesTheFile) {
  EXPECT_THAT([] { ModelDatabase::Load("/nonexistent/db.nbvdb"); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("/nonexistent/db.nbvdb"), HasSubstr("cannot open"))));
}

TEST_F(CorruptDatabase, WrongMagic) {
  std::string b = bytes_;
  b[0] = 'X';
  WriteAll(bad_, b);
  EXPECT_THAT([&] { ModelDatabase::Load(bad_); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(bad_), HasSubstr("wrong magic"))));
}

TEST_F(CorruptDatabase, WrongVersion) {
  std::string b = bytes_;
  b[8] = 7;  // version field follows the 8-byte magic
  WriteAll(bad_, b);
  EXPECT_THAT([&] { ModelDatabase::Load(bad_); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(bad_), HasSubstr("version 7"))));
  // A file of the format before the identities were stored says to retrain.
  b[8] = 1;
  WriteAll(bad_, b);
  EXPECT_THAT([&] { ModelDatabase::Load(bad_); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr("version 1 is not supported"),
                                                      HasSubstr("retrain the database"))));
}

TEST_F(CorruptDatabase, Truncated) {
  for (size_t keep : {size_t(10), size_t(30), bytes_.size() / 2, bytes_.size() - 3}) {
    WriteAll(bad_, bytes_.substr(0, keep));
    EXPECT_THAT([&] { ModelDatabase::Load(bad_); },
                ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(bad_), HasSubstr("truncated"))))
        << "kept " << keep << " bytes";
  }
}

TEST_F(CorruptDatabase, FlippedPayloadByteFailsTheChecksum) {
  std::string b = bytes_;
  b[b.size() / 2] ^= 0x40;
  WriteAll(bad_, b);
  EXPECT_THAT([&] { ModelDatabase::Load(bad_); },
              ThrowsMessage<std::runtime_error>(AllOf(HasSubstr(bad_), HasSubstr("checksum"))));
}

TEST_F(CorruptDatabase, PayloadLargerThanTheFileIsRejectedBeforeAllocating) {
  // Header: 8-byte magic, 4-byte version, 8-byte payload size. 32 GiB must not be allocated.
  std::string b = bytes_;
  const std::uint64_t huge = 32ull << 30;
  std::memcpy(&b[12], &huge, sizeof(huge));
  WriteAll(bad_, b);
  EXPECT_THAT([&] { ModelDatabase::Load(bad_); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(bad_), HasSubstr("payload of 34359738368 bytes"),
                        HasSubstr("the file has " + std::to_string(b.size()) + " bytes"))));
}

// A database whose checksum is right but whose content no training writes: two models of
// three features (4-D descriptors, x coordinate = feature index), one feature made bad.
class BadContentDatabase : public ::testing::Test {
 protected:
  struct Bad {
    Eigen::Vector3d p_O = Eigen::Vector3d(1, 0, 0);
    float descriptor = 1.0f;
    Eigen::Vector3f sigma = Eigen::Vector3f::Constant(0.005f);
  };
  // Model "m1" feature 2 gets `bad`; returns the saved file's path.
  std::string Save(const Bad& bad) {
    ModelDatabase db;
    for (int m = 0; m < 2; ++m) {
      const int i = db.AddModel("m" + std::to_string(m), 0.5);
      std::vector<std::vector<ViewEntry>> bins(Grid().num_bins());
      for (int f = 0; f < 3; ++f) {
        const bool is_bad = m == 1 && f == 2;
        cv::Mat d = cv::Mat::ones(1, 4, CV_32F);
        if (is_bad) d.at<float>(0, 3) = bad.descriptor;
        db.AddFeature(i, is_bad ? bad.p_O : Eigen::Vector3d(f, 0, 0), d);
        bins[0].push_back(ViewEntry{f, 0.5f, is_bad ? bad.sigma : Eigen::Vector3f::Constant(0.005f)});
      }
      db.SetViewTable(i, ViewTable::FromBins(Grid(), 3, std::move(bins)));
    }
    db.Save(path_);
    return path_;
  }
  std::string path_ = TempPath("bad_content.nbvdb");
};

TEST_F(BadContentDatabase, GoodFileLoads) { EXPECT_NO_THROW(ModelDatabase::Load(Save(Bad{}))); }

TEST_F(BadContentDatabase, ModelPointsOutsideTheObjectOrNotFiniteNameModelFeatureAndValue) {
  Bad bad;
  bad.p_O = Eigen::Vector3d(1e300, 0, 0);
  EXPECT_THAT([&] { ModelDatabase::Load(Save(bad)); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(path_), HasSubstr("model 'm1' feature 2"), HasSubstr("1e+300"),
                        HasSubstr("+-10 m"))));
  // NaN cannot be added (AddFeature refuses it): write it into the file and reseal the
  // checksum, as a corrupt writer would.
  std::string b = ReadAll(Save(bad));
  const double big = 1e300, nan = std::numeric_limits<double>::quiet_NaN();
  const size_t at = b.find(std::string(reinterpret_cast<const char*>(&big), sizeof(big)));
  ASSERT_NE(at, std::string::npos);
  std::memcpy(&b[at], &nan, sizeof(nan));
  const std::uint64_t sum = internal::Fnv1a64(b.data() + 20, b.size() - 28);
  std::memcpy(&b[b.size() - 8], &sum, sizeof(sum));
  WriteAll(path_, b);
  EXPECT_THAT([&] { ModelDatabase::Load(path_); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("model 'm1' feature 2"), HasSubstr("(nan, 0, 0)"),
                        HasSubstr("not finite"))));
}

TEST_F(BadContentDatabase, NonFiniteDescriptorNamesModelFeatureEntryAndValue) {
  Bad bad;
  bad.descriptor = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT([&] { ModelDatabase::Load(Save(bad)); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(path_), HasSubstr("model 'm1' feature 2"),
                        HasSubstr("descriptor entry 3 = nan"))));
}

TEST_F(BadContentDatabase, ZeroOrInfiniteViewTableNoiseNamesModelFeatureAndValue) {
  for (const float s : {0.0f, std::numeric_limits<float>::infinity(), 1e30f}) {
    Bad bad;
    bad.sigma = Eigen::Vector3f(0.005f, s, 0.005f);
    std::ostringstream value;
    value << s;
    EXPECT_THAT([&] { ModelDatabase::Load(Save(bad)); },
                ThrowsMessage<std::runtime_error>(
                    AllOf(HasSubstr(path_), HasSubstr("model 'm1'"), HasSubstr("feature 2"),
                          HasSubstr("0.005, " + value.str() + ", 0.005"),
                          HasSubstr("allowed (0, 10]"))))
        << "sigma " << s;
  }
}

TEST(ModelDatabase, CheckBuiltFromDetectsAnotherModelSet) {
  const SyntheticWorld world = SyntheticWorld::PaperBoxes(SyntheticWorldOptions{}, 3);
  const ModelDatabase db = world.BuildDatabase(Grid(), 1);
  ModelSet other = world.ToModelSet();
  other.models[2].size_m.z() += 0.01;
  EXPECT_THAT([&] { db.CheckBuiltFrom(other); },
              ThrowsMessage<std::runtime_error>(HasSubstr("retrain")));
  other = world.ToModelSet();
  other.models[1].name = "boxX";
  EXPECT_THAT([&] { db.CheckBuiltFrom(other); },
              ThrowsMessage<std::runtime_error>(HasSubstr("boxX")));
  other = world.ToModelSet();
  other.models.pop_back();
  EXPECT_THROW(db.CheckBuiltFrom(other), std::runtime_error);
}

TEST(ModelDatabase, DropInconsistentlySharedFeaturesKeepsEachFacesOwnersAndFeaturesEveryModelHas) {
  // Three models. Face 1 is shared (most of its features are owned by all three); face 0
  // is each model's own, with few features. Feature k of every model has the x coordinate
  // k, so the survivors can be read off; identities are given directly.
  ModelDatabase db;
  struct F {
    int label;
    std::vector<int> identity;  // per model; -1: the model lacks it
  };
  const std::vector<F> features = {
      {1, {10, 10, 10}},  // x=0: shared face, every model: kept
      {1, {11, 11, 11}},  // x=1: kept
      {1, {12, 12, -1}},  // x=2: shared face but only models 0 and 1 learned it: dropped
      {1, {13, -1, -1}},  // x=3: one model's feature on a shared face: dropped
      {0, {20, 30, 40}},  // x=4: each model's own face: kept
      {0, {21, 31, 41}},  // x=5: kept
      {0, {22, 22, 22}},  // x=6: on an own face, but every model has it: kept
      {0, {23, -1, 23}},  // x=7: an own-face feature resembling model 2's: dropped
  };
  std::vector<std::vector<int>> identity(3);
  for (int m = 0; m < 3; ++m) {
    const int i = db.AddModel("m" + std::to_string(m), m == 2 ? 0.34 : 0.33);
    std::vector<std::vector<ViewEntry>> bins(Grid().num_bins());
    for (size_t k = 0; k < features.size(); ++k) {
      if (features[k].identity[m] < 0) continue;
      const int f = db.AddFeature(i, Eigen::Vector3d(static_cast<double>(k), 0, 0),
                                  cv::Mat::ones(1, 4, CV_32F) * static_cast<float>(k),
                                  features[k].label);
      identity[m].push_back(features[k].identity[m]);
      bins[0].push_back(ViewEntry{f, 0.5f, Eigen::Vector3f::Constant(0.005f)});
    }
    db.SetViewTable(i, ViewTable::FromBins(Grid(), db.model(i).num_features(), std::move(bins)));
  }
  db.SetFeatureIdentities(identity);
  // Model 0 loses x = 2, 3, 7; model 1 x = 2; model 2 x = 7.
  EXPECT_EQ(db.DropInconsistentlySharedFeatures(), 3 + 1 + 1);
  const std::vector<std::vector<double>> kept = {{0, 1, 4, 5, 6}, {0, 1, 4, 5, 6}, {0, 1, 4, 5, 6}};
  for (int m = 0; m < 3; ++m) {
    std::vector<double> xs;
    for (const Eigen::Vector3d& p : db.model(m).points_O) xs.push_back(p.x());
    EXPECT_EQ(xs, kept[m]) << db.model(m).name;
    // The view table follows the new feature indices.
    ASSERT_EQ(db.model(m).view_table.Entries(0).size(), kept[m].size());
    EXPECT_EQ(db.model(m).descriptors.at<float>(4, 0), 6.0f);
  }
}

TEST(ModelDatabase, BuilderRejectsBadInput) {
  ModelDatabase db;
  EXPECT_THROW(db.AddModel("", 0.5), std::invalid_argument);
  EXPECT_THROW(db.AddModel("a", -0.5), std::invalid_argument);
  const int a = db.AddModel("a", 0.5);
  EXPECT_THROW(db.AddModel("a", 0.5), std::invalid_argument);
  EXPECT_THROW(db.AddFeature(a, Eigen::Vector3d::Zero(), cv::Mat(2, 4, CV_32F)), std::invalid_argument);
  EXPECT_THROW(db.AddFeature(a, Eigen::Vector3d::Zero(), cv::Mat(1, 4, CV_8U)), std::invalid_argument);
  db.AddFeature(a, Eigen::Vector3d::Zero(), cv::Mat::zeros(1, 4, CV_32F));
  EXPECT_THROW(db.AddFeature(a, Eigen::Vector3d::Zero(), cv::Mat::zeros(1, 5, CV_32F)),
               std::invalid_argument);
  EXPECT_THROW(db.AddFeature(3, Eigen::Vector3d::Zero(), cv::Mat::zeros(1, 4, CV_32F)),
               std::invalid_argument);
  EXPECT_THAT([&] { db.Validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("view table")));
  ViewTableGrid g = Grid();
  ViewTableBuilder vb(g, 2);
  vb.AddObservation(Eigen::Isometry3d::Identity(), {});
  EXPECT_THROW(db.SetViewTable(a, vb.Build()), std::invalid_argument);  // 2 features vs 1
  ViewTableBuilder vb1(g, 1);
  vb1.AddObservation(Eigen::Isometry3d::Identity(), {});
  db.SetViewTable(a, vb1.Build());
  EXPECT_THAT([&] { db.Validate(); }, ThrowsMessage<std::invalid_argument>(HasSubstr("sum to 0.5")));
  EXPECT_THAT([] { ModelDatabase().Validate(); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("no models")));
}

}  // namespace
}  // namespace nbv
