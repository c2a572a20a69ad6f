// Integration: a shortened paper_box4 trial end to end through the `nbv` executable —
// real Bullet world, real OSMesa rendering, real SIFT, the trained database — and the
// run directory it leaves.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.h"
#include "run_directory_check.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string JsonValue(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return "<missing>";
  auto begin = at + key.size() + 3;
  while (json[begin] == ' ') ++begin;
  auto end = json.find_first_of(",\n}", begin);
  std::string v = json.substr(begin, end - begin);
  if (!v.empty() && v.front() == '"') v = v.substr(1, v.size() - 2);
  return v;
}

// Column `name` of a CSV read by test::ReadCsvStrict, as numbers (empty when there is no
// such column).
std::vector<double> CsvColumn(const test::CsvFile& csv, const std::string& name) {
  const auto it = std::find(csv.header.begin(), csv.header.end(), name);
  if (it == csv.header.end()) return {};
  const size_t k = static_cast<size_t>(it - csv.header.begin());
  std::vector<double> values;
  for (const std::vector<std::string>& row : csv.rows) values.push_back(std::stod(row.at(k)));
  return values;
}

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

int CountLines(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

std::string Config() { return std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml"; }
std::string Database() { return std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb"; }

// The paper's first trial as shipped (120 s simulated): the operator turns the object to
// keep its distinguishing face away from the robot (adversarial, 0.15 rad/s); the planner
// must get the robot round to where that face shows. Until it does, every probability
// stays at the prior; by the end box2 is identified and its pose tracked (issue 6's
// acceptance numbers). Grazing views of the face can swing the probabilities for a few
// seconds after the first sight (one stray match is worth ~12 nats), so only the end is
// asserted.
TEST(PaperBox4, ShippedTrialIdentifiesTheTrueModel) {
  const fs::path out = fs::path(NBV_BINARY_DIR) / "test_runs" / "paper_box4";
  fs::remove_all(out);
  const auto r = test::RunCommand(std::string(NBV_EXE) + " run " + Config() + " --quiet --out " +
                                  out.string() + " --set database=" + Database());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = ReadFile(out / "summary.json");
  EXPECT_EQ(JsonValue(summary, "true_model"), "box2") << summary;
  EXPECT_EQ(JsonValue(summary, "identified_model"), "box2") << summary;
  EXPECT_GE(std::stod(JsonValue(summary, "p_true_final")), 0.99) << summary;
  EXPECT_NE(JsonValue(summary, "time_to_identify_s"), "null") << summary;
  ASSERT_NE(JsonValue(summary, "first_distinguishing_view_s"), "null") << summary;
  EXPECT_LE(std::stod(JsonValue(summary, "max_deviation_before_distinguishing_view")), 0.1)
      << summary;
  // The run directory DESIGN promises.
  for (const char* f : {"config.yaml", "version.txt", "frames.csv", "decisions.csv",
                        "decision_000.png", "fig2.png", "fig3.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f << "\n" << r.output;
  }
  EXPECT_GT(CountLines(out / "frames.csv"), 590);  // 5 Hz for 120 s, plus the header
  EXPECT_NE(ReadFile(out / "config.yaml").find("duration_s: 120"), std::string::npos);
  // The true model's pose at the end against the odometry reference (the paper's Fig. 2).
  EXPECT_LT(std::stod(JsonValue(summary, "position_error_m")), 0.02) << summary;
  EXPECT_LT(std::stod(JsonValue(summary, "orientation_error_rad")), 3.0 * M_PI / 180.0) << summary;
  EXPECT_NE(JsonValue(summary, "world_position_error_m"), "null") << summary;
  // Calibration figures (issue 11) are reported; their values are the estimator's to fix.
  for (const char* key : {"first_identified_model", "first_identification_correct",
                          "max_wrong_probability", "wrong_confident_s", "pose_nees_mean",
                          "pose_nees_band_low", "pose_nees_band_high", "min_true_ess",
                          "min_true_ess_fraction", "min_true_distinct_particles"}) {
    EXPECT_NE(JsonValue(summary, key), "<missing>") << key << "\n" << summary;
    EXPECT_NE(JsonValue(summary, key), "null") << key << "\n" << summary;
  }
  EXPECT_GT(std::stoi(JsonValue(summary, "pose_nees_frames")), 100) << summary;
  // The calibrated belief (issue 11): the first model to reach the threshold is the true
  // one, no wrong model comes near it, and the pose covariance is not collapsed (the mean
  // NEES was 4e8 with the paper's independent points). One trial's frames are strongly
  // correlated, so its mean NEES spreads far wider than the band of independent frames:
  // seeds 1-7 of this config gave 2.5 to 9.5 with Euler-angle pose differences and 7.7 to
  // 11.9 with the pose algebra (seed 1: 6.04, then 11.9), while 20 trials of paper_sweep
  // pool to 6.07 and 6.94. Calibration is judged on such sweeps; one trial is held to
  // three times the band's upper end, which a collapsed particle set exceeds by orders of
  // magnitude.
  EXPECT_EQ(JsonValue(summary, "first_identified_model"), "box2") << summary;
  EXPECT_EQ(JsonValue(summary, "first_identification_correct"), "true") << summary;
  EXPECT_LT(std::stod(JsonValue(summary, "max_wrong_probability")), 0.5) << summary;
  EXPECT_EQ(std::stod(JsonValue(summary, "wrong_confident_s")), 0.0) << summary;
  EXPECT_LT(std::stod(JsonValue(summary, "pose_nees_mean")),
            3.0 * std::stod(JsonValue(summary, "pose_nees_band_high"))) << summary;
  EXPECT_GT(std::stoi(JsonValue(summary, "min_true_distinct_particles")), 10) << summary;
  // Tracked from the first match to the end without losing the object.
  EXPECT_EQ(JsonValue(summary, "reinitializations"), "0") << summary;
  // The tracker's scalars each frame (frame_details.csv): while the operator turns the
  // object at 0.15 rad/s (the first minute) the random walk estimated from the tracked
  // motion has about that yaw intensity (a turn at w gives w sqrt(lag) per sqrt(s), lag
  // 1 s), and by the end, the object long at rest, it is back at the floor the filter
  // options set (0.005 rad per sqrt(s)); the exponents are in (0, 1] and the evidence's
  // (kappa nu) at most the pose's (kappa).
  std::vector<std::string> problems;
  const test::CsvFile details = test::ReadCsvStrict(out / "frame_details.csv", &problems);
  EXPECT_TRUE(problems.empty()) << problems.front();
  const std::vector<double> t = CsvColumn(details, "t");
  const std::vector<double> yaw_sigma = CsvColumn(details, "motion_sigma_gamma");
  const std::vector<double> kappa = CsvColumn(details, "pose_exponent");
  const std::vector<double> tau = CsvColumn(details, "evidence_exponent");
  ASSERT_GT(t.size(), 590u);
  ASSERT_EQ(yaw_sigma.size(), t.size());
  ASSERT_EQ(kappa.size(), t.size());
  ASSERT_EQ(tau.size(), t.size());
  std::vector<double> turning;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= 20.0 && t[k] <= 40.0) turning.push_back(yaw_sigma[k]);
    EXPECT_GT(kappa[k], 0.0) << "t " << t[k];
    EXPECT_LE(kappa[k], 1.0) << "t " << t[k];
    EXPECT_GT(tau[k], 0.0) << "t " << t[k];
    EXPECT_LE(tau[k], kappa[k] * (1.0 + 1e-9)) << "t " << t[k];
  }
  EXPECT_GT(MedianOf(turning), 0.10);
  EXPECT_LT(MedianOf(turning), 0.25);
  EXPECT_NEAR(yaw_sigma.back(), 0.005, 1e-3);
  // Every model's detection terms' share of its evidence, each frame once the object is
  // found (it is from the first frame here): finite.
  for (const char* m : {"box1", "box2", "box3", "box4"}) {
    const std::vector<double> detection = CsvColumn(details, std::string("detection_") + m);
    ASSERT_EQ(detection.size(), t.size()) << m;
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_TRUE(std::isfinite(detection[k])) << m << " at t " << t[k];
    }
  }
}

TEST(PaperBox4, SameSeedReproducesTheRunExactly) {
  const fs::path base = fs::path(NBV_BINARY_DIR) / "test_runs";
  std::string frames[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = base / ("paper_box4_repeat_" + std::to_string(k));
    fs::remove_all(out);
    const auto r = test::RunCommand(std::string(NBV_EXE) + " run " + Config() +
                                    " --quiet --no-figures --out " + out.string() +
                                    " --set database=" + Database() + " --set duration_s=8");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    frames[k] = ReadFile(out / "frames.csv");
  }
  EXPECT_FALSE(frames[0].empty());
  EXPECT_EQ(frames[0], frames[1]);
}

TEST(PaperBox4, BadOverrideIsAnErrorNamingTheKey) {
  const auto r = test::RunCommand(std::string(NBV_EXE) + " run " + Config() +
                                  " --set planner.monte_carlo_samples=0 --out /tmp/nbv_never");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("planner.monte_carlo_samples"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/nbv_never/summary.json"));
}

}  // namespace
}  // namespace nbv

