// The committed box4 assets are exactly what sim/tools/make_box4_assets.cc writes: the
// same text files byte for byte and the same decoded pixels (PNG bytes depend on zlib).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {
namespace fs = std::filesystem;

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Box4Assets, GeneratorReproducesTheCommittedFiles) {
  const fs::path out = fs::temp_directory_path() / "nbv_box4_regenerated";
  fs::remove_all(out);
  const std::string command = std::string(NBV_BOX4_TOOL) + " " + out.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const fs::path committed = fs::path(NBV_SOURCE_DIR) / "assets/models/box4";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(out)) {
    const fs::path name = entry.path().filename();
    ASSERT_TRUE(fs::exists(committed / name)) << name << " is generated but not committed";
    if (name.extension() == ".png") {
      const cv::Mat a = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
      const cv::Mat b = cv::imread((committed / name).string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(a.empty()) << name;
      ASSERT_EQ(a.size(), b.size()) << name;
      EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << name << " pixels differ: rerun the tool";
    } else {
      EXPECT_TRUE(Bytes(entry.path()) == Bytes(committed / name))
          << name << " differs from the committed file: rerun the tool and commit";
    }
    ++files;
  }
  EXPECT_EQ(files, 17);  // 4 x (obj, mtl, distinct png) + 3 lateral + top + models.yaml
}

}  // namespace
