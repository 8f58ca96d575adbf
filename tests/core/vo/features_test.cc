// The ORB extractor's second, lower FAST threshold on a low-texture image.
#include "core/vo/features.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace trisense::core {
namespace {

// Blurred noise around mid-grey with the given contrast (grey levels of sd).
cv::Mat Texture(double contrast) {
  cv::Mat noise(480, 640, CV_32F);
  cv::setRNGSeed(7);
  cv::randn(noise, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
  cv::Scalar mean, sd;
  cv::meanStdDev(noise, mean, sd);
  cv::Mat gray;
  noise.convertTo(gray, CV_8U, contrast / sd[0], 128.0);
  return gray;
}

CameraModel Camera() {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 554.0;
  c.cx = 320.0;
  c.cy = 240.0;
  return c;
}

TEST(ExtractFeatures, ALowTextureImageIsDetectedAgainWithTheLowerThreshold) {
  ExtractorOptions single;
  single.min_fast_threshold = single.fast_threshold;  // no second detection
  const ExtractorOptions twice;
  const cv::Mat faint = Texture(4.0);
  const size_t once = ExtractFeatures(faint, Camera(), single).size();
  const size_t again = ExtractFeatures(faint, Camera(), twice).size();
  EXPECT_LT(once, static_cast<size_t>(twice.features) / 2) << "the first threshold finds few";
  EXPECT_EQ(again, static_cast<size_t>(twice.features));
  // A textured image fills the first detection's budget: no second one, the
  // same keypoints.
  const cv::Mat rich = Texture(40.0);
  const Features a = ExtractFeatures(rich, Camera(), single),
                 b = ExtractFeatures(rich, Camera(), twice);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.keypoints[i].pt, b.keypoints[i].pt) << i;
  // Out of order thresholds are refused.
  ExtractorOptions bad;
  bad.min_fast_threshold = 30;
  EXPECT_EQ(bad.Check().message().rfind("min_fast_threshold: must be at most", 0), 0u);
}

// ORB keeps each pyramid level's strongest corners of the whole image: a
// faint half (a repair patch) beside a textured half gets none of a tight
// budget's; detecting four times the features kept leaves its grid cells
// their share.
TEST(ExtractFeatures, AFaintRegionBesideTextureKeepsItsShare) {
  // A textured half beside one of a little less contrast (1352 FAST corners at
  // threshold 20 against about 900): a budget of 500 takes the strongest.
  cv::Mat image = Texture(14.0);
  const cv::Mat faint = Texture(12.0);
  faint(cv::Rect(320, 0, 320, 480)).copyTo(image(cv::Rect(320, 0, 320, 480)));
  const auto faint_share = [&](int ratio) {
    ExtractorOptions o;
    o.features = 500;
    o.detect_ratio = ratio;
    const Features f = ExtractFeatures(image, Camera(), o);
    int right = 0;
    for (const cv::KeyPoint& k : f.keypoints) right += k.pt.x >= 330;
    return static_cast<double>(right) / f.size();
  };
  const double tight = faint_share(1), ample = faint_share(4);
  std::printf("faint half's share of the keypoints: %.2f at 1x, %.2f at 4x\n", tight, ample);
  EXPECT_LT(tight, 0.2);
  EXPECT_GT(ample, 0.3);
  EXPECT_GT(ample, 2.0 * tight);
}

}  // namespace
}  // namespace trisense::core
