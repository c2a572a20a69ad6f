// `nbv train`: the training phase from the command line, on the box4 model set.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "nbv/core/model_database.h"
#include "nbv/experiments/model_set_yaml.h"
#include "run_command.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using test::RunCommand;

class TrainCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(NBV_BINARY_DIR) / "test_output" / "train_command";
    fs::create_directories(dir_);
    models_ = std::string(NBV_SOURCE_DIR) + "/assets/models/box4/models.yaml";
  }
  std::string Nbv(const std::string& args) const { return std::string(NBV_EXE) + " train " + args; }
  fs::path dir_;
  std::string models_;
};

TEST_F(TrainCommand, WritesADatabaseOfEveryModelAndShowsProgress) {
  const std::string out = (dir_ / "box4.nbvdb").string();
  fs::remove(out);
  const auto r = RunCommand(Nbv("--models " + models_ + " --out " + out +
                                " --azimuths 8 --distances 1.0"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out));
  const ModelDatabase db = ModelDatabase::Load(out);
  const ModelSet set = experiments::LoadModelSet(models_);
  EXPECT_NO_THROW(db.CheckBuiltFrom(set));
  ASSERT_EQ(db.num_models(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(db.model(i).num_features(), 100) << db.model(i).name;
    EXPECT_NE(r.output.find(db.model(i).name + " "), std::string::npos) << r.output;
  }
  EXPECT_NE(r.output.find("view 1/8"), std::string::npos) << "progress on stderr: " << r.output;
  EXPECT_NE(r.output.find(std::to_string(fs::file_size(out)) + " bytes"), std::string::npos)
      << r.output;
}

TEST_F(TrainCommand, MissingModelSetIsNamed) {
  const std::string missing = (dir_ / "no_such_models.yaml").string();
  const auto r = RunCommand(Nbv("--models " + missing + " --out " + (dir_ / "x.nbvdb").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
}

TEST_F(TrainCommand, BadOptionIsNamed) {
  const auto r = RunCommand(Nbv("--models " + models_ + " --out " + (dir_ / "x.nbvdb").string() +
                                " --azimuths 0"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // Named as TrainingOptions::Serialize names it: the config key training.views.
  EXPECT_NE(r.output.find("views = 0 is out of range [1, 3600]"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nbv
