#include "core/image_edges/plate_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/stats/order_statistics.h"

namespace trisense::core {

namespace {

// A contour point belongs to a side of the outline's polygon within this
// distance of it, and further than kSideEndPx from the side's ends (pixels of
// a 640-px-wide image, times CameraModel::PixelScale() on wider ones, as the
// polygon's 4 px tolerance; never less, as the contour is in whole pixels).
constexpr double kOnSidePx = 1.5;
constexpr double kSideEndPx = 3.0;

// A side of the outline as a line in ideal pixels (undistorted, pinhole).
struct Side {
  Eigen::Vector2d point, direction;
  bool real = true;                     // a line fitted to the plate's edge
  bool on_border = false;               // the outline runs along the image border here
  std::array<Eigen::Vector2d, 2> ends;  // the polygon's vertices, image pixels
  std::vector<cv::Point2f> points;      // the outline's points on it, ideal pixels

  // The line through the points; the contour runs through the plate's
  // outermost pixel centres, the edge itself is half a pixel further out.
  void Fit(const Eigen::Vector2d& centroid) {
    cv::Vec4f line;
    cv::fitLine(points, line, cv::DIST_HUBER, 0, 0.01, 0.01);
    point = Eigen::Vector2d(line[2], line[3]);
    direction = Eigen::Vector2d(line[0], line[1]);
    Eigen::Vector2d normal(-direction.y(), direction.x());
    if (normal.dot(centroid - point) > 0) normal = -normal;
    point += 0.5 * normal;
  }
};

Eigen::Vector2d Ideal(const CameraModel& c, const Eigen::Vector2d& px) {
  const Eigen::Vector2d n = c.PixelToNormalized(px);
  return {c.fx * n.x() + c.cx, c.fy * n.y() + c.cy};
}

Eigen::Vector2d ToNormalized(const CameraModel& c, const Eigen::Vector2d& ideal) {
  return {(ideal.x() - c.cx) / c.fx, (ideal.y() - c.cy) / c.fy};
}

std::optional<Eigen::Vector2d> Intersect(const Side& a, const Side& b) {
  Eigen::Matrix2d m;
  m << a.direction, -b.direction;
  if (std::abs(m.determinant()) < 1e-6) return std::nullopt;
  const Eigen::Vector2d t = m.inverse() * (b.point - a.point);
  return a.point + t.x() * a.direction;
}

// Bilinear sample of red minus green (the checker's two colours differ most
// there) at an ideal pixel, read from the distorted image.
std::optional<double> Redness(const cv::Mat& bgr, const CameraModel& camera,
                              const Eigen::Vector2d& ideal) {
  const Eigen::Vector2d px = camera.NormalizedToPixel(ToNormalized(camera, ideal));
  const int x0 = static_cast<int>(std::floor(px.x())), y0 = static_cast<int>(std::floor(px.y()));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= bgr.cols || y0 + 1 >= bgr.rows) return std::nullopt;
  const double fx = px.x() - x0, fy = px.y() - y0;
  const auto at = [&](int x, int y) {
    const cv::Vec3b& v = bgr.at<cv::Vec3b>(y, x);
    return static_cast<double>(v[2]) - static_cast<double>(v[1]);
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// The image channel (BGR index) in which both of the catalogue's paints are
// darkest (green for black and red): against the grey concrete it separates
// plate from deck whichever cell borders the edge.
int PlateDarkChannel(const LandmarkCatalogue& catalogue) {
  const auto& c = catalogue.top_colors_rgb;
  int best = 1;
  for (int rgb = 0; rgb < 3; ++rgb) {
    if (std::max(c[0][rgb], c[1][rgb]) < std::max(c[0][2 - best], c[1][2 - best])) best = 2 - rgb;
  }
  return best;
}

// That channel in linear light at an ideal pixel, bilinear from the
// distorted image. In linear light a pixel's value is the share of the
// plate in it, so the half-way point is the edge (in sRGB numbers a dark
// share weighs less).
std::optional<double> LinearLight(const cv::Mat& bgr, int channel, const CameraModel& camera,
                                  const Eigen::Vector2d& ideal) {
  static const std::array<double, 256> linear = [] {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      t[i] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    }
    return t;
  }();
  const Eigen::Vector2d px = camera.NormalizedToPixel(ToNormalized(camera, ideal));
  const int x0 = static_cast<int>(std::floor(px.x())), y0 = static_cast<int>(std::floor(px.y()));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= bgr.cols || y0 + 1 >= bgr.rows) return std::nullopt;
  const double fx = px.x() - x0, fy = px.y() - y0;
  const auto at = [&](int x, int y) { return linear[bgr.at<cv::Vec3b>(y, x)[channel]]; };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

// A profile across a side: from kProfileReachPx inside to as far outside,
// every kProfileStepPx; the plate's and the deck's levels are the means of
// its outer thirds (clear of the blur and of a plate side face), and the
// edge must stand out of the deck's texture by kMinEdgeContrast (linear).
constexpr double kProfileReachPx = 3.0;
constexpr double kProfileStepPx = 0.25;
constexpr double kMinEdgeContrast = 0.05;

// The side moved along its normal to the edge: at every pixel along it
// (clear of its ends), where the light across it crosses half-way between
// the plate's level and the deck's, first from inside; the median of those
// offsets, if at least 8 profiles found one.
void RefineSide(Side& side, const cv::Mat& bgr, int channel, const CameraModel& camera,
                const Eigen::Vector2d& centroid) {
  const double px = std::max(1.0, camera.PixelScale());
  Eigen::Vector2d outward(-side.direction.y(), side.direction.x());
  if (outward.dot(centroid - side.point) > 0) outward = -outward;
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (const cv::Point2f& p : side.points) {
    const double t = side.direction.dot(Eigen::Vector2d(p.x, p.y) - side.point);
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  }
  const int n = 2 * static_cast<int>(kProfileReachPx / kProfileStepPx) + 1;
  std::vector<double> profile(n), offsets;
  for (double t = t_min; t <= t_max; t += px) {
    const Eigen::Vector2d base = side.point + t * side.direction;
    bool inside = true;
    for (int i = 0; i < n && inside; ++i) {
      const double s = (i * kProfileStepPx - kProfileReachPx) * px;
      const std::optional<double> g = LinearLight(bgr, channel, camera, base + s * outward);
      inside = g.has_value();
      if (g) profile[i] = *g;
    }
    if (!inside) continue;
    const int third = n / 3;
    double plate = 0.0, deck = 0.0;
    for (int i = 0; i < third; ++i) {
      plate += profile[i] / third;
      deck += profile[n - 1 - i] / third;
    }
    if (deck - plate < kMinEdgeContrast) continue;
    const double half = 0.5 * (plate + deck);
    for (int i = third; i + 1 < n; ++i) {
      if (profile[i] < half && profile[i + 1] >= half) {
        const double f = (half - profile[i]) / (profile[i + 1] - profile[i]);
        offsets.push_back(((i + f) * kProfileStepPx - kProfileReachPx) * px);
        break;
      }
    }
  }
  if (offsets.size() < 8) return;
  side.point += Median(offsets) * outward;
}

// Where the checker's colour changes along the side from ideal pixel a to b,
// as fractions of the side: a strip 3 to 6 px inside the edge (at 640 px
// wide, CameraModel::PixelScale; clear of the cells' dots) is sampled every half pixel, and each
// change is where the strip's redness crosses half-way between its black and red levels,
// interpolated between samples; a change counts once the signal has gone
// most of the way to the other level, so noise does not make changes.
std::vector<double> ColourChanges(const cv::Mat& bgr, const CameraModel& camera,
                                  const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  const Eigen::Vector2d& centroid, double min_contrast) {
  const Eigen::Vector2d along = b - a;
  Eigen::Vector2d inward(-along.y(), along.x());
  inward.normalize();
  if (inward.dot(centroid - a) < 0) inward = -inward;
  const int steps = static_cast<int>(2.0 * along.norm());
  std::vector<double> f, v;
  for (int k = 8; k < steps - 8; ++k) {
    const double fk = static_cast<double>(k) / steps;
    double sum = 0.0;
    int n = 0;
    for (double depth : {3.0, 4.0, 5.0, 6.0}) {
      if (const std::optional<double> r =
              Redness(bgr, camera, a + fk * along + depth * camera.PixelScale() * inward)) {
        sum += *r;
        ++n;
      }
    }
    if (n == 4) {
      f.push_back(fk);
      v.push_back(sum / n);
    }
  }
  std::vector<double> out;
  if (v.size() < 8) return out;
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const double low = sorted[sorted.size() / 10], high = sorted[sorted.size() * 9 / 10];
  if (high - low < min_contrast) return out;  // one colour only: no change on this side
  const double mid = 0.5 * (low + high), band = 0.3 * (high - low);
  int state = v[0] > mid ? 1 : 0;
  size_t last_cross = 0;  // the latest sample pair that crossed mid
  for (size_t k = 1; k < v.size(); ++k) {
    if ((v[k - 1] > mid) != (v[k] > mid)) last_cross = k;
    const int now = v[k] > mid + band ? 1 : v[k] < mid - band ? 0 : state;
    if (now != state && last_cross > 0) {
      const size_t c = last_cross;
      const double t = (mid - v[c - 1]) / (v[c] - v[c - 1]);
      out.push_back(f[c - 1] + t * (f[c] - f[c - 1]));
      state = now;
    }
  }
  return out;
}

// The plates' two colours, pixel by pixel (empty masks without any red),
// and the side of a checker cell in pixels.
struct PaintMasks {
  cv::Mat red, black;
  double cell_px = 0.0;
};

constexpr double kCellShareOfLargest = 0.3;

// Red paint, pixel by pixel: R - max(G, B) of at least `margin`; the count.
int RedMask(const cv::Mat& bgr, int margin, cv::Mat* red) {
  *red = cv::Mat(bgr.size(), CV_8U);
  int n_red = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* const px = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* const is_red = red->ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int b = px[3 * x], g = px[3 * x + 1], r = px[3 * x + 2];
      const bool red_here = r - std::max(g, b) >= margin;
      n_red += red_here;
      is_red[x] = red_here ? 255 : 0;
    }
  }
  return n_red;
}

