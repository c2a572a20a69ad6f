// The fast stereo detector against the reference in a short trial end to end (the `nbv`
// executable: Bullet, OSMesa, SIFT, each detector with a database trained through it):
// box2 with its distinguishing face towards the robot, standing still, for 20 s. Both
// detectors must identify it, with the same pose to within a few millimetres.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;

std::string JsonValue(const fs::path& summary_path, const std::string& key) {
  std::ifstream in(summary_path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string json = ss.str();
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return "<missing>";
  auto begin = at + key.size() + 3;
  while (json[begin] == ' ') ++begin;
  const auto end = json.find_first_of(",\n}", begin);
  std::string v = json.substr(begin, end - begin);
  if (!v.empty() && v.front() == '"') v = v.substr(1, v.size() - 2);
  return v;
}

TEST(DetectorTrial, FastAndReferenceIdentifyTheSameModel) {
  const std::string config = std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml";
  double position_error[2] = {0, 0};
  for (const std::string detector : {"reference", "fast"}) {
    const fs::path out = fs::path(NBV_BINARY_DIR) / "test_runs" / ("detector_trial_" + detector);
    fs::remove_all(out);
    // The reference database is the fixture's (trained with the default detector).
    const std::string database = detector == "reference"
                                     ? std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb"
                                     : std::string(NBV_BINARY_DIR) + "/databases/box4_fast.nbvdb";
    const auto r = test::RunCommand(
        std::string(NBV_EXE) + " run " + config + " --quiet --no-figures --no-keep-frames --out " +
        out.string() + " --set database=" + database + " --set training.features.detector=" +
        detector + " --set duration_s=20 --set sim.object.yaw_rad=0 --set sim.operator.policy=static");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const fs::path summary = out / "summary.json";
    EXPECT_EQ(JsonValue(summary, "identified_model"), "box2") << detector;
    EXPECT_GE(std::stod(JsonValue(summary, "p_true_final")), 0.99) << detector;
    EXPECT_LT(std::stod(JsonValue(summary, "max_wrong_probability")), 0.5) << detector;
    position_error[detector == "fast"] = std::stod(JsonValue(summary, "position_error_m"));
    EXPECT_LT(position_error[detector == "fast"], 0.02) << detector;
  }
  EXPECT_NEAR(position_error[1], position_error[0], 0.005);
}

}  // namespace
}  // namespace nbv
