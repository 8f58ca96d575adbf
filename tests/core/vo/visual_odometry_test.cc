// Visual odometry on rendered surveys: tracking, accuracy against truth, and
// one map for several passes.
#include "core/vo/visual_odometry.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/io/tum.h"
#include "core/vo/vo_dataset.h"
#include "tests/core/vo/vo_scoring.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

// straight_line at camera height 0.9 m with this seed, simulated once per
// tag; its dataset and its true camera poses.
struct LowCameraSurvey {
  fs::path dataset;
  std::vector<StampedPose> truth;
};
LowCameraSurvey SimulateLowCamera(const std::string& tag, const std::string& seed) {
  const fs::path run =
      sim::SimulateOnce("straight_line", tag, 2, {{"camera.height_m", "0.9"}, {"seed", seed}});
  return {run / "dataset", ReadTum(run / "truth/camera_poses.tum").value()};
}

TEST(VisualOdometry, TracksTheStraightLineToAFractionOfAPercent) {
  cv::setNumThreads(1);
  const fs::path run = sim::SimulateOnce("straight_line", "vo_straight", 2);
  const Expected<VoResult> r = testing::RunVoAsFused(run / "dataset");
  ASSERT_TRUE(r.ok()) << r.status().message();
  const testing::VoScore s = testing::Score(*r, ReadTum(run / "truth/camera_poses.tum").value());
  std::printf("tracked %.1f %%, ATE %.4f m = %.3f %% of %.2f m, %d keyframes, %d points\n",
              100 * s.tracked_fraction, s.ate_rmse_m, 100 * s.ate_rmse_m / s.path_m, s.path_m,
              r->stats.keyframes, r->stats.points);
  EXPECT_GE(s.tracked_fraction, 0.99);
  EXPECT_LE(s.ate_rmse_m, 0.005 * s.path_m);
  // The world frame is the first camera.
  ASSERT_TRUE(r->frames[0].has_pose());
  EXPECT_NEAR(r->frames[0].cam_from_world.translation.norm(), 0.0, 1e-9);
  EXPECT_NEAR(r->frames[0].cam_from_world.rotation.angularDistance(Eigen::Quaterniond::Identity()),
              0.0, 1e-9);
}

// At 4 frames a second a camera looking straight down as it moves along the
// deck can meet a plane's two-fold ambiguity in its first pair (the rule
// that settles it: TwoView.APlanesTieGoesToThePlaneThatFacesTheCamera): the
// track starts at the first frame and holds.
TEST(VisualOdometry, AFourFpsSurveyStartsAtItsFirstFrame) {
  cv::setNumThreads(1);
  const fs::path run = sim::SimulateOnce("straight_line", "vo_tie", 2,
                                         {{"camera.fps", "4"}, {"seed", "1187371336479509895"}});
  const Expected<VoResult> r = testing::RunVoAsFused(run / "dataset");
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->frames[0].has_pose());
  const testing::VoScore s = testing::Score(*r, ReadTum(run / "truth/camera_poses.tum").value());
  EXPECT_GE(s.tracked_fraction, 0.99);
  EXPECT_LE(s.ate_rmse_m, 0.005 * s.path_m);
}

// At 0.9 m camera height a repair patch (half the aggregate's contrast) can
// fill most of the view beside a textured strip (this survey: frames 1-6);
// the extractor gives the patch's grid cells their share of the keypoints
// (ExtractFeatures.AFaintRegionBesideTextureKeepsItsShare) and the track holds.
TEST(VisualOdometry, KeepsTheTrackOverALowContrastPatchBesideTexture) {
  cv::setNumThreads(1);
  const LowCameraSurvey survey = SimulateLowCamera("vo_patch", "8666030251003280322");
  const Expected<VoResult> r = testing::RunVoAsFused(survey.dataset);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const testing::VoScore s = testing::Score(*r, survey.truth);
  std::printf("tracked %.1f %%, ATE %.3f %% of the path\n", 100 * s.tracked_fraction,
              100 * s.ate_rmse_m / s.path_m);
  EXPECT_GE(s.tracked_fraction, 0.99);
  EXPECT_LE(s.ate_rmse_m, 0.005 * s.path_m);
}