// min(G, B) of the red pixels, 0 elsewhere.
cv::Mat RedFloor(const cv::Mat& bgr, const cv::Mat& red) {
  cv::Mat red_floor(bgr.size(), CV_32F);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* const px = bgr.ptr<std::uint8_t>(y);
    const std::uint8_t* const is_red = red.ptr<std::uint8_t>(y);
    float* const floor = red_floor.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      floor[x] = is_red[x] ? static_cast<float>(std::min(px[3 * x], px[3 * x + 1])) : 0.0f;
    }
  }
  return red_floor;
}

// The frame's median brightness (max of B, G, R), from its histogram.
int MedianBrightness(const cv::Mat& bgr) {
  std::array<int, 256> histogram{};
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) ++histogram[std::max({row[x][0], row[x][1], row[x][2]})];
  }
  int median = 0;
  for (long seen = 0; median < 255; ++median) {
    seen += histogram[median];
    if (2 * seen >= static_cast<long>(bgr.total())) break;
  }
  return median;
}

// The side of a checker cell in the image, from the red cells' areas
// (4-connected, as the red cells touch at their corners; the larger ones, as
// dirt splits some and the red dots in the black cells are a tenth of a
// cell); 0 without any.
double CellSidePx(const cv::Mat& red_cells, const cv::Mat& kernel) {
  cv::Mat labels, stats, centroids;
  const int components = cv::connectedComponentsWithStats(red_cells, labels, stats, centroids, 4);
  std::vector<int> areas;
  int largest = 0;
  for (int i = 1; i < components; ++i)
    largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  for (int i = 1; i < components; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area >= kernel.rows * kernel.cols && area >= kCellShareOfLargest * largest)
      areas.push_back(area);
  }
  if (areas.empty()) return 0.0;
  std::nth_element(areas.begin(), areas.begin() + areas.size() * 3 / 4, areas.end());
  return std::sqrt(areas[areas.size() * 3 / 4]);
}

