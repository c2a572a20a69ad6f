#include "nbv/experiments/run_profile.h"

#include <chrono>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "nbv/experiments/run_summary.h"

namespace nbv::experiments {
namespace {

using std::chrono::milliseconds;

// 10 s of wall: camera 4 s over 100 calls (render 3 s of it), f1 2 s, decisions 1 s over
// 4 calls; 3 s untimed.
RunProfile TenSeconds() {
  RunProfile p;
  p.wall_s = 10.0;
  p.stages.Register("camera");
  p.stages.Add("camera/render", milliseconds(3000));
  for (int i = 0; i < 100; ++i) p.stages.Add("camera", milliseconds(40));
  p.stages.Add("f1", milliseconds(2000));
  for (int i = 0; i < 4; ++i) p.stages.Add("decisions", milliseconds(250));
  return p;
}

TEST(ProfileJson, ListsEveryStageWithItsShareOfTheWallTimeAndTheRestAsOther) {
  const nlohmann::json j = nlohmann::json::parse("{\n" + ProfileJson(TenSeconds(), 2) + "}");
  EXPECT_DOUBLE_EQ(j["wall_s"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["camera"]["total_s"].get<double>(), 4.0);
  EXPECT_EQ(j["camera"]["calls"].get<int>(), 100);
  EXPECT_DOUBLE_EQ(j["camera"]["mean_ms"].get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(j["camera"]["share"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["camera/render"]["share"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["decisions"]["mean_ms"].get<double>(), 250.0);
  // Other: 10 - (4 + 2 + 1); camera/render is inside camera.
  EXPECT_DOUBLE_EQ(j["other"]["total_s"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["other"]["share"].get<double>(), 0.3);
}

TEST(ProfileTable, IndentsPartsUnderTheirStage) {
  const std::string table = ProfileTable(TenSeconds());
  EXPECT_NE(table.find("\ncamera "), std::string::npos) << table;
  EXPECT_NE(table.find("\n  render "), std::string::npos) << table;
  EXPECT_NE(table.find("40.00"), std::string::npos) << table;  // camera's mean (ms)
  EXPECT_NE(table.find("30.0%"), std::string::npos) << table;  // render's and other's share
  EXPECT_NE(table.find("\nother "), std::string::npos) << table;
  EXPECT_LT(table.find("\ncamera "), table.find("\n  render ")) << table;
}

// summary.json stays valid JSON with the profile, says how the run ended, and keeps one
// top-level key a line (the sweep's reader relies on it).
TEST(RunSummaryJson, CarriesHowTheRunEndedAndItsProfile) {
  RunSummary s;
  s.ended_by = "identified_hold";
  s.held_model = "box2";
  s.profile = TenSeconds();
  const std::string text = ToJson(s);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["ended_by"], "identified_hold");
  EXPECT_EQ(j["held_model"], "box2");
  EXPECT_DOUBLE_EQ(j["profile"]["f1"]["share"].get<double>(), 0.2);
  EXPECT_NE(text.find("\n    \"camera\": {"), std::string::npos) << text;

  RunSummary untimed;
  const nlohmann::json u = nlohmann::json::parse(ToJson(untimed));
  EXPECT_EQ(u["ended_by"], "duration");
  EXPECT_TRUE(u["held_model"].is_null());
  EXPECT_TRUE(u["profile"].is_null());
  EXPECT_TRUE(u["fault"].is_null());
}

// A robot fault's message goes into summary.json verbatim, quotes and control characters
// escaped (a raw tab or carriage return would make the file invalid JSON).
TEST(RunSummaryJson, CarriesTheFaultMessageEscaped) {
  RunSummary s;
  s.ended_by = "fault";
  s.fault = "ER-1 on '/dev/ttyUSB0': \"GETCMDPOS\"\ttimed out\r\nafter 0.6 s\x01";
  const std::string text = ToJson(s);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["ended_by"], "fault");
  EXPECT_EQ(j["fault"], s.fault);
  EXPECT_NE(text.find("\n  \"fault\": \"ER-1 on"), std::string::npos) << text;
}

}  // namespace
}  // namespace nbv::experiments
