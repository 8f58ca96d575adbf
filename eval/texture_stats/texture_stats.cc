#include "eval/texture_stats/texture_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/stats/quantile.h"
#include "sim/camera/renderer.h"
#include "sim/dataset/simulate.h"
#include "sim/trajectory/cart_motion.h"
#include "sim/world/world.h"

namespace trisense::eval {

namespace {

constexpr int kFastThreshold = 20;

// std of G(a) - G(b) over the image without a border of 3 b px.
double BandStd(const cv::Mat& grey, double a, double b) {
  cv::Mat ga, gb;
  cv::GaussianBlur(grey, ga, cv::Size(), a, a, cv::BORDER_REFLECT);
  cv::GaussianBlur(grey, gb, cv::Size(), b, b, cv::BORDER_REFLECT);
  const int border = static_cast<int>(std::ceil(3.0 * b));
  if (grey.cols <= 2 * border || grey.rows <= 2 * border) return 0.0;
  const cv::Rect inner(border, border, grey.cols - 2 * border, grey.rows - 2 * border);
  cv::Scalar mean, sd;
  cv::meanStdDev(cv::Mat(ga - gb)(inner), mean, sd);
  return sd[0];
}

}  // namespace

TextureStats MeasureTexture(const cv::Mat& image) {
  cv::Mat grey8;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey8, cv::COLOR_BGR2GRAY);
  } else {
    grey8 = image;
  }
  cv::Mat grey;
  grey8.convertTo(grey, CV_64F);
  TextureStats s;
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  const double m = std::max(1e-9, mean[0]);
  s.rms_contrast = sd[0] / m;
  s.dog_1_2 = BandStd(grey, 1, 2) / m;
  s.dog_2_4 = BandStd(grey, 2, 4) / m;
  s.dog_4_8 = BandStd(grey, 4, 8) / m;
  std::vector<cv::KeyPoint> corners;
  cv::FAST(grey8, corners, kFastThreshold, true);
  s.fast_per_10k_px = 1e4 * static_cast<double>(corners.size()) / grey8.total();
  double m2 = 0.0, m4 = 0.0;
  for (int y = 0; y < grey.rows; ++y) {
    const double* row = grey.ptr<double>(y);
    for (int x = 0; x < grey.cols; ++x) {
      const double d2 = (row[x] - mean[0]) * (row[x] - mean[0]);
      m2 += d2;
      m4 += d2 * d2;
    }
  }
  m2 /= static_cast<double>(grey.total());
  m4 /= static_cast<double>(grey.total());
  s.excess_kurtosis = m2 > 0.0 ? m4 / (m2 * m2) - 3.0 : 0.0;
  return s;
}

TextureStats MedianTexture(const std::vector<TextureStats>& per_image) {
  TextureStats out;
  if (per_image.empty()) return out;
  const auto median = [&](double TextureStats::*field) {
    std::vector<double> v;
    for (const TextureStats& s : per_image) v.push_back(s.*field);
    return Quantile(v, 0.5);
  };
  out.rms_contrast = median(&TextureStats::rms_contrast);
  out.dog_1_2 = median(&TextureStats::dog_1_2);
  out.dog_2_4 = median(&TextureStats::dog_2_4);
  out.dog_4_8 = median(&TextureStats::dog_4_8);
  out.fast_per_10k_px = median(&TextureStats::fast_per_10k_px);
  out.excess_kurtosis = median(&TextureStats::excess_kurtosis);
  return out;
}

core::Expected<TextureStats> SurveyTexture(const sim::Scenario& survey, int frames, int threads,
                                           int* measured) {
  // The deck's own texture: the cart's shadow is the lighting's, and
  // photographs of a pavement have none.
  sim::Scenario scenario = survey;
  scenario.lighting.cart_shadow = 0.0;
  const sim::World world(scenario);
  const sim::CartMotion motion(scenario);
  const sim::CameraRenderer renderer(world, sim::ScenarioCamera(scenario),
                                     scenario.camera.supersampling, scenario.camera.vignetting,
                                     scenario.camera.defocus_px);
  // The survey's frame moments with no plate in view (the plate test at the
  // frame's middle pose, from one sample a pixel: coarse, and enough).
  std::vector<size_t> free;
  const double period = 1.0 / scenario.camera.fps;
  for (size_t k = 0; k * period <= motion.duration_s(); ++k) {
    const std::vector<float> cover = renderer.PlateTopCoverage(motion.DeckFromCamera(k * period));
    if (std::all_of(cover.begin(), cover.end(), [](float c) { return c == 0.0f; }))
      free.push_back(k);
  }
  if (free.empty())
    return core::Status::Error("scenario " + scenario.name +
                               ": every frame of the survey has a plate in view");
  const size_t n = std::min(free.size(), static_cast<size_t>(std::max(1, frames)));
  std::vector<TextureStats> stats;
  for (size_t i = 0; i < n; ++i) {
    const size_t k = free[(2 * i + 1) * free.size() / (2 * n)];
    const core::ImageRgb8 rgb = sim::AsRecorded(
        scenario, sim::RenderSurveyFrame(scenario, renderer, motion, k, k * period, threads));
    const cv::Mat view(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data()));
    cv::Mat bgr;
    cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
    stats.push_back(MeasureTexture(bgr));
  }
  if (measured) *measured = static_cast<int>(n);
  return MedianTexture(stats);
}

std::string TextureRow(const std::string& label, const TextureStats& s) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "| %s | %.3f | %.3f | %.3f | %.3f | %.0f | %+.2f |",
                label.c_str(), s.rms_contrast, s.dog_1_2, s.dog_2_4, s.dog_4_8, s.fast_per_10k_px,
                s.excess_kurtosis);
  return buf;
}

}  // namespace trisense::eval