PaintMasks ClassifyPaint(const cv::Mat& bgr, const LandmarkCatalogue& catalogue,
                         const PlateDetectorOptions& o, const cv::Mat& kernel) {
  PaintMasks out;
  const auto& c = catalogue.top_colors_rgb;
  const double red_chroma = o.red_chroma_share * (c[1][0] - std::max(c[1][1], c[1][2]));
  // R - max(G, B) is a whole number: at least red_chroma is at least its ceiling.
  const int n_red = RedMask(bgr, static_cast<int>(std::ceil(red_chroma)), &out.red);
  const cv::Mat& red = out.red;
  // A red cell needs a kernel's area of red (below): in most frames there
  // is no plate and so no red at all, and the rest would find none.
  if (n_red < kernel.rows * kernel.cols) return {};
  const cv::Mat red_floor = RedFloor(bgr, red);
  const int median = MedianBrightness(bgr);
  const double black_level = o.black_level_share * median;
  // Black has no colour of its own, and the concrete's dark stones are as
  // dark as a worn black: the plates' black is the dark pixels within about
  // a checker cell of their red (every black cell borders a red one), with
  // half a cell to spare.
  cv::Mat red_cells;
  cv::morphologyEx(red, red_cells, cv::MORPH_OPEN, kernel);
  out.cell_px = CellSidePx(red_cells, kernel);
  if (out.cell_px == 0.0) return {};
  const int reach = static_cast<int>(std::lround(1.5 * out.cell_px));
  cv::Mat near_red;
  cv::dilate(red_cells, near_red,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1)));
  // Glare adds white to both paints alike: where the nearby red's green and
  // blue are lifted well beyond what fading does, the black is lifted as much.
  const cv::Size window(2 * reach + 1, 2 * reach + 1);
  cv::Mat red_share, floor_sum, red_f;
  red.convertTo(red_f, CV_32F, 1.0 / 255.0);
  cv::boxFilter(red_f, red_share, CV_32F, window, cv::Point(-1, -1), false);
  cv::boxFilter(red_floor, floor_sum, CV_32F, window, cv::Point(-1, -1), false);
  const double nominal_floor = std::min(c[1][1], c[1][2]);
  const double fade_margin = 0.25 * median;
  out.black = cv::Mat::zeros(bgr.size(), CV_8U);
  cv::Mat& black = out.black;
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (!near_red.at<std::uint8_t>(y, x) || red.at<std::uint8_t>(y, x)) continue;
      const float share = red_share.at<float>(y, x);
      const double lift = share > 0.0f ? floor_sum.at<float>(y, x) / share - nominal_floor : 0.0;
      const double level = black_level + std::max(0.0, lift - fade_margin);
      if (std::max({row[x][0], row[x][1], row[x][2]}) <= level) black.at<std::uint8_t>(y, x) = 255;
    }
  }
  return out;
}

