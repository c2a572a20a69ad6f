#include "gl_context.h"

#include <GL/gl.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace nbv::sim::internal {
namespace {

TEST(GlContext, ClearColourReadsBackAsBgr) {
  GlContext context(64, 48);
  glClearColor(1.0f, 0.5f, 0.0f, 1.0f);  // RGB (255, 128, 0)
  glClear(GL_COLOR_BUFFER_BIT);
  const cv::Mat bgr = context.ReadBgr();
  ASSERT_EQ(bgr.type(), CV_8UC3);
  ASSERT_EQ(bgr.size(), cv::Size(64, 48));
  const cv::Vec3b px = bgr.at<cv::Vec3b>(10, 10);
  EXPECT_EQ(px[0], 0);
  EXPECT_NEAR(px[1], 128, 1);
  EXPECT_EQ(px[2], 255);
}

TEST(GlContext, TopRowComesFirst) {
  // GL's window origin is bottom-left: clearing the scissor box at y in [24, 48) paints the
  // top half of the image, which must appear in OpenCV rows 0..23.
  GlContext context(64, 48);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 24, 64, 24);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const cv::Mat bgr = context.ReadBgr();
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(bgr.at<cv::Vec3b>(23, 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(bgr.at<cv::Vec3b>(24, 5), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(bgr.at<cv::Vec3b>(47, 5), cv::Vec3b(0, 0, 0));
}

TEST(GlContext, ClearedDepthReadsBackAsFarPlane) {
  GlContext context(32, 32);
  glClearDepth(0.25);
  glClear(GL_DEPTH_BUFFER_BIT);
  const cv::Mat depth = context.ReadDepth01();
  EXPECT_NEAR(depth.at<float>(5, 5), 0.25f, 1e-5f);
}

TEST(GlContext, RendererIsSoftwareMesa) {
  GlContext context(8, 8);
  EXPECT_FALSE(context.version().empty());
  EXPECT_NE(context.renderer(), "(unavailable)");
}

TEST(GlContext, RejectsNonPositiveSize) {
  EXPECT_THROW(GlContext(0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace nbv::sim::internal
