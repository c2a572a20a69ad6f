#include "nbv/core/stage_times.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace nbv {
namespace {

using std::chrono::milliseconds;

TEST(StageTimes, AccumulatesCallsAndTotalsPerStage) {
  StageTimes t;
  t.Add("camera", milliseconds(30));
  t.Add("f1", milliseconds(5));
  t.Add("camera", milliseconds(10));
  ASSERT_EQ(t.stages().size(), 2u);
  const StageTimes::Stage* camera = t.Find("camera");
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(camera->calls, 2);
  EXPECT_DOUBLE_EQ(camera->total_s(), 0.040);
  EXPECT_DOUBLE_EQ(camera->mean_ms(), 20.0);
  EXPECT_EQ(t.Find("f1")->calls, 1);
  EXPECT_EQ(t.Find("decisions"), nullptr);
}

TEST(StageTimes, PartsAreNotCountedInTheTopLevelTotal) {
  StageTimes t;
  t.Add("perception", milliseconds(50));
  t.Add("perception/detection", milliseconds(40));
  t.Add("f1", milliseconds(10));
  EXPECT_TRUE(t.Find("perception")->top_level());
  EXPECT_FALSE(t.Find("perception/detection")->top_level());
  // 50 + 10: the detection is inside the perception's 50 ms, not beside it.
  EXPECT_DOUBLE_EQ(t.TopLevelTotalS(), 0.060);
}

TEST(StageTimes, ARegisteredStageHasNoCallsAndAMeanOfZero) {
  StageTimes t;
  EXPECT_EQ(t.Register("setup"), 0);
  EXPECT_EQ(t.Register("camera"), 1);
  EXPECT_EQ(t.Register("setup"), 0);
  EXPECT_EQ(t.Find("setup")->calls, 0);
  EXPECT_DOUBLE_EQ(t.Find("setup")->mean_ms(), 0.0);
}

// A timer registers its stage when it starts: a stage timed around its parts is listed
// before them, although its call ends after theirs.
TEST(ScopedStageTimer, ListsAParentBeforeItsPartsAndMeasuresTheScope) {
  StageTimes t;
  {
    const ScopedStageTimer outer(&t, "camera");
    {
      const ScopedStageTimer inner(&t, "camera/render");
      std::this_thread::sleep_for(milliseconds(20));
    }
  }
  ASSERT_EQ(t.stages().size(), 2u);
  EXPECT_EQ(t.stages()[0].name, "camera");
  EXPECT_EQ(t.stages()[1].name, "camera/render");
  EXPECT_EQ(t.stages()[0].calls, 1);
  EXPECT_GE(t.stages()[1].total_s(), 0.020);  // sleep_for waits at least that long
  EXPECT_GE(t.stages()[0].total, t.stages()[1].total);
}

TEST(ScopedStageTimer, WithoutStageTimesDoesNothing) {
  const ScopedStageTimer timer(nullptr, "camera");  // must not crash or register anywhere
  SUCCEED();
}

}  // namespace
}  // namespace nbv
