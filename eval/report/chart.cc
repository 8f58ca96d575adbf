#include "eval/report/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace trisense::eval {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar Bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }

// Tick spacing of 1, 2 or 5 times a power of ten giving about `count` ticks.
double NiceStep(double span, int count) {
  const double raw = span / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string TickText(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof(buf), "%.*f", std::min(decimals, 6), std::abs(v) < step / 2 ? 0.0 : v);
  return buf;
}

void Text(cv::Mat& m, const std::string& s, cv::Point at, double scale, int thickness = 1,
          cv::Scalar color = cv::Scalar(40, 40, 40)) {
  cv::putText(m, s, at, kFont, scale, color, thickness, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Finish() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12) {
      const double pad = std::max(1e-6, std::abs(lo) * 0.05);
      lo -= pad, hi += pad;
    }
  }
};

}  // namespace

Rgb PaletteColor(int index) {
  static const Rgb kColors[] = {{31, 119, 180}, {214, 39, 40},   {44, 160, 44},
                                {255, 127, 14}, {148, 103, 189}, {140, 86, 75}};
  return kColors[index % 6];
}

Chart::Chart(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

void Chart::AddLine(const std::string& label, const std::vector<double>& x,
                    const std::vector<double>& y, Rgb color) {
  series_.push_back({Series::Kind::kLine, label, x, y, {}, color});
}

void Chart::AddPoints(const std::string& label, const std::vector<double>& x,
                      const std::vector<double>& y, Rgb color) {
  series_.push_back({Series::Kind::kPoints, label, x, y, {}, color});
}

void Chart::AddBand(const std::string& label, const std::vector<double>& x,
                    const std::vector<double>& lo, const std::vector<double>& hi, Rgb color) {
  series_.push_back({Series::Kind::kBand, label, x, lo, hi, color});
}

void Chart::SetBars(const std::vector<std::string>& labels, const std::vector<double>& values,
                    Rgb color) {
  bar_labels_ = labels;
  bar_values_ = values;
  bar_color_ = color;
}

// The plot's rectangle in the image and its data ranges.
struct Chart::Frame {
  cv::Rect plot;
  struct {
    double lo = 0.0, hi = 1.0;
  } xr, yr;
  int X(double x) const {
    return plot.x + static_cast<int>(std::lround((x - xr.lo) / (xr.hi - xr.lo) * plot.width));
  }
  int Y(double y) const {
    return plot.y + plot.height -
           static_cast<int>(std::lround((y - yr.lo) / (yr.hi - yr.lo) * plot.height));
  }
};

Chart::Frame Chart::Layout(int width, int height) const {
  const bool bars = !bar_labels_.empty();
  int label_w = 0;
  for (const std::string& l : bar_labels_) label_w = std::max(label_w, TextWidth(l, 0.42));
  const int left = bars ? std::min(width / 2, label_w + 30) : 80;
  const int right = 20, top = 78, bottom = 60;
  Frame f;
  f.plot = cv::Rect(left, top, width - left - right, height - top - bottom);
  Range xr, yr;
  if (bars) {
    xr.Add(0.0);
    for (double v : bar_values_) xr.Add(v);
    yr.lo = 0, yr.hi = 1;
  } else {
    for (const Series& s : series_) {
      for (double v : s.x) xr.Add(v);
      for (double v : s.y) yr.Add(v);
      for (double v : s.y2) yr.Add(v);
    }
  }
  xr.Finish();
  yr.Finish();
  if (equal_aspect_ && !bars) {
    const double sx = (xr.hi - xr.lo) / f.plot.width, sy = (yr.hi - yr.lo) / f.plot.height;
    const double sc = std::max(sx, sy);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr.lo + yr.hi);
    xr.lo = cx - 0.5 * sc * f.plot.width, xr.hi = cx + 0.5 * sc * f.plot.width;
    yr.lo = cy - 0.5 * sc * f.plot.height, yr.hi = cy + 0.5 * sc * f.plot.height;
  } else if (!bars) {
    const double pad = 0.04 * (yr.hi - yr.lo);
    yr.lo -= pad, yr.hi += pad;
  }
  f.xr = {xr.lo, xr.hi};
  f.yr = {yr.lo, yr.hi};
  return f;
}

