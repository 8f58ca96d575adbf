#include "core/image_edges/plate_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace trisense::core {

namespace {

// A side of the outline as a line in ideal pixels (undistorted, pinhole).
struct Side {
  Eigen::Vector2d point, direction;
  bool real = true;  // false where the outline runs along the image border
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

}  // namespace

std::vector<PlateSighting> DetectPlates(const cv::Mat& bgr, const CameraModel& camera, const LandmarkCatalogue& catalogue,
                                        const PlateDetectorOptions& o) {
  const auto& c = catalogue.top_colors_rgb;
  cv::Mat black(bgr.size(), CV_8U), red(bgr.size(), CV_8U);
  const double d2 = o.colour_distance * o.colour_distance;
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const double b = row[x][0], g = row[x][1], r = row[x][2];
      const auto dist = [&](int k) { return std::pow(r - c[k][0], 2) + std::pow(g - c[k][1], 2) + std::pow(b - c[k][2], 2); };
      const double d0 = dist(0), d1 = dist(1);
      black.at<std::uint8_t>(y, x) = d0 < d2 && d0 <= d1 ? 255 : 0;
      red.at<std::uint8_t>(y, x) = d1 < d2 && d1 < d0 ? 255 : 0;
    }
  }
  cv::Mat mask = black | red;
  // Cracks and joints are a few pixels wide: opening removes them.
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<PlateSighting> out;
  const auto on_border = [&](const cv::Point& p) { return p.x <= 2 || p.y <= 2 || p.x >= bgr.cols - 3 || p.y >= bgr.rows - 3; };
  for (const auto& contour : contours) {
    const double area = cv::contourArea(contour);
    if (area < o.min_area_px) continue;
    cv::Mat region = cv::Mat::zeros(bgr.size(), CV_8U);
    cv::drawContours(region, std::vector<std::vector<cv::Point>>{contour}, 0, 255, cv::FILLED);
    const double n_black = cv::countNonZero(region & black), n_red = cv::countNonZero(region & red);
    if (n_black < o.min_colour_share * area || n_red < o.min_colour_share * area) continue;
    std::vector<cv::Point> poly;
    cv::approxPolyDP(contour, poly, 4.0, true);
    if (poly.size() < 3 || poly.size() > 8) continue;
    // Each polygon side: fit a line to the (undistorted) contour points between its vertices.
    std::vector<int> vertex_at(poly.size(), -1);
    for (size_t v = 0; v < poly.size(); ++v) {
      vertex_at[v] = static_cast<int>(std::find(contour.begin(), contour.end(), poly[v]) - contour.begin());
    }
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const cv::Point& p : poly) centroid += Ideal(camera, {p.x, p.y});
    centroid /= static_cast<double>(poly.size());
    std::vector<Side> sides;
    for (size_t v = 0; v < poly.size(); ++v) {
      const int a = vertex_at[v], b = vertex_at[(v + 1) % poly.size()];
      std::vector<cv::Point2f> pts;
      int border = 0, total = 0;
      const int n = static_cast<int>(contour.size());
      const int len = ((b - a) % n + n) % n;
      for (int s = 3; s < len - 3; ++s) {
        const cv::Point& p = contour[(a + s) % n];
        ++total;
        if (on_border(p)) {
          ++border;
          continue;
        }
        const Eigen::Vector2d ideal = Ideal(camera, {p.x, p.y});
        pts.emplace_back(static_cast<float>(ideal.x()), static_cast<float>(ideal.y()));
      }
      Side side;
      if (pts.size() < 8 || border > 0.3 * total) {
        side.real = false;
        const Eigen::Vector2d pa(poly[v].x, poly[v].y), pb(poly[(v + 1) % poly.size()].x, poly[(v + 1) % poly.size()].y);
        side.point = pa;
        side.direction = (pb - pa).normalized();
      } else {
        cv::Vec4f line;
        cv::fitLine(pts, line, cv::DIST_HUBER, 0, 0.01, 0.01);
        side.point = Eigen::Vector2d(line[2], line[3]);
        side.direction = Eigen::Vector2d(line[0], line[1]);
        // The contour runs through the plate's outermost pixel centres; the
        // edge itself is half a pixel further out.
        Eigen::Vector2d normal(-side.direction.y(), side.direction.x());
        if (normal.dot(centroid - side.point) > 0) normal = -normal;
        side.point += 0.5 * normal;
      }
      sides.push_back(side);
    }
    PlateSighting s;
    s.area_px = area;
    const size_t m = sides.size();
    s.corners.resize(m);
    s.corner_valid.resize(m);
    s.junction_fraction.resize(m);
    s.junctions.resize(m);
    // Corner i joins side i-1 and side i.
    for (size_t i = 0; i < m; ++i) {
      const Side& before = sides[(i + m - 1) % m];
      const Side& after = sides[i];
      const std::optional<Eigen::Vector2d> x = before.real && after.real ? Intersect(before, after) : std::nullopt;
      s.corner_valid[i] = x.has_value();
      if (x) s.corners[i] = ToNormalized(camera, *x);
    }
    // Checker colour changes along each side with both corners in view.
    for (size_t i = 0; i < m; ++i) {
      const size_t j = (i + 1) % m;
      if (!s.corner_valid[i] || !s.corner_valid[j]) continue;
      const Eigen::Vector2d a(camera.fx * s.corners[i].x() + camera.cx, camera.fy * s.corners[i].y() + camera.cy);
      const Eigen::Vector2d b(camera.fx * s.corners[j].x() + camera.cx, camera.fy * s.corners[j].y() + camera.cy);
      const Eigen::Vector2d along = b - a;
      Eigen::Vector2d inward(-along.y(), along.x());
      inward.normalize();
      if (inward.dot(centroid - a) < 0) inward = -inward;  // towards the plate
      const int steps = static_cast<int>(along.norm());
      int previous = -1;
      double previous_f = 0.0;
      for (int k = 4; k < steps - 4; ++k) {
        const double f = static_cast<double>(k) / steps;
        const Eigen::Vector2d ideal = a + f * along + 4.0 * inward;
        // Back to the distorted image to read the colour.
        const Eigen::Vector2d px = camera.NormalizedToPixel(ToNormalized(camera, ideal));
        const int x = static_cast<int>(std::lround(px.x())), y = static_cast<int>(std::lround(px.y()));
        if (x < 0 || y < 0 || x >= bgr.cols || y >= bgr.rows) continue;
        const int cls = red.at<std::uint8_t>(y, x) ? 1 : black.at<std::uint8_t>(y, x) ? 0 : -1;
        if (cls < 0) continue;
        if (previous >= 0 && cls != previous) {
          const double fj = 0.5 * (f + previous_f);
          s.junction_fraction[i].push_back(fj);
          s.junctions[i].push_back(ToNormalized(camera, a + fj * along));
        }
        previous = cls;
        previous_f = f;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace trisense::core
