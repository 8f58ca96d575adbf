// The texture statistics (the photographs' method) on images whose answers
// are known, and the shipped deck held to the photographs' figures.
#include "eval/texture_stats/texture_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace trisense::eval {
namespace {

TEST(TextureStats, AUniformImageHasNoContrastAndNoCorners) {
  const TextureStats s = MeasureTexture(cv::Mat(240, 320, CV_8UC1, cv::Scalar(120)));
  EXPECT_EQ(s.rms_contrast, 0.0);
  EXPECT_EQ(s.dog_1_2, 0.0);
  EXPECT_EQ(s.fast_per_10k_px, 0.0);
}

// Gaussian grey levels: RMS contrast sd / mean, excess kurtosis 0, and the
// finest band holds most of white noise's contrast.
TEST(TextureStats, GaussianNoiseHasItsContrastAndNoExcessKurtosis) {
  cv::Mat img(480, 640, CV_8UC1);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(128.0, 12.0);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::clamp(n(rng), 0.0, 255.0));
  const TextureStats s = MeasureTexture(img);
  EXPECT_NEAR(s.rms_contrast, 12.0 / 128.0, 0.003);
  EXPECT_NEAR(s.excess_kurtosis, 0.0, 0.05);
  EXPECT_GT(s.dog_1_2, s.dog_2_4);
  EXPECT_GT(s.dog_2_4, s.dog_4_8);
  // White noise of sd s through G(a) - G(b): s sqrt(1/(4 pi a^2) + 1/(4 pi b^2) - 2/(2 pi (a^2 +
  // b^2))).
  const double band = 12.0 * std::sqrt(1 / (4 * M_PI) + 1 / (16 * M_PI) - 2 / (10 * M_PI));
  EXPECT_NEAR(s.dog_1_2, band / 128.0, 0.15 * band / 128.0);
}

// Sparse bright squares on a flat grey, a little blurred as a lens does:
// heavy tails (large positive kurtosis) and a FAST corner at each corner.
TEST(TextureStats, SparseSquaresHavePositiveKurtosisAndTheirCorners) {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(100));
  int squares = 0;
  for (int y = 20; y < 460; y += 40) {
    for (int x = 20; x < 620; x += 40) {
      img(cv::Rect(x, y, 6, 6)).setTo(200);
      ++squares;
    }
  }
  cv::GaussianBlur(img, img, cv::Size(), 0.7);
  const TextureStats s = MeasureTexture(img);
  EXPECT_GT(s.excess_kurtosis, 10.0);
  EXPECT_NEAR(s.fast_per_10k_px, 4e4 * squares / (640.0 * 480.0), 1e3 * squares / (640.0 * 480.0));
}

// The photographs resampled to the shipped camera's 2.17 mm a pixel (the
// realism issue's table): RMS 0.078, bands 0.018 / 0.013 / 0.010, FAST 60 a
// 10^4 px, excess kurtosis +1.65. The default broom finish at 1.2 m must be
// within 1.3x of each and have a positive kurtosis.
TEST(TextureStats, TheDefaultDeckHasThePhotographsStatistics) {
  core::Expected<sim::Scenario> s = sim::LoadScenario("", {{"seed", "4711"}});
  ASSERT_TRUE(s.ok()) << s.status().message();
  const core::Expected<TextureStats> t = SurveyTexture(*s, 20, 0);
  ASSERT_TRUE(t.ok()) << t.status().message();
  const struct {
    const char* name;
    double got, photos;
  } columns[] = {{"RMS contrast", t->rms_contrast, 0.078},
                 {"DoG 1-2", t->dog_1_2, 0.018},
                 {"DoG 2-4", t->dog_2_4, 0.013},
                 {"DoG 4-8", t->dog_4_8, 0.010},
                 {"FAST / 10^4 px", t->fast_per_10k_px, 60.0}};
  for (const auto& c : columns) {
    EXPECT_LE(c.got, 1.3 * c.photos) << c.name;
    EXPECT_GE(c.got, c.photos / 1.3) << c.name;
  }
  EXPECT_GT(t->excess_kurtosis, 0.0);
}

}  // namespace
}  // namespace trisense::eval