void Chart::DrawAxes(cv::Mat& m, const Frame& f) const {
  const bool bars = !bar_labels_.empty();
  const cv::Rect& plot = f.plot;
  const cv::Scalar grid(225, 225, 225), axis(60, 60, 60);
  const double xstep = NiceStep(f.xr.hi - f.xr.lo, 8);
  for (double v = std::ceil(f.xr.lo / xstep) * xstep; v <= f.xr.hi + 1e-9 * xstep; v += xstep) {
    cv::line(m, {f.X(v), plot.y}, {f.X(v), plot.y + plot.height}, grid, 1);
    const std::string t = TickText(v, xstep);
    Text(m, t, {f.X(v) - TextWidth(t, 0.42) / 2, plot.y + plot.height + 18}, 0.42);
  }
  if (!bars) {
    const double ystep = NiceStep(f.yr.hi - f.yr.lo, 6);
    for (double v = std::ceil(f.yr.lo / ystep) * ystep; v <= f.yr.hi + 1e-9 * ystep; v += ystep) {
      cv::line(m, {plot.x, f.Y(v)}, {plot.x + plot.width, f.Y(v)}, grid, 1);
      const std::string t = TickText(v, ystep);
      Text(m, t, {plot.x - 8 - TextWidth(t, 0.42), f.Y(v) + 5}, 0.42);
    }
  }
  cv::rectangle(m, plot, axis, 1);
  Text(m, x_label_, {plot.x + plot.width / 2 - TextWidth(x_label_, 0.5) / 2, m.rows - 16}, 0.5);
  if (!bars) Text(m, y_label_, {8, plot.y - 8}, 0.45);
}

void Chart::DrawBars(cv::Mat& m, const Frame& f) const {
  const int n = static_cast<int>(bar_labels_.size());
  const double slot = static_cast<double>(f.plot.height) / std::max(1, n);
  for (int i = 0; i < n; ++i) {
    const int y0 = f.plot.y + static_cast<int>(i * slot + 0.15 * slot);
    const int y1 = f.plot.y + static_cast<int>((i + 1) * slot - 0.15 * slot);
    cv::rectangle(m, cv::Point(f.X(0.0), y0), cv::Point(f.X(bar_values_[i]), y1), Bgr(bar_color_),
                  cv::FILLED);
    Text(m, bar_labels_[i], {f.plot.x - 10 - TextWidth(bar_labels_[i], 0.42), (y0 + y1) / 2 + 5},
         0.42);
  }
}

void Chart::DrawSeries(cv::Mat& m, const Frame& f) const {
  cv::Mat clip = m(f.plot);
  const cv::Point origin(f.plot.x, f.plot.y);
  for (const Series& s : series_) {
    if (s.kind == Series::Kind::kBand) {
      std::vector<cv::Point> poly;
      for (size_t i = 0; i < s.x.size(); ++i)
        poly.push_back(cv::Point(f.X(s.x[i]), f.Y(s.y2[i])) - origin);
      for (size_t i = s.x.size(); i-- > 0;)
        poly.push_back(cv::Point(f.X(s.x[i]), f.Y(s.y[i])) - origin);
      if (poly.size() >= 3) {
        cv::Mat layer = clip.clone();
        cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, Bgr(s.color), cv::LINE_AA);
        cv::addWeighted(layer, 0.25, clip, 0.75, 0.0, clip);
      }
      continue;
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const cv::Point p = cv::Point(f.X(s.x[i]), f.Y(s.y[i])) - origin;
      if (s.kind == Series::Kind::kPoints) {
        cv::circle(clip, p, 3, Bgr(s.color), cv::FILLED, cv::LINE_AA);
      } else if (i > 0 && std::isfinite(s.x[i - 1]) && std::isfinite(s.y[i - 1])) {
        cv::line(clip, cv::Point(f.X(s.x[i - 1]), f.Y(s.y[i - 1])) - origin, p, Bgr(s.color), 2,
                 cv::LINE_AA);
      }
    }
  }
  // Legend, top right inside the plot.
  int row = 0;
  for (const Series& s : series_) {
    if (s.label.empty()) continue;
    const int y = f.plot.y + 18 + 18 * row++;
    const int x = f.plot.x + f.plot.width - 16 - TextWidth(s.label, 0.45);
    cv::rectangle(m, cv::Point(x - 22, y - 9), cv::Point(x - 8, y + 1), Bgr(s.color), cv::FILLED);
    Text(m, s.label, {x, y}, 0.45);
  }
}

core::ImageRgb8 Chart::Render(int width, int height) const {
  cv::Mat m(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(m, title_, {20, 28}, 0.65, 2);
  if (!note_.empty()) Text(m, note_, {20, 50}, 0.45, 1, cv::Scalar(90, 90, 90));
  const Frame f = Layout(width, height);
  DrawAxes(m, f);
  if (!bar_labels_.empty()) {
    DrawBars(m, f);
  } else {
    DrawSeries(m, f);
  }
  cv::Mat rgb;
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  core::ImageRgb8 out(width, height);
  std::copy(rgb.data, rgb.data + out.data.size(), out.data.begin());
  return out;
}

}  // namespace trisense::eval
