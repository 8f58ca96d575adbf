#include "core/gpr/radargram_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace trisense::core {

namespace {

constexpr int kLeft = 70, kRight = 70, kTop = 36, kBottom = 48;

// A "nice" tick step (1, 2 or 5 times a power of ten) for about `count` ticks over `span`.
double TickStep(double span, int count) {
  const double raw = span / std::max(1, count);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return buf;
}

}  // namespace

std::vector<std::uint8_t> RadargramGreyLevels(const Bscan& b, double clip_percentile, int width,
                                              int height) {
  // Clip level from the amplitude distribution.
  std::vector<float> mags;
  mags.reserve(b.data.size() / 7 + 1);
  for (size_t i = 0; i < b.data.size(); i += 7) mags.push_back(std::abs(b.data[i]));
  float clip = 1.0f;
  if (!mags.empty()) {
    const size_t idx =
        std::min(mags.size() - 1, static_cast<size_t>(clip_percentile / 100.0 * mags.size()));
    std::nth_element(mags.begin(), mags.begin() + idx, mags.end());
    clip = std::max(1e-12f, mags[idx]);
  }
  std::vector<std::uint8_t> grey(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    const int k =
        std::min(b.samples - 1, static_cast<int>(static_cast<double>(y) * b.samples / height));
    for (int x = 0; x < width; ++x) {
      const int s =
          std::min(b.scans - 1, static_cast<int>(static_cast<double>(x) * b.scans / width));
      const float v = std::clamp(b.At(s, k) / clip, -1.0f, 1.0f);
      grey[static_cast<size_t>(y) * width + x] =
          static_cast<std::uint8_t>(std::lround(127.5 + 127.5 * v));
    }
  }
  return grey;
}

ImageRgb8 RenderRadargram(const Bscan& b, const RadargramStyle& style) {
  const int plot_w = std::max(1, std::min(b.scans, style.max_width_px));
  const int plot_h = style.height_px;
  cv::Mat canvas(plot_h + kTop + kBottom, plot_w + kLeft + kRight, CV_8UC3,
                 cv::Scalar(255, 255, 255));
  const std::vector<std::uint8_t> grey =
      RadargramGreyLevels(b, style.clip_percentile, plot_w, plot_h);
  for (int y = 0; y < plot_h; ++y) {
    for (int x = 0; x < plot_w; ++x) {
      const std::uint8_t g = grey[static_cast<size_t>(y) * plot_w + x];
      canvas.at<cv::Vec3b>(y + kTop, x + kLeft) = cv::Vec3b(g, g, g);
    }
  }
  for (double scan : style.marker_scans) {
    const int x = kLeft + static_cast<int>(std::lround(scan / b.scans * plot_w));
    if (x < kLeft || x >= kLeft + plot_w) continue;
    cv::line(canvas, cv::Point(x, kTop), cv::Point(x, kTop + plot_h / 3), cv::Scalar(220, 30, 30),
             1);
  }
  const cv::Scalar ink(0, 0, 0);
  cv::rectangle(canvas, cv::Rect(kLeft - 1, kTop - 1, plot_w + 2, plot_h + 2), ink);
  const auto text = [&](const std::string& s, int x, int y) {
    cv::putText(canvas, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  };
  // Distance (or scan) axis.
  const double span_x = style.scans_per_m > 0 ? b.scans / style.scans_per_m : b.scans;
  const double step_x = TickStep(span_x, 10);
  for (double v = 0.0; v <= span_x + 1e-9; v += step_x) {
    const int x = kLeft + static_cast<int>(std::lround(v / span_x * plot_w));
    cv::line(canvas, cv::Point(x, kTop + plot_h), cv::Point(x, kTop + plot_h + 5), ink);
    text(Number(v), x - 8, kTop + plot_h + 18);
  }
  text(style.scans_per_m > 0 ? "distance (m)" : "scan", kLeft + plot_w / 2 - 30,
       kTop + plot_h + 38);
  // Time axis on the left.
  const double t_span = b.samples * b.dt_ns;
  const double step_t = TickStep(t_span, 8);
  for (double t = 0.0; t <= t_span + 1e-9; t += step_t) {
    const int y = kTop + static_cast<int>(std::lround(t / t_span * plot_h));
    cv::line(canvas, cv::Point(kLeft - 5, y), cv::Point(kLeft, y), ink);
    text(Number(t + b.t_first_ns), 8, y + 4);
  }
  text("time (ns)", 4, kTop - 12);
  // Depth axis on the right: d = v t / 2, v = c / sqrt(eps_r).
  if (style.eps_r > 0) {
    const double v = 0.299792458 / std::sqrt(style.eps_r);
    const double d_span = v * t_span / 2.0;
    const double step_d = TickStep(d_span, 8);
    for (double d = 0.0; d <= d_span + 1e-9; d += step_d) {
      const int y = kTop + static_cast<int>(std::lround(d / d_span * plot_h));
      cv::line(canvas, cv::Point(kLeft + plot_w, y), cv::Point(kLeft + plot_w + 5, y), ink);
      text(Number(d), kLeft + plot_w + 8, y + 4);
    }
    text("depth (m)", kLeft + plot_w + 4, kTop - 12);
  }
  if (!style.title.empty()) text(style.title, kLeft + 80, 14);
  ImageRgb8 image(canvas.cols, canvas.rows);
  for (int y = 0; y < canvas.rows; ++y) {
    for (int x = 0; x < canvas.cols; ++x) {
      const cv::Vec3b c = canvas.at<cv::Vec3b>(y, x);
      std::uint8_t* p = image.Pixel(x, y);
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
  }
  return image;
}

}  // namespace trisense::core