// The outline's points that belong to the plate's body: a band of the
// cart's shadow or a dark joint beside a plate passes for its black, but it
// is narrower than the plate's cells, so an opening by half a cell removes it
// while the plate stays (its corners cut by a few pixels at most, given back
// by growing the body again by kBodySlackPx).
constexpr double kBodySlackPx = 4.0;

cv::Mat PlateBodies(const cv::Mat& mask, double cell_px, double px) {
  const int k = 2 * static_cast<int>(std::lround(0.25 * cell_px)) + 1;
  const int slack = 2 * static_cast<int>(std::lround(kBodySlackPx * px)) + 1;
  cv::Mat body;
  cv::morphologyEx(mask, body, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  cv::dilate(body, body, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(slack, slack)));
  return body;
}

// Each side of the outline's polygon: a line fitted to the (undistorted)
// outline points on it, clear of its ends; a side along the image border,
// or too short to fit, is not real.
std::vector<Side> FitSides(const std::vector<cv::Point>& poly,
                           const std::vector<cv::Point>& outline, const CameraModel& camera,
                           const Eigen::Vector2d& centroid, const cv::Size& image) {
  const double px = std::max(1.0, camera.PixelScale());
  const auto on_border = [&](const cv::Point& p) {
    return p.x <= 2 || p.y <= 2 || p.x >= image.width - 3 || p.y >= image.height - 3;
  };
  std::vector<Side> sides;
  for (size_t v = 0; v < poly.size(); ++v) {
    const Eigen::Vector2d pa(poly[v].x, poly[v].y),
        pb(poly[(v + 1) % poly.size()].x, poly[(v + 1) % poly.size()].y);
    const double length = (pb - pa).norm();
    const Eigen::Vector2d along = (pb - pa) / length;
    Side side;
    side.ends = {pa, pb};
    int border = 0, total = 0;
    for (const cv::Point& p : outline) {
      const Eigen::Vector2d d = Eigen::Vector2d(p.x, p.y) - pa;
      const double t = d.dot(along);
      if (t < kSideEndPx * px || t > length - kSideEndPx * px ||
          std::abs(along.x() * d.y() - along.y() * d.x()) > kOnSidePx * px)
        continue;
      ++total;
      if (on_border(p)) {
        ++border;
        continue;
      }
      const Eigen::Vector2d ideal = Ideal(camera, {p.x, p.y});
      side.points.emplace_back(static_cast<float>(ideal.x()), static_cast<float>(ideal.y()));
    }
    side.on_border = total > 0 && border > 0.3 * total;
    side.point = pa;
    side.direction = along;
    side.real = side.points.size() >= 8 && !side.on_border;
    if (side.real) side.Fit(centroid);
    sides.push_back(std::move(side));
  }
  return sides;
}

