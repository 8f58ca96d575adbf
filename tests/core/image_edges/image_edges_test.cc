// The plates' tops found in rendered frames of straight_line in the
// idealised world (calib.yaml is the rendering camera, so the truth projects
// exactly), against the truth: every detected corner within 1 px of the true corner projected with
// the true pose, and none pulled inside the plate on average; every colour change on a side at a
// checker cell boundary; and from all frames with the true poses, each plate corner triangulated
// within 2 mm and each edge line within 2 mm of the true edge's ends.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/image_edges/plate_detector.h"
#include "core/image_edges/plate_edges.h"
#include "core/io/camera_dataset.h"
#include "core/io/rig.h"
#include "core/io/tum.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::core {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

struct Survey {
  CameraModel camera;
  Rig rig;
  std::vector<FrameRecord> frames;
  std::vector<Rigid3d> cam_from_deck;
  std::vector<std::array<Vector3d, 4>> plates;
  std::vector<std::vector<PlateSighting>> sightings;
  std::vector<std::vector<PlateSighting>> outlines;  // refine_edges false: the masks' outlines
};

const Survey& Straight() {
  static const Survey run = [] {
    const fs::path out = sim::SimulateOnce("straight_line", "edges_straight", 0, {}, true);
    Survey r;
    r.camera = ReadCalib(out / "dataset/camera/calib.yaml").value();
    r.rig = ReadRig(out / "dataset/rig.yaml").value();
    r.frames = ReadFrames(out / "dataset/camera/frames.csv").value();
    const std::vector<StampedPose> poses = ReadTum(out / "truth/camera_poses.tum").value();
    for (const StampedPose& p : poses) r.cam_from_deck.push_back(p.world_from_sensor.Inverse());
    for (const YAML::Node& p : YAML::LoadFile((out / "truth/landmarks.yaml").string())["plates"]) {
      std::array<Vector3d, 4> c;
      for (int i = 0; i < 4; ++i)
        c[i] = {p["corners"][i][0].as<double>(), p["corners"][i][1].as<double>(),
                p["corners"][i][2].as<double>()};
      r.plates.push_back(c);
    }
    for (const FrameRecord& f : r.frames) {
      const cv::Mat bgr = cv::imread((out / "dataset/camera" / f.file).string(), cv::IMREAD_COLOR);
      r.sightings.push_back(DetectPlates(bgr, r.camera, r.rig.landmarks));
      PlateDetectorOptions outline;
      outline.refine_edges = false;
      r.outlines.push_back(DetectPlates(bgr, r.camera, r.rig.landmarks, outline));
    }
    return r;
  }();
  return run;
}

// Undistorted normalised coordinates of a deck point in frame k.
Eigen::Vector2d Normalized(const Survey& r, size_t k, const Vector3d& x) {
  const Vector3d c = r.cam_from_deck[k] * x;
  return c.head<2>() / c.z();
}

TEST(DetectPlates, CornersFallOnTheTrueCorners) {
  const Survey& r = Straight();
  int checked = 0, frames_with_plates = 0;
  double worst = 0.0;
  for (size_t k = 0; k < r.frames.size(); ++k) {
    frames_with_plates += !r.sightings[k].empty();
    for (const PlateSighting& s : r.sightings[k]) {
      for (size_t c = 0; c < s.corners.size(); ++c) {
        if (!s.corner_valid[c]) continue;
        double best = 1e9;
        for (const auto& plate : r.plates) {
          for (const Vector3d& corner : plate)
            best = std::min(best, r.camera.fx * (Normalized(r, k, corner) - s.corners[c]).norm());
        }
        EXPECT_LT(best, 1.0) << "frame " << k << " corner " << c;
        worst = std::max(worst, best);
        ++checked;
      }
    }
  }
  std::printf("%d corners in %d frames, worst %.3f px from the truth\n", checked,
              frames_with_plates, worst);
  EXPECT_GT(checked, 40);
}

