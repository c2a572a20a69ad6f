#include "nbv/core/model_database.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  EXPECT_NO_THROW(back.CheckBuiltFrom(world.ToModelSet()));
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