// Two neighbouring sides closer to parallel than this are one side (the
// polygon splits a side that the lens bends), and a corner is where two
// sides meet at more than kMinCornerDeg.
constexpr double kParallelDeg = 8.0;
constexpr double kMinCornerDeg = 30.0;

double AngleDeg(const Side& a, const Side& b) {
  const double c = std::abs(a.direction.dot(b.direction));
  return std::acos(std::min(1.0, c)) * 180.0 / M_PI;
}

// The polygon's sides as the plate's: near-parallel neighbours joined, and
// a corner worn, dirty or in glare (cut off, so the polygon has one or two
// short sides there, not real) restored where its two sides meet, if that is
// within the cut's reach.
void JoinSides(std::vector<Side>& sides, const Eigen::Vector2d& centroid, double px) {
  for (bool changed = true; changed && sides.size() > 3;) {
    changed = false;
    for (size_t i = 0; i < sides.size() && sides.size() > 3; ++i) {
      Side& a = sides[i];
      Side& b = sides[(i + 1) % sides.size()];
      if (a.real && b.real && AngleDeg(a, b) < kParallelDeg) {
        a.points.insert(a.points.end(), b.points.begin(), b.points.end());
        a.ends[1] = b.ends[1];
        a.Fit(centroid);
        sides.erase(sides.begin() + static_cast<long>((i + 1) % sides.size()));
        changed = true;
        break;
      }
    }
  }
  for (bool changed = true; changed && sides.size() > 3;) {
    changed = false;
    const size_t m = sides.size();
    for (size_t i = 0; i < m && !changed; ++i) {
      // A run of short sides from i + 1 to i + run between real sides i and i + run + 1.
      if (!sides[i].real) continue;
      size_t run = 0;
      double cut = 0.0;
      while (run < 2 && !sides[(i + run + 1) % m].real && !sides[(i + run + 1) % m].on_border) {
        const Side& c = sides[(i + run + 1) % m];
        cut += (c.ends[1] - c.ends[0]).norm();
        ++run;
      }
      const Side& after = sides[(i + run + 1) % m];
      if (run == 0 || !after.real || m - run < 3 || AngleDeg(sides[i], after) < kMinCornerDeg)
        continue;
      const std::optional<Eigen::Vector2d> x = Intersect(sides[i], after);
      const Eigen::Vector2d mid = 0.5 * (sides[(i + 1) % m].ends[0] + sides[(i + run) % m].ends[1]);
      if (!x || (*x - mid).norm() > cut + 2.0 * px) continue;
      for (size_t r = 0; r < run; ++r) {
        const size_t at = (i + 1) % sides.size();
        sides.erase(sides.begin() + static_cast<long>(at));
        if (at < i) --i;
      }
      changed = true;
    }
  }
}

