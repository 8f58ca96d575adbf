#include "core/vo/two_view.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "core/geometry/triangulation.h"
#include "core/stats/order_statistics.h"
#include "core/vo/reprojection_error.h"

namespace trisense::core {

namespace {

// Ideal (undistorted) pixel of a normalised point.
cv::Point2d Ideal(const CameraModel& c, const Eigen::Vector2d& n) {
  return {c.fx * n.x() + c.cx, c.fy * n.y() + c.cy};
}

cv::Matx33d K(const CameraModel& c) { return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1}; }

// ORB-SLAM's scores: the sum over matches of (threshold - error^2) for every
// transfer error below its chi-square threshold, in pixels (sigma 1).
double ScoreHomography(const cv::Matx33d& h, const std::vector<cv::Point2d>& p1,
                       const std::vector<cv::Point2d>& p2, std::vector<char>* inlier) {
  const cv::Matx33d hinv = h.inv();
  double score = 0.0;
  inlier->assign(p1.size(), 0);
  for (size_t i = 0; i < p1.size(); ++i) {
    const cv::Vec3d a = h * cv::Vec3d(p1[i].x, p1[i].y, 1.0);
    const cv::Vec3d b = hinv * cv::Vec3d(p2[i].x, p2[i].y, 1.0);
    const double e1 = std::pow(a[0] / a[2] - p2[i].x, 2) + std::pow(a[1] / a[2] - p2[i].y, 2);
    const double e2 = std::pow(b[0] / b[2] - p1[i].x, 2) + std::pow(b[1] / b[2] - p1[i].y, 2);
    if (e1 < kChi2Of2Dof95 && e2 < kChi2Of2Dof95) {
      score += 2.0 * kChi2Of2Dof95 - e1 - e2;
      (*inlier)[i] = 1;
    }
  }
  return score;
}

double ScoreFundamental(const cv::Matx33d& f, const std::vector<cv::Point2d>& p1,
                        const std::vector<cv::Point2d>& p2, std::vector<char>* inlier) {
  constexpr double kChi2Of1Dof95 = 3.841;
  double score = 0.0;
  inlier->assign(p1.size(), 0);
  for (size_t i = 0; i < p1.size(); ++i) {
    const cv::Vec3d x1(p1[i].x, p1[i].y, 1.0), x2(p2[i].x, p2[i].y, 1.0);
    const cv::Vec3d l2 = f * x1;      // epipolar line in image 2
    const cv::Vec3d l1 = f.t() * x2;  // in image 1
    const double d2 = std::pow(l2.dot(x2), 2) / (l2[0] * l2[0] + l2[1] * l2[1]);
    const double d1 = std::pow(l1.dot(x1), 2) / (l1[0] * l1[0] + l1[1] * l1[1]);
    if (d1 < kChi2Of1Dof95 && d2 < kChi2Of1Dof95) {
      score += 2.0 * kChi2Of2Dof95 - d1 - d2;  // scored like H, so the two compare
      (*inlier)[i] = 1;
    }
  }
  return score;
}

struct Candidate {
  Rigid3d cam2_from_cam1;
  std::vector<int> good;  // indices into the matches
  std::vector<Eigen::Vector3d> points;
  double median_parallax_deg = 0.0;
  double facing_cos = 0.0;  // homography: |cos| of its plane's normal to the first optical axis
};

// Triangulates the inlier matches for one motion; keeps the points in front
// of both cameras that reproject within the chi-square threshold.
Candidate Check(const Rigid3d& cam2_from_cam1, const std::vector<std::pair<int, int>>& matches,
                const std::vector<char>& inlier, const Features& a, const Features& b,
                const CameraModel& c) {
  Candidate out;
  out.cam2_from_cam1 = cam2_from_cam1;
  std::vector<double> parallax;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (!inlier[i]) continue;
    const Eigen::Vector2d& n1 = a.normalized[matches[i].first];
    const Eigen::Vector2d& n2 = b.normalized[matches[i].second];
    const std::vector<ViewRay> views = {{Rigid3d(), n1}, {cam2_from_cam1, n2}};
    const std::optional<Eigen::Vector3d> x = TriangulateDlt(views);
    if (!x) continue;
    const Eigen::Vector3d x2 = cam2_from_cam1 * *x;
    if (x->z() <= 0 || x2.z() <= 0) continue;
    const double e1 = std::pow(c.fx * (n1.x() - x->x() / x->z()), 2) +
                      std::pow(c.fy * (n1.y() - x->y() / x->z()), 2);
    const double e2 = std::pow(c.fx * (n2.x() - x2.x() / x2.z()), 2) +
                      std::pow(c.fy * (n2.y() - x2.y() / x2.z()), 2);
    if (e1 > 4.0 * kChi2Of2Dof95 || e2 > 4.0 * kChi2Of2Dof95) continue;
    out.good.push_back(static_cast<int>(i));
    out.points.push_back(*x);
    parallax.push_back(MaxParallaxRad(views, *x) * 180.0 / M_PI);
  }
  if (!parallax.empty()) {
    out.median_parallax_deg = Median(parallax);
  }
  return out;
}

