#include "sim/camera/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/io/image.h"
#include "sim/camera/cart_shadow.h"
#include "sim/dataset/simulate.h"
#include "sim/trajectory/cart_motion.h"

namespace trisense::sim {
namespace {

// straight_line in the idealised world: each test adds the nuisance it is about.
Scenario Straight() {
  core::Expected<Scenario> s =
      LoadScenario(std::string(TRISENSE_SOURCE_DIR) + "/scenarios/straight_line.yaml",
                   {{"camera.width_px", "320"}, {"camera.height_px", "240"}});
  return Idealised(s.value());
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
  const double centre =
      BlockRadiance(vignetted, camera.width / 2 - b / 2, camera.height / 2 - b / 2, b) /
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

// A camera 1 m above the deck point (x, y), looking straight down with the
// image's up towards +x: image rows run along x.
core::Rigid3d LookingDownAt(double x, double y, double height = 1.0) {
  Eigen::Matrix3d down;
  down << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  return core::Rigid3d(down, Eigen::Vector3d(x, y, height));
}

// Width in pixels of the 10-90 % rise of the mean green radiance over
// columns [u0, u1) along rows [v0, v1).
double RiseWidthPx(const core::ImageRgb8& img, int u0, int u1, int v0, int v1) {
  std::vector<double> profile;
  for (int v = v0; v < v1; ++v) {
    double sum = 0.0;
    for (int u = u0; u < u1; ++u) sum += Linear(img.Pixel(u, v)[1]);
    profile.push_back(sum / (u1 - u0));
  }
  const double a = (profile[0] + profile[1] + profile[2]) / 3.0;
  const size_t n = profile.size();
  const double b = (profile[n - 1] + profile[n - 2] + profile[n - 3]) / 3.0;
  const auto crossing = [&](double level) {
    const double target = a + level * (b - a);
    for (size_t i = 1; i < n; ++i) {
      const double p = (profile[i - 1] - target) * (profile[i] - target);
      if (p <= 0.0 && profile[i] != profile[i - 1])
        return (i - 1) + (target - profile[i - 1]) / (profile[i] - profile[i - 1]);
    }
    return static_cast<double>(n);
  };
  return std::abs(crossing(0.9) - crossing(0.1));
}

// camera.exposure_s: a plate edge across the direction of motion widens by
// the motion during the exposure (its 10-90 % rise by about 3/4 of the
// motion with the four time samples of 2x2 supersampling).
TEST(CameraRenderer, MotionBlurWidensAPlateEdgeByTheMotion) {
  Scenario s = Straight();
  s.deck.texture_contrast = 0.0;  // a plain deck: the edge is the only structure
  s.deck.texture.stain_contrast = 0.0;
  const World world(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const CameraRenderer renderer(world, camera, 2);
  const Plate& plate = world.plates()[0];
  const double edge_x = plate.center_m.x() - 0.5 * plate.length_m;
  // Between the corner cell's dot and its border across the deck.
  const double y = plate.center_m.y() - 0.5 * plate.width_m + 0.08;
  const core::Rigid3d centre = LookingDownAt(edge_x, y);
  const double fx = camera.fx;
  const int u = camera.width / 2, v = camera.height / 2;
  const int half = static_cast<int>(0.012 * fx);  // 2.4 cm either side of the centre column
  const double sharp =
      RiseWidthPx(renderer.Render(centre, 0.0, 1, 1), u - half, u + half, v - 14, v + 14);
  EXPECT_LT(sharp, 2.0);
  for (double motion_m : {0.01, 0.02}) {
    std::vector<core::Rigid3d> exposure;
    for (int i = 0; i < 4; ++i) {
      core::Rigid3d pose = centre;
      pose.translation.x() += motion_m * ((i + 0.5) / 4.0 - 0.5);
      exposure.push_back(pose);
    }
    const double blurred =
        RiseWidthPx(renderer.Render(exposure, 0.0, 1, 1), u - half, u + half, v - 14, v + 14);
    const double motion_px = motion_m * fx;  // 1 m away
    EXPECT_NEAR(blurred - sharp, 0.75 * motion_px, 0.25 * motion_px + 0.5)
        << motion_m << " m: " << blurred << " px against " << sharp << " px sharp";
  }
  // The simulator spreads the exposure over the cart's path.
  s.camera.exposure_s = 0.02;
  const CartMotion motion(s);
  const double t = motion.TimeAtPathLength(1.0);
  const std::vector<core::Rigid3d> poses = ExposurePoses(s, motion, t);
  ASSERT_EQ(poses.size(), 4u);
  const double speed =
      (motion.DeckFromCamera(t + 0.01).translation - motion.DeckFromCamera(t - 0.01).translation)
          .norm() /
      0.02;
  EXPECT_NEAR((poses.back().translation - poses.front().translation).norm(),
              0.75 * speed * s.camera.exposure_s, 0.05 * speed * s.camera.exposure_s);
}

// lighting.cart_shadow: the shadow of the cart's mast and camera is fixed to
// the cart, so in the image it stays where it is while the deck moves
// under it; inside it the light falls by the asked share.
TEST(CameraRenderer, TheCartShadowMovesWithTheCart) {
  Scenario s = Straight();
  s.lighting.sun_elevation_deg = 70.0;
  s.lighting.sun_azimuth_deg = 90.0;  // the sun on the left: the shadow falls to the right
  const World plain_world(s);
  s.lighting.cart_shadow = 0.5;
  const World shaded_world(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const CameraRenderer plain(plain_world, camera, 2);
  const CameraRenderer shaded(shaded_world, camera, 2);
  std::vector<std::vector<char>> masks;
  std::vector<double> ratios;
  for (double x : {0.6, 0.9}) {
    const core::Rigid3d pose = LookingDownAt(x, 0.0, 1.2);
    const core::ImageRgb8 a = plain.Render(pose, 0.0, 1, 1);
    const core::ImageRgb8 b = shaded.Render(pose, 0.0, 1, 1);
    std::vector<char> mask;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const double ratio = Linear(b.Pixel(u, v)[1]) / std::max(1e-6, Linear(a.Pixel(u, v)[1]));
        mask.push_back(ratio < 0.75);
        if (ratio < 0.75) ratios.push_back(ratio);
      }
    }
    masks.push_back(mask);
  }
  size_t shadowed = 0, same = 0;
  for (size_t i = 0; i < masks[0].size(); ++i) {
    shadowed += masks[0][i];
    same += masks[0][i] == masks[1][i];
  }
  EXPECT_GT(shadowed, masks[0].size() / 50) << "the shadow is in view";
  EXPECT_GT(same, masks[0].size() * 99 / 100) << "the shadow stays in the image";
  std::sort(ratios.begin(), ratios.end());
  EXPECT_NEAR(ratios[ratios.size() / 2], 0.5, 0.02);
}

// The renderer tests a sample only against the casters whose shadow reaches
// its stretch of the row: that filter never drops a shadowed point.
TEST(CartShadow, ACasterWhoseShadowHoldsAPointReachesIt) {
  LightingConfig lighting;
  lighting.sun_elevation_deg = 40.0;
  lighting.sun_azimuth_deg = 150.0;
  lighting.cart_shadow = 0.6;
  const CartShadow shadow(lighting, LookingDownAt(2.0, 0.3, 1.2));
  int shadowed = 0;
  for (double x = -1.0; x <= 5.0; x += 0.004) {
    for (double y = -2.5; y <= 3.0; y += 0.004) {
      const auto px = static_cast<float>(x), py = static_cast<float>(y);
      const bool in = shadow.Contains(px, py, CartShadow::kAllCasters);
      shadowed += in;
      const unsigned reaching = shadow.Reaching(px, px, py, py);
      ASSERT_EQ(in, reaching != 0 && shadow.Contains(px, py, reaching)) << x << ", " << y;
    }
  }
  EXPECT_GT(shadowed, 10000) << "the test's deck holds the shadow";
}

// MarkInside, the renderer's batch form, marks exactly the points that
// Contains finds in the shadow: for suns in general directions and for one
// straight ahead of the cart (a step of 0 across it); on a grid, and on
// pairs of points one float apart on either side of the shadow's border
// (found by bisection along the grid's columns).
TEST(CartShadow, MarkInsideMarksWhatContainsFinds) {
  const core::Rigid3d pose = LookingDownAt(2.0, 0.3, 1.2);
  const double ahead = std::atan2(-pose.RotationMatrix()(1, 1), -pose.RotationMatrix()(0, 1));
  for (const double azimuth : {150.0, 20.0, 265.0, ahead * 180.0 / M_PI}) {
    LightingConfig lighting;
    lighting.sun_elevation_deg = 40.0;
    lighting.sun_azimuth_deg = azimuth;
    lighting.cart_shadow = 0.6;
    const CartShadow shadow(lighting, pose);
    std::vector<float> x, y;
    for (double px = -1.0; px <= 5.0; px += 0.0037) {
      for (double py = -2.5; py <= 3.0; py += 0.0041) {
        x.push_back(static_cast<float>(px));
        y.push_back(static_cast<float>(py));
      }
    }
    // The grid's columns (constant x): bisect y between a point in the
    // shadow and one out of it down to neighbouring floats.
    int borders = 0;
    const size_t grid = x.size();
    for (size_t k = 0; k + 1 < grid; ++k) {
      const auto in = [&](float py) { return shadow.Contains(x[k], py, CartShadow::kAllCasters); };
      if (x[k] != x[k + 1] || in(y[k]) == in(y[k + 1])) continue;
      float a = y[k], b = y[k + 1];
      const bool in_a = in(a);
      while (std::nextafter(a, b) != b) {
        const float m = 0.5f * (a + b);
        (in(m) == in_a ? a : b) = m;
      }
      for (const float at : {a, b}) {
        x.push_back(x[k]);
        y.push_back(at);
      }
      ++borders;
    }
    ASSERT_GT(borders, 100) << "azimuth " << azimuth;
    for (const unsigned casters : {CartShadow::kAllCasters, 0x5u, 0x2u}) {
      // Every third point selected, as a pose selects its samples.
      std::vector<std::uint8_t> inside(x.size(), 0), only(x.size());
      for (size_t k = 0; k < x.size(); ++k) only[k] = static_cast<std::uint8_t>(k % 3);
      shadow.MarkInside(x.data(), y.data(), static_cast<int>(x.size()), casters, inside.data(),
                        only.data(), 1);
      int marked = 0;
      for (size_t k = 0; k < x.size(); ++k) {
        marked += inside[k];
        ASSERT_EQ(inside[k] != 0, only[k] == 1 && shadow.Contains(x[k], y[k], casters))
            << "azimuth " << azimuth << ", casters " << casters << " at " << x[k] << ", " << y[k];
      }
      EXPECT_GT(marked, 300) << "azimuth " << azimuth << ", casters " << casters;
    }
  }
}

// landmarks.glare: the sun's lobe off the paint brightens a plate's top seen
// near the mirror direction, and leaves the concrete as it was.
TEST(CameraRenderer, GlareBrightensThePlateTopOnly) {
  Scenario s = Straight();
  s.lighting.sun_elevation_deg = 90.0;
  const World plain_world(s);
  s.plate_finish.glare = 0.5;
  const World glossy_world(s);
  const core::CameraModel camera = ScenarioCamera(s);
  const Plate& plate = glossy_world.plates()[0];
  // The corner cell's black, 2 cm from the corner, at the image centre.
  const core::Rigid3d pose = LookingDownAt(plate.center_m.x() - 0.5 * plate.length_m + 0.02,
                                           plate.center_m.y() - 0.5 * plate.width_m + 0.02);
  const core::ImageRgb8 a = CameraRenderer(plain_world, camera, 2).Render(pose, 0.0, 1, 1);
  const core::ImageRgb8 b = CameraRenderer(glossy_world, camera, 2).Render(pose, 0.0, 1, 1);
  // Looking straight down with the sun at the zenith: the whole lobe, 0.5.
  EXPECT_NEAR(BlockRadiance(b, camera.width / 2 - 1, camera.height / 2 - 1, 3) -
                  BlockRadiance(a, camera.width / 2 - 1, camera.height / 2 - 1, 3),
              0.5, 0.03);
  // Off the plate (the deck beyond its corner): unchanged.
  EXPECT_NEAR(BlockRadiance(b, camera.width / 2 - 25, camera.height / 2 + 20, 4),
              BlockRadiance(a, camera.width / 2 - 25, camera.height / 2 + 20, 4), 1e-9);
}

// landmarks.wear: the red fades, the black greys, and dirt covers part of
// the top; without wear the paint is the catalogue's.
TEST(CameraRenderer, WornPlatesFadeAndGatherDirt) {
  Scenario s = Straight();
  const World fresh(s);
  s.plate_finish.wear = 1.0;
  const World worn(s);
  const Plate& plate = worn.plates()[0];
  const double cell = worn.catalogue().checker_cell_m;
  // Cell (0, 0) black, (1, 0) red, sampled away from the dots.
  const double u_black = -0.5 * plate.length_m + 0.015, v0 = -0.5 * plate.width_m + 0.015;
  const Rgb black0 = fresh.PlateTopAlbedo(plate, u_black, v0);
  const Rgb red0 = fresh.PlateTopAlbedo(plate, u_black + cell, v0);
  // The paint, where no dirt lies: the least dirty of a few points in the cell.
  Rgb black1 = worn.PlateTopAlbedo(plate, u_black, v0),
      red1 = worn.PlateTopAlbedo(plate, u_black + cell, v0);
  for (double d : {0.0, 0.005, 0.01, 0.015}) {
    const Rgb b = worn.PlateTopAlbedo(plate, u_black + d, v0 + 0.01);
    if (b.g < black1.g) black1 = b;
    const Rgb r = worn.PlateTopAlbedo(plate, u_black + cell + d, v0 + 0.01);
    if (r.r - r.g > red1.r - red1.g) red1 = r;
  }
  EXPECT_GT(black1.g, black0.g + 0.03) << "the black greys";
  EXPECT_LT((red1.r - red1.g) / red1.r, 0.8 * (red0.r - red0.g) / red0.r) << "the red fades";
  // Dirt: points whose albedo is not one of the two worn paints.
  int dirty = 0, n = 0;
  for (double u = -0.5 * plate.length_m; u < 0.5 * plate.length_m; u += 0.004) {
    for (double v = -0.5 * plate.width_m; v < 0.5 * plate.width_m; v += 0.004, ++n) {
      const Rgb c = worn.PlateTopAlbedo(plate, u, v);
      const Rgb p = fresh.PlateTopAlbedo(plate, u, v);
      const bool was_black = p.r < 0.1;
      const Rgb& paint = was_black ? black1 : red1;
      dirty += std::abs(c.r - paint.r) + std::abs(c.g - paint.g) > 0.02;
    }
  }
  // Up to a third of the top at wear 1.
  EXPECT_GT(dirty, n / 5) << dirty << " of " << n;
  EXPECT_LT(dirty, n * 2 / 5) << dirty << " of " << n;
}

// PlateTopAlbedos, the renderer's batch form, gives PlateTopAlbedo's values
// bit for bit: over a plate's top and its cell borders, fresh and worn, at
// a yaw.
TEST(CameraRenderer, BatchedPlateAlbedosAreTheScalarOnes) {
  Scenario s = Straight();
  s.landmarks[0].yaw_deg = 17.0;
  for (const double wear : {0.0, 0.7}) {
    s.plate_finish.wear = wear;
    const World world(s);
    const Plate& plate = world.plates()[0];
    std::vector<float> x, y;
    for (double u = -0.5 * plate.length_m; u <= 0.5 * plate.length_m; u += 0.00093) {
      for (double v = -0.5 * plate.width_m; v <= 0.5 * plate.width_m; v += 0.00107) {
        x.push_back(static_cast<float>(plate.center_m.x() + plate.cos_yaw * u - plate.sin_yaw * v));
        y.push_back(static_cast<float>(plate.center_m.y() + plate.sin_yaw * u + plate.cos_yaw * v));
      }
    }
    const auto n = static_cast<int>(x.size());
    std::vector<float> r(n), g(n), b(n);
    world.PlateTopAlbedos(plate, x.data(), y.data(), n, r.data(), g.data(), b.data());
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d uv = plate.ToPlate({x[k], y[k]});
      const Rgb c = world.PlateTopAlbedo(plate, uv.x(), uv.y());
      ASSERT_EQ(r[k], c.r) << "wear " << wear << " at " << uv.transpose();
      ASSERT_EQ(g[k], c.g) << "wear " << wear << " at " << uv.transpose();
      ASSERT_EQ(b[k], c.b) << "wear " << wear << " at " << uv.transpose();
    }
  }
}

// The rays are traced in packets of 16: a row of 37 pixels with 9 samples
// each (333 rays) ends in a part-filled packet.
TEST(CameraRenderer, TraceOnlyHitsEveryRayLookingAtTheDeck) {
  for (const int width : {320, 37}) {
    for (const int n : {2, 3}) {
      Scenario s = Straight();
      s.camera.width_px = width;
      const World world(s);
      const CartMotion motion(s);
      const CameraRenderer renderer(world, ScenarioCamera(s), n);
      const size_t rays = static_cast<size_t>(width) * s.camera.height_px * n * n;
      EXPECT_EQ(renderer.TraceOnly(motion.DeckFromCamera(1.0), 2), rays)
          << width << " px, " << n << "x" << n << " samples";
    }
  }
}

// With as many exposure poses as samples, each pixel takes one sample from
// each pose: when three of nine look at nothing, a pixel that sees only the
// plate's top in the still frame sees it with six samples of nine. 37 pixels
// of 9 samples (333 rays a row) end each row in a part-filled packet of 16.
TEST(CameraRenderer, EachPixelTakesOneSampleFromEachExposurePose) {
  Scenario s = Straight();
  s.camera.width_px = 37;
  const World world(s);
  const CartMotion motion(s);
  const CameraRenderer renderer(world, ScenarioCamera(s), 3);
  const core::Rigid3d pose = motion.DeckFromCamera(motion.TimeAtPathLength(0.9));
  // 10 km to the side: nothing there to hit.
  const core::Rigid3d away(pose.rotation, pose.translation + Eigen::Vector3d(0.0, 1e4, 0.0));
  const std::vector<float> still = renderer.PlateTopCoverage(pose);
  for (const size_t first : {0, 4, 8}) {
    std::vector<core::Rigid3d> exposure(9, pose);
    for (size_t k = first; k < first + 3; ++k) exposure[k % 9] = away;
    const std::vector<float> coverage = renderer.PlateTopCoverage(exposure);
    int on_top = 0, wrong = 0;
    for (size_t i = 0; i < still.size(); ++i) {
      if (still[i] == 1.0f) {
        ++on_top;
        wrong += std::abs(coverage[i] - 6.0f / 9.0f) > 1e-6f;
      } else if (still[i] == 0.0f) {
        wrong += coverage[i] != 0.0f;
      }
    }
    EXPECT_GT(on_top, 100);
    EXPECT_EQ(wrong, 0) << "poses " << first << "-" << first + 2 << " away";
  }
}

}  // namespace
}  // namespace trisense::sim