// At 0.9 m camera height the deck moves fast through the view; this survey
// drops its frame at t = 6.0 s. A motion model that counted frames, not
// time, predicted the next pose a whole frame's motion short, and the track
// thinned to nothing within five frames (35 of 45 tracked).
TEST(VisualOdometry, KeepsTheTrackAcrossADroppedFrame) {
  cv::setNumThreads(1);
  const LowCameraSurvey survey = SimulateLowCamera("vo_dropped", "6495298420611866428");
  const Expected<VoResult> r = testing::RunVoAsFused(survey.dataset);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const testing::VoScore s = testing::Score(*r, survey.truth);
  bool dropped = false;  // a gap of more than 1.5 frames at 5 fps
  for (size_t i = 1; i < r->frames.size(); ++i)
    dropped = dropped || r->frames[i].t_s - r->frames[i - 1].t_s > 0.3;
  EXPECT_TRUE(dropped) << "the survey no longer drops a frame: test another";
  EXPECT_GE(s.tracked_fraction, 0.99);
  EXPECT_LE(s.ate_rmse_m, 0.005 * s.path_m);
}

// long_deck: two 31 m passes, 62 m of track, the longest shipped map (seed 1
// measured 100 % tracked, ATE 0.485 % of the path, last pass scale -0.004 %).
TEST(VisualOdometry, TracksTheLongDeckWithinAPercentOfItsPath) {
  const testing::VoAccuracy a = testing::CheckVoAccuracy("long_deck", 1, 0.98, 0.01);
  std::printf(
      "long_deck: %.1f %% tracked, ATE %.3f m (%.3f %% of %.1f m), last pass scale %+.3f %%\n",
      100 * a.score.tracked_fraction, a.score.ate_rmse_m, 100 * a.score.ate_rmse_m / a.score.path_m,
      a.score.path_m, a.last_vs_first_pct);
}

// paper_bridge: three passes over two plates, the pass-to-pass scale held
// within 2 % (seed 1 measured 100 % tracked, ATE 0.087 % of the path, last
// pass scale -0.026 %).
TEST(VisualOdometry, TracksThePaperBridgeWithOneScaleOverItsPasses) {
  const testing::VoAccuracy a = testing::CheckVoAccuracy("paper_bridge", 1, 0.99, 0.005);
  std::printf(
      "paper_bridge: %.1f %% tracked, ATE %.4f m (%.3f %% of %.1f m), last pass scale "
      "%+.3f %%\n",
      100 * a.score.tracked_fraction, a.score.ate_rmse_m, 100 * a.score.ate_rmse_m / a.score.path_m,
      a.score.path_m, a.last_vs_first_pct);
}

// A return pass over the same deck matches the points of the first pass
// (one map, one scale), rather than building a second map beside it.
TEST(VisualOdometry, ReturnPassReusesTheFirstPassesPoints) {
  cv::setNumThreads(1);
  const fs::path run = sim::SimulateOnce("straight_line", "vo_two_passes", 2,
                                         {{"trajectory.passes", "2"}, {"seed", "3"}});
  const Expected<VoResult> r = testing::RunVoAsFused(run / "dataset");
  ASSERT_TRUE(r.ok()) << r.status().message();
  const testing::VoScore s = testing::Score(*r, ReadTum(run / "truth/camera_poses.tum").value());
  ASSERT_EQ(s.pass_scale.size(), 2u);
  // Points seen on the first pass, and the share of the second pass's observations that are of
  // them.
  std::vector<char> first_pass(r->points.size(), 0);
  for (size_t i = 0; i < r->frames.size(); ++i) {
    if (s.pass_of_frame[i] != 0) continue;
    for (const FrameObservation& o : r->frames[i].observations) first_pass[o.point] = 1;
  }
  size_t reused = 0, total = 0;
  for (size_t i = 0; i < r->frames.size(); ++i) {
    if (s.pass_of_frame[i] != 1) continue;
    for (const FrameObservation& o : r->frames[i].observations) {
      reused += first_pass[o.point];
      ++total;
    }
  }
  const double share = static_cast<double>(reused) / total;
  std::printf(
      "second pass: %.1f %% of %zu observations are of first-pass points; pass scales %.4f %.4f\n",
      100 * share, total, s.pass_scale[0], s.pass_scale[1]);
  EXPECT_GT(share, 0.3);
  EXPECT_NEAR(s.pass_scale[1] / s.pass_scale[0], 1.0, 0.02);
  EXPECT_GE(s.tracked_fraction, 0.99);
}

}  // namespace
}  // namespace trisense::core