Rigid3d FromCv(const cv::Mat& r, const cv::Mat& t) {
  Eigen::Matrix3d er;
  Eigen::Vector3d et;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) er(i, j) = r.at<double>(i, j);
    et(i) = t.at<double>(i);
  }
  return Rigid3d(er, et.normalized());
}

}  // namespace

std::vector<std::pair<int, int>> MatchForInitialization(const Features& a, const Features& b,
                                                        double pixel_scale,
                                                        const TwoViewOptions& o) {
  std::vector<int> best_of_b(b.size(), -1);
  std::vector<int> dist_of_b(b.size(), 256);
  const double radius = o.search_radius_px * pixel_scale;
  for (size_t i = 0; i < a.size(); ++i) {
    const cv::KeyPoint& kp = a.keypoints[i];
    NearestTwo nearest;
    b.ForEachInRadius({kp.pt.x, kp.pt.y}, radius, kp.octave - 1, kp.octave + 1, [&](int j) {
      nearest.Offer(DescriptorDistance(a.Descriptor(i), b.Descriptor(j)), j);
    });
    if (!nearest.Accept(o.max_descriptor_distance, o.ratio)) continue;
    if (nearest.best < dist_of_b[nearest.index]) {
      dist_of_b[nearest.index] = nearest.best;
      best_of_b[nearest.index] = static_cast<int>(i);
    }
  }
  std::vector<std::pair<int, int>> matches;
  for (size_t j = 0; j < b.size(); ++j) {
    if (best_of_b[j] >= 0) matches.push_back({best_of_b[j], static_cast<int>(j)});
  }
  return matches;
}

namespace {

// The motions a homography decomposes into, each checked by triangulation,
// with how squarely its plane faces the first camera.
std::vector<Candidate> HomographyMotions(const cv::Mat& hmat,
                                         const std::vector<std::pair<int, int>>& matches,
                                         const std::vector<char>& inlier, const Features& first,
                                         const Features& second, const CameraModel& camera) {
  std::vector<Candidate> candidates;
  std::vector<cv::Mat> rs, ts, ns;
  cv::decomposeHomographyMat(hmat, cv::Mat(K(camera)), rs, ts, ns);
  for (size_t k = 0; k < rs.size(); ++k) {
    if (cv::norm(ts[k]) < 1e-9) continue;
    candidates.push_back(Check(FromCv(rs[k], ts[k]), matches, inlier, first, second, camera));
    candidates.back().facing_cos = std::abs(ns[k].at<double>(2)) / std::max(1e-12, cv::norm(ns[k]));
  }
  return candidates;
}

// The four motions of the fundamental matrix's essential matrix, each
// checked by triangulation.
std::vector<Candidate> EssentialMotions(const cv::Matx33d& f,
                                        const std::vector<std::pair<int, int>>& matches,
                                        const std::vector<char>& inlier, const Features& first,
                                        const Features& second, const CameraModel& camera) {
  std::vector<Candidate> candidates;
  const cv::Matx33d e = K(camera).t() * f * K(camera);
  cv::Mat r1, r2, t;
  cv::decomposeEssentialMat(cv::Mat(e), r1, r2, t);
  for (const cv::Mat& r : {r1, r2}) {
    for (double sign : {1.0, -1.0})
      candidates.push_back(Check(FromCv(r, sign * t), matches, inlier, first, second, camera));
  }
  return candidates;
}

}  // namespace