// The mean offset of the detected corners from the true ones, along the
// plate's diagonal (outward positive), in pixels.
double MeanOutwardOffsetPx(const Survey& r, const std::vector<std::vector<PlateSighting>>& seen,
                           int* corners) {
  double sum = 0.0;
  *corners = 0;
  for (size_t k = 0; k < r.frames.size(); ++k) {
    for (const PlateSighting& s : seen[k]) {
      for (size_t c = 0; c < s.corners.size(); ++c) {
        if (!s.corner_valid[c]) continue;
        double best = 1e9, offset = 0.0;
        for (const auto& plate : r.plates) {
          const Vector3d centre = 0.25 * (plate[0] + plate[1] + plate[2] + plate[3]);
          for (const Vector3d& corner : plate) {
            const Eigen::Vector2d truth = r.camera.fx * Normalized(r, k, corner);
            const Eigen::Vector2d out = truth - r.camera.fx * Normalized(r, k, centre);
            const Eigen::Vector2d error = r.camera.fx * s.corners[c] - truth;
            if (error.norm() < best) {
              best = error.norm();
              offset = error.dot(out.normalized());
            }
          }
        }
        sum += offset;
        ++*corners;
      }
    }
  }
  return sum / std::max(1, *corners);
}

// In sRGB numbers a pixel the plate half covers is brighter than half-way
// (the dark share weighs less), so the paint masks' outline lies inside the
// plate; each side found half-way in linear light does not.
TEST(DetectPlates, SidesFoundInLinearLightSitOnTheEdgeNotInsideIt) {
  const Survey& r = Straight();
  int refined = 0, outlined = 0;
  const double refined_px = MeanOutwardOffsetPx(r, r.sightings, &refined);
  const double outlined_px = MeanOutwardOffsetPx(r, r.outlines, &outlined);
  std::printf("mean corner offset outward: %.3f px refined (%d), %.3f px the masks' outline (%d)\n",
              refined_px, refined, outlined_px, outlined);
  EXPECT_GT(refined, 40);
  EXPECT_GT(outlined, 40);
  EXPECT_LT(std::abs(refined_px), 0.1);
  EXPECT_LT(outlined_px, -0.2);
}

TEST(DetectPlates, ColourChangesSitOnCheckerCellBoundaries) {
  // Each colour change lies within 1 px of a cell boundary on a true side,
  // projected with the true pose.
  const Survey& r = Straight();
  const double cell = r.rig.landmarks.checker_cell_m;
  int checked = 0;
  double worst = 0.0;
  for (size_t k = 0; k < r.frames.size(); ++k) {
    std::vector<Eigen::Vector2d> boundaries;
    for (const auto& plate : r.plates) {
      for (int i = 0; i < 4; ++i) {
        const Vector3d a = plate[i], b = plate[(i + 1) % 4];
        const int cells = static_cast<int>(std::lround((b - a).norm() / cell));
        for (int c = 1; c < cells; ++c)
          boundaries.push_back(Normalized(r, k, a + (b - a) * c / cells));
      }
    }
    for (const PlateSighting& s : r.sightings[k]) {
      for (const std::vector<Eigen::Vector2d>& side : s.junctions) {
        for (const Eigen::Vector2d& x : side) {
          double best = 1e9;
          for (const Eigen::Vector2d& b : boundaries)
            best = std::min(best, r.camera.fx * (x - b).norm());
          EXPECT_LT(best, 1.0) << "frame " << k;
          worst = std::max(worst, best);
          ++checked;
        }
      }
    }
  }
  std::printf("%d colour changes, worst %.3f px from a cell boundary\n", checked, worst);
  EXPECT_GT(checked, 40);
}

