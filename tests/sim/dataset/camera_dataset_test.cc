// The simulated camera dataset checked through its files, as a user would:
// calib.yaml, frames.csv, the PNGs, truth/camera_poses.tum and landmarks.yaml.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/camera_dataset.h"
#include "core/io/file_util.h"
#include "core/io/tum.h"
#include "sim/camera/renderer.h"
#include "sim/dataset/simulate.h"
#include "sim/world/world.h"
#include "tests/sim/dataset/simulated.h"

namespace trisense::sim {
namespace {

namespace fs = std::filesystem;

struct Dataset {
  core::CameraModel camera;
  std::vector<core::FrameRecord> frames;
  std::vector<core::StampedPose> poses;
  std::vector<std::array<Eigen::Vector3d, 4>> plates;
};

Dataset Read(const fs::path& out) {
  Dataset d;
  d.camera = core::ReadCalib(out / "dataset/camera/calib.yaml").value();
  d.frames = core::ReadFrames(out / "dataset/camera/frames.csv").value();
  d.poses = core::ReadTum(out / "truth/camera_poses.tum").value();
  const YAML::Node root = YAML::LoadFile((out / "truth/landmarks.yaml").string());
  for (const YAML::Node& p : root["plates"]) {
    std::array<Eigen::Vector3d, 4> corners;
    for (int i = 0; i < 4; ++i) {
      corners[i] = {p["corners"][i][0].as<double>(), p["corners"][i][1].as<double>(),
                    p["corners"][i][2].as<double>()};
    }
    d.plates.push_back(corners);
  }
  return d;
}

// The idealised world: exact timestamps, every frame.
TEST(CameraDataset, FilesAgreeWithEachOther) {
  const fs::path out = SimulateOnce("straight_line", "straight_ideal", 2, {}, true);
  const Dataset d = Read(out);
  ASSERT_EQ(d.frames.size(), d.poses.size());
  ASSERT_GT(d.frames.size(), 20u);
  for (size_t k = 0; k < d.frames.size(); ++k) {
    EXPECT_EQ(d.frames[k].t_s, d.poses[k].t_s);
    EXPECT_TRUE(fs::exists(out / "dataset/camera" / d.frames[k].file)) << d.frames[k].file;
  }
  EXPECT_NEAR(d.frames[1].t_s - d.frames[0].t_s, 1.0 / d.camera.fps, 1e-12);
  EXPECT_FALSE(fs::exists(out / "dataset.partial"));
}

// Bilinear sample of a per-pixel field.
double Sample(const std::vector<float>& field, int width, const Eigen::Vector2d& p) {
  const int x = static_cast<int>(std::floor(p.x()));
  const int y = static_cast<int>(std::floor(p.y()));
  const double ax = p.x() - x, ay = p.y() - y;
  const auto at = [&](int u, int v) {
    return static_cast<double>(field[static_cast<size_t>(v) * width + u]);
  };
  return (1 - ay) * ((1 - ax) * at(x, y) + ax * at(x + 1, y)) +
         ay * ((1 - ax) * at(x, y + 1) + ax * at(x + 1, y + 1));
}

// Points of the plate's side that leaves `corner` towards `along`, where the
// plate-top coverage crosses one half, searched within 3 px of the side along
// its normal (which points into the plate, towards `inward`).
std::vector<Eigen::Vector2d> SidePoints(const std::vector<float>& coverage, int width,
                                        const Eigen::Vector2d& corner, const Eigen::Vector2d& along,
                                        const Eigen::Vector2d& inward) {
  const Eigen::Vector2d d = (along - corner).normalized();
  Eigen::Vector2d n(-d.y(), d.x());
  if (n.dot(inward - corner) < 0) n = -n;
  std::vector<Eigen::Vector2d> points;
  for (double t = 4.0; t <= std::min(40.0, (along - corner).norm() - 4.0); t += 1.0) {
    const Eigen::Vector2d base = corner + t * d;
    for (double s = -3.0; s < 3.0; s += 0.25) {
      const double a = Sample(coverage, width, base + s * n);
      const double b = Sample(coverage, width, base + (s + 0.25) * n);
      if (a < 0.5 && b >= 0.5) {
        points.push_back(base + (s + 0.25 * (0.5 - a) / (b - a)) * n);
        break;
      }
    }
  }
  return points;
}

// Least-squares line through points: (point, unit direction).
std::pair<Eigen::Vector2d, Eigen::Vector2d> FitLine(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  return {mean, eig.eigenvectors().col(1)};
}

// The true corners, projected with the true pose and calib.yaml (both read
// from the dataset), fall on the rendered plate's corners. The rendered corner
// is measured from the ray caster's plate-top coverage at 8 x 8 samples per
// pixel: lines through the half-coverage points of the plate's two sides,
// intersected. The PNG itself is then checked on both sides of each corner.
// The idealised world: calib.yaml is the rendering camera, no blur or shadow.
TEST(CameraDataset, ProjectedPlateCornersFallOnTheRenderedCorners) {
  const fs::path out = SimulateOnce("straight_line", "straight_ideal", 2, {}, true);
  const Dataset d = Read(out);
  const Scenario scenario = Idealised(
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml", {}).value());
  const World world(scenario);
  const CameraRenderer fine(world, d.camera, 8);
  int checked = 0;
  double worst = 0.0;
  for (size_t k = 0; k < d.frames.size(); k += 2) {
    const core::Rigid3d cam_from_deck = d.poses[k].world_from_sensor.Inverse();
    const std::vector<float> coverage = fine.PlateTopCoverage(d.poses[k].world_from_sensor);
    const cv::Mat bgr = cv::imread((out / "dataset/camera" / d.frames[k].file).string());
    ASSERT_FALSE(bgr.empty());
    for (const auto& plate : d.plates) {
      for (int c = 0; c < 4; ++c) {
        std::optional<Eigen::Vector2d> px[3];
        for (int i = 0; i < 3; ++i)
          px[i] = d.camera.Project(cam_from_deck * plate[(c + 3 + i) % 4]);
        if (!px[0] || !px[1] || !px[2]) continue;
        // px[1] is the corner, px[0] and px[2] its neighbours around the plate.
        if (!d.camera.InImage(*px[1], 10.0) || !d.camera.InImage(*px[0], 5.0) ||
            !d.camera.InImage(*px[2], 5.0))
          continue;
        const std::vector<Eigen::Vector2d> a =
            SidePoints(coverage, d.camera.width, *px[1], *px[0], *px[2]);
        const std::vector<Eigen::Vector2d> b =
            SidePoints(coverage, d.camera.width, *px[1], *px[2], *px[0]);
        ASSERT_GE(a.size(), 20u) << "frame " << k << ": side of the plate not found";
        ASSERT_GE(b.size(), 20u) << "frame " << k << ": side of the plate not found";
        const auto [pa, da] = FitLine(a);
        const auto [pb, db] = FitLine(b);
        Eigen::Matrix2d m;
        m << da, -db;
        const Eigen::Vector2d found = pa + m.colPivHouseholderQr().solve(pb - pa).x() * da;
        const double err = (found - *px[1]).norm();
        worst = std::max(worst, err);
        EXPECT_LT(err, 0.25) << "frame " << k << " corner at " << px[1]->transpose();
        // In the PNG: dark plate (green < 40) 4 px inside the corner, concrete
        // (green > 50) 4 px outside.
        const Eigen::Vector2d diagonal =
            ((*px[0] - *px[1]).normalized() + (*px[2] - *px[1]).normalized()).normalized();
        const Eigen::Vector2d in = *px[1] + 4.0 * diagonal, outside = *px[1] - 4.0 * diagonal;
        EXPECT_LT(bgr.at<cv::Vec3b>(static_cast<int>(std::lround(in.y())),
                                    static_cast<int>(std::lround(in.x())))[1],
                  40);
        EXPECT_GT(bgr.at<cv::Vec3b>(static_cast<int>(std::lround(outside.y())),
                                    static_cast<int>(std::lround(outside.x())))[1],
                  50);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10) << "too few corners in view to test";
  std::cout << "checked " << checked << " corners, worst error " << worst << " px\n";
}

// The deck's texture: OpenCV's ORB with default settings (at most 500) finds
// at least 350 keypoints on every frame of the idealised world without a
// plate in view (the texture has road photographs' 60 FAST corners a 10^4 px
// at threshold 20, DESIGN.md section 8, so ORB fills 400-430 of its 500),
// with keypoints in every cell of a 4 x 4 grid. (A plate's checker is far
// stronger than the concrete: with one in view ORB's 500 go to it, which is
// why the VO's extractor balances its keypoints over a grid.) (The field-like world has smooth
// repair patches and the cart's shadow, where a cell may rightly have none.)
// ORB keeps its 500 best over the whole image and shuns the borders (31 px
// and more on coarse levels), so corner cells hold about 20 on average and
// the centre cells about 50.
void ExpectOrbEverywhere(const fs::path& out) {
  const Dataset d = Read(out);
  cv::Ptr<cv::ORB> orb = cv::ORB::create();
  int min_count = 1 << 30;
  int min_cell = 1 << 30;
  int plate_free = 0;
  for (const core::FrameRecord& f : d.frames) {
    const cv::Mat bgr = cv::imread((out / "dataset/camera" / f.file).string(), cv::IMREAD_COLOR);
    ASSERT_EQ(bgr.cols, 640);
    ASSERT_EQ(bgr.rows, 480);
    // The plates' red (the other paint is never without it): none in view.
    std::vector<cv::Mat> ch;
    cv::split(bgr, ch);
    const cv::Mat red = ch[2] - cv::max(ch[0], ch[1]);
    if (cv::countNonZero(red > 80) > 0) continue;
    ++plate_free;
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    std::vector<cv::KeyPoint> kps;
    orb->detect(gray, kps);
    int cells[4][4] = {};
    for (const cv::KeyPoint& kp : kps)
      ++cells[static_cast<int>(kp.pt.y * 4 / gray.rows)][static_cast<int>(kp.pt.x * 4 / gray.cols)];
    int cell_min = 1 << 30;
    for (auto& row : cells)
      for (int c : row) cell_min = std::min(cell_min, c);
    EXPECT_GE(static_cast<int>(kps.size()), 350) << f.file;
    EXPECT_GE(cell_min, 1) << f.file << ": a grid cell without keypoints " << [&] {
      std::string c;
      for (auto& row : cells)
        for (int n : row) c += std::to_string(n) + " ";
      return c;
    }();
    min_count = std::min(min_count, static_cast<int>(kps.size()));
    min_cell = std::min(min_cell, cell_min);
  }
  EXPECT_GE(plate_free, 5) << "too few plate-free frames to test";
  std::cout << plate_free << " of " << d.frames.size()
            << " frames without a plate: fewest keypoints " << min_count << ", fewest in a cell "
            << min_cell << "\n";
}

TEST(CameraDataset, OrbFindsKeypointsEverywhereOnStraightLine) {
  ExpectOrbEverywhere(SimulateOnce("straight_line", "straight_ideal", 2, {}, true));
}

TEST(CameraDataset, OrbFindsKeypointsEverywhereOnPaperBridge) {
  ExpectOrbEverywhere(SimulateOnce("paper_bridge", "paper_ideal", 0, {}, true));
}

TEST(CameraDataset, SameSeedGivesIdenticalPngsForAnyThreadCount) {
  const fs::path two = SimulateOnce("straight_line", "straight", 2);
  const fs::path one = SimulateOnce("straight_line", "straight_1thread", 1);
  const Dataset d = Read(two);
  for (const core::FrameRecord& f : d.frames) {
    EXPECT_EQ(*core::ReadTextFile(two / "dataset/camera" / f.file),
              *core::ReadTextFile(one / "dataset/camera" / f.file))
        << f.file;
  }
}

}  // namespace
}  // namespace trisense::sim