TwoViewResult InitializeTwoView(const Features& first, const Features& second,
                                const CameraModel& camera, const TwoViewOptions& o) {
  TwoViewResult result;
  const std::vector<std::pair<int, int>> matches =
      MatchForInitialization(first, second, std::max(1.0, camera.PixelScale()), o);
  if (static_cast<int>(matches.size()) < o.min_matches) {
    result.reason = "too few matches (" + std::to_string(matches.size()) + ")";
    result.out_of_reach = true;
    return result;
  }
  std::vector<cv::Point2d> p1, p2;
  for (const auto& [i, j] : matches) {
    p1.push_back(Ideal(camera, first.normalized[i]));
    p2.push_back(Ideal(camera, second.normalized[j]));
  }
  const double px = std::max(1.0, camera.PixelScale());
  cv::Mat hmat = cv::findHomography(p1, p2, cv::RANSAC, o.homography_ransac_px * px, cv::noArray(),
                                    o.homography_ransac_iterations, o.ransac_confidence);
  cv::Mat fmat = cv::findFundamentalMat(p1, p2, cv::FM_RANSAC, o.fundamental_ransac_px * px,
                                        o.ransac_confidence);
  if (hmat.empty() || fmat.empty() || fmat.rows != 3) {
    result.reason = "no model fits the matches";
    return result;
  }
  const cv::Matx33d h(hmat), f(fmat.rowRange(0, 3));
  std::vector<char> h_inlier, f_inlier;
  const double sh = ScoreHomography(h, p1, p2, &h_inlier);
  const double sf = ScoreFundamental(f, p1, p2, &f_inlier);
  result.score_ratio = sh / std::max(1e-9, sh + sf);
  result.homography = result.score_ratio > o.homography_ratio;

  std::vector<Candidate> candidates =
      result.homography ? HomographyMotions(hmat, matches, h_inlier, first, second, camera)
                        : EssentialMotions(f, matches, f_inlier, first, second, camera);
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.good.size() > b.good.size(); });
  // A plane's two motions often tie (a camera looking straight down while it
  // moves along the plane fits a plane ahead of it moving forward nearly as
  // well): the plane that faces the camera wins when only one of them does.
  const double facing = std::cos(o.facing_plane_deg * M_PI / 180.0);
  if (result.homography && o.facing_plane_deg > 0.0 && candidates.size() > 1 &&
      candidates[1].facing_cos >= facing && candidates[0].facing_cos < facing)
    std::swap(candidates[0], candidates[1]);
  const bool faces = result.homography && o.facing_plane_deg > 0.0 && candidates.size() > 1 &&
                     candidates[0].facing_cos >= facing && candidates[1].facing_cos < facing;
  if (candidates.empty() || static_cast<int>(candidates[0].good.size()) < o.min_points) {
    result.reason = "too few points triangulate (" +
                    std::to_string(candidates.empty() ? 0 : candidates[0].good.size()) + ")";
    return result;
  }
  if (!faces && candidates.size() > 1 &&
      candidates[1].good.size() > 0.75 * candidates[0].good.size()) {
    result.reason = "ambiguous motion (" + std::to_string(candidates[0].good.size()) + " vs " +
                    std::to_string(candidates[1].good.size()) + " points)";
    return result;
  }
  if (candidates[0].median_parallax_deg < o.min_parallax_deg) {
    result.reason = "parallax too small";
    return result;
  }
  const Candidate& best = candidates[0];
  result.ok = true;
  result.cam2_from_cam1 = best.cam2_from_cam1;
  result.points = best.points;
  for (int i : best.good) result.matches.push_back(matches[i]);
  result.median_parallax_deg = best.median_parallax_deg;
  return result;
}

}  // namespace trisense::core