namespace nbv {
namespace {

// The same config on the hardware backend, on a machine without a BumbleBee2: a clear
// error naming the camera, no run left half-written as finished.
TEST(PaperBox4, HardwareBackendWithoutACameraFailsNamingTheCamera) {
  const fs::path out = fs::path(NBV_BINARY_DIR) / "test_runs" / "paper_box4_hw";
  fs::remove_all(out);
  const auto r = test::RunCommand(std::string(NBV_EXE) + " run " + Config() +
                                  " --backend hw --quiet --no-figures --out " + out.string() +
                                  " --set database=" + Database() +
                                  " --set hw.er1_port=/nonexistent/ttyUSB9");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("camera"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

}  // namespace
}  // namespace nbv

namespace nbv {
namespace {

// `--record` keeps what the agent read; `--backend replay` reruns the planner on it. Two
// replays decide identically, and as the recorded live run did.
TEST(PaperBox4, ReplayOfARecordingTwiceGivesIdenticalDecisions) {
  const fs::path base = fs::path(NBV_BINARY_DIR) / "test_runs" / "record_replay";
  fs::remove_all(base);
  const std::string run = std::string(NBV_EXE) + " run " + Config() +
                          " --quiet --no-figures --set database=" + Database();
  auto r = test::RunCommand(run + " --set duration_s=6 --record " + (base / "rec").string() +
                            " --out " + (base / "live").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string decisions[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = base / ("replay" + std::to_string(k));
    r = test::RunCommand(run + " --backend replay --set replay.dir=" + (base / "rec").string() +
                         " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    decisions[k] = ReadFile(out / "decisions.csv");
  }
  EXPECT_GT(CountLines(base / "live" / "decisions.csv"), 1);
  EXPECT_EQ(decisions[0], decisions[1]);
  EXPECT_EQ(decisions[0], ReadFile(base / "live" / "decisions.csv"));
  EXPECT_EQ(ReadFile(base / "replay0" / "frames.csv"), ReadFile(base / "live" / "frames.csv"));
}

TEST(PaperBox4, ReplayOfAMissingRecordingNamesIt) {
  const auto r = test::RunCommand(std::string(NBV_EXE) + " run " + Config() +
                                  " --quiet --backend replay --set replay.dir=/nonexistent/rec"
                                  " --set database=" + Database() + " --out /tmp/nbv_replay_never");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/rec"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace nbv
