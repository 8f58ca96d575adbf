#include "sim/camera/renderer.h"

#include <gtest/gtest.h>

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