// The sighting that a plate's sides make: its corners where two real sides
// meet at a corner's angle (corner i joins side i-1 and side i), and the
// checker's colour changes along each side with both corners in view.
PlateSighting SightingOf(const std::vector<Side>& sides, const cv::Mat& bgr,
                         const CameraModel& camera, const Eigen::Vector2d& centroid,
                         double min_contrast) {
  PlateSighting s;
  const size_t m = sides.size();
  s.corners.resize(m);
  s.corner_valid.resize(m);
  s.junction_fraction.resize(m);
  s.junctions.resize(m);
  for (size_t i = 0; i < m; ++i) {
    const Side& before = sides[(i + m - 1) % m];
    const Side& after = sides[i];
    const std::optional<Eigen::Vector2d> x =
        before.real && after.real && AngleDeg(before, after) >= kMinCornerDeg
            ? Intersect(before, after)
            : std::nullopt;
    s.corner_valid[i] = x.has_value();
    if (x) s.corners[i] = ToNormalized(camera, *x);
  }
  for (size_t i = 0; i < m; ++i) {
    const size_t j = (i + 1) % m;
    if (!s.corner_valid[i] || !s.corner_valid[j]) continue;
    const Eigen::Vector2d a(camera.fx * s.corners[i].x() + camera.cx,
                            camera.fy * s.corners[i].y() + camera.cy);
    const Eigen::Vector2d b(camera.fx * s.corners[j].x() + camera.cx,
                            camera.fy * s.corners[j].y() + camera.cy);
    for (double f : ColourChanges(bgr, camera, a, b, centroid, min_contrast)) {
      s.junction_fraction[i].push_back(f);
      s.junctions[i].push_back(ToNormalized(camera, a + f * (b - a)));
    }
  }
  return s;
}

}  // namespace

std::vector<PlateSighting> DetectPlates(const cv::Mat& bgr, const CameraModel& camera,
                                        const LandmarkCatalogue& catalogue,
                                        const PlateDetectorOptions& o, cv::Mat* regions) {
  if (regions) *regions = cv::Mat();
  const int side = 2 * static_cast<int>(std::lround(2.0 * camera.PixelScale())) + 1;  // 5 at 640
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side));
  const PaintMasks paint = ClassifyPaint(bgr, catalogue, o, kernel);
  if (paint.red.empty()) return {};
  const cv::Mat& red = paint.red;
  const cv::Mat& black = paint.black;
  cv::Mat mask = black | red;
  // Cracks and joints are a few pixels wide: opening removes them.
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
  const double px = std::max(1.0, camera.PixelScale());
  const cv::Mat bodies = PlateBodies(mask, paint.cell_px, px);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<PlateSighting> out;
  for (const auto& contour : contours) {
    const double area = cv::contourArea(contour);
    if (area < o.min_area_px * camera.PixelScale() * camera.PixelScale()) continue;
    cv::Mat region = cv::Mat::zeros(bgr.size(), CV_8U);
    cv::drawContours(region, std::vector<std::vector<cv::Point>>{contour}, 0, 255, cv::FILLED);
    const double n_black = cv::countNonZero(region & black), n_red = cv::countNonZero(region & red);
    if (n_black < o.min_colour_share * area || n_red < o.min_colour_share * area) continue;
    if (regions) {
      if (regions->empty()) *regions = cv::Mat::zeros(bgr.size(), CV_8U);
      *regions |= region;
    }
    std::vector<cv::Point> outline;
    for (const cv::Point& p : contour) {
      if (bodies.at<std::uint8_t>(p)) outline.push_back(p);
    }
    if (outline.size() < 3) continue;
    // A plate's outline is convex (a rectangle, cut by the image border at
    // most): its hull, so that dirt or wear on an edge leaves no notch.
    std::vector<cv::Point> hull, poly;
    cv::convexHull(outline, hull);
    cv::approxPolyDP(hull, poly, 4.0 * px, true);
    if (poly.size() < 3 || poly.size() > 8) continue;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const cv::Point& p : poly) centroid += Ideal(camera, {p.x, p.y});
    centroid /= static_cast<double>(poly.size());
    std::vector<Side> sides = FitSides(poly, outline, camera, centroid, bgr.size());
    JoinSides(sides, centroid, px);
    if (o.refine_edges) {
      for (Side& side : sides) {
        if (side.real) RefineSide(side, bgr, PlateDarkChannel(catalogue), camera, centroid);
      }
    }
    PlateSighting s = SightingOf(sides, bgr, camera, centroid, o.junction_min_contrast);
    out.push_back(std::move(s));
  }
  return out;
}

void Relens(PlateSighting& sighting, const CameraModel& from, const CameraModel& to) {
  const auto move = [&](Eigen::Vector2d& p) { p = to.Undistort(from.Distort(p)); };
  for (Eigen::Vector2d& c : sighting.corners) move(c);
  for (std::vector<Eigen::Vector2d>& side : sighting.junctions) {
    for (Eigen::Vector2d& j : side) move(j);
  }
}

}  // namespace trisense::core
