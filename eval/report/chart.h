#pragma once
// Plain 2-D charts drawn with OpenCV into an RGB image, for the PNG figures
// of reports (CI artifacts need pictures, not scripts): lines, points,
// shaded bands and horizontal bars, with nice-number axes and a legend.

#include <string>
#include <vector>

#include "core/io/image.h"

namespace cv {
class Mat;
}

namespace trisense::eval {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
};

// The report's colours, in the order series take them.
Rgb PaletteColor(int index);

class Chart {
 public:
  Chart(std::string title, std::string x_label, std::string y_label);

  void AddLine(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
               Rgb color);
  void AddPoints(const std::string& label, const std::vector<double>& x,
                 const std::vector<double>& y, Rgb color);
  // A shaded area between lo and hi over x.
  void AddBand(const std::string& label, const std::vector<double>& x,
               const std::vector<double>& lo, const std::vector<double>& hi, Rgb color);
  // Horizontal bars, one per label (a categorical chart: other series ignored).
  void SetBars(const std::vector<std::string>& labels, const std::vector<double>& values,
               Rgb color);
  // Same scale on both axes (top views of trajectories).
  void SetEqualAspect() { equal_aspect_ = true; }
  // A note under the title (e.g. how many trials a figure leaves out).
  void SetNote(const std::string& note) { note_ = note; }

  core::ImageRgb8 Render(int width_px = 900, int height_px = 520) const;

 private:
  struct Series {
    enum class Kind { kLine, kPoints, kBand } kind;
    std::string label;
    std::vector<double> x, y, y2;
    Rgb color;
  };
  struct Frame;  // the plot's rectangle and data ranges (chart.cc)
  Frame Layout(int width, int height) const;
  void DrawAxes(cv::Mat& m, const Frame& f) const;
  void DrawBars(cv::Mat& m, const Frame& f) const;
  void DrawSeries(cv::Mat& m, const Frame& f) const;  // and their legend
  std::string title_, x_label_, y_label_, note_;
  std::vector<Series> series_;
  std::vector<std::string> bar_labels_;
  std::vector<double> bar_values_;
  Rgb bar_color_;
  bool equal_aspect_ = false;
};

}  // namespace trisense::eval