// A drawn plate, 3 x 6 cells of 40 px from (200, 80), on speckled grey
// concrete: the catalogue's checker with its dots.
cv::Mat DrawnPlate(const LandmarkCatalogue& catalogue) {
  cv::Mat bgr(480, 640, CV_8UC3);
  std::mt19937 gen(3);
  std::uniform_int_distribution<int> grey(110, 190);
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const auto v = static_cast<std::uint8_t>(grey(gen));
      bgr.at<cv::Vec3b>(y, x) = {v, v, v};
    }
  }
  const auto colour = [&](int i) {
    const auto& c = catalogue.top_colors_rgb[i];
    return cv::Scalar(c[2], c[1], c[0]);
  };
  for (int row = 0; row < 6; ++row) {
    for (int col = 0; col < 3; ++col) {
      const cv::Point at(200 + 40 * col, 80 + 40 * row);
      const int first = (row + col) % 2;
      cv::rectangle(bgr, cv::Rect(at.x, at.y, 40, 40), colour(first), cv::FILLED);
      cv::rectangle(bgr, cv::Rect(at.x + 14, at.y + 14, 12, 12), colour(1 - first), cv::FILLED);
    }
  }
  return bgr;
}

std::vector<Eigen::Vector2d> ValidCorners(const std::vector<PlateSighting>& sightings,
                                          const CameraModel& camera) {
  std::vector<Eigen::Vector2d> out;
  for (const PlateSighting& s : sightings) {
    for (size_t c = 0; c < s.corners.size(); ++c) {
      if (s.corner_valid[c])
        out.push_back(
            {camera.fx * s.corners[c].x() + camera.cx, camera.fy * s.corners[c].y() + camera.cy});
    }
  }
  return out;
}

TEST(DetectPlates, AWornCornerAndAShadowBesideThePlateLeaveItsFourCorners) {
  // The field-like failures: a corner whose paint is gone (the outline's
  // polygon cuts it off) and the cart's mast shadow touching a side (dark,
  // so within reach of the red it passes for the plate's black). Both
  // plates, clean and spoilt, give the same four corners.
  const CameraModel camera;
  const LandmarkCatalogue catalogue;
  const cv::Mat clean = DrawnPlate(catalogue);
  cv::Mat spoilt = clean.clone();
  cv::circle(spoilt, {319, 319}, 9, cv::Scalar(150, 150, 150), cv::FILLED);
  cv::line(spoilt, {320, 200}, {639, 330}, cv::Scalar(30, 30, 30), 16);
  const std::vector<Eigen::Vector2d> want =
      ValidCorners(DetectPlates(clean, camera, catalogue), camera);
  const std::vector<Eigen::Vector2d> got =
      ValidCorners(DetectPlates(spoilt, camera, catalogue), camera);
  ASSERT_EQ(want.size(), 4u);
  ASSERT_EQ(got.size(), 4u);
  for (const Eigen::Vector2d& w : want) {
    EXPECT_NEAR(w.x(), std::round(w.x() * 2) / 2, 0.2) << "clean corner " << w.transpose();
    double best = 1e9;
    for (const Eigen::Vector2d& g : got) best = std::min(best, (g - w).norm());
    EXPECT_LT(best, 1.0) << "corner " << w.transpose();
    std::printf("corner (%.2f, %.2f): spoilt plate's %.3f px from it\n", w.x(), w.y(), best);
  }
}

