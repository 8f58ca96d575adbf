#include "sim/camera/renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/io/image.h"
#include "sim/dataset/simulate.h"
#include "sim/trajectory/cart_motion.h"

namespace trisense::sim {
namespace {

Scenario Straight() {
  core::Expected<Scenario> s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml",
                   {{"camera.width_px", "320"}, {"camera.height_px", "240"}});
  return s.value();
}

TEST(CameraRenderer, BytesDoNotDependOnTheThreadCount) {
  const Scenario s = Straight();
  const World world(s);
  const CartMotion motion(s);
  const CameraRenderer renderer(world, ScenarioCamera(s), s.camera.supersampling);
  const core::Rigid3d pose = motion.DeckFromCamera(motion.TimeAtPathLength(0.9));
  const std::vector<std::uint8_t> one = core::EncodePng(renderer.Render(pose, 2.0, 42, 1));
  for (int threads : {2, 3, 8}) {
    EXPECT_EQ(core::EncodePng(renderer.Render(pose, 2.0, 42, threads)), one)
        << threads << " threads";
  }
  // A different noise key changes the image: the noise is really there.
  EXPECT_NE(core::EncodePng(renderer.Render(pose, 2.0, 43, 1)), one);
}

TEST(CameraRenderer, PixelsOverPlateCellsHaveTheCellColours) {
  const Scenario s = Straight();
  const World world(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const CameraRenderer renderer(world, camera, 2);
  // Look straight down at the first plate's corner cell, 2 cm from its corner
  // (clear of the cell's central dot, which spans 3.5 to 6.5 cm).
  const Plate& plate = world.plates()[0];
  const Eigen::Vector2d near_corner_uv(-0.5 * plate.length_m + 0.02, -0.5 * plate.width_m + 0.02);
  const Eigen::Vector2d xy =
      plate.center_m + Eigen::Vector2d(near_corner_uv.x(), near_corner_uv.y());
  Eigen::Matrix3d down;
  down << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const core::Rigid3d deck_from_cam(down, Eigen::Vector3d(xy.x(), xy.y(), 1.0));
  const core::ImageRgb8 img = renderer.Render(deck_from_cam, 0.0, 1, 1);
  const std::uint8_t* centre = img.Pixel(camera.width / 2, camera.height / 2);
  // Cell (0, 0) is the first catalogue colour (black); its neighbour along u is red.
  const auto& colours = world.catalogue().top_colors_rgb;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(centre[c], colours[0][c], 3) << "channel " << c;
  const Eigen::Vector3d neighbour_in_cam =
      deck_from_cam.Inverse() * Eigen::Vector3d(xy.x() + 0.1, xy.y(), plate.thickness_m);
  const Eigen::Vector2d px = *camera.Project(neighbour_in_cam);
  const std::uint8_t* red =
      img.Pixel(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(red[c], colours[1][c], 3) << "channel " << c;
  // The centre of the corner cell carries a dot of the other colour.
  const Eigen::Vector3d dot_in_cam =
      deck_from_cam.Inverse() * Eigen::Vector3d(xy.x() + 0.03, xy.y() + 0.03, plate.thickness_m);
  const Eigen::Vector2d dot_px = *camera.Project(dot_in_cam);
  const std::uint8_t* dot = img.Pixel(static_cast<int>(std::lround(dot_px.x())),
                                      static_cast<int>(std::lround(dot_px.y())));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(dot[c], colours[1][c], 3) << "channel " << c;
}

// The linear radiance an 8-bit sRGB value stands for.
double Linear(std::uint8_t v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Mean linear radiance of the green channel over a block of pixels.
double BlockRadiance(const core::ImageRgb8& img, int u0, int v0, int size) {
  double sum = 0.0;
  for (int v = v0; v < v0 + size; ++v)
    for (int u = u0; u < u0 + size; ++u) sum += Linear(img.Pixel(u, v)[1]);
  return sum / (size * size);
}

// camera.vignetting and camera.gain_jitter act on the radiance before the
// sensor's response: a corner loses the vignetting's share, a frame's gain
// scales every pixel.
TEST(CameraRenderer, VignettingDarkensTheCornersAndGainScalesTheFrame) {
  const Scenario s = Straight();
  const World world(s);
  const CartMotion motion(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const core::Rigid3d pose = motion.DeckFromCamera(motion.TimeAtPathLength(0.4));
  const core::ImageRgb8 plain = CameraRenderer(world, camera, 2).Render(pose, 0.0, 1, 1);
  const core::ImageRgb8 vignetted = CameraRenderer(world, camera, 2, 0.3).Render(pose, 0.0, 1, 1);
  const int b = 6;
  const double centre = BlockRadiance(vignetted, camera.width / 2 - b / 2, camera.height / 2 - b / 2, b) /
                        BlockRadiance(plain, camera.width / 2 - b / 2, camera.height / 2 - b / 2, b);
  const double corner = BlockRadiance(vignetted, 0, 0, b) / BlockRadiance(plain, 0, 0, b);
  EXPECT_NEAR(centre, 1.0, 0.02);
  // The block's centre is 3.5 px inside the corner: r / r_corner about 0.985.
  EXPECT_NEAR(corner, 1.0 - 0.3 * 0.985 * 0.985, 0.03);
  const CameraRenderer renderer(world, camera, 2);
  const core::ImageRgb8 brighter = renderer.Render(pose, 0.0, 1, 1, 1.2);
  EXPECT_NEAR(BlockRadiance(brighter, 100, 80, 40) / BlockRadiance(plain, 100, 80, 40), 1.2, 0.02);
}

// What calibration gives the core differs from the rendering camera by the
// drawn error (camera.calib_error_px, camera.calib_error_k1), and a frame's
// gain by camera.gain_jitter: each with the asked spread over seeds.
TEST(CameraRenderer, CalibrationErrorAndGainJitterHaveTheirSpread) {
  const Scenario base = Straight();
  const core::CameraModel truth = ScenarioCamera(base);
  const core::CameraModel exact = CalibratedCamera(base);
  EXPECT_EQ(exact.fx, truth.fx);
  EXPECT_EQ(exact.cx, truth.cx);
  EXPECT_EQ(exact.k1, truth.k1);
  EXPECT_EQ(FrameGain(base, 3), 1.0);
  double fx = 0, cy = 0, k1 = 0, gain = 0;
  const int n = 400;
  for (int seed = 1; seed <= n; ++seed) {
    Scenario s = base;
    s.seed = seed;
    s.camera.calib_error_px = 0.3;
    s.camera.calib_error_k1 = 0.01;
    s.camera.gain_jitter = 0.05;
    const core::CameraModel c = CalibratedCamera(s);
    fx += std::pow(c.fx - truth.fx, 2);
    cy += std::pow(c.cy - truth.cy, 2);
    k1 += std::pow(c.k1 - truth.k1, 2);
    gain += std::pow(FrameGain(s, static_cast<size_t>(seed)) - 1.0, 2);
  }
  EXPECT_NEAR(std::sqrt(fx / n), 0.3, 0.03);
  EXPECT_NEAR(std::sqrt(cy / n), 0.3, 0.03);
  EXPECT_NEAR(std::sqrt(k1 / n), 0.01, 0.001);
  EXPECT_NEAR(std::sqrt(gain / n), 0.05, 0.005);
}

TEST(CameraRenderer, TraceOnlyHitsEveryRayLookingAtTheDeck) {
  const Scenario s = Straight();
  const World world(s);
  const CartMotion motion(s);
  const CameraRenderer renderer(world, ScenarioCamera(s), 2);
  const size_t rays = static_cast<size_t>(s.camera.width_px) * s.camera.height_px * 4;
  EXPECT_EQ(renderer.TraceOnly(motion.DeckFromCamera(1.0), 2), rays);
}

}  // namespace
}  // namespace trisense::sim
