// The committed model sets are exactly what their generators (sim/tools/make_*_assets.cc)
// write: the same text files byte for byte and the same decoded pixels (committed PNG
// bytes depend on zlib), the same set of files both ways; and a generator run twice
// writes the same bytes (PNG included).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {
namespace fs = std::filesystem;

struct Generator {
  const char* set;   // folder under assets/models
  const char* tool;  // the generator's executable
  int files;         // how many files it writes
  const char* args = "";  // after the output folder
};

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::set<fs::path> Names(const fs::path& dir) {
  std::set<fs::path> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

fs::path Generate(const Generator& g, const std::string& tag) {
  const fs::path out = fs::temp_directory_path() / ("nbv_" + std::string(g.set) + "_" + tag);
  fs::remove_all(out);
  const std::string command =
      std::string(g.tool) + " " + out.string() + " " + g.args + " > /dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return out;
}

class ModelSetGenerator : public testing::TestWithParam<Generator> {};

// Two runs (the generators take a second or two each, so the same two runs serve both
// checks): identical bytes between them, and the committed files reproduced.
TEST_P(ModelSetGenerator, IsDeterministicAndReproducesTheCommittedFiles) {
  const Generator& g = GetParam();
  const fs::path out = Generate(g, "run_a"), again = Generate(g, "run_b");
  ASSERT_EQ(Names(out), Names(again));
  for (const fs::path& name : Names(out)) {
    EXPECT_TRUE(Bytes(out / name) == Bytes(again / name)) << name << " differs between two runs";
  }
  const fs::path committed = fs::path(NBV_SOURCE_DIR) / "assets/models" / g.set;
  EXPECT_EQ(Names(out), Names(committed)) << "generated and committed files differ";
  int files = 0;
  for (const fs::path& name : Names(out)) {
    ASSERT_TRUE(fs::exists(committed / name)) << name << " is generated but not committed";
    if (name.extension() == ".png") {
      const cv::Mat a = cv::imread((out / name).string(), cv::IMREAD_UNCHANGED);
      const cv::Mat b = cv::imread((committed / name).string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(a.empty()) << name;
      ASSERT_EQ(a.size(), b.size()) << name;
      EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << name << " pixels differ: rerun the tool";
    } else {
      EXPECT_TRUE(Bytes(out / name) == Bytes(committed / name))
          << name << " differs from the committed file: rerun the tool and commit";
    }
    ++files;
  }
  EXPECT_EQ(files, g.files);
}

// The exit status and standard error of `command`.
std::pair<int, std::string> RunTool(const std::string& command) {
  const fs::path err = fs::temp_directory_path() / "nbv_generator_stderr.txt";
  const int status = std::system((command + " > /dev/null 2> " + err.string()).c_str());
  EXPECT_TRUE(WIFEXITED(status)) << command;
  return {WEXITSTATUS(status), Bytes(err)};
}

TEST(ModelSetGenerator, WithoutAnOutputFolderPrintsItsUsage) {
  EXPECT_EQ(RunTool(NBV_MAKE_VARIED4_ASSETS).first, 2);
  const auto [status, err] = RunTool(NBV_MAKE_MANY_ASSETS);
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("usage:"), std::string::npos) << err;
}

// A bad count names the face, the value and what is allowed, and writes nothing.
TEST(ModelSetGenerator, ManyRefusesBadCountsNamingThem) {
  const fs::path out = fs::temp_directory_path() / "nbv_many_bad";
  fs::remove_all(out);
  const std::string tool = std::string(NBV_MAKE_MANY_ASSETS) + " " + out.string();
  for (const auto& [args, expected] :
       {std::pair{"4 0 1 1 1", "K_py = '0' is invalid: allowed an integer 1-10"},
        std::pair{"4 4 x 1 1", "K_mx = 'x' is invalid"},
        std::pair{"11 1 1 1 1", "K_px = '11' is invalid"},
        std::pair{"1 1 1 1 1", "the set would have 1 models: allowed 2-4096"},
        std::pair{"4 4", "usage:"}}) {
    const auto [status, err] = RunTool(tool + " " + args);
    EXPECT_EQ(status, 2) << args;
    EXPECT_NE(err.find(expected), std::string::npos) << args << ": " << err;
  }
  EXPECT_FALSE(fs::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Sets, ModelSetGenerator,
    testing::Values(
        // 4 x (obj, mtl, distinct png) + 3 lateral + top + models.yaml
        Generator{"box4", NBV_MAKE_BOX4_ASSETS, 17},
        Generator{"varied4", NBV_MAKE_VARIED4_ASSETS, 17},
        // 4 x (obj, mtl) + 2 textures on +x + 2 on +y + 3 shared + models.yaml
        Generator{"pairs4", NBV_MAKE_PAIRS4_ASSETS, 16},
        // N x (obj, mtl) + sum of K_f textures + models.yaml
        Generator{"many16", NBV_MAKE_MANY_ASSETS, 16 * 2 + 11 + 1, "4 4 1 1 1"},
        Generator{"many64", NBV_MAKE_MANY_ASSETS, 64 * 2 + 14 + 1, "4 4 4 1 1"},
        Generator{"many256", NBV_MAKE_MANY_ASSETS, 256 * 2 + 17 + 1, "4 4 4 4 1"},
        // 4 x (obj, mtl, distinct side png) + 5 shared sides + top + models.yaml
        Generator{"prisms4", NBV_MAKE_PRISMS4_ASSETS, 19}),
    [](const testing::TestParamInfo<Generator>& p) { return std::string(p.param.set); });

}  // namespace
