#include "nbv/experiments/model_set_yaml.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "error_of.h"

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

class ModelSetYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("nbv_model_set_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "a.obj") << "v 0 0 0\n";
    std::ofstream(dir_ / "b.obj") << "v 0 0 1\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& text) {
    const fs::path p = dir_ / "models.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  std::string Error(const std::string& text) {
    return test::ErrorOf<std::runtime_error>([&] { LoadModelSet(Write(text)); });
  }
  fs::path dir_;
};

const char* kGood =
    "models:\n"
    "  - {name: a, mesh: a.obj, size: [0.3, 0.3, 0.4], prior: 0.5, distinguishing_normal: [2, 0, 0]}\n"
    "  - {name: b, mesh: b.obj, size: [0.3, 0.3, 0.4], prior: 0.5}\n";

TEST_F(ModelSetYaml, LoadsModelsWithResolvedMeshPaths) {
  const ModelSet set = LoadModelSet(Write(kGood));
  ASSERT_EQ(set.models.size(), 2u);
  EXPECT_EQ(set.models[0].name, "a");
  EXPECT_EQ(set.models[1].mesh_path, (dir_ / "b.obj").string());
  EXPECT_DOUBLE_EQ(set.models[0].size_m.z(), 0.4);
  ASSERT_TRUE(set.models[0].distinguishing_normal_O.has_value());
  EXPECT_DOUBLE_EQ(set.models[0].distinguishing_normal_O->x(), 1.0);  // normalised
  EXPECT_FALSE(set.models[1].distinguishing_normal_O.has_value());
}

TEST_F(ModelSetYaml, FingerprintChangesWithAMeshFile) {
  const std::string before = LoadModelSet(Write(kGood)).Fingerprint();
  EXPECT_EQ(before, LoadModelSet(Write(kGood)).Fingerprint());
  std::ofstream(dir_ / "b.obj") << "v 0 0 2\n";
  EXPECT_NE(before, LoadModelSet(Write(kGood)).Fingerprint());
}

TEST_F(ModelSetYaml, MissingMeshNamesTheFile) {
  const std::string e = Error(
      "models:\n  - {name: a, mesh: nothere.obj, size: [1, 1, 1], prior: 1}\n");
  EXPECT_NE(e.find("nothere.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("models.yaml:2"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, MalformedYamlNamesFileAndLine) {
  const std::string e = Error("models:\n  - {name: a, mesh: a.obj\n  bad: [\n");
  EXPECT_NE(e.find("models.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed YAML"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, PriorsNotSummingToOneAreRejected) {
  const std::string e = Error(
      "models:\n  - {name: a, mesh: a.obj, size: [1, 1, 1], prior: 0.5}\n"
      "  - {name: b, mesh: b.obj, size: [1, 1, 1], prior: 0.4}\n");
  EXPECT_NE(e.find("sum to 0.9"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, NegativePriorIsRejected) {
  const std::string e = Error(
      "models:\n  - {name: a, mesh: a.obj, size: [1, 1, 1], prior: 1.5}\n"
      "  - {name: b, mesh: b.obj, size: [1, 1, 1], prior: -0.5}\n");
  EXPECT_NE(e.find("prior = -0.5"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, UnknownKeyAndWrongTypeAreNamed) {
  std::string e = Error("models:\n  - {name: a, mesh: a.obj, size: [1, 1, 1], prior: 1, colour: red}\n");
  EXPECT_NE(e.find("unknown key 'models[0].colour'"), std::string::npos) << e;
  e = Error("models:\n  - {name: a, mesh: a.obj, size: [1, 1], prior: 1}\n");
  EXPECT_NE(e.find("size"), std::string::npos) << e;
  e = Error("models:\n  - {name: a, mesh: a.obj, size: [1, 1, 1], prior: high}\n");
  EXPECT_NE(e.find("'high'"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, DuplicateNamesAreRejected) {
  const std::string e = Error(
      "models:\n  - {name: a, mesh: a.obj, size: [1, 1, 1], prior: 0.5}\n"
      "  - {name: a, mesh: b.obj, size: [1, 1, 1], prior: 0.5}\n");
  EXPECT_NE(e.find("repeats"), std::string::npos) << e;
}

// A comma in a name gave frames.csv a header with more fields than its rows; a newline
// broke the figure script.
TEST_F(ModelSetYaml, NamesOutsideTheSafeSetAreRejectedWithFileLineAndRule) {
  for (const char* name : {"\"a,b\"", "\"a\\nb\"", "\"a b\"", "\"..\"", "\"-a\"", "\"\""}) {
    const std::string e = Error(std::string("models:\n  - {name: ") + name +
                                ", mesh: a.obj, size: [1, 1, 1], prior: 1}\n");
    EXPECT_NE(e.find("models.yaml:2"), std::string::npos) << name << ": " << e;
    EXPECT_NE(e.find("models[0].name"), std::string::npos) << name << ": " << e;
    EXPECT_NE(e.find("A-Z a-z 0-9 _ . -"), std::string::npos) << name << ": " << e;
  }
  EXPECT_EQ(Error("models:\n  - {name: Box_2.v-1, mesh: a.obj, size: [1, 1, 1], prior: 1}\n"),
            "no error");
  EXPECT_NE(Error("models:\n  - {name: " + std::string(65, 'a') +
                  ", mesh: a.obj, size: [1, 1, 1], prior: 1}\n")
                .find("1 to 64 characters"),
            std::string::npos);
}

TEST_F(ModelSetYaml, MeshPathThatIsADirectoryIsCalledSo) {
  fs::create_directories(dir_ / "meshdir");
  const std::string e = Error("models:\n  - {name: a, mesh: meshdir, size: [1, 1, 1], prior: 1}\n");
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  EXPECT_EQ(e.find("does not exist"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, RepeatedKeyIsRejected) {
  const std::string e = Error("models:\n  - name: a\n    mesh: a.obj\n    size: [1, 1, 1]\n"
                              "    prior: 1\n    name: b\n");
  EXPECT_NE(e.find("models.yaml:6"), std::string::npos) << e;
  EXPECT_NE(e.find("'models[0].name' is given twice"), std::string::npos) << e;
}

TEST_F(ModelSetYaml, MissingFileIsNamed) {
  try {
    LoadModelSet((dir_ / "none.yaml").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace nbv::experiments
