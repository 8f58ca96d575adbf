// The VO's grey from a colour read equals reading the PNG in grey, on every
// colour a pixel can take.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/vo/vo_dataset.h"

namespace trisense::core {
namespace {

TEST(GreyOfBgr, EqualsThePngDecodersGrey) {
  // 4096 x 4096 pixels: each (b, g, r) once (b, g within a 256 x 256 tile,
  // r the tile's index).
  cv::Mat bgr(4096, 4096, CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(x & 255), static_cast<uchar>(y & 255),
                                          static_cast<uchar>(((x >> 8) << 4) | (y >> 8)));
    }
  }
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", bgr, png));
  const cv::Mat grey = cv::imdecode(png, cv::IMREAD_GRAYSCALE);
  const cv::Mat colour = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_EQ(grey.size(), colour.size());
  const cv::Mat mine = GreyOfBgr(colour);
  EXPECT_EQ(cv::countNonZero(mine != grey), 0);
  // OpenCV's own conversion rounds where the decoder truncates: it differs.
  cv::Mat rounded;
  cv::cvtColor(colour, rounded, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(rounded != grey), 0);
}

}  // namespace
}  // namespace trisense::core