TEST(PlateEdges, TriangulatedFromTheTruePosesMatchTheTruePlates) {
  const Survey& r = Straight();
  std::vector<Vector3d> deck;
  for (double x = 0.0; x <= 4.0; x += 0.05) {
    for (double y = -1.0; y <= 1.0; y += 0.05) deck.push_back({x, y, 0.0});
  }
  const std::vector<char> has(r.frames.size(), 1);
  PlateMap map = AssociatePlates(r.sightings, r.cam_from_deck, has, deck);
  TriangulatePlates(map, r.cam_from_deck);
  ASSERT_EQ(map.plates.size(), r.plates.size());
  EXPECT_LT((map.deck_normal - Vector3d::UnitZ()).norm(), 1e-3);
  double worst_corner = 0.0, worst_line = 0.0;
  int edges = 0;
  for (const PlateEdges& plate : map.plates) {
    for (int c = 0; c < 4; ++c) {
      if (plate.corner_point[c] < 0 || !map.points[plate.corner_point[c]].valid) continue;
      const Vector3d x = map.points[plate.corner_point[c]].xyz;
      double best = 1e9;
      for (const auto& truth : r.plates) {
        for (const Vector3d& corner : truth) best = std::min(best, (x - corner).norm());
      }
      EXPECT_LT(best, 2e-3) << "plate " << plate.id << " corner " << c;
      worst_corner = std::max(worst_corner, best);
    }
    for (const EdgeLine& e : plate.edges) {
      if (!e.valid) continue;
      // The true edge nearest to the line; the line passes within 2 mm of
      // both its ends, which is what eq. (1) needs of it.
      const auto from_line = [&](const Vector3d& x) {
        return ((x - e.point) - e.direction.dot(x - e.point) * e.direction).norm();
      };
      double best = 1e9;
      for (const auto& truth : r.plates) {
        for (int i = 0; i < 4; ++i)
          best = std::min(best, std::max(from_line(truth[i]), from_line(truth[(i + 1) % 4])));
      }
      EXPECT_LT(best, 2e-3);
      worst_line = std::max(worst_line, best);
      ++edges;
    }
  }
  std::printf(
      "%d edge lines; corners within %.2f mm, lines within %.2f mm of the true edges' ends\n",
      edges, 1e3 * worst_corner, 1e3 * worst_line);
  EXPECT_GE(edges, 6);
}

TEST(PlateEdges, AMapBentAlongTheDeckStillMapsEachPlateOnce) {
  // A monocular map of a long deck bends. Here the straight survey is bent
  // onto a cylinder of radius 6 m along the deck: each frame's pose and the
  // deck points move with the deck under the camera, so every image still
  // fits its pose, but a plane fitted to the whole deck is centimetres off
  // under the plates. Each plate is one plate of the map all the same, and
  // its four corners gather nine in ten of the corners the detector found.
  const Survey& r = Straight();
  constexpr double kRadius = 6.0;
  const auto bend = [&](const Vector3d& p) {
    const double a = p.x() / kRadius;
    return Vector3d((kRadius + p.z()) * std::sin(a), p.y(),
                    (kRadius + p.z()) * std::cos(a) - kRadius);
  };
  // The bend near deck point x: rigid, tangent to it there.
  const auto bend_at = [&](double x) {
    const double a = x / kRadius;
    Eigen::Matrix3d rot;
    rot << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    const Vector3d at(x, 0, 0);
    return Rigid3d(rot, bend(at) - rot * at);
  };
  std::vector<Rigid3d> cam_from_map;
  for (const Rigid3d& p : r.cam_from_deck)
    cam_from_map.push_back(p * bend_at(p.Inverse().translation.x()).Inverse());
  std::vector<Vector3d> deck;
  for (double x = 0.0; x <= 4.0; x += 0.05) {
    for (double y = -1.0; y <= 1.0; y += 0.05) deck.push_back(bend({x, y, 0.0}));
  }
  const std::vector<char> has(r.frames.size(), 1);
  const PlateMap map = AssociatePlates(r.sightings, cam_from_map, has, deck);
  ASSERT_EQ(map.plates.size(), r.plates.size());
  // The corners the detector found, against those the plate map's four
  // corners of each plate gathered.
  int seen = 0, assigned = 0;
  for (const std::vector<PlateSighting>& frame : r.sightings) {
    for (const PlateSighting& s : frame) {
      for (bool valid : s.corner_valid) seen += valid;
    }
  }
  for (const PlateEdges& plate : map.plates) {
    for (int c : plate.corner_point) assigned += static_cast<int>(map.points[c].frames.size());
  }
  std::printf("%d of the %d corner sightings in the plate map's corners\n", assigned, seen);
  EXPECT_GE(assigned, 0.9 * seen);
}

}  // namespace
}  // namespace trisense::core
