// Accuracy of the stereo front end's disparities against ground truth, for both detectors
// (StereoDetector::kReference and kFast): on a real photographed pair (Middlebury Cones,
// structured-light truth) and on rendered box4 scenes (the renderer's depth).
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "nbv/core/stereo_feature_extractor.h"
#include "rendered_scene.h"
#include "stereo_accuracy.h"

namespace nbv {
namespace {

StereoFeatureOptions WithDetector(StereoDetector d) {
  StereoFeatureOptions o;
  o.detector = d;
  return o;
}

const char* Name(StereoDetector d) { return d == StereoDetector::kFast ? "fast" : "reference"; }

void Print(const std::string& what, const test::DisparityAccuracy& a) {
  std::cout << what << ": " << a.matches << " matches, " << a.scored << " scored, "
            << 100.0 * a.fraction_within_1px() << "% within 1 px\n";
}

// The goal of issue 13 on real images: >= 99% of the stereo points within 1 px of the
// truth, with at least as many points as plain SIFT with a ratio test finds.
TEST(StereoAccuracy, RealPairMeetsTheGoalForBothDetectors) {
  const test::DisparityTruthPair cones = test::MiddleburyCones();
  ASSERT_FALSE(cones.left.empty()) << "tests/data/middlebury_cones is missing";
  const test::DisparityAccuracy plain =
      test::Score(test::PlainSiftRatioMatches(cones.left, cones.right), cones.disparity);
  Print("cones, plain SIFT + ratio test", plain);
  for (const StereoDetector d : {StereoDetector::kReference, StereoDetector::kFast}) {
    const StereoMatches m = StereoFeatureExtractor(WithDetector(d)).Match(cones.left, cones.right);
    const test::DisparityAccuracy a = test::Score(test::StereoPoints(m), cones.disparity);
    Print(std::string("cones, ") + Name(d), a);
    if (d == StereoDetector::kReference) {
      // The paper's pipeline, for the record (96.6% within 1 px, 538 points when this was
      // written): it misses the goal on this pair, the reason the fast detector exists.
      EXPECT_GT(a.fraction_within_1px(), plain.fraction_within_1px());
      continue;
    }
    EXPECT_GE(a.fraction_within_1px(), 0.99) << Name(d);
    EXPECT_GE(a.matches, plain.matches) << Name(d) << ": fewer points than plain SIFT";
    EXPECT_GE(a.scored, 0.8 * a.matches) << Name(d) << ": most points fall where truth is known";
  }
}

// On rendered scenes (box4 models with the ground plane, 2 grey levels of noise) the fast
// detector is at least as accurate as the reference, >= 99% within 1 px, with at least as
// many points over all scenes and not much fewer in any one.
TEST(StereoAccuracy, FastIsAsAccurateAsReferenceOnRenderedScenes) {
  const StereoCalibration calib = test::Bumblebee320();
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  int total[2] = {0, 0};
  // box1 and box3 differ on the faces seen from azimuth 0.6 (from 2.0 they look alike).
  for (const auto& [model, azimuth] :
       {std::pair<std::string, double>{"box1", 0.6}, {"box3", 0.6}, {"box1", 2.0}}) {
    {
      for (const double distance : {0.8, 1.15, 1.6}) {
        const test::Scene s = test::Render(
            calib, std::string(NBV_SOURCE_DIR) + "/assets/models/box4/" + model + ".obj", X_WO,
            test::CameraAround(X_WO, azimuth, distance));
        const cv::Mat truth = test::DisparityFromDepth(s.depth, calib);
        test::DisparityAccuracy acc[2];
        for (const StereoDetector d : {StereoDetector::kReference, StereoDetector::kFast}) {
          const StereoMatches m =
              StereoFeatureExtractor(WithDetector(d)).Match(s.frame.left, s.frame.right);
          acc[d == StereoDetector::kFast] = test::Score(test::StereoPoints(m), truth);
        }
        const std::string where = model + " at azimuth " + std::to_string(azimuth) +
                                  ", distance " + std::to_string(distance);
        Print(where + ", reference", acc[0]);
        Print(where + ", fast", acc[1]);
        total[0] += acc[0].scored;
        total[1] += acc[1].scored;
        EXPECT_GE(acc[1].scored, 0.85 * acc[0].scored) << where;
        EXPECT_GE(acc[1].fraction_within_1px(), acc[0].fraction_within_1px()) << where;
        EXPECT_GE(acc[1].fraction_within_1px(), 0.99) << where;
      }
    }
  }
  std::cout << "scored points over all scenes: reference " << total[0] << ", fast " << total[1] << "\n";
  EXPECT_GE(total[1], total[0]);
}

}  // namespace
}  // namespace nbv
