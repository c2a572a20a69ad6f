// Model sets as a user writes them: YAML read by experiments::LoadModelSet, meshes and
// textures by the simulator. Bad input fails with a message naming the file (and line).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "nbv/experiments/model_set_yaml.h"
#include "nbv/sim/sim_backend.h"

namespace nbv::sim {
namespace {
namespace fs = std::filesystem;

const fs::path kBox4 = fs::path(NBV_SOURCE_DIR) / "assets/models/box4";

// A scratch copy of the box4 folder that a test may break.
fs::path CopyBox4(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("nbv_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(kBox4)) {
    fs::copy_file(entry.path(), dir / entry.path().filename());
  }
  return dir;
}

TEST(Box4ModelSet, HasFourBoxesWithEqualPriorsAndADistinguishingFace) {
  const ModelSet set = experiments::LoadModelSet((kBox4 / "models.yaml").string());
  ASSERT_EQ(set.models.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const ModelSpec& m = set.models[i];
    EXPECT_EQ(m.name, "box" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(m.prior, 0.25);
    ASSERT_TRUE(m.distinguishing_normal_O.has_value());
    EXPECT_EQ(*m.distinguishing_normal_O, Eigen::Vector3d(1, 0, 0));
  }
}

TEST(Box4ModelSet, EveryModelBuildsASimulatedWorld) {
  SimOptions options;
  options.model_set = experiments::LoadModelSet((kBox4 / "models.yaml").string());
  options.pixel_noise_sigma = 0;
  for (int i = 0; i < 4; ++i) {
    options.true_model_index = i;
    SimBackend backend(options);
    backend.camera().Grab();
    EXPECT_GT(cv::countNonZero(backend.last_render().labels == SimBackend::kLabelObject), 5000);
  }
}

// The sets made for testing (sim/tools/make_varied4_assets.cc, make_pairs4_assets.cc,
// make_prisms4_assets.cc, and make_many_assets.cc's many16, four of its models): every
// model stands in a simulated world and fills part of the first frame.
TEST(TestModelSets, EveryModelBuildsASimulatedWorld) {
  for (const char* set : {"varied4", "pairs4", "prisms4", "many16"}) {
    SimOptions options;
    options.model_set = experiments::LoadModelSet(
        (fs::path(NBV_SOURCE_DIR) / "assets/models" / set / "models.yaml").string());
    options.pixel_noise_sigma = 0;
    ASSERT_GE(options.model_set.models.size(), 4u) << set;
    const int n = static_cast<int>(options.model_set.models.size());
    for (int i = 0; i < n; i += n / 4) {
      options.true_model_index = i;
      SimBackend backend(options);
      backend.camera().Grab();
      EXPECT_GT(cv::countNonZero(backend.last_render().labels == SimBackend::kLabelObject),
                4000) << set << " " << options.model_set.models[i].name;
    }
  }
}

TEST(ModelSetErrors, MissingMeshNamesTheMeshAndTheYamlLine) {
  const fs::path dir = CopyBox4("missing_mesh");
  fs::remove(dir / "box3.obj");
  try {
    experiments::LoadModelSet((dir / "models.yaml").string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("box3.obj"), std::string::npos) << what;
    EXPECT_NE(what.find("models.yaml:"), std::string::npos) << what;
  }
}

TEST(ModelSetErrors, UnreadableTextureNamesTheTextureWhenTheWorldIsBuilt) {
  const fs::path dir = CopyBox4("bad_texture");
  std::ofstream(dir / "distinct_box2.png", std::ios::trunc) << "not an image";
  SimOptions options;
  options.model_set = experiments::LoadModelSet((dir / "models.yaml").string());
  options.true_model_index = 1;
  try {
    SimBackend backend(options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("distinct_box2.png"), std::string::npos) << what;
    EXPECT_NE(what.find("box2.obj"), std::string::npos) << what;
  }
  // The training stage loads every model: it fails the same way.
  options.true_model_index = 0;
  EXPECT_THROW(MakeSimTrainingStage(options), std::runtime_error);
}

TEST(ModelSetErrors, MalformedYamlNamesFileAndLine) {
  const fs::path dir = CopyBox4("bad_yaml");
  std::ofstream(dir / "models.yaml", std::ios::trunc)
      << "models:\n  - name: box1\n    mesh: box1.obj\n    size: [0.3, 0.3\n    prior: 0.25\n";
  try {
    experiments::LoadModelSet((dir / "models.yaml").string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir / "models.yaml").string() + ":"), std::string::npos) << what;
  }
}

TEST(ModelSetErrors, MeshThatIsNotAMeshNamesTheFile) {
  const fs::path dir = CopyBox4("bad_mesh");
  std::ofstream(dir / "box1.obj", std::ios::trunc) << "this is not an obj file\n";
  SimOptions options;
  options.model_set = experiments::LoadModelSet((dir / "models.yaml").string());
  try {
    SimBackend backend(options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("box1.obj"), std::string::npos) << e.what();
  }
}

TEST(SimOptions, ValidateNamesTheBadField) {
  SimOptions options;
  options.model_set = experiments::LoadModelSet((kBox4 / "models.yaml").string());
  options.ring_radius_m = -1;
  try {
    options.Validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ring_radius_m"), std::string::npos) << e.what();
  }
  options.ring_radius_m = 1.0;
  options.true_model_index = 4;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

TEST(SimTrainingStage, RendersFromExactlyTheRequestedCameraPose) {
  SimOptions options;
  options.model_set = experiments::LoadModelSet((kBox4 / "models.yaml").string());
  options.pixel_noise_sigma = 0;
  auto stage = MakeSimTrainingStage(options);
  stage->ShowModel(3, Eigen::Isometry3d::Identity());
  // Camera 1 m in front of the distinguishing (+x) face, looking along -x, level.
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << 0, 0, -1,  // x_C = +y_W, y_C = -z_W, z_C = -x_W
      1, 0, 0,                //
      0, -1, 0;
  X_WC.translation() = Eigen::Vector3d(1.15, 0, 0.2);
  EXPECT_TRUE(stage->MoveCameraTo(X_WC).isApprox(X_WC));
  const StereoFrame a = stage->camera().Grab();
  // The +x face is 0.30 m x 0.40 m at 1 m: 0.3 * fx px wide, centred on (cx, cy).
  const StereoCalibration& c = stage->camera().calibration();
  cv::Mat grey;
  // The box hides the ground's checker behind it: the image differs from a view of model
  // 0 only on the distinguishing face.
  stage->ShowModel(0, Eigen::Isometry3d::Identity());
  const StereoFrame b = stage->camera().Grab();
  cv::Mat diff;
  cv::absdiff(a.left, b.left, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  cv::Rect bounds = cv::boundingRect(grey > 0);
  const double half_w = 0.15 * c.fx(), half_h = 0.2 * c.fy();
  EXPECT_NEAR(bounds.x, c.cx() - half_w, 1.5);
  EXPECT_NEAR(bounds.x + bounds.width - 1, c.cx() + half_w, 1.5);
  EXPECT_NEAR(bounds.y, c.cy() - half_h, 1.5);
  EXPECT_NEAR(bounds.y + bounds.height - 1, c.cy() + half_h, 1.5);

  // Without the ground plane, everything off the face is the background colour.
  options.training_ground_plane = false;
  auto bare = MakeSimTrainingStage(options);
  bare->ShowModel(3, Eigen::Isometry3d::Identity());
  bare->MoveCameraTo(X_WC);
  const cv::Mat alone = bare->camera().Grab().left;
  const StereoRendererOptions defaults;
  const cv::Vec3b background(static_cast<uchar>(std::lround(255 * defaults.background_rgb.z())),
                             static_cast<uchar>(std::lround(255 * defaults.background_rgb.y())),
                             static_cast<uchar>(std::lround(255 * defaults.background_rgb.x())));
  int off_face = 0, not_background = 0;
  for (int v = 0; v < alone.rows; ++v) {
    for (int u = 0; u < alone.cols; ++u) {
      if (bounds.contains(cv::Point(u, v))) continue;
      ++off_face;
      const cv::Vec3b px = alone.at<cv::Vec3b>(v, u);
      if (cv::norm(px, background, cv::NORM_INF) > 1) ++not_background;
    }
  }
  EXPECT_GT(off_face, 40000);
  EXPECT_EQ(not_background, 0);
}

}  // namespace
}  // namespace nbv::sim
